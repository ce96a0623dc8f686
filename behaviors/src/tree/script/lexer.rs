//! Splits a script into tokens, as BT.CPP 4.x's `Scripting::tokenize` does.
//!
//! The rules follow BT.CPP byte for byte: whitespace is space, tab, `\n` and
//! `\r`; names are ASCII (`[A-Za-z_@][A-Za-z0-9_]*`, so `@` only first);
//! strings are single-quoted with no escapes; numbers have no sign (a leading
//! `-` is the unary operator). A malformed piece becomes an error token, which
//! the parser reports when it reaches it, so an earlier syntax error wins, as
//! in BT.CPP.

/// What a token is. Literal values are decoded here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum TokenKind {
    /// An integer literal (decimal or `0x` hexadecimal).
    Int(i64),
    /// A real literal (`3.14`, `3e2`).
    Real(f64),
    /// A single-quoted string; its text is the token's span without quotes.
    Str,
    /// `true` or `false`.
    Bool(bool),
    /// A variable or enum name.
    Ident,
    Plus,
    Minus,
    Star,
    Slash,
    DotDot,
    Amp,
    Pipe,
    Caret,
    Tilde,
    AmpAmp,
    PipePipe,
    Bang,
    EqEq,
    BangEq,
    Less,
    Greater,
    LessEq,
    GreaterEq,
    ColonEq,
    Eq,
    PlusEq,
    MinusEq,
    StarEq,
    SlashEq,
    Question,
    Colon,
    LParen,
    RParen,
    Semicolon,
    /// The end of the script (always the last token).
    End,
    /// Something that is not a token; the parser reports it when reached.
    Error(LexError),
}

/// Why a piece of the source is not a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LexError {
    UnterminatedString,
    HexWithoutDigits,
    HexSuffix,
    MissingFraction,
    MissingExponent,
    NumberSuffix,
    IntegerOverflow,
    RealOverflow,
    UnexpectedChar,
}

impl LexError {
    /// What was expected, for the parse error.
    pub(crate) fn message(self) -> &'static str {
        match self {
            LexError::UnterminatedString => "unterminated string: expected a closing '",
            LexError::HexWithoutDigits => "expected hexadecimal digits after 0x",
            LexError::HexSuffix => {
                "invalid suffix on a hexadecimal literal (a hexadecimal integer has no fraction, exponent or letters after it)"
            }
            LexError::MissingFraction => "expected digits after the decimal point",
            LexError::MissingExponent => "expected digits in the exponent",
            LexError::NumberSuffix => {
                "invalid suffix on a number literal: expected an operator or a space after the number"
            }
            LexError::IntegerOverflow => "integer literal does not fit in a 64-bit signed integer",
            LexError::RealOverflow => "real literal is out of the range of a double",
            LexError::UnexpectedChar => "unexpected character",
        }
    }
}

/// A token and the byte range it covers in the source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Byte offset of its first byte.
    pub start: usize,
    /// Byte offset one past its last byte.
    pub end: usize,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b == b'@'
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// Splits `source` into tokens; the last one is always [`TokenKind::End`].
pub(crate) fn tokenize(source: &str) -> Vec<Token> {
    let bytes = source.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if matches!(c, b' ' | b'\t' | b'\n' | b'\r') {
            i += 1;
            continue;
        }
        let start = i;
        let kind = if c == b'\'' {
            match bytes[i + 1..].iter().position(|&b| b == b'\'') {
                Some(len) => {
                    i += len + 2;
                    TokenKind::Str
                }
                None => {
                    i = bytes.len();
                    TokenKind::Error(LexError::UnterminatedString)
                }
            }
        } else if c.is_ascii_digit() {
            let (kind, end) = number(source, start);
            i = end;
            kind
        } else if is_ident_start(c) {
            i += 1;
            while i < bytes.len() && is_ident_char(bytes[i]) {
                i += 1;
            }
            match &source[start..i] {
                "true" => TokenKind::Bool(true),
                "false" => TokenKind::Bool(false),
                _ => TokenKind::Ident,
            }
        } else if let Some(kind) = bytes.get(i + 1).and_then(|&next| two_char(c, next)) {
            i += 2;
            kind
        } else {
            // A multi-byte character is one error token, so spans stay on
            // character boundaries.
            let width = source[i..].chars().next().map_or(1, char::len_utf8);
            i += width;
            one_char(c)
        };
        tokens.push(Token {
            kind,
            start,
            end: i,
        });
    }
    tokens.push(Token {
        kind: TokenKind::End,
        start: bytes.len(),
        end: bytes.len(),
    });
    tokens
}

fn two_char(c: u8, next: u8) -> Option<TokenKind> {
    Some(match (c, next) {
        (b'.', b'.') => TokenKind::DotDot,
        (b'&', b'&') => TokenKind::AmpAmp,
        (b'|', b'|') => TokenKind::PipePipe,
        (b'=', b'=') => TokenKind::EqEq,
        (b'!', b'=') => TokenKind::BangEq,
        (b'<', b'=') => TokenKind::LessEq,
        (b'>', b'=') => TokenKind::GreaterEq,
        (b':', b'=') => TokenKind::ColonEq,
        (b'+', b'=') => TokenKind::PlusEq,
        (b'-', b'=') => TokenKind::MinusEq,
        (b'*', b'=') => TokenKind::StarEq,
        (b'/', b'=') => TokenKind::SlashEq,
        _ => return None,
    })
}

