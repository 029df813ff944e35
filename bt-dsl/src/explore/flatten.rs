//! A tree with its subtree uses in place: one flat node per node of the tree as it runs,
//! numbered in pre-order, so that the nodes below a node are one range of numbers and
//! the part of a state that belongs to a node is one range of entries.

use crate::ast::{LeafKind, Span};
use crate::interpret::{call_text, node_label};
use crate::ir::{Decorator, Node, Program};

/// What a flat node does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlatKind {
    /// `sequence` (`go_on` Success) or `fallback` (`go_on` Failure), `memory` for the `*` forms.
    Sequence {
        /// The memory form.
        memory: bool,
        /// The result on which the next child is ticked.
        go_on: crate::interpret::Status,
    },
    /// `parallel(threshold)`, or `parallel*(threshold)` with `memory`.
    Parallel {
        /// How many children must succeed.
        threshold: usize,
        /// The memory form: a finished child keeps its result until the node finishes.
        memory: bool,
    },
    /// A decorator.
    Decorator(Decorator),
    /// A leaf use.
    Leaf {
        /// The index into [`Flat::uses`].
        use_: usize,
    },
    /// A subtree use; its one child is the used tree's root.
    Subtree,
}

/// One node of the flat tree.
#[derive(Debug, Clone)]
pub struct FlatNode<'p> {
    /// What it does.
    pub kind: FlatKind,
    /// Its children, left to right.
    pub children: Vec<usize>,
    /// One past the last node below it: the nodes below are `self + 1 .. end`.
    pub end: usize,
    /// The node in the program.
    pub node: &'p Node,
}

/// One leaf use of the flat tree: each place a leaf is written, in each copy of a subtree.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Use {
    /// The index of the declaration.
    pub decl: usize,
    /// Condition or action.
    pub kind: LeafKind,
    /// The call as written: `grasp(Hand::Left)`.
    pub text: String,
    /// Where it is written.
    pub span: Span,
    /// Its flat node.
    pub node: usize,
}

/// A tree with its subtree uses in place.
#[derive(Debug, Clone)]
pub struct Flat<'p> {
    /// The nodes, in pre-order.
    pub nodes: Vec<FlatNode<'p>>,
    /// The leaf uses, in pre-order.
    pub uses: Vec<Use>,
    /// The root: always node 0.
    pub root: usize,
    program: &'p Program,
}

impl<'p> Flat<'p> {
    /// Tree number `tree` of `program`, flattened. A checked program bounds its size by
    /// [`crate::MAX_EXPANDED_NODES`].
    pub fn new(program: &'p Program, tree: usize) -> Flat<'p> {
        let mut flat = Flat {
            nodes: Vec::new(),
            uses: Vec::new(),
            root: 0,
            program,
        };
        flat.add(&program.trees[tree].root);
        flat
    }

    /// Adds `node` and everything below it; returns its number.
    fn add(&mut self, node: &'p Node) -> usize {
        let id = self.nodes.len();
        let kind = match node {
            Node::Sequence { memory, .. } => FlatKind::Sequence {
                memory: *memory,
                go_on: crate::interpret::Status::Success,
            },
            Node::Fallback { memory, .. } => FlatKind::Sequence {
                memory: *memory,
                go_on: crate::interpret::Status::Failure,
            },
            Node::Parallel {
                threshold, memory, ..
            } => FlatKind::Parallel {
                threshold: *threshold,
                memory: *memory,
            },
            Node::Decorator { kind, .. } => FlatKind::Decorator(*kind),
            Node::Leaf {
                decl, args, span, ..
            } => {
                let leaf = self.program.leaf(*decl);
                self.uses.push(Use {
                    decl: *decl,
                    kind: leaf.kind,
                    text: call_text(&leaf.name.name, args),
                    span: span.clone(),
                    node: id,
                });
                FlatKind::Leaf {
                    use_: self.uses.len() - 1,
                }
            }
            Node::Subtree { .. } => FlatKind::Subtree,
        };
        self.nodes.push(FlatNode {
            kind,
            children: Vec::new(),
            end: id + 1,
            node,
        });
        let children: Vec<usize> = match node {
            Node::Subtree { tree, .. } => {
                let root = &self.program.trees[*tree].root;
                vec![self.add(root)]
            }
            _ => node
                .children()
                .iter()
                .map(|child| self.add(child))
                .collect(),
        };
        self.nodes[id].children = children;
        self.nodes[id].end = self.nodes.len();
        id
    }

    /// Whether node `id` is Running in a state with `entries`: whether it or anything
    /// below it holds state.
    pub fn is_running(&self, id: usize, entries: &[(usize, u32)]) -> bool {
        let end = self.nodes[id].end;
        let from = entries.partition_point(|&(node, _)| node < id);
        entries.get(from).is_some_and(|&(node, _)| node < end)
    }

    /// A short description of flat node `id`, as `btc graph` labels it.
    pub fn label(&self, id: usize) -> String {
        node_label(self.program, self.nodes[id].node)
    }
}
