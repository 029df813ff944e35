//! Cutting a source into items before parsing, so that one broken item does not hide
//! the others, and measuring how deeply each item nests before pest (which recurses)
//! sees it.
//!
//! `tree`, `leaves`, `assert` and `pub` can only begin an item, so each of them (outside comments
//! and literals) starts a new chunk, whatever the braces around it: an unclosed brace
//! costs the one item it is in.

use super::scan;
use crate::ast::Span;

/// The UTF-8 byte-order mark, which some editors put at the start of a file.
pub const BOM: &str = "\u{FEFF}";

/// A run of the source that should hold exactly one item.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chunk {
    /// The byte range of the chunk.
    pub span: Span,
    /// The deepest nesting of `{`, `(`, `[`, `<`, `&` and `/*` in the chunk.
    pub depth: usize,
    /// Where nesting first went deeper than the limit given to [`split`].
    pub too_deep_at: Option<usize>,
    /// Whether the chunk holds any token at all (a chunk of only comments does not).
    pub has_tokens: bool,
    /// Where a block comment begins that is never closed: it runs to the end of the
    /// source, so this is the last chunk, and the grammar would see no item at all.
    pub unclosed_comment: Option<usize>,
    /// The `{`s of the chunk that no `}` closes, in source order (see [`Braces`]).
    pub unclosed_braces: Vec<usize>,
}

impl Chunk {
    fn at(start: usize) -> Self {
        Chunk {
            span: start..start,
            depth: 0,
            too_deep_at: None,
            has_tokens: false,
            unclosed_comment: None,
            unclosed_braces: Vec::new(),
        }
    }
}

/// Which `{` a missing `}` leaves open. Counting alone blames the outermost brace
/// (`tree A {`) whichever inner `}` is missing; people indent, so a `}` that begins its
/// line closes the open `{` of a line indented as much, and the `{`s opened inside that
/// one and not yet closed are the ones never closed. A `}` with no such `{`, or after
/// other tokens on its line, closes the innermost open `{`, as the grammar does.
#[derive(Default)]
struct Braces {
    /// The open `{`s: offset and the indentation of their line.
    open: Vec<(usize, usize)>,
    /// The `{`s found never closed so far.
    unclosed: Vec<usize>,
    /// Where the current line starts.
    line_start: usize,
    /// Where the first token of the current line starts, once there is one.
    first_token: Option<usize>,
}

impl Braces {
    /// Notes that a token starts at `at`.
    fn token(&mut self, at: usize) {
        self.first_token.get_or_insert(at);
    }

    /// Notes that the source from `from` to `to` was passed over (a comment, a literal,
    /// whitespace): lines may have begun in it.
    fn passed(&mut self, bytes: &[u8], from: usize, to: usize) {
        if let Some(newline) = bytes[from..to].iter().rposition(|&b| b == b'\n') {
            self.line_start = from + newline + 1;
            self.first_token = None;
        }
    }

    /// Notes that a byte-order mark ends at `at`: it does not indent the line.
    fn passed_mark(&mut self, at: usize) {
        if self.first_token.is_none() {
            self.line_start = at;
        }
    }

    fn indent(&self) -> usize {
        self.first_token.unwrap_or(self.line_start) - self.line_start
    }

    fn open(&mut self, at: usize) {
        self.open.push((at, self.indent()));
    }

    fn close(&mut self, at: usize) {
        let indent = at - self.line_start;
        let matching = (self.first_token == Some(at))
            .then(|| self.open.iter().rposition(|&(_, i)| i == indent))
            .flatten();
        let keep = matching.unwrap_or(self.open.len().saturating_sub(1));
        self.unclosed
            .extend(self.open.drain(keep..).skip(1).map(|(at, _)| at));
        self.open.truncate(keep);
    }

