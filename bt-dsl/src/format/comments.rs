//! Finding the comments of a source. The AST has none, so the formatter recovers them
//! from the text: everything between tokens that is not whitespace is a comment.

use crate::ast::Span;

/// One comment as written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    /// The comment's bytes; a line comment's span stops before its newline.
    pub span: Span,
    /// Whether it is a `//` comment, which must be followed by a line break.
    pub line: bool,
}

/// Every comment of `source`, in order. Strings and character literals are skipped
/// the way the grammar reads them, so `"// x"` is not a comment.
pub fn comments(source: &str) -> Vec<Comment> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                let end = source[i..].find('\n').map_or(source.len(), |n| i + n);
                out.push(Comment {
                    span: i..end,
                    line: true,
                });
                i = end;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let end = block_end(bytes, i);
                out.push(Comment {
                    span: i..end,
                    line: false,
                });
                i = end;
            }
            b'"' => i = quoted_end(bytes, i),
            b'\'' => i = char_or_lifetime_end(source, i),
            _ => i += 1,
        }
    }
    out
}

/// The end of the (nested) block comment that starts at `i`.
fn block_end(bytes: &[u8], mut i: usize) -> usize {
    let mut depth = 0usize;
    while i < bytes.len() {
        if bytes[i..].starts_with(b"/*") {
            depth += 1;
            i += 2;
        } else if bytes[i..].starts_with(b"*/") {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    bytes.len()
}

fn quoted_end(bytes: &[u8], mut i: usize) -> usize {
    let quote = bytes[i];
    i += 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b if b == quote => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// A character literal is a quote, one character or an escape, and a quote; any other
/// quote begins a lifetime (`&'a str`, `<'a, 'b>`).
fn char_or_lifetime_end(source: &str, i: usize) -> usize {
    let mut chars = source[i + 1..].chars();
    match chars.next() {
        Some('\\') => quoted_end(source.as_bytes(), i),
        Some(c) if chars.next() == Some('\'') => i + 1 + c.len_utf8() + 1,
        _ => i + 1,
    }
}

#[cfg(test)]
mod tests {
    use super::comments;

    fn texts(source: &str) -> Vec<&str> {
        comments(source)
            .into_iter()
            .map(|c| &source[c.span])
            .collect()
    }

    #[test]
    fn literals_hide_comment_markers() {
        assert_eq!(
            texts("a(\"// no\", '/') /* a /* b */ c */ b // d\n x: &'a str // e"),
            ["/* a /* b */ c */", "// d", "// e"]
        );
        assert_eq!(texts("f<'a,'b> // x"), ["// x"]);
        assert_eq!(texts("g('\\'', \"\\\"//\") // y"), ["// y"]);
    }
}
