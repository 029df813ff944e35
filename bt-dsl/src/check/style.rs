//! Warnings about names: leaves that no tree uses, and names that break the style the
//! generated Rust follows (methods are snake_case, structs and traits UpperCamelCase),
//! since the names become Rust identifiers unchanged.

use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Node, Program};
use crate::names;

fn mark_used(node: &Node, used: &mut [bool]) {
    if let Node::Leaf { decl, .. } = node
        && let Some(slot) = used.get_mut(*decl)
    {
        *slot = true;
    }
    for child in node.children() {
        mark_used(child, used);
    }
}

/// Reports naming-style problems, and unused leaves when the program is `complete`.
pub fn check(program: &Program, complete: bool, diagnostics: &mut Vec<Diagnostic>) {
    if let Some(leaves) = &program.leaves {
        let mut used = vec![false; leaves.decls.len()];
        for tree in &program.trees {
            mark_used(&tree.root, &mut used);
        }
        for (decl, used) in leaves.decls.iter().zip(used) {
            if !used && complete {
                diagnostics.push(
                    Diagnostic::new(
                        Code::UnusedLeaf,
                        format!("the leaf `{}` is never used", decl.name.name),
                        decl.name.span.clone(),
                        "declared here",
                    )
                    .with_help("use it in a tree, or remove the declaration"),
                );
            }
            if !names::is_snake_case(&decl.name.name) {
                diagnostics.push(style(
                    &decl.name,
                    "leaf",
                    "snake_case",
                    names::to_snake_case(&decl.name.name),
                ));
            }
        }
        if !names::is_upper_camel_case(&leaves.name.name) {
            diagnostics.push(style(
                &leaves.name,
                "leaves block",
                "UpperCamelCase",
                names::to_upper_camel_case(&leaves.name.name),
            ));
        }
    }
    for tree in &program.trees {
        if !names::is_upper_camel_case(&tree.name.name) {
            diagnostics.push(style(
                &tree.name,
                "tree",
                "UpperCamelCase",
                names::to_upper_camel_case(&tree.name.name),
            ));
        }
    }
}

fn style(name: &crate::ast::Ident, what: &str, case: &str, suggestion: String) -> Diagnostic {
    Diagnostic::new(
        Code::NamingStyle,
        format!("the {what} name `{}` is not {case}", name.name),
        name.span.clone(),
        format!("not {case}"),
    )
    .with_help(format!("rename it to `{suggestion}`"))
}
