//! Turns tokens into statements with BT.CPP 4.x's operator precedence.
//!
//! BT.CPP parses with a Pratt parser; this one uses the same binding powers,
//! loosest first:
//!
//! | level | operators | associativity |
//! | --- | --- | --- |
//! | assignment | `:= = += -= *= /=` | right (the right side is a whole expression) |
//! | ternary | `? :` | right, in the `else` branch |
//! | logical or | `\|\|` | left |
//! | logical and | `&&` | left |
//! | comparison | `== != < > <= >=` | chained: `a < b < c` |
//! | bitwise or | `\| ^` | left |
//! | bitwise and | `&` | left |
//! | sum | `+ - ..` | left |
//! | product | `* /` | left |
//! | prefix | `- ! ~` | applies to the next operand |
//!
//! Statements are separated by any number of `;`, and, as in BT.CPP, a new
//! statement also starts wherever an expression cannot go on (`a:=1 b:=2` is
//! two statements). A script with no statement is an error. Nesting is limited
//! to [`MAX_DEPTH`] levels so that no input can overflow the stack.

use std::sync::Arc;

use super::ast::{AssignOp, BinaryOp, CompareLink, CompareOp, Expr, UnaryOp};
use super::error::ScriptError;
use super::lexer::{tokenize, Token, TokenKind};
use crate::tree::value::Value;

/// How deeply operators and parentheses may nest.
pub(crate) const MAX_DEPTH: usize = 256;

const ASSIGNMENT_BP: u8 = 2;
const TERNARY_BP: u8 = 4;
const COMPARISON_BP: u8 = 10;
const PREFIX_BP: u8 = 20;

/// Parses a whole script into its statements.
pub(crate) fn parse(source: &str) -> Result<Vec<Expr>, ScriptError> {
    let mut parser = Parser {
        source,
        tokens: tokenize(source),
        pos: 0,
    };
    let mut statements = Vec::new();
    while parser.peek().kind != TokenKind::End {
        statements.push(parser.expression(0, 0)?.0);
        while parser.peek().kind == TokenKind::Semicolon {
            parser.pos += 1;
        }
    }
    if statements.is_empty() {
        return Err(ScriptError::new(
            0,
            "empty script: expected at least one statement",
        ));
    }
    Ok(statements)
}

struct Parser<'s> {
    source: &'s str,
    tokens: Vec<Token>,
    pos: usize,
}

/// The left binding power of an infix token, `None` for other tokens.
fn left_bp(kind: TokenKind) -> Option<u8> {
    Some(match kind {
        TokenKind::ColonEq
        | TokenKind::Eq
        | TokenKind::PlusEq
        | TokenKind::MinusEq
        | TokenKind::StarEq
        | TokenKind::SlashEq => ASSIGNMENT_BP,
        TokenKind::Question => TERNARY_BP,
        TokenKind::PipePipe => 6,
        TokenKind::AmpAmp => 8,
        TokenKind::EqEq
        | TokenKind::BangEq
        | TokenKind::Less
        | TokenKind::Greater
        | TokenKind::LessEq
        | TokenKind::GreaterEq => COMPARISON_BP,
        TokenKind::Pipe | TokenKind::Caret => 12,
        TokenKind::Amp => 14,
        TokenKind::Plus | TokenKind::Minus | TokenKind::DotDot => 16,
        TokenKind::Star | TokenKind::Slash => 18,
        _ => return None,
    })
}

fn assign_op(kind: TokenKind) -> Option<AssignOp> {
    Some(match kind {
        TokenKind::ColonEq => AssignOp::Create,
        TokenKind::Eq => AssignOp::Existing,
        TokenKind::PlusEq => AssignOp::Add,
        TokenKind::MinusEq => AssignOp::Sub,
        TokenKind::StarEq => AssignOp::Mul,
        TokenKind::SlashEq => AssignOp::Div,
        _ => return None,
    })
}

fn compare_op(kind: TokenKind) -> Option<CompareOp> {
    Some(match kind {
        TokenKind::EqEq => CompareOp::Eq,
        TokenKind::BangEq => CompareOp::Ne,
        TokenKind::Less => CompareOp::Lt,
        TokenKind::Greater => CompareOp::Gt,
        TokenKind::LessEq => CompareOp::Le,
        TokenKind::GreaterEq => CompareOp::Ge,
        _ => return None,
    })
}

fn binary_op(kind: TokenKind) -> Option<BinaryOp> {
    Some(match kind {
        TokenKind::Plus => BinaryOp::Add,
        TokenKind::Minus => BinaryOp::Sub,
        TokenKind::Star => BinaryOp::Mul,
        TokenKind::Slash => BinaryOp::Div,
        TokenKind::DotDot => BinaryOp::Concat,
        TokenKind::Amp => BinaryOp::BitAnd,
        TokenKind::Pipe => BinaryOp::BitOr,
        TokenKind::Caret => BinaryOp::BitXor,
        TokenKind::AmpAmp => BinaryOp::And,
        TokenKind::PipePipe => BinaryOp::Or,
        _ => return None,
    })
}

