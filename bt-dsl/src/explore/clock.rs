//! The clock of a counterexample: times for its ticks under which every resumed timing
//! node goes the way the counterexample's path says.
//!
//! The explorer abstracts deadlines (LANGUAGE.md §6): a resumed `timeout` may or may not
//! have expired, a waiting `delay` may or may not pass. A run of the interpreter needs
//! times. Each way time went is a difference constraint between the time of the tick
//! that saw it and the time of the tick that started the node (`t_j - t_s >= D` when the
//! time had passed, `t_j - t_s < D` when not), with ticks in order (`t_k >= t_{k-1}`),
//! so the earliest times that meet all of them are the longest paths of the constraint
//! graph, found by Bellman-Ford. Two timing nodes can be abstracted into an order of
//! deadlines that no clock gives (a `timeout(1s)` that has not expired around a
//! `delay(2s)` that passed): then the constraints have a positive cycle, and the times
//! returned meet every constraint that a deadline has passed but not all that it has not.

use std::time::Duration;

use super::{Exploration, FlatKind, Lit};
use crate::ir::Decorator;

/// The times of the ticks of a path through `exploration`: for each tick, the index of
/// the state it starts from and the results it saw. Also whether the times realise every
/// way time went on the path.
pub(super) fn times(
    exploration: &Exploration<'_>,
    ticks: &[(usize, Vec<Lit>)],
) -> (Vec<Duration>, bool) {
    let flat = &exploration.flat;
    let running_before = |tick: usize, node: usize| {
        flat.is_running(node, &exploration.states[ticks[tick - 1].0].entries)
    };
    // (from, to, weight): t_to >= t_from + weight, over t_0 = 0 and t_1 ..= t_K.
    let mut lower = Vec::new();
    let mut upper = Vec::new();
    for k in 1..=ticks.len() {
        lower.push((k - 1, k, 0i128));
    }
    for (j, (_, lits)) in ticks.iter().enumerate().map(|(i, tick)| (i + 1, tick)) {
        for &lit in lits {
            let Lit::Time { node, passed } = lit else {
                continue;
            };
            let wait = match flat.nodes[node].kind {
                FlatKind::Decorator(Decorator::Timeout(d) | Decorator::Delay(d)) => d,
                _ => continue,
            };
            let wait = i128::try_from(wait.as_nanos()).unwrap_or(i128::MAX / 4);
            // The node runs since the last tick before j that it did not run before.
            let start = (1..j)
                .rev()
                .find(|&i| !running_before(i, node))
                .unwrap_or(1);
            if passed {
                lower.push((start, j, wait));
            } else {
                upper.push((j, start, 1 - wait));
            }
        }
    }
    let all: Vec<_> = lower.iter().chain(&upper).copied().collect();
    match earliest(ticks.len(), &all) {
        Some(times) => (times, true),
        None => (
            earliest(ticks.len(), &lower).expect("lower bounds alone have no positive cycle"),
            false,
        ),
    }
}

/// The least times `t_1 ..= t_K` (from `t_0 = 0`) with `t_to >= t_from + weight` for
/// every constraint, or `None` when no times meet them all.
fn earliest(ticks: usize, constraints: &[(usize, usize, i128)]) -> Option<Vec<Duration>> {
    let mut t = vec![0i128; ticks + 1];
    for _ in 0..=ticks + 1 {
        let mut changed = false;
        for &(from, to, weight) in constraints {
            let bound = t[from].saturating_add(weight);
            if bound > t[to] {
                t[to] = bound;
                changed = true;
            }
        }
        if !changed {
            return Some(
                t[1..]
                    .iter()
                    .map(|&nanos| {
                        // Past `Duration::MAX` the clock stops there, where the deadlines
                        // the interpreter sets (`now.saturating_add(d)`) stop too, so that
                        // an expiry the path needs is still one the replay sees.
                        let nanos = u128::try_from(nanos)
                            .unwrap_or(0)
                            .min(Duration::MAX.as_nanos());
                        let secs =
                            u64::try_from(nanos / 1_000_000_000).expect("at most Duration::MAX");
                        Duration::new(secs, (nanos % 1_000_000_000) as u32)
                    })
                    .collect(),
            );
        }
    }
    None
}
