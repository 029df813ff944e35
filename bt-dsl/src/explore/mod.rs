//! The state space of a tree: every state reachable from the initial one, by every path,
//! as LANGUAGE.md §6 defines them, for `btc fsm`, `btc verify` and the proofs of `bt!`.
//!
//! Between ticks a tree's behaviour depends only on its state: which action uses are
//! Running, the count of each Running `retry`/`repeat`, which Running `delay`s still
//! wait and the finished children (with their results) of each Running `parallel*`
//! (the index of a Running memory node is the position of its Running child, and a
//! timeout is Running exactly when its child is, so they need no entries of their own).
//! One tick from a state is a path: the results its leaf uses returned and, for each
//! resumed `timeout` and waiting `delay`, whether its time had passed (deadlines are
//! abstracted, as §6 prescribes: either way is a path). The explorer never walks
//! paths one by one: [`transfer`] computes, node by node, what a node can return from a
//! state, with which next state, guarded by which [`Guard`] (an and/or graph of results
//! that shares its parts), and counts paths by dynamic programming over those guards.
//!
//! Exploration is bounded by [`Limits`]: past them it stops with an [`ExploreError`],
//! never hangs or exhausts memory.

mod clock;
mod converge;
mod count;
mod flatten;
mod guard;
mod transfer;

pub mod fsm;
pub mod verify;
mod walk;
pub mod written;

use std::collections::HashMap;
use std::fmt;

pub use count::Count;
pub use flatten::{Flat, FlatKind, FlatNode, Use};
pub use guard::{Guard, GuardNode, Lit, conjunction};

use crate::ast::LeafKind;
use crate::interpret::Status;
use crate::ir::Program;

/// How many tree states an exploration may reach before it stops.
pub const MAX_STATES: usize = 100_000;

/// How many distinct outcomes (result and next state) one node may have from one state
/// before the exploration stops: wide `parallel` nodes multiply their children's.
pub const MAX_OUTCOMES: usize = 100_000;

/// How many steps an exploration may take: each outcome a transfer function builds (a
/// combination of a `parallel`'s children's outcomes, a path of a sequence that goes on,
/// a transition's part) is one, and so is each step of following a property along a
/// guard. The states and the outcomes of one node can stay under their limits while
/// their product does not (`parallel(1)` of eleven actions has 2^11 states and as many
/// outcomes from each), and the memory of the guards grows with it; this bounds the
/// product, so that an exploration past it stops in about a second and a few hundred
/// megabytes (`tests/BENCHMARKS.md`).
pub const MAX_WORK: u64 = 1_000_000;

/// How many steps the proofs of a build take at most ([`Limits::proofs`]): a tenth of
/// [`MAX_WORK`]. A million steps cost about 10 s of CPU in a debug build (26 s on a
/// loaded machine), and `bt!` runs its proofs in the compiler, which is built as the
/// project is: past this budget a build warns W0231 in one or two seconds, and
/// `btc verify` (built in release, with [`MAX_WORK`]) is where to decide the rest.
pub const PROOF_WORK: u64 = 100_000;

/// The bounds of an exploration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// At most this many reachable states.
    pub states: usize,
    /// At most this many outcomes of one node from one state.
    pub outcomes: usize,
    /// At most this many steps in all (see [`MAX_WORK`]).
    pub work: u64,
    /// `converges` looks at most at this many (tree state, partial world) pairs.
    pub pairs: usize,
}

impl Limits {
    /// The bounds of the proofs of a build (`bt!`, `bt_file!`): the default ones with
    /// [`PROOF_WORK`] steps and [`verify::PROOF_WORLD_PAIRS`] for `converges`, so that
    /// no tree holds a build for more than a few seconds.
    pub fn proofs() -> Limits {
        Limits {
            work: PROOF_WORK,
            pairs: verify::PROOF_WORLD_PAIRS,
            ..Limits::default()
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            states: MAX_STATES,
            outcomes: MAX_OUTCOMES,
            work: MAX_WORK,
            pairs: verify::MAX_WORLD_PAIRS,
        }
    }
}

/// Why an exploration stopped before it was complete.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ExploreError {
    /// More reachable states than [`Limits::states`].
    TooManyStates {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: usize,
    },
    /// More outcomes of one node than [`Limits::outcomes`].
    TooManyOutcomes {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: usize,
    },
    /// More steps than [`Limits::work`].
    TooMuchWork {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: u64,
    },
    /// More condition uses than convergence enumerates worlds for, or more literals
    /// than `requires` follows.
    TooManyConditions {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: usize,
    },
    /// More literals of the guards than convergence follows for its pairs
    /// ([`verify::STEPS_PER_PAIR`] per pair of [`Limits::pairs`]).
    TooManySteps {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: usize,
    },
    /// More (tree state, world) pairs than convergence looks at.
    TooManyPairs {
        /// The tree explored.
        tree: String,
        /// The limit that was reached.
        limit: usize,
    },
}

