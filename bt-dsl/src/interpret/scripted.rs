//! Leaves driven by a [`Script`], and dry runs of a tree against them.

use std::collections::{HashMap, HashSet};

use super::script::{Entry, Times};
use super::uses::{canonical, leaf_uses};
use super::{
    Interpreter, LeafCall, Leaves, NodeStatuses, Script, ScriptError, ScriptErrorKind, Status,
};
use crate::ast::LeafKind;
use crate::ir::Program;
use crate::names::did_you_mean;

/// What happened during one tick of a scripted run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TickRecord {
    /// The tick's number, from 1.
    pub tick: usize,
    /// What the root returned.
    pub status: Status,
    /// The leaves ticked, in order: call text (`grasp(Hand::Left)`) and status.
    pub ticked: Vec<(String, Status)>,
    /// The leaves halted, in order, by call text.
    pub halted: Vec<String>,
    /// The action uses that started, in order, by call text: their start hook was
    /// called right before their tick.
    pub started: Vec<String>,
    /// Every node's status in the tick, by node id, as [`NodeStatuses`] records it;
    /// `None` when the run did not observe the nodes.
    pub nodes: Option<String>,
    /// The variables first written in the tick, in order, as
    /// [`super::Variables::take_written`] names them; `None` for a tree without
    /// variables or ports, whose records then have no `"written"`.
    pub written: Option<Vec<String>>,
}

impl TickRecord {
    /// The record as one line of JSON, `"nodes"` last and only when recorded:
    /// `{"tick":1,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":[],"started":["approach_object"],"nodes":"RRFR------"}`:
    /// `statuses` holds what each leaf of `ticked` returned, at the same index.
    pub fn to_json(&self) -> String {
        // Written by hand: `serde_json::json!` would sort the keys.
        let ticked: Vec<&str> = self.ticked.iter().map(|(text, _)| text.as_str()).collect();
        let letters: Vec<String> = self
            .ticked
            .iter()
            .map(|(_, s)| s.letter().to_string())
            .collect();
        let statuses: Vec<&str> = letters.iter().map(String::as_str).collect();
        let list =
            |items: &[&str]| serde_json::to_string(items).unwrap_or_else(|_| "[]".to_owned());
        let halted: Vec<&str> = self.halted.iter().map(String::as_str).collect();
        let started: Vec<&str> = self.started.iter().map(String::as_str).collect();
        let nodes = match &self.nodes {
            // Only `S`, `F`, `R`, `H` and `-`: nothing to escape.
            Some(nodes) => format!(r#","nodes":"{nodes}""#),
            None => String::new(),
        };
        let written = match &self.written {
            Some(written) => {
                let written: Vec<&str> = written.iter().map(String::as_str).collect();
                format!(r#","written":{}"#, list(&written))
            }
            None => String::new(),
        };
        format!(
            r#"{{"tick":{},"status":"{}","ticked":{},"statuses":{},"halted":{},"started":{}{written}{nodes}}}"#,
            self.tick,
            self.status.letter(),
            list(&ticked),
            list(&statuses),
            list(&halted),
            list(&started)
        )
    }
}

/// How many ticks a scripted run lasts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ticks {
    /// Exactly this many ticks, ticking again after the root finished.
    Exactly(usize),
    /// Until the root returns Success or Failure, but at most `max` ticks.
    UntilDone {
        /// The most ticks to run.
        max: usize,
    },
}

impl Ticks {
    /// The most ticks to run.
    pub fn limit(self) -> usize {
        match self {
            Ticks::Exactly(n) | Ticks::UntilDone { max: n } => n,
        }
    }

    /// Whether the run stops after a tick in which the root returned `status`.
    pub fn stops_after(self, status: Status) -> bool {
        matches!(self, Ticks::UntilDone { .. }) && status.is_finished()
    }
}

/// `R` in the list of `entry`, which covers a condition (`what` says how): an error at each.
fn running_condition(entry: &Entry, what: &str, errors: &mut Vec<ScriptError>) {
    for (status, at) in &entry.statuses {
        if *status == Status::Running {
            errors.push(ScriptError::new(
                ScriptErrorKind::RunningCondition,
                format!("{what}, which cannot be Running: use S or F"),
                *at,
            ));
        }
    }
}

/// Leaves that return what a [`Script`] says and record what was ticked and halted.
#[derive(Debug, Clone)]
pub struct ScriptedLeaves {
    /// The statuses of each key of the script, in its order.
    lists: Vec<Vec<Status>>,
    /// How many statuses of each list have been used.
    positions: Vec<usize>,
    /// The canonical call text of every use of the tree, to the key covering it.
    uses: HashMap<String, usize>,
    ticked: Vec<(String, Status)>,
    halted: Vec<String>,
    started: Vec<String>,
    /// The clock's times, when the tree reads the clock.
    clock: Option<Times>,
    /// How many ticks have been recorded: the clock gives the time of the next one.
    ticks_done: usize,
}

impl ScriptedLeaves {
    /// Leaves for tree number `tree` of `program`, following `script`.
    ///
    /// Every leaf use of the tree, subtrees included, must be covered by a key, and every
    /// key must cover a use; conditions cannot be given `R`. All errors are reported.
    ///
    /// # Panics
    /// When `tree` is not an index into `program.trees`.
    pub fn new(program: &Program, tree: usize, script: &Script) -> Result<Self, Vec<ScriptError>> {
        Self::check(program, tree, script, Vec::new())
    }

