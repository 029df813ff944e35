//! A `#![no_std]` crate that compiles and ticks a tree.
//!
//! `std` is not in scope here, so this crate builds only if `bt-runtime` and the code
//! `bt!` generates use nothing but `core`. The `bt-tests` crate depends on it and runs
//! [`run`].
#![no_std]
#![warn(missing_docs)]
// `Inner`'s `step` is never ticked (W0203, a rustc warning from `bt!`): the tree is built
// for the node kinds it holds, not to be useful.
#![allow(deprecated)]

use bt_runtime::Status;

bt_runtime::bt! {
    /* Every node kind, so that every code path of the generator is built here. */
    pub leaves Counter {
        condition below(limit: u32)
        action step
    }
    pub tree Count {
        sequence {
            fallback* { invert below(3) force_success step }
            parallel(1) { retry(2) step repeat(2) step }
            Inner
        }
    }
    pub tree Inner { sequence* { force_failure below(100) step } }
}

/// Leaves that count their steps.
#[derive(Debug, Default)]
pub struct Steps {
    /// How many times `step` was ticked.
    pub count: u32,
}

impl Counter for Steps {
    fn below(&mut self, limit: u32) -> bool {
        self.count < limit
    }

    fn step(&mut self) -> Status {
        self.count += 1;
        if self.count.is_multiple_of(2) {
            Status::Success
        } else {
            Status::Running
        }
    }
}

/// Ticks `Count` `ticks` times and returns the last status and the number of steps.
pub fn run(ticks: u32) -> (Status, u32) {
    let mut tree = Count::new();
    let mut leaves = Steps::default();
    let mut status = Status::Running;
    for _ in 0..ticks {
        status = tree.tick(&mut leaves);
    }
    (status, leaves.count)
}
