//! [`Record`]: a script of statuses and times that logs what the tree did.

use core::fmt::Write as _;
use core::time::Duration;
use std::string::String;
use std::vec::Vec;

use super::{Leaf, LeafKind, Script, Scripted};
use crate::{Status, Tree};

/// A ready-made [`Script`]: what each leaf returns, tick after tick, and the time of each
/// tick; it logs every start, tick, halt and clock read as a line of text.
///
/// The lines are `start go(1)`, `go(1) → R`, `halt go(1)` and `clock 250ms`: the leaf's
/// name with its arguments by `Debug` (`go(Kitchen)` for `Place::Kitchen`), and `S`, `F`
/// or `R`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Record {
    /// The keys in the order given, with their statuses and how many have been used.
    lists: Vec<Entry>,
    times: Vec<Duration>,
    /// Ticks begun through [`Scripted::tick`].
    ticks: usize,
    log: Vec<String>,
    /// The leaves whose keys were checked against their uses.
    checked: Vec<&'static str>,
}

/// One key of a [`Record`] and its statuses.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Entry {
    /// The key as written.
    key: String,
    /// The leaf's name, or `*`.
    name: String,
    /// The key without whitespace outside literals and without an empty `()`.
    canonical: String,
    statuses: Vec<Status>,
    used: usize,
}

impl Entry {
    fn has_args(&self) -> bool {
        self.canonical != self.name
    }
}

/// The key of the default, for every use no other key covers.
const DEFAULT_KEY: &str = "*";

impl Record {
    /// A script with no statuses and no times yet.
    pub fn new() -> Self {
        Record::default()
    }

    /// `key` returns `statuses`, one letter (`S`, `F`, `R`) per tick of it, the last one
    /// repeating. Keys are those of `btc run` scripts: a leaf's name covers every use of
    /// it; a use with its arguments as the trees write them (`at(Place::ShelfA)`, as in
    /// counterexamples) covers that use and comes first; `*` covers every use no other
    /// key covers. Whitespace outside literals does not matter, and `name()` is `name`.
    /// A call written as `Debug` writes its arguments (`go(Kitchen)`) also covers it.
    ///
    /// # Panics
    /// When `statuses` is empty or holds another letter, when `key` is not a name with
    /// optional arguments in parentheses, or was given before.
    pub fn returns(mut self, key: &str, statuses: &str) -> Self {
        let list: Vec<Status> = statuses
            .chars()
            .map(|c| match c {
                'S' => Status::Success,
                'F' => Status::Failure,
                'R' => Status::Running,
                other => panic!("`{other}` in the statuses of `{key}` is not S, F or R"),
            })
            .collect();
        assert!(
            !list.is_empty(),
            "`{key}` has no statuses: give at least one of S, F, R"
        );
        let Some((name, canonical)) = parse_key(key) else {
            panic!("`{key}` is not a leaf name, or a leaf name with arguments in parentheses")
        };
        assert!(
            !self.lists.iter().any(|entry| entry.canonical == canonical),
            "`{key}` is given twice"
        );
        self.lists.push(Entry {
            key: key.trim().into(),
            name,
            canonical,
            statuses: list,
            used: 0,
        });
        self
    }

    /// The clock gives `times[k - 1]` in tick `k` (counted by [`Scripted::tick`]), the
    /// last one afterwards: a clock that may move irregularly, or not at all.
    pub fn clock(mut self, times: impl IntoIterator<Item = Duration>) -> Self {
        self.times = times.into_iter().collect();
        self
    }

    /// The lines logged since the last call.
    pub fn take(&mut self) -> Vec<String> {
        core::mem::take(&mut self.log)
    }

    fn call(leaf: &Leaf<'_>) -> String {
        let mut text = String::new();
        // Writing to a `String` does not fail.
        let _ = leaf.write_call(&mut text);
        text
    }
}

