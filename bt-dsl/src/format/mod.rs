//! The canonical layout of a source: what `btc fmt` writes.
//!
//! [`format()`] needs only a source that parses: names, counts and arguments are not
//! checked, so a file with an unknown leaf can still be formatted. The AST has no
//! comments; they are recovered from the text between the tokens that are printed
//! (see [`comments`]), and each is written out exactly once, in source order.
//!
//! The layout (`bt-dsl/docs/tools.md` has examples):
//! - 4 spaces of indentation; lines aim at [`WIDTH`] columns.
//! - Items in source order, one blank line between them; one declaration per line in
//!   a leaves block; a tree's body on its own lines.
//! - A control node is written on one line, `fallback { object_close approach_object }`,
//!   when every child is a leaf or subtree use, the node is not a tree's root (through
//!   its decorators), and the line fits; otherwise `sequence {`, one child per line,
//!   and `}` on a line of its own.
//! - Tokens are glued the Rust way: `sequence*`, `parallel(2)`, `retry(3) child`,
//!   `grasp(Hand::Left, -5)`, `hand: Hand`, types as `Vec<u8>` and `&'a str`, `pub(crate)`.
//!   An argument or parameter list that does not fit (or holds a line comment) is
//!   written one element per line, each followed by a comma.
//! - Comments stay where they were relative to the tokens: a comment that followed a
//!   token on its line still does, one on a line of its own still is (a blank line
//!   before it is kept); a line comment always ends its line. Single blank lines
//!   between declarations and between children are kept; longer runs are collapsed.
//! - A type, visibility or argument with a comment inside it is written as it was.
//! - The output ends with one newline (an empty source stays empty). Lines end as the
//!   source's first line does, CRLF or LF.

pub use crate::parse::comments;
mod printer;

use crate::diagnostic::Diagnostic;

/// The column that lines should not pass.
pub const WIDTH: usize = 80;

/// `source` in the canonical layout, or the syntax errors that keep it from parsing.
///
/// Formatting is idempotent (`format(format(x)) == format(x)`), keeps every comment,
/// and never changes what the source compiles to.
pub fn format(source: &str) -> Result<String, Vec<Diagnostic>> {
    format_with_ending(source, line_ending(source))
}

/// The line ending of `source`: that of its first line, `"\r\n"` or `"\n"`. Lines keep
/// it, so a file checked out with CRLF endings is not rewritten on every line.
pub fn line_ending(source: &str) -> &'static str {
    match source.find('\n') {
        Some(at) if source[..at].ends_with('\r') => "\r\n",
        _ => "\n",
    }
}

/// [`format()`], every line ending with `ending` (see [`line_ending`]): for a part of
/// a source, whose lines end as the whole source's do.
pub fn format_with_ending(source: &str, ending: &str) -> Result<String, Vec<Diagnostic>> {
    let (file, diagnostics) = crate::parse::parse(source, crate::MAX_DEPTH);
    let errors: Vec<Diagnostic> = diagnostics
        .into_iter()
        .filter(Diagnostic::is_error)
        .collect();
    if !errors.is_empty() {
        return Err(errors);
    }
    // A byte-order mark is kept: whoever wrote it may have a tool that needs it.
    let bom = if source.starts_with(crate::parse::split::BOM) {
        crate::parse::split::BOM
    } else {
        ""
    };
    let printed = printer::print(source, &file);
    let printed = match ending {
        "\n" => printed,
        // Comments are printed as written, with the source's endings in them.
        _ => printed.replace("\r\n", "\n").replace('\n', ending),
    };
    Ok(format!("{bom}{printed}"))
}
