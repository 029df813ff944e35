//! `compile` must return on any input, valid or not, without panicking, hanging or
//! overflowing the stack, with every diagnostic pointing inside the source; and every
//! diagnostic must render.

use std::time::{Duration, Instant};

use bt_dsl::report::{self, Style};
use bt_dsl::{Code, Compilation, MAX_DEPTH};
use proptest::prelude::*;

const PICK_AND_PLACE: &str = include_str!("fixtures/valid/pick_and_place.bt");
const EVERY_CONSTRUCT: &str = include_str!("fixtures/valid/every_construct.bt");
const PROGRAMS: &[&str] = &[PICK_AND_PLACE, EVERY_CONSTRUCT];

/// Words and punctuation of the language, and some that are close to it.
const VOCABULARY: &[&str] = &[
    "tree",
    "leaves",
    "pub",
    "pub(crate)",
    "pub(in crate::a)",
    "condition",
    "action",
    "sequence",
    "fallback",
    "parallel",
    "invert",
    "force_success",
    "force_failure",
    "retry",
    "repeat",
    "true",
    "false",
    "selector",
    "tre",
    "mut",
    "crate",
    "in",
    "a",
    "b",
    "object_close",
    "A",
    "Tree",
    "Hand::Right",
    "::",
    "_",
    "é",
    "名前",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    "<",
    ">",
    ",",
    ":",
    ";",
    "*",
    "-",
    "&",
    "'a",
    "'",
    "\"",
    "//",
    "/*",
    "*/",
    "\n",
    "0",
    "1",
    "2",
    "-3",
    "0x1F",
    "1.5e3",
    "1u8",
    "99999999999999999999999999999999999999999",
    "\"s\"",
    "\"open",
    "'c'",
    "'\\n'",
    "\"\\q\"",
    "'\\u{110000}'",
    "0x",
    "'😀'",
    "\\",
    "\u{0}",
    "\u{1}",
    "\r",
    "\t",
    "\u{FEFF}",
    "😀",
];

/// Compiles `source` and checks what a caller relies on; returns the compilation.
fn compile_checked(source: &str) -> Compilation {
    let compilation = bt_dsl::compile(source);
    for diagnostic in &compilation.diagnostics {
        for label in &diagnostic.labels {
            let span = &label.span;
            assert!(
                span.start <= span.end && span.end <= source.len(),
                "{:?} {span:?} outside a source of {} bytes",
                diagnostic.code,
                source.len()
            );
            assert!(
                source.is_char_boundary(span.start) && source.is_char_boundary(span.end),
                "{:?} {span:?} is not on char boundaries",
                diagnostic.code
            );
        }
        let plain = report::render(diagnostic, "fuzz.bt", source, Style::Plain);
        assert!(plain.contains(diagnostic.code.as_str()), "{plain}");
        report::render(diagnostic, "fuzz.bt", source, Style::Color);
        let json = report::render_json(diagnostic, "fuzz.bt", source);
        let value: serde_json::Value =
            serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}"));
        assert_eq!(value["code"], diagnostic.code.as_str());
    }
    assert_eq!(compilation.program.is_some(), !compilation.has_errors());
    compilation
}

/// The tokens of a program, roughly: words, literals and single punctuation characters,
/// each with the whitespace before it, so that joining them gives the program back.
fn tokens(source: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut chars = source.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c.is_whitespace() {
            continue;
        }
        if c.is_alphanumeric() || c == '_' {
            while chars
                .peek()
                .is_some_and(|&(_, c)| c.is_alphanumeric() || c == '_')
            {
                chars.next();
            }
        }
        let end = chars.peek().map_or(source.len(), |&(j, _)| j);
        let _ = i;
        out.push(&source[start..end]);
        start = end;
    }
    out
}

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Insert(usize, usize),
    Swap(usize, usize),
    Duplicate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), 0..VOCABULARY.len()).prop_map(|(at, word)| Edit::Insert(at, word)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
        any::<usize>().prop_map(Edit::Duplicate),
    ]
}

fn apply<'a>(pieces: &mut Vec<&'a str>, edit: &Edit, insert: impl Fn(usize) -> &'a str) {
    if pieces.is_empty() {
        return;
    }
    let n = pieces.len();
    match *edit {
        Edit::Delete(at) => {
            pieces.remove(at % n);
        }
        Edit::Insert(at, word) => pieces.insert(at % (n + 1), insert(word)),
        Edit::Swap(a, b) => pieces.swap(a % n, b % n),
        Edit::Duplicate(at) => pieces.insert(at % n, pieces[at % n]),
    }
}

