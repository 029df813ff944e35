//! The editor functions answer any source at any offset: no panic, no hang, and every
//! span they return lies inside the source on character boundaries (the language
//! server turns them into UTF-16 positions).

use std::ops::Range;
use std::time::{Duration, Instant};

use bt_dsl::ide;
use proptest::prelude::*;

const PICK_AND_PLACE: &str = include_str!("fixtures/valid/pick_and_place.bt");

const VOCABULARY: &[&str] = &[
    "tree",
    "leaves",
    "pub",
    "condition",
    "action",
    "sequence",
    "fallback",
    "parallel",
    "invert",
    "retry",
    "repeat",
    "a",
    "b",
    "é",
    "名前",
    "T",
    "U",
    "x: u8",
    "{",
    "}",
    "(",
    ")",
    "<",
    ">",
    ",",
    ":",
    "*",
    "3",
    "\"s\"",
    "'c'",
    "/*",
    "*/",
    "//",
    "\n",
    " ",
    "🦀",
];

fn check_span(source: &str, span: &Range<usize>, what: &str) {
    assert!(
        span.start <= span.end && span.end <= source.len(),
        "{what} {span:?} outside {source:?}"
    );
    assert!(
        source.is_char_boundary(span.start) && source.is_char_boundary(span.end),
        "{what} {span:?} not on character boundaries of {source:?}"
    );
}

fn check_everything(source: &str, offset: usize) {
    if let Some(hover) = ide::hover(source, offset) {
        check_span(source, &hover.span, "hover");
    }
    if let Some(span) = ide::definition(source, offset) {
        check_span(source, &span, "definition");
    }
    for span in ide::references(source, offset, true) {
        check_span(source, &span, "reference");
    }
    if let Ok(edits) = ide::rename(source, offset, "renamed") {
        let mut text = source.to_owned();
        let mut edits = edits;
        edits.sort_by_key(|e| std::cmp::Reverse(e.span.start));
        for edit in &edits {
            check_span(source, &edit.span, "rename");
            text.replace_range(edit.span.clone(), &edit.text);
        }
    }
    let _ = ide::completions(source, offset);
}

fn check_whole(source: &str) {
    for symbol in ide::symbols(source) {
        check_span(source, &symbol.span, "symbol");
        check_span(source, &symbol.selection, "symbol name");
    }
    if let Ok(Some(edit)) = ide::formatting(source) {
        check_span(source, &edit.span, "formatting");
        let mut text = source.to_owned();
        text.replace_range(edit.span.clone(), &edit.text);
        assert_eq!(Ok(text), bt_dsl::format::format(source));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn token_soup(words in proptest::collection::vec(0..VOCABULARY.len(), 0..60), at in any::<usize>()) {
        let source: String = words.iter().map(|&i| VOCABULARY[i]).collect::<Vec<_>>().join(" ");
        check_everything(&source, at % (source.len() + 2));
        check_whole(&source);
    }

    #[test]
    fn cut_programs(cut in any::<usize>(), at in any::<usize>()) {
        // A program cut anywhere, as while it is typed.
        let mut cut = cut % (PICK_AND_PLACE.len() + 1);
        while !PICK_AND_PLACE.is_char_boundary(cut) {
            cut -= 1;
        }
        let source = &PICK_AND_PLACE[..cut];
        check_everything(source, at % (source.len() + 2));
        check_whole(source);
    }
}

#[test]
fn every_offset_of_a_program() {
    for offset in 0..=PICK_AND_PLACE.len() + 1 {
        check_everything(PICK_AND_PLACE, offset);
    }
    check_whole(PICK_AND_PLACE);
}

#[test]
fn ten_thousand_levels_are_answered_quickly() {
    let deep = format!(
        "leaves L {{ condition a }}\ntree T {{ {}a{} }}",
        "sequence { ".repeat(10_000),
        " }".repeat(10_000)
    );
    let started = Instant::now();
    check_everything(&deep, deep.len() / 2);
    check_everything(&deep, deep.find("a }").unwrap());
    check_whole(&deep);
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
}