impl fmt::Display for ExploreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExploreError::TooManyStates { tree, limit } => write!(
                f,
                "tree `{tree}` has more than {}: the exploration stopped there",
                counted(*limit, "reachable state")
            ),
            ExploreError::TooManyOutcomes { tree, limit } => write!(
                f,
                "a node of tree `{tree}` has more than {} from one state: \
                 the exploration stopped there",
                counted(*limit, "distinct outcome")
            ),
            ExploreError::TooMuchWork { tree, limit } => write!(
                f,
                "exploring tree `{tree}` takes more than {}: the exploration stopped there \
                 (its states times the outcomes from each are too many)",
                counted(*limit, "step")
            ),
            ExploreError::TooManyConditions { tree, limit } => write!(
                f,
                "tree `{tree}` has more than {} to follow: the property is not decided",
                counted(*limit, "condition")
            ),
            ExploreError::TooManySteps { tree, limit } => write!(
                f,
                "convergence of tree `{tree}` follows more than {} of its guards: \
                 it is not decided",
                counted(*limit, "literal")
            ),
            ExploreError::TooManyPairs { tree, limit } => write!(
                f,
                "tree `{tree}` has more than {}: convergence is not decided",
                counted(*limit, "(state, world) pair")
            ),
        }
    }
}

impl std::error::Error for ExploreError {}

/// `n` and `thing`, in the plural unless `n` is 1: `1 tick`, `3 ticks`.
pub fn counted(n: impl fmt::Display, thing: &str) -> String {
    let n = n.to_string();
    if n == "1" {
        format!("1 {thing}")
    } else {
        format!("{n} {thing}s")
    }
}

/// A tree state between ticks: `(node, value)` for every flat node that holds state,
/// sorted by node, then value. An action use holds 1 while Running; a `retry`/`repeat`
/// holds its count while Running and the count is not zero; a `delay` holds 1 while it
/// waits; a Running `parallel*` holds one value per child that finished, saying which
/// and with what result.
pub type StateEntries = Vec<(usize, u32)>;

/// One reachable tree state.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct State {
    /// What the tree holds.
    pub entries: StateEntries,
    /// The FSM state's name: its Running actions, `idle` for the initial state.
    pub name: String,
}

/// Where a transition goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Target {
    /// The root returned Running, and the tree is in this state.
    State(usize),
    /// The root returned Success.
    Success,
    /// The root returned Failure.
    Failure,
}

/// One FSM transition: every path from `from` that leads to `to`.
#[derive(Debug, Clone)]
pub struct Transition {
    /// The index of the state it leaves.
    pub from: usize,
    /// Where it goes.
    pub to: Target,
    /// The paths that lead there.
    pub guard: Guard,
}

/// The canonical counts of §6, and the tree's size.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stats {
    /// The tree's nodes, each subtree use counted with the nodes of the tree it uses.
    pub nodes: usize,
    /// Reachable tree states, the initial one included.
    pub states: usize,
    /// Distinct (state, target) pairs.
    pub transitions: usize,
    /// Distinct paths, summed over all reachable states.
    pub paths: Count,
    /// The results on those paths: the literals of every guard written as a disjunction
    /// of conjunctions.
    pub literals: Count,
}

/// Everything reachable in one tree.
#[derive(Debug, Clone)]
pub struct Exploration<'p> {
    /// The program explored.
    pub program: &'p Program,
    /// The index of the tree explored.
    pub tree: usize,
    /// The tree with its subtree uses in place.
    pub flat: Flat<'p>,
    /// The reachable states, the initial one first, in breadth-first order.
    pub states: Vec<State>,
    /// The transitions, by state, in the order the paths first reach their targets.
    pub transitions: Vec<Transition>,
    /// For each state but the initial one, the transition by which breadth-first search
    /// first reached it: the last step of a shortest way there.
    pub reached_by: Vec<Option<usize>>,
    /// For each use of [`Flat::uses`], whether some path ticks it.
    pub ticked: Vec<bool>,
}

