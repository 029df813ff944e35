//! How long `btc verify` takes: exploring every state, deciding each property and
//! finding the uses never ticked, on trees of 10, 50 and 200 leaves and on the examples.
//! Each time is the best of five runs, in one process, after one run to warm up.
//!
//! `cargo run --release -p bt-tests --example verify_times`

use std::time::{Duration, Instant};

use bt_dsl::explore::{Limits, verify};

fn best_of_five(program: &bt_dsl::ir::Program, tree: usize) -> (Duration, usize) {
    let states = verify::verify(program, tree, Limits::default())
        .expect("within the limits")
        .exploration
        .states
        .len();
    let best = (0..5)
        .map(|_| {
            let start = Instant::now();
            let report =
                verify::verify(program, tree, Limits::default()).expect("within the limits");
            std::hint::black_box(report.all_hold());
            start.elapsed()
        })
        .min()
        .expect("five runs");
    (best, states)
}

fn row(name: &str, source: &str, tree: &str) {
    let program = bt_dsl::compile(source)
        .program
        .expect("the source compiles");
    row_of(name, &program, tree);
}

/// A row for the file at `path` (from the workspace root), with the files it imports.
fn row_of_file(name: &str, path: &str, tree: &str) {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join(path);
    let text = std::fs::read_to_string(&path).expect("readable");
    let (compilation, _) = bt_dsl::sources::compile_file(
        &path.display().to_string(),
        &path,
        &text,
        &mut bt_dsl::sources::FileSystem,
    );
    row_of(name, &compilation.program.expect("the file compiles"), tree);
}

fn row_of(name: &str, program: &bt_dsl::ir::Program, tree: &str) {
    let index = program
        .trees
        .iter()
        .position(|t| t.name.name == tree)
        .expect("the tree");
    let properties: usize = program
        .asserts
        .iter()
        .filter(|a| a.tree == index)
        .map(|a| a.properties.len())
        .sum();
    let (time, states) = best_of_five(program, index);
    println!(
        "| {name} | {states} | {properties} | {:.2} ms |",
        time.as_secs_f64() * 1e3
    );
}

fn main() {
    println!("| tree | states | properties | verify |");
    println!("|---|---:|---:|---:|");
    for leaves in [10, 50, 200] {
        let source = format!(
            "{}\nassert Main {{\n    a(0) requires !c(0)\n    exclusive a(0), a(1)\n}}\n",
            bt_tests::scale::source(leaves)
        );
        row(
            &format!("{leaves} leaves (`scale::source`)"),
            &source,
            "Main",
        );
    }
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let read = |path: &str| std::fs::read_to_string(format!("{root}/{path}")).expect("readable");
    row(
        "PickAndPlace with effects (`tests/proofs/pick_and_place.bt`)",
        &read("tests/proofs/pick_and_place.bt"),
        "PickAndPlace",
    );
    row(
        "Pairs50 (`tests/benches/trees/pairs50.bt`)",
        &read("tests/benches/trees/pairs50.bt"),
        "Pairs50",
    );
    row_of_file(
        "Mission (`examples/trees/mobile_manipulator.bt`)",
        "examples/trees/mobile_manipulator.bt",
        "Mission",
    );
    row(
        "Grasp (`examples/trees/robust_grasp.bt`)",
        &read("examples/trees/robust_grasp.bt"),
        "Grasp",
    );
}