fn one_char(c: u8) -> TokenKind {
    match c {
        b'+' => TokenKind::Plus,
        b'-' => TokenKind::Minus,
        b'*' => TokenKind::Star,
        b'/' => TokenKind::Slash,
        b'&' => TokenKind::Amp,
        b'|' => TokenKind::Pipe,
        b'^' => TokenKind::Caret,
        b'~' => TokenKind::Tilde,
        b'!' => TokenKind::Bang,
        b'<' => TokenKind::Less,
        b'>' => TokenKind::Greater,
        b'=' => TokenKind::Eq,
        b'?' => TokenKind::Question,
        b':' => TokenKind::Colon,
        b'(' => TokenKind::LParen,
        b')' => TokenKind::RParen,
        b';' => TokenKind::Semicolon,
        _ => TokenKind::Error(LexError::UnexpectedChar),
    }
}

/// Lexes the number starting at `start` (a digit); returns it and its end.
fn number(source: &str, start: usize) -> (TokenKind, usize) {
    let bytes = source.as_bytes();
    let len = bytes.len();
    let mut i = start;
    let skip_rest = |mut i: usize| {
        while i < len && (is_ident_char(bytes[i]) || bytes[i] == b'.') {
            i += 1;
        }
        i
    };

    if bytes[i] == b'0' && i + 1 < len && matches!(bytes[i + 1], b'x' | b'X') {
        i += 2;
        let digits_start = i;
        while i < len && bytes[i].is_ascii_hexdigit() {
            i += 1;
        }
        if i == digits_start {
            return (TokenKind::Error(LexError::HexWithoutDigits), skip_rest(i));
        }
        if i < len && (bytes[i] == b'.' || is_ident_char(bytes[i])) {
            return (TokenKind::Error(LexError::HexSuffix), skip_rest(i));
        }
        return match i64::from_str_radix(&source[digits_start..i], 16) {
            Ok(v) => (TokenKind::Int(v), i),
            Err(_) => (TokenKind::Error(LexError::IntegerOverflow), i),
        };
    }

    while i < len && bytes[i].is_ascii_digit() {
        i += 1;
    }
    let mut is_real = false;
    // "65..66" is 65, `..`, 66: a dot followed by a dot ends the integer.
    if i < len && bytes[i] == b'.' && bytes.get(i + 1) != Some(&b'.') {
        if bytes.get(i + 1).is_some_and(u8::is_ascii_digit) {
            is_real = true;
            i += 1;
            while i < len && bytes[i].is_ascii_digit() {
                i += 1;
            }
        } else {
            return (
                TokenKind::Error(LexError::MissingFraction),
                skip_rest(i + 1),
            );
        }
    }
    if i < len && matches!(bytes[i], b'e' | b'E') {
        is_real = true;
        i += 1;
        if i < len && matches!(bytes[i], b'+' | b'-') {
            i += 1;
        }
        if !(i < len && bytes[i].is_ascii_digit()) {
            return (TokenKind::Error(LexError::MissingExponent), i);
        }
        while i < len && bytes[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < len && is_ident_start(bytes[i]) {
        let mut end = i;
        while end < len && (is_ident_char(bytes[end]) || bytes[end] == b'@') {
            end += 1;
        }
        return (TokenKind::Error(LexError::NumberSuffix), end);
    }
    let text = &source[start..i];
    let kind = if is_real {
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => TokenKind::Real(v),
            _ => TokenKind::Error(LexError::RealOverflow),
        }
    } else {
        match text.parse::<i64>() {
            Ok(v) => TokenKind::Int(v),
            Err(_) => TokenKind::Error(LexError::IntegerOverflow),
        }
    };
    (kind, i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<TokenKind> {
        tokenize(src).into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn numbers_follow_bt_cpp() {
        assert_eq!(kinds("0x100"), [TokenKind::Int(256), TokenKind::End]);
        assert_eq!(kinds("3.14e-2"), [TokenKind::Real(0.0314), TokenKind::End]);
        assert_eq!(
            kinds("65..66"),
            [
                TokenKind::Int(65),
                TokenKind::DotDot,
                TokenKind::Int(66),
                TokenKind::End
            ]
        );
        for bad in [
            "0X100g", "0X100.", "3foo", "65.", "65.43foo", "0x", "3e", "3e+",
        ] {
            assert!(
                matches!(kinds(bad)[0], TokenKind::Error(_)),
                "{bad} should not lex"
            );
        }
    }

    #[test]
    fn names_strings_and_operators() {
        let src = "@x:='a b'!=true_1";
        let tokens = tokenize(src);
        assert_eq!(tokens[0].kind, TokenKind::Ident);
        assert_eq!(&src[tokens[0].start..tokens[0].end], "@x");
        assert_eq!(tokens[1].kind, TokenKind::ColonEq);
        assert_eq!(tokens[2].kind, TokenKind::Str);
        assert_eq!(&src[tokens[2].start..tokens[2].end], "'a b'");
        assert_eq!(tokens[3].kind, TokenKind::BangEq);
        assert_eq!(tokens[4].kind, TokenKind::Ident);
    }

    #[test]
    fn double_quotes_and_unicode_are_not_tokens() {
        assert_eq!(
            kinds("\"a\"")[0],
            TokenKind::Error(LexError::UnexpectedChar)
        );
        let tokens = tokenize("é");
        assert_eq!((tokens[0].start, tokens[0].end), (0, 2));
    }
}
