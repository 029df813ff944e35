//! The transfer functions: for each kind of node, what one tick of it can return from a
//! state, with which next state of its part of the tree, along which paths.
//!
//! Every rule follows LANGUAGE.md §3 and the interpreter. Two facts keep the outcomes
//! few: a node that returns Success or Failure holds no state (the invariant of §3), so
//! all the ways a child can let a sequence go on end in one outcome; and the children
//! that a node halts hold no state afterwards, so halting is dropping their entries.

use std::collections::HashMap;

use super::flatten::{Flat, FlatKind};
use super::guard::{Guard, Lit};
use super::{ExploreError, StateEntries};
use crate::ast::LeafKind;
use crate::interpret::Status;
use crate::ir::Decorator;

/// One way a node's tick can end.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// What the node returned.
    pub status: Status,
    /// The entries of the node's part of the tree after the tick.
    pub next: StateEntries,
    /// The paths that end this way.
    pub guard: Guard,
}

/// The transfer functions of one flat tree, and which uses they have ticked.
pub struct Transfer<'f, 'p> {
    flat: &'f Flat<'p>,
    max_outcomes: usize,
    tree: &'f str,
    ticked: Vec<bool>,
}

impl<'f, 'p> Transfer<'f, 'p> {
    /// Transfer functions for `flat`, stopping past `max_outcomes` outcomes of one node.
    pub fn new(flat: &'f Flat<'p>, max_outcomes: usize, tree: &'f str) -> Self {
        Transfer {
            flat,
            max_outcomes,
            tree,
            ticked: vec![false; flat.uses.len()],
        }
    }

    /// For each use, whether some tick computed so far reached it.
    pub fn into_ticked(self) -> Vec<bool> {
        self.ticked
    }

    /// Every way node `id` can end one tick from `state`, those with equal results and
    /// next states merged.
    pub fn tick(
        &mut self,
        id: usize,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let node = &self.flat.nodes[id];
        let outcomes = match node.kind {
            FlatKind::Leaf { use_ } => {
                self.ticked[use_] = true;
                let lit = |status| Guard::lit(Lit { use_, status });
                let mut outs = vec![
                    outcome(Status::Success, Vec::new(), lit(Status::Success)),
                    outcome(Status::Failure, Vec::new(), lit(Status::Failure)),
                ];
                if self.flat.uses[use_].kind == LeafKind::Action {
                    outs.push(outcome(
                        Status::Running,
                        vec![(id, 1)],
                        lit(Status::Running),
                    ));
                }
                outs
            }
            FlatKind::Subtree => self.tick(node.children[0], state)?,
            FlatKind::Sequence { memory, go_on } => self.sequence(id, memory, go_on, state)?,
            FlatKind::Parallel { threshold } => {
                if let crate::ir::Node::Parallel { memory: true, .. } = node.node {
                    return Err(self.unsupported(crate::ir::Node::parallel_text(true, threshold)));
                }
                self.parallel(id, threshold, state)?
            }
            FlatKind::Decorator(kind) if kind.is_timing() => {
                return Err(self.unsupported(kind.text()));
            }
            FlatKind::Decorator(kind) => self.decorator(id, kind, state)?,
        };
        let merged = merge(outcomes);
        if merged.len() > self.max_outcomes {
            return Err(ExploreError::TooManyOutcomes {
                tree: self.tree.to_owned(),
                limit: self.max_outcomes,
            });
        }
        Ok(merged)
    }

    /// A sequence or fallback: children from the left (from the Running child for the
    /// memory forms) while they return `go_on`. The deciding child's next state is the
    /// node's: the children before it finished, those after it are halted.
    fn sequence(
        &mut self,
        id: usize,
        memory: bool,
        go_on: Status,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let children = &self.flat.nodes[id].children;
        let start = if memory {
            children
                .iter()
                .position(|&child| self.is_running(child, state))
                .unwrap_or(0)
        } else {
            0
        };
        let mut go_on_paths = Some(Guard::truth());
        let mut outs = Vec::new();
        for &child in &children[start..] {
            let Some(before) = go_on_paths.take() else {
                break;
            };
            for out in self.tick(child, state)? {
                let guard = before.then(&out.guard);
                if out.status == go_on {
                    // A finished child holds no state: every way of going on is one outcome.
                    go_on_paths = Some(match go_on_paths.take() {
                        Some(known) => Guard::any(vec![known, guard]),
                        None => guard,
                    });
                } else {
                    outs.push(outcome(out.status, out.next, guard));
                }
            }
        }
        if let Some(guard) = go_on_paths {
            outs.push(outcome(go_on, Vec::new(), guard));
        }
        Ok(outs)
    }