    /// The `{`s never closed in the chunk that ends now, in source order.
    fn finish(&mut self) -> Vec<usize> {
        let mut unclosed: Vec<usize> = self.unclosed.drain(..).collect();
        unclosed.extend(self.open.drain(..).map(|(at, _)| at));
        unclosed.sort_unstable();
        unclosed
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Vis {
    /// The chunk so far holds nothing but a visibility: `pub` or `pub(...)` complete.
    Complete,
    /// Inside the parentheses of `pub(...)`, at this depth.
    Open(usize),
    /// Anything else.
    No,
}

/// Splits `source` into chunks; nesting deeper than `max_depth` is flagged.
pub fn split(source: &str, max_depth: usize) -> Vec<Chunk> {
    let bytes = source.as_bytes();
    let mut chunks = Vec::new();
    let mut current = Chunk::at(0);
    let mut open_braces = Braces::default();
    let mut depth = 0usize;
    let mut vis = Vis::No;
    // Set when a `}` closes the outermost brace: the item is complete, and whatever
    // follows is the next one, even if it does not begin with a keyword.
    let mut item_closed = false;
    let mut braces = 0usize;
    // `&` nests a type one level deeper until the type ends; `&&&&u8` recurses in the
    // grammar (and in `syn`) like `((((u8))))` does.
    let mut refs = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        let start = i;
        if item_closed
            && !b.is_ascii_whitespace()
            && !bytes[i..].starts_with(b"//")
            && !bytes[i..].starts_with(b"/*")
            && !bytes[i..].starts_with(BOM.as_bytes())
        {
            item_closed = false;
            current.span.end = start;
            current.unclosed_braces = open_braces.finish();
            chunks.push(current);
            current = Chunk::at(start);
            depth = 0;
            braces = 0;
        }
        match b {
            b' ' | b'\t' | b'\r' | b'\n' => {
                i += 1;
                open_braces.passed(bytes, start, i);
                continue;
            }
            // A byte-order mark is whitespace to the grammar, wherever it stands.
            0xEF if bytes[i..].starts_with(BOM.as_bytes()) => {
                i += BOM.len();
                open_braces.passed_mark(i);
                continue;
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let (end, levels) =
                    scan::block_comment_end(bytes, i, max_depth.saturating_sub(depth));
                if let Some(at) = levels.too_deep_at {
                    current.too_deep_at.get_or_insert(at);
                }
                current.depth = current.depth.max(depth + levels.deepest);
                if !levels.closed {
                    current.unclosed_comment = Some(i);
                }
                i = end;
                open_braces.passed(bytes, start, i);
                continue;
            }
            b'"' => {
                open_braces.token(start);
                i = scan::quoted_end(bytes, i);
                open_braces.passed(bytes, start, i);
            }
            b'\'' => {
                open_braces.token(start);
                i = scan::char_or_lifetime_end(source, i);
                open_braces.passed(bytes, start, i);
            }
            b'{' | b'(' | b'[' | b'<' => {
                open_braces.token(start);
                if b == b'{' {
                    open_braces.open(start);
                }
                braces += usize::from(b == b'{');
                refs = if b == b'{' { 0 } else { refs };
                depth += 1;
                current.depth = current.depth.max(depth);
                if depth > max_depth && current.too_deep_at.is_none() {
                    current.too_deep_at = Some(i);
                }
                i += 1;
            }
            b'&' => {
                open_braces.token(start);
                refs += 1;
                current.depth = current.depth.max(depth + refs);
                if depth + refs > max_depth && current.too_deep_at.is_none() {
                    current.too_deep_at = Some(i);
                }
                i += 1;
            }
            b',' | b';' => {
                open_braces.token(start);
                refs = 0;
                i += 1;
            }
            b'}' | b')' | b']' | b'>' => {
                refs = 0;
                open_braces.token(start);
                if b == b'}' {
                    open_braces.close(start);
                    item_closed = braces == 1;
                    braces = braces.saturating_sub(1);
                }
                depth = depth.saturating_sub(1);
                i += 1;
            }
            _ if scan::is_word_start(source, i) => {
                open_braces.token(start);
                i = scan::word_end(source, i);
                let word = &source[start..i];
                let begins_item = match word {
                    "pub" => true,
                    "tree" | "leaves" => vis != Vis::Complete,
                    "assert" => true,
                    "import" => true,
                    _ => false,
                };
                if begins_item {
                    let unclosed = open_braces.finish();
                    if current.has_tokens {
                        current.span.end = start;
                        current.unclosed_braces = unclosed;
                        chunks.push(current);
                    }
                    current = Chunk::at(start);
                    depth = 0;
                    braces = 0;
                    item_closed = false;
                }
                current.has_tokens = true;
                vis = match (word, vis) {
                    ("pub", _) => Vis::Complete,
                    (_, Vis::Open(d)) => Vis::Open(d),
                    _ => Vis::No,
                };
                continue;
            }
            _ => {
                open_braces.token(start);
                i += source[i..].chars().next().map_or(1, char::len_utf8);
            }
        }
        current.has_tokens = true;
        vis = match (b, vis) {
            (b'(', Vis::Complete) => Vis::Open(depth),
            (b')', Vis::Open(d)) if depth + 1 == d => Vis::Complete,
            (_, Vis::Open(d)) => Vis::Open(d),
            _ => Vis::No,
        };
    }
    current.span.end = source.len();
    current.unclosed_braces = open_braces.finish();
    if current.has_tokens || current.unclosed_comment.is_some() || chunks.is_empty() {
        chunks.push(current);
    }
    chunks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(source: &str) -> Vec<&str> {
        split(source, 64)
            .into_iter()
            .map(|c| source[c.span].trim())
            .collect()
    }

    #[test]
    fn each_item_is_a_chunk() {
        let source = "leaves L { action a }\npub(crate) tree A { a }\n// c\npub tree B { a }";
        assert_eq!(
            texts(source),
            [
                "leaves L { action a }",
                "pub(crate) tree A { a }\n// c",
                "pub tree B { a }"
            ]
        );
    }

    #[test]
    fn an_unclosed_brace_costs_one_item() {
        assert_eq!(
            texts("tree A { sequence { a }\ntree B { b }"),
            ["tree A { sequence { a }", "tree B { b }"]
        );
    }

    #[test]
    fn the_brace_never_closed_is_found_by_indentation() {
        fn unclosed(source: &str) -> Vec<&str> {
            split(source, 64)[0]
                .unclosed_braces
                .iter()
                .map(|&at| source[..at].split_whitespace().last().unwrap_or_default())
                .collect()
        }
        // The `}` under `tree` closes the tree's `{`: the sequence's is never closed.
        let source = "tree A {\n    sequence {\n        a\n}\ntree B { b }";
        assert_eq!(unclosed(source), ["sequence"]);
        // On one line, counting decides: the outermost stays open.
        assert_eq!(unclosed("tree A { sequence { a }"), ["A"]);
        assert_eq!(unclosed("tree A { sequence { a"), ["A", "sequence"]);
        // Comments, strings and a byte-order mark do not shift the lines.
        let source = "\u{FEFF}tree A { /* {\n */ say(\"{\n\")\n    fallback {\n  a\n}";
        assert_eq!(unclosed(source), ["fallback"]);
        for closed in [
            "tree A {\n    sequence {\n        a\n    }\n}",
            "tree A { sequence { a }\n}",
            "tree A {\n  sequence { a\n  b }\n}",
        ] {
            assert_eq!(unclosed(closed), Vec::<&str>::new(), "{closed}");
        }
    }

    #[test]
    fn keywords_in_comments_and_strings_do_not_split() {
        assert_eq!(
            texts("tree A { say(\"tree\") /* tree */ }"),
            ["tree A { say(\"tree\") /* tree */ }"]
        );
    }

    #[test]
    fn a_byte_order_mark_is_whitespace() {
        assert_eq!(texts("\u{FEFF}tree A { a }"), ["tree A { a }"]);
        assert!(split("\u{FEFF}", 64).iter().all(|chunk| !chunk.has_tokens));
    }

    #[test]
    fn an_unclosed_comment_is_flagged_wherever_it_stands() {
        for (source, at) in [("/* x\ntree A { a }", 0), ("tree A { a } /* /* */", 13)] {
            let chunks = split(source, 64);
            assert_eq!(
                chunks.last().unwrap().unclosed_comment,
                Some(at),
                "{source}"
            );
        }
        assert_eq!(split("/* */ tree A { a }", 64)[0].unclosed_comment, None);
    }

    #[test]
    fn leading_junk_is_its_own_chunk() {
        assert_eq!(texts("junk } tree A { a }"), ["junk }", "tree A { a }"]);
    }

    #[test]
    fn deep_nesting_is_flagged() {
        let source = format!("tree A {}{}", "{".repeat(100), "}".repeat(100));
        let chunks = split(&source, 64);
        assert_eq!(chunks[0].too_deep_at, Some(7 + 64));
        assert_eq!(chunks[0].depth, 100);
    }

    #[test]
    fn generics_references_and_comments_nest_too() {
        let generics = format!(
            "leaves L {{ action a(x: {}u8{}) }}",
            "Vec<".repeat(100),
            ">".repeat(100)
        );
        assert!(split(&generics, 64)[0].too_deep_at.is_some());
        let refs = format!("leaves L {{ action a(x: {}u8) }}", "&'a mut ".repeat(100));
        assert!(split(&refs, 64)[0].too_deep_at.is_some());
        let comments = format!("tree A {{ a {}{} }}", "/*".repeat(100), "*/".repeat(100));
        assert_eq!(split(&comments, 64)[0].too_deep_at, Some(11 + 2 * 63));
        let siblings = format!("leaves L {{ action a(x: ({}) ) }}", "&u8, ".repeat(100));
        assert_eq!(split(&siblings, 64)[0].too_deep_at, None);
    }
}