fn chars(source: &str) -> Vec<&str> {
    source
        .char_indices()
        .map(|(i, c)| &source[i..i + c.len_utf8()])
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        compile_checked(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_text(text in "\\PC{0,300}") {
        compile_checked(&text);
    }

    #[test]
    fn token_soup(
        words in proptest::collection::vec((0..VOCABULARY.len(), prop_oneof![Just(""), Just(" ")]), 0..120)
    ) {
        let source: String = words.iter().map(|&(w, sep)| format!("{}{sep}", VOCABULARY[w])).collect();
        compile_checked(&source);
    }

    #[test]
    fn token_soup_in_a_tree(words in proptest::collection::vec(0..VOCABULARY.len(), 0..60)) {
        let body: Vec<&str> = words.iter().map(|&w| VOCABULARY[w]).collect();
        compile_checked(&format!("leaves L {{ action a condition b }}\ntree A {{ {} }}", body.join(" ")));
    }

    #[test]
    fn token_mutations(program in 0..PROGRAMS.len(), edits in proptest::collection::vec(edit(), 1..6)) {
        let mut pieces = tokens(PROGRAMS[program]);
        for edit in &edits {
            apply(&mut pieces, edit, |w| VOCABULARY[w]);
        }
        compile_checked(&pieces.join(" "));
    }

    #[test]
    fn char_mutations(program in 0..PROGRAMS.len(), edits in proptest::collection::vec(edit(), 1..6)) {
        let mut pieces = chars(PROGRAMS[program]);
        for edit in &edits {
            apply(&mut pieces, edit, |w| VOCABULARY[w]);
        }
        compile_checked(&pieces.concat());
    }

    #[test]
    fn byte_mutations(program in 0..PROGRAMS.len(), at in any::<usize>(), byte in any::<u8>(), delete in any::<bool>()) {
        let mut bytes = PROGRAMS[program].as_bytes().to_vec();
        let at = at % bytes.len();
        if delete { bytes.remove(at); } else { bytes.insert(at, byte); }
        compile_checked(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn programs_that_compile_generate_code(program in 0..PROGRAMS.len(), edits in proptest::collection::vec(edit(), 1..4)) {
        let mut pieces = tokens(PROGRAMS[program]);
        for edit in &edits {
            apply(&mut pieces, edit, |w| VOCABULARY[w]);
        }
        let source = pieces.join(" ");
        if let Some(program) = compile_checked(&source).program {
            bt_dsl::codegen::emit(&program, &source);
        }
    }
}

#[test]
fn the_valid_programs_compile() {
    for source in PROGRAMS {
        let compilation = compile_checked(source);
        assert!(
            compilation.diagnostics.is_empty(),
            "{:#?}",
            compilation.diagnostics
        );
        assert!(compilation.program.is_some());
    }
}

#[test]
fn every_truncation() {
    for source in PROGRAMS {
        for (at, _) in source.char_indices() {
            compile_checked(&source[..at]);
            compile_checked(&source[at..]);
        }
    }
}

#[test]
fn the_tokenizer_keeps_the_text() {
    for source in PROGRAMS {
        assert_eq!(tokens(source).concat(), source.trim_end());
        assert!(tokens(source).len() > 50);
    }
}

/// Deep inputs, each with what it must be reported as.
pub fn deep_sources(levels: usize) -> Vec<(&'static str, String)> {
    let leaves = "leaves L { action a }\n";
    vec![
        (
            "braces",
            format!(
                "{leaves}tree A {{ {} a {} }}",
                "sequence { ".repeat(levels),
                "} ".repeat(levels)
            ),
        ),
        (
            "memory braces",
            format!(
                "{leaves}tree A {{ {} a {} }}",
                "fallback* { ".repeat(levels),
                "} ".repeat(levels)
            ),
        ),
        (
            "decorators",
            format!("{leaves}tree A {{ {} a }}", "invert ".repeat(levels)),
        ),
        (
            "counted decorators",
            format!("{leaves}tree A {{ {} a }}", "retry(2) ".repeat(levels)),
        ),
        (
            "mixed",
            format!(
                "{leaves}tree A {{ {} a {} }}",
                "invert parallel(1) { force_success ".repeat(levels / 2),
                "} ".repeat(levels / 2)
            ),
        ),
        (
            "unclosed braces",
            format!("{leaves}tree A {{ {}", "sequence { ".repeat(levels)),
        ),
        (
            "parentheses",
            format!("{leaves}tree A {{ a{} }}", "(".repeat(levels)),
        ),
        (
            "tuple types",
            format!(
                "leaves L {{ action a(x: {}u8{}) }}",
                "(".repeat(levels),
                ")".repeat(levels)
            ),
        ),
        (
            "generic types",
            format!(
                "leaves L {{ action a(x: {}u8{}) }}",
                "Vec<".repeat(levels),
                ">".repeat(levels)
            ),
        ),
        (
            "reference types",
            format!("leaves L {{ action a(x: {}u8) }}", "&".repeat(levels)),
        ),
        (
            "spaced references",
            format!(
                "leaves L {{ action a(x: {}u8) }}",
                "&'a mut ".repeat(levels)
            ),
        ),
        (
            "nested comments",
            format!(
                "{leaves}tree A {{ a }} {}{}",
                "/*".repeat(levels),
                "*/".repeat(levels)
            ),
        ),
        (
            "brackets",
            format!(
                "leaves L {{ action a(x: {}u8{}) }}",
                "[".repeat(levels),
                "]".repeat(levels)
            ),
        ),
    ]
}

fn assert_quick_too_deep(levels: usize) {
    for (what, source) in deep_sources(levels) {
        let started = Instant::now();
        let compilation = compile_checked(&source);
        let elapsed = started.elapsed();
        assert!(
            compilation
                .diagnostics
                .iter()
                .any(|d| d.code == Code::TooDeep),
            "{what}: {:?}",
            compilation
                .diagnostics
                .iter()
                .map(|d| (d.code, &d.message))
                .collect::<Vec<_>>()
        );
        assert!(elapsed < Duration::from_secs(5), "{what} took {elapsed:?}");
    }
}

#[test]
fn ten_thousand_levels_are_too_deep() {
    assert_quick_too_deep(10_000);
}

#[test]
fn one_level_more_than_the_limit_is_too_deep() {
    assert_quick_too_deep(MAX_DEPTH + 1);
}

#[test]
fn the_limit_itself_is_fine() {
    // The tree body is level 1 and the leaf one more, so MAX_DEPTH - 2 sequences fit.
    let levels = MAX_DEPTH - 2;
    let source = format!(
        "leaves L {{ action a }}\ntree A {{ {} a {} }}",
        "sequence { ".repeat(levels),
        "} ".repeat(levels)
    );
    let compilation = compile_checked(&source);
    assert!(!compilation.has_errors(), "{:#?}", compilation.diagnostics);
    let source = format!(
        "leaves L {{ action a }}\ntree A {{ {} a }}",
        "invert ".repeat(levels)
    );
    assert!(!compile_checked(&source).has_errors());
    let levels = bt_dsl::parse::MAX_TYPE_DEPTH;
    for (open, close) in [
        ("(", ",)"),
        ("[", "]"),
        ("Vec<", ">"),
        ("&", ""),
        ("&'a mut ", ""),
    ] {
        let ty = format!("{}u8{}", open.repeat(levels), close.repeat(levels));
        let source = format!("leaves L {{ action a(x: {ty}) }}\ntree A {{ a(X) }}");
        let compilation = compile_checked(&source);
        assert!(
            !compilation
                .diagnostics
                .iter()
                .any(|d| d.code == Code::TooDeep),
            "{open}: {:?}",
            compilation.diagnostics
        );
        let ty = format!("{}u8{}", open.repeat(levels + 1), close.repeat(levels + 1));
        let source = format!("leaves L {{ action a(x: {ty}) }}\ntree A {{ a(X) }}");
        let codes: Vec<Code> = compile_checked(&source)
            .diagnostics
            .iter()
            .map(|d| d.code)
            .collect();
        assert_eq!(codes, [Code::TooDeep], "{open}");
    }
}

/// Subtree uses do not nest in the source, but a tool that inlines them could recurse
/// or grow with every level: a long chain, and a chain that doubles at each tree.
#[test]
fn long_and_doubling_subtree_chains_are_quick() {
    let mut chain = String::from("leaves L { action a }\ntree T0 { a }\n");
    for i in 1..5_000 {
        chain.push_str(&format!("tree T{i} {{ T{} }}\n", i - 1));
    }
    let mut doubling = String::from("leaves L { action a }\ntree T0 { a }\n");
    for i in 1..64 {
        doubling.push_str(&format!(
            "tree T{i} {{ sequence {{ T{0} T{0} }} }}\n",
            i - 1
        ));
    }
    for (what, source) in [("chain", chain), ("doubling", doubling)] {
        let started = Instant::now();
        let compilation = compile_checked(&source);
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "{what} took {:?}",
            started.elapsed()
        );
        // Neither may reach the interpreter or the code generator: one is 5,000 calls
        // deep, the other 2^64 nodes.
        let codes: Vec<Code> = compilation.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::TreeTooLarge], "{what}");
    }
}

/// About a megabyte of valid trees and one of garbage, each checked in well under the
/// time a user would notice (generous here: tests run unoptimised).
#[test]
fn a_megabyte() {
    let mut valid = String::from(PICK_AND_PLACE);
    let mut i = 0;
    while valid.len() < 1 << 20 {
        valid.push_str(&format!(
            "tree Copy{i} {{ sequence {{ PickAndPlace fallback {{ object_close Grasp }} }} }}\n"
        ));
        i += 1;
    }
    let garbage: String = (0..1 << 20)
        .map(|i| VOCABULARY[(i * 7919) % VOCABULARY.len()])
        .take(200_000)
        .collect::<Vec<_>>()
        .join(" ");
    for (what, source) in [("valid", valid), ("garbage", garbage)] {
        let started = Instant::now();
        let compilation = bt_dsl::compile(&source);
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "{what} took {:?}",
            started.elapsed()
        );
        if what == "valid" {
            assert!(
                !compilation.has_errors(),
                "{:#?}",
                &compilation.diagnostics[..1]
            );
        }
    }
}
