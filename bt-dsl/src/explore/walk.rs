//! Following the paths of a guard with a small automaton beside them, without listing
//! the paths: for `requires` (which literals a tick has seen) and for convergence (the
//! world, which the effects of actions change as the tick goes on).
//!
//! The automaton's state after a guard, from a given state before it, is a set that
//! depends only on the guard and that state, so it is computed once per shared part of
//! the guard and state: the work grows with the guard's size, not with its paths.

use std::collections::HashMap;
use std::hash::Hash;
use std::rc::Rc;

use super::guard::{Guard, GuardNode, Lit};

/// An automaton that reads the results of a path in order.
pub trait Monitor {
    /// Its state.
    type State: Copy + Eq + Hash + Ord;

    /// The state after `lit`, or `None` when no path can go on with it.
    fn step(&self, state: Self::State, lit: Lit) -> Option<Self::State>;
}

/// The states after the paths of one guard from one state, by (guard, state).
type Memo<S> = HashMap<(*const (), S), Rc<Vec<S>>>;

/// The states a monitor can be in after the paths of guards, memoised.
pub struct Walk<'m, M: Monitor> {
    monitor: &'m M,
    memo: Memo<M::State>,
    /// The (guard, state) pairs computed: the memo's size, for the caller's budget.
    steps: u64,
}

impl<'m, M: Monitor> Walk<'m, M> {
    /// A walk with `monitor`.
    pub fn new(monitor: &'m M) -> Self {
        Walk {
            monitor,
            memo: HashMap::new(),
            steps: 0,
        }
    }

    /// How many (guard part, state) pairs the walk has computed so far: what its time
    /// and memory grow with.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The states after some path of `guard`, from `from`, sorted.
    pub fn reach(&mut self, guard: &Guard, from: M::State) -> Rc<Vec<M::State>> {
        let key = (guard.id(), from);
        if let Some(known) = self.memo.get(&key) {
            return known.clone();
        }
        let mut out: Vec<M::State> = match guard.node() {
            GuardNode::True => vec![from],
            GuardNode::Lit(lit) => self.monitor.step(from, *lit).into_iter().collect(),
            GuardNode::And(parts) => self.reach_seq(parts, from),
            GuardNode::Or(parts) => {
                let mut all = Vec::new();
                for part in parts {
                    all.extend(self.reach(part, from).iter().copied());
                }
                all
            }
        };
        out.sort_unstable();
        out.dedup();
        let out = Rc::new(out);
        self.steps += 1;
        self.memo.insert(key, out.clone());
        out
    }

    fn reach_seq(&mut self, parts: &[Guard], from: M::State) -> Vec<M::State> {
        let mut states = vec![from];
        for part in parts {
            let mut next = Vec::new();
            for state in states {
                next.extend(self.reach(part, state).iter().copied());
            }
            next.sort_unstable();
            next.dedup();
            states = next;
        }
        states
    }

    /// One path of `guard` that takes the monitor from `from` to `to`, if there is one.
    pub fn path(&mut self, guard: &Guard, from: M::State, to: M::State) -> Option<Vec<Lit>> {
        if !self.reach(guard, from).contains(&to) {
            return None;
        }
        match guard.node() {
            GuardNode::True => Some(Vec::new()),
            GuardNode::Lit(lit) => Some(vec![*lit]),
            GuardNode::And(parts) => self.path_seq(parts, from, to),
            GuardNode::Or(parts) => parts.iter().find_map(|part| self.path(part, from, to)),
        }
    }

    fn path_seq(&mut self, parts: &[Guard], from: M::State, to: M::State) -> Option<Vec<Lit>> {
        let Some((first, rest)) = parts.split_first() else {
            return (from == to).then(Vec::new);
        };
        let middles = self.reach(first, from);
        for &middle in middles.iter() {
            let reaches = if rest.is_empty() {
                middle == to
            } else {
                self.reach_seq(rest, middle).contains(&to)
            };
            if reaches {
                let mut head = self.path(first, from, middle)?;
                head.extend(self.path_seq(rest, middle, to)?);
                return Some(head);
            }
        }
        None
    }
}
