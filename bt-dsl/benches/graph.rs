//! How long `btc graph` takes to draw a tree of 1,026 nodes: SVG (laid out here) beside
//! dot (text only, the layout left to Graphviz), in one run. Run with
//! `cargo bench -p bt-dsl --bench graph`.

use std::fmt::Write;

use bt_dsl::ir::Program;

fn main() {
    divan::main();
}

/// 250 fallbacks of a condition and a retried action with arguments, ten to a sequence,
/// under one sequence: 4 * 250 + 25 + 1 = 1,026 nodes.
fn program() -> Program {
    let mut out =
        String::from("leaves L { condition ready(n: u32) action work(n: u32, speed: f32) }\n");
    out.push_str("tree Wide {\n  sequence {\n");
    for chunk in 0..25 {
        out.push_str("    sequence {\n");
        for i in chunk * 10..chunk * 10 + 10 {
            writeln!(
                out,
                "      fallback {{ ready({i}) retry(2) work({i}, 0.5) }}"
            )
            .unwrap();
        }
        out.push_str("    }\n");
    }
    out.push_str("  }\n}\n");
    bt_dsl::compile(&out)
        .program
        .expect("the benchmark tree compiles")
}

#[divan::bench]
fn svg_1026_nodes(bencher: divan::Bencher) {
    let program = program();
    bencher.bench(|| bt_dsl::graph::svg(divan::black_box(&program), None).unwrap());
}

#[divan::bench]
fn dot_1026_nodes(bencher: divan::Bencher) {
    let program = program();
    bencher.bench(|| bt_dsl::graph::dot(divan::black_box(&program), None).unwrap());
}
