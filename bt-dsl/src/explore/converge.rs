//! `converges` (LANGUAGE.md §6 item 3): whether the tree reaches root Success from every
//! reachable (tree state, world) pair, given what its actions' effects do to the world.
//!
//! The world is one boolean per condition use, but a tick reads only some of them, and
//! with no disturbance the only changes are the effects of the actions that succeed. So
//! the check never lists worlds: it follows *partial* worlds ([`Cube`]: the values the
//! run has read or written so far; every other condition still holds whatever value the
//! world began with, unread). A pair (tree state, partial world) stands for every world
//! that agrees with it, and one tick of the model maps those worlds one to one onto the
//! worlds of the partial world it ends in (the unread conditions pass through
//! unchanged), so "every world of the pair converges" holds exactly when it holds for
//! every pair a tick of it ends in. The pairs reached from the fully unknown world of
//! each reachable tree state are usually few (a tick reads few conditions, and what it
//! reads it keeps), and the verdict is the least fixpoint over them, as over concrete
//! pairs: a pair converges when no tick from it fails and every pair it goes to
//! converges; a cycle of pairs never does.

use std::cell::Cell;
use std::collections::{HashMap, VecDeque};

use super::verify::Counterexample;
use super::walk::{Monitor, Walk};
use super::{Exploration, ExploreError, FlatKind, Lit, Target};
use crate::ast::LeafKind;
use crate::interpret::{Status, canonical};
use crate::ir::{Decorator, EffectArg};

#[cfg(test)]
mod oracle;
#[cfg(test)]
mod tests;

/// Convergence follows one bit per distinct condition use of the tree: at most this many.
pub const MAX_WORLD_CONDITIONS: usize = 128;

/// Convergence looks at (tree state, partial world) pairs: by default
/// ([`super::Limits::pairs`]) at most this many.
pub const MAX_WORLD_PAIRS: usize = 1 << 20;

/// The proofs of a build look at no more than this many pairs ([`super::Limits::proofs`]):
/// a proc macro runs unoptimised in a debug build, and a build must not wait minutes.
pub const PROOF_WORLD_PAIRS: usize = 1 << 16;

/// Convergence follows, on average, at most this many literals of the guards per pair it
/// may look at: a tick that reads many conditions can end in exponentially many partial
/// worlds, and following them is what takes the time.
pub const STEPS_PER_PAIR: usize = 16;

/// The walks' memos are dropped after this many literals followed: they only save time,
/// and kept for every pair they would take more memory than the pairs themselves.
const MEMO_STEPS: usize = 1 << 20;

/// What a run knows of the world: the conditions it has read or written (`known`) and
/// their values (`value`, a subset of `known`). The others keep the values the world
/// began with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Cube {
    known: u128,
    value: u128,
}

impl Cube {
    /// Nothing read yet: every world.
    const FREE: Cube = Cube { known: 0, value: 0 };

    fn get(self, bit: u32) -> Option<bool> {
        (self.known >> bit & 1 == 1).then_some(self.value >> bit & 1 == 1)
    }

    fn set(self, bit: u32, value: bool) -> Cube {
        let mask = 1u128 << bit;
        Cube {
            known: self.known | mask,
            value: if value {
                self.value | mask
            } else {
                self.value & !mask
            },
        }
    }
}

/// The model's view of the tree: which world bit each condition use reads and what each
/// action use's success writes.
struct Model {
    /// The condition uses, one per bit, as written.
    vars: Vec<String>,
    /// The world bit of each use that is a condition.
    bit: Vec<Option<u32>>,
    /// The effects of each use that is an action: (bit, value).
    effects: Vec<Vec<(u32, bool)>>,
    /// Whether each flat node is a `timeout`.
    timeout: Vec<bool>,
    /// The literals followed so far, and how many may be.
    steps: Cell<usize>,
    max_steps: Cell<usize>,
}

