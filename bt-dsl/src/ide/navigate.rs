//! Go to definition, find references and rename: the occurrences of the symbol at a
//! position.

use std::fmt;

use super::Edit;
use super::index::{Index, Occurrence, SymbolKind};
use crate::ast::{LeafKind, Span};
use crate::names;

/// See [`super::Analysis::definition`].
pub(crate) fn definition(index: &Index, offset: usize) -> Option<Span> {
    if let Some(link) = index.import_at(offset) {
        // The file itself: an empty span where its text begins.
        let start = index.sources().files[link.file?].range.start;
        return Some(start..start);
    }
    let occurrence = index.occurrence_at(offset)?;
    let first = index.occurrences_of(occurrence)[0];
    first.declaration.then(|| first.span.clone())
}

/// See [`super::Analysis::references`].
pub(crate) fn references(index: &Index, offset: usize, include_declaration: bool) -> Vec<Span> {
    if let Some(link) = index.import_at(offset) {
        // Every import of that file, in any of the files read.
        return match link.file {
            Some(file) => index
                .loaded
                .imports
                .iter()
                .filter(|other| other.file == Some(file))
                .map(|other| other.import.path_span.clone())
                .collect(),
            None => vec![link.import.path_span.clone()],
        };
    }
    let Some(occurrence) = index.occurrence_at(offset) else {
        return Vec::new();
    };
    let mut spans: Vec<Span> = index
        .occurrences_of(occurrence)
        .into_iter()
        .filter(|o| include_declaration || !o.declaration)
        .map(|o| o.span.clone())
        .collect();
    spans.sort_by_key(|s| s.start);
    spans
}

/// See [`super::Analysis::rename_target`].
pub(crate) fn rename_target(index: &Index, offset: usize) -> Option<Span> {
    index.occurrence_at(offset).map(|o| o.span.clone())
}

/// Why a rename was refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RenameError {
    /// No leaf, tree or leaves trait is named at the position.
    NothingToRename,
    /// The new name is not one name as the language reads it (`r#type`, `a b`, a line
    /// break), or is one that Rust cannot use (`_`).
    NotAnIdentifier(String),
    /// The new name is a Rust keyword, which cannot name a method or a type.
    RustKeyword(String),
    /// The new name is a keyword of the language, or a word that begins an item.
    Reserved(String),
    /// Another symbol already has the new name (or an action's halt hook would).
    Clash {
        /// The new name.
        name: String,
        /// What already has it.
        existing: String,
    },
}

impl fmt::Display for RenameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenameError::NothingToRename => {
                f.write_str("there is no leaf, tree or leaves trait to rename here")
            }
            // Escaped, so that a line break or a control character is seen.
            RenameError::NotAnIdentifier(name) => {
                write!(f, "`{}` is not an identifier", name.escape_debug())
            }
            RenameError::RustKeyword(name) => {
                write!(f, "`{name}` is a Rust keyword and cannot be a name")
            }
            RenameError::Reserved(name) => {
                write!(
                    f,
                    "`{name}` is a keyword of the language and cannot be a name"
                )
            }
            RenameError::Clash { name, existing } => {
                write!(f, "`{name}` is already the name of {existing}")
            }
        }
    }
}

impl std::error::Error for RenameError {}

/// See [`super::Analysis::rename`].
pub(crate) fn rename(
    index: &Index,
    offset: usize,
    new_name: &str,
) -> Result<Vec<Edit>, RenameError> {
    let occurrence = index
        .occurrence_at(offset)
        .ok_or(RenameError::NothingToRename)?;
    if names::RUST_KEYWORDS.contains(&new_name) {
        return Err(RenameError::RustKeyword(new_name.to_owned()));
    }
    // `import` and `assert` begin an item wherever they stand, so a use of that name
    // would end the tree it is in.
    if names::RESERVED.contains(&new_name) || names::ITEM_KEYWORDS.contains(&new_name) {
        return Err(RenameError::Reserved(new_name.to_owned()));
    }
    // The language's own rule, not Rust's: `syn` takes `r#type` and a name with space
    // around it, which the file would read as something else.
    if !crate::parse::is_ident(new_name) || !names::is_rust_identifier(new_name) {
        return Err(RenameError::NotAnIdentifier(new_name.to_owned()));
    }
    let existing = (new_name != occurrence.name)
        .then(|| clash(index, occurrence, new_name))
        .flatten();
    if let Some(existing) = existing {
        return Err(RenameError::Clash {
            name: new_name.to_owned(),
            existing,
        });
    }
    Ok(index
        .occurrences_of(occurrence)
        .into_iter()
        .map(|o| Edit {
            span: o.span.clone(),
            text: new_name.to_owned(),
        })
        .collect())
}

