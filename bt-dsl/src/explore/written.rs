//! The proof that no variable is read before it is written (LANGUAGE.md §7).
//!
//! Definite assignment as a dataflow fact over the explorer's state space: beside each
//! reachable tree state goes the set of variables written so far, one bit per variable
//! that some use reads and that has no value. A tick from a (state, written) pair
//! follows the paths of each transition's guard with a [`Monitor`] that adds a bit when
//! a use that writes the variable returns Success, and flags a use that reads a variable
//! whose bit is not set. A finished root starts again from the initial state with the
//! bits it had: variables are never reset. The pairs are explored breadth first, so the
//! first flagged read found has a shortest way there, which becomes a `btc run` script.
//!
//! Trees without such reads are not explored at all: their proof is empty.

use std::collections::{HashMap, VecDeque};

use super::walk::{Monitor, Walk};
use super::{Exploration, ExploreError, Limits, Lit, Target};
use crate::ast::Span;
use crate::diagnostic::{Code, Diagnostic};
use crate::interpret::Status;
use crate::ir::Program;

/// How many variables one tree's proof follows: the bits of a `u64`.
pub const MAX_TRACKED: usize = 64;

/// How many (tree state, written set) pairs one proof visits before it gives up.
pub const MAX_PAIRS: usize = super::MAX_STATES;

/// A read that may find its variable unwritten.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnwrittenRead {
    /// The variable, named as `btc run` names it (`target`, `GoTo(target).path`).
    pub var: String,
    /// The reading argument.
    pub span: Span,
    /// The leaf use that reads, as written.
    pub use_text: String,
    /// The ticks of a run that reaches the read.
    pub counterexample: super::verify::Counterexample,
}

/// What the proof of one tree found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Every read of every variable is preceded by a write on every history.
    Proved,
    /// These reads are not.
    Refuted(Vec<UnwrittenRead>),
    /// The exploration stopped at a limit: these reads are not decided.
    Undecided {
        /// The reads left open, with the variable each reads.
        reads: Vec<(String, Span)>,
        /// Why it stopped.
        reason: String,
    },
}

/// The variables a proof follows and the reads and writes of each leaf use, by bit.
struct Tracked {
    /// For each flat use, the bits it reads, with the reading argument's span.
    reads: Vec<Vec<(u32, Span)>>,
    /// For each flat use, the bits a Success of it sets.
    writes: Vec<u64>,
    /// Each bit's variable name.
    names: Vec<String>,
}

/// The proof's automaton: the written bits, and the first flagged read of the tick
/// (`use << 6 | bit`, plus one; zero for none). Reads in `excused` are not flagged
/// again, so that each round finds a read not found before.
struct Written<'t> {
    tracked: &'t Tracked,
    excused: &'t [(usize, u32)],
}

impl Monitor for Written<'_> {
    type State = (u64, u32);

    fn step(&self, (bits, flagged): (u64, u32), lit: Lit) -> Option<(u64, u32)> {
        let Lit::Leaf { use_, status } = lit else {
            return Some((bits, flagged));
        };
        let mut flagged = flagged;
        if flagged == 0 {
            for (bit, _) in &self.tracked.reads[use_] {
                if bits & (1 << bit) == 0 && !self.excused.contains(&(use_, *bit)) {
                    flagged = ((use_ as u32) << 6 | bit) + 1;
                    break;
                }
            }
        }
        let bits = match status {
            Status::Success => bits | self.tracked.writes[use_],
            _ => bits,
        };
        Some((bits, flagged))
    }
}

/// Whether tree `tree` of `program` has a read to prove: a use that reads a variable
/// without a value (the root's ports are the program's to set, so exempt).
pub fn has_reads(program: &Program, tree: usize) -> bool {
    let (vars, uses) = crate::interpret::use_data(program, tree);
    uses.iter()
        .flat_map(|data| &data.reads)
        .any(|(v, _)| !vars.written[*v])
}

