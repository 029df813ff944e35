//! Ready-made observers (feature `std`): a [`StatusChangeLogger`] for people and a
//! [`JsonLinesTrace`] for tools.
//!
//! Both need to know where a tick begins and ends, which the [`Observer`] hooks alone do
//! not say: call [`TickTrace::begin_tick`] and [`TickTrace::end_tick`] around
//! [`Tree::tick_with`], or let [`tick_traced`] do it.

use std::collections::{HashMap, HashSet};
use std::io::{self, Write};
use std::vec::Vec;

use crate::{NodeInfo, NodeKind, Observer, Status, Tree, TreeInfo};

/// An observer that writes one record per tick.
pub trait TickTrace: Observer {
    /// Starts a tick: what is observed from now on belongs to it.
    fn begin_tick(&mut self);

    /// Ends the tick, whose root returned `status`, and writes its record.
    fn end_tick(&mut self, status: Status) -> io::Result<()>;
}

/// Ticks `tree` once with `trace` observing it, between `begin_tick` and `end_tick`.
pub fn tick_traced<L: ?Sized, T: Tree<L> + ?Sized, O: TickTrace>(
    tree: &mut T,
    leaves: &mut L,
    trace: &mut O,
) -> io::Result<Status> {
    trace.begin_tick();
    let status = tree.tick_with(leaves, &mut *trace);
    trace.end_tick(status)?;
    Ok(status)
}

fn node(tree: &'static TreeInfo, id: u16) -> Option<&'static NodeInfo> {
    tree.nodes.get(usize::from(id))
}

fn is_leaf(info: &NodeInfo) -> bool {
    matches!(info.kind, NodeKind::Action | NodeKind::Condition)
}

/// Two tables are one tree when they are the same static.
fn same(a: &'static TreeInfo, b: &'static TreeInfo) -> bool {
    core::ptr::eq(a, b)
}

/// Writes one JSON object per tick, one per line:
/// `{"tick":1,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":[],"started":["approach_object"],"nodes":"RRFR------"}`.
///
/// `ticked` lists the leaves in the order they returned, by their [`NodeInfo::name`]
/// (arguments included); `statuses` what each of them returned (`S`, `F`, `R`), at the
/// same index; `halted` the leaves whose halt hook was called; `started` the action uses
/// whose start hook was called, in order (each right before its tick). `nodes` has one
/// character per node of the root tree's [`TreeInfo`], by id: what the node returned in
/// the tick (`S`, `F`, `R`; the last time, if it was ticked more than once), `H` for a
/// leaf halted after it last returned, `-` for a node not ticked. This is the format of
/// `btc run --json`. Halts observed between ticks (by `halt_with`) are written with the
/// next tick.
#[derive(Debug)]
pub struct JsonLinesTrace<W: Write> {
    out: W,
    tick: u64,
    /// The leaves ticked this tick and what each returned.
    ticked: Vec<(&'static str, Status)>,
    halted: Vec<&'static str>,
    started: Vec<&'static str>,
    /// Every node ticked (with its status letter) or halted (`H`) since the last record.
    events: Vec<(&'static TreeInfo, u16, u8)>,
}

impl<W: Write> JsonLinesTrace<W> {
    /// A trace writing to `out`; the first tick is tick 1.
    pub fn new(out: W) -> Self {
        JsonLinesTrace {
            out,
            tick: 0,
            ticked: Vec::new(),
            halted: Vec::new(),
            started: Vec::new(),
            events: Vec::new(),
        }
    }

    /// The writer back.
    pub fn into_inner(self) -> W {
        self.out
    }

    /// The `nodes` field: the root tree is the one whose node 0 returned last (a
    /// subtree's root returns before the use that ticked it).
    fn nodes(&self) -> std::string::String {
        let Some(&(root, _, _)) = self
            .events
            .iter()
            .rev()
            .find(|(_, id, c)| *id == 0 && *c != b'H')
        else {
            return std::string::String::new();
        };
        let mut marks = std::vec![b'-'; root.nodes.len()];
        for &(tree, id, mark) in &self.events {
            if same(tree, root)
                && let Some(slot) = marks.get_mut(usize::from(id))
            {
                *slot = mark;
            }
        }
        marks.into_iter().map(char::from).collect()
    }
}

impl<W: Write> Observer for JsonLinesTrace<W> {
    fn on_tick(&mut self, tree: &'static TreeInfo, id: u16, status: Status) {
        if let Some(info) = node(tree, id).filter(|info| is_leaf(info)) {
            self.ticked.push((info.name, status));
        }
        self.events.push((tree, id, status.letter() as u8));
    }

    fn on_halt(&mut self, tree: &'static TreeInfo, id: u16) {
        self.halted
            .push(node(tree, id).map_or("?", |info| info.name));
        self.events.push((tree, id, b'H'));
    }

    fn on_start(&mut self, tree: &'static TreeInfo, id: u16) {
        self.started
            .push(node(tree, id).map_or("?", |info| info.name));
    }
}

impl<W: Write> TickTrace for JsonLinesTrace<W> {
    fn begin_tick(&mut self) {
        self.tick += 1;
        self.ticked.clear();
    }

    fn end_tick(&mut self, status: Status) -> io::Result<()> {
        let mut line = std::format!(
            "{{\"tick\":{},\"status\":\"{}\",\"ticked\":",
            self.tick,
            status.letter()
        );
        let names: Vec<&str> = self.ticked.iter().map(|&(name, _)| name).collect();
        json_list(&mut line, &names);
        line.push_str(",\"statuses\":[");
        for (i, &(_, status)) in self.ticked.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push('"');
            line.push(status.letter());
            line.push('"');
        }
        line.push(']');
        line.push_str(",\"halted\":");
        json_list(&mut line, &self.halted);
        line.push_str(",\"started\":");
        json_list(&mut line, &self.started);
        line.push_str(",\"nodes\":\"");
        line.push_str(&self.nodes());
        line.push_str("\"}\n");
        self.ticked.clear();
        self.halted.clear();
        self.started.clear();
        self.events.clear();
        self.out.write_all(line.as_bytes())
    }
}

fn json_list(out: &mut std::string::String, names: &[&str]) {
    out.push('[');
    for (i, name) in names.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push('"');
        for c in name.chars() {
            match c {
                '"' => out.push_str("\\\""),
                '\\' => out.push_str("\\\\"),
                '\n' => out.push_str("\\n"),
                '\r' => out.push_str("\\r"),
                '\t' => out.push_str("\\t"),
                c if (c as u32) < 0x20 => out.push_str(&std::format!("\\u{:04x}", c as u32)),
                c => out.push(c),
            }
        }
        out.push('"');
    }
    out.push(']');
}

/// What a node was after a tick: its status, or halted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Returned(Status),
    Halted,
}

