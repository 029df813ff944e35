//! The differential test's two sides: a tree compiled by `bt!` and the same tree run by
//! the interpreter, both driven by one script, recorded in one format.
//!
//! `build.rs` writes the cases (see [`crate::random_trees`]) into `bt!` calls, with a
//! [`Case`] for each that holds the tree's source text, its scripts, and a function that
//! runs the compiled struct. [`check`] runs both sides and says where they first differ.

use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::rc::Rc;
use std::time::Duration;

use bt_dsl::interpret::{
    Interpreter, LeafCall, Leaves, Observer, Script as DslScript, ScriptedLeaves, Status,
};
use bt_dsl::ir::{Node, Program};
use bt_runtime::{Tree, TreeInfo};

/// One generated case.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// The tree to run.
    pub tree: &'static str,
    /// The whole source of the case: the leaves block, the tree and its subtrees.
    pub source: &'static str,
    /// The scripts to run the tree against.
    pub scripts: &'static [Script],
    /// Runs the struct that `bt!` generated for the tree against a script.
    pub run: fn(&Script) -> Vec<Step>,
}

/// One script, in the two forms the two sides read.
#[derive(Debug, Clone, Copy)]
pub struct Script {
    /// The script as JSON, for [`bt_dsl::interpret::Script::parse`] and `btc run`.
    pub json: &'static str,
    /// The same lists: key (leaf name, or call text of a use with arguments) and
    /// statuses as letters.
    pub lists: &'static [(&'static str, &'static str)],
    /// After which tick, if any, the tree is halted from outside.
    pub halt_after: Option<usize>,
    /// The clock's time at each tick, in milliseconds (the last one repeating), when the
    /// tree reads the clock: the same times as the JSON's clock entry.
    pub clock: Option<&'static [u64]>,
}

impl Script {
    /// What a run does, in order: every tick, and the outside halt if there is one.
    pub fn steps(&self, ticks: usize) -> Vec<StepKind> {
        let mut steps = Vec::new();
        for tick in 1..=ticks {
            steps.push(StepKind::Tick(tick));
            if self.halt_after == Some(tick) {
                steps.push(StepKind::Halt);
            }
        }
        steps
    }
}

/// One step of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// Tick number `n` (from 1).
    Tick(usize),
    /// A halt of the whole tree from outside.
    Halt,
}

/// One thing that happened during a step, on either side, in the order it happened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// A start hook was called: the use's call text, and for an action with a per-use
    /// state the state it was given (0 after a correct reset).
    Start(String, Option<u32>),
    /// A leaf was ticked: call text, what it returned, and the state after the tick.
    Tick(String, Status, Option<u32>),
    /// A halt hook was called: call text, and the state it was given.
    Halt(String, Option<u32>),
    /// The clock was read, and gave this time.
    Clock(Duration),
    /// The observer was told that a node returned: its label (`sequence*`, `retry(2)`,
    /// `near(3)`, a subtree's name) and status.
    Returned(String, Status),
    /// The observer was told that the action use with this label started.
    Started(String),
    /// The observer was told that the leaf with this label was halted.
    Halted(String),
}

impl Event {
    /// Whether the leaves saw it (rather than the observer).
    pub fn is_leaf_event(&self) -> bool {
        matches!(
            self,
            Event::Start(..) | Event::Tick(..) | Event::Halt(..) | Event::Clock(_)
        )
    }
}

impl std::fmt::Display for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let state = |state: &Option<u32>| state.map_or(String::new(), |n| format!(" [state {n}]"));
        match self {
            Event::Start(text, s) => write!(f, "start {text}{}", state(s)),
            Event::Tick(text, status, s) => write!(f, "{text} → {}{}", status.letter(), state(s)),
            Event::Halt(text, s) => write!(f, "halt {text}{}", state(s)),
            Event::Clock(time) => write!(f, "clock read: {}ms", time.as_millis()),
            Event::Returned(label, status) => {
                write!(f, "observer: {label} → {}", status.letter())
            }
            Event::Started(label) => write!(f, "observer: started {label}"),
            Event::Halted(label) => write!(f, "observer: halted {label}"),
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step {
    /// Which step.
    pub kind: StepKind,
    /// The root's status; `None` for a halt.
    pub status: Option<Status>,
    /// The leaves ticked, in order: call text and status.
    pub ticked: Vec<(String, Status)>,
    /// The leaves halted, in order, by call text.
    pub halted: Vec<String>,
    /// Everything the leaves and the observer saw, in one order: starts, ticks, halts
    /// and clock reads as the leaves saw them, among what the observer was told.
    pub events: Vec<Event>,
}

impl std::fmt::Display for Step {
    /// The step as the leaves saw it: `tick 3 → R: clock read: 5ms, start a0 [state 0], a0 → R [state 1]`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.kind, self.status) {
            (StepKind::Tick(n), Some(status)) => write!(f, "tick {n} → {}:", status.letter())?,
            (StepKind::Tick(n), None) => write!(f, "tick {n}:")?,
            (StepKind::Halt, _) => write!(f, "halt:")?,
        }
        let events: Vec<String> = self
            .events
            .iter()
            .filter(|e| e.is_leaf_event())
            .map(ToString::to_string)
            .collect();
        write!(f, " {}", events.join(", "))
    }
}