impl Model {
    fn new(exploration: &Exploration<'_>, max_steps: usize) -> Result<Model, ExploreError> {
        let flat = &exploration.flat;
        let program = exploration.program;
        let mut vars: Vec<String> = Vec::new();
        let mut index: HashMap<String, u32> = HashMap::new();
        let mut bit = Vec::with_capacity(flat.uses.len());
        for use_ in &flat.uses {
            if use_.kind != LeafKind::Condition {
                bit.push(None);
                continue;
            }
            let key = canonical(&use_.text);
            let next = vars.len() as u32;
            let b = *index.entry(key).or_insert(next);
            if b == next {
                vars.push(use_.text.clone());
            }
            bit.push(Some(b));
        }
        if vars.len() > MAX_WORLD_CONDITIONS {
            return Err(ExploreError::TooManyConditions {
                tree: exploration.tree_name().to_owned(),
                limit: MAX_WORLD_CONDITIONS,
            });
        }
        let effects = flat
            .uses
            .iter()
            .map(|use_| {
                let args: Vec<String> = match flat.nodes[use_.node].node {
                    crate::ir::Node::Leaf { args, .. } => {
                        args.iter().map(|a| a.text.clone()).collect()
                    }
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
                        // An effect on a condition the tree never reads changes nothing
                        // it can see.
                        let b = *index.get(&canonical(&text))?;
                        Some((b, !effect.negated))
                    })
                    .collect()
            })
            .collect();
        let timeout = flat
            .nodes
            .iter()
            .map(|node| matches!(node.kind, FlatKind::Decorator(Decorator::Timeout(_))))
            .collect();
        Ok(Model {
            vars,
            bit,
            effects,
            timeout,
            steps: Cell::new(0),
            max_steps: Cell::new(max_steps),
        })
    }

    /// The world with every condition known: `value`.
    fn all(&self) -> u128 {
        match self.vars.len() {
            128 => u128::MAX,
            n => (1u128 << n) - 1,
        }
    }
}

/// The convergence model of §6 over one tree state, on partial worlds: a condition
/// returns its value (and a run that reads an unknown one learns it, either way); an
/// action never fails, returns R or S on a start and S on a resume, and its success
/// sets its effects at once; a timeout never expires and a waiting delay passes.
struct Partial<'m> {
    model: &'m Model,
    /// Whether each use is Running in the tree state the tick starts from.
    running: Vec<bool>,
}

impl Monitor for Partial<'_> {
    type State = Cube;

    fn step(&self, cube: Cube, lit: Lit) -> Option<Cube> {
        // Past the budget every path stops, so the walk ends at once; the caller sees
        // it and gives up.
        let steps = self.model.steps.get();
        if steps >= self.model.max_steps.get() {
            return None;
        }
        self.model.steps.set(steps + 1);
        let (use_, status) = match lit {
            Lit::Leaf { use_, status } => (use_, status),
            Lit::Time { node, passed } => {
                return (passed != self.model.timeout[node]).then_some(cube);
            }
        };
        match self.model.bit[use_] {
            Some(bit) => {
                let value = status == Status::Success;
                match cube.get(bit) {
                    Some(known) => (known == value).then_some(cube),
                    None => Some(cube.set(bit, value)),
                }
            }
            None => match status {
                Status::Failure => None,
                Status::Running if self.running[use_] => None,
                Status::Running => Some(cube),
                Status::Success => Some(
                    self.model.effects[use_]
                        .iter()
                        .fold(cube, |cube, &(bit, value)| cube.set(bit, value)),
                ),
            },
        }
    }
}

/// Where one model tick from a pair goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Next {
    Success,
    Failure,
    /// A pair, by its index.
    Pair(usize),
}

/// One tick of the model: from tree state `state` in partial world `from`, along
/// transition `t`, ending in partial world `to`.
#[derive(Debug, Clone, Copy)]
struct Step {
    state: usize,
    from: Cube,
    t: usize,
    to: Cube,
}

