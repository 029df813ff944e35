//! Finding the `bt!` and `bt_file!` calls in a Rust source file, so that `btc check`,
//! `fmt --check`, `graph` and `export` work on a `.rs` file as they do on a `.bt` one.
//!
//! A token scan, not a Rust parser: it must find the calls in a file that does not
//! compile yet, and it only needs to know what is code. Comments (nested block comments
//! too), string literals (raw, byte and C strings too) and character literals are
//! skipped, so a `bt!` written in them is not a call. A call is a path whose last
//! segment is `bt` or `bt_file` (`bt!`, `bt::bt!`, `bt_runtime::bt!`), then `!` and a
//! delimited body; `macro_rules! bt` defines a macro and is not one.

use std::ops::Range;

use crate::parse::scan;

/// Which macro a call is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Macro {
    /// `bt! { .. }`: the body is a source in the language.
    Inline,
    /// `bt_file!("path")`: the body is the path of a file, relative to the crate's
    /// manifest directory.
    File,
}

/// One call of `bt!` or `bt_file!` in a Rust file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Call {
    /// Which macro.
    pub kind: Macro,
    /// The macro's path and `!`, as written (`bt_runtime::bt!`).
    pub path: Range<usize>,
    /// What the delimiters hold.
    pub body: Range<usize>,
}

impl Call {
    /// For a `bt_file!` call, the path it names: the string literal that is its body
    /// (a plain literal without escapes, or a raw one); `None` for anything else.
    pub fn file_path<'s>(&self, text: &'s str) -> Option<&'s str> {
        if self.kind != Macro::File {
            return None;
        }
        let literal = text[self.body.clone()].trim();
        if let Some(raw) = literal.strip_prefix('r') {
            let hashes = raw.len() - raw.trim_start_matches('#').len();
            let fence = "#".repeat(hashes);
            return raw[hashes..]
                .strip_prefix('"')?
                .strip_suffix(&format!("\"{fence}"));
        }
        let inner = literal.strip_prefix('"')?.strip_suffix('"')?;
        (!inner.contains(['\\', '"'])).then_some(inner)
    }
}

/// `text` with every byte outside `keep` blanked (a space, or the line break it was), so
/// that a source compiled from it has the offsets, lines and columns of the Rust file.
pub fn masked(text: &str, keep: Range<usize>) -> String {
    let bytes: Vec<u8> = text
        .bytes()
        .enumerate()
        .map(|(i, b)| match b {
            _ if keep.contains(&i) => b,
            b'\n' | b'\r' => b,
            _ => b' ',
        })
        .collect();
    // Only whole characters are kept: `keep` lies between ASCII delimiters.
    String::from_utf8(bytes).expect("blanking whole characters keeps UTF-8")
}

/// Every `bt!` and `bt_file!` call in `text`, in order. A call inside another call's
/// body is not looked for: the language has no macros.
pub fn calls(text: &str) -> Vec<Call> {
    let bytes = text.as_bytes();
    let mut calls = Vec::new();
    // Where the path being read starts, and its last word: at a `!`, whether this is
    // a call (`macro_rules! bt` is not: its `!` follows `macro_rules`).
    let mut path_start: Option<usize> = None;
    let mut previous_word = "";
    let mut i = 0;
    while i < bytes.len() {
        let start = i;
        match bytes[i] {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                i = text[i..].find('\n').map_or(bytes.len(), |n| i + n);
                continue;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                i = scan::block_comment_end(bytes, i, usize::MAX).0;
                continue;
            }
            b if b.is_ascii_whitespace() => {
                i += 1;
                continue;
            }
            b'"' => i = scan::quoted_end(bytes, i),
            b'\'' => i = scan::char_or_lifetime_end(text, i),
            b':' if bytes.get(i + 1) == Some(&b':') => {
                i += 2;
                path_start.get_or_insert(start);
                continue;
            }
            b'!' => {
                i += 1;
                let is_call = matches!(previous_word, "bt" | "bt_file");
                let path = path_start.take();
                if let (true, Some(path)) = (is_call, path) {
                    let open = skip_trivia(bytes, i);
                    if let Some(close) = bytes
                        .get(open)
                        .filter(|b| matches!(b, b'{' | b'(' | b'['))
                        .map(|_| closing(text, open))
                    {
                        let kind = if previous_word == "bt" {
                            Macro::Inline
                        } else {
                            Macro::File
                        };
                        calls.push(Call {
                            kind,
                            path: path..i,
                            body: open + 1..close,
                        });
                        i = (close + 1).min(bytes.len());
                    }
                }
                previous_word = "";
                continue;
            }
            _ if scan::is_word_start(text, i) => {
                let end = scan::word_end(text, i);
                if let Some(after) = literal_after_prefix(text, i, end) {
                    i = after;
                } else {
                    let word = &text[i..end];
                    i = end;
                    // After `::` the word continues the path; else it begins one.
                    if path_start.is_none() || !text[..start].ends_with("::") {
                        path_start = Some(start);
                    }
                    previous_word = word;
                    continue;
                }
            }
            _ => i += text[i..].chars().next().map_or(1, char::len_utf8),
        }
        path_start = None;
        previous_word = "";
    }
    calls
}

