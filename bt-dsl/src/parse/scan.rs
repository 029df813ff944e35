//! Skipping what the grammar reads as one token or comment, without parsing: what the
//! item splitter and the formatter's comment finder both need.

/// How deeply a block comment nests.
pub(crate) struct CommentLevels {
    /// The deepest nesting reached.
    pub deepest: usize,
    /// Where nesting first went deeper than allowed.
    pub too_deep_at: Option<usize>,
    /// Whether the comment ends before the source does.
    pub closed: bool,
}

/// The end of the (nested) block comment that starts at `i`, and how deeply it nests;
/// the grammar reads nested comments recursively, so nesting deeper than `max_levels`
/// is flagged like nested braces.
pub(crate) fn block_comment_end(
    bytes: &[u8],
    mut i: usize,
    max_levels: usize,
) -> (usize, CommentLevels) {
    let mut level = 0usize;
    let mut levels = CommentLevels {
        deepest: 0,
        too_deep_at: None,
        closed: false,
    };
    while i < bytes.len() {
        if bytes[i..].starts_with(b"/*") {
            level += 1;
            levels.deepest = levels.deepest.max(level);
            if level > max_levels && levels.too_deep_at.is_none() {
                levels.too_deep_at = Some(i);
            }
            i += 2;
        } else if bytes[i..].starts_with(b"*/") {
            level -= 1;
            i += 2;
            if level == 0 {
                levels.closed = true;
                return (i, levels);
            }
        } else {
            i += 1;
        }
    }
    (bytes.len(), levels)
}

/// The end of the string or character literal whose opening quote is at `i`.
pub(crate) fn quoted_end(bytes: &[u8], mut i: usize) -> usize {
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

/// A character literal is a quote, one character or an escape, and a quote (`'a'`,
/// `'\n'`, `'\u{1F600}'`); any other quote begins a lifetime (`&'a str`, `<'a, 'b>`).
pub(crate) fn char_or_lifetime_end(source: &str, i: usize) -> usize {
    let mut chars = source[i + 1..].chars();
    match chars.next() {
        Some('\\') => quoted_end(source.as_bytes(), i),
        Some(c) if chars.next() == Some('\'') => i + 1 + c.len_utf8() + 1,
        _ => i + 1,
    }
}

/// Whether a word (a name or keyword) starts at `i`.
pub(crate) fn is_word_start(source: &str, i: usize) -> bool {
    source[i..]
        .chars()
        .next()
        .is_some_and(|c| c == '_' || c.is_alphabetic())
}

/// The end of the word that starts at `i`.
pub(crate) fn word_end(source: &str, i: usize) -> usize {
    source[i..]
        .char_indices()
        .find(|&(_, c)| !(c == '_' || c.is_alphanumeric()))
        .map_or(source.len(), |(j, _)| i + j)
}
