//! Instructions per tick, generated trees against their hand-written lower bound,
//! counted by valgrind's callgrind: unlike times, the counts are the same from run to run
//! whatever else the machine is doing, so small differences can be seen.
//!
//! `cargo run --release -p bt-tests --example tick_instructions` runs itself under
//! `valgrind --tool=callgrind` once per tree and implementation, for 0 and for N ticks,
//! and prints the difference divided by N. With `TREE IMPL TICKS` it only ticks, which is
//! what it runs under valgrind.

#[path = "../benches/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::process::Command;

use bt_runtime::Status;
use common::world::World;
use common::{hand, mixed, pairs50, pick_and_place};

/// Ticks `n` times; not inlined, so that every implementation runs the same loop.
#[inline(never)]
fn run<F: FnMut() -> Status>(n: u64, mut tick: F) {
    for _ in 0..n {
        black_box(tick());
    }
}

fn tick(tree: &str, implementation: &str, n: u64) {
    match (tree, implementation) {
        ("pick_and_place", "generated") => {
            let (mut t, mut w) = (pick_and_place::PickAndPlace::new(), World::<3>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        ("pick_and_place", "hand_written") => {
            let (mut t, mut w) = (hand::PickAndPlace::default(), World::<3>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        ("pairs50", "generated") => {
            let (mut t, mut w) = (pairs50::Pairs50::new(), World::<50>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        ("pairs50", "hand_written") => {
            let (mut t, mut w) = (hand::Pairs50::default(), World::<50>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        ("mixed", "generated") => {
            let (mut t, mut w) = (mixed::MixedTree::new(), World::<12>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        ("mixed", "hand_written") => {
            let (mut t, mut w) = (hand::Mixed::default(), World::<12>::default());
            run(n, || t.tick(black_box(&mut w)));
        }
        _ => panic!("unknown tree or implementation: {tree} {implementation}"),
    }
}

/// The instructions callgrind counts for the whole program ticking `n` times.
fn count(tree: &str, implementation: &str, n: u64) -> u64 {
    let me = std::env::current_exe().expect("the example knows its path");
    let out = std::env::temp_dir().join(format!("tick_instructions.{tree}.{implementation}.{n}"));
    let output = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out.display()))
        .arg(&me)
        .args([tree, implementation, &n.to_string()])
        .output()
        .expect("valgrind is installed");
    let stderr = String::from_utf8_lossy(&output.stderr);
    let _ = std::fs::remove_file(&out);
    let refs = stderr
        .lines()
        .find_map(|line| line.split("refs:").nth(1))
        .unwrap_or_else(|| panic!("no instruction count from valgrind:\n{stderr}"));
    refs.trim().replace(',', "").parse().expect("a count")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [tree, implementation, n] = args.as_slice() {
        tick(tree, implementation, n.parse().expect("TICKS is a number"));
        return;
    }
    const TICKS: u64 = 200_000;
    println!("instructions per tick (callgrind, {TICKS} ticks, startup subtracted)\n");
    println!(
        "{:<16} {:>12} {:>14} {:>10}",
        "tree", "generated", "hand-written", "ratio"
    );
    for tree in ["pick_and_place", "pairs50", "mixed"] {
        let per_tick = |implementation: &str| {
            let base = count(tree, implementation, 0);
            (count(tree, implementation, TICKS) - base) as f64 / TICKS as f64
        };
        let (generated, hand_written) = (per_tick("generated"), per_tick("hand_written"));
        println!(
            "{tree:<16} {generated:>12.2} {hand_written:>14.2} {:>10.3}",
            generated / hand_written
        );
    }
}
