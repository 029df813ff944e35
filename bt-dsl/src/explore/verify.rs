//! `btc verify` and the proofs of `bt!`: the properties of `assert` items (LANGUAGE.md
//! §6), proved or refuted over an exploration, each refutation with a counterexample
//! that `btc run` replays.

use std::collections::HashMap;
use std::time::Duration;

use super::converge::converges;
pub use super::converge::{
    MAX_WORLD_CONDITIONS, MAX_WORLD_PAIRS, PROOF_WORLD_PAIRS, STEPS_PER_PAIR,
};
use super::fsm::json_string;
use super::walk::{Monitor, Walk};
use super::{Exploration, ExploreError, FlatKind, Limits, Lit, explore};
use crate::ast::Span;
use crate::diagnostic::{Code, Diagnostic};
use crate::interpret::{Status, canonical, leaf_uses};
use crate::ir::{LeafRef, Program, PropertyKind};

/// `requires` follows which of its literals a tick has seen: at most this many.
pub const MAX_REQUIRED_LITERALS: usize = 31;

/// What exploring a tree says about it.
#[derive(Debug, Clone)]
pub struct Report<'p> {
    /// The exploration the verdicts come from.
    pub exploration: Exploration<'p>,
    /// One verdict per property of the tree's `assert` items, in source order.
    pub verdicts: Vec<Verdict>,
}

/// Whether one property holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verdict {
    /// The property in canonical form.
    pub property: String,
    /// The property as written.
    pub span: Span,
    /// The counterexample when the property is refuted; `None` when it holds or is
    /// undecided.
    pub counterexample: Option<Counterexample>,
    /// Why the property is neither proved nor refuted: its check went past its limits
    /// (for `converges`, [`Limits::pairs`]). The other properties are still decided.
    pub undecided: Option<ExploreError>,
}

impl Verdict {
    /// Whether the property holds: proved, not refuted and not undecided.
    pub fn holds(&self) -> bool {
        self.counterexample.is_none() && self.undecided.is_none()
    }
}

/// A run that shows a property is false: the results of every tick from the initial
/// state, as a `btc run` script replays them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Counterexample {
    /// The results each tick saw, in order.
    pub ticks: Vec<Vec<Lit>>,
    /// For `converges`: the world as each tick began (condition use, value).
    pub worlds: Option<Vec<Vec<(String, bool)>>>,
    /// The script: for each leaf key of the tree, its statuses in order.
    pub script: Vec<(String, Vec<Status>)>,
    /// For a tree that reads the clock: the clock's name and the time of each tick.
    pub clock: Option<(String, Vec<Duration>)>,
    /// Whether the clock's times make every timing node go as the ticks say. The
    /// abstraction of deadlines (LANGUAGE.md §6) admits orders of deadlines that no
    /// clock gives; such a counterexample is false for the abstraction only.
    pub realisable: bool,
}

impl Counterexample {
    /// The counterexample of `ticks`: for each, the state it starts from and its results.
    pub(super) fn new(
        exploration: &Exploration<'_>,
        ticks: Vec<(usize, Vec<Lit>)>,
    ) -> Counterexample {
        let uses = leaf_uses(exploration.program, exploration.tree);
        let mut script: Vec<(String, Vec<Status>)> = uses
            .into_iter()
            .map(|(_, text)| (text, Vec::new()))
            .collect();
        let index: HashMap<String, usize> = script
            .iter()
            .enumerate()
            .map(|(i, (text, _))| (canonical(text), i))
            .collect();
        for (use_, status) in ticks
            .iter()
            .flat_map(|(_, lits)| lits)
            .filter_map(|lit| match *lit {
                Lit::Leaf { use_, status } => Some((use_, status)),
                Lit::Time { .. } => None,
            })
        {
            let text = canonical(&exploration.flat.uses[use_].text);
            if let Some(&i) = index.get(&text) {
                script[i].1.push(status);
            }
        }
        // A leaf no tick reaches still needs a key: any status will do.
        for (_, statuses) in &mut script {
            if statuses.is_empty() {
                statuses.push(Status::Failure);
            }
        }
        let program = exploration.program;
        let clock_name = program
            .leaves
            .as_ref()
            .and_then(|leaves| leaves.clock.as_ref())
            .filter(|_| program.reads_clock(exploration.tree))
            .map(|clock| clock.name.clone());
        let (clock, realisable) = match clock_name {
            Some(name) => {
                let (times, realisable) = super::clock::times(exploration, &ticks);
                (Some((name, times)), realisable)
            }
            None => (None, true),
        };
        Counterexample {
            ticks: ticks.into_iter().map(|(_, lits)| lits).collect(),
            worlds: None,
            script,
            clock,
            realisable,
        }
    }

