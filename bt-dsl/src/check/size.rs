//! Every use of a tree is a copy of it with its own state, so a tree's real size is its
//! own nodes plus those of every tree it uses, counted once per use. A short chain of
//! trees that each use the next twice doubles at every link: forty lines can describe a
//! tree of a trillion nodes, which neither the interpreter nor rustc could hold. The same
//! goes for depth: a tick calls into each used tree, so a long chain of uses nests as
//! deep as the whole chain.
//!
//! A tree's own nodes (a subtree use is one node) are numbered for observers by the
//! runtime's `u16` node ids, so a tree may have at most [`MAX_OWN_NODES`] of them.

use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Node, Program};
use crate::{MAX_EXPANDED_DEPTH, MAX_EXPANDED_NODES};

/// The size and depth of a tree with its subtree uses in place, saturating.
#[derive(Debug, Clone, Copy, Default)]
struct Expanded {
    nodes: u64,
    depth: u64,
}

fn expanded(node: &Node, trees: &[Option<Expanded>]) -> Expanded {
    // A use is a node of its own, and a tick calls through it into the used tree.
    if let Node::Subtree { tree, .. } = node {
        let used = trees.get(*tree).copied().flatten().unwrap_or_default();
        return Expanded {
            nodes: used.nodes.saturating_add(1),
            depth: used.depth.saturating_add(1),
        };
    }
    let mut out = Expanded { nodes: 1, depth: 0 };
    for child in node.children() {
        let child = expanded(child, trees);
        out.nodes = out.nodes.saturating_add(child.nodes);
        out.depth = out.depth.max(child.depth);
    }
    out.depth = out.depth.saturating_add(1);
    out
}

/// How many nodes a tree may have of its own: one per id of the runtime's `u16` node
/// index (`Observer::on_tick`, `NodeInfo::parent`).
pub const MAX_OWN_NODES: u64 = u16::MAX as u64 + 1;

fn own_nodes(node: &Node) -> u64 {
    1 + node.children().iter().map(own_nodes).sum::<u64>()
}

/// Reports the trees whose own nodes outnumber the node ids.
fn check_own_nodes(program: &Program, diagnostics: &mut Vec<Diagnostic>) {
    for tree in &program.trees {
        let nodes = own_nodes(&tree.root);
        if nodes > MAX_OWN_NODES {
            diagnostics.push(
                Diagnostic::new(
                    Code::TooManyNodes,
                    format!("the tree `{}` has {nodes} nodes", tree.name.name),
                    tree.name.span.clone(),
                    format!("at most {MAX_OWN_NODES} are allowed, one per node id"),
                )
                .with_help(
                    "move parts of it into trees of their own and use them by name: a use is \
                     one node, and the used tree numbers its nodes itself",
                ),
            );
        }
    }
}

/// Reports the trees that grow past the limits through their subtree uses; a tree whose
/// callee is already too large is not reported again.
pub fn check(program: &Program, recursive: &[bool], diagnostics: &mut Vec<Diagnostic>) {
    check_own_nodes(program, diagnostics);
    let mut trees: Vec<Option<Expanded>> = vec![None; program.trees.len()];
    let mut too_large = vec![false; program.trees.len()];
    for index in super::cycles::callees_first(program, recursive) {
        let tree = &program.trees[index];
        let size = expanded(&tree.root, &trees);
        trees[index] = Some(size);
        if size.nodes <= MAX_EXPANDED_NODES && size.depth <= MAX_EXPANDED_DEPTH {
            continue;
        }
        too_large[index] = true;
        let mut callees = Vec::new();
        collect_uses(&tree.root, &mut callees);
        if callees.iter().any(|&callee| too_large[callee]) {
            continue;
        }
        let (what, limit) = if size.nodes > MAX_EXPANDED_NODES {
            (
                format!("has {} nodes", size.nodes),
                format!("at most {MAX_EXPANDED_NODES} nodes"),
            )
        } else {
            (
                format!("nests {} levels deep", size.depth),
                format!("at most {MAX_EXPANDED_DEPTH} levels"),
            )
        };
        diagnostics.push(
            Diagnostic::new(
                Code::TreeTooLarge,
                format!(
                    "the tree `{}` {what} once its subtree uses are in place",
                    tree.name.name
                ),
                tree.name.span.clone(),
                format!("{limit} are allowed"),
            )
            .with_help(
                "each use of a tree is a copy with its own state: use fewer copies, or share \
                 work between uses through the leaves",
            ),
        );
    }
}

fn collect_uses(node: &Node, out: &mut Vec<usize>) {
    if let Node::Subtree { tree, .. } = node {
        out.push(*tree);
    }
    for child in node.children() {
        collect_uses(child, out);
    }
}
