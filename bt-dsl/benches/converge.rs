//! How long `btc verify` takes to decide `converges`: on the warehouse mission of
//! `fixtures/warehouse` (8 trees, one imported file, 16 distinct condition uses,
//! per-use state, a timeout, effects on every action) and on
//! `sequence { fallback { c1 a1 } ... fallback { cN aN } }` with `ai ensures ci` for 15
//! and 50 pairs. Each bench explores the tree and decides all its properties, as
//! `btc verify` does. Run with `cargo bench -p bt-dsl --bench converge`.

use std::path::Path;

use bt_dsl::explore::Limits;
use bt_dsl::explore::verify::verify;
use bt_dsl::ir::Program;
use bt_dsl::sources;

fn main() {
    divan::main();
}

/// The warehouse mission, compiled with its import.
fn mission() -> Program {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/fixtures/warehouse/mission.bt");
    let text = std::fs::read_to_string(&path).expect("the mission fixture");
    let (compilation, _) =
        sources::compile_file("mission.bt", &path, &text, &mut sources::FileSystem);
    compilation.program.expect("the mission compiles")
}

/// The chain of `n` pairs, each action making its condition true.
fn chain(n: usize) -> Program {
    let mut source = String::from("leaves L {");
    for i in 1..=n {
        source.push_str(&format!(" condition c{i} action a{i} ensures c{i}"));
    }
    source.push_str(" } tree T { sequence {");
    for i in 1..=n {
        source.push_str(&format!(" fallback {{ c{i} a{i} }}"));
    }
    source.push_str(" } } assert T { converges }");
    bt_dsl::compile(&source)
        .program
        .expect("the chain compiles")
}

/// Decides every property of tree `name`, and checks they all hold.
fn decide(bencher: divan::Bencher, program: &Program, name: &str) {
    let tree = program
        .trees
        .iter()
        .position(|t| t.name.name == name)
        .expect("the tree");
    bencher.bench(|| {
        let report = verify(program, tree, Limits::default()).expect("within the limits");
        assert!(report.all_hold(), "{:?}", report.verdicts);
        divan::black_box(report.verdicts.len())
    });
}

#[divan::bench(sample_count = 10)]
fn warehouse_mission(bencher: divan::Bencher) {
    decide(bencher, &mission(), "Mission");
}

#[divan::bench(sample_count = 10)]
fn chain_15_pairs(bencher: divan::Bencher) {
    decide(bencher, &chain(15), "T");
}

#[divan::bench(sample_count = 10)]
fn chain_50_pairs(bencher: divan::Bencher) {
    decide(bencher, &chain(50), "T");
}