fn tracked(program: &Program, tree: usize) -> Result<Tracked, Vec<(String, Span)>> {
    let (vars, uses) = crate::interpret::use_data(program, tree);
    let mut bit_of: HashMap<usize, u32> = HashMap::new();
    let mut names = Vec::new();
    for (v, _) in uses.iter().flat_map(|data| &data.reads) {
        if !vars.written[*v] && !bit_of.contains_key(v) {
            bit_of.insert(*v, names.len() as u32);
            names.push(vars.names[*v].clone());
        }
    }
    if names.len() > MAX_TRACKED {
        let reads = uses
            .iter()
            .flat_map(|data| &data.reads)
            .filter(|(v, _)| bit_of.contains_key(v))
            .map(|(v, span)| (vars.names[*v].clone(), span.clone()))
            .collect();
        return Err(reads);
    }
    let reads = uses
        .iter()
        .map(|data| {
            data.reads
                .iter()
                .filter_map(|(v, span)| Some((*bit_of.get(v)?, span.clone())))
                .collect()
        })
        .collect();
    let writes = uses
        .iter()
        .map(|data| {
            data.writes
                .iter()
                .filter_map(|v| bit_of.get(v))
                .fold(0u64, |acc, bit| acc | 1 << bit)
        })
        .collect();
    Ok(Tracked {
        reads,
        writes,
        names,
    })
}

/// Proves that tree `tree`, run as the root, never reads a variable before writing it.
pub fn prove_tree(program: &Program, tree: usize, limits: Limits) -> Outcome {
    if !has_reads(program, tree) {
        return Outcome::Proved;
    }
    let tracked = match tracked(program, tree) {
        Ok(tracked) => tracked,
        Err(reads) => {
            return Outcome::Undecided {
                reads,
                reason: format!("the tree reads more than {MAX_TRACKED} variables"),
            };
        }
    };
    let exploration = match super::explore(program, tree, limits) {
        Ok(exploration) => exploration,
        Err(error) => return undecided(&tracked, &error),
    };
    let mut excused: Vec<(usize, u32)> = Vec::new();
    let mut found = Vec::new();
    // One round per flagged read: the reads a round flags are excused in the next.
    loop {
        match round(&exploration, &tracked, &excused, limits) {
            Ok(None) => break,
            Ok(Some((read, ticks))) => {
                let (use_, bit) = read;
                let span = tracked.reads[use_]
                    .iter()
                    .find(|(b, _)| *b == bit)
                    .map(|(_, span)| span.clone())
                    .expect("a flagged read is a read of the use");
                excused.push(read);
                // Another instance of the same argument is the same mistake.
                if found.iter().any(|r: &UnwrittenRead| r.span == span) {
                    continue;
                }
                found.push(UnwrittenRead {
                    var: tracked.names[bit as usize].clone(),
                    span,
                    use_text: exploration.flat.uses[use_].text.clone(),
                    counterexample: super::verify::Counterexample::new(&exploration, ticks),
                });
            }
            Err(error) => return undecided(&tracked, &error),
        }
    }
    if found.is_empty() {
        Outcome::Proved
    } else {
        Outcome::Refuted(found)
    }
}

fn undecided(tracked: &Tracked, error: &ExploreError) -> Outcome {
    let mut reads = Vec::new();
    for use_reads in &tracked.reads {
        for (bit, span) in use_reads {
            reads.push((tracked.names[*bit as usize].clone(), span.clone()));
        }
    }
    Outcome::Undecided {
        reads,
        reason: error.to_string(),
    }
}

/// The ticks that lead to the first flagged read, breadth first over (state, written)
/// pairs, with the read (`(use, bit)`); `None` when no read is flagged.
#[allow(clippy::type_complexity)]
fn round(
    exploration: &Exploration<'_>,
    tracked: &Tracked,
    excused: &[(usize, u32)],
    limits: Limits,
) -> Result<Option<((usize, u32), Vec<(usize, Vec<Lit>)>)>, ExploreError> {
    let monitor = Written { tracked, excused };
    let mut walk = Walk::new(&monitor);
    let mut from_state: Vec<Vec<usize>> = vec![Vec::new(); exploration.states.len()];
    for (t, transition) in exploration.transitions.iter().enumerate() {
        from_state[transition.from].push(t);
    }
    // Each pair, and how it was first reached: (pair, transition, bits before).
    let mut pairs: Vec<(usize, u64)> = vec![(0, 0)];
    let mut reached: Vec<Option<(usize, usize)>> = vec![None];
    let mut index: HashMap<(usize, u64), usize> = HashMap::from([((0, 0), 0)]);
    let mut queue = VecDeque::from([0usize]);
    while let Some(at) = queue.pop_front() {
        let (state, bits) = pairs[at];
        for &t in &from_state[state] {
            let transition = &exploration.transitions[t];
            let ends = walk.reach(&transition.guard, (bits, 0));
            if let Some(&bad) = ends.iter().find(|(_, flagged)| *flagged != 0) {
                let mut ticks = way(exploration, &mut walk, &pairs, &reached, at);
                let path = walk
                    .path(&transition.guard, (bits, 0), bad)
                    .expect("a path reaches it");
                ticks.push((state, path));
                let code = bad.1 - 1;
                return Ok(Some((((code >> 6) as usize, code & 63), ticks)));
            }
            for &(next_bits, _) in ends.iter() {
                let next_state = match transition.to {
                    Target::State(s) => s,
                    // A finished root starts again from the initial state, its
                    // variables as they are.
                    Target::Success | Target::Failure => 0,
                };
                if index.contains_key(&(next_state, next_bits)) {
                    continue;
                }
                if pairs.len() >= limits.states.min(MAX_PAIRS) {
                    return Err(ExploreError::TooManyStates {
                        tree: exploration.tree_name().to_owned(),
                        limit: limits.states.min(MAX_PAIRS),
                    });
                }
                index.insert((next_state, next_bits), pairs.len());
                pairs.push((next_state, next_bits));
                reached.push(Some((at, t)));
                queue.push_back(pairs.len() - 1);
            }
        }
    }
    Ok(None)
}