/// A use of an action with a per-use state that has been ticked this many times since
/// its start turns a scripted Running into Failure: it gives up. So what a use returns
/// depends on its state, and a state that is not reset at a start changes the run.
pub const GIVE_UP_AFTER: u32 = 3;

/// What a stateful action returns at its tick: the scripted status, unless the use has
/// run [`GIVE_UP_AFTER`] ticks since its start. `state` counts the tick.
fn with_state(scripted: Status, state: &mut u32) -> Status {
    *state += 1;
    match scripted {
        Status::Running if *state >= GIVE_UP_AFTER => Status::Failure,
        status => status,
    }
}

/// The log both the leaves and the observer of one side write to.
type Log = Rc<RefCell<Vec<Event>>>;

/// The leaves of the generated side: each answers from the script, under its call text,
/// with the list semantics of [`bt_dsl::interpret::Script`] (one position per key, the
/// last status repeating), and every tick, start, halt and clock read is recorded.
#[derive(Debug)]
pub struct Scripted {
    lists: &'static [(&'static str, &'static str)],
    positions: Vec<usize>,
    clock: Option<&'static [u64]>,
    /// Ticks done: the clock gives the time of the next one.
    ticks_done: usize,
    ticked: Vec<(String, Status)>,
    halted: Vec<String>,
    log: Log,
}

impl Scripted {
    /// Leaves following `script`, writing to `log`.
    fn new(script: &Script, log: Log) -> Self {
        Scripted {
            lists: script.lists,
            positions: vec![0; script.lists.len()],
            clock: script.clock,
            ticks_done: 0,
            ticked: Vec::new(),
            halted: Vec::new(),
            log,
        }
    }

    /// The next scripted status for `text`.
    fn next(&mut self, text: &str) -> Status {
        let Some(entry) = self.lists.iter().position(|(key, _)| *key == text) else {
            panic!("the script has no list for `{text}`");
        };
        let letters = self.lists[entry].1.as_bytes();
        let letter = letters[self.positions[entry].min(letters.len() - 1)];
        self.positions[entry] += 1;
        match letter {
            b'S' => Status::Success,
            b'F' => Status::Failure,
            b'R' => Status::Running,
            other => panic!("`{}` is not a status letter", other as char),
        }
    }

    /// Ticks the action whose call text is `text`, with its per-use state if it has one.
    ///
    /// # Panics
    /// When the script has no list for `text`: the generator gives one to every use.
    pub fn action(&mut self, text: &str, state: Option<&mut u32>) -> bt_runtime::Status {
        let mut status = self.next(text);
        let state = state.map(|state| {
            status = with_state(status, state);
            *state
        });
        self.ticked.push((text.to_owned(), status));
        self.log
            .borrow_mut()
            .push(Event::Tick(text.to_owned(), status, state));
        to_runtime(status)
    }

    /// Ticks the condition whose call text is `text`.
    ///
    /// # Panics
    /// When the script has no list for `text`, or says Running.
    pub fn condition(&mut self, text: &str) -> bool {
        match self.action(text, None) {
            bt_runtime::Status::Success => true,
            bt_runtime::Status::Failure => false,
            bt_runtime::Status::Running => panic!("condition `{text}` scripted Running"),
        }
    }

    /// Records the start of the action whose call text is `text`.
    pub fn start(&mut self, text: &str, state: Option<&mut u32>) {
        let state = state.map(|state| *state);
        self.log
            .borrow_mut()
            .push(Event::Start(text.to_owned(), state));
    }

