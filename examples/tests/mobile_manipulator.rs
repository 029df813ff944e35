//! The mobile manipulator: the example runs its story to the end, and its trees, tested
//! against scripted leaves, time out, cancel, wait and start again as the reference says.

use std::time::Duration;

use bt_runtime::Status;
use bt_runtime::testing::{Record, Scripted};

/// Where the robot can be, as in the example.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    Home,
    ShelfA,
    ShelfB,
    Dock,
}

/// The per-use state of `navigate_to`, as in the example.
#[derive(Debug, Clone, Default)]
pub struct Goal;

bt_runtime::bt_file!("trees/mobile_manipulator.bt");

/// A drive that never arrives runs out of its 8 s: it is halted without a tick (its goal
/// cancelled), the robot waits 2 s, and the next attempt starts a new drive. The clock,
/// one second a tick, is read once per tick.
#[test]
fn a_drive_that_times_out_is_halted_waits_and_starts_again() {
    let mut leaves = Scripted(
        Record::new()
            .returns("at", "F")
            .returns("path_blocked", "F")
            .returns("navigate_to", "R")
            .returns("say", "S")
            .clock((0..30).map(Duration::from_secs)),
    );
    let mut tree = Recharge::new();
    let (status, log) = leaves.tick(&mut tree);
    assert_eq!(status, Status::Running);
    assert_eq!(
        log,
        [
            "at(Dock) → F",
            "path_blocked → F",
            "clock 0ns",
            "start navigate_to(Dock)",
            "navigate_to(Dock) → R"
        ]
    );
    for second in 1..8 {
        let (_, log) = leaves.tick(&mut tree);
        assert_eq!(log[2], format!("clock {second}s"));
        assert_eq!(log[3], "navigate_to(Dock) → R");
    }
    // 8 s after the start: halted, not ticked; the wait begins.
    let (status, log) = leaves.tick(&mut tree);
    assert_eq!(status, Status::Running);
    assert_eq!(
        log,
        [
            "at(Dock) → F",
            "path_blocked → F",
            "clock 8s",
            "halt navigate_to(Dock)"
        ]
    );
    let (_, log) = leaves.tick(&mut tree);
    assert_eq!(log, ["at(Dock) → F", "clock 9s"]);
    // 2 s later the wait is over; the attempt fails and the next one begins.
    let (_, log) = leaves.tick(&mut tree);
    assert_eq!(
        log,
        [
            "at(Dock) → F",
            "clock 10s",
            "start say(\"waiting 2 s before driving on\")",
            "say(\"waiting 2 s before driving on\") → S"
        ]
    );
    let (_, log) = leaves.tick(&mut tree);
    assert_eq!(
        log[2..],
        [
            "clock 11s",
            "start navigate_to(Dock)",
            "navigate_to(Dock) → R"
        ]
    );
}

/// A person in the path halts the drive at once, and the drive starts again after the
/// wait, when the path is clear.
#[test]
fn a_blocked_path_halts_the_drive() {
    let mut leaves = Scripted(
        Record::new()
            .returns("at", "F")
            .returns("path_blocked", "FS")
            .returns("navigate_to", "R")
            .returns("say", "S")
            .clock([0, 1].map(Duration::from_secs)),
    );
    let mut tree = Recharge::new();
    leaves.tick(&mut tree);
    let (_, log) = leaves.tick(&mut tree);
    assert_eq!(
        log,
        [
            "at(Dock) → F",
            "path_blocked → S",
            "halt navigate_to(Dock)",
            "clock 1s"
        ]
    );
}

/// The example's story: a drive times out, a person blocks the path, the battery runs
/// low, the robot recharges, and the object gets home.
#[test]
fn the_example_tells_its_story_to_the_end() {
    let exe = std::env::current_exe().unwrap();
    let example = exe
        .parent()
        .and_then(|deps| deps.parent())
        .unwrap()
        .join("examples")
        .join(format!(
            "mobile_manipulator{}",
            std::env::consts::EXE_SUFFIX
        ));
    assert!(
        example.is_file(),
        "{} is not built: run `cargo test -p bt-examples`",
        example.display()
    );
    let output = std::process::Command::new(&example).output().unwrap();
    assert!(output.status.success());
    let printed = String::from_utf8(output.stdout).unwrap();
    for part in [
        "halt navigate_to(ShelfB) (goal #2 cancelled)",
        "robot says: waiting 2 s before driving on",
        "a person steps into the robot's path",
        "halt navigate_to(Home) (goal #4 cancelled)",
        "robot says: battery low: going to the dock",
        "recharged: the mission starts again",
        "the object is home after",
    ] {
        assert!(printed.contains(part), "`{part}` not in:\n{printed}");
    }
    // One goal per start of a drive, each a use's own.
    let sent = printed.matches(" sent)").count();
    assert_eq!(sent, 7, "{printed}");
}