/// The ticks from the first pair to pair `at`, each a path that gives the next pair's
/// bits.
fn way(
    exploration: &Exploration<'_>,
    walk: &mut Walk<'_, Written<'_>>,
    pairs: &[(usize, u64)],
    reached: &[Option<(usize, usize)>],
    at: usize,
) -> Vec<(usize, Vec<Lit>)> {
    let mut steps = Vec::new();
    let mut here = at;
    while let Some((before, t)) = reached[here] {
        steps.push((before, t, pairs[here].1));
        here = before;
    }
    steps.reverse();
    steps
        .into_iter()
        .map(|(before, t, bits_after)| {
            let (state, bits) = pairs[before];
            let guard = &exploration.transitions[t].guard;
            let end = walk
                .reach(guard, (bits, 0))
                .iter()
                .copied()
                .find(|&(b, flagged)| b == bits_after && flagged == 0)
                .expect("the pair was reached by this transition");
            let path = walk.path(guard, (bits, 0), end).expect("a path reaches it");
            (state, path)
        })
        .collect()
}

/// The proofs of a program: every tree that can be run (not a template, not an
/// instance) run as the root. A read that may find its variable unwritten is an error at
/// the reading argument, with a `btc run` script that reaches it; a read the exploration
/// could not decide, a warning. A read found from two roots is reported once.
pub fn prove(program: &Program) -> Vec<Diagnostic> {
    let mut out: Vec<Diagnostic> = Vec::new();
    let mut seen: Vec<Span> = Vec::new();
    for (tree, def) in program.source_trees() {
        if def.is_template() {
            continue;
        }
        let name = &def.name.name;
        match prove_tree(program, tree, Limits::default()) {
            Outcome::Proved => {}
            Outcome::Refuted(reads) => {
                for read in reads {
                    if seen.contains(&read.span) {
                        continue;
                    }
                    seen.push(read.span.clone());
                    let ce = &read.counterexample;
                    out.push(
                        Diagnostic::new(
                            Code::ReadBeforeWrite,
                            format!(
                                "`{}` may read `{}` before anything wrote it, when `{name}` runs; a run that does ({}, a `btc run` script): {}",
                                read.use_text,
                                read.var,
                                super::counted(ce.ticks.len(), "tick"),
                                ce.script_json()
                            ),
                            read.span.clone(),
                            "read here, maybe unwritten",
                        )
                        .with_help(format!(
                            "write it first on every way here (an `out` of a use that succeeds before), or give it a value: `var {}: .. = ..`",
                            read.var.rsplit('.').next().unwrap_or(&read.var)
                        )),
                    );
                }
            }
            Outcome::Undecided { reads, reason } => {
                for (var, span) in reads {
                    if seen.contains(&span) {
                        continue;
                    }
                    seen.push(span.clone());
                    out.push(
                        Diagnostic::new(
                            Code::ReadNotProved,
                            format!("could not prove that `{var}` is written before this read: {reason}"),
                            span,
                            "not proved",
                        )
                        .with_help("give the variable a value (`var x: T = ..`), which is then always written"),
                    );
                }
            }
        }
    }
    out
}
