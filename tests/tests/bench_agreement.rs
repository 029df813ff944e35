//! Every implementation in the tick benchmark does the same work: over the same world
//! it returns the same root statuses and ticks and halts the same leaves, as often, in
//! the same ticks.
//!
//! The world of the benchmark never makes an action stop early, so each run is done
//! twice: as benchmarked, and with a disturbance every few ticks (action 0 no longer
//! counts as completed, as when a person moves the object) so that halts happen.

#[path = "../benches/common/mod.rs"]
mod common;

use bt_runtime::Status;
use common::world::World;
use common::{
    InterpLeaves, cycle, from_interp, hand, mixed, pairs50, peers, pick_and_place, source,
};

/// Ticks of each run: several whole cycles of the 50-pair world (101 ticks each).
const TICKS: usize = 600;

/// Disturbs the world every `period` ticks; `None` runs it as benchmarked.
fn disturbs(period: Option<usize>, tick: usize) -> bool {
    period.is_some_and(|p| tick % p == p - 1)
}

/// After each tick, the root status and the world's counts; and the final counts.
type Run = (Vec<(Status, (u64, u64, u64))>, (u64, u64, u64));

/// Runs `tick` over a world for [`TICKS`] ticks.
fn run<const N: usize>(
    period: Option<usize>,
    mut tick: impl FnMut(&mut World<N>) -> Status,
) -> Run {
    let mut world = World::<N>::default();
    let statuses = (0..TICKS)
        .map(|t| {
            let s = (tick(&mut world), world.counts());
            if disturbs(period, t) {
                world.undo(0);
            }
            s
        })
        .collect();
    (statuses, world.counts())
}

fn interpreted<const N: usize>(text: &str, period: Option<usize>) -> Run {
    let (program, index) = common::program(text);
    let mut tree = bt_dsl::interpret::Interpreter::new(&program, 0);
    run::<N>(period, |world| {
        from_interp(tree.tick(&mut InterpLeaves {
            world,
            index: &index,
        }))
    })
}

fn bonsai<const N: usize>(period: Option<usize>) -> Run {
    let mut tree = peers::Bonsai::<N>::default();
    let statuses = (0..TICKS)
        .map(|t| {
            let s = (tree.tick(), tree.world().counts());
            if disturbs(period, t) {
                tree.world_mut().undo(0);
            }
            s
        })
        .collect();
    (statuses, tree.world().counts())
}

fn lite<const N: usize>(period: Option<usize>) -> Run {
    let mut tree = peers::Lite::<N>::default();
    let statuses = (0..TICKS)
        .map(|t| {
            let s = (tree.tick(), tree.counts());
            if disturbs(period, t) {
                tree.undo(0);
            }
            s
        })
        .collect();
    (statuses, tree.counts())
}

/// Asserts that every run equals the first, naming the one that differs.
fn agree(runs: &[(&str, Run)]) {
    let (first, expected) = &runs[0];
    for (name, run) in &runs[1..] {
        assert_eq!(
            run.1, expected.1,
            "{name} and {first}: (action ticks, condition ticks, halts)"
        );
        assert_eq!(
            run.0, expected.0,
            "{name} and {first}: root statuses and counts after each tick"
        );
    }
}

#[test]
fn pick_and_place_implementations_agree() {
    for period in [None, Some(5), Some(9)] {
        let mut generated = pick_and_place::PickAndPlace::new();
        let mut handwritten = hand::PickAndPlace::default();
        let runs = [
            ("generated", run::<3>(period, |w| generated.tick(w))),
            ("hand-written", run::<3>(period, |w| handwritten.tick(w))),
            (
                "interpreter",
                interpreted::<3>(source::PICK_AND_PLACE, period),
            ),
            ("bonsai-bt", bonsai::<3>(period)),
            ("behavior-tree-lite", lite::<3>(period)),
        ];
        agree(&runs);
        let (statuses, (actions, _, halts)) = &runs[0].1;
        assert!(
            statuses.iter().any(|(s, _)| *s == Status::Success),
            "the world completes cycles"
        );
        assert!(*actions > 0);
        assert_eq!(
            *halts > 0,
            period.is_some(),
            "halts happen exactly when the world is disturbed"
        );
    }
}

#[test]
fn fifty_pairs_implementations_agree() {
    for period in [None, Some(5), Some(11)] {
        let mut generated = pairs50::Pairs50::new();
        let mut handwritten = hand::Pairs50::default();
        let mut handwritten_loop = hand::Pairs::default();
        let runs = [
            ("generated", run::<50>(period, |w| generated.tick(w))),
            ("hand-written", run::<50>(period, |w| handwritten.tick(w))),
            (
                "hand-written loop",
                run::<50>(period, |w| handwritten_loop.tick(w)),
            ),
            ("interpreter", interpreted::<50>(source::PAIRS50, period)),
            ("bonsai-bt", bonsai::<50>(period)),
            ("behavior-tree-lite", lite::<50>(period)),
        ];
        agree(&runs);
        let (_, (_, _, halts)) = &runs[0].1;
        assert_eq!(
            *halts > 0,
            period.is_some(),
            "halts happen exactly when the world is disturbed"
        );
    }
}

#[test]
fn mixed_tree_implementations_agree() {
    for period in [None, Some(10), Some(13)] {
        let mut generated = mixed::MixedTree::new();
        let mut handwritten = hand::Mixed::default();
        let runs = [
            ("generated", run::<12>(period, |w| generated.tick(w))),
            ("hand-written", run::<12>(period, |w| handwritten.tick(w))),
            ("interpreter", interpreted::<12>(source::MIXED, period)),
        ];
        agree(&runs);
        let (statuses, (_, _, halts)) = &runs[0].1;
        assert!(
            statuses.iter().any(|(s, _)| *s == Status::Success),
            "the world completes cycles"
        );
        assert!(*halts > 0, "the parallel halts a5 in every cycle");
    }
}

/// The benchmark ticks whole cycles of the world: the root succeeds exactly in the last
/// tick of each, and is Running in all others.
#[test]
fn cycles_have_the_lengths_the_benchmark_assumes() {
    fn check(name: &str, cycle: usize, run: Run) {
        for (t, (s, _)) in run.0.iter().enumerate() {
            let last = t % cycle == cycle - 1;
            let expected = if last {
                Status::Success
            } else {
                Status::Running
            };
            assert_eq!(*s, expected, "{name}, tick {t} of cycles of {cycle}");
        }
    }
    let mut pick_place = pick_and_place::PickAndPlace::new();
    check(
        "pick-and-place",
        cycle::PICK_AND_PLACE,
        run::<3>(None, |w| pick_place.tick(w)),
    );
    let mut pairs = pairs50::Pairs50::new();
    check(
        "50 pairs",
        cycle::PAIRS50,
        run::<50>(None, |w| pairs.tick(w)),
    );
    let mut tree = mixed::MixedTree::new();
    check("mixed", cycle::MIXED, run::<12>(None, |w| tree.tick(w)));
}