impl Parser<'_> {
    fn peek(&self) -> Token {
        self.tokens[self.pos]
    }

    fn advance(&mut self) -> Token {
        let token = self.tokens[self.pos];
        if token.kind != TokenKind::End {
            self.pos += 1;
        }
        token
    }

    fn text(&self, token: Token) -> &str {
        &self.source[token.start..token.end]
    }

    /// How a token reads in an error message.
    fn describe(&self, token: Token) -> String {
        if token.kind == TokenKind::End {
            return "the end of the script".to_string();
        }
        let text = self.text(token);
        match text.char_indices().nth(24) {
            Some((cut, _)) => format!("'{}...'", &text[..cut]),
            None => format!("'{text}'"),
        }
    }

    fn too_deep(&self, offset: usize) -> ScriptError {
        ScriptError::new(
            offset,
            format!("expression nested too deeply: at most {MAX_DEPTH} levels of operators and parentheses"),
        )
    }

    /// Parses an expression whose operators bind at least as tightly as
    /// `min_bp`; returns it with its tree depth. `depth` counts recursion.
    fn expression(&mut self, min_bp: u8, depth: usize) -> Result<(Expr, usize), ScriptError> {
        if depth > MAX_DEPTH {
            return Err(self.too_deep(self.peek().start));
        }
        let (mut left, mut left_depth) = self.prefix(depth)?;
        loop {
            let token = self.peek();
            let Some(lbp) = left_bp(token.kind) else {
                break;
            };
            if lbp < min_bp {
                break;
            }
            let offset = token.start;
            if let Some(op) = assign_op(token.kind) {
                self.advance();
                let (value, value_depth) = self.expression(0, depth + 1)?;
                left_depth = 1 + left_depth.max(value_depth);
                left = Expr::Assign {
                    op,
                    offset,
                    target: Box::new(left),
                    value: Box::new(value),
                };
                break;
            }
            if token.kind == TokenKind::Question {
                self.advance();
                let (then, then_depth) = self.expression(0, depth + 1)?;
                let colon = self.peek();
                if colon.kind != TokenKind::Colon {
                    return Err(ScriptError::new(
                        colon.start,
                        format!(
                            "expected ':' of the '?' at byte {offset}, found {}",
                            self.describe(colon)
                        ),
                    ));
                }
                self.advance();
                let (otherwise, else_depth) = self.expression(TERNARY_BP, depth + 1)?;
                left_depth = 1 + left_depth.max(then_depth).max(else_depth);
                left = Expr::Ternary {
                    offset,
                    condition: Box::new(left),
                    then: Box::new(then),
                    otherwise: Box::new(otherwise),
                };
                break;
            }
            if compare_op(token.kind).is_some() {
                let mut links = Vec::new();
                while let Some(op) = compare_op(self.peek().kind) {
                    let offset = self.advance().start;
                    let (rhs, rhs_depth) = self.expression(COMPARISON_BP + 1, depth + 1)?;
                    left_depth = left_depth.max(rhs_depth);
                    links.push(CompareLink { op, offset, rhs });
                }
                left_depth += 1;
                left = Expr::Compare {
                    first: Box::new(left),
                    links,
                };
            } else if let Some(op) = binary_op(token.kind) {
                self.advance();
                let (rhs, rhs_depth) = self.expression(lbp + 1, depth + 1)?;
                left_depth = 1 + left_depth.max(rhs_depth);
                left = Expr::Binary {
                    op,
                    offset,
                    lhs: Box::new(left),
                    rhs: Box::new(rhs),
                };
            } else {
                break;
            }
            if left_depth > MAX_DEPTH {
                return Err(self.too_deep(offset));
            }
        }
        Ok((left, left_depth))
    }

    /// An operand: a literal, a name, a parenthesised expression, or a prefix
    /// operator and its operand.
    fn prefix(&mut self, depth: usize) -> Result<(Expr, usize), ScriptError> {
        let token = self.advance();
        let offset = token.start;
        let literal = |value: Value| Ok((Expr::Literal { value, offset }, 1));
        let unary = match token.kind {
            TokenKind::Minus => Some(UnaryOp::Negate),
            TokenKind::Tilde => Some(UnaryOp::Complement),
            TokenKind::Bang => Some(UnaryOp::Not),
            _ => None,
        };
        if let Some(op) = unary {
            let (operand, operand_depth) = self.expression(PREFIX_BP, depth + 1)?;
            if operand_depth >= MAX_DEPTH {
                return Err(self.too_deep(offset));
            }
            let expr = Expr::Unary {
                op,
                offset,
                operand: Box::new(operand),
            };
            return Ok((expr, operand_depth + 1));
        }
        match token.kind {
            TokenKind::LParen => {
                let inner = self.expression(0, depth + 1)?;
                let close = self.peek();
                if close.kind != TokenKind::RParen {
                    return Err(ScriptError::new(
                        close.start,
                        format!(
                            "expected ')' to close the '(' at byte {offset}, found {}",
                            self.describe(close)
                        ),
                    ));
                }
                self.advance();
                Ok(inner)
            }
            // BT.CPP 4.x: `true` and `false` are the reals 1.0 and 0.0.
            TokenKind::Bool(b) => literal(Value::Double(if b { 1.0 } else { 0.0 })),
            TokenKind::Int(i) => literal(Value::Int(i)),
            TokenKind::Real(r) => literal(Value::Double(r)),
            TokenKind::Str => {
                let text = &self.source[token.start + 1..token.end - 1];
                literal(Value::Str(Arc::from(text)))
            }
            TokenKind::Ident => Ok((
                Expr::Name {
                    name: self.text(token).into(),
                    offset,
                },
                1,
            )),
            TokenKind::Error(error) => Err(ScriptError::new(
                offset,
                format!("{}: {}", error.message(), self.describe(token)),
            )),
            _ => Err(ScriptError::new(
                offset,
                format!(
                    "expected an operand (a number, a 'string', true, false, a name, '(' or a prefix -, ! or ~), found {}",
                    self.describe(token)
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(expr: &Expr) -> String {
        match expr {
            Expr::Literal { value, .. } => format!("{value}"),
            Expr::Name { name, .. } => name.to_string(),
            Expr::Unary { op, operand, .. } => format!("({}{})", op.symbol(), shape(operand)),
            Expr::Binary { op, lhs, rhs, .. } => {
                format!("({} {} {})", shape(lhs), op.symbol(), shape(rhs))
            }
            Expr::Compare { first, links } => {
                let mut s = format!("({}", shape(first));
                for link in links {
                    s += &format!(" {} {}", link.op.symbol(), shape(&link.rhs));
                }
                s + ")"
            }
            Expr::Ternary {
                condition,
                then,
                otherwise,
                ..
            } => format!(
                "({} ? {} : {})",
                shape(condition),
                shape(then),
                shape(otherwise)
            ),
            Expr::Assign {
                op, target, value, ..
            } => format!("({} {} {})", shape(target), op.symbol(), shape(value)),
        }
    }

    fn shapes(src: &str) -> Vec<String> {
        parse(src).unwrap().iter().map(shape).collect()
    }

    #[test]
    fn precedence_matches_bt_cpp() {
        assert_eq!(shapes("5 - 2 + 1"), ["((5 - 2) + 1)"]);
        assert_eq!(shapes("2 + 3 * 4 - 1"), ["((2 + (3 * 4)) - 1)"]);
        assert_eq!(shapes("6 | 3 & 5"), ["(6 | (3 & 5))"]);
        assert_eq!(shapes("a || b && c"), ["(a || (b && c))"]);
        assert_eq!(shapes("-x * y"), ["((-x) * y)"]);
        assert_eq!(shapes("!a == b"), ["((!a) == b)"]);
        assert_eq!(shapes("1 < 2 <= x + 1"), ["(1 < 2 <= (x + 1))"]);
        assert_eq!(shapes("a == b && c"), ["((a == b) && c)"]);
        assert_eq!(
            shapes("x := a ? 1 : b ? 2 : 3"),
            ["(x := (a ? 1 : (b ? 2 : 3)))"]
        );
        assert_eq!(shapes("a = b = 2"), ["(a = (b = 2))"]);
        assert_eq!(shapes("'a' .. 1 + 2"), ["((a .. 1) + 2)"]);
    }

    #[test]
    fn statements_split_on_semicolons_and_where_an_expression_ends() {
        assert_eq!(shapes("a:=1;;; b:=2;;"), ["(a := 1)", "(b := 2)"]);
        assert_eq!(shapes("a:=1 b:=2"), ["(a := 1)", "(b := 2)"]);
        assert!(parse("").is_err());
        assert!(parse(" \t\n\r").is_err());
        assert!(parse(";a").is_err());
    }

    #[test]
    fn errors_say_what_was_expected_and_where() {
        let e = parse("(1 + 2").unwrap_err();
        assert_eq!(e.offset, 6);
        assert!(e.message.contains("expected ')'"), "{}", e.message);
        let e = parse("a ? 1").unwrap_err();
        assert!(e.message.contains("expected ':'"), "{}", e.message);
        let e = parse("x := 3 +").unwrap_err();
        assert_eq!(e.offset, 8);
        assert!(e.message.contains("expected an operand"), "{}", e.message);
        let e = parse("x := 'abc").unwrap_err();
        assert_eq!(e.offset, 5);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let deep = "(".repeat(100_000) + "1" + &")".repeat(100_000);
        assert!(parse(&deep)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        let long = "1".to_string() + &"+1".repeat(100_000);
        assert!(parse(&long)
            .unwrap_err()
            .message
            .contains("nested too deeply"));
        let unary = "-".repeat(100_000) + "1";
        assert!(parse(&unary).is_err());
        let ok = "(".repeat(100) + "1" + &")".repeat(100);
        assert!(parse(&ok).is_ok());
    }
}