    /// Records the halt of the action whose call text is `text`.
    pub fn halt(&mut self, text: &str, state: Option<&mut u32>) {
        let state = state.map(|state| *state);
        self.halted.push(text.to_owned());
        self.log
            .borrow_mut()
            .push(Event::Halt(text.to_owned(), state));
    }

    /// Reads the clock: the script's time of the tick being run.
    pub fn now(&mut self) -> Duration {
        let time = self.clock.map_or(Duration::ZERO, |times| {
            Duration::from_millis(times[self.ticks_done.min(times.len() - 1)])
        });
        self.log.borrow_mut().push(Event::Clock(time));
        time
    }

    fn take(&mut self, kind: StepKind, status: Option<Status>) -> Step {
        if let StepKind::Tick(n) = kind {
            self.ticks_done = n;
        }
        Step {
            kind,
            status,
            ticked: std::mem::take(&mut self.ticked),
            halted: std::mem::take(&mut self.halted),
            events: std::mem::take(&mut *self.log.borrow_mut()),
        }
    }
}

/// The generated side's observer, writing to the log the leaves write to.
#[derive(Debug)]
struct GeneratedObserver(Log);

impl bt_runtime::Observer for GeneratedObserver {
    fn on_tick(&mut self, tree: &'static TreeInfo, node: u16, status: bt_runtime::Status) {
        let name = tree.nodes[usize::from(node)].name;
        self.0
            .borrow_mut()
            .push(Event::Returned(name.to_owned(), from_runtime(status)));
    }

    fn on_halt(&mut self, tree: &'static TreeInfo, node: u16) {
        let name = tree.nodes[usize::from(node)].name;
        self.0.borrow_mut().push(Event::Halted(name.to_owned()));
    }

    fn on_start(&mut self, tree: &'static TreeInfo, node: u16) {
        let name = tree.nodes[usize::from(node)].name;
        self.0.borrow_mut().push(Event::Started(name.to_owned()));
    }
}

/// The interpreter's side of the observer.
struct InterpretedObserver<'p> {
    program: &'p Program,
    log: Log,
}

impl InterpretedObserver<'_> {
    fn push(&mut self, node: &Node, event: impl FnOnce(String) -> Event) {
        let label = bt_dsl::interpret::node_label(self.program, node);
        self.log.borrow_mut().push(event(label));
    }
}

impl Observer for InterpretedObserver<'_> {
    fn exit(&mut self, node: &Node, _depth: usize, status: Status) {
        self.push(node, |label| Event::Returned(label, status));
    }

    fn halted(&mut self, node: &Node, _depth: usize) {
        // The generated code reports the halts of leaves only.
        if let Node::Leaf { .. } = node {
            self.push(node, Event::Halted);
        }
    }

    fn started(&mut self, node: &Node, _depth: usize) {
        self.push(node, Event::Started);
    }
}

/// The interpreter's leaves: its own [`ScriptedLeaves`], which answer from the script and
/// give the clock's times, with the leaves' part of [`Event`]s recorded, and, with
/// `states`, the per-use states of the actions declared with one, owned here (by the
/// use's [`bt_dsl::interpret::LeafCall::instance`]) and reset at each start.
struct InterpretedLeaves {
    script: ScriptedLeaves,
    states: Option<HashMap<usize, u32>>,
    log: Log,
}

impl InterpretedLeaves {
    fn state(&mut self, leaf: &LeafCall<'_>) -> Option<&mut u32> {
        let states = self.states.as_mut()?;
        leaf.decl
            .state
            .is_some()
            .then(|| states.entry(leaf.instance).or_default())
    }
}

impl Leaves for InterpretedLeaves {
    fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
        let holds = self.script.condition(leaf);
        let status = Status::from_bool(holds);
        self.log
            .borrow_mut()
            .push(Event::Tick(leaf.text(), status, None));
        holds
    }

    fn action(&mut self, leaf: LeafCall<'_>) -> Status {
        let mut status = self.script.action(leaf);
        let state = self.state(&leaf).map(|state| {
            status = with_state(status, state);
            *state
        });
        self.log
            .borrow_mut()
            .push(Event::Tick(leaf.text(), status, state));
        status
    }

    fn halt(&mut self, leaf: LeafCall<'_>) {
        self.script.halt(leaf);
        let state = self.state(&leaf).map(|state| *state);
        self.log.borrow_mut().push(Event::Halt(leaf.text(), state));
    }

    fn start(&mut self, leaf: LeafCall<'_>) {
        self.script.start(leaf);
        let state = self.state(&leaf).map(|state| {
            *state = 0;
            *state
        });
        self.log.borrow_mut().push(Event::Start(leaf.text(), state));
    }

    fn now(&mut self) -> Duration {
        let time = self.script.now();
        self.log.borrow_mut().push(Event::Clock(time));
        time
    }
}

