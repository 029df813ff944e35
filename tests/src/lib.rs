//! Helpers shared by the integration tests.

pub mod alloc;
pub mod diff;
pub mod fsm_table;
pub mod random_trees;
pub mod scale;

use std::collections::{HashMap, VecDeque};

use bt_runtime::Status;

/// Leaves driven by a script: each leaf answers from its own queue of statuses, one per
/// call, and every call and halt is written to a log.
#[derive(Debug, Default)]
pub struct Recorder {
    answers: HashMap<String, VecDeque<Status>>,
    log: Vec<String>,
}

impl Recorder {
    /// Queues the answers of leaf `name`, as letters: `"FFS"` is Failure, Failure, Success.
    pub fn script(&mut self, name: &str, letters: &str) -> &mut Self {
        let queue = self.answers.entry(name.to_owned()).or_default();
        queue.extend(letters.chars().map(|c| match c {
            'S' => Status::Success,
            'F' => Status::Failure,
            'R' => Status::Running,
            other => panic!("not a status letter: {other}"),
        }));
        self
    }

    /// The next answer of leaf `name`, logged as `name S`.
    pub fn tick(&mut self, name: &str) -> Status {
        let status = self
            .answers
            .get_mut(name)
            .and_then(VecDeque::pop_front)
            .unwrap_or_else(|| {
                panic!("{name} was ticked with no answer left; log: {:?}", self.log)
            });
        self.log.push(format!("{name} {}", status.letter()));
        status
    }

    /// The next answer of condition `name`.
    pub fn holds(&mut self, name: &str) -> bool {
        match self.tick(name) {
            Status::Success => true,
            Status::Failure => false,
            Status::Running => panic!("condition {name} scripted as Running"),
        }
    }

    /// Logs the halt of `name`.
    pub fn halt(&mut self, name: &str) {
        self.log.push(format!("halt {name}"));
    }

    /// The log since the last call.
    pub fn take(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    /// Whether every scripted answer was used.
    pub fn is_done(&self) -> bool {
        self.answers.values().all(VecDeque::is_empty)
    }
}

/// Writes `impl Trait for Recorder` with every condition and action answering from the
/// script, and every action's halt logged.
#[macro_export]
macro_rules! record {
    ($trait:path { conditions: [$($c:ident),*], actions: [$($a:ident / $h:ident),*] }) => {
        impl $trait for $crate::Recorder {
            $(fn $c(&mut self) -> bool { self.holds(stringify!($c)) })*
            $(
                fn $a(&mut self) -> ::bt_runtime::Status { self.tick(stringify!($a)) }
                fn $h(&mut self) { self.halt(stringify!($a)) }
            )*
        }
    };
}
