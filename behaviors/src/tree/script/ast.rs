//! The syntax tree of a parsed script: one [`Expr`] per statement.
//!
//! Every node keeps the byte offset of the token that names it (its operator,
//! or the literal or name itself), so that a runtime error points into the
//! source.

use crate::tree::value::Value;

/// A prefix operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UnaryOp {
    /// `-x`
    Negate,
    /// `~x`
    Complement,
    /// `!x`
    Not,
}

/// An infix operator other than comparisons and assignments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `..`, string concatenation.
    Concat,
    BitAnd,
    BitOr,
    BitXor,
    And,
    Or,
}

/// A comparison; comparisons chain (`a < b < c`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CompareOp {
    Eq,
    Ne,
    Lt,
    Gt,
    Le,
    Ge,
}

/// An assignment operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AssignOp {
    /// `:=`, which creates the entry when it does not exist.
    Create,
    /// `=`, which needs the entry to exist.
    Existing,
    Add,
    Sub,
    Mul,
    Div,
}

impl UnaryOp {
    /// The operator as written.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            UnaryOp::Negate => "-",
            UnaryOp::Complement => "~",
            UnaryOp::Not => "!",
        }
    }
}

impl BinaryOp {
    /// The operator as written.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Concat => "..",
            BinaryOp::BitAnd => "&",
            BinaryOp::BitOr => "|",
            BinaryOp::BitXor => "^",
            BinaryOp::And => "&&",
            BinaryOp::Or => "||",
        }
    }
}

impl CompareOp {
    /// The operator as written.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            CompareOp::Eq => "==",
            CompareOp::Ne => "!=",
            CompareOp::Lt => "<",
            CompareOp::Gt => ">",
            CompareOp::Le => "<=",
            CompareOp::Ge => ">=",
        }
    }
}

impl AssignOp {
    /// The operator as written.
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            AssignOp::Create => ":=",
            AssignOp::Existing => "=",
            AssignOp::Add => "+=",
            AssignOp::Sub => "-=",
            AssignOp::Mul => "*=",
            AssignOp::Div => "/=",
        }
    }
}

/// One link of a comparison chain: the operator, where it is, its right side.
#[derive(Clone, Debug)]
pub(crate) struct CompareLink {
    pub op: CompareOp,
    pub offset: usize,
    pub rhs: Expr,
}

/// An expression (a statement is an expression too).
#[derive(Clone, Debug)]
pub(crate) enum Expr {
    /// A number, string or boolean written in the script.
    Literal { value: Value, offset: usize },
    /// A blackboard key or an enum name.
    Name { name: Box<str>, offset: usize },
    /// `-x`, `~x`, `!x`.
    Unary {
        op: UnaryOp,
        offset: usize,
        operand: Box<Expr>,
    },
    /// `a op b`.
    Binary {
        op: BinaryOp,
        offset: usize,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// `a < b <= c ...`: true when every link holds.
    Compare {
        first: Box<Expr>,
        links: Vec<CompareLink>,
    },
    /// `cond ? then : otherwise`.
    Ternary {
        offset: usize,
        condition: Box<Expr>,
        then: Box<Expr>,
        otherwise: Box<Expr>,
    },
    /// `target op value`; the target must be a [`Expr::Name`] when it runs.
    Assign {
        op: AssignOp,
        offset: usize,
        target: Box<Expr>,
        value: Box<Expr>,
    },
}

impl Expr {
    /// The byte offset this expression reports errors at.
    pub(crate) fn offset(&self) -> usize {
        match self {
            Expr::Literal { offset, .. }
            | Expr::Name { offset, .. }
            | Expr::Unary { offset, .. }
            | Expr::Binary { offset, .. }
            | Expr::Ternary { offset, .. }
            | Expr::Assign { offset, .. } => *offset,
            Expr::Compare { links, first } => links.first().map_or(first.offset(), |l| l.offset),
        }
    }
}
