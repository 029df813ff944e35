//! Parsing: source text to the spanned [`crate::ast`], with syntax errors collected
//! item by item.

mod build;
pub mod comments;
mod errors;
pub(crate) mod scan;
pub mod split;

use pest::Parser as _;
use pest::error::{ErrorVariant, InputLocation};

use crate::ast::{File, Use};
use crate::diagnostic::{Code, Diagnostic};

mod grammar {
    #![allow(missing_docs)]
    //! The pest parser generated from `grammar.pest`.

    /// The parser of the language's grammar.
    #[derive(pest_derive::Parser)]
    #[grammar = "parse/grammar.pest"]
    pub struct Grammar;
}

use grammar::Grammar;
pub(crate) use grammar::Rule;

/// Whether `text` is one name as the grammar reads it (`ident`), with nothing around it:
/// what a name typed by a user, not parsed from a source, must be before it is written
/// into one (a raw `r#type`, a space or a line break would change what the file says).
#[cfg(feature = "cli")] // for the editor's rename
pub(crate) fn is_ident(text: &str) -> bool {
    Grammar::parse(Rule::ident, text)
        .ok()
        .and_then(|mut pairs| pairs.next())
        .is_some_and(|pair| pair.as_str().len() == text.len())
}

/// How deeply a parameter's type may nest: each `&`, tuple, array and generic argument
/// is one level. Deeper types get [`Code::TooDeep`]. Lower than [`crate::MAX_DEPTH`]
/// because `syn`, which validates types, spends tens of kilobytes of stack per level.
pub const MAX_TYPE_DEPTH: usize = 32;

/// Parses `source`. Items that fail to parse are reported and left out; the others are
/// returned, so later passes can still check them.
pub fn parse(source: &str, max_depth: usize) -> (File, Vec<Diagnostic>) {
    parse_range(source, 0..source.len(), max_depth)
}

/// Parses the part `range` of `source`, as [`parse`] does; spans are offsets into
/// `source`. A source that imports files holds them all, one after the other (see
/// [`crate::sources`]), and each is parsed on its own.
pub fn parse_range(
    source: &str,
    range: std::ops::Range<usize>,
    max_depth: usize,
) -> (File, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let mut file = File::default();
    let base = range.start;
    for mut chunk in split::split(&source[range.clone()], max_depth) {
        chunk.span = chunk.span.start + base..chunk.span.end + base;
        chunk.too_deep_at = chunk.too_deep_at.map(|at| at + base);
        chunk.unclosed_comment = chunk.unclosed_comment.map(|at| at + base);
        let mut span = chunk.span.clone();
        if let Some(at) = chunk.unclosed_comment {
            // The item before the comment, if any, is still parsed and checked.
            span.end = at;
            diagnostics.push(
                Diagnostic::new(
                    Code::Syntax,
                    "this comment is never closed",
                    at..at + 2,
                    "the comment opened here runs to the end of the source",
                )
                .with_help(
                    "close it with `*/` (block comments nest: each `/*` needs its own `*/`)",
                ),
            );
        }
        if !chunk.has_tokens {
            continue;
        }
        let text = &source[span];
        if let Some(at) = chunk.too_deep_at {
            diagnostics.push(too_deep(source, at, max_depth));
            file.unparsed_names.extend(declared_names(text));
            continue;
        }
        match Grammar::parse(Rule::item, text) {
            Ok(mut pairs) => {
                let pair = pairs.next().expect("the item rule yields one pair");
                let mut builder = build::Builder {
                    base: chunk.span.start,
                    max_depth,
                    diagnostics: &mut diagnostics,
                };
                if let Some(item) = builder.item(pair) {
                    file.items.push(item);
                }
            }
            // pest gives up with a custom error when it runs short of stack, which the
            // depth limit above should prevent; should it not, this is still too deep.
            Err(error) if matches!(error.variant, ErrorVariant::CustomError { .. }) => {
                let at = match error.location {
                    InputLocation::Pos(at) | InputLocation::Span((at, _)) => at,
                };
                diagnostics.push(too_deep(source, chunk.span.start + at, max_depth));
                file.unparsed_names.extend(declared_names(text));
            }
            Err(error) => {
                let at = match error.location {
                    InputLocation::Pos(at) | InputLocation::Span((at, _)) => at,
                };
                let gave_up_at_end = split::split(&text[at.min(text.len())..], max_depth)
                    .iter()
                    .all(|rest| !rest.has_tokens);
                diagnostics.push(if gave_up_at_end && !chunk.unclosed_braces.is_empty() {
                    let braces: Vec<usize> =
                        chunk.unclosed_braces.iter().map(|at| at + base).collect();
                    errors::unclosed_brace(
                        source,
                        &braces,
                        chunk.span.start + text.len(),
                        range.end,
                    )
                } else {
                    errors::syntax_error(&error, source, chunk.span.start)
                });
                file.unparsed_names.extend(declared_names(text));
            }
        }
    }
    (file, diagnostics)
}

