//! What the commands print, each at a size N and at 4N in one run: linear code takes
//! four times as long at 4N. `btc check`'s reports of many warnings on one file (human
//! and JSON), `btc import`'s reports of many siblings on one line, and `btc view`'s
//! page of a large tree and trace. Run with `cargo bench -p bt-dsl --bench output`.

use std::fmt::Write;

use bt_dsl::report::{Reporter, Style};

fn main() {
    divan::main();
}

/// Unused conditions in one leaves block: the issue's 20,000, and a quarter of it.
const UNUSED: &[usize] = &[5_000, 20_000];
/// Sibling leaves on one line of XML, each of its own type without a model (a warning
/// each): a quarter of the issue's 70,000, and the 70,000.
const SIBLINGS: &[usize] = &[17_500, 70_000];
/// Leaves of the viewed tree, with a trace of 300 ticks: the issue's 5,000, and 4x.
const VIEWED: &[usize] = &[5_000, 20_000];

/// A source whose leaves block declares `n` conditions no tree uses: `n` warnings.
fn unused(n: usize) -> String {
    let mut source = String::from("leaves L {\n    action a\n");
    for i in 0..n {
        writeln!(source, "    condition unused_{i}").unwrap();
    }
    source.push_str("}\ntree T { a }\n");
    source
}

/// `btc check`: the diagnostics of the source, each rendered as a report for people.
#[divan::bench(args = UNUSED, sample_count = 3, sample_size = 1)]
fn check_human(bencher: divan::Bencher, n: usize) {
    let source = unused(n);
    bencher.bench(|| {
        let compiled = bt_dsl::compile(divan::black_box(&source));
        assert_eq!(compiled.diagnostics.len(), n);
        let reporter = Reporter::new("unused.bt", &source);
        compiled
            .diagnostics
            .iter()
            .map(|d| reporter.render(d, Style::Plain).len())
            .sum::<usize>()
    });
}

/// `btc check --format json`.
#[divan::bench(args = UNUSED, sample_count = 3, sample_size = 1)]
fn check_json(bencher: divan::Bencher, n: usize) {
    let source = unused(n);
    bencher.bench(|| {
        let compiled = bt_dsl::compile(divan::black_box(&source));
        let reporter = Reporter::new("unused.bt", &source);
        compiled
            .diagnostics
            .iter()
            .map(|d| reporter.render_json(d).len())
            .sum::<usize>()
    });
}

/// `btc import` of `n` sibling leaves on one line, with its reports: each shows a window
/// of the line, not the whole line (5.5 GB of reports at 70,000).
#[divan::bench(args = SIBLINGS, sample_count = 3, sample_size = 1)]
fn import_one_line(bencher: divan::Bencher, n: usize) {
    let mut xml = String::from("<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\"><Sequence>");
    for i in 0..n {
        write!(xml, "<Leaf{i}/>").unwrap();
    }
    xml.push_str("</Sequence></BehaviorTree></root>");
    bencher.bench(|| {
        let imported = bt_dsl::xml::import(divan::black_box(&xml), "Leaves");
        let reporter = Reporter::new("one_line.xml", &xml);
        let bytes: usize = imported
            .diagnostics
            .iter()
            .map(|d| reporter.render(d, Style::Plain).len())
            .sum();
        assert!(
            bytes < 2_000 * imported.diagnostics.len().max(1),
            "{bytes} bytes"
        );
        bytes
    });
}

/// `btc view` of a tree of `n` leaves (in sequences of 10 under one fallback) with a
/// trace of 300 ticks, each ticking every leaf: reading the trace and writing the page.
#[divan::bench(args = VIEWED, sample_count = 3, sample_size = 1)]
fn view_page(bencher: divan::Bencher, n: usize) {
    let mut source = String::from("leaves L {");
    for i in 0..n {
        write!(source, " action a{i}").unwrap();
    }
    source.push_str(" }\ntree T { fallback {");
    for group in 0..n / 10 {
        source.push_str(" sequence {");
        for i in group * 10..group * 10 + 10 {
            write!(source, " a{i}").unwrap();
        }
        source.push_str(" }");
    }
    source.push_str(" } }\n");
    let program = bt_dsl::compile(&source).program.expect("the tree compiles");
    let names: Vec<String> = (0..n).map(|i| format!("\"a{i}\"")).collect();
    let letters = vec!["\"F\""; n].join(",");
    let nodes = "-".repeat(1 + n / 10 + n);
    let mut trace = String::new();
    for tick in 1..=300 {
        writeln!(
            trace,
            r#"{{"tick":{tick},"status":"F","ticked":[{}],"statuses":[{letters}],"halted":[],"nodes":"{nodes}"}}"#,
            names.join(",")
        )
        .unwrap();
    }
    bencher.bench(|| {
        let records = bt_dsl::view::read_trace(divan::black_box(&trace)).expect("a trace");
        assert!(bt_dsl::view::mismatch(&program, 0, &records).is_none());
        bt_dsl::view::page(&program, 0, &source, "wide.bt", &records).len()
    });
}
