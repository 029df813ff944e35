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
    /// Key (`go` or `go(1)`), statuses, how many have been used.
    lists: Vec<(String, Vec<Status>, usize)>,
    times: Vec<Duration>,
    /// Ticks begun through [`Scripted::tick`].
    ticks: usize,
    log: Vec<String>,
}

impl Record {
    /// A script with no statuses and no times yet.
    pub fn new() -> Self {
        Record::default()
    }

    /// `key` returns `statuses`, one letter (`S`, `F`, `R`) per tick of it, the last one
    /// repeating. `key` is a leaf's name, for every use of it, or a call with its
    /// arguments as `Debug` writes them (`go(1)`), which comes first.
    ///
    /// # Panics
    /// When `statuses` is empty or holds another letter.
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
        assert!(!list.is_empty(), "no statuses for `{key}`");
        self.lists.push((key.into(), list, 0));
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
    /// When no key covers the leaf, or a condition is given `R`.
    fn tick(&mut self, leaf: Leaf<'_>) -> Status {
        let call = Self::call(&leaf);
        let entry = self
            .lists
            .iter()
            .position(|(key, ..)| *key == call)
            .or_else(|| self.lists.iter().position(|(key, ..)| key == leaf.name))
            .unwrap_or_else(|| {
                panic!(
                    "the script has no statuses for `{call}`: add .returns(\"{}\", \"S\")",
                    leaf.name
                )
            });
        let (_, list, used) = &mut self.lists[entry];
        let status = list[(*used).min(list.len() - 1)];
        *used += 1;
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