    /// A parallel: every child, left to right; the counts of results decide. When it
    /// finishes, the children still Running are halted.
    fn parallel(
        &mut self,
        id: usize,
        threshold: usize,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let children = &self.flat.nodes[id].children;
        // (successes, failures, next entries) -> paths so far.
        let mut combos: Vec<((usize, usize, StateEntries), Guard)> =
            vec![((0, 0, Vec::new()), Guard::truth())];
        for &child in children {
            let outs = self.tick(child, state)?;
            let mut next: Vec<((usize, usize, StateEntries), Vec<Guard>)> = Vec::new();
            let mut at: HashMap<(usize, usize, StateEntries), usize> = HashMap::new();
            for ((succeeded, failed, entries), guard) in &combos {
                for out in &outs {
                    let mut entries = entries.clone();
                    entries.extend_from_slice(&out.next);
                    let key = (
                        succeeded + usize::from(out.status == Status::Success),
                        failed + usize::from(out.status == Status::Failure),
                        entries,
                    );
                    let guard = guard.then(&out.guard);
                    match at.get(&key) {
                        Some(&i) => next[i].1.push(guard),
                        None => {
                            at.insert(key.clone(), next.len());
                            next.push((key, vec![guard]));
                        }
                    }
                }
            }
            if next.len() > self.max_outcomes {
                return Err(ExploreError::TooManyOutcomes {
                    tree: self.tree.to_owned(),
                    limit: self.max_outcomes,
                });
            }
            combos = next
                .into_iter()
                .map(|(key, guards)| (key, Guard::any(guards)))
                .collect();
        }
        let n = children.len();
        Ok(combos
            .into_iter()
            .map(|((succeeded, failed, entries), guard)| {
                if succeeded >= threshold {
                    outcome(Status::Success, Vec::new(), guard)
                } else if failed > n - threshold {
                    outcome(Status::Failure, Vec::new(), guard)
                } else {
                    outcome(Status::Running, entries, guard)
                }
            })
            .collect())
    }

    /// A decorator: its child's outcomes, mapped. `retry`/`repeat` keep their count in
    /// the state while it is not zero and they are Running.
    fn decorator(
        &mut self,
        id: usize,
        kind: Decorator,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let count = value(id, state);
        let child = self.flat.nodes[id].children[0];
        let mut outs = Vec::new();
        for out in self.tick(child, state)? {
            let (status, next) = match (kind, out.status) {
                (_, Status::Running) => {
                    let mut next = Vec::with_capacity(out.next.len() + 1);
                    if count > 0 {
                        next.push((id, count));
                    }
                    next.extend(out.next);
                    (Status::Running, next)
                }
                (Decorator::Invert, Status::Success) => (Status::Failure, Vec::new()),
                (Decorator::Invert, _) => (Status::Success, Vec::new()),
                (Decorator::ForceSuccess, _) => (Status::Success, Vec::new()),
                (Decorator::ForceFailure, _) => (Status::Failure, Vec::new()),
                (Decorator::Retry(n), status) => again(id, status, Status::Failure, n, count),
                (Decorator::Repeat(n), status) => again(id, status, Status::Success, n, count),
                // Refused in `tick` before they get here.
                (Decorator::Timeout(_) | Decorator::Delay(_), status) => (status, Vec::new()),
            };
            outs.push(outcome(status, next, out.guard));
        }
        Ok(outs)
    }

    fn unsupported(&self, node: String) -> ExploreError {
        ExploreError::Unsupported {
            tree: self.tree.to_owned(),
            node,
        }
    }

    /// Whether node `id` is Running in `state`: whether anything below it holds state.
    fn is_running(&self, id: usize, state: &[(usize, u32)]) -> bool {
        let end = self.flat.nodes[id].end;
        let from = state.partition_point(|&(node, _)| node < id);
        state.get(from).is_some_and(|&(node, _)| node < end)
    }
}

/// `retry(n)` (`again_on` Failure) or `repeat(n)` (`again_on` Success) after a finished
/// attempt: another attempt, Running with the count kept, while fewer than `n` ended in
/// `again_on`.
fn again(
    id: usize,
    status: Status,
    again_on: Status,
    n: u32,
    count: u32,
) -> (Status, StateEntries) {
    if status != again_on {
        return (status, Vec::new());
    }
    let count = count + 1;
    if count < n {
        (Status::Running, vec![(id, count)])
    } else {
        (status, Vec::new())
    }
}

/// The value node `id` holds in `state`, 0 when none.
fn value(id: usize, state: &[(usize, u32)]) -> u32 {
    state
        .binary_search_by_key(&id, |&(node, _)| node)
        .map_or(0, |at| state[at].1)
}

fn outcome(status: Status, next: StateEntries, guard: Guard) -> Outcome {
    Outcome {
        status,
        next,
        guard,
    }
}

/// Outcomes with equal results and next states as one, in the order first seen.
fn merge(outcomes: Vec<Outcome>) -> Vec<Outcome> {
    let mut merged: Vec<(Status, StateEntries, Vec<Guard>)> = Vec::new();
    let mut at: HashMap<(Status, StateEntries), usize> = HashMap::new();
    for out in outcomes {
        let key = (out.status, out.next);
        match at.get(&key) {
            Some(&i) => merged[i].2.push(out.guard),
            None => {
                at.insert(key.clone(), merged.len());
                merged.push((key.0, key.1, vec![out.guard]));
            }
        }
    }
    merged
        .into_iter()
        .map(|(status, next, guards)| outcome(status, next, Guard::any(guards)))
        .collect()
}
