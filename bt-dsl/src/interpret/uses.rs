//! The leaf uses of a tree and the texts that name them: what scripts, `btc verify` and
//! its counterexamples use to speak of one use.

use std::collections::HashSet;

use super::call_text;
use crate::ir::{Node, Program};

/// `text` without whitespace outside string and character literals, so that keys match
/// call texts however they are spaced.
pub fn canonical(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut quote = None;
    let mut escaped = false;
    for c in text.chars() {
        match quote {
            Some(q) => {
                out.push(c);
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None if c.is_whitespace() => {}
            None => {
                if c == '"' || c == '\'' {
                    quote = Some(c);
                }
                out.push(c);
            }
        }
    }
    out
}

/// Every leaf use of tree `tree`, through its subtrees, once per distinct call text, in
/// the order of first use: the declaration and the call text.
pub fn leaf_uses(program: &Program, tree: usize) -> Vec<(usize, String)> {
    /// What the walk has seen: the trees walked and the call texts kept, so that a tree of
    /// many uses costs one pass.
    struct Seen {
        trees: HashSet<usize>,
        texts: HashSet<String>,
    }
    fn walk(program: &Program, node: &Node, seen: &mut Seen, out: &mut Vec<(usize, String)>) {
        match node {
            Node::Leaf { decl, args, .. } => {
                let text = call_text(&program.leaf(*decl).name.name, args);
                if seen.texts.insert(text.clone()) {
                    out.push((*decl, text));
                }
            }
            // Each tree is walked once: every use of it has the same leaf uses, and a
            // hand-built program with a cycle still terminates.
            Node::Subtree { tree, .. } => {
                if seen.trees.insert(*tree) {
                    walk(program, &program.trees[*tree].root, seen, out);
                }
            }
            _ => node
                .children()
                .iter()
                .for_each(|child| walk(program, child, seen, out)),
        }
    }
    let mut out = Vec::new();
    let mut seen = Seen {
        trees: HashSet::from([tree]),
        texts: HashSet::new(),
    };
    walk(program, &program.trees[tree].root, &mut seen, &mut out);
    out
}