impl<'p> Exploration<'p> {
    /// The counts of §6.
    pub fn stats(&self) -> Stats {
        let mut paths = Count::zero();
        let mut literals = Count::zero();
        for transition in &self.transitions {
            paths = &paths + transition.guard.paths();
            literals = &literals + transition.guard.literals();
        }
        Stats {
            nodes: self.flat.nodes.len(),
            states: self.states.len(),
            transitions: self.transitions.len(),
            paths,
            literals,
        }
    }

    /// The tree's name.
    pub fn tree_name(&self) -> &'p str {
        &self.program.trees[self.tree].name.name
    }

    /// One result as a literal: `c` / `¬c` for a condition, `a=S` / `a=F` / `a=R` for an
    /// action, `timeout(2s) expired` / `¬timeout(2s) expired` and `delay(1s) passed` /
    /// `¬delay(1s) passed` for the way time went.
    pub fn lit_text(&self, lit: Lit) -> String {
        match lit {
            Lit::Leaf { use_, status } => {
                let use_ = &self.flat.uses[use_];
                match (use_.kind, status) {
                    (LeafKind::Condition, Status::Success) => use_.text.clone(),
                    (LeafKind::Condition, _) => format!("¬{}", use_.text),
                    (LeafKind::Action, status) => format!("{}={}", use_.text, status.letter()),
                }
            }
            Lit::Time { node, passed } => {
                let event = self.time_event(node);
                if passed { event } else { format!("¬{event}") }
            }
        }
    }

    /// One result as a run shows it: `object_close → F`, `timeout(2s) expired`,
    /// `delay(1s) not passed`.
    pub fn result_text(&self, lit: Lit) -> String {
        match lit {
            Lit::Leaf { use_, status } => {
                format!("{} → {}", self.flat.uses[use_].text, status.letter())
            }
            Lit::Time { node, passed: true } => self.time_event(node),
            Lit::Time {
                node,
                passed: false,
            } => {
                let mut event = self.time_event(node);
                let last = event.rfind(' ').map_or(0, |at| at + 1);
                event.insert_str(last, "not ");
                event
            }
        }
    }

    /// What passing time does to the timing node at flat node `node`: `timeout(2s)
    /// expired`, `delay(1s) passed`.
    fn time_event(&self, node: usize) -> String {
        let word = match self.flat.nodes[node].kind {
            FlatKind::Decorator(crate::ir::Decorator::Timeout(_)) => "expired",
            _ => "passed",
        };
        format!("{} {word}", self.flat.label(node))
    }

    /// The root results some path reaches from some reachable state, in the order
    /// Success, Failure, Running.
    pub fn root_results(&self) -> Vec<Status> {
        let mut out = Vec::new();
        for (status, target) in [
            (Status::Success, Some(Target::Success)),
            (Status::Failure, Some(Target::Failure)),
            (Status::Running, None),
        ] {
            let reached = self.transitions.iter().any(|t| match target {
                Some(target) => t.to == target,
                None => matches!(t.to, Target::State(_)),
            });
            if reached {
                out.push(status);
            }
        }
        out
    }

    /// The transitions from the initial state to `state`, along a shortest way there.
    pub fn way_to(&self, state: usize) -> Vec<usize> {
        let mut way = Vec::new();
        let mut at = state;
        while let Some(transition) = self.reached_by[at] {
            way.push(transition);
            at = self.transitions[transition].from;
        }
        way.reverse();
        way
    }
}

