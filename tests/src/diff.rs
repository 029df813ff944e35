//! The differential test's two sides: a tree compiled by `bt!` and the same tree run by
//! the interpreter, both driven by one script, recorded in one format.
//!
//! `build.rs` writes the cases (see [`crate::random_trees`]) into `bt!` calls, with a
//! [`Case`] for each that holds the tree's source text, its scripts, and a function that
//! runs the compiled struct. [`check`] runs both sides and says where they first differ.

use std::fmt::Write as _;

use bt_dsl::interpret::{Interpreter, Observer, Script as DslScript, ScriptedLeaves, Status};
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
    /// What the observers saw, in order: every node that returned (children before
    /// their parents), with its label (`sequence*`, `retry(2)`, `near(3)`, a subtree's
    /// name) and status, and every leaf halted, with `None`. This puts the halts among
    /// the ticks. Not shown by `Display`.
    pub nodes: Vec<(String, Option<Status>)>,
}

impl std::fmt::Display for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.kind, self.status) {
            (StepKind::Tick(n), Some(status)) => write!(f, "tick {n} → {}:", status.letter())?,
            (StepKind::Tick(n), None) => write!(f, "tick {n}:")?,
            (StepKind::Halt, _) => write!(f, "halt:")?,
        }
        for (text, status) in &self.ticked {
            write!(f, " {text} → {}", status.letter())?;
        }
        for text in &self.halted {
            write!(f, " (halt {text})")?;
        }
        Ok(())
    }
}

/// The leaves of the generated side: each answers from the script, under its call text,
/// with the list semantics of [`bt_dsl::interpret::Script`] (one position per key, the
/// last status repeating), and every tick and halt is recorded.
#[derive(Debug)]
pub struct Scripted {
    lists: &'static [(&'static str, &'static str)],
    positions: Vec<usize>,
    ticked: Vec<(String, Status)>,
    halted: Vec<String>,
}

impl Scripted {
    /// Leaves following `script`.
    pub fn new(script: &Script) -> Self {
        Scripted {
            lists: script.lists,
            positions: vec![0; script.lists.len()],
            ticked: Vec::new(),
            halted: Vec::new(),
        }
    }

    /// Ticks the action whose call text is `text`.
    ///
    /// # Panics
    /// When the script has no list for `text`: the generator gives one to every use.
    pub fn action(&mut self, text: &str) -> bt_runtime::Status {
        let Some(entry) = self.lists.iter().position(|(key, _)| *key == text) else {
            panic!("the script has no list for `{text}`");
        };
        let letters = self.lists[entry].1.as_bytes();
        let letter = letters[self.positions[entry].min(letters.len() - 1)];
        self.positions[entry] += 1;
        let status = match letter {
            b'S' => Status::Success,
            b'F' => Status::Failure,
            b'R' => Status::Running,
            other => panic!("`{}` is not a status letter", other as char),
        };
        self.ticked.push((text.to_owned(), status));
        to_runtime(status)
    }

    /// Ticks the condition whose call text is `text`.
    ///
    /// # Panics
    /// When the script has no list for `text`, or says Running.
    pub fn condition(&mut self, text: &str) -> bool {
        match self.action(text) {
            bt_runtime::Status::Success => true,
            bt_runtime::Status::Failure => false,
            bt_runtime::Status::Running => panic!("condition `{text}` scripted Running"),
        }
    }

    /// Records the halt of the action whose call text is `text`.
    pub fn halt(&mut self, text: &str) {
        self.halted.push(text.to_owned());
    }

    fn take(&mut self, kind: StepKind, status: Option<Status>, nodes: &mut NodeLog) -> Step {
        Step {
            kind,
            status,
            ticked: std::mem::take(&mut self.ticked),
            halted: std::mem::take(&mut self.halted),
            nodes: std::mem::take(&mut nodes.0),
        }
    }
}

/// What either side's observer saw: see [`Step::nodes`].
#[derive(Debug, Default)]
pub struct NodeLog(Vec<(String, Option<Status>)>);

impl bt_runtime::Observer for NodeLog {
    fn on_tick(&mut self, tree: &'static TreeInfo, node: u16, status: bt_runtime::Status) {
        let name = tree.nodes[usize::from(node)].name;
        self.0.push((name.to_owned(), Some(from_runtime(status))));
    }

    fn on_halt(&mut self, tree: &'static TreeInfo, node: u16) {
        let name = tree.nodes[usize::from(node)].name;
        self.0.push((name.to_owned(), None));
    }
}

