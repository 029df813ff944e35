//! Generated trees against their hand-written lower bound, interleaved: each round times
//! one implementation and then the other (alternating which goes first) over the same
//! number of whole world cycles, and the ratio of the two is taken per round. Drift in
//! the machine's speed (frequency, other load) then moves both sides of a ratio alike,
//! which a run of all samples of one implementation followed by all of the other cannot
//! promise. `cargo bench -p bt-tests --bench ratio` prints the median per-tick times and
//! the median and quartiles of the per-round ratios; `tests/BENCHMARKS.md` has results.

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use bt_runtime::Status;
use common::world::World;
use common::{cycle, hand, mixed, pairs50, pick_and_place};

/// Rounds per comparison, and world cycles timed per implementation in a round.
const ROUNDS: usize = 101;

/// Times `cycles` whole cycles of `ticks_per_cycle` ticks. Each implementation gets its
/// own copy of this loop with its tick inlined into it, as in a user's control loop.
#[inline(never)]
fn time<F: FnMut() -> Status>(cycles: usize, ticks_per_cycle: usize, tick: &mut F) -> Duration {
    let start = Instant::now();
    for _ in 0..cycles * ticks_per_cycle {
        black_box(tick());
    }
    start.elapsed()
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn compare<G: FnMut() -> Status, H: FnMut() -> Status>(
    name: &str,
    ticks_per_cycle: usize,
    cycles: usize,
    generated: &mut G,
    hand: &mut H,
) {
    // Warm both up: caches, branch predictors, the first page faults.
    time(cycles, ticks_per_cycle, generated);
    time(cycles, ticks_per_cycle, hand);
    let ticks = (cycles * ticks_per_cycle) as f64;
    let (mut g, mut h, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..ROUNDS {
        let (tg, th) = if round % 2 == 0 {
            let tg = time(cycles, ticks_per_cycle, generated);
            (tg, time(cycles, ticks_per_cycle, hand))
        } else {
            let th = time(cycles, ticks_per_cycle, hand);
            (time(cycles, ticks_per_cycle, generated), th)
        };
        g.push(tg.as_secs_f64() * 1e9 / ticks);
        h.push(th.as_secs_f64() * 1e9 / ticks);
        ratios.push(tg.as_secs_f64() / th.as_secs_f64());
    }
    let (g, h) = (median(&mut g), median(&mut h));
    let ratio = median(&mut ratios);
    let (q1, q3) = (ratios[ROUNDS / 4], ratios[3 * ROUNDS / 4]);
    println!(
        "{name:<16} generated {g:>7.2} ns/tick   hand-written {h:>7.2} ns/tick   \
         generated / hand-written: median {ratio:.3} (quartiles {q1:.3} .. {q3:.3})"
    );
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is taken.
    let mut t = pick_and_place::PickAndPlace::new();
    let mut w = World::<3>::default();
    let mut ht = hand::PickAndPlace::default();
    let mut hw = World::<3>::default();
    compare(
        "pick-and-place",
        cycle::PICK_AND_PLACE,
        20000,
        &mut || t.tick(black_box(&mut w)),
        &mut || ht.tick(black_box(&mut hw)),
    );

    let mut t = pairs50::Pairs50::new();
    let mut w = World::<50>::default();
    let mut ht = hand::Pairs50::default();
    let mut hw = World::<50>::default();
    compare(
        "fifty pairs",
        cycle::PAIRS50,
        1000,
        &mut || t.tick(black_box(&mut w)),
        &mut || ht.tick(black_box(&mut hw)),
    );

    let mut t = mixed::MixedTree::new();
    let mut w = World::<12>::default();
    let mut ht = hand::Mixed::default();
    let mut hw = World::<12>::default();
    compare(
        "mixed",
        cycle::MIXED,
        5000,
        &mut || t.tick(black_box(&mut w)),
        &mut || ht.tick(black_box(&mut hw)),
    );
}
