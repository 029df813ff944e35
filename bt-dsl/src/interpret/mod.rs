//! The interpreter: runs a checked program directly, with the semantics of the language
//! reference, independently of the code generator.
//!
//! [`Interpreter`] walks the [`ir`](crate::ir) of one tree next to a state tree of the
//! same shape and calls a [`Leaves`] handler for every leaf it ticks or halts. It is
//! written to follow the rules of the reference one by one rather than to be fast: the
//! generated code and this interpreter are checked against each other.
//!
//! [`Script`] and [`ScriptedLeaves`] drive a tree from a JSON script of leaf statuses,
//! and [`run_script`] runs one for a number of ticks, for dry runs (`btc run`) and for
//! unit tests of trees written in the language.

mod data;
mod nodes;
// Scripts are JSON: they come with the `cli` feature.
#[cfg(feature = "cli")]
mod script;
#[cfg(feature = "cli")]
mod scripted;
mod trace;
mod uses;

#[cfg(all(test, feature = "cli"))]
mod tests;

pub use data::{UseData, Variables, use_data};
pub use nodes::NodeStatuses;
#[cfg(feature = "cli")]
pub use script::{Script, ScriptError, ScriptErrorKind};
#[cfg(feature = "cli")]
pub use scripted::{ScriptedLeaves, TickRecord, Ticks, run_script};
pub use trace::Trace;
pub use uses::{canonical, leaf_uses};

use std::fmt;
use std::time::Duration;

use crate::ast::{Arg, LeafKind};
use crate::ir::{Decorator, LeafDecl, Node, Program};

/// The result of ticking a node.
///
/// The same three values as `bt_runtime::Status`; `bt-dsl` cannot depend on
/// `bt-runtime` (whose macros depend on `bt-dsl`), so the interpreter has its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// The node reached its goal.
    Success,
    /// The node cannot reach its goal.
    Failure,
    /// The node needs more ticks.
    Running,
}

impl Status {
    /// The one-letter form used in scripts and traces: `S`, `F` or `R`.
    pub const fn letter(self) -> char {
        match self {
            Status::Success => 'S',
            Status::Failure => 'F',
            Status::Running => 'R',
        }
    }

    /// `Success` for `true`, `Failure` for `false`: how a condition's answer becomes a status.
    pub const fn from_bool(holds: bool) -> Status {
        if holds {
            Status::Success
        } else {
            Status::Failure
        }
    }

    /// Whether the status is Success or Failure.
    pub const fn is_finished(self) -> bool {
        !matches!(self, Status::Running)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Success => "Success",
            Status::Failure => "Failure",
            Status::Running => "Running",
        })
    }
}

/// One call of a leaf: which declaration, with which arguments, at which use.
#[derive(Debug, Clone, Copy)]
pub struct LeafCall<'a> {
    /// The leaf's declaration.
    pub decl: &'a LeafDecl,
    /// The index of the declaration in the leaves block.
    pub index: usize,
    /// The arguments of this use, one per parameter.
    pub args: &'a [Arg],
    /// The use in the IR. Every use of a subtree shares the subtree's nodes, so this
    /// identifies a use only within one tree.
    pub node: &'a Node,
    /// The use among every leaf use of the tree being run, each copy of a subtree
    /// counted apart, numbered from 0 in depth-first order: what owns a per-use state.
    pub instance: usize,
}

impl LeafCall<'_> {
    /// The leaf's name.
    pub fn name(&self) -> &str {
        &self.decl.name.name
    }

    /// Condition or action.
    pub fn kind(&self) -> LeafKind {
        self.decl.kind
    }

    /// The call as written: `object_close`, `grasp(Hand::Left)`.
    pub fn text(&self) -> String {
        call_text(self.name(), self.args)
    }
}

/// The call text of a leaf use: the name, then the arguments' texts joined by `, ` in
/// parentheses when there are any.
pub fn call_text(name: &str, args: &[Arg]) -> String {
    if args.is_empty() {
        return name.to_owned();
    }
    let args: Vec<&str> = args.iter().map(|arg| arg.text.as_str()).collect();
    format!("{name}({})", args.join(", "))
}