/// The interpreter's side of [`NodeLog`].
struct InterpretedNodes<'p> {
    program: &'p Program,
    log: NodeLog,
}

impl Observer for InterpretedNodes<'_> {
    fn exit(&mut self, node: &Node, _depth: usize, status: Status) {
        let label = bt_dsl::interpret::node_label(self.program, node);
        self.log.0.push((label, Some(status)));
    }

    fn halted(&mut self, node: &Node, _depth: usize) {
        // The generated code reports the halts of leaves only.
        if let Node::Leaf { .. } = node {
            let label = bt_dsl::interpret::node_label(self.program, node);
            self.log.0.push((label, None));
        }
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
    let mut leaves = Scripted::new(script);
    let mut nodes = NodeLog::default();
    script
        .steps(crate::random_trees::TICKS)
        .into_iter()
        .map(|kind| match kind {
            StepKind::Tick(_) => {
                let status = from_runtime(tree.tick_with(&mut leaves, &mut nodes));
                leaves.take(kind, Some(status), &mut nodes)
            }
            StepKind::Halt => {
                tree.halt_with(&mut leaves, &mut nodes);
                leaves.take(kind, None, &mut nodes)
            }
        })
        .collect()
}

/// Runs tree `tree` of `source` in the interpreter against `script`, with the
/// interpreter's own scripted leaves.
///
/// # Errors
/// The diagnostics or script errors, as text, when the source does not compile or the
/// script does not fit the tree.
pub fn run_interpreted(source: &str, tree: &str, script: &Script) -> Result<Vec<Step>, String> {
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
    let mut leaves = ScriptedLeaves::new(&program, index, &parsed).map_err(errors)?;
    let mut interpreter = Interpreter::new(&program, index);
    let mut nodes = InterpretedNodes {
        program: &program,
        log: NodeLog::default(),
    };
    let steps = script
        .steps(crate::random_trees::TICKS)
        .into_iter()
        .map(|kind| match kind {
            StepKind::Tick(n) => {
                let status = interpreter.tick_with(&mut leaves, &mut nodes);
                let record = leaves.take_record(n, status);
                Step {
                    kind,
                    status: Some(status),
                    ticked: record.ticked,
                    halted: record.halted,
                    nodes: std::mem::take(&mut nodes.log.0),
                }
            }
            StepKind::Halt => {
                interpreter.halt_with(&mut leaves, &mut nodes);
                let record = leaves.take_record(0, Status::Success);
                Step {
                    kind,
                    status: None,
                    ticked: record.ticked,
                    halted: record.halted,
                    nodes: std::mem::take(&mut nodes.log.0),
                }
            }
        })
        .collect();
    Ok(steps)
}

/// Runs script number `script` of `case` on both sides. `Ok` holds the steps (the two
/// sides agreed on every one); `Err` says how to reproduce the first difference: the
/// tree's source, the script, and the first step that differs.
pub fn check(case: &Case, script: usize) -> Result<Vec<Step>, String> {
    let s = &case.scripts[script];
    let generated = (case.run)(s);
    let interpreted = match run_interpreted(case.source, case.tree, s) {
        Ok(steps) => steps,
        Err(error) => {
            return Err(report(
                case,
                s,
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
    if let (Some(g), Some(i)) = (generated.get(at), interpreted.get(at))
        && g.nodes != i.nodes
    {
        let nodes = |step: &Step| {
            let nodes: Vec<String> = step
                .nodes
                .iter()
                .map(|(label, status)| match status {
                    Some(status) => format!("{label} → {}", status.letter()),
                    None => format!("halt {label}"),
                })
                .collect();
            nodes.join(", ")
        };
        let _ = write!(
            text,
            "\nwhat the observers saw:\n  generated:   {}\n  interpreter: {}",
            nodes(g),
            nodes(i)
        );
    }
    Err(report(case, s, &text))
}

fn report(case: &Case, script: &Script, what: &str) -> String {
    let source = bt_dsl::format::format(case.source).unwrap_or_else(|_| case.source.to_owned());
    let halt = match script.halt_after {
        Some(n) => format!("the tree is halted from outside after tick {n}"),
        None => "no halt from outside".to_owned(),
    };
    format!(
        "tree `{tree}` disagrees\n\
         --- source (save as case.bt) ---\n{source}\n\
         --- script ({halt}; save as script.json) ---\n{json}\n\
         --- the interpreter's side, up to a halt from outside: \
         btc run case.bt --tree {tree} --script script.json --ticks {ticks} --json ---\n\
         {what}",
        tree = case.tree,
        json = script.json,
        ticks = crate::random_trees::TICKS,
    )
}