    /// The script as JSON: `{"object_close": ["F", "S"], ...}`.
    pub fn script_json(&self) -> String {
        let entries: Vec<String> = self
            .script
            .iter()
            .map(|(key, statuses)| {
                let statuses: Vec<String> = statuses
                    .iter()
                    .map(|s| format!("\"{}\"", s.letter()))
                    .collect();
                format!("{}: [{}]", json_string(key), statuses.join(", "))
            })
            .chain(self.clock.iter().map(|(name, times)| {
                let times: Vec<String> = times
                    .iter()
                    .map(|&t| json_string(&crate::resolve::duration::text(t)))
                    .collect();
                format!("{}: [{}]", json_string(name), times.join(", "))
            }))
            .collect();
        format!("{{{}}}", entries.join(", "))
    }

    /// The counterexample as JSON: `{"script": {..}, "ticks": K}`, with `"world"` (one
    /// object of condition values per tick) for convergence, and `"realisable": false`
    /// when no clock makes the timing nodes go as the ticks say.
    pub fn to_json(&self) -> String {
        let mut out = format!(
            "{{\"script\": {}, \"ticks\": {}",
            self.script_json(),
            self.ticks.len()
        );
        if let Some(worlds) = &self.worlds {
            let worlds: Vec<String> = worlds
                .iter()
                .map(|world| {
                    let values: Vec<String> = world
                        .iter()
                        .map(|(name, value)| format!("{}: {value}", json_string(name)))
                        .collect();
                    format!("{{{}}}", values.join(", "))
                })
                .collect();
            out.push_str(&format!(", \"world\": [{}]", worlds.join(", ")));
        }
        if !self.realisable {
            out.push_str(", \"realisable\": false");
        }
        out.push('}');
        out
    }
}

