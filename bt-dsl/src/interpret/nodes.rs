//! Every node's status in one tick, by node id: the `"nodes"` field of the JSON-lines
//! trace, as `bt_runtime::trace::JsonLinesTrace` writes it for generated trees.

use std::collections::HashMap;

use super::{Observer, Status};
use crate::ir::{Node, Program};

/// An [`Observer`] that records, for each node of one tree, what it did in the tick:
/// `S`, `F` or `R` as it last returned, `H` for a leaf halted after it last returned,
/// `-` for a node not ticked.
///
/// Node ids are the depth-first pre-order indices of the tree's nodes, a subtree use
/// being one node: the ids of the tree's `TreeInfo` table and of `btc graph`. The nodes
/// of the trees that subtree uses tick are not the tree's own, so they are not recorded.
#[derive(Debug, Clone)]
pub struct NodeStatuses {
    /// The id of every node of the tree, by address.
    ids: HashMap<*const Node, usize>,
    marks: Vec<u8>,
}

impl NodeStatuses {
    /// Statuses of the nodes of tree number `tree` of `program`, none ticked yet.
    ///
    /// # Panics
    /// When `tree` is not an index into `program.trees`.
    pub fn new(program: &Program, tree: usize) -> Self {
        fn number(node: &Node, ids: &mut HashMap<*const Node, usize>) {
            ids.insert(node as *const Node, ids.len());
            for child in node.children() {
                number(child, ids);
            }
        }
        let mut ids = HashMap::new();
        number(&program.trees[tree].root, &mut ids);
        NodeStatuses {
            marks: vec![b'-'; ids.len()],
            ids,
        }
    }

    /// The record since the last call, one character per node id, and a fresh start.
    pub fn take(&mut self) -> String {
        let text = self.marks.iter().map(|&mark| char::from(mark)).collect();
        self.marks.fill(b'-');
        text
    }

    fn mark(&mut self, node: &Node, mark: u8) {
        if let Some(&id) = self.ids.get(&(node as *const Node)) {
            self.marks[id] = mark;
        }
    }
}

impl Observer for NodeStatuses {
    fn exit(&mut self, node: &Node, _depth: usize, status: Status) {
        self.mark(node, status.letter() as u8);
    }

    fn halted(&mut self, node: &Node, _depth: usize) {
        // Generated trees report halts of leaves only; so does the shared format.
        if let Node::Leaf { .. } = node {
            self.mark(node, b'H');
        }
    }
}