/// A short description of a node: the call text of a leaf use, the tree name of a
/// subtree use, the keyword (with its count) for the other nodes.
pub fn node_label(program: &Program, node: &Node) -> String {
    match node {
        Node::Sequence { memory, .. } => if *memory { "sequence*" } else { "sequence" }.to_owned(),
        Node::Fallback { memory, .. } => if *memory { "fallback*" } else { "fallback" }.to_owned(),
        Node::Parallel {
            memory, threshold, ..
        } => Node::parallel_text(*memory, *threshold),
        Node::Decorator { kind, .. } => kind.text(),
        Node::Leaf { decl, args, .. } => call_text(&program.leaf(*decl).name.name, args),
        Node::Subtree { tree, args, .. } => call_text(&program.trees[*tree].name.name, args),
    }
}

/// What the interpreter calls for leaves: the counterpart of the generated leaves trait.
///
/// As in the generated trait, a condition answers with a `bool`, so it cannot be Running,
/// and only actions are ever halted.
pub trait Leaves {
    /// Ticks the condition `leaf`: whether it holds.
    fn condition(&mut self, leaf: LeafCall<'_>) -> bool;

    /// Ticks the action `leaf`.
    fn action(&mut self, leaf: LeafCall<'_>) -> Status;

    /// Halts the action `leaf`, which returned Running on its last tick and has not
    /// finished since. Called at most once per Running stretch.
    fn halt(&mut self, leaf: LeafCall<'_>) {
        let _ = leaf;
    }

    /// Starts the action `leaf`: called right before [`Leaves::action`] when the use was
    /// not Running after the previous tick. A per-use state is `Default::default()`
    /// again from here on.
    fn start(&mut self, leaf: LeafCall<'_>) {
        let _ = leaf;
    }

    /// Reads the clock of the leaves block: at most once per tick, when the first
    /// `timeout` or `delay` is reached. Trees without timing nodes never call it; the
    /// default, for them, is a clock that stands still at zero.
    fn now(&mut self) -> Duration {
        Duration::ZERO
    }
}

/// Watches what the interpreter does; every method defaults to doing nothing.
///
/// `depth` counts from 0 at the root of the tree being run; the root of a subtree is one
/// deeper than its use.
pub trait Observer {
    /// `node` is about to be ticked.
    fn enter(&mut self, node: &Node, depth: usize) {
        let _ = (node, depth);
    }

    /// `node` returned `status`.
    fn exit(&mut self, node: &Node, depth: usize, status: Status) {
        let _ = (node, depth, status);
    }

    /// `node`, which was Running, has been halted: after its descendants, and for a
    /// leaf right after its halt hook was called.
    fn halted(&mut self, node: &Node, depth: usize) {
        let _ = (node, depth);
    }

    /// The action use `node` started: right after its start hook was called, before its
    /// tick (as `bt_runtime::Observer::on_start` in generated code).
    fn started(&mut self, node: &Node, depth: usize) {
        let _ = (node, depth);
    }
}

/// Two observers watching one run, the first told first.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn enter(&mut self, node: &Node, depth: usize) {
        self.0.enter(node, depth);
        self.1.enter(node, depth);
    }

    fn exit(&mut self, node: &Node, depth: usize, status: Status) {
        self.0.exit(node, depth, status);
        self.1.exit(node, depth, status);
    }

    fn halted(&mut self, node: &Node, depth: usize) {
        self.0.halted(node, depth);
        self.1.halted(node, depth);
    }

    fn started(&mut self, node: &Node, depth: usize) {
        self.0.started(node, depth);
        self.1.started(node, depth);
    }
}

/// The observer that observes nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {}

