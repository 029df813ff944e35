//! A tree-shaped trace of one tick, for people.

use std::fmt::Write as _;

use super::{Observer, Status, node_label};
use crate::ir::{Node, Program};

/// An [`Observer`] that draws what one tick did as an indented tree: every node ticked,
/// in order, with what it returned, and every leaf halted, as `halt name` at the level of
/// the node whose halt reached it.
///
/// ```text
/// sequence → R
///   fallback → R
///     object_close → F
///     approach_object → R
///   halt pick_object
/// ```
#[derive(Debug, Clone)]
pub struct Trace<'p> {
    program: &'p Program,
    /// Depth, text and (once the node returned) status of every line so far.
    lines: Vec<(usize, String, Option<Status>)>,
    /// The lines of the nodes entered and not yet returned.
    open: Vec<usize>,
}

impl<'p> Trace<'p> {
    /// An empty trace of a tree of `program`.
    pub fn new(program: &'p Program) -> Self {
        Trace {
            program,
            lines: Vec::new(),
            open: Vec::new(),
        }
    }

    /// The trace so far, each line indented by `indent` spaces plus two per level.
    pub fn render(&self, indent: usize) -> String {
        let mut out = String::new();
        for (depth, text, status) in &self.lines {
            let _ = write!(out, "{:width$}{text}", "", width = indent + 2 * depth);
            if let Some(status) = status {
                let _ = write!(out, " → {}", status.letter());
            }
            out.push('\n');
        }
        out
    }

    /// Forgets what was traced, for the next tick.
    pub fn clear(&mut self) {
        self.lines.clear();
        self.open.clear();
    }
}

impl Observer for Trace<'_> {
    fn enter(&mut self, node: &Node, depth: usize) {
        self.open.push(self.lines.len());
        self.lines
            .push((depth, node_label(self.program, node), None));
    }

    fn exit(&mut self, _node: &Node, _depth: usize, status: Status) {
        if let Some(line) = self.open.pop() {
            self.lines[line].2 = Some(status);
        }
    }

    fn halted(&mut self, node: &Node, _depth: usize) {
        if let Node::Leaf { .. } = node {
            // At the level of the children of the node still being ticked: that is the
            // level of the sibling (or parallel child) whose halt reached this leaf.
            let label = format!("halt {}", node_label(self.program, node));
            self.lines.push((self.open.len(), label, None));
        }
    }
}
