//! A generated tree tested against scripted leaves with nothing but `bt-runtime`: the
//! example of `bt-dsl/docs/testing.md`, section "Testing generated trees", as a test.

use std::time::Duration;

use bt_runtime::Status;
use bt_runtime::testing::{Record, Scripted};

bt_runtime::bt! {
    leaves Robot {
        condition docked
        action drive_to(dock: u8) state u32
        action beep
        clock now
    }
    tree Dock {
        fallback {
            docked
            sequence {
                timeout(2s) drive_to(7)
                beep
            }
        }
    }
}

#[test]
fn the_robot_gives_up_driving_after_two_seconds_and_starts_again() {
    let mut leaves = Scripted(
        Record::new()
            .returns("docked", "F")
            .returns("drive_to", "RRRS")
            .returns("beep", "S")
            .clock([0, 500, 500, 2500].map(Duration::from_millis)),
    );
    let mut tree = Dock::new();

    let (status, log) = leaves.tick(&mut tree);
    assert_eq!(status, Status::Running);
    assert_eq!(
        log,
        [
            "docked → F",
            "clock 0ns",
            "start drive_to(7)",
            "drive_to(7) → R"
        ]
    );
    // The clock stands still between ticks 2 and 3: a resume, no start.
    for _ in 2..=3 {
        let (status, log) = leaves.tick(&mut tree);
        assert_eq!(status, Status::Running);
        assert_eq!(log, ["docked → F", "clock 500ms", "drive_to(7) → R"]);
    }
    // 2.5 s: past the deadline, so the drive is halted without a tick, and fails.
    let (status, log) = leaves.tick(&mut tree);
    assert_eq!(status, Status::Failure);
    assert_eq!(log, ["docked → F", "clock 2.5s", "halt drive_to(7)"]);
    // The next tick starts the drive again, which now succeeds.
    let (status, log) = leaves.tick(&mut tree);
    assert_eq!(status, Status::Success);
    assert_eq!(
        log,
        [
            "docked → F",
            "clock 2.5s",
            "start drive_to(7)",
            "drive_to(7) → S",
            "start beep",
            "beep → S"
        ]
    );
}

#[test]
fn a_halt_from_outside_calls_the_halt_hooks() {
    let mut leaves = Scripted(
        Record::new()
            .returns("docked", "F")
            .returns("drive_to(7)", "R")
            .clock([Duration::ZERO]),
    );
    let mut tree = Dock::new();
    assert_eq!(leaves.tick(&mut tree).0, Status::Running);
    assert_eq!(leaves.halt(&mut tree), ["halt drive_to(7)"]);
    assert_eq!(leaves.tick(&mut tree).1[2], "start drive_to(7)");
}

mod own_script {
    use bt_runtime::Status;
    use bt_runtime::testing::{Leaf, Script, Scripted};

    use super::Dock;

    /// A script of one's own sees each call's arguments and per-use state.
    #[derive(Default)]
    struct States(Vec<String>);

    impl Script for States {
        fn tick(&mut self, leaf: Leaf<'_>) -> Status {
            self.0
                .push(format!("{} {:?} {:?}", leaf.name, leaf.args, leaf.state));
            match leaf.name {
                "docked" => Status::Failure,
                _ => Status::Running,
            }
        }
    }

    #[test]
    fn a_script_of_ones_own_sees_arguments_and_states() {
        let mut leaves = Scripted(States::default());
        let mut tree = Dock::new();
        tree.tick(&mut leaves);
        assert_eq!(leaves.0.0, ["docked [] None", "drive_to [7] Some(0)"]);
    }
}

/// The reference shows this file's example as it is.
#[test]
fn the_docs_show_this_example() {
    let this = include_str!("scripted_leaves.rs");
    let example = &this[this.find("use std::time::Duration;").unwrap()
        ..this.find("#[test]\nfn a_halt_from_outside").unwrap()];
    let docs = include_str!("../../bt-dsl/docs/testing.md");
    assert!(
        docs.contains(&format!("```rust\n{}\n```", example.trim_end())),
        "paste the example of examples/tests/scripted_leaves.rs into bt-dsl/docs/testing.md"
    );
}