impl Report<'_> {
    /// Whether every property holds.
    pub fn all_hold(&self) -> bool {
        self.verdicts.iter().all(Verdict::holds)
    }

    /// The spans of the leaf uses that no path ticks, in source order, each once (a use
    /// inside a subtree counts as ticked when any copy of it is).
    pub fn unreachable(&self) -> Vec<(String, Span)> {
        let flat = &self.exploration.flat;
        let mut out: Vec<(String, Span)> = Vec::new();
        for (use_, _) in flat.uses.iter().zip(&self.exploration.ticked) {
            let ticked_somewhere = flat
                .uses
                .iter()
                .zip(&self.exploration.ticked)
                .any(|(other, &ticked)| ticked && other.span == use_.span);
            if !ticked_somewhere && !out.iter().any(|(_, span)| *span == use_.span) {
                out.push((use_.text.clone(), use_.span.clone()));
            }
        }
        out.sort_by_key(|(_, span)| span.start);
        out
    }

    /// A warning for every leaf use that no path ticks.
    pub fn unreachable_warnings(&self) -> Vec<Diagnostic> {
        let tree = self.exploration.tree_name();
        self.unreachable()
            .into_iter()
            .map(|(text, span)| {
                Diagnostic::new(
                    Code::UnreachableUse,
                    format!("`{text}` is never ticked in tree `{tree}`"),
                    span,
                    "no path from any reachable state ticks this",
                )
                .with_help("the nodes before it decide every tick first; `btc fsm` shows the paths")
            })
            .collect()
    }

    /// The report as one JSON object: `tree`, `states`, `results` (the root results some
    /// tick reaches), `properties` (`property`, `holds`, `counterexample`) and
    /// `unreachable` (the call texts of the uses never ticked).
    pub fn to_json(&self) -> String {
        let properties: Vec<String> = self
            .verdicts
            .iter()
            .map(|verdict| {
                if let Some(error) = &verdict.undecided {
                    return format!(
                        "{{\"property\": {}, \"holds\": null, \"counterexample\": null, \"undecided\": {}}}",
                        json_string(&verdict.property),
                        json_string(&error.to_string())
                    );
                }
                format!(
                    "{{\"property\": {}, \"holds\": {}, \"counterexample\": {}}}",
                    json_string(&verdict.property),
                    verdict.holds(),
                    verdict
                        .counterexample
                        .as_ref()
                        .map_or("null".to_owned(), Counterexample::to_json)
                )
            })
            .collect();
        let results: Vec<String> = self
            .exploration
            .root_results()
            .iter()
            .map(|s| json_string(&s.to_string()))
            .collect();
        let unreachable: Vec<String> = self
            .unreachable()
            .iter()
            .map(|(text, _)| json_string(text))
            .collect();
        format!(
            "{{\"tree\": {}, \"states\": {}, \"results\": [{}], \"properties\": [{}], \"unreachable\": [{}]}}",
            json_string(self.exploration.tree_name()),
            self.exploration.states.len(),
            results.join(", "),
            properties.join(", "),
            unreachable.join(", ")
        )
    }
}

/// Explores tree `tree` of `program` and decides every property that its `assert` items
/// state.
pub fn verify(program: &Program, tree: usize, limits: Limits) -> Result<Report<'_>, ExploreError> {
    let exploration = explore(program, tree, limits)?;
    let mut verdicts = Vec::new();
    for property in program
        .asserts
        .iter()
        .filter(|assert| assert.tree == tree)
        .flat_map(|assert| &assert.properties)
    {
        // A property that names tree parameters holds when it holds for every instance;
        // the first instance refuted gives the counterexample. A check past its limits
        // leaves its own property undecided, not the others.
        let mut counterexample = None;
        let mut undecided = None;
        for kind in &property.instances {
            counterexample = match kind {
                PropertyKind::Requires { leaf, conditions } => {
                    requires(&exploration, leaf, conditions, limits.work)?
                }
                PropertyKind::Exclusive(uses) => exclusive(&exploration, uses),
                PropertyKind::Converges => {
                    converges(&exploration, limits.pairs).unwrap_or_else(|error| {
                        undecided = Some(error);
                        None
                    })
                }
            };
            if counterexample.is_some() {
                undecided = None;
                break;
            }
        }
        verdicts.push(Verdict {
            property: property.text.clone(),
            span: property.span.clone(),
            counterexample,
            undecided,
        });
    }
    Ok(Report {
        exploration,
        verdicts,
    })
}

/// The proofs of a build: every `assert` item of `program` decided within
/// [`Limits::proofs`]; a refuted property is an error at the property with its
/// counterexample, a property whose check goes past its budget a warning at the
/// property (`W0235`), an exploration past its limits an error at each item of the
/// tree, and a leaf use of an asserted tree that is never ticked a warning.
pub fn prove(program: &Program) -> Vec<Diagnostic> {
    prove_within(program, Limits::proofs())
}