fn to_runtime(status: Status) -> bt_runtime::Status {
    match status {
        Status::Success => bt_runtime::Status::Success,
        Status::Failure => bt_runtime::Status::Failure,
        Status::Running => bt_runtime::Status::Running,
    }
}

fn from_runtime(status: bt_runtime::Status) -> Status {
    match status {
        bt_runtime::Status::Success => Status::Success,
        bt_runtime::Status::Failure => Status::Failure,
        bt_runtime::Status::Running => Status::Running,
    }
}

/// Runs the generated tree `T` against `script` for [`crate::random_trees::TICKS`] ticks.
pub fn run_generated<T: Tree<Scripted> + Default>(script: &Script) -> Vec<Step> {
    let mut tree = T::default();
    let log = Log::default();
    let mut leaves = Scripted::new(script, log.clone());
    let mut observer = GeneratedObserver(log);
    script
        .steps(crate::random_trees::TICKS)
        .into_iter()
        .map(|kind| match kind {
            StepKind::Tick(_) => {
                let status = from_runtime(tree.tick_with(&mut leaves, &mut observer));
                leaves.take(kind, Some(status))
            }
            StepKind::Halt => {
                tree.halt_with(&mut leaves, &mut observer);
                leaves.take(kind, None)
            }
        })
        .collect()
}

/// Runs tree `tree` of `source` in the interpreter against `script`, with the
/// interpreter's own scripted leaves: every leaf returns what the script says.
///
/// # Errors
/// The diagnostics or script errors, as text, when the source does not compile or the
/// script does not fit the tree.
pub fn run_interpreted(source: &str, tree: &str, script: &Script) -> Result<Vec<Step>, String> {
    interpret(source, tree, script, false)
}

/// Runs tree `tree` of `source` in the interpreter against `script` as the generated
/// side runs it: like [`run_interpreted`], but the actions with a per-use state keep one
/// per use, and give up after [`GIVE_UP_AFTER`] ticks of it.
///
/// # Errors
/// As [`run_interpreted`].
pub fn run_interpreted_with_states(
    source: &str,
    tree: &str,
    script: &Script,
) -> Result<Vec<Step>, String> {
    interpret(source, tree, script, true)
}

fn interpret(source: &str, tree: &str, script: &Script, states: bool) -> Result<Vec<Step>, String> {
    let compilation = bt_dsl::compile(source);
    let Some(program) = compilation.program else {
        return Err(format!("does not compile: {:?}", compilation.diagnostics));
    };
    let index = program
        .source_trees()
        .find(|(_, t)| t.name.name == tree)
        .map(|(index, _)| index)
        .ok_or_else(|| format!("no tree `{tree}`"))?;
    let errors = |errors: Vec<bt_dsl::interpret::ScriptError>| {
        let lines: Vec<String> = errors.iter().map(ToString::to_string).collect();
        lines.join("\n")
    };
    let parsed = DslScript::parse(script.json).map_err(errors)?;
    let log = Log::default();
    let mut leaves = InterpretedLeaves {
        script: ScriptedLeaves::new(&program, index, &parsed).map_err(errors)?,
        states: states.then(HashMap::new),
        log: log.clone(),
    };
    let mut interpreter = Interpreter::new(&program, index);
    let mut observer = InterpretedObserver {
        program: &program,
        log: log.clone(),
    };
    let steps = script
        .steps(crate::random_trees::TICKS)
        .into_iter()
        .map(|kind| {
            let (status, tick) = match kind {
                StepKind::Tick(n) => (Some(interpreter.tick_with(&mut leaves, &mut observer)), n),
                StepKind::Halt => {
                    interpreter.halt_with(&mut leaves, &mut observer);
                    (None, 0)
                }
            };
            let record = leaves
                .script
                .take_record(tick, status.unwrap_or(Status::Success));
            Step {
                kind,
                status,
                ticked: leaves_ticked(&log, record.ticked),
                halted: record.halted,
                events: std::mem::take(&mut *log.borrow_mut()),
            }
        })
        .collect();
    Ok(steps)
}