/// The state of one node while its tree runs; the state tree has the shape of the IR,
/// with the root of the used tree as the one child of a subtree use.
#[derive(Debug, Clone, Default)]
struct NodeState {
    /// Whether the node returned Running on its last tick and has been neither ticked to
    /// Success or Failure nor halted since.
    running: bool,
    /// `sequence*` / `fallback*`: the child to resume at. `retry(n)`: failed attempts.
    /// `repeat(n)`: successful runs. Unused elsewhere. Zero whenever the node is not Running.
    counter: u32,
    /// `timeout` / `delay`: when the time runs out, set at each start.
    deadline: Duration,
    /// A child of `parallel*`: the result it finished with, while the parallel runs.
    finished: Option<Status>,
    /// A leaf use: its [`LeafCall::instance`].
    instance: usize,
    /// A leaf use that binds variables: which it reads and writes.
    data: Option<Box<data::UseData>>,
    /// The children's states, in order.
    children: Vec<NodeState>,
}

impl NodeState {
    /// The state of `node`, numbering its leaf uses from `*instances` on, and the
    /// variables of its subtree uses in `vars`; `scope` numbers those it sees.
    fn new(
        program: &Program,
        node: &Node,
        instances: &mut usize,
        vars: &mut data::Variables,
        scope: &data::Scope,
    ) -> NodeState {
        let instance = *instances;
        if let Node::Leaf { .. } = node {
            *instances += 1;
        }
        let children = match node {
            Node::Subtree { tree, .. } => {
                let inner = vars.subtree(program, node, scope);
                vec![NodeState::new(
                    program,
                    &program.trees[*tree].root,
                    instances,
                    vars,
                    &inner,
                )]
            }
            _ => node
                .children()
                .iter()
                .map(|child| NodeState::new(program, child, instances, vars, scope))
                .collect(),
        };
        NodeState {
            running: false,
            counter: 0,
            deadline: Duration::ZERO,
            finished: None,
            instance,
            data: data::UseData::of(program, node, scope),
            children,
        }
    }
}

/// Runs one tree of a program, tick by tick.
#[derive(Debug, Clone)]
pub struct Interpreter<'p> {
    program: &'p Program,
    tree: usize,
    state: NodeState,
    vars: data::Variables,
}

impl<'p> Interpreter<'p> {
    /// An interpreter for tree number `tree` of `program`, with nothing Running.
    ///
    /// # Panics
    /// When `tree` is not an index into `program.trees`.
    pub fn new(program: &'p Program, tree: usize) -> Self {
        let mut vars = data::Variables::default();
        let scope = vars.root(&program.trees[tree]);
        let state = NodeState::new(
            program,
            &program.trees[tree].root,
            &mut 0,
            &mut vars,
            &scope,
        );
        Interpreter {
            program,
            tree,
            state,
            vars,
        }
    }

    /// The variables of the run (LANGUAGE.md §7): which are written, which were first
    /// written since the last look, and which reads found them unwritten.
    pub fn variables(&mut self) -> &mut data::Variables {
        &mut self.vars
    }

    /// The interpreter's state and which variables are written, as text: equal exactly
    /// when every later tick behaves the same. For tests that merge equal histories.
    #[doc(hidden)]
    pub fn state_text(&self) -> String {
        format!("{:?}{:?}", self.state, self.vars.written)
    }

    /// For a record of the tick just run: the variables first written in it, or `None`
    /// when the tree has no variables or ports (its records then say nothing of them).
    pub fn take_written(&mut self) -> Option<Vec<String>> {
        (!self.vars.names.is_empty()).then(|| self.vars.take_written())
    }

    /// The program being run.
    pub fn program(&self) -> &'p Program {
        self.program
    }

    /// The index of the tree being run.
    pub fn tree(&self) -> usize {
        self.tree
    }

    /// Whether the root returned Running on the last tick and has not been halted since.
    pub fn is_running(&self) -> bool {
        self.state.running
    }

    /// Ticks the tree once from its root.
    pub fn tick(&mut self, leaves: &mut impl Leaves) -> Status {
        self.tick_with(leaves, &mut NoObserver)
    }

    /// Ticks the tree once, reporting every node ticked and halted to `observer`.
    pub fn tick_with(&mut self, leaves: &mut impl Leaves, observer: &mut impl Observer) -> Status {
        let mut run = Run {
            program: self.program,
            leaves,
            observer,
            now: None,
            vars: &mut self.vars,
        };
        run.tick(&self.program.trees[self.tree].root, &mut self.state, 0)
    }

    /// Halts the tree: every Running leaf gets its halt hook called, once, left to right,
    /// and every counter and memory index is reset.
    pub fn halt(&mut self, leaves: &mut impl Leaves) {
        self.halt_with(leaves, &mut NoObserver);
    }

    /// Halts the tree like [`Interpreter::halt`], reporting the halted nodes to `observer`.
    pub fn halt_with(&mut self, leaves: &mut impl Leaves, observer: &mut impl Observer) {
        let mut run = Run {
            program: self.program,
            leaves,
            observer,
            now: None,
            vars: &mut self.vars,
        };
        run.halt(&self.program.trees[self.tree].root, &mut self.state, 0);
    }
}

