//! Which statuses each node can return, and the children that can therefore never be
//! ticked: a sequence stops at a child that never succeeds, a fallback at one that
//! never fails, so whatever follows such a child is dead code.

use crate::ast::LeafKind;
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Decorator, Node, Program};

/// The set of statuses a node can return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Statuses {
    /// It can succeed.
    pub success: bool,
    /// It can fail.
    pub failure: bool,
    /// It can be Running.
    pub running: bool,
}

impl Statuses {
    const ALL: Statuses = Statuses {
        success: true,
        failure: true,
        running: true,
    };
    const CONDITION: Statuses = Statuses {
        success: true,
        failure: true,
        running: false,
    };
}

/// The statuses `node` can return; `trees` holds those of every tree's root (trees on
/// a cycle count as able to return anything).
pub fn statuses(node: &Node, program: &Program, trees: &[Option<Statuses>]) -> Statuses {
    match node {
        Node::Leaf { decl, .. } => match program.leaf(*decl).kind {
            LeafKind::Condition => Statuses::CONDITION,
            LeafKind::Action => Statuses::ALL,
        },
        Node::Subtree { tree, .. } => trees.get(*tree).copied().flatten().unwrap_or(Statuses::ALL),
        Node::Sequence { children, .. } => {
            chain(children.iter().map(|c| statuses(c, program, trees)), false)
        }
        Node::Fallback { children, .. } => {
            chain(children.iter().map(|c| statuses(c, program, trees)), true)
        }
        Node::Parallel {
            threshold,
            children,
            ..
        } => {
            let all: Vec<Statuses> = children
                .iter()
                .map(|c| statuses(c, program, trees))
                .collect();
            let can_succeed = all.iter().filter(|s| s.success).count();
            let can_fail = all.iter().filter(|s| s.failure).count();
            Statuses {
                success: can_succeed >= *threshold,
                failure: can_fail > children.len().saturating_sub(*threshold),
                // Over-approximated: a warning must never be wrong.
                running: all.iter().any(|s| s.running),
            }
        }
        Node::Decorator { kind, child, .. } => {
            let c = statuses(child, program, trees);
            let finished = c.success || c.failure;
            match kind {
                Decorator::Invert => Statuses {
                    success: c.failure,
                    failure: c.success,
                    running: c.running,
                },
                Decorator::ForceSuccess => Statuses {
                    success: finished,
                    failure: false,
                    running: c.running,
                },
                Decorator::ForceFailure => Statuses {
                    success: false,
                    failure: finished,
                    running: c.running,
                },
                Decorator::Retry(n) => Statuses {
                    running: c.running || (c.failure && *n > 1),
                    ..c
                },
                Decorator::Repeat(n) => Statuses {
                    running: c.running || (c.success && *n > 1),
                    ..c
                },
                // Only a child that was Running can time out.
                Decorator::Timeout(_) => Statuses {
                    failure: c.failure || c.running,
                    ..c
                },
                Decorator::Delay(d) => Statuses {
                    running: c.running || !d.is_zero(),
                    ..c
                },
            }
        }
    }
}

/// A sequence (`fallback: false`) or fallback over children with these statuses.
fn chain(children: impl Iterator<Item = Statuses>, fallback: bool) -> Statuses {
    // `go` is the status that moves on to the next child, `stop` the one that decides.
    let mut out = Statuses::default();
    let mut reached = true;
    for child in children {
        if !reached {
            break;
        }
        let (go, stop) = if fallback {
            (child.failure, child.success)
        } else {
            (child.success, child.failure)
        };
        if fallback {
            out.success |= stop;
        } else {
            out.failure |= stop;
        }
        out.running |= child.running;
        reached = go;
    }
    if reached {
        if fallback {
            out.failure = true;
        } else {
            out.success = true;
        }
    }
    out
}

/// Warns about every child that can never be ticked.
pub fn check(program: &Program, recursive: &[bool], diagnostics: &mut Vec<Diagnostic>) {
    let trees = tree_statuses(program, recursive);
    for tree in &program.trees {
        warn_unreachable(&tree.root, program, &trees, diagnostics);
    }
}

/// The statuses of every tree's root, computed callees first.
pub(super) fn tree_statuses(program: &Program, recursive: &[bool]) -> Vec<Option<Statuses>> {
    let mut done: Vec<Option<Statuses>> = vec![None; program.trees.len()];
    for (index, on_cycle) in recursive.iter().enumerate() {
        if *on_cycle {
            done[index] = Some(Statuses::ALL);
        }
    }
    for index in super::cycles::callees_first(program, recursive) {
        done[index] = Some(statuses(&program.trees[index].root, program, &done));
    }
    done
}

fn warn_unreachable(
    node: &Node,
    program: &Program,
    trees: &[Option<Statuses>],
    diagnostics: &mut Vec<Diagnostic>,
) {
    let (children, fallback, word) = match node {
        Node::Sequence {
            children, memory, ..
        } => (
            children,
            false,
            if *memory { "sequence*" } else { "sequence" },
        ),
        Node::Fallback {
            children, memory, ..
        } => (
            children,
            true,
            if *memory { "fallback*" } else { "fallback" },
        ),
        _ => {
            for child in node.children() {
                warn_unreachable(child, program, trees, diagnostics);
            }
            return;
        }
    };
    for (index, child) in children.iter().enumerate() {
        warn_unreachable(child, program, trees, diagnostics);
        let s = statuses(child, program, trees);
        let moves_on = if fallback { s.failure } else { s.success };
        if let (false, Some(next)) = (moves_on, children.get(index + 1)) {
            let last = children.last().map_or(next.span().end, |c| c.span().end);
            let (never, verb) = if fallback {
                ("fails", "succeeds or runs")
            } else {
                ("succeeds", "fails or runs")
            };
            diagnostics.push(
                Diagnostic::new(
                    Code::UnreachableChild,
                    match children.len() - index - 1 {
                        1 => "this child can never be ticked".to_owned(),
                        n => format!("these {n} children can never be ticked"),
                    },
                    next.span().start..last,
                    "never ticked",
                )
                .with_label(child.span().clone(), format!("this never {never}: it always {verb}"))
                .with_help(format!(
                    "a `{word}` moves to its next child only when one {}; remove the dead children or reorder them",
                    if fallback { "fails" } else { "succeeds" }
                )),
            );
            return;
        }
    }
}
