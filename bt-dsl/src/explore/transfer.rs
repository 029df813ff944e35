//! The transfer functions: for each kind of node, what one tick of it can return from a
//! state, with which next state of its part of the tree, along which paths.
//!
//! Every rule follows LANGUAGE.md §3 and the interpreter. Two facts keep the outcomes
//! few: a node that returns Success or Failure holds no state (the invariant of §3), so
//! all the ways a child can let a sequence go on end in one outcome; and the children
//! that a node halts hold no state afterwards, so halting is dropping their entries.

use std::collections::HashMap;
use std::rc::Rc;

use super::flatten::{Flat, FlatKind};
use super::guard::{Guard, Lit};
use super::{ExploreError, StateEntries};
use crate::ast::LeafKind;
use crate::interpret::Status;
use crate::ir::Decorator;
use std::time::Duration;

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

/// The transfer functions of one flat tree, which uses they have ticked, and what they
/// have computed so far.
pub struct Transfer<'f, 'p> {
    flat: &'f Flat<'p>,
    max_outcomes: usize,
    max_work: u64,
    /// The steps taken so far, against `max_work`.
    work: u64,
    tree: &'f str,
    ticked: Vec<bool>,
    /// For each node, its outcomes by its part of the state: a node's tick depends on
    /// nothing else, and most nodes are in the same part (often none) in many states.
    memo: Vec<HashMap<StateEntries, Rc<Vec<Outcome>>>>,
}

/// A Running `delay` whose time has not passed: the one entry of its own it holds (once
/// its child runs, the child's entries say the delay is over).
const WAITING: u32 = 1;

impl<'f, 'p> Transfer<'f, 'p> {
    /// Transfer functions for `flat`, stopping past `limits.outcomes` outcomes of one node
    /// or `limits.work` steps in all.
    pub fn new(flat: &'f Flat<'p>, limits: super::Limits, tree: &'f str) -> Self {
        Transfer {
            flat,
            max_outcomes: limits.outcomes,
            max_work: limits.work,
            work: 0,
            tree,
            ticked: vec![false; flat.uses.len()],
            memo: vec![HashMap::new(); flat.nodes.len()],
        }
    }

    /// Counts `steps` more steps, or stops when that is past the budget: before the
    /// outcomes are built, so that memory stays bounded too.
    pub fn spend(&mut self, steps: usize) -> Result<(), ExploreError> {
        self.work = self.work.saturating_add(steps as u64);
        if self.work > self.max_work {
            return Err(ExploreError::TooMuchWork {
                tree: self.tree.to_owned(),
                limit: self.max_work,
            });
        }
        Ok(())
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
    ) -> Result<Rc<Vec<Outcome>>, ExploreError> {
        let local = part(self.flat, id, state);
        if let Some(known) = self.memo[id].get(local) {
            return Ok(known.clone());
        }
        let node = &self.flat.nodes[id];
        let outcomes = match node.kind {
            FlatKind::Leaf { use_ } => {
                self.ticked[use_] = true;
                let lit = |status| Guard::lit(Lit::Leaf { use_, status });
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
            FlatKind::Subtree => self.tick(node.children[0], local)?.to_vec(),
            FlatKind::Sequence { memory, go_on } => self.sequence(id, memory, go_on, local)?,
            FlatKind::Parallel { threshold, memory } => {
                self.parallel(id, threshold, memory, local)?
            }
            FlatKind::Decorator(Decorator::Timeout(limit)) => self.timeout(id, limit, local)?,
            FlatKind::Decorator(Decorator::Delay(wait)) => self.delay(id, wait, local)?,
            FlatKind::Decorator(kind) => self.decorator(id, kind, local)?,
        };
        self.spend(outcomes.len())?;
        let merged = merge(outcomes);
        if merged.len() > self.max_outcomes {
            return Err(ExploreError::TooManyOutcomes {
                tree: self.tree.to_owned(),
                limit: self.max_outcomes,
            });
        }
        let merged = Rc::new(merged);
        self.memo[id].insert(local.to_vec(), merged.clone());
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
            for out in self.tick(child, state)?.iter() {
                let guard = before.then(&out.guard);
                if out.status == go_on {
                    // A finished child holds no state: every way of going on is one outcome.
                    go_on_paths = Some(match go_on_paths.take() {
                        Some(known) => Guard::any(vec![known, guard]),
                        None => guard,
                    });
                } else {
                    outs.push(outcome(out.status, out.next.clone(), guard));
                }
            }
        }
        if let Some(guard) = go_on_paths {
            outs.push(outcome(go_on, Vec::new(), guard));
        }
        Ok(outs)
    }

