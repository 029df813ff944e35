//! Formatting as edits: the whole source, or the items a range touches, in `btc fmt`'s
//! layout.

use super::Edit;
use crate::ast::{Item, Span};
use crate::diagnostic::Diagnostic;

/// The edit that puts `source` in `btc fmt`'s layout: one replacement covering what
/// changes (the common beginning and end are left alone, so the editor keeps its
/// cursor and marks there), `None` when it already is; the syntax errors when it does
/// not parse.
pub fn formatting(source: &str) -> Result<Option<Edit>, Vec<Diagnostic>> {
    let formatted = crate::format::format(source)?;
    Ok(minimal_edit(source, 0, &formatted))
}

/// The edit that puts the items `range` touches in `btc fmt`'s layout, as
/// [`formatting`] does for the whole source: from the first of them to the last, the
/// comments between them included; the text around them is left as it is. An empty
/// range touches the item it is in. `None` when they already are in that layout, or
/// the range touches no item; the syntax errors when a broken item stands among them or
/// the range touches nothing but broken text (the items around may have some).
pub fn range_formatting(source: &str, range: Span) -> Result<Option<Edit>, Vec<Diagnostic>> {
    let (file, diagnostics) = crate::parse::parse(source, crate::MAX_DEPTH);
    let touched: Vec<Span> = file
        .items
        .iter()
        .map(item_span)
        .filter(|span| overlaps(span, &range))
        .collect();
    let (Some(first), Some(last)) = (touched.first(), touched.last()) else {
        // Nothing that parses: the range is between items, or in a broken one, whose
        // errors may be reported where the next item begins.
        let chunks = crate::parse::split::split(source, crate::MAX_DEPTH);
        let broken: Vec<&Span> = chunks
            .iter()
            .filter(|c| c.has_tokens && overlaps(&c.span, &range))
            .filter(|c| {
                !file
                    .items
                    .iter()
                    .any(|i| c.span.contains(&item_span(i).start))
            })
            .map(|c| &c.span)
            .collect();
        let errors: Vec<Diagnostic> = diagnostics
            .into_iter()
            .filter(|d| {
                let at = d.span().start;
                d.is_error() && broken.iter().any(|c| c.start <= at && at <= c.end)
            })
            .collect();
        return if errors.is_empty() {
            Ok(None)
        } else {
            Err(errors)
        };
    };
    let region = first.start..last.end;
    // Fails when a broken item stands between two touched ones.
    let ending = crate::format::line_ending(source);
    let formatted =
        crate::format::format_with_ending(&source[region.clone()], ending).map_err(|errors| {
            errors
                .into_iter()
                .map(|mut error| {
                    for label in &mut error.labels {
                        label.span = label.span.start + region.start..label.span.end + region.start;
                    }
                    error
                })
                .collect::<Vec<_>>()
        })?;
    // The formatter ends a source with a newline; the text after the last item is not
    // replaced, so neither is the end of its line.
    let formatted = formatted.strip_suffix(ending).unwrap_or(&formatted);
    Ok(minimal_edit(
        &source[region.clone()],
        region.start,
        formatted,
    ))
}

/// Whether `span` and `range` share a byte, or (an empty range, a cursor) `span`
/// holds the position.
fn overlaps(span: &Span, range: &Span) -> bool {
    if range.is_empty() {
        span.start <= range.start && range.start <= span.end
    } else {
        span.start < range.end && range.start < span.end.max(span.start + 1)
    }
}

/// Where an item is written, its visibility included.
fn item_span(item: &Item) -> Span {
    let (vis, span) = match item {
        Item::Leaves(block) => (&block.vis, &block.span),
        Item::Tree(tree) => (&tree.vis, &tree.span),
        Item::Assert(assert) => (&None, &assert.span),
        Item::Import(import) => (&None, &import.span),
    };
    let start = vis
        .as_ref()
        .map_or(span.start, |v| v.span.start.min(span.start));
    start..span.end
}