/// Whether the tree of `exploration` converges, looking at no more than `pairs`
/// (tree state, partial world) pairs; `None` when it does, the counterexample when not.
pub(super) fn converges(
    exploration: &Exploration<'_>,
    pairs: usize,
) -> Result<Option<Counterexample>, ExploreError> {
    let model = Model::new(exploration, pairs.saturating_mul(STEPS_PER_PAIR))?;
    let over_budget = || {
        (model.steps.get() >= model.max_steps.get()).then(|| ExploreError::TooManySteps {
            tree: exploration.tree_name().to_owned(),
            limit: model.max_steps.get(),
        })
    };
    let flat = &exploration.flat;
    let monitors: Vec<Partial<'_>> = exploration
        .states
        .iter()
        .map(|state| {
            let mut running = vec![false; flat.uses.len()];
            for &(node, _) in &state.entries {
                if let FlatKind::Leaf { use_ } = flat.nodes[node].kind {
                    running[use_] = true;
                }
            }
            Partial {
                model: &model,
                running,
            }
        })
        .collect();
    // One walk per tree state, its memo shared by the pairs of that state: a part of a
    // guard is walked once per partial world it is reached in, not once per path.
    let mut walks: Vec<Walk<'_, Partial<'_>>> = monitors.iter().map(Walk::new).collect();
    let mut by_state = vec![Vec::new(); exploration.states.len()];
    for (i, t) in exploration.transitions.iter().enumerate() {
        by_state[t.from].push(i);
    }

    // The tree states the model reaches when the world may change between any two
    // ticks, each with the tick that first reached it. From the fully unknown world a
    // transition can be taken exactly when some world takes it.
    let mut reached: Vec<Option<Step>> = vec![None; exploration.states.len()];
    let mut seen = vec![false; exploration.states.len()];
    seen[0] = true;
    let mut order = vec![0];
    let mut queue = VecDeque::from([0]);
    while let Some(state) = queue.pop_front() {
        for &t in &by_state[state] {
            let transition = &exploration.transitions[t];
            let Target::State(to) = transition.to else {
                continue;
            };
            if seen[to] {
                continue;
            }
            let ends = walks[state].reach(&transition.guard, Cube::FREE);
            if let Some(error) = over_budget() {
                return Err(error);
            }
            if let Some(&end) = ends.first() {
                seen[to] = true;
                reached[to] = Some(Step {
                    state,
                    from: Cube::FREE,
                    t,
                    to: end,
                });
                order.push(to);
                queue.push_back(to);
            }
        }
    }

    // The pairs: from every reached state in every world, then every pair an
    // undisturbed tick goes to, each with the tick that first reached it.
    let mut pairs_at: Vec<(usize, Cube)> = Vec::new();
    let mut index: HashMap<(usize, Cube), usize> = HashMap::new();
    let mut parent: Vec<Option<(usize, Step)>> = Vec::new();
    for &state in &order {
        index.insert((state, Cube::FREE), pairs_at.len());
        pairs_at.push((state, Cube::FREE));
        parent.push(None);
    }
    let starts = pairs_at.len();
    let mut next: Vec<Vec<(Next, Step)>> = Vec::new();
    let mut failing: Option<(usize, Step)> = None;
    let mut memo_from = model.steps.get();
    while next.len() < pairs_at.len() {
        if model.steps.get() - memo_from > MEMO_STEPS {
            walks = monitors.iter().map(Walk::new).collect();
            memo_from = model.steps.get();
        }
        let here = next.len();
        let (state, cube) = pairs_at[here];
        let mut ticks = Vec::new();
        for &t in &by_state[state] {
            let transition = &exploration.transitions[t];
            let ends = walks[state].reach(&transition.guard, cube);
            if let Some(error) = over_budget() {
                return Err(error);
            }
            for &end in ends.iter() {
                let step = Step {
                    state,
                    from: cube,
                    t,
                    to: end,
                };
                let to = match transition.to {
                    Target::Success => Next::Success,
                    Target::Failure => {
                        failing.get_or_insert((here, step));
                        Next::Failure
                    }
                    Target::State(to) => Next::Pair(*index.entry((to, end)).or_insert_with(|| {
                        pairs_at.push((to, end));
                        parent.push(Some((here, step)));
                        pairs_at.len() - 1
                    })),
                };
                ticks.push((to, step));
            }
        }
        next.push(ticks);
        // A tick that fails decides it: no need to look further.
        if failing.is_some() {
            break;
        }
        if pairs_at.len() > pairs {
            return Err(ExploreError::TooManyPairs {
                tree: exploration.tree_name().to_owned(),
                limit: pairs,
            });
        }
    }

    let chain = match failing {
        // The way to the failing pair, then its failing tick.
        Some((here, step)) => {
            let mut chain = vec![step];
            let mut at = here;
            while let Some((before, step)) = parent[at] {
                chain.push(step);
                at = before;
            }
            chain.reverse();
            chain
        }
        None => {
            let Some(bad) = undecided_cycle(&next, starts) else {
                return Ok(None);
            };
            bad
        }
    };

    // Decided: the paths of the counterexample are found in walks done within the
    // budget, but looking for them may follow more.
    model.max_steps.set(usize::MAX);

    // The counterexample: a way to the chain's tree state with the world disturbed
    // before each tick, then the chain's undisturbed ticks.
    let mut way = Vec::new();
    let mut at = chain[0].state;
    while let Some(step) = reached[at] {
        way.push(step);
        at = step.state;
    }
    way.reverse();
    let mut ticks = Vec::new();
    let mut worlds = Vec::new();
    let path = |walks: &mut Vec<Walk<'_, Partial<'_>>>, step: &Step| {
        let guard = &exploration.transitions[step.t].guard;
        walks[step.state]
            .path(guard, step.from, step.to)
            .expect("a path reaches it")
    };
    for step in &way {
        let lits = path(&mut walks, step);
        worlds.push(origin(&monitors[step.state], Cube::FREE, &lits, 0));
        ticks.push((step.state, lits));
    }
    // The world the undisturbed run begins with: what each tick read of the world as
    // it began (a condition not yet read or written), false where nothing did.
    let paths: Vec<Vec<Lit>> = chain.iter().map(|step| path(&mut walks, step)).collect();
    let mut world = 0;
    for (step, lits) in chain.iter().zip(&paths) {
        world = origin(&monitors[step.state], step.from, lits, world);
    }
    let all = model.all();
    for (step, lits) in chain.iter().zip(paths) {
        worlds.push(world);
        world = lits
            .iter()
            .try_fold(
                Cube {
                    known: all,
                    value: world,
                },
                |cube, &lit| monitors[step.state].step(cube, lit),
            )
            .expect("the world the run began with takes every tick of it")
            .value;
        ticks.push((step.state, lits));
    }
    let mut counterexample = Counterexample::new(exploration, ticks);
    counterexample.worlds = Some(
        worlds
            .iter()
            .map(|&world| {
                model
                    .vars
                    .iter()
                    .enumerate()
                    .map(|(i, name)| (name.clone(), world >> i & 1 == 1))
                    .collect()
            })
            .collect(),
    );
    Ok(Some(counterexample))
}

