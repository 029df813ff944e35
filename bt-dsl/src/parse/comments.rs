//! Finding the comments of a source. The AST has none, so the formatter and the doc
//! comments of the generated code recover them from the text: everything between
//! tokens that is not whitespace is a comment.

use crate::ast::Span;
use crate::parse::scan;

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
                let (end, _) = scan::block_comment_end(bytes, i, usize::MAX);
                out.push(Comment {
                    span: i..end,
                    line: false,
                });
                i = end;
            }
            b'"' => i = scan::quoted_end(bytes, i),
            b'\'' => i = scan::char_or_lifetime_end(source, i),
            _ => i += 1,
        }
    }
    out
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
