//! Guards: the set of paths that lead along one transition, kept as an and/or graph of
//! leaf results that shares its parts, so that a tree with 2^50 paths per state has a
//! guard the size of the tree. Counts come from the structure, never from the paths.

use std::rc::Rc;

use super::count::Count;
use crate::interpret::Status;

/// One result seen on a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Lit {
    /// Leaf use number `use_` returned `status`.
    Leaf {
        /// The index of the use in [`super::Flat::uses`].
        use_: usize,
        /// What it returned.
        status: Status,
    },
    /// The timing node at flat node `node`, resumed, found its time passed (a timeout
    /// expired, a waiting delay passes) or not. Deadlines are abstracted (LANGUAGE.md
    /// §6): either way is a path.
    Time {
        /// The flat node of the `timeout` or `delay`.
        node: usize,
        /// Whether its time had passed.
        passed: bool,
    },
}

/// A set of paths: each path is the sequence of results that it saw, in tick order.
#[derive(Debug, Clone)]
pub struct Guard(Rc<Inner>);

#[derive(Debug)]
struct Inner {
    node: GuardNode,
    paths: Count,
    literals: Count,
}

/// The structure of a guard.
#[derive(Debug)]
pub enum GuardNode {
    /// The one empty path: nothing ticked yet.
    True,
    /// The one path of one result.
    Lit(Lit),
    /// The paths made of one path of each part, in order.
    And(Vec<Guard>),
    /// The paths of every part; the parts never share a path.
    Or(Vec<Guard>),
}

impl Guard {
    /// The guard holding only the empty path.
    pub fn truth() -> Guard {
        Guard::make(GuardNode::True, Count::one(), Count::zero())
    }

    /// The guard of one result.
    pub fn lit(lit: Lit) -> Guard {
        Guard::make(GuardNode::Lit(lit), Count::one(), Count::one())
    }

    /// `self` followed by `next`.
    pub fn then(&self, next: &Guard) -> Guard {
        match (&self.0.node, &next.0.node) {
            (GuardNode::True, _) => next.clone(),
            (_, GuardNode::True) => self.clone(),
            _ => {
                let paths = &self.0.paths * &next.0.paths;
                let literals =
                    &(&self.0.literals * &next.0.paths) + &(&next.0.literals * &self.0.paths);
                Guard::make(
                    GuardNode::And(vec![self.clone(), next.clone()]),
                    paths,
                    literals,
                )
            }
        }
    }

    /// The paths of every guard in `parts`, which share none.
    ///
    /// # Panics
    /// When `parts` is empty: a guard always holds at least one path.
    pub fn any(mut parts: Vec<Guard>) -> Guard {
        assert!(!parts.is_empty(), "a guard holds at least one path");
        if parts.len() == 1 {
            return parts.pop().expect("one part");
        }
        let mut paths = Count::zero();
        let mut literals = Count::zero();
        for part in &parts {
            paths = &paths + &part.0.paths;
            literals = &literals + &part.0.literals;
        }
        Guard::make(GuardNode::Or(parts), paths, literals)
    }

    fn make(node: GuardNode, paths: Count, literals: Count) -> Guard {
        Guard(Rc::new(Inner {
            node,
            paths,
            literals,
        }))
    }

    /// How many paths the guard holds.
    pub fn paths(&self) -> &Count {
        &self.0.paths
    }

    /// How many results its paths hold together: the literals of the guard written as a
    /// disjunction of conjunctions.
    pub fn literals(&self) -> &Count {
        &self.0.literals
    }

    /// The structure.
    pub fn node(&self) -> &GuardNode {
        &self.0.node
    }

    /// An identity for memoising work on shared parts.
    pub fn id(&self) -> *const () {
        Rc::as_ptr(&self.0).cast()
    }

    /// One path of the guard: the first alternative of every choice.
    pub fn witness(&self) -> Vec<Lit> {
        let mut out = Vec::new();
        self.witness_into(&mut out);
        out
    }

    fn witness_into(&self, out: &mut Vec<Lit>) {
        match &self.0.node {
            GuardNode::True => {}
            GuardNode::Lit(lit) => out.push(*lit),
            GuardNode::And(parts) => parts.iter().for_each(|part| part.witness_into(out)),
            GuardNode::Or(parts) => parts[0].witness_into(out),
        }
    }

    /// Every path, when there are at most `limit`.
    pub fn paths_upto(&self, limit: u128) -> Option<Vec<Vec<Lit>>> {
        if self.0.paths.to_u128()? > limit {
            return None;
        }
        Some(self.expand())
    }

    fn expand(&self) -> Vec<Vec<Lit>> {
        match &self.0.node {
            GuardNode::True => vec![Vec::new()],
            GuardNode::Lit(lit) => vec![vec![*lit]],
            GuardNode::And(parts) => parts.iter().fold(vec![Vec::new()], |acc, part| {
                let tails = part.expand();
                acc.iter()
                    .flat_map(|head| {
                        tails.iter().map(move |tail| {
                            let mut path = head.clone();
                            path.extend_from_slice(tail);
                            path
                        })
                    })
                    .collect()
            }),
            GuardNode::Or(parts) => parts.iter().flat_map(Guard::expand).collect(),
        }
    }

    /// The guard as a formula: a disjunction of conjunctions when it holds at most
    /// `limit` paths, else the factored form of its structure. `lit` writes one result.
    pub fn formula(&self, limit: u128, lit: &dyn Fn(Lit) -> String) -> String {
        match self.paths_upto(limit) {
            Some(paths) => paths
                .iter()
                .map(|path| conjunction(path, lit))
                .collect::<Vec<_>>()
                .join(" ∨ "),
            None => self.factored(lit, false),
        }
    }

    fn factored(&self, lit: &dyn Fn(Lit) -> String, inside_and: bool) -> String {
        match &self.0.node {
            GuardNode::True => "true".to_owned(),
            GuardNode::Lit(l) => lit(*l),
            GuardNode::And(_) => {
                let mut terms = Vec::new();
                self.and_terms(&mut terms);
                terms
                    .iter()
                    .map(|part| part.factored(lit, true))
                    .collect::<Vec<_>>()
                    .join(" ∧ ")
            }
            GuardNode::Or(parts) => {
                let text = parts
                    .iter()
                    .map(|part| part.factored(lit, false))
                    .collect::<Vec<_>>()
                    .join(" ∨ ");
                if inside_and {
                    format!("({text})")
                } else {
                    text
                }
            }
        }
    }

    /// The parts of nested conjunctions, flattened, in order.
    fn and_terms<'a>(&'a self, out: &mut Vec<&'a Guard>) {
        match &self.0.node {
            GuardNode::And(parts) => parts.iter().for_each(|part| part.and_terms(out)),
            _ => out.push(self),
        }
    }
}

/// One path as a conjunction: `object_close ∧ ¬object_picked`; `true` for the empty path.
pub fn conjunction(path: &[Lit], lit: &dyn Fn(Lit) -> String) -> String {
    if path.is_empty() {
        return "true".to_owned();
    }
    path.iter().map(|l| lit(*l)).collect::<Vec<_>>().join(" ∧ ")
}
