//! A tree inlines the trees it uses, each with its own state, so a tree that uses
//! itself, directly or through others, would need infinite state: it is an error, and
//! the message shows the whole cycle.

use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Node, Program};

/// The subtree uses in `node`, with their spans, left to right.
fn uses(node: &Node, out: &mut Vec<(usize, crate::ast::Span)>) {
    if let Node::Subtree { tree, span, .. } = node {
        out.push((*tree, span.clone()));
    }
    for child in node.children() {
        uses(child, out);
    }
}

/// The trees that are on no cycle, each after every tree it uses (trees on a cycle and
/// their callers' edges to them are left out). Kahn's algorithm, so that long chains of
/// trees cost no call stack and each tree is visited once.
pub fn callees_first(program: &Program, recursive: &[bool]) -> Vec<usize> {
    let count = program.trees.len();
    let mut pending = vec![0usize; count];
    let mut callers: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (tree, def) in program.trees.iter().enumerate() {
        let mut callees = Vec::new();
        uses(&def.root, &mut callees);
        let mut callees: Vec<usize> = callees
            .into_iter()
            .map(|(t, _)| t)
            .filter(|&t| !recursive[t])
            .collect();
        callees.sort_unstable();
        callees.dedup();
        pending[tree] = callees.len();
        for callee in callees {
            callers[callee].push(tree);
        }
    }
    let mut ready: Vec<usize> = (0..count)
        .filter(|&t| !recursive[t] && pending[t] == 0)
        .collect();
    let mut order = Vec::with_capacity(count);
    while let Some(tree) = ready.pop() {
        order.push(tree);
        for &caller in &callers[tree] {
            pending[caller] -= 1;
            if pending[caller] == 0 && !recursive[caller] {
                ready.push(caller);
            }
        }
    }
    order
}

/// Reports every cycle; returns, per tree, whether it is on one.
pub fn check(program: &Program, diagnostics: &mut Vec<Diagnostic>) -> Vec<bool> {
    let edges: Vec<Vec<(usize, crate::ast::Span)>> = program
        .trees
        .iter()
        .map(|tree| {
            let mut out = Vec::new();
            uses(&tree.root, &mut out);
            out
        })
        .collect();
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let mut marks = vec![Mark::New; edges.len()];
    let mut recursive = vec![false; edges.len()];
    // An explicit stack of (tree, next edge), so long chains of trees cost no call stack.
    for start in 0..edges.len() {
        if marks[start] != Mark::New {
            continue;
        }
        let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
        marks[start] = Mark::Open;
        while let Some(&(tree, next)) = stack.last() {
            let Some((target, span)) = edges[tree].get(next).cloned() else {
                marks[tree] = Mark::Done;
                stack.pop();
                continue;
            };
            if let Some(top) = stack.last_mut() {
                top.1 += 1;
            }
            match marks[target] {
                Mark::New => {
                    marks[target] = Mark::Open;
                    stack.push((target, 0));
                }
                Mark::Open => {
                    let from = stack.iter().position(|&(t, _)| t == target).unwrap_or(0);
                    let cycle: Vec<usize> = stack[from..].iter().map(|&(t, _)| t).collect();
                    for &t in &cycle {
                        recursive[t] = true;
                    }
                    diagnostics.push(cycle_diagnostic(program, &cycle, &edges, span));
                }
                Mark::Done => {}
            }
        }
    }
    recursive
}

fn cycle_diagnostic(
    program: &Program,
    cycle: &[usize],
    edges: &[Vec<(usize, crate::ast::Span)>],
    closing: crate::ast::Span,
) -> Diagnostic {
    let name = |t: usize| program.trees[t].name.name.as_str();
    let mut path: Vec<&str> = cycle.iter().map(|&t| name(t)).collect();
    path.push(name(cycle[0]));
    let first = name(cycle[0]);
    let message = if cycle.len() == 1 {
        format!("the tree `{first}` uses itself")
    } else {
        format!(
            "the tree `{first}` uses itself through {}",
            path[1..path.len() - 1].join(", ")
        )
    };
    let mut diagnostic = Diagnostic::new(
        Code::RecursiveTree,
        message,
        closing,
        format!(
            "`{}` uses `{first}` here",
            name(*cycle.last().unwrap_or(&cycle[0]))
        ),
    );
    // Point at the other uses along the cycle too.
    for pair in cycle.windows(2) {
        if let Some((_, span)) = edges[pair[0]].iter().find(|(target, _)| *target == pair[1]) {
            diagnostic = diagnostic.with_label(
                span.clone(),
                format!("`{}` uses `{}`", name(pair[0]), name(pair[1])),
            );
        }
    }
    diagnostic.with_help(format!(
        "the cycle is {}; each use inlines the tree with its own state, so a tree cannot contain itself",
        path.join(" → ")
    ))
}
