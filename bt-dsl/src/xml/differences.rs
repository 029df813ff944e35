//! The exported nodes whose meaning differs in BehaviorTree.CPP 4 (`docs/interop.md`,
//! "Semantic differences"): the exporter warns about each, and writes the XML anyway.

use crate::ast::Span;
use crate::check::{Statuses, root_statuses, statuses};
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Decorator, Node, Program};

/// One warning per node of `program` that BehaviorTree.CPP would tick differently:
///
/// - W0204, a `parallel(M)` with several children: ours ticks every child on every tick,
///   finished ones too; BehaviorTree.CPP's `Parallel` stops at the child whose status
///   decides, leaving the children after it unticked, and does not tick a finished child
///   again until the parallel completes.
/// - W0205, a `retry(n)`/`repeat(n)` around a child that can be Running: when such a
///   child finishes in a later tick, ours starts the next attempt on the next tick;
///   BehaviorTree.CPP's `RetryUntilSuccessful`/`Repeat` start it at once, in the same tick.
///
/// A retry or repeat whose child cannot be Running finishes each attempt in the tick it
/// starts, and there both agree.
pub fn differences(program: &Program) -> Vec<Diagnostic> {
    let trees = root_statuses(program);
    let mut out = Vec::new();
    for tree in &program.trees {
        visit(&tree.root, program, &trees, &mut out);
    }
    out.sort_by_key(|d| (d.span().start, d.span().end, d.code));
    // A tree with parameters and its instances hold the same nodes: one warning each,
    // as the XML holds the tree once.
    out.dedup_by(|a, b| a.code == b.code && a.span() == b.span());
    out
}

fn visit(node: &Node, program: &Program, trees: &[Option<Statuses>], out: &mut Vec<Diagnostic>) {
    let can_run = |node: &Node| statuses(node, program, trees).running;
    match node {
        Node::Parallel {
            memory,
            threshold,
            children,
            span,
        } if children.len() > 1 => {
            let written = Node::parallel_text(*memory, *threshold);
            // `parallel*` agrees on finished children, not on where a tick stops.
            let (ticks, label) = match memory {
                false => (
                    "ticks every child in every tick",
                    "here every child is ticked, finished ones too",
                ),
                true => (
                    "ticks every unfinished child in every tick",
                    "here every unfinished child is ticked, after the deciding one too",
                ),
            };
            out.push(
                Diagnostic::new(
                    Code::ExportParallel,
                    format!("`{written}` {ticks}; BehaviorTree.CPP's `Parallel` does not"),
                    span.clone(),
                    label,
                )
                .with_help(
                    "BehaviorTree.CPP's `Parallel` stops at the child that decides its status, \
                     and does not tick a child that finished again until the parallel completes",
                ),
            );
        }
        Node::Decorator {
            kind: Decorator::Retry(n),
            child,
            span,
        } if can_run(child) => out.push(loop_warning(
            ("retry", "RetryUntilSuccessful", "fails"),
            *n,
            span,
        )),
        Node::Decorator {
            kind: Decorator::Repeat(n),
            child,
            span,
        } if can_run(child) => out.push(loop_warning(("repeat", "Repeat", "succeeds"), *n, span)),
        _ => {}
    }
    for child in node.children() {
        visit(child, program, trees, out);
    }
}

/// W0205 for `word(n)` at `span`, which is `there` in BehaviorTree.CPP and starts a
/// new attempt when its child `ends`.
fn loop_warning((word, there, ends): (&str, &str, &str), n: u32, span: &Span) -> Diagnostic {
    Diagnostic::new(
        Code::ExportLoop,
        format!(
            "`{word}({n})` starts its next attempt on the next tick; \
             BehaviorTree.CPP's `{there}` starts it in the same tick"
        ),
        span.clone(),
        format!(
            "its child can be Running; when it then {ends}, BehaviorTree.CPP ticks it again at once"
        ),
    )
    .with_help(
        "here each attempt gets a tick of its own, so a reactive parent can preempt between \
         attempts",
    )
}

#[cfg(test)]
mod tests {
    use super::differences;

    fn codes(source: &str) -> Vec<&'static str> {
        let program = crate::compile(source).program.expect("a valid source");
        differences(&program)
            .iter()
            .map(|d| d.code.as_str())
            .collect()
    }

    const LEAVES: &str = "leaves L { condition c  condition d  action a }\n";

    #[test]
    fn loops_around_children_that_cannot_run_and_single_child_parallels_agree() {
        assert!(codes(&format!("{LEAVES} tree T {{ sequence {{ retry(3) c parallel(1) {{ a }} repeat(2) invert d }} }}")).is_empty());
    }

    #[test]
    fn each_node_that_differs_gets_its_warning() {
        assert_eq!(
            codes(&format!(
                "{LEAVES} tree T {{ sequence {{ parallel(2) {{ c a }} retry(2) a repeat(3) sequence {{ c a }} }} }}"
            )),
            ["W0204", "W0205", "W0205"]
        );
        // Through a subtree: the child can be Running because the tree it uses can.
        assert_eq!(
            codes(&format!(
                "{LEAVES} tree S {{ fallback {{ c a }} }} tree T {{ retry(2) S }}"
            )),
            ["W0205"]
        );
    }

    #[test]
    fn a_node_of_a_tree_with_parameters_is_warned_about_once() {
        // The tree and each of its instances hold the same nodes, at the same spans.
        assert_eq!(
            codes(
                "leaves L { action a(o: &str) } \
                 tree S(o: &str) { retry(2) a(o) } tree T { sequence { S(\"x\") S(\"y\") } }"
            ),
            ["W0205"]
        );
    }
}