/// Parses the part `range` of `source` as one use of a leaf or a tree, with its
/// arguments (`GoTo(Place::ShelfA)`); spans are offsets into `source`.
///
/// # Errors
/// The syntax error, when the text is not one use.
pub fn parse_use(source: &str, range: std::ops::Range<usize>) -> Result<Use, Diagnostic> {
    let text = &source[range.clone()];
    match Grammar::parse(Rule::use_only, text) {
        Ok(mut pairs) => {
            let pair = pairs.next().expect("the use_only rule yields one pair");
            let use_ = pair
                .into_inner()
                .find(|p| p.as_rule() == Rule::use_)
                .expect("use_only holds a use");
            let mut diagnostics = Vec::new();
            let builder = build::Builder {
                base: range.start,
                max_depth: crate::MAX_DEPTH,
                diagnostics: &mut diagnostics,
            };
            Ok(builder.use_(use_))
        }
        Err(error) => Err(errors::syntax_error(&error, source, range.start)),
    }
}

/// The names that a chunk which failed to parse seems to declare: each word after
/// `tree`, `condition` or `action`.
fn declared_names(text: &str) -> Vec<String> {
    let words: Vec<&str> = text
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| !w.is_empty())
        .collect();
    words
        .windows(2)
        .filter(|pair| matches!(pair[0], "tree" | "condition" | "action"))
        .map(|pair| pair[1].to_owned())
        .collect()
}

/// [`Code::TooDeep`] at byte `at`, which opens one level too many.
fn too_deep(source: &str, at: usize, max_depth: usize) -> Diagnostic {
    let len = source[at..].chars().next().map_or(0, char::len_utf8);
    let diagnostic = Diagnostic::new(
        Code::TooDeep,
        format!("the source nests more than {max_depth} levels deep"),
        at..at + len,
        "this opens one level too many",
    );
    if source[at..].starts_with('{') {
        diagnostic.with_help("split the tree into smaller trees and use them by name")
    } else {
        diagnostic.with_help(format!(
            "nodes, types, arguments and comments nest at most {max_depth} levels deep"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::parse;
    use crate::ast::{Item, NodeKind};

    const EXAMPLE: &str = r#"
// Leaves are the interface.
pub leaves Manipulator {
    condition object_close
    action approach_object
    action grasp(hand: Hand, speed: f32, names: &'a [Vec<u8>; 3])
}
pub(crate) tree PickAndPlace {
    sequence {
        fallback { object_close approach_object }
        fallback* { invert retry(3) grasp(Hand::Left, -1.5, "a\"b") }
        parallel(2) { grasp(Hand::Right, 2, 'x') object_close approach_object }
    }
}
"#;

    #[test]
    fn the_example_parses() {
        let (file, diagnostics) = parse(EXAMPLE, 256);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        assert_eq!(file.items.len(), 2);
        let Item::Leaves(leaves) = &file.items[0] else {
            panic!("leaves first")
        };
        assert_eq!(leaves.vis.as_ref().unwrap().text, "pub");
        assert_eq!(leaves.decls[2].params[2].ty.text, "&'a [Vec<u8>; 3]");
        let Item::Tree(tree) = &file.items[1] else {
            panic!("tree second")
        };
        assert_eq!(tree.vis.as_ref().unwrap().text, "pub(crate)");
        let NodeKind::Control(root) = &tree.body[0].kind else {
            panic!("control root")
        };
        assert_eq!(root.children.len(), 3);
        let NodeKind::Control(memory) = &root.children[1].kind else {
            panic!()
        };
        assert!(memory.star.is_some());
        let NodeKind::Decorator(invert) = &memory.children[0].kind else {
            panic!()
        };
        let NodeKind::Decorator(retry) = &invert.child.as_ref().unwrap().kind else {
            panic!()
        };
        let NodeKind::Use(grasp) = &retry.child.as_ref().unwrap().kind else {
            panic!()
        };
        let texts: Vec<&str> = grasp
            .args
            .as_ref()
            .unwrap()
            .items
            .iter()
            .map(|a| a.text.as_str())
            .collect();
        assert_eq!(texts, ["Hand::Left", "-1.5", "\"a\\\"b\""]);
        assert_eq!(&EXAMPLE[grasp.name.span.clone()], "grasp");
    }

    #[test]
    fn errors_are_collected_per_item() {
        let (file, diagnostics) = parse(
            "tree A { sequence { a ) } }\ntree B { b }\ntre C { c }",
            256,
        );
        assert_eq!(file.items.len(), 1, "B still parses: {diagnostics:#?}");
        assert_eq!(diagnostics.len(), 2, "{diagnostics:#?}");
        assert!(
            diagnostics[0].message.contains("found `)`"),
            "{}",
            diagnostics[0].message
        );
        assert_eq!(
            diagnostics[1].help.as_deref(),
            Some("did you mean `tree`?"),
            "{}",
            diagnostics[1].message
        );
    }

    #[test]
    fn deep_decorator_chains_are_rejected_not_overflowed() {
        let source = format!("tree A {{ {} a }}", "invert ".repeat(10_000));
        let (file, diagnostics) = parse(&source, 256);
        assert!(file.items.is_empty());
        assert_eq!(diagnostics.len(), 1);
        assert_eq!(diagnostics[0].code, crate::Code::TooDeep);
    }
}
