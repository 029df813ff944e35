//! Tree parameters that the tree never uses.
//!
//! A parameter that no argument inside the tree names is almost always a slip (the
//! body still says `Place::Kitchen` where `place` was meant), and every use must still
//! pass it an argument.

use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Node, Program};

/// Warns about each parameter of each tree that no argument in its body names.
pub fn check(program: &Program, diagnostics: &mut Vec<Diagnostic>) {
    for tree in program.trees.iter().filter(|tree| tree.is_template()) {
        let mut used = vec![false; tree.params.len()];
        mark(&tree.root, &mut |arg| {
            if let Some(param) = tree.param(arg) {
                used[param] = true;
            }
        });
        for ((name, _), _) in tree.params.iter().zip(&used).filter(|(_, used)| !**used) {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnusedParam,
                    format!(
                        "the tree `{}` never uses its parameter `{}`",
                        tree.name.name, name.name
                    ),
                    name.span.clone(),
                    "never used",
                )
                .with_help(format!(
                    "pass `{}` to a leaf or tree inside, or remove the parameter",
                    name.name
                )),
            );
        }
    }
}

fn mark(node: &Node, seen: &mut impl FnMut(&crate::ast::Arg)) {
    if let Node::Leaf { args, .. } | Node::Subtree { args, .. } = node {
        args.iter().for_each(&mut *seen);
    }
    for child in node.children() {
        mark(child, seen);
    }
}