/// The offset after the comments and whitespace at `i`.
fn skip_trivia(bytes: &[u8], mut i: usize) -> usize {
    loop {
        if i < bytes.len() && bytes[i].is_ascii_whitespace() {
            i += 1;
        } else if bytes[i..].starts_with(b"//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i..].starts_with(b"/*") {
            i = scan::block_comment_end(bytes, i, usize::MAX).0;
        } else {
            return i;
        }
    }
}

/// The offset of the delimiter that closes the one at `open`, or the end of the text.
fn closing(text: &str, open: usize) -> usize {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = open;
    while i < bytes.len() {
        match bytes[i] {
            b'/' if matches!(bytes.get(i + 1), Some(b'/' | b'*')) => {
                i = skip_trivia(bytes, i);
                continue;
            }
            b'"' => {
                i = scan::quoted_end(bytes, i);
                continue;
            }
            b'\'' => {
                i = scan::char_or_lifetime_end(text, i);
                continue;
            }
            b'{' | b'(' | b'[' => depth += 1,
            b'}' | b')' | b']' => {
                depth -= 1;
                if depth == 0 {
                    return i;
                }
            }
            _ if scan::is_word_start(text, i) => {
                let end = scan::word_end(text, i);
                i = literal_after_prefix(text, i, end).unwrap_or(end);
                continue;
            }
            _ => {}
        }
        i += text[i..].chars().next().map_or(1, char::len_utf8);
    }
    bytes.len()
}

/// When the word at `start..end` is the prefix of a string literal (`r"..."`,
/// `br#"..."#`, `b"..."`, `c"..."`, `b'x'`), the offset after the literal.
fn literal_after_prefix(text: &str, start: usize, end: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let prefix = &text[start..end];
    match prefix {
        "r" | "br" | "cr" => {
            let mut i = end;
            while bytes.get(i) == Some(&b'#') {
                i += 1;
            }
            if bytes.get(i) != Some(&b'"') {
                return None;
            }
            let fence = format!("\"{}", "#".repeat(i - end));
            Some(
                text[i + 1..]
                    .find(&fence)
                    .map_or(bytes.len(), |at| i + 1 + at + fence.len()),
            )
        }
        "b" | "c" if bytes.get(end) == Some(&b'"') => Some(scan::quoted_end(bytes, end)),
        "b" if bytes.get(end) == Some(&b'\'') => Some(scan::quoted_end(bytes, end)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bodies(text: &str) -> Vec<(Macro, &str, &str)> {
        calls(text)
            .into_iter()
            .map(|call| (call.kind, &text[call.path], text[call.body].trim()))
            .collect()
    }

    #[test]
    fn calls_are_found_by_their_last_path_segment() {
        let text = r#"
use bt_runtime::bt;
mod robot {
    bt_runtime::bt! { tree A { a } }
    fn f() { bt::bt!( tree B { b } ); }
}
bt![tree C { c }];
bt_runtime::bt_file!("trees/x.bt");
"#;
        assert_eq!(
            bodies(text),
            [
                (Macro::Inline, "bt_runtime::bt!", "tree A { a }"),
                (Macro::Inline, "bt::bt!", "tree B { b }"),
                (Macro::Inline, "bt!", "tree C { c }"),
                (Macro::File, "bt_runtime::bt_file!", "\"trees/x.bt\""),
            ]
        );
    }

    #[test]
    fn comments_literals_and_definitions_are_not_calls() {
        let text = r####"
// bt! { tree A { a } }
/* bt! { /* nested */ tree B { b } } */
const S: &str = "bt! { tree C { c } }";
const R: &str = r#"bt! { " tree D { d } }"#;
const B: &[u8] = br##"bt!{}"##;
macro_rules! bt { () => {} }
fn f(x: &'static str) -> char { 'b' }
abt! { x }
"####;
        assert_eq!(bodies(text), []);
    }

    #[test]
    fn a_body_ends_at_its_own_closing_delimiter() {
        let text = "bt! { tree A { say(\"}\") /* } */ a } // }\n}\nbt! { tree B { b } }";
        let found = bodies(text);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!(found[0].2, "tree A { say(\"}\") /* } */ a } // }");
        assert_eq!(found[1].2, "tree B { b }");
    }

    #[test]
    fn masking_keeps_offsets_and_lines() {
        let text = "fn é() {}\nbt! {\n  tree A { a }\n}\n";
        let call = &calls(text)[0];
        let masked = masked(text, call.body.clone());
        assert_eq!(masked.len(), text.len());
        assert_eq!(masked.lines().count(), text.lines().count());
        assert_eq!(&masked[call.body.clone()], &text[call.body.clone()]);
        assert!(masked[..call.body.start].trim().is_empty());
    }

    #[test]
    fn file_paths_are_read_from_the_literal() {
        let text = r##"bt_file!("a/b.bt"); bt_file!(r#"c.bt"#); bt_file!("d\n.bt");"##;
        let paths: Vec<Option<&str>> = calls(text).iter().map(|c| c.file_path(text)).collect();
        assert_eq!(paths, [Some("a/b.bt"), Some("c.bt"), None]);
    }
}