/// Prints, after each tick, the nodes whose status changed since the previous tick,
/// indented by depth, like `Running → Success`; a halted leaf shows `Running → halted`.
///
/// ```text
/// tick 4: Running
/// PickAndPlace
///     fallback: Success → Running
///       object_close: Success → Failure
///       approach_object: idle → Running
///       pick_object: Running → halted
/// ```
///
/// An action whose start hook ran in the tick says so: `approach_object: idle → Running,
/// started`, also when its status is the one of the previous tick.
///
/// A node that was not ticked is idle, silently: only ticked and halted nodes are
/// compared. The root tree comes first, then each subtree with changes, under its name.
/// A subtree used twice has one table, so its two uses are not told apart.
#[derive(Debug)]
pub struct StatusChangeLogger<W: Write> {
    out: W,
    tick: u64,
    /// Each node's state after the previous tick.
    previous: HashMap<NodeKey, State>,
    /// The nodes ticked or halted in this tick, in the order first seen, with their
    /// latest state, and where each one is in that list.
    current: Vec<(&'static TreeInfo, u16, State)>,
    current_at: HashMap<NodeKey, usize>,
    started: HashSet<NodeKey>,
}

/// A node of a tree table, by the table's address and the node's id: maps keyed by it
/// keep the logger linear in the nodes a tick reaches.
type NodeKey = (usize, u16);

fn key(tree: &'static TreeInfo, id: u16) -> NodeKey {
    (core::ptr::from_ref(tree) as usize, id)
}

impl<W: Write> StatusChangeLogger<W> {
    /// A logger writing to `out`; the first tick is tick 1.
    pub fn new(out: W) -> Self {
        StatusChangeLogger {
            out,
            tick: 0,
            previous: HashMap::new(),
            current: Vec::new(),
            current_at: HashMap::new(),
            started: HashSet::new(),
        }
    }

    /// The writer back.
    pub fn into_inner(self) -> W {
        self.out
    }

    fn record(&mut self, tree: &'static TreeInfo, id: u16, state: State) {
        match self.current_at.get(&key(tree, id)) {
            Some(&at) => self.current[at].2 = state,
            None => {
                self.current_at.insert(key(tree, id), self.current.len());
                self.current.push((tree, id, state));
            }
        }
    }
}

impl<W: Write> Observer for StatusChangeLogger<W> {
    fn on_tick(&mut self, tree: &'static TreeInfo, id: u16, status: Status) {
        self.record(tree, id, State::Returned(status));
    }