/// One tick or halt in progress: what every step needs besides the node and its state.
struct Run<'a, L, O> {
    program: &'a Program,
    leaves: &'a mut L,
    observer: &'a mut O,
    /// The time this tick read from the clock, once a timing node needed it.
    now: Option<Duration>,
    /// Which variables are written.
    vars: &'a mut data::Variables,
}

impl<'a, L: Leaves, O: Observer> Run<'a, L, O> {
    fn tick(&mut self, node: &'a Node, state: &mut NodeState, depth: usize) -> Status {
        self.observer.enter(node, depth);
        // A start: the node was not Running after the previous tick.
        let started = !state.running;
        let status = match node {
            Node::Leaf { decl, args, .. } => {
                let call = self.call(node, *decl, args, state);
                if let Some(data) = &state.data {
                    self.vars.read(data);
                }
                let status = match call.kind() {
                    LeafKind::Condition => Status::from_bool(self.leaves.condition(call)),
                    LeafKind::Action => {
                        if started {
                            self.leaves.start(call);
                            self.observer.started(node, depth);
                        }
                        self.leaves.action(call)
                    }
                };
                if let (Some(data), Status::Success) = (&state.data, status) {
                    self.vars.wrote(data);
                }
                status
            }
            Node::Sequence {
                memory, children, ..
            } => self.sequence(children, *memory, Status::Success, state, depth),
            Node::Fallback {
                memory, children, ..
            } => self.sequence(children, *memory, Status::Failure, state, depth),
            Node::Parallel {
                memory,
                threshold,
                children,
                ..
            } => self.parallel(children, *memory, *threshold, state, depth),
            Node::Decorator {
                kind: Decorator::Timeout(limit),
                child,
                ..
            } => {
                let now = self.now();
                if started {
                    state.deadline = now.saturating_add(*limit);
                } else if now >= state.deadline {
                    self.halt(child, &mut state.children[0], depth + 1);
                    state.running = false;
                    self.observer.exit(node, depth, Status::Failure);
                    return Status::Failure;
                }
                self.tick(child, &mut state.children[0], depth + 1)
            }
            Node::Decorator {
                kind: Decorator::Delay(wait),
                child,
                ..
            } => {
                let now = self.now();
                if started {
                    state.deadline = now.saturating_add(*wait);
                }
                // Once the child runs, the delay is over for this run of it.
                if state.children[0].running || now >= state.deadline {
                    self.tick(child, &mut state.children[0], depth + 1)
                } else {
                    Status::Running
                }
            }
            Node::Decorator { kind, child, .. } => {
                let status = self.tick(child, &mut state.children[0], depth + 1);
                match (kind, status) {
                    (_, Status::Running) => Status::Running,
                    (Decorator::Invert, Status::Success) => Status::Failure,
                    (Decorator::Invert, _) => Status::Success,
                    (Decorator::ForceSuccess, _) => Status::Success,
                    (Decorator::ForceFailure, _) => Status::Failure,
                    (Decorator::Retry(n), status) => again(status, Status::Failure, *n, state),
                    (Decorator::Repeat(n), status) => again(status, Status::Success, *n, state),
                    (Decorator::Timeout(_) | Decorator::Delay(_), status) => status,
                }
            }
            Node::Subtree { tree, .. } => self.tick(
                &self.program.trees[*tree].root,
                &mut state.children[0],
                depth + 1,
            ),
        };
        state.running = status == Status::Running;
        if !state.running {
            state.counter = 0;
        }
        self.observer.exit(node, depth, status);
        status
    }