/// [`prove`] within `limits`.
pub fn prove_within(program: &Program, limits: Limits) -> Vec<Diagnostic> {
    let mut trees: Vec<usize> = program.asserts.iter().map(|a| a.tree).collect();
    trees.sort_unstable();
    trees.dedup();
    let mut out = Vec::new();
    // A use never ticked in a subtree is never ticked in the trees that use it either.
    let mut warned = std::collections::HashSet::new();
    for tree in trees {
        let name = &program.trees[tree].name.name;
        match verify(program, tree, limits) {
            Ok(report) => {
                let mut warnings = report.unreachable_warnings();
                warnings.retain(|warning| warned.insert(warning.span()));
                out.extend(warnings);
                for verdict in &report.verdicts {
                    if let Some(error) = &verdict.undecided {
                        out.push(not_proved(name, verdict, error));
                        continue;
                    }
                    let Some(counterexample) = &verdict.counterexample else {
                        continue;
                    };
                    out.push(
                        Diagnostic::new(
                            Code::PropertyRefuted,
                            format!(
                                "`{}` does not hold for tree `{name}`; counterexample ({}, a `btc run` script): {}",
                                verdict.property,
                                super::counted(counterexample.ticks.len(), "tick"),
                                counterexample.script_json()
                            ),
                            verdict.span.clone(),
                            "refuted",
                        )
                        .with_help(if counterexample.realisable {
                            format!(
                                "`btc verify FILE --tree {name}` explains it; `btc run` replays the script"
                            )
                        } else {
                            format!(
                                "no clock gives these deadlines in this order, so no run shows it: \
                                 `btc verify FILE --tree {name}` explains it"
                            )
                        }),
                    );
                }
            }
            // A build must not fail, or take minutes, because a tree is large: past the
            // budget of steps, its properties are said to be unproved, and `btc verify`
            // (which has no such budget to keep to) is where to decide them.
            Err(error @ ExploreError::TooMuchWork { .. }) => {
                for assert in program.asserts.iter().filter(|a| a.tree == tree) {
                    out.push(
                        Diagnostic::new(
                            Code::ProofBudget,
                            format!("the properties of tree `{name}` are not proved: {error}"),
                            assert.span.clone(),
                            "not proved",
                        )
                        .with_help(
                            "assert properties of its subtrees, or make its parallel nodes \
                             narrower; `btc verify` says the same",
                        ),
                    );
                }
            }
            Err(error) => {
                for assert in program.asserts.iter().filter(|a| a.tree == tree) {
                    out.push(
                        Diagnostic::new(
                            Code::ExplorationLimit,
                            error.to_string(),
                            assert.span.clone(),
                            "cannot be decided",
                        )
                        .with_help("split the tree, or assert properties of its subtrees"),
                    );
                }
            }
        }
    }
    out
}

/// For each use of the exploration, whether `leaf` names it: every use of its leaf, or
/// those whose call runs with the same text.
fn named_uses(exploration: &Exploration<'_>, leaf: &LeafRef) -> Vec<bool> {
    let call = leaf.call.as_deref().map(canonical);
    exploration
        .flat
        .uses
        .iter()
        .map(|use_| {
            use_.decl == leaf.decl
                && call
                    .as_ref()
                    .is_none_or(|call| *call == canonical(&use_.text))
        })
        .collect()
}

/// The warning for a property of a build that its budget left undecided: the build goes
/// on (a proof that would take minutes is not worth a failed build), and says what was
/// not proved and where to have it decided.
fn not_proved(tree: &str, verdict: &Verdict, error: &ExploreError) -> Diagnostic {
    Diagnostic::new(
        Code::NotProved,
        format!(
            "`{}` is not proved for tree `{tree}`: {error}",
            verdict.property
        ),
        verdict.span.clone(),
        "not proved in this build",
    )
    .with_help(match error {
        ExploreError::TooManyConditions { .. } => {
            "split the tree, or assert `converges` of its subtrees".to_owned()
        }
        _ => format!(
            "a build looks at no more than {} for `converges`; \
             `btc verify FILE --tree {tree}` looks at up to {}",
            super::counted(PROOF_WORLD_PAIRS, "(state, world) pair"),
            MAX_WORLD_PAIRS
        ),
    })
}

