//! The enumerating convergence check that `converge.rs` replaced, kept as the oracle the
//! symbolic one is compared with: it lists every world of every reached tree state, so it
//! is exact by construction and slow (2^n worlds for n condition uses).

use std::collections::{HashMap, VecDeque};

use super::super::verify::Counterexample;
use super::super::walk::{Monitor, Walk};
use super::super::{Exploration, ExploreError, FlatKind, Lit, Target};
use crate::ast::LeafKind;
use crate::interpret::{Status, canonical};
use crate::ir::{Decorator, EffectArg};

/// The old bound on condition uses: 2^16 worlds per tree state.
const MAX_WORLD_CONDITIONS: usize = 16;

/// The old bound on (tree state, world) pairs.
const MAX_WORLD_PAIRS: usize = 1 << 20;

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

pub(super) fn converges_by_worlds(
    exploration: &Exploration<'_>,
) -> Result<Option<Counterexample>, ExploreError> {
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