impl Script for Record {
    /// # Panics
    /// When no key covers the leaf, a condition is given `R`, or a key with arguments
    /// names no use of the leaf (checked at its first call).
    fn tick(&mut self, leaf: Leaf<'_>) -> Status {
        let call = Self::call(&leaf);
        self.check_keys(&leaf);
        let written = use_of(&leaf, &call);
        let by_call = canonical(&call);
        let find = |wanted: &str| {
            self.lists
                .iter()
                .position(|entry| entry.has_args() && entry.canonical == wanted)
        };
        let entry = written
            .and_then(|text| find(&canonical(text)))
            .or_else(|| find(&by_call))
            .or_else(|| {
                if written.is_none() && leaf.uses.len() > 1 {
                    self.refuse_ambiguous_keys(&leaf, &call);
                }
                self.lists
                    .iter()
                    .position(|entry| !entry.has_args() && entry.name == leaf.name)
            })
            .or_else(|| {
                self.lists
                    .iter()
                    .position(|entry| entry.name == DEFAULT_KEY)
            })
            .unwrap_or_else(|| {
                let shown = written.unwrap_or(&call);
                panic!(
                    "the script has no statuses for `{shown}`: add .returns(\"{}\", \"S\"), or a default .returns(\"*\", \"S\")",
                    leaf.name
                )
            });
        let entry = &mut self.lists[entry];
        let status = entry.statuses[entry.used.min(entry.statuses.len() - 1)];
        entry.used += 1;
        assert!(
            !(leaf.kind == LeafKind::Condition && status == Status::Running),
            "condition `{call}` scripted R: a condition is S or F"
        );
        let _ = write!(self.log_line(), "{call} → {}", status.letter());
        status
    }

    fn start(&mut self, leaf: Leaf<'_>) {
        let call = Self::call(&leaf);
        self.log.push(std::format!("start {call}"));
    }

    fn halt(&mut self, leaf: Leaf<'_>) {
        let call = Self::call(&leaf);
        self.log.push(std::format!("halt {call}"));
    }

    /// # Panics
    /// When the script gives no times.
    fn now(&mut self) -> Duration {
        assert!(
            !self.times.is_empty(),
            "the tree read the clock and the script gives no times: add .clock([...])"
        );
        let time = self.times[self.ticks.saturating_sub(1).min(self.times.len() - 1)];
        self.log.push(std::format!("clock {time:?}"));
        time
    }
}

impl Record {
    /// The first call of a leaf checks the keys with arguments for it against its uses,
    /// as `btc run` checks a script against the tree: a key that names no use is an error,
    /// not a key that silently never answers.
    fn check_keys(&mut self, leaf: &Leaf<'_>) {
        if self.checked.contains(&leaf.name) {
            return;
        }
        self.checked.push(leaf.name);
        let known = |key: &str| {
            leaf.uses
                .iter()
                .any(|text| canonical(text) == key || canonical(&debug_spelling(text)) == key)
        };
        for entry in &self.lists {
            if entry.name != leaf.name || !entry.has_args() {
                continue;
            }
            if leaf.uses.is_empty() {
                // Without the uses (scripted leaves not generated by `bt!`) only a leaf
                // that takes no arguments tells a key with arguments wrong.
                assert!(
                    !leaf.args.is_empty(),
                    "the trees have no use `{}`: `{}` takes no arguments",
                    entry.key,
                    leaf.name
                );
                continue;
            }
            if !known(&entry.canonical) {
                panic!(
                    "the trees have no use `{}`; the uses of `{}` are: {}",
                    entry.key,
                    leaf.name,
                    leaf.uses.join(", ")
                );
            }
        }
    }

    /// A call that cannot be told apart among several uses (their arguments print alike,
    /// or not as written), while a key names one of them: answering from another key
    /// would lose that key without a word.
    fn refuse_ambiguous_keys(&self, leaf: &Leaf<'_>, call: &str) {
        let keyed = self.lists.iter().find(|entry| {
            entry.name == leaf.name
                && entry.has_args()
                && leaf
                    .uses
                    .iter()
                    .any(|text| canonical(text) == entry.canonical)
        });
        if let Some(entry) = keyed {
            panic!(
                "the call `{call}` may be any of the uses {} of `{}`, so the key `{}` cannot be matched: key the call as `{call}`, or the leaf by its name",
                leaf.uses.join(", "),
                leaf.name,
                entry.key
            );
        }
    }

