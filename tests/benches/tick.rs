//! What one tick costs: generated trees against hand-written Rust, the interpreter and
//! two peer libraries (bonsai-bt 0.14, behavior-tree-lite 0.3), on the same world.
//!
//! Run with `cargo bench -p bt-tests --bench tick`; `tests/BENCHMARKS.md` has the results.
//! Every benchmark ticks one tree over a world that goes on forever (see
//! `common/world.rs`); one iteration is one whole cycle of that world.

mod common;

use bt_runtime::{NoObserver, Status};
use common::world::World;
use common::{Counting, InterpLeaves, cycle, hand, mixed, pairs50, peers, pick_and_place, source};
use divan::{Bencher, black_box};

fn main() {
    divan::main();
}

/// One benchmark iteration: `n` ticks, a whole cycle of the world, so that every
/// iteration does the same work. Divide a time by `n` for the time of one tick.
///
/// Not inlined: every implementation then runs in a function of its own with the same
/// loop around its tick, instead of in whatever shape each benchmark's closure is
/// unrolled and laid out into (which moved the ratios by tens of percent between runs).
#[inline(never)]
fn ticks(n: usize, mut tick: impl FnMut() -> Status) {
    for _ in 0..n {
        black_box(tick());
    }
}

/// The pick-and-place tree: three `fallback { condition action }` pairs.
mod pick_place {
    use super::*;

    #[divan::bench]
    fn generated(b: Bencher) {
        let mut tree = pick_and_place::PickAndPlace::new();
        let mut world = World::<3>::default();
        b.bench_local(|| ticks(cycle::PICK_AND_PLACE, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn generated_tick_with_no_observer(b: Bencher) {
        let mut tree = pick_and_place::PickAndPlace::new();
        let mut world = World::<3>::default();
        b.bench_local(|| {
            ticks(cycle::PICK_AND_PLACE, || {
                tree.tick_with(black_box(&mut world), &mut NoObserver)
            })
        });
    }

    #[divan::bench]
    fn generated_tick_with_counting_observer(b: Bencher) {
        let mut tree = pick_and_place::PickAndPlace::new();
        let mut world = World::<3>::default();
        let mut observer = Counting::default();
        b.bench_local(|| {
            ticks(cycle::PICK_AND_PLACE, || {
                tree.tick_with(black_box(&mut world), &mut observer)
            })
        });
        black_box(observer.ticks);
    }

    #[divan::bench]
    fn hand_written(b: Bencher) {
        let mut tree = hand::PickAndPlace::default();
        let mut world = World::<3>::default();
        b.bench_local(|| ticks(cycle::PICK_AND_PLACE, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn interpreter(b: Bencher) {
        let (program, index) = common::program(source::PICK_AND_PLACE);
        let mut tree = bt_dsl::interpret::Interpreter::new(&program, 0);
        let mut world = World::<3>::default();
        b.bench_local(|| {
            ticks(cycle::PICK_AND_PLACE, || {
                let mut leaves = InterpLeaves {
                    world: black_box(&mut world),
                    index: &index,
                };
                common::from_interp(tree.tick(&mut leaves))
            })
        });
    }

    #[divan::bench]
    fn bonsai_bt_reactive(b: Bencher) {
        let mut tree = peers::Bonsai::<3>::default();
        b.bench_local(|| ticks(cycle::PICK_AND_PLACE, || black_box(&mut tree).tick()));
    }

    #[divan::bench]
    fn behavior_tree_lite_reactive(b: Bencher) {
        let mut tree = peers::Lite::<3>::default();
        b.bench_local(|| ticks(cycle::PICK_AND_PLACE, || black_box(&mut tree).tick()));
    }
}

/// Fifty pairs under one sequence.
mod pairs_50 {
    use super::*;

    #[divan::bench]
    fn generated(b: Bencher) {
        let mut tree = pairs50::Pairs50::new();
        let mut world = World::<50>::default();
        b.bench_local(|| ticks(cycle::PAIRS50, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn generated_tick_with_no_observer(b: Bencher) {
        let mut tree = pairs50::Pairs50::new();
        let mut world = World::<50>::default();
        b.bench_local(|| {
            ticks(cycle::PAIRS50, || {
                tree.tick_with(black_box(&mut world), &mut NoObserver)
            })
        });
    }

    #[divan::bench]
    fn generated_tick_with_counting_observer(b: Bencher) {
        let mut tree = pairs50::Pairs50::new();
        let mut world = World::<50>::default();
        let mut observer = Counting::default();
        b.bench_local(|| {
            ticks(cycle::PAIRS50, || {
                tree.tick_with(black_box(&mut world), &mut observer)
            })
        });
        black_box(observer.ticks);
    }

    #[divan::bench]
    fn hand_written(b: Bencher) {
        let mut tree = hand::Pairs50::default();
        let mut world = World::<50>::default();
        b.bench_local(|| ticks(cycle::PAIRS50, || tree.tick(black_box(&mut world))));
    }

    /// The same tree as a loop over the pairs, as one might write it first.
    #[divan::bench]
    fn hand_written_loop(b: Bencher) {
        let mut tree = hand::Pairs::default();
        let mut world = World::<50>::default();
        b.bench_local(|| ticks(cycle::PAIRS50, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn interpreter(b: Bencher) {
        let (program, index) = common::program(source::PAIRS50);
        let mut tree = bt_dsl::interpret::Interpreter::new(&program, 0);
        let mut world = World::<50>::default();
        b.bench_local(|| {
            ticks(cycle::PAIRS50, || {
                let mut leaves = InterpLeaves {
                    world: black_box(&mut world),
                    index: &index,
                };
                common::from_interp(tree.tick(&mut leaves))
            })
        });
    }

    #[divan::bench]
    fn bonsai_bt_reactive(b: Bencher) {
        let mut tree = peers::Bonsai::<50>::default();
        b.bench_local(|| ticks(cycle::PAIRS50, || black_box(&mut tree).tick()));
    }

    #[divan::bench]
    fn behavior_tree_lite_reactive(b: Bencher) {
        let mut tree = peers::Lite::<50>::default();
        b.bench_local(|| ticks(cycle::PAIRS50, || black_box(&mut tree).tick()));
    }
}

/// Memory nodes, parallel and decorators. The peers cannot express this tree: see
/// `tests/BENCHMARKS.md`.
mod mixed_tree {
    use super::*;

    #[divan::bench]
    fn generated(b: Bencher) {
        let mut tree = mixed::MixedTree::new();
        let mut world = World::<12>::default();
        b.bench_local(|| ticks(cycle::MIXED, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn hand_written(b: Bencher) {
        let mut tree = hand::Mixed::default();
        let mut world = World::<12>::default();
        b.bench_local(|| ticks(cycle::MIXED, || tree.tick(black_box(&mut world))));
    }

    #[divan::bench]
    fn interpreter(b: Bencher) {
        let (program, index) = common::program(source::MIXED);
        let mut tree = bt_dsl::interpret::Interpreter::new(&program, 0);
        let mut world = World::<12>::default();
        b.bench_local(|| {
            ticks(cycle::MIXED, || {
                let mut leaves = InterpLeaves {
                    world: black_box(&mut world),
                    index: &index,
                };
                common::from_interp(tree.tick(&mut leaves))
            })
        });
    }
}
