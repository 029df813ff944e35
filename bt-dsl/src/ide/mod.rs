//! What an editor asks about a source, answered as plain functions of the text and a
//! byte offset: [`hover()`], [`definition`], [`references`], [`rename()`],
//! [`symbols()`], [`completions`], [`formatting`] and [`diagnostics`]. Each parses the
//! text; an [`Analysis`] parses one version once and answers several questions about it.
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

pub use complete::{Completion, CompletionKind};
pub use hover::Hover;
pub use index::SymbolKind;
pub use keywords::{KEYWORDS, Keyword, Place, keyword};
pub use navigate::RenameError;
pub use symbols::{OutlineKind, Symbol};

use crate::ast::Span;
use crate::diagnostic::Diagnostic;
use index::Index;

/// One version of a source, parsed once: the names and keywords it writes, for any
/// number of questions about it.
#[derive(Debug, Clone)]
pub struct Analysis {
    index: Index,
}

impl Analysis {
    /// Parses `source`; the items with syntax errors are left out of the answers.
    pub fn new(source: &str) -> Analysis {
        Analysis {
            index: Index::new(source),
        }
    }

    /// The source analysed.
    pub fn source(&self) -> &str {
        &self.index.source
    }

    /// The hover text for byte `offset`: for a leaf (its kind, parameters and doc
    /// comment), a tree (its parameters, root and doc comment), a tree parameter, the
    /// leaves trait, or a keyword (one line of the reference). `None` anywhere else.
    pub fn hover(&self, offset: usize) -> Option<Hover> {
        hover::hover(&self.index, offset)
    }

    /// Where the leaf, tree, tree parameter or leaves trait named at byte `offset` is
    /// declared (its name in the declaration; the first one when it is declared twice).
    pub fn definition(&self, offset: usize) -> Option<Span> {
        navigate::definition(&self.index, offset)
    }

    /// Every place the symbol named at byte `offset` is written, in source order; its
    /// declarations only when `include_declaration`. Empty when no name is there.
    pub fn references(&self, offset: usize, include_declaration: bool) -> Vec<Span> {
        navigate::references(&self.index, offset, include_declaration)
    }

    /// The name at byte `offset` that [`Analysis::rename`] would rename, if there is one.
    pub fn rename_target(&self, offset: usize) -> Option<Span> {
        navigate::rename_target(&self.index, offset)
    }

    /// The edits that rename the symbol named at byte `offset` to `new_name` everywhere
    /// in the source (a tree parameter: in its tree), or why that would break the
    /// source: a name that is not an identifier, a Rust keyword, a keyword of the
    /// language, or one that another leaf, tree or the leaves trait already has (an
    /// action's `halt_` hook included; for a parameter, another of its tree).
    pub fn rename(&self, offset: usize, new_name: &str) -> Result<Vec<Edit>, RenameError> {
        navigate::rename(&self.index, offset, new_name)
    }

    /// The outline: the items in source order, each leaves block with its declarations
    /// inside.
    pub fn symbols(&self) -> Vec<Symbol> {
        symbols::symbols(&self.index)
    }

    /// The completions valid at byte `offset`: item keywords at the top level,
    /// `condition` and `action` in the leaves block, and in a tree the control nodes and
    /// decorators, the declared leaves and the other trees (with their parameters as
    /// snippet stops); in an argument list, the parameters of the tree it is in.
    /// Nothing inside comments and literals.
    pub fn completions(&self, offset: usize) -> Vec<Completion> {
        complete::completions(&self.index, offset)
    }
}

/// [`Analysis::hover`] of `source`.
pub fn hover(source: &str, offset: usize) -> Option<Hover> {
    Analysis::new(source).hover(offset)
}

/// [`Analysis::definition`] of `source`.
pub fn definition(source: &str, offset: usize) -> Option<Span> {
    Analysis::new(source).definition(offset)
}

/// [`Analysis::references`] of `source`.
pub fn references(source: &str, offset: usize, include_declaration: bool) -> Vec<Span> {
    Analysis::new(source).references(offset, include_declaration)
}

/// [`Analysis::rename_target`] of `source`.
pub fn rename_target(source: &str, offset: usize) -> Option<Span> {
    Analysis::new(source).rename_target(offset)
}

/// [`Analysis::rename`] of `source`.
pub fn rename(source: &str, offset: usize, new_name: &str) -> Result<Vec<Edit>, RenameError> {
    Analysis::new(source).rename(offset, new_name)
}

/// [`Analysis::symbols`] of `source`.
pub fn symbols(source: &str) -> Vec<Symbol> {
    Analysis::new(source).symbols()
}

/// [`Analysis::completions`] of `source`.
pub fn completions(source: &str, offset: usize) -> Vec<Completion> {
    Analysis::new(source).completions(offset)
}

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