/// What the leaves returned, from the log: the script's record has the scripted
/// statuses, which a stateful action may have turned into Failure.
fn leaves_ticked(log: &Log, scripted: Vec<(String, Status)>) -> Vec<(String, Status)> {
    let returned: Vec<(String, Status)> = log
        .borrow()
        .iter()
        .filter_map(|event| match event {
            Event::Tick(text, status, _) => Some((text.clone(), *status)),
            _ => None,
        })
        .collect();
    debug_assert_eq!(returned.len(), scripted.len());
    returned
}

/// Where the two sides of one run first differ.
#[derive(Debug, Clone)]
pub struct Mismatch {
    /// How much the report shows: the events of the leaves up to the first difference,
    /// then the length of the case's source. The smaller, the easier to follow.
    pub size: (usize, usize),
    /// How to reproduce it: the tree's source, the script, and the first step that differs.
    pub report: String,
}

/// Runs script number `script` of `case` on both sides. `Ok` holds the steps (the two
/// sides agreed on every one); `Err` says how to reproduce the first difference: the
/// tree's source, the script, and the first step that differs.
pub fn check(case: &Case, script: usize) -> Result<Vec<Step>, Mismatch> {
    let s = &case.scripts[script];
    let mismatch = |shown: usize, text: &str| Mismatch {
        size: (shown, case.source.len()),
        report: report(case, s, text),
    };
    let generated = (case.run)(s);
    let interpreted = match run_interpreted_with_states(case.source, case.tree, s) {
        Ok(steps) => steps,
        Err(error) => {
            return Err(mismatch(
                0,
                &format!("the interpreter cannot run it: {error}"),
            ));
        }
    };
    let first = generated
        .iter()
        .zip(&interpreted)
        .position(|(g, i)| g != i)
        .or_else(|| {
            (generated.len() != interpreted.len()).then_some(generated.len().min(interpreted.len()))
        });
    let Some(at) = first else {
        return Ok(generated);
    };
    let shown = interpreted
        .iter()
        .take(at + 1)
        .flat_map(|step| &step.events)
        .filter(|event| event.is_leaf_event())
        .count();
    let mut text = String::from("steps the two sides agree on:\n");
    for step in &interpreted[..at] {
        let _ = writeln!(text, "  {step}");
    }
    let show = |steps: &[Step]| {
        steps
            .get(at)
            .map_or("(none)".to_owned(), ToString::to_string)
    };
    let _ = writeln!(text, "first difference:");
    let _ = writeln!(text, "  generated:   {}", show(&generated));
    let _ = write!(text, "  interpreter: {}", show(&interpreted));
    if let (Some(g), Some(i)) = (generated.get(at), interpreted.get(at)) {
        let same = g
            .events
            .iter()
            .zip(&i.events)
            .take_while(|(a, b)| a == b)
            .count();
        let event = |step: &Step| {
            step.events
                .get(same)
                .map_or("(nothing more)".to_owned(), ToString::to_string)
        };
        let _ = write!(
            text,
            "\nevent {same} of the step (leaves and observer, in order) differs:\n  \
             generated:   {}\n  interpreter: {}\n  after: {}",
            event(g),
            event(i),
            match same {
                0 => "(the step's first event)".to_owned(),
                _ => i.events[same.saturating_sub(4)..same]
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        );
    }
    Err(mismatch(shown, &text))
}

fn report(case: &Case, script: &Script, what: &str) -> String {
    let source = bt_dsl::format::format(case.source).unwrap_or_else(|_| case.source.to_owned());
    let halt = match script.halt_after {
        Some(n) => format!("the tree is halted from outside after tick {n}"),
        None => "no halt from outside".to_owned(),
    };
    let states = format!(
        "the actions with a state (`state u32`) count their ticks since their start, and \
         from their tick number {GIVE_UP_AFTER} on a scripted Running is Failure, which btc \
         run does not do"
    );
    format!(
        "tree `{tree}` disagrees\n\
         --- source (save as case.bt) ---\n{source}\n\
         --- script ({halt}; {states}; save as script.json) ---\n{json}\n\
         --- the interpreter's side, up to a halt from outside: \
         btc run case.bt --tree {tree} --script script.json --ticks {ticks} --json ---\n\
         {what}",
        tree = case.tree,
        json = script.json,
        ticks = crate::random_trees::TICKS,
    )
}