/// The ticks along a shortest way from the initial state to `state`, each with the
/// state it starts from.
fn way_to(exploration: &Exploration<'_>, state: usize) -> Vec<(usize, Vec<Lit>)> {
    exploration
        .way_to(state)
        .iter()
        .map(|&t| {
            let transition = &exploration.transitions[t];
            (transition.from, transition.guard.witness())
        })
        .collect()
}

/// `requires`: which literals the tick has seen (bit `j` for literal `j`), and bit 31
/// once the leaf was ticked before all of them.
struct Requires {
    /// For each use, whether the property's leaf names it.
    leaf: Vec<bool>,
    /// For each literal, the status a use must return to show it, and for each use
    /// whether the literal's condition names it.
    conditions: Vec<(Status, Vec<bool>)>,
}

const VIOLATED: u32 = 1 << 31;

impl Monitor for Requires {
    type State = u32;

    fn step(&self, mut state: u32, lit: Lit) -> Option<u32> {
        let all = (1u32 << self.conditions.len()) - 1;
        let Lit::Leaf { use_, status } = lit else {
            return Some(state);
        };
        if self.leaf[use_] && state & all != all {
            state |= VIOLATED;
        }
        for (j, (wanted, named)) in self.conditions.iter().enumerate() {
            if status == *wanted && named[use_] {
                state |= 1 << j;
            }
        }
        Some(state)
    }
}

fn requires(
    exploration: &Exploration<'_>,
    leaf: &LeafRef,
    conditions: &[(bool, LeafRef)],
    max_work: u64,
) -> Result<Option<Counterexample>, ExploreError> {
    if conditions.len() > MAX_REQUIRED_LITERALS {
        return Err(ExploreError::TooManyConditions {
            tree: exploration.tree_name().to_owned(),
            limit: MAX_REQUIRED_LITERALS,
        });
    }
    let monitor = Requires {
        leaf: named_uses(exploration, leaf),
        conditions: conditions
            .iter()
            .map(|(negated, condition)| {
                let wanted = if *negated {
                    Status::Failure
                } else {
                    Status::Success
                };
                (wanted, named_uses(exploration, condition))
            })
            .collect(),
    };
    let mut walk = Walk::new(&monitor);
    for transition in &exploration.transitions {
        let ends = walk.reach(&transition.guard, 0);
        if walk.steps() > max_work {
            return Err(ExploreError::TooMuchWork {
                tree: exploration.tree_name().to_owned(),
                limit: max_work,
            });
        }
        if let Some(&bad) = ends.iter().find(|&&end| end & VIOLATED != 0) {
            let mut ticks = way_to(exploration, transition.from);
            ticks.push((
                transition.from,
                walk.path(&transition.guard, 0, bad)
                    .expect("a path reaches it"),
            ));
            return Ok(Some(Counterexample::new(exploration, ticks)));
        }
    }
    Ok(None)
}

fn exclusive(exploration: &Exploration<'_>, refs: &[LeafRef]) -> Option<Counterexample> {
    let named: Vec<Vec<bool>> = refs.iter().map(|r| named_uses(exploration, r)).collect();
    for (index, state) in exploration.states.iter().enumerate() {
        let running: Vec<usize> = state
            .entries
            .iter()
            .filter_map(|&(node, _)| match exploration.flat.nodes[node].kind {
                FlatKind::Leaf { use_ } => Some(use_),
                _ => None,
            })
            .collect();
        let clash = named.iter().enumerate().any(|(i, a)| {
            named.iter().skip(i + 1).any(|b| {
                running
                    .iter()
                    .any(|&u| a[u] && running.iter().any(|&v| v != u && b[v]))
            })
        });
        if clash {
            return Some(Counterexample::new(exploration, way_to(exploration, index)));
        }
    }
    None
}
