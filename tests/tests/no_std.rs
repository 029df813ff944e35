//! The runtime and the generated code build in a `#![no_std]` crate (`tests/no_std`,
//! a dependency of this crate), and the tree built there runs as the same tree built
//! here, with `std`, does.
// The tree has a dead child on purpose, like the one of `tests/no_std` (W0203, a rustc
// warning from `bt!`).
#![allow(deprecated)]

use bt_runtime::Status;

bt_runtime::bt! {
    leaves Counter {
        condition below(limit: u32)
        action step
    }
    tree Count {
        sequence {
            fallback* { invert below(3) force_success step }
            parallel(1) { retry(2) step repeat(2) step }
            Inner
        }
    }
    tree Inner { sequence* { force_failure below(100) step } }
}

struct Steps(u32);

impl Counter for Steps {
    fn below(&mut self, limit: u32) -> bool {
        self.0 < limit
    }

    fn step(&mut self) -> Status {
        self.0 += 1;
        if self.0.is_multiple_of(2) {
            Status::Success
        } else {
            Status::Running
        }
    }
}

#[test]
fn a_tree_compiled_in_a_no_std_crate_runs() {
    for ticks in 1..20 {
        let mut tree = Count::new();
        let mut leaves = Steps(0);
        let mut status = Status::Running;
        for _ in 0..ticks {
            status = tree.tick(&mut leaves);
        }
        assert_eq!(
            bt_no_std_check::run(ticks),
            (status, leaves.0),
            "after {ticks} ticks"
        );
    }
    assert!(bt_no_std_check::run(5).1 > 0, "the leaves were ticked");
}