    /// A parallel: every child, left to right; the counts of results decide. When it
    /// finishes, the children still Running are halted. The memory form does not tick a
    /// child that finished while it runs: the child's result is an entry of the
    /// parallel's own, [`finished`], and still counts.
    fn parallel(
        &mut self,
        id: usize,
        threshold: usize,
        memory: bool,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let children = &self.flat.nodes[id].children;
        let kept: Vec<u32> = part(self.flat, id, state)
            .iter()
            .take_while(|&&(node, _)| node == id)
            .map(|&(_, code)| code)
            .collect();
        // (successes, failures, finished children's entries, next entries) -> paths so far.
        type Key = (usize, usize, StateEntries, StateEntries);
        let mut combos: Vec<(Key, Guard)> = vec![((0, 0, Vec::new(), Vec::new()), Guard::truth())];
        for (index, &child) in children.iter().enumerate() {
            let outs = match kept.iter().find_map(|&code| finished_result(code, index)) {
                // Not ticked: it finished earlier, and its result counts as if it had.
                Some(status) => Rc::new(vec![outcome(status, Vec::new(), Guard::truth())]),
                None => self.tick(child, state)?,
            };
            self.spend(combos.len().saturating_mul(outs.len()))?;
            let mut next: Vec<(Key, Vec<Guard>)> = Vec::new();
            let mut at: HashMap<Key, usize> = HashMap::new();
            for ((succeeded, failed, done, entries), guard) in &combos {
                for out in outs.iter() {
                    let mut done = done.clone();
                    let mut entries = entries.clone();
                    entries.extend_from_slice(&out.next);
                    if memory && out.status.is_finished() {
                        done.push((id, finished(index, out.status)));
                    }
                    let key = (
                        succeeded + usize::from(out.status == Status::Success),
                        failed + usize::from(out.status == Status::Failure),
                        done,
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
            .map(|((succeeded, failed, mut done, entries), guard)| {
                if succeeded >= threshold {
                    outcome(Status::Success, Vec::new(), guard)
                } else if failed > n - threshold {
                    outcome(Status::Failure, Vec::new(), guard)
                } else {
                    done.extend(entries);
                    outcome(Status::Running, done, guard)
                }
            })
            .collect())
    }

    /// `timeout(limit)`: on a start, its child; on a resume, either the deadline has
    /// passed (the child is halted, Failure) or not (the child). A timeout is Running
    /// exactly when its child is, so it needs no entry of its own. `timeout(0ms)` always
    /// expires on a resume: the clock never goes back.
    fn timeout(
        &mut self,
        id: usize,
        limit: Duration,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let child = self.flat.nodes[id].children[0];
        if !self.is_running(child, state) {
            return Ok(self.tick(child, state)?.to_vec());
        }
        if limit.is_zero() {
            return Ok(vec![outcome(Status::Failure, Vec::new(), Guard::truth())]);
        }
        let time = |passed| Guard::lit(Lit::Time { node: id, passed });
        let mut outs = vec![outcome(Status::Failure, Vec::new(), time(true))];
        let early = time(false);
        outs.extend(
            self.tick(child, state)?
                .iter()
                .map(|out| outcome(out.status, out.next.clone(), early.then(&out.guard))),
        );
        Ok(outs)
    }

    /// `delay(wait)`: on a start, Running and [`WAITING`] (or, for `delay(0ms)`, its
    /// child at once); while waiting, either the time has passed (its child) or not
    /// (still waiting); once its child runs, the child.
    fn delay(
        &mut self,
        id: usize,
        wait: Duration,
        state: &[(usize, u32)],
    ) -> Result<Vec<Outcome>, ExploreError> {
        let child = self.flat.nodes[id].children[0];
        let waiting = value(id, state) == WAITING;
        if !waiting && (wait.is_zero() || self.is_running(child, state)) {
            return Ok(self.tick(child, state)?.to_vec());
        }
        let still = |guard| outcome(Status::Running, vec![(id, WAITING)], guard);
        if !waiting {
            return Ok(vec![still(Guard::truth())]);
        }
        let time = |passed| Guard::lit(Lit::Time { node: id, passed });
        let mut outs = vec![still(time(false))];
        let passed = time(true);
        outs.extend(
            self.tick(child, state)?
                .iter()
                .map(|out| outcome(out.status, out.next.clone(), passed.then(&out.guard))),
        );
        Ok(outs)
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
        for out in self.tick(child, state)?.iter() {
            let (status, next) = match (kind, out.status) {
                (_, Status::Running) => {
                    let mut next = Vec::with_capacity(out.next.len() + 1);
                    if count > 0 {
                        next.push((id, count));
                    }
                    next.extend_from_slice(&out.next);
                    (Status::Running, next)
                }
                (Decorator::Invert, Status::Success) => (Status::Failure, Vec::new()),
                (Decorator::Invert, _) => (Status::Success, Vec::new()),
                (Decorator::ForceSuccess, _) => (Status::Success, Vec::new()),
                (Decorator::ForceFailure, _) => (Status::Failure, Vec::new()),
                (Decorator::Retry(n), status) => again(id, status, Status::Failure, n, count),
                (Decorator::Repeat(n), status) => again(id, status, Status::Success, n, count),
                // `tick` hands them to their own transfer functions.
                (Decorator::Timeout(_) | Decorator::Delay(_), status) => (status, Vec::new()),
            };
            outs.push(outcome(status, next, out.guard.clone()));
        }
        Ok(outs)
    }

    /// Whether node `id` is Running in `state`.
    fn is_running(&self, id: usize, state: &[(usize, u32)]) -> bool {
        self.flat.is_running(id, state)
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

/// The entries of `state` that belong to node `id` and the nodes below it.
fn part<'s>(flat: &Flat<'_>, id: usize, state: &'s [(usize, u32)]) -> &'s [(usize, u32)] {
    let end = flat.nodes[id].end;
    let from = state.partition_point(|&(node, _)| node < id);
    let to = from + state[from..].partition_point(|&(node, _)| node < end);
    &state[from..to]
}

/// The entry value of a `parallel*` for its child number `index` having finished with
/// `status`: odd for Success, even for Failure, so that entries sort by child.
fn finished(index: usize, status: Status) -> u32 {
    let index = u32::try_from(index).expect("a checked tree has fewer children than u32::MAX / 2");
    2 * index + if status == Status::Success { 1 } else { 2 }
}

/// The result that entry value `code` of a `parallel*` keeps for child `index`, if it is
/// that child's.
fn finished_result(code: u32, index: usize) -> Option<Status> {
    let child = (code - 1) / 2;
    let status = if code % 2 == 1 {
        Status::Success
    } else {
        Status::Failure
    };
    (child as usize == index).then_some(status)
}

/// Which child of a `parallel*` entry value `code` is for, and its result.
pub fn finished_child(code: u32) -> (usize, Status) {
    let child = ((code - 1) / 2) as usize;
    (
        child,
        finished_result(code, child).expect("the code is the child's"),
    )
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
