//! The paper's §V as a measured table: for `sequence { fallback { c1 a1 } ... fallback
//! { cN aN } }`, the tree's size against the size of the equivalent FSM that `btc fsm`
//! derives. The README shows [`markdown`] for N = 1..10; a test keeps it in step, and
//! `cargo run -p bt-tests --example fsm_table` prints it.

use std::fmt::Write as _;

use bt_dsl::explore::{self, Limits};

/// The source of the N-pair tree, in canonical layout.
pub fn source(pairs: usize) -> String {
    let mut text = String::from("leaves Pairs {");
    for i in 1..=pairs {
        let _ = write!(text, " condition c{i} action a{i}");
    }
    text.push_str(" }\ntree Pairs");
    let _ = write!(text, "{pairs} {{ sequence {{");
    for i in 1..=pairs {
        let _ = write!(text, " fallback {{ c{i} a{i} }}");
    }
    text.push_str(" } }\n");
    bt_dsl::format::format(&text).expect("the generated source parses")
}

/// One row: N, tree nodes, tree lines, FSM states, transitions, guard literals, paths.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    /// Pairs.
    pub pairs: usize,
    /// Nodes of the tree.
    pub nodes: usize,
    /// Lines of the tree's definition in canonical layout.
    pub lines: usize,
    /// FSM states (the tree states, `Success` and `Failure` not counted).
    pub states: usize,
    /// FSM transitions.
    pub transitions: usize,
    /// Literals of every guard written as a disjunction of conjunctions.
    pub literals: String,
    /// Paths summed over all states.
    pub paths: String,
}

/// The row for `pairs` pairs.
pub fn row(pairs: usize) -> Row {
    let source = source(pairs);
    let program = bt_dsl::compile(&source)
        .program
        .expect("the generated source compiles");
    let exploration = explore::explore(&program, 0, Limits::default()).expect("few states");
    let stats = exploration.stats();
    let tree_start = source.find("tree ").expect("a tree");
    Row {
        pairs,
        nodes: stats.nodes,
        lines: source[tree_start..].lines().count(),
        states: stats.states,
        transitions: stats.transitions,
        literals: stats.literals.to_string(),
        paths: stats.paths.to_string(),
    }
}

/// The table for N = 1..=`max`, in Markdown.
pub fn markdown(max: usize) -> String {
    let mut out = String::from(
        "| N | tree nodes | tree lines | FSM states | FSM transitions | guard literals | paths |\n\
         |---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for pairs in 1..=max {
        let r = row(pairs);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.pairs, r.nodes, r.lines, r.states, r.transitions, r.literals, r.paths
        );
    }
    out
}
