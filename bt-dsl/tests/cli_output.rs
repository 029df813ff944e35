//! Output that cannot be written: every `btc` command whose standard output is a full
//! disk (`/dev/full`) or a pipe nobody reads says so in one line and exits 2, without
//! panicking, and a page that cannot be written is the same.

#![cfg(target_os = "linux")]

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

const DOOR: &str = "tests/fixtures/run/door.bt";
const DOOR_SCRIPT: &str = "tests/fixtures/run/door.json";
const XML: &str = "tests/fixtures/xml/with_model.xml";
/// A source with a warning (an action never used), so that `check --format json` has
/// something to write.
const WARNS: &str = "leaves L { action a action unused }\ntree T { a }\n";
/// A source `fmt` changes.
const UNFORMATTED: &str = "tree T{a}";

/// A trace of the door tree, for `btc view`.
fn door_trace() -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_output_door.jsonl");
    let output = Command::new(env!("CARGO_BIN_EXE_btc"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "run",
            DOOR,
            "--script",
            DOOR_SCRIPT,
            "--json",
            "--ticks",
            "2",
        ])
        .output()
        .expect("btc runs");
    assert_eq!(output.status.code(), Some(0));
    std::fs::write(&path, &output.stdout).expect("the trace is written");
    path
}

/// Every command that writes on standard output, in each of its formats, with what it
/// reads on standard input.
fn writers(page: &str) -> Vec<(Vec<String>, &'static str)> {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["check", "--format", "json", "-"], WARNS),
        (vec!["emit", DOOR], ""),
        (vec!["emit", DOOR, "--tree", "Enter"], ""),
        (vec!["graph", DOOR], ""),
        (vec!["graph", DOOR, "--format", "mermaid"], ""),
        (vec!["graph", DOOR, "--format", "svg"], ""),
        (vec!["export", "--xml", DOOR], ""),
        (vec!["import", XML], ""),
        (vec!["run", DOOR, "--script", DOOR_SCRIPT], ""),
        (vec!["run", DOOR, "--script", DOOR_SCRIPT, "--json"], ""),
        (
            vec!["run", DOOR, "--script", DOOR_SCRIPT, "--html", page],
            "",
        ),
        (vec!["fmt", "-"], UNFORMATTED),
        (vec!["fmt", "--check", "-"], UNFORMATTED),
        (vec!["fsm", DOOR], ""),
        (vec!["fsm", DOOR, "--format", "mermaid"], ""),
        (vec!["fsm", DOOR, "--format", "json"], ""),
        (vec!["fsm", DOOR, "--stats"], ""),
        (vec!["verify", DOOR], ""),
        (vec!["verify", DOOR, "--format", "json"], ""),
    ];
    cases
        .into_iter()
        .map(|(args, stdin)| (args.into_iter().map(str::to_owned).collect(), stdin))
        .collect()
}

/// Runs `btc ARGS` from the crate's directory with `stdin` and `stdout`.
fn btc(args: &[String], stdin: &str, stdout: impl Into<Stdio>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_btc"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("NO_COLOR", "1")
        .stdin(Stdio::piped())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("btc runs");
    // A command that reads no input may be gone before this is written.
    let _ = child
        .stdin
        .take()
        .expect("stdin")
        .write_all(stdin.as_bytes());
    child.wait_with_output().expect("btc ends")
}

/// The lines of `output`'s stderr that are not diagnostics of the input (export's
/// warnings, import's notes), which some commands print whatever happens to stdout.
fn trouble(output: &Output) -> Vec<String> {
    String::from_utf8_lossy(&output.stderr)
        .lines()
        .filter(|line| line.starts_with("btc:") || line.contains("panicked"))
        .map(str::to_owned)
        .collect()
}

fn page() -> String {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_output_page.html")
        .display()
        .to_string()
}

#[test]
fn every_command_writing_to_a_full_disk_exits_2_with_one_line() {
    for (args, stdin) in writers(&page()) {
        let full = std::fs::File::options()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full opens");
        let output = btc(&args, stdin, full);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            trouble(&output),
            ["btc: cannot write `<stdout>`: No space left on device"],
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn every_command_writing_into_a_closed_pipe_exits_2_with_one_line() {
    for (args, stdin) in writers(&page()) {
        // The reading end is closed before the command starts, so its first write fails.
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let output = btc(&args, stdin, writer);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            trouble(&output),
            ["btc: cannot write `<stdout>`: Broken pipe"],
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_page_that_cannot_be_written_exits_2_with_one_line() {
    let trace = door_trace();
    let trace = trace.display().to_string();
    for args in [
        vec!["view", DOOR, "--trace", &trace, "-o", "/dev/full"],
        vec!["run", DOOR, "--script", DOOR_SCRIPT, "--html", "/dev/full"],
    ] {
        let args: Vec<String> = args.into_iter().map(str::to_owned).collect();
        let output = btc(&args, "", Stdio::null());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            trouble(&output),
            ["btc: cannot write `/dev/full`: No space left on device"],
            "{args:?}: {stderr}"
        );
    }
}
