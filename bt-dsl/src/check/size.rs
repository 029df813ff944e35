//! Every use of a tree is a copy of it with its own state, so a tree's real size is its
//! own nodes plus those of every tree it uses, counted once per use. A short chain of
//! trees that each use the next twice doubles at every link: forty lines can describe a
//! tree of a trillion nodes, which neither the interpreter nor rustc could hold. The same
//! goes for depth: a tick calls into each used tree, so a long chain of uses nests as
//! deep as the whole chain.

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

/// Reports the trees that grow past the limits through their subtree uses; a tree whose
/// callee is already too large is not reported again.
pub fn check(program: &Program, recursive: &[bool], diagnostics: &mut Vec<Diagnostic>) {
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
