//! `btc verify` and the proofs of `bt!`: the properties of `assert` items (LANGUAGE.md
//! §6), proved or refuted over an exploration, each refutation with a counterexample
//! that `btc run` replays.

use std::collections::{HashMap, VecDeque};
use std::time::Duration;

use super::fsm::json_string;
use super::walk::{Monitor, Walk};
use super::{Exploration, ExploreError, FlatKind, Limits, Lit, Target, explore};
use crate::ast::{LeafKind, Span};
use crate::diagnostic::{Code, Diagnostic};
use crate::interpret::{Status, canonical, leaf_uses};
use crate::ir::{Decorator, EffectArg, LeafRef, Program, PropertyKind};

/// Convergence enumerates the worlds explicitly: at most this many distinct condition
/// uses in the tree.
pub const MAX_WORLD_CONDITIONS: usize = 16;

/// Convergence looks at every (tree state, world) pair: at most this many.
pub const MAX_WORLD_PAIRS: usize = 1 << 20;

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
    /// The counterexample when the property is refuted; `None` when it holds.
    pub counterexample: Option<Counterexample>,
}

impl Verdict {
    /// Whether the property holds.
    pub fn holds(&self) -> bool {
        self.counterexample.is_none()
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
    pub(crate) fn new(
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
        let counterexample = match &property.kind {
            PropertyKind::Requires { leaf, conditions } => {
                requires(&exploration, leaf, conditions)?
            }
            PropertyKind::Exclusive(uses) => exclusive(&exploration, uses),
            PropertyKind::Converges => converges(&exploration)?,
        };
        verdicts.push(Verdict {
            property: property.text.clone(),
            span: property.span.clone(),
            counterexample,
        });
    }
    Ok(Report {
        exploration,
        verdicts,
    })
}

/// The proofs of a build: every `assert` item of `program` decided; a refuted property
/// is an error at the property with its counterexample, an exploration past its limits
/// an error at the item, and a leaf use of an asserted tree that is never ticked a
/// warning.
pub fn prove(program: &Program) -> Vec<Diagnostic> {
    let mut trees: Vec<usize> = program.asserts.iter().map(|a| a.tree).collect();
    trees.sort_unstable();
    trees.dedup();
    let mut out = Vec::new();
    for tree in trees {
        let name = &program.trees[tree].name.name;
        match verify(program, tree, Limits::default()) {
            Ok(report) => {
                out.extend(report.unreachable_warnings());
                for verdict in &report.verdicts {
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

/// Whether use `use_` of the exploration is one that `leaf` names.
fn names(exploration: &Exploration<'_>, leaf: &LeafRef, lit: Lit) -> bool {
    let Lit::Leaf { use_, .. } = lit else {
        return false;
    };
    let use_ = &exploration.flat.uses[use_];
    use_.decl == leaf.decl
        && leaf
            .call
            .as_ref()
            .is_none_or(|call| canonical(call) == canonical(&use_.text))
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
struct Requires<'e, 'p> {
    exploration: &'e Exploration<'p>,
    leaf: &'e LeafRef,
    conditions: &'e [(bool, LeafRef)],
}

const VIOLATED: u32 = 1 << 31;

impl Monitor for Requires<'_, '_> {
    type State = u32;

    fn step(&self, mut state: u32, lit: Lit) -> Option<u32> {
        let all = (1u32 << self.conditions.len()) - 1;
        let Lit::Leaf { status, .. } = lit else {
            return Some(state);
        };
        if names(self.exploration, self.leaf, lit) && state & all != all {
            state |= VIOLATED;
        }
        for (j, (negated, condition)) in self.conditions.iter().enumerate() {
            let wanted = if *negated {
                Status::Failure
            } else {
                Status::Success
            };
            if status == wanted && names(self.exploration, condition, lit) {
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
) -> Result<Option<Counterexample>, ExploreError> {
    if conditions.len() > MAX_REQUIRED_LITERALS {
        return Err(ExploreError::TooManyConditions {
            tree: exploration.tree_name().to_owned(),
            limit: MAX_REQUIRED_LITERALS,
        });
    }
    let monitor = Requires {
        exploration,
        leaf,
        conditions,
    };
    let mut walk = Walk::new(&monitor);
    for transition in &exploration.transitions {
        let ends = walk.reach(&transition.guard, 0);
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
    for (index, state) in exploration.states.iter().enumerate() {
        let running: Vec<usize> = state
            .entries
            .iter()
            .filter_map(|&(node, _)| match exploration.flat.nodes[node].kind {
                FlatKind::Leaf { use_ } => Some(use_),
                _ => None,
            })
            .collect();
        let clash = refs.iter().enumerate().any(|(i, a)| {
            refs.iter().enumerate().skip(i + 1).any(|(_, b)| {
                running.iter().any(|&u| {
                    let lit = |use_| Lit::Leaf {
                        use_,
                        status: Status::Running,
                    };
                    names(exploration, a, lit(u))
                        && running
                            .iter()
                            .any(|&v| v != u && names(exploration, b, lit(v)))
                })
            })
        });
        if clash {
            return Some(Counterexample::new(exploration, way_to(exploration, index)));
        }
    }
    None
}

/// The convergence model of §6 over one tree state: the world is a bit per condition
/// use; a condition returns its bit; an action never fails, returns R or S on a start
/// and S on a resume, and its success sets the bits of its effects at once; a timeout
/// never expires and a waiting delay passes.
struct World<'e> {
    /// The world bit of each use that is a condition.
    bit: &'e [Option<u32>],
    /// The effects of each use that is an action: (bit, value).
    effects: &'e [Vec<(u32, bool)>],
    /// Whether each use is Running in the tree state the tick starts from.
    running: Vec<bool>,
    /// Whether each flat node is a `timeout`.
    timeout: &'e [bool],
}

impl Monitor for World<'_> {
    type State = u32;

    fn step(&self, world: u32, lit: Lit) -> Option<u32> {
        let (use_, status) = match lit {
            Lit::Leaf { use_, status } => (use_, status),
            Lit::Time { node, passed } => return (passed != self.timeout[node]).then_some(world),
        };
        match self.bit[use_] {
            Some(bit) => ((world >> bit & 1 == 1) == (status == Status::Success)).then_some(world),
            None => match status {
                Status::Failure => None,
                Status::Running if self.running[use_] => None,
                Status::Running => Some(world),
                Status::Success => Some(self.effects[use_].iter().fold(
                    world,
                    |world, &(bit, value)| {
                        if value {
                            world | 1 << bit
                        } else {
                            world & !(1 << bit)
                        }
                    },
                )),
            },
        }
    }
}

/// Where one model tick goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Next {
    Success,
    Failure,
    /// A (tree state, world) pair.
    Pair(usize, u32),
}

fn converges(exploration: &Exploration<'_>) -> Result<Option<Counterexample>, ExploreError> {
    let flat = &exploration.flat;
    let program = exploration.program;
    // The world: one bit per distinct condition use.
    let mut vars: Vec<String> = Vec::new();
    let bit: Vec<Option<u32>> = flat
        .uses
        .iter()
        .map(|use_| {
            (use_.kind == LeafKind::Condition).then(|| {
                let key = canonical(&use_.text);
                match vars.iter().position(|v| canonical(v) == key) {
                    Some(i) => i as u32,
                    None => {
                        vars.push(use_.text.clone());
                        (vars.len() - 1) as u32
                    }
                }
            })
        })
        .collect();
    if vars.len() > MAX_WORLD_CONDITIONS {
        return Err(ExploreError::TooManyConditions {
            tree: exploration.tree_name().to_owned(),
            limit: MAX_WORLD_CONDITIONS,
        });
    }
    let effects: Vec<Vec<(u32, bool)>> = flat
        .uses
        .iter()
        .map(|use_| {
            let args: Vec<String> = match flat.nodes[use_.node].node {
                crate::ir::Node::Leaf { args, .. } => args.iter().map(|a| a.text.clone()).collect(),
                _ => Vec::new(),
            };
            program
                .leaf(use_.decl)
                .ensures
                .iter()
                .filter_map(|effect| {
                    let args: Vec<String> = effect
                        .args
                        .iter()
                        .map(|arg| match arg {
                            EffectArg::Param(i) => args.get(*i).cloned().unwrap_or_default(),
                            EffectArg::Value(text) => text.clone(),
                        })
                        .collect();
                    let name = &program.leaf(effect.condition).name.name;
                    let text = if args.is_empty() {
                        name.clone()
                    } else {
                        format!("{name}({})", args.join(", "))
                    };
                    let key = canonical(&text);
                    let var = vars.iter().position(|v| canonical(v) == key)?;
                    Some((var as u32, !effect.negated))
                })
                .collect()
        })
        .collect();
    let worlds = 1u32 << vars.len();
    let timeout: Vec<bool> = flat
        .nodes
        .iter()
        .map(|node| matches!(node.kind, FlatKind::Decorator(Decorator::Timeout(_))))
        .collect();
    let monitor = |state: usize| World {
        bit: &bit,
        effects: &effects,
        timeout: &timeout,
        running: {
            let mut running = vec![false; flat.uses.len()];
            for &(node, _) in &exploration.states[state].entries {
                if let FlatKind::Leaf { use_ } = flat.nodes[node].kind {
                    running[use_] = true;
                }
            }
            running
        },
    };
    let by_state: Vec<Vec<usize>> = {
        let mut by_state = vec![Vec::new(); exploration.states.len()];
        for (i, t) in exploration.transitions.iter().enumerate() {
            by_state[t.from].push(i);
        }
        by_state
    };

    // The tree states the model reaches when the world may change between any two
    // ticks, each with the tick that first reached it: (state, world before, transition,
    // world after).
    let mut reached: Vec<Option<(usize, u32, usize, u32)>> = vec![None; exploration.states.len()];
    let mut seen = vec![false; exploration.states.len()];
    seen[0] = true;
    let mut order = vec![0];
    let mut queue = VecDeque::from([0]);
    while let Some(state) = queue.pop_front() {
        let world_monitor = monitor(state);
        let mut walk = Walk::new(&world_monitor);
        for world in 0..worlds {
            for &t in &by_state[state] {
                let transition = &exploration.transitions[t];
                let Target::State(to) = transition.to else {
                    continue;
                };
                if seen[to] {
                    continue;
                }
                if let Some(&after) = walk.reach(&transition.guard, world).first() {
                    seen[to] = true;
                    reached[to] = Some((state, world, t, after));
                    order.push(to);
                    queue.push_back(to);
                }
            }
        }
    }
    if order.len().saturating_mul(worlds as usize) > MAX_WORLD_PAIRS {
        return Err(ExploreError::TooManyPairs {
            tree: exploration.tree_name().to_owned(),
            limit: MAX_WORLD_PAIRS,
        });
    }

    // Every undisturbed model tick from every (reached state, world) pair.
    let slot: HashMap<usize, usize> = order.iter().enumerate().map(|(i, &s)| (s, i)).collect();
    let pair = |state: usize, world: u32| slot[&state] * worlds as usize + world as usize;
    let count = order.len() * worlds as usize;
    let mut next: Vec<Vec<(Next, usize, u32)>> = vec![Vec::new(); count];
    for &state in &order {
        let world_monitor = monitor(state);
        let mut walk = Walk::new(&world_monitor);
        for world in 0..worlds {
            let here = pair(state, world);
            for &t in &by_state[state] {
                let transition = &exploration.transitions[t];
                for &after in walk.reach(&transition.guard, world).iter() {
                    let to = match transition.to {
                        Target::Success => Next::Success,
                        Target::Failure => Next::Failure,
                        Target::State(to) => Next::Pair(to, after),
                    };
                    next[here].push((to, t, after));
                }
            }
        }
    }
    // A pair converges when every tick from it reaches Success or a pair that converges:
    // the least such set, grown backwards from Success.
    let mut waiting: Vec<usize> = vec![0; count];
    let mut fails = vec![false; count];
    let mut before: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (here, ticks) in next.iter().enumerate() {
        for &(to, _, _) in ticks {
            match to {
                Next::Success => {}
                Next::Failure => fails[here] = true,
                Next::Pair(state, world) => {
                    waiting[here] += 1;
                    before[pair(state, world)].push(here);
                }
            }
        }
    }
    let mut good = vec![false; count];
    let mut ready: Vec<usize> = (0..count)
        .filter(|&p| waiting[p] == 0 && !fails[p])
        .collect();
    while let Some(p) = ready.pop() {
        if good[p] {
            continue;
        }
        good[p] = true;
        for &q in &before[p] {
            waiting[q] -= 1;
            if waiting[q] == 0 && !fails[q] {
                ready.push(q);
            }
        }
    }
    let Some(bad) = (0..count).find(|&p| !good[p]) else {
        return Ok(None);
    };

    // The counterexample: a way to the bad pair's tree state, then undisturbed ticks
    // that never succeed, up to root Failure or a pair seen before.
    let (bad_state, bad_world) = (order[bad / worlds as usize], (bad % worlds as usize) as u32);
    let mut steps: Vec<(usize, u32, usize, u32)> = Vec::new();
    let mut at = bad_state;
    while let Some(step) = reached[at] {
        steps.push(step);
        at = step.0;
    }
    steps.reverse();
    let mut ticks = Vec::new();
    let mut tick_worlds = Vec::new();
    // One tick of the counterexample: from `state` in `world`, along transition `t`.
    let mut tick = |state: usize, world: u32, t: usize, after| {
        let world_monitor = monitor(state);
        let mut walk = Walk::new(&world_monitor);
        let guard = &exploration.transitions[t].guard;
        ticks.push((
            state,
            walk.path(guard, world, after).expect("a path reaches it"),
        ));
        tick_worlds.push(world);
    };
    for &(state, world, t, after) in &steps {
        tick(state, world, t, after);
    }
    let mut visited = vec![false; count];
    let mut here = bad;
    let (mut state, mut world) = (bad_state, bad_world);
    loop {
        visited[here] = true;
        let &(to, t, after) = next[here]
            .iter()
            .find(|(to, _, _)| match to {
                Next::Failure => true,
                Next::Success => false,
                Next::Pair(s, w) => !good[pair(*s, *w)],
            })
            .expect("a pair that does not converge has a tick that does not");
        tick(state, world, t, after);
        match to {
            Next::Pair(s, w) if !visited[pair(s, w)] => {
                here = pair(s, w);
                (state, world) = (s, w);
            }
            _ => break,
        }
    }
    let mut counterexample = Counterexample::new(exploration, ticks);
    counterexample.worlds = Some(
        tick_worlds
            .iter()
            .map(|&world| {
                vars.iter()
                    .enumerate()
                    .map(|(i, name)| (name.clone(), world >> i & 1 == 1))
                    .collect()
            })
            .collect(),
    );
    Ok(Some(counterexample))
}
