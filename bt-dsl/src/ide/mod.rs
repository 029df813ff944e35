//! What an editor asks about a source, answered as plain functions of the text and a
//! byte offset: [`hover()`], [`definition`], [`references`], [`rename()`],
//! [`symbols()`], [`completions`], [`formatting`] and [`diagnostics`].
//!
//! They read the same parse, resolution and formatter as `btc`, and need no protocol:
//! `btc lsp` only maps LSP positions (UTF-16) to byte offsets and back. Every function
//! takes any source and any offset: a source with syntax errors answers from the items
//! that parse, and an offset past the end or inside a character answers nothing rather
//! than panicking.

mod complete;
mod hover;
mod index;
mod keywords;
mod navigate;
mod symbols;

pub use complete::{Completion, CompletionKind, completions};
pub use hover::{Hover, hover};
pub use index::SymbolKind;
pub use keywords::{KEYWORDS, Keyword, Place, keyword};
pub use navigate::{RenameError, definition, references, rename, rename_target};
pub use symbols::{OutlineKind, Symbol, symbols};

use crate::ast::Span;
use crate::diagnostic::Diagnostic;

/// A replacement of one span of the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// The bytes replaced.
    pub span: Span,
    /// What replaces them.
    pub text: String,
}

/// Every error and warning of `source`, as `btc check` reports them.
pub fn diagnostics(source: &str) -> Vec<Diagnostic> {
    crate::compile(source).diagnostics
}

/// The edit that puts `source` in `btc fmt`'s layout: one replacement covering what
/// changes (the common beginning and end are left alone, so the editor keeps its
/// cursor and marks there), `None` when it already is; the syntax errors when it does
/// not parse.
pub fn formatting(source: &str) -> Result<Option<Edit>, Vec<Diagnostic>> {
    let formatted = crate::format::format(source)?;
    if formatted == source {
        return Ok(None);
    }
    let prefix = common_len(source.chars(), formatted.chars());
    let suffix = common_len(
        source[prefix..].chars().rev(),
        formatted[prefix..].chars().rev(),
    );
    Ok(Some(Edit {
        span: prefix..source.len() - suffix,
        text: formatted[prefix..formatted.len() - suffix].to_owned(),
    }))
}

/// How many bytes the characters `a` and `b` have in common from their start.
fn common_len(a: impl Iterator<Item = char>, b: impl Iterator<Item = char>) -> usize {
    let mut len = 0;
    for (x, y) in a.zip(b) {
        if x != y {
            break;
        }
        len += x.len_utf8();
    }
    len
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(source: &str, edit: &Edit) -> String {
        let mut out = source.to_owned();
        out.replace_range(edit.span.clone(), &edit.text);
        out
    }

    #[test]
    fn formatting_replaces_only_what_changes() {
        let source = "leaves L {\n    condition é\n}\n\ntree   T { é }\n// é\n";
        let edit = formatting(source).unwrap().unwrap();
        assert_eq!(apply(source, &edit), crate::format::format(source).unwrap());
        assert_eq!(edit.span.start, source.find("  T").unwrap(), "{edit:?}");
        let formatted = apply(source, &edit);
        assert_eq!(formatting(&formatted), Ok(None));
        assert!(formatting("tree T {").is_err());
    }

    #[test]
    fn formatting_with_repeated_text_at_the_seam() {
        for source in [
            "tree T { a a }",
            "tree T {a}\n\n\n",
            "\n\ntree T { a }\n",
            "tree T { ééé }  ",
        ] {
            let edit = formatting(source).unwrap().unwrap();
            assert_eq!(
                apply(source, &edit),
                crate::format::format(source).unwrap(),
                "{source:?}"
            );
        }
    }

    #[test]
    fn every_function_takes_any_offset() {
        let source = "leaves L { condition é }\ntree T { sequence { é T(1) } }\ntree {";
        for offset in 0..source.len() + 3 {
            let _ = hover(source, offset);
            let _ = definition(source, offset);
            let _ = references(source, offset, true);
            let _ = rename(source, offset, "x");
            let _ = completions(source, offset);
        }
        assert_eq!(symbols(source).len(), 2);
        assert!(!diagnostics(source).is_empty());
    }
}