    /// A sequence (`go_on` = Success) or fallback (`go_on` = Failure): children are
    /// ticked from the left (from the remembered child for the memory forms) while they
    /// return `go_on`; the first that does not decides.
    fn sequence(
        &mut self,
        children: &'a [Node],
        memory: bool,
        go_on: Status,
        state: &mut NodeState,
        depth: usize,
    ) -> Status {
        let start = if memory { state.counter as usize } else { 0 };
        for (i, child) in children.iter().enumerate().skip(start) {
            let status = self.tick(child, &mut state.children[i], depth + 1);
            if status == go_on {
                if memory {
                    state.counter = i as u32 + 1;
                }
                continue;
            }
            // The children after the deciding one that were Running before are halted
            // now, left to right, whatever the deciding child returned.
            for (later, later_state) in children.iter().zip(&mut state.children).skip(i + 1) {
                if later_state.running {
                    self.halt(later, later_state, depth + 1);
                }
            }
            return status;
        }
        go_on
    }

    /// `parallel(M)`; with `memory`, `parallel*(M)`: a child that finished keeps its
    /// result, and is not ticked, until the parallel finishes or is halted.
    fn parallel(
        &mut self,
        children: &'a [Node],
        memory: bool,
        threshold: usize,
        state: &mut NodeState,
        depth: usize,
    ) -> Status {
        let (mut succeeded, mut failed) = (0, 0);
        for (child, child_state) in children.iter().zip(&mut state.children) {
            let status = match child_state.finished {
                Some(status) => status,
                None => self.tick(child, child_state, depth + 1),
            };
            if memory && status.is_finished() {
                child_state.finished = Some(status);
            }
            match status {
                Status::Success => succeeded += 1,
                Status::Failure => failed += 1,
                Status::Running => {}
            }
        }
        let status = if succeeded >= threshold {
            Status::Success
        } else if failed > children.len() - threshold {
            Status::Failure
        } else {
            Status::Running
        };
        if status.is_finished() {
            for (child, child_state) in children.iter().zip(&mut state.children) {
                if child_state.running {
                    self.halt(child, child_state, depth + 1);
                }
                child_state.finished = None;
            }
        }
        status
    }

    /// The time of this tick: the clock is read by the first timing node that needs it.
    fn now(&mut self) -> Duration {
        match self.now {
            Some(now) => now,
            None => *self.now.insert(self.leaves.now()),
        }
    }

    /// Halts `node`: its Running descendants, depth first and left to right, then resets
    /// every counter and memory index in it.
    fn halt(&mut self, node: &'a Node, state: &mut NodeState, depth: usize) {
        let was_running = state.running;
        match node {
            Node::Leaf { decl, args, .. } => {
                if state.running {
                    let call = self.call(node, *decl, args, state);
                    self.leaves.halt(call);
                }
            }
            Node::Subtree { tree, .. } => {
                self.halt(
                    &self.program.trees[*tree].root,
                    &mut state.children[0],
                    depth + 1,
                );
            }
            _ => {
                for (child, child_state) in node.children().iter().zip(&mut state.children) {
                    self.halt(child, child_state, depth + 1);
                    child_state.finished = None;
                }
            }
        }
        state.running = false;
        state.counter = 0;
        if was_running {
            self.observer.halted(node, depth);
        }
    }

    fn call(
        &self,
        node: &'a Node,
        decl: usize,
        args: &'a [Arg],
        state: &NodeState,
    ) -> LeafCall<'a> {
        LeafCall {
            decl: self.program.leaf(decl),
            index: decl,
            args,
            node,
            instance: state.instance,
        }
    }
}

/// `retry(n)` (`again_on` = Failure) and `repeat(n)` (`again_on` = Success) after their
/// child returned `status`, which is not Running: another attempt (Running) while fewer
/// than `n` have ended in `again_on`, counting this one.
fn again(status: Status, again_on: Status, n: u32, state: &mut NodeState) -> Status {
    if status != again_on {
        return status;
    }
    state.counter += 1;
    if state.counter < n {
        Status::Running
    } else {
        status
    }
}