/// `world` with the conditions that `lits`, read from partial world `from`, learn of
/// the world the run began with (those it reads before anything writes them).
fn origin(monitor: &Partial<'_>, from: Cube, lits: &[Lit], mut world: u128) -> u128 {
    let mut cube = from;
    for &lit in lits {
        if let Lit::Leaf { use_, status } = lit
            && let Some(bit) = monitor.model.bit[use_]
            && cube.get(bit).is_none()
        {
            if status == Status::Success {
                world |= 1 << bit;
            } else {
                world &= !(1 << bit);
            }
        }
        cube = monitor.step(cube, lit).expect("the path is the model's");
    }
    world
}

/// With every pair's ticks known and none failing: the least set of pairs that
/// converge (grown backwards from root Success), and when a start pair is not in it,
/// undisturbed ticks from it that never succeed, up to a pair seen before.
fn undecided_cycle(next: &[Vec<(Next, Step)>], starts: usize) -> Option<Vec<Step>> {
    let count = next.len();
    let mut waiting: Vec<usize> = vec![0; count];
    let mut before: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (here, ticks) in next.iter().enumerate() {
        for &(to, _) in ticks {
            if let Next::Pair(there) = to {
                waiting[here] += 1;
                before[there].push(here);
            }
        }
    }
    let mut good = vec![false; count];
    let mut ready: Vec<usize> = (0..count).filter(|&p| waiting[p] == 0).collect();
    while let Some(p) = ready.pop() {
        if good[p] {
            continue;
        }
        good[p] = true;
        for &q in &before[p] {
            waiting[q] -= 1;
            if waiting[q] == 0 {
                ready.push(q);
            }
        }
    }
    // Every pair is reached from a start, and a pair that does not converge makes every
    // pair before it not converge, so looking at the starts is enough.
    let bad = (0..starts).find(|&p| !good[p])?;
    let mut visited = vec![false; count];
    let mut chain = Vec::new();
    let mut here = bad;
    loop {
        visited[here] = true;
        let &(to, step) = next[here]
            .iter()
            .find(|(to, _)| matches!(to, Next::Pair(p) if !good[*p]))
            .expect("a pair that does not converge has a tick that does not");
        chain.push(step);
        match to {
            Next::Pair(p) if !visited[p] => here = p,
            _ => break,
        }
    }
    Some(chain)
}