/// Explores tree `tree` of `program` within `limits`.
///
/// # Panics
/// When `tree` is not an index into `program.trees`.
pub fn explore(
    program: &Program,
    tree: usize,
    limits: Limits,
) -> Result<Exploration<'_>, ExploreError> {
    let flat = Flat::new(program, tree);
    let tree_name = program.trees[tree].name.name.clone();
    let mut transfer = transfer::Transfer::new(&flat, limits, &tree_name);
    let mut states: Vec<StateEntries> = vec![Vec::new()];
    let mut index: HashMap<StateEntries, usize> = HashMap::from([(Vec::new(), 0)]);
    let mut reached_by = vec![None];
    let mut transitions = Vec::new();
    let mut at = 0;
    while at < states.len() {
        let outcomes = transfer.tick(flat.root, &states[at])?;
        transfer.spend(outcomes.len())?;
        let mut targets: Vec<(Target, Vec<Guard>)> = Vec::new();
        // A wide parallel has as many targets as outcomes: looked up, not searched.
        let mut target_at: HashMap<Target, usize> = HashMap::new();
        for outcome in outcomes.iter() {
            let target = match outcome.status {
                Status::Success => Target::Success,
                Status::Failure => Target::Failure,
                Status::Running => match index.get(&outcome.next) {
                    Some(&known) => Target::State(known),
                    None => {
                        if states.len() >= limits.states {
                            return Err(ExploreError::TooManyStates {
                                tree: tree_name,
                                limit: limits.states,
                            });
                        }
                        let new = states.len();
                        index.insert(outcome.next.clone(), new);
                        states.push(outcome.next.clone());
                        // The transition that reaches it is the one about to be pushed
                        // for this target, numbered below.
                        reached_by.push(Some(usize::MAX));
                        Target::State(new)
                    }
                },
            };
            match target_at.get(&target) {
                Some(&i) => targets[i].1.push(outcome.guard.clone()),
                None => {
                    target_at.insert(target, targets.len());
                    targets.push((target, vec![outcome.guard.clone()]));
                }
            }
        }
        for (target, guards) in targets {
            if let Target::State(to) = target
                && reached_by[to] == Some(usize::MAX)
            {
                reached_by[to] = Some(transitions.len());
            }
            transitions.push(Transition {
                from: at,
                to: target,
                guard: Guard::any(guards),
            });
        }
        at += 1;
    }
    let ticked = transfer.into_ticked();
    let states = name_states(&flat, states);
    Ok(Exploration {
        program,
        tree,
        flat,
        states,
        transitions,
        reached_by,
        ticked,
    })
}

/// An entry of a state that is not a Running action, for a state's name: `retry(3):1`
/// (a count), `delay(1s) waiting`, `parallel*(2): a=S` (a finished child's result).
fn entry_text(flat: &Flat<'_>, node: usize, value: u32) -> String {
    let label = flat.label(node);
    match flat.nodes[node].kind {
        FlatKind::Decorator(crate::ir::Decorator::Delay(_)) => format!("{label} waiting"),
        FlatKind::Parallel { .. } => {
            let (child, status) = transfer::finished_child(value);
            let child = flat.nodes[node].children[child];
            format!("{label}: {}={}", flat.label(child), status.letter())
        }
        _ => format!("{label}:{value}"),
    }
}

/// Names each state by its Running actions and waiting delays (`idle` when none),
/// adding the counts of Running `retry`/`repeat` nodes and the finished children of
/// Running `parallel*` nodes where two states would share a name, and a number where
/// they still would.
fn name_states(flat: &Flat<'_>, states: Vec<StateEntries>) -> Vec<State> {
    let base: Vec<String> = states
        .iter()
        .map(|entries| {
            // A waiting delay is Running as an action is: its time is passing.
            let actions: Vec<String> = entries
                .iter()
                .filter_map(|&(node, value)| match flat.nodes[node].kind {
                    FlatKind::Leaf { use_ } => Some(flat.uses[use_].text.clone()),
                    FlatKind::Decorator(crate::ir::Decorator::Delay(_)) => {
                        Some(entry_text(flat, node, value))
                    }
                    _ => None,
                })
                .collect();
            if actions.is_empty() {
                "idle".to_owned()
            } else {
                actions.join(", ")
            }
        })
        .collect();
    let shared = |names: &[String], i: usize| names.iter().filter(|n| **n == names[i]).count() > 1;
    let counted: Vec<String> = (0..states.len())
        .map(|i| {
            if !shared(&base, i) {
                return base[i].clone();
            }
            let counts: Vec<String> = states[i]
                .iter()
                .filter(|&&(node, _)| {
                    !matches!(
                        flat.nodes[node].kind,
                        FlatKind::Leaf { .. } | FlatKind::Decorator(crate::ir::Decorator::Delay(_))
                    )
                })
                .map(|&(node, value)| entry_text(flat, node, value))
                .collect();
            if counts.is_empty() {
                base[i].clone()
            } else {
                format!("{} [{}]", base[i], counts.join(", "))
            }
        })
        .collect();
    let mut seen: HashMap<&str, usize> = HashMap::new();
    let names: Vec<String> = counted
        .iter()
        .enumerate()
        .map(|(i, name)| {
            if !shared(&counted, i) {
                return name.clone();
            }
            let n = seen.entry(name.as_str()).or_insert(0);
            *n += 1;
            format!("{name} #{n}")
        })
        .collect();
    states
        .into_iter()
        .zip(names)
        .map(|(entries, name)| State { entries, name })
        .collect()
}

#[cfg(test)]
mod tests;
// The replays read counterexamples back as scripts, which come with the `cli` feature.
#[cfg(all(test, feature = "cli"))]
mod verify_tests;
