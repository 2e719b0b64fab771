//! Tokens of POV-Ray's scene description language: numbers, words (keywords and identifiers alike),
//! `#` directives, strings and punctuation, each with the byte offset it starts at. `//` and (nested)
//! `/* */` comments are skipped.

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind {
    /// A numeric literal (`1`, `.5`, `2e-3`).
    Number(f64),
    /// A keyword or identifier.
    Word(String),
    /// A directive such as `#declare` (the word after `#`).
    Directive(String),
    /// A double-quoted string.
    Text(String),
    /// One punctuation character.
    Symbol(char),
    /// The end of the file.
    End,
}

/// A token and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Byte offset into the file.
    pub offset: usize,
}

/// Splits `text` into tokens; the error is a byte offset and what was wrong.
pub fn tokenize(text: &str) -> Result<Vec<Token>, (usize, String)> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if c == b'/' && bytes.get(i + 1) == Some(&b'*') {
            let start = i;
            let mut depth = 0usize;
            loop {
                if i + 1 >= bytes.len() {
                    return Err((start, "unterminated /* comment".to_owned()));
                }
                if bytes[i] == b'/' && bytes[i + 1] == b'*' {
                    depth += 1;
                    i += 2;
                } else if bytes[i] == b'*' && bytes[i + 1] == b'/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            continue;
        }
        let start = i;
        let starts_number =
            c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        let kind = if starts_number {
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            if i < bytes.len() && bytes[i] == b'.' {
                i += 1;
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let literal = &text[start..i];
            let value: f64 = literal
                .parse()
                .map_err(|_| (start, format!("malformed number '{literal}'")))?;
            TokenKind::Number(value)
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            TokenKind::Word(text[start..i].to_owned())
        } else if c == b'#' {
            i += 1;
            while i < bytes.len() && (bytes[i] == b' ' || bytes[i] == b'\t') {
                i += 1;
            }
            let word_start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            if word_start == i {
                return Err((start, "expected a directive name after '#'".to_owned()));
            }
            TokenKind::Directive(text[word_start..i].to_owned())
        } else if c == b'"' {
            i += 1;
            let mut value = String::new();
            loop {
                let Some(&b) = bytes.get(i) else {
                    return Err((start, "unterminated string".to_owned()));
                };
                if b == b'"' {
                    i += 1;
                    break;
                }
                if b == b'\\' && i + 1 < bytes.len() {
                    i += 1;
                }
                let ch_len = utf8_length(bytes[i]);
                value.push_str(text.get(i..i + ch_len).unwrap_or("?"));
                i += ch_len;
            }
            TokenKind::Text(value)
        } else if c.is_ascii() {
            i += 1;
            TokenKind::Symbol(c as char)
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err((i, format!("unexpected character '{ch}'")));
        };
        tokens.push(Token {
            kind,
            offset: start,
        });
    }
    tokens.push(Token {
        kind: TokenKind::End,
        offset: text.len(),
    });
    Ok(tokens)
}

/// Length in bytes of the UTF-8 sequence starting with `first`.
fn utf8_length(first: u8) -> usize {
    match first {
        0xF0..=0xFF => 4,
        0xE0..=0xEF => 3,
        0xC0..=0xDF => 2,
        _ => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<TokenKind> {
        tokenize(text)
            .expect("lexes")
            .into_iter()
            .map(|t| t.kind)
            .collect()
    }

    #[test]
    fn numbers_words_directives_and_comments() {
        assert_eq!(
            kinds("#declare A = .5e1; // c\n sphere{ /* a /* nested */ b */ <1, 2.>,3 }"),
            vec![
                TokenKind::Directive("declare".into()),
                TokenKind::Word("A".into()),
                TokenKind::Symbol('='),
                TokenKind::Number(5.0),
                TokenKind::Symbol(';'),
                TokenKind::Word("sphere".into()),
                TokenKind::Symbol('{'),
                TokenKind::Symbol('<'),
                TokenKind::Number(1.0),
                TokenKind::Symbol(','),
                TokenKind::Number(2.0),
                TokenKind::Symbol('>'),
                TokenKind::Symbol(','),
                TokenKind::Number(3.0),
                TokenKind::Symbol('}'),
                TokenKind::End,
            ]
        );
    }

    #[test]
    fn errors_carry_offsets() {
        assert_eq!(tokenize("a /* b").expect_err("must fail").0, 2);
        assert_eq!(tokenize("x \"abc").expect_err("must fail").0, 2);
        assert_eq!(tokenize("a # ").expect_err("must fail").0, 2);
        assert_eq!(tokenize("a é").expect_err("must fail").0, 2);
    }
}