    fn on_halt(&mut self, tree: &'static TreeInfo, id: u16) {
        self.record(tree, id, State::Halted);
    }

    fn on_start(&mut self, tree: &'static TreeInfo, id: u16) {
        self.started.insert(key(tree, id));
    }
}

fn depth(tree: &'static TreeInfo, id: u16) -> usize {
    let mut depth = 0;
    let mut at = node(tree, id).and_then(|info| info.parent);
    // Bounded by the table's size, so a malformed table cannot loop forever.
    while let Some(parent) = at {
        if depth > tree.nodes.len() {
            break;
        }
        depth += 1;
        at = node(tree, parent).and_then(|info| info.parent);
    }
    depth
}

fn describe(state: Option<State>) -> &'static str {
    match state {
        None | Some(State::Halted) => "idle",
        Some(State::Returned(Status::Success)) => "Success",
        Some(State::Returned(Status::Failure)) => "Failure",
        Some(State::Returned(Status::Running)) => "Running",
    }
}

impl<W: Write> TickTrace for StatusChangeLogger<W> {
    fn begin_tick(&mut self) {
        self.tick += 1;
    }

    fn end_tick(&mut self, status: Status) -> io::Result<()> {
        let mut text = std::format!("tick {}: {:?}\n", self.tick, status);
        // The root tree returns last; the others in the order they were first seen. Each
        // tree's changes: the nodes whose state differs from the previous tick's, or that
        // started.
        type Changes = Vec<(u16, Option<State>, State, bool)>;
        let mut trees: Vec<(&'static TreeInfo, Changes)> = Vec::new();
        let mut tree_at: HashMap<usize, usize> = HashMap::new();
        if let Some(&(root, _, _)) = self.current.last() {
            tree_at.insert(key(root, 0).0, 0);
            trees.push((root, Vec::new()));
        }
        for &(tree, id, now) in &self.current {
            let at = *tree_at.entry(key(tree, 0).0).or_insert_with(|| {
                trees.push((tree, Vec::new()));
                trees.len() - 1
            });
            let before = self.previous.get(&key(tree, id)).copied();
            let started = self.started.contains(&key(tree, id));
            if before != Some(now) || started {
                trees[at].1.push((id, before, now, started));
            }
        }
        for (tree, mut changes) in trees {
            if changes.is_empty() {
                continue;
            }
            changes.sort_by_key(|&(id, ..)| id);
            text.push_str(tree.name);
            text.push('\n');
            for (id, before, now, started) in changes {
                let name = node(tree, id).map_or("?", |info| info.name);
                let indent = 4 + 2 * depth(tree, id);
                let now = match now {
                    State::Halted => "halted",
                    returned => describe(Some(returned)),
                };
                let start = if started { ", started" } else { "" };
                text.push_str(&std::format!(
                    "{:indent$}{name}: {} → {now}{start}\n",
                    "",
                    describe(before)
                ));
            }
        }
        self.previous.clear();
        self.previous.extend(
            self.current
                .drain(..)
                .map(|(tree, id, state)| (key(tree, id), state)),
        );
        self.current_at.clear();
        self.started.clear();
        self.out.write_all(text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::String;

    const fn leaf(kind: NodeKind, name: &'static str, parent: u16) -> NodeInfo {
        NodeInfo {
            kind,
            name,
            parent: Some(parent),
            line: 1,
            column: 1,
        }
    }

    /// `sequence { fallback { object_close approach_object } fallback { object_picked pick_object } }`
    static PICK: TreeInfo = TreeInfo {
        name: "PickAndPlace",
        nodes: &[
            NodeInfo {
                kind: NodeKind::Sequence,
                name: "sequence",
                parent: None,
                line: 2,
                column: 5,
            },
            leaf(NodeKind::Fallback, "fallback", 0),
            leaf(NodeKind::Condition, "object_close", 1),
            leaf(NodeKind::Action, "approach_object", 1),
            leaf(NodeKind::Fallback, "fallback", 0),
            leaf(NodeKind::Condition, "object_picked", 4),
            leaf(NodeKind::Action, "pick_object", 4),
        ],
    };

    static GRASP: TreeInfo = TreeInfo {
        name: "Grasp",
        nodes: &[
            NodeInfo {
                kind: NodeKind::Fallback,
                name: "fallback",
                parent: None,
                line: 1,
                column: 1,
            },
            leaf(NodeKind::Action, "grasp(\"left \\ hand\")", 0),
        ],
    };

    use Status::{Failure as F, Running as R, Success as S};

    /// Ticks 3 and 4 of the worked example in the language reference.
    fn ticks<O: TickTrace>(o: &mut O) {
        o.begin_tick();
        for (id, status) in [(2, S), (1, S), (5, F)] {
            o.on_tick(&PICK, id, status);
        }
        o.on_start(&PICK, 6);
        for (id, status) in [(6, R), (4, R), (0, R)] {
            o.on_tick(&PICK, id, status);
        }
        o.end_tick(R).unwrap();
        o.begin_tick();
        o.on_tick(&PICK, 2, F);
        o.on_start(&PICK, 3);
        for (id, status) in [(3, R), (1, R)] {
            o.on_tick(&PICK, id, status);
        }
        o.on_halt(&PICK, 6);
        o.on_tick(&PICK, 0, R);
        o.end_tick(R).unwrap();
    }

    #[test]
    fn json_lines_list_leaves_in_order_and_halts() {
        let mut trace = JsonLinesTrace::new(Vec::new());
        ticks(&mut trace);
        trace.begin_tick();
        trace.on_start(&GRASP, 1);
        trace.on_tick(&GRASP, 1, S);
        trace.on_tick(&GRASP, 0, S);
        trace.on_start(&PICK, 99);
        trace.on_tick(&PICK, 99, S);
        trace.end_tick(S).unwrap();
        let text = String::from_utf8(trace.into_inner()).unwrap();
        assert_eq!(
            text,
            concat!(
                r#"{"tick":1,"status":"R","ticked":["object_close","object_picked","pick_object"],"statuses":["S","F","R"],"halted":[],"started":["pick_object"],"nodes":"RSS-RFR"}"#,
                "\n",
                r#"{"tick":2,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":["pick_object"],"started":["approach_object"],"nodes":"RRFR--H"}"#,
                "\n",
                r#"{"tick":3,"status":"S","ticked":["grasp(\"left \\ hand\")"],"statuses":["S"],"halted":[],"started":["grasp(\"left \\ hand\")","?"],"nodes":"SS"}"#,
                "\n",
            )
        );
    }

    #[test]
    fn logger_prints_only_changes_indented_by_depth() {
        let mut logger = StatusChangeLogger::new(Vec::new());
        ticks(&mut logger);
        let text = String::from_utf8(logger.into_inner()).unwrap();
        assert_eq!(
            text,
            "tick 1: Running
PickAndPlace
    sequence: idle → Running
      fallback: idle → Success
        object_close: idle → Success
      fallback: idle → Running
        object_picked: idle → Failure
        pick_object: idle → Running, started
tick 2: Running
PickAndPlace
      fallback: Success → Running
        object_close: Success → Failure
        approach_object: idle → Running, started
        pick_object: Running → halted
"
        );
    }

    #[test]
    fn logger_shows_a_start_even_when_the_status_is_the_same() {
        let mut logger = StatusChangeLogger::new(Vec::new());
        for _ in 0..3 {
            logger.begin_tick();
            logger.on_tick(&PICK, 6, S);
            logger.end_tick(S).unwrap();
        }
        logger.begin_tick();
        logger.on_start(&PICK, 6);
        logger.on_tick(&PICK, 6, S);
        logger.end_tick(S).unwrap();
        let text = String::from_utf8(logger.into_inner()).unwrap();
        assert_eq!(
            text,
            "tick 1: Success
PickAndPlace
        pick_object: idle → Success
tick 2: Success
tick 3: Success
tick 4: Success
PickAndPlace
        pick_object: Success → Success, started
"
        );
    }

    #[test]
    fn logger_puts_the_root_tree_first_and_survives_bad_ids() {
        let mut logger = StatusChangeLogger::new(Vec::new());
        logger.begin_tick();
        logger.on_tick(&GRASP, 1, S);
        logger.on_tick(&GRASP, 0, S);
        logger.on_tick(&PICK, 40, S);
        logger.on_tick(&PICK, 0, S);
        logger.end_tick(S).unwrap();
        logger.begin_tick();
        logger.on_tick(&GRASP, 1, S);
        logger.on_tick(&GRASP, 0, S);
        logger.on_tick(&PICK, 0, S);
        logger.end_tick(S).unwrap();
        let text = String::from_utf8(logger.into_inner()).unwrap();
        assert_eq!(
            text,
            "tick 1: Success
PickAndPlace
    sequence: idle → Success
    ?: idle → Success
Grasp
    fallback: idle → Success
      grasp(\"left \\ hand\"): idle → Success
tick 2: Success
"
        );
    }
}