    /// Leaves for tree number `tree` of `program`, following the script in `json`: every
    /// error of the script, those found reading it and those found against the tree, in
    /// one list.
    ///
    /// # Panics
    /// When `tree` is not an index into `program.trees`.
    pub fn from_json(program: &Program, tree: usize, json: &str) -> Result<Self, Vec<ScriptError>> {
        match Script::parse_all(json) {
            (Some(script), errors) => Self::check(program, tree, &script, errors),
            (None, errors) => Err(errors),
        }
    }

    fn check(
        program: &Program,
        tree: usize,
        script: &Script,
        mut errors: Vec<ScriptError>,
    ) -> Result<Self, Vec<ScriptError>> {
        let uses = leaf_uses(program, tree);
        let tree_name = &program.trees[tree].name.name;
        let clock_name = program
            .leaves
            .as_ref()
            .and_then(|leaves| leaves.clock.as_ref())
            .map(|clock| clock.name.as_str());
        let reads_clock = program.reads_clock(tree);
        let mut clock = None;
        // Lookups built once, so that a script with a key per use costs one pass over
        // the keys and one over the uses.
        let mut first_use_of: HashMap<&str, usize> = HashMap::new();
        let mut uses_of: HashMap<usize, Vec<&str>> = HashMap::new();
        let mut use_keys: HashSet<String> = HashSet::new();
        for (decl, text) in &uses {
            first_use_of
                .entry(program.leaf(*decl).name.name.as_str())
                .or_insert(*decl);
            uses_of.entry(*decl).or_default().push(text);
            use_keys.insert(canonical(text));
        }
        let used_names = unique(
            uses.iter()
                .map(|(decl, _)| program.leaf(*decl).name.name.as_str()),
        );
        // Each leaf's uses, listed once however many keys name a use it does not have.
        let mut uses_listed: HashMap<usize, String> = HashMap::new();

        for entry in &script.entries {
            if entry.is_default() {
                continue;
            }
            let is_clock = clock_name == Some(entry.name.as_str()) && !entry.has_args();
            match (&entry.times, is_clock) {
                (Some(times), true) if reads_clock => {
                    clock = Some(times.clone());
                    continue;
                }
                (Some(_), true) => {
                    errors.push(ScriptError::new(
                        ScriptErrorKind::BadClock,
                        format!(
                            "tree `{tree_name}` has no `timeout` or `delay`, so it never reads the clock `{}`",
                            entry.name
                        ),
                        entry.at,
                    ));
                    continue;
                }
                (Some(_), false) => {
                    let message = match clock_name {
                        Some(clock) => format!(
                            "`{}` is given durations, but only the clock `{clock}` takes them: give a leaf S, F or R",
                            entry.key.trim()
                        ),
                        None => format!(
                            "`{}` is given durations, but the leaves declare no clock: give a leaf S, F or R",
                            entry.key.trim()
                        ),
                    };
                    errors.push(ScriptError::new(
                        ScriptErrorKind::BadClock,
                        message,
                        entry.at,
                    ));
                    continue;
                }
                (None, true) => {
                    errors.push(ScriptError::new(
                        ScriptErrorKind::BadClock,
                        format!(
                            "`{}` is the clock: give it a step such as \"100ms\" or a list of times such as [\"0s\", \"0.5s\"]",
                            entry.name
                        ),
                        entry.at,
                    ));
                    continue;
                }
                (None, false) => {}
            }
            let Some(&decl) = first_use_of.get(entry.name.as_str()) else {
                let used = &used_names;
                let declared = program
                    .leaves
                    .iter()
                    .flat_map(|leaves| &leaves.decls)
                    .any(|decl| decl.name.name == entry.name);
                let mut message = if declared {
                    format!("tree `{tree_name}` does not use leaf `{}`", entry.name)
                } else {
                    format!("there is no leaf `{}`", entry.name)
                };
                if let Some(close) = did_you_mean(&entry.name, used.iter().copied()) {
                    message.push_str(&format!("; did you mean `{close}`?"));
                }
                errors.push(ScriptError::new(
                    ScriptErrorKind::UnknownLeaf,
                    message,
                    entry.at,
                ));
                continue;
            };
            if entry.has_args() && !use_keys.contains(&entry.canonical) {
                let same = uses_listed
                    .entry(decl)
                    .or_insert_with(|| unique(uses_of[&decl].iter().copied()).join(", "));
                errors.push(ScriptError::new(
                    ScriptErrorKind::UnknownUse,
                    format!(
                        "tree `{tree_name}` has no use `{}`; its uses of `{}` are: {}",
                        entry.key.trim(),
                        entry.name,
                        same
                    ),
                    entry.at,
                ));
            }
            if program.leaf(decl).kind == LeafKind::Condition {
                let what = format!("`{}` is a condition", entry.name);
                running_condition(entry, &what, &mut errors);
            }
        }

        let default = script.entries.iter().position(Entry::is_default);
        // The first key of each kind wins, as when the keys were searched in order.
        let mut specific_keys: HashMap<&str, usize> = HashMap::new();
        let mut bare_keys: HashMap<&str, usize> = HashMap::new();
        for (index, entry) in script.entries.iter().enumerate() {
            let keys = if entry.has_args() {
                (&mut specific_keys, entry.canonical.as_str())
            } else {
                (&mut bare_keys, entry.name.as_str())
            };
            keys.0.entry(keys.1).or_insert(index);
        }
        let mut default_covers_condition = false;
        let mut covered = HashMap::new();
        // The uses no key covers, by leaf name in order of first use: one error per key
        // to add, however many uses it would cover.
        let mut uncovered: Vec<(&str, Vec<&str>)> = Vec::new();
        let mut uncovered_at: HashMap<&str, usize> = HashMap::new();
        for (decl, text) in &uses {
            let name = &program.leaf(*decl).name.name;
            let key = canonical(text);
            let specific = specific_keys.get(key.as_str()).copied();
            let bare = || bare_keys.get(name.as_str()).copied();
            match specific.or_else(bare).or(default) {
                Some(entry) => {
                    if Some(entry) == default && program.leaf(*decl).kind == LeafKind::Condition {
                        default_covers_condition = true;
                    }
                    covered.insert(key, entry);
                }
                None => match uncovered_at.get(name.as_str()) {
                    Some(&at) => uncovered[at].1.push(text),
                    None => {
                        uncovered_at.insert(name, uncovered.len());
                        uncovered.push((name, vec![text]));
                    }
                },
            }
        }
        if let Some(entry) = default.filter(|_| default_covers_condition) {
            let what = "`*` covers a condition";
            running_condition(&script.entries[entry], what, &mut errors);
        }
        for (name, texts) in uncovered {
            let json = |key: &str| serde_json::to_string(key).unwrap_or_else(|_| key.to_owned());
            let (uses_text, hint) = match texts.as_slice() {
                [text] if text == &name => {
                    (format!("`{name}`"), format!("{}: [\"S\"]", json(name)))
                }
                [text] => (
                    format!("`{text}`"),
                    format!("{}: [\"S\"] or {}: [\"S\"]", json(name), json(text)),
                ),
                _ => (
                    format!(
                        "`{name}` ({})",
                        texts
                            .iter()
                            .map(|t| format!("`{t}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    format!("{}: [\"S\"]", json(name)),
                ),
            };
            errors.push(ScriptError::new(
                ScriptErrorKind::UncoveredLeaf,
                format!(
                    "tree `{tree_name}` uses {uses_text}, which no key of the script covers: add {hint}, or a default \"*\": [\"S\"]"
                ),
                None,
            ));
        }

        let clock_keyed = script
            .entries
            .iter()
            .any(|entry| clock_name == Some(entry.name.as_str()));
        if let (true, false, Some(name)) = (reads_clock, clock_keyed, clock_name) {
            errors.push(ScriptError::new(
                ScriptErrorKind::MissingClock,
                format!(
                    "tree `{tree_name}` has timing nodes, and the script gives no times for the clock `{name}`: add `\"{name}\": \"100ms\"` or a list of times"
                ),
                None,
            ));
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(ScriptedLeaves {
            lists: script
                .entries
                .iter()
                .map(|entry| entry.statuses.iter().map(|(s, _)| *s).collect())
                .collect(),
            positions: vec![0; script.entries.len()],
            uses: covered,
            ticked: Vec::new(),
            halted: Vec::new(),
            started: Vec::new(),
            clock,
            ticks_done: 0,
        })
    }

    /// The record of the tick just run: what was ticked and halted since the last call.
    ///
    /// `tick` is the tick's number, from 1; the clock then gives the time of tick
    /// `tick + 1`. A record of a halt between ticks has number 0, which moves no clock.
    pub fn take_record(&mut self, tick: usize, status: Status) -> TickRecord {
        if tick > 0 {
            self.ticks_done = tick;
        }
        TickRecord {
            tick,
            status,
            ticked: std::mem::take(&mut self.ticked),
            halted: std::mem::take(&mut self.halted),
            started: std::mem::take(&mut self.started),
            nodes: None,
            written: None,
        }
    }

    /// The next status for `leaf`, moving its key's list on.
    fn next(&mut self, leaf: &LeafCall<'_>) -> Status {
        let text = leaf.text();
        // A use no key covers cannot come from the tree the script was checked against;
        // such a leaf fails rather than stopping the run.
        let status = match self.uses.get(&canonical(&text)) {
            Some(&entry) => {
                let list = &self.lists[entry];
                let status = list[self.positions[entry].min(list.len() - 1)];
                self.positions[entry] += 1;
                status
            }
            None => Status::Failure,
        };
        self.ticked.push((text, status));
        status
    }
}

impl Leaves for ScriptedLeaves {
    fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
        // The script was checked to give a condition no `R`.
        self.next(&leaf) == Status::Success
    }

    fn action(&mut self, leaf: LeafCall<'_>) -> Status {
        self.next(&leaf)
    }

    fn halt(&mut self, leaf: LeafCall<'_>) {
        self.halted.push(leaf.text());
    }

    fn start(&mut self, leaf: LeafCall<'_>) {
        self.started.push(leaf.text());
    }

    fn now(&mut self) -> std::time::Duration {
        self.clock
            .as_ref()
            .map_or(std::time::Duration::ZERO, |times| {
                times.at(self.ticks_done + 1)
            })
    }
}

/// Runs tree `tree` of `program` against `script` and returns what happened, tick by tick.
///
/// ```
/// use bt_dsl::interpret::{run_script, Script, Status, Ticks};
///
/// let source = "leaves Door { condition door_open  action open_door }
///               tree Enter { fallback { door_open  open_door } }";
/// let program = bt_dsl::compile(source).program.expect("no errors");
/// let script = Script::parse(r#"{"door_open": "F", "open_door": ["R", "S"]}"#).unwrap();
/// let records = run_script(&program, "Enter", &script, Ticks::UntilDone { max: 10 }).unwrap();
/// assert_eq!(records.len(), 2);
/// assert_eq!(records[1].status, Status::Success);
/// ```
///
/// Errors: a tree of that name that does not exist, or the errors of
/// [`ScriptedLeaves::new`].
pub fn run_script(
    program: &Program,
    tree: &str,
    script: &Script,
    ticks: Ticks,
) -> Result<Vec<TickRecord>, Vec<ScriptError>> {
    let Some(index) = program
        .source_trees()
        .find(|(_, t)| t.name.name == tree && !t.is_template())
        .map(|(index, _)| index)
    else {
        let mut message = match program.tree(tree) {
            Some(_) => format!("the tree `{tree}` has parameters: run a tree that uses it"),
            None => format!("there is no tree `{tree}`"),
        };
        let names = program.source_trees().map(|(_, t)| t.name.name.as_str());
        if let Some(close) = did_you_mean(tree, names).filter(|_| program.tree(tree).is_none()) {
            message.push_str(&format!("; did you mean `{close}`?"));
        }
        return Err(vec![ScriptError::new(
            ScriptErrorKind::UnknownTree,
            message,
            None,
        )]);
    };
    let mut leaves = ScriptedLeaves::new(program, index, script)?;
    let mut interpreter = Interpreter::new(program, index);
    let mut nodes = NodeStatuses::new(program, index);
    let mut records = Vec::new();
    for tick in 1..=ticks.limit() {
        let status = interpreter.tick_with(&mut leaves, &mut nodes);
        let mut record = leaves.take_record(tick, status);
        record.nodes = Some(nodes.take());
        record.written = interpreter.take_written();
        records.push(record);
        if ticks.stops_after(status) {
            break;
        }
    }
    Ok(records)
}

/// `items` without repeats, in order of first appearance.
fn unique<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut seen = HashSet::new();
    items.filter(|item| seen.insert(*item)).collect()
}
