//! Whether a program that a test drives from outside Rust (a browser, an editor, the
//! TextMate engine on Node.js, BehaviorTree.CPP through Python) is on this machine, and
//! what the test does when it is not: it prints one line saying what it did not run and
//! how to get the engine, and passes, so that `cargo test --workspace` passes with only
//! a Rust toolchain; or, when `BT_REQUIRE_ENGINES` is set (`.ci/run` sets it), it fails
//! with that line, so that CI never skips a test without a word.
//!
//! Each test crate includes this file with `#[path]`, rather than depending on a crate
//! of helpers.

// Each test uses the part it needs.
#![allow(dead_code)]

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The variable that turns a missing engine into a failing test.
pub const REQUIRE: &str = "BT_REQUIRE_ENGINES";

/// The first of `names` that is a program in a directory of `PATH`.
pub fn on_path(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names.iter().find_map(|name| {
        std::env::split_paths(&path)
            .map(|dir| dir.join(name))
            .find(|candidate| is_program(candidate))
    })
}

#[cfg(unix)]
fn is_program(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_program(path: &Path) -> bool {
    path.is_file()
}

/// Whether a missing engine fails the test: `BT_REQUIRE_ENGINES` is set to anything
/// but nothing or `0`.
pub fn required() -> bool {
    std::env::var_os(REQUIRE).is_some_and(|value| !value.is_empty() && value != "0")
}

/// The name of the running test: the test harness names each test's thread after it.
fn test_name() -> String {
    match std::thread::current().name() {
        Some(name) if name != "main" => name.to_owned(),
        _ => "a test".to_owned(),
    }
}

/// The running test cannot run for want of an engine: `why` says what is missing, `how`
/// how to get it. Prints one line, `skipped <test>: <why> (<how>)`, and returns, for the
/// test to return and pass; panics instead when [`required`]. The line is written to
/// the process's stderr itself: what a test prints with `eprintln!` is captured, and
/// shown only when the test fails.
pub fn missing(why: &str, how: &str) {
    let test = test_name();
    if required() {
        panic!("{test} needs an engine: {why} ({how}); {REQUIRE} is set, so it fails");
    }
    // One write, so that the harness's own lines do not land inside it.
    let line = format!("skipped {test}: {why} ({how})\n");
    let _ = std::io::stderr().write_all(line.as_bytes());
}