/// The prefixes of the methods an action `x` owns besides `x`: `halt_x` and `start_x`.
const HOOKS: [(&str, &str); 2] = [("halt_", "halt"), ("start_", "start")];

/// What already has `new_name`, described, when renaming the symbol of `renamed` to it
/// would make two things of one name. Leaves, trees and the trait share one namespace
/// (E0106), and an action `x` owns the method names `halt_x` and `start_x` (E0103); a tree's
/// parameters are a namespace of their own.
fn clash(index: &Index, renamed: &Occurrence, new_name: &str) -> Option<String> {
    let (kind, old) = (renamed.kind, renamed.name.as_str());
    let namespace = |o: &Occurrence| match kind {
        SymbolKind::Param => o.kind == SymbolKind::Param && o.owner == renamed.owner,
        _ => o.kind != SymbolKind::Param,
    };
    if let Some(o) = index
        .occurrences
        .iter()
        .find(|o| o.declaration && o.name == new_name && namespace(o))
    {
        return Some(format!("a {} declared here", o.kind.word()));
    }
    let action = |name: &str| {
        index
            .leaf_decls()
            .any(|d| d.kind == LeafKind::Action && d.name.name == name)
    };
    if kind == SymbolKind::Leaf {
        for (prefix, hook) in HOOKS {
            if let Some(hooked) = new_name.strip_prefix(prefix).filter(|n| action(n)) {
                return Some(format!("the {hook} hook of the action `{hooked}`"));
            }
        }
        if action(old) {
            for (prefix, hook) in HOOKS {
                let method = format!("{prefix}{new_name}");
                if index.leaf_decls().any(|d| d.name.name == method) {
                    return Some(format!("a leaf's {hook} hook: `{method}` is declared"));
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::RenameError;
    use crate::ast::Span;
    use crate::ide::{definition, references, rename};

    const SOURCE: &str = "leaves Robot { condition close action reach action halt_grab }\ntree Pick { fallback { close reach } }\ntree Main { sequence { Pick close } }\n";

    fn offset(word: &str, nth: usize) -> usize {
        SOURCE.match_indices(word).nth(nth).unwrap().0
    }

    fn texts(spans: &[Span]) -> Vec<(&str, usize)> {
        spans
            .iter()
            .map(|s| (&SOURCE[s.clone()], s.start))
            .collect()
    }

    #[test]
    fn definition_of_a_leaf_and_a_tree() {
        let close = definition(SOURCE, offset("close", 2) + 2).unwrap();
        assert_eq!(close.start, offset("close", 0));
        let pick = definition(SOURCE, offset("Pick", 1)).unwrap();
        assert_eq!(pick.start, offset("Pick", 0));
        assert_eq!(definition(SOURCE, offset("fallback", 0)), None);
    }

    #[test]
    fn an_unknown_name_has_no_definition_but_its_uses_are_found() {
        let source = "tree A { sequence { nope nope } }";
        assert_eq!(definition(source, 21), None);
        assert_eq!(references(source, 21, true), [20..24, 25..29]);
    }

    #[test]
    fn references_with_and_without_the_declaration() {
        let all = references(SOURCE, offset("close", 0), true);
        assert_eq!(
            texts(&all),
            [
                ("close", offset("close", 0)),
                ("close", offset("close", 1)),
                ("close", offset("close", 2))
            ]
        );
        let uses = references(SOURCE, offset("close", 0), false);
        assert_eq!(uses.len(), 2);
        assert!(references(SOURCE, offset("sequence", 0), true).is_empty());
    }

    #[test]
    fn rename_edits_every_occurrence() {
        let edits = rename(SOURCE, offset("Pick", 0), "Take").unwrap();
        let mut renamed = SOURCE.to_owned();
        for edit in edits.iter().rev() {
            renamed.replace_range(edit.span.clone(), &edit.text);
        }
        let mut sorted = edits.clone();
        sorted.sort_by_key(|e| e.span.start);
        assert_eq!(sorted, edits, "declaration first, then uses in order");
        assert!(renamed.contains("tree Take {") && renamed.contains("{ Take close }"));
        let codes = |s: &str| -> Vec<_> {
            crate::compile(s)
                .diagnostics
                .iter()
                .map(|d| d.code)
                .collect()
        };
        assert_eq!(codes(&renamed), codes(SOURCE));
    }

    #[test]
    fn rename_refuses_what_would_break_the_source() {
        let at = offset("reach", 0);
        assert_eq!(
            rename(SOURCE, at, "move"),
            Err(RenameError::RustKeyword("move".into()))
        );
        assert_eq!(
            rename(SOURCE, at, "retry"),
            Err(RenameError::Reserved("retry".into()))
        );
        assert_eq!(
            rename(SOURCE, at, "two words"),
            Err(RenameError::NotAnIdentifier("two words".into()))
        );
        // Words that begin an item, and names the file would read as something else.
        for word in ["import", "assert"] {
            assert_eq!(
                rename(SOURCE, at, word),
                Err(RenameError::Reserved(word.into()))
            );
        }
        for name in [
            "r#type", "r#grab", "a\nb", "ok\n", " ok", "ok ", "", "_", "1a", "a-b",
        ] {
            assert_eq!(
                rename(SOURCE, at, name),
                Err(RenameError::NotAnIdentifier(name.into())),
                "{name:?}"
            );
        }
        assert_eq!(
            RenameError::NotAnIdentifier("a\nb".into()).to_string(),
            "`a\\nb` is not an identifier"
        );
        // A name the grammar takes beyond ASCII is still a name.
        assert!(rename(SOURCE, at, "grab_é").is_ok());
        assert!(matches!(
            rename(SOURCE, at, "close"),
            Err(RenameError::Clash { .. })
        ));
        assert!(matches!(
            rename(SOURCE, at, "Main"),
            Err(RenameError::Clash { .. })
        ));
        // `grab` would own the method `halt_grab`, which is already a leaf.
        assert!(matches!(
            rename(SOURCE, at, "grab"),
            Err(RenameError::Clash { .. })
        ));
        assert!(matches!(
            rename(SOURCE, offset("close", 0), "halt_reach"),
            Err(RenameError::Clash { .. })
        ));
        assert_eq!(
            rename(SOURCE, offset("{", 0), "x"),
            Err(RenameError::NothingToRename)
        );
        assert_eq!(rename(SOURCE, at, "reach").unwrap().len(), 2);
    }

    #[test]
    fn tree_parameters_are_scoped_to_their_tree() {
        let source = "leaves L { action go(p: u8, q: u8) }\ntree A(x: u8, y: u8) { go(x, 1) }\ntree B(x: u8) { go(x, x) }\ntree Main { sequence { A(1, 2) B(3) } }\n";
        let in_b = source.find("go(x, x)").unwrap() + 3;
        let b_decl = source.find("B(x").unwrap() + 2;
        assert_eq!(definition(source, in_b), Some(b_decl..b_decl + 1));
        assert_eq!(
            references(source, in_b, true),
            [b_decl..b_decl + 1, in_b..in_b + 1, in_b + 3..in_b + 4]
        );
        let edits = rename(source, b_decl, "n").unwrap();
        assert_eq!(edits.len(), 3);
        let mut renamed = source.to_owned();
        for edit in edits.iter().rev() {
            renamed.replace_range(edit.span.clone(), &edit.text);
        }
        assert!(renamed.contains("tree B(n: u8) { go(n, n) }") && renamed.contains("go(x, 1)"));
        let codes = |s: &str| -> Vec<_> {
            crate::compile(s)
                .diagnostics
                .iter()
                .map(|d| (d.code, d.span()))
                .collect()
        };
        assert_eq!(codes(&renamed), codes(source), "{renamed}");
        // `x` to `y` clashes in A, not in B; a parameter may share a leaf's name.
        let a_decl = source.find("A(x").unwrap() + 2;
        assert!(matches!(
            rename(source, a_decl, "y"),
            Err(RenameError::Clash { .. })
        ));
        assert!(rename(source, b_decl, "y").is_ok());
        assert!(rename(source, b_decl, "go").is_ok());
    }
}
