//! Variables that no use reads or no use writes (LANGUAGE.md §7).
//!
//! A variable nothing reads is work thrown away, unless the program reads it: the
//! variables of a `pub` tree are fields of its public `vars`, so only the others are
//! reported. A variable nothing writes is a constant in disguise, or an input that
//! should have been a port (`tree T(x: in X)`), which the program sets through `vars`.

use crate::ast::Mode;
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Binding, Node, Program};

/// Warns about each variable of each tree written in the source that no use reads, or
/// that no use writes.
pub fn check(program: &Program, diagnostics: &mut Vec<Diagnostic>) {
    for (_, tree) in program.source_trees() {
        if tree.vars.is_empty() {
            continue;
        }
        let mut read = vec![false; tree.vars.len()];
        let mut written = vec![false; tree.vars.len()];
        let mut nodes = vec![&tree.root];
        while let Some(node) = nodes.pop() {
            nodes.extend(node.children());
            let (count, mode): (usize, &dyn Fn(usize) -> Option<Mode>) = match node {
                Node::Leaf { decl, args, .. } => {
                    let decl = program.leaf(*decl);
                    (args.len(), &|i| decl.mode(i))
                }
                Node::Subtree {
                    tree: used, args, ..
                } => {
                    let used = &program.trees[*used];
                    (args.len(), &|i| used.mode(i))
                }
                _ => continue,
            };
            for i in 0..count {
                if let (Binding::Var(v), Some(m)) = (node.binding(i), mode(i)) {
                    read[v] |= m.reads();
                    written[v] |= m.writes();
                }
            }
        }
        for (v, var) in tree.vars.iter().enumerate() {
            if !written[v] {
                let help = match &var.value {
                    Some(value) => format!(
                        "it is always `{}`: pass the constant instead, or, for a value the program sets, make it a port: `tree {}({}: in {})`",
                        value.text, tree.name.name, var.name.name, var.ty.text
                    ),
                    None => format!(
                        "pass it to an `out` parameter, give it a value (`var {}: {} = ..`), or make it a port the program sets",
                        var.name.name, var.ty.text
                    ),
                };
                diagnostics.push(
                    Diagnostic::new(
                        Code::VariableNeverWritten,
                        format!(
                            "no use in `{}` writes the variable `{}`",
                            tree.name.name, var.name.name
                        ),
                        var.name.span.clone(),
                        "never written",
                    )
                    .with_help(help),
                );
            }
            if !read[v] && tree.vis.is_none() {
                diagnostics.push(
                    Diagnostic::new(
                        Code::VariableNeverRead,
                        format!("no use in `{}` reads the variable `{}`", tree.name.name, var.name.name),
                        var.name.span.clone(),
                        "never read",
                    )
                    .with_help(
                        "pass it to an `in` or `inout` parameter, or remove it; a `pub` tree's variables are read by the program and not reported",
                    ),
                );
            }
        }
    }
}