    fn log_line(&mut self) -> &mut String {
        self.log.push(String::new());
        self.log.last_mut().expect("a line was just pushed")
    }
}

impl Scripted<Record> {
    /// Ticks `tree` once: what its root returned, and the lines logged in the tick.
    pub fn tick<T: Tree<Self> + ?Sized>(&mut self, tree: &mut T) -> (Status, Vec<String>) {
        self.0.ticks += 1;
        let status = tree.tick(self);
        (status, self.0.take())
    }

    /// Halts `tree` from outside: the lines logged (the halt hooks called).
    pub fn halt<T: Tree<Self> + ?Sized>(&mut self, tree: &mut T) -> Vec<String> {
        tree.halt(self);
        self.0.take()
    }
}

/// The use, among the leaf's uses, that this call is, when it can be told: the only use,
/// or the only one whose arguments print as the call's do (`Place::ShelfA` prints as
/// `ShelfA`).
fn use_of<'a>(leaf: &Leaf<'a>, call: &str) -> Option<&'a str> {
    match leaf.uses {
        [] => None,
        [only] => Some(only),
        uses => {
            let call = canonical(call);
            let mut matching = uses
                .iter()
                .filter(|text| canonical(&debug_spelling(text)) == call);
            match (matching.next(), matching.next()) {
                (Some(text), None) => Some(text),
                _ => None,
            }
        }
    }
}

/// `at(Place::ShelfA)` as a derived `Debug` prints the call: each argument that is a
/// path without its leading segments (`ShelfA`, `At(3)` for `Place::At(3)`).
fn debug_spelling(text: &str) -> String {
    let Some((name, rest)) = text.split_once('(') else {
        return text.into();
    };
    let Some(args) = rest.trim_end().strip_suffix(')') else {
        return text.into();
    };
    let args: Vec<String> = split_args(args)
        .into_iter()
        .map(|arg| {
            let arg = arg.trim();
            if arg.starts_with(['"', '\'']) {
                return arg.into();
            }
            let head = arg.split('(').next().unwrap_or(arg);
            match head.rfind("::") {
                Some(at) => arg[at + 2..].into(),
                None => arg.into(),
            }
        })
        .collect();
    std::format!("{name}({})", args.join(", "))
}

/// The arguments of a call's text, split at the commas outside brackets and literals.
fn split_args(args: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut quote, mut escaped, mut start) = (0usize, None, false, 0);
    for (i, c) in args.char_indices() {
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None => match c {
                '"' | '\'' => quote = Some(c),
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => depth = depth.saturating_sub(1),
                ',' if depth == 0 => {
                    out.push(&args[start..i]);
                    start = i + 1;
                }
                _ => {}
            },
        }
    }
    out.push(&args[start..]);
    out
}

/// `name` or `name(args)`: the name and the canonical key; `*` is its own name and key.
fn parse_key(key: &str) -> Option<(String, String)> {
    if key.trim() == DEFAULT_KEY {
        return Some((DEFAULT_KEY.into(), DEFAULT_KEY.into()));
    }
    let (name, args) = match key.split_once('(') {
        Some((name, rest)) => (
            name.trim(),
            Some(canonical(rest.trim_end().strip_suffix(')')?)),
        ),
        None => (key.trim(), None),
    };
    let identifier = name
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_alphanumeric() || c == '_');
    if !identifier {
        return None;
    }
    Some(match args.filter(|args| !args.is_empty()) {
        Some(args) => (name.into(), std::format!("{name}({args})")),
        None => (name.into(), name.into()),
    })
}

/// `text` without whitespace outside string and character literals, as `btc run`
/// compares keys.
fn canonical(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut quote = None;
    let mut escaped = false;
    for c in text.chars() {
        match quote {
            Some(q) => {
                out.push(c);
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None if c.is_whitespace() => {}
            None => {
                if c == '"' || c == '\'' {
                    quote = Some(c);
                }
                out.push(c);
            }
        }
    }
    out
}