/// The one replacement that turns `old` (which begins at byte `at` of the source)
/// into `new`, leaving their common beginning and end alone; `None` when they are the
/// same.
fn minimal_edit(old: &str, at: usize, new: &str) -> Option<Edit> {
    if old == new {
        return None;
    }
    let prefix = common_len(old.chars(), new.chars());
    let suffix = common_len(old[prefix..].chars().rev(), new[prefix..].chars().rev());
    Some(Edit {
        span: at + prefix..at + old.len() - suffix,
        text: new[prefix..new.len() - suffix].to_owned(),
    })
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
    fn crlf_sources_keep_their_line_endings() {
        let source = "leaves L {\r\n    action a\r\n}\r\n\r\ntree A { sequence { a a } }\r\n\r\ntree B {a}\r\n";
        let whole = apply(source, &formatting(source).unwrap().unwrap());
        assert_eq!(whole, crate::format::format(source).unwrap());
        assert!(!whole.replace("\r\n", "").contains('\n'), "{whole:?}");
        // A one-line item whose formatted form has several lines, in a CRLF file.
        let at = source.find("tree A").unwrap();
        let edit = range_formatting(source, at..at).unwrap().unwrap();
        let part = apply(source, &edit);
        assert!(part.contains("tree A {\r\n    sequence {\r\n"), "{part:?}");
        assert!(!part.replace("\r\n", "").contains('\n'), "{part:?}");
        assert!(part.ends_with("tree B {a}\r\n"), "{part:?}");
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

    const MESSY: &str = "leaves L { condition c action a(x: u8) }\n\n// The first.\ntree   A { sequence { c a(1) } }\n\ntree B {fallback{c /* é */ a(2)}}   // after B\n\npub   tree C { a(3) }\n";

    fn range(needle: &str, len: usize) -> Span {
        let start = MESSY.find(needle).unwrap();
        start..start + len
    }

    #[test]
    fn range_formatting_lays_out_the_items_touched_and_nothing_else() {
        let formatted = crate::format::format(MESSY).unwrap();
        // A cursor inside `B`: only `B` changes, as `btc fmt` lays it out.
        let edit = range_formatting(MESSY, range("fallback", 0))
            .unwrap()
            .unwrap();
        let after = apply(MESSY, &edit);
        let b = "tree B {\n    fallback {\n        c /* é */\n        a(2)\n    }\n}";
        assert!(formatted.contains(b), "{formatted}");
        assert!(after.contains(&format!("{b}   // after B\n")), "{after}");
        assert!(
            after.contains("tree   A { sequence { c a(1) } }") && after.contains("pub   tree C")
        );
        // A selection from inside `A` to inside `B`: both, and what is between them.
        let start = MESSY.find("sequence").unwrap();
        let end = MESSY.find("/* é").unwrap();
        let edit = range_formatting(MESSY, start..end).unwrap().unwrap();
        let after = apply(MESSY, &edit);
        assert!(
            after.contains("tree A {\n    sequence {") && after.contains(b),
            "{after}"
        );
        assert!(after.contains("leaves L { condition c") && after.contains("pub   tree C"));
        // Every item one after another gives what `btc fmt` gives, up to the spaces
        // around the items, which no range touches.
        let mut all = MESSY.to_owned();
        for needle in ["leaves", "tree   A", "tree B", "pub   tree"] {
            let at = all.find(needle).unwrap() + 1;
            if let Some(edit) = range_formatting(&all, at..at).unwrap() {
                all = apply(&all, &edit);
            }
        }
        assert_eq!(crate::format::format(&all).unwrap(), formatted);
        assert_eq!(all.replace("   // after", " // after"), formatted, "{all}");
    }

    #[test]
    fn range_formatting_of_what_is_formatted_or_between_items() {
        let formatted = crate::format::format(MESSY).unwrap();
        for at in 0..formatted.len() {
            if formatted.is_char_boundary(at) {
                assert_eq!(range_formatting(&formatted, at..at), Ok(None), "{at}");
            }
        }
        // A selection ending where the next item begins does not touch it.
        let a = MESSY.find("// The first").unwrap();
        let edit = range_formatting(MESSY, 0..a).unwrap().unwrap();
        assert!(edit.span.end < a, "{edit:?}");
        let after = apply(MESSY, &edit);
        assert!(
            after.starts_with("leaves L {\n    condition c\n"),
            "{after}"
        );
        assert!(after.contains("\n\n// The first.\ntree   A {"), "{after}");
    }

    #[test]
    fn range_formatting_refuses_only_the_broken_items_it_touches() {
        let source = "tree   A { a }\ntree B { sequence { b }\ntree   C { c }\n";
        let c = source.find("c }").unwrap();
        let edit = range_formatting(source, c..c).unwrap().unwrap();
        assert!(apply(source, &edit).ends_with("tree C {\n    c\n}\n"));
        let b = source.find("b }").unwrap();
        assert!(range_formatting(source, b..b).is_err());
        // `A` to `C` holds the broken `B`: refused, with the error where it is.
        let errors = range_formatting(source, 0..source.len()).unwrap_err();
        assert!(
            errors[0].span().start > source.find("tree B").unwrap(),
            "{errors:?}"
        );
        assert_eq!(range_formatting(source, 999..999), Ok(None));
    }
}
