//! `btc check`, `fmt --check`, `graph` and `export` on a Rust file: they work on its
//! `bt!` calls (and the files its `bt_file!` calls name), with the Rust file's lines and
//! columns.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

const ROBOT: &str = r#"use bt_runtime::Status;

// bt! { tree NotACall { x } }
const TEXT: &str = "bt! { tree NotACallEither { y } }";

mod arm {
    bt_runtime::bt! {
        leaves Arm {
            condition holding
            action pick
            action unused
        }

        pub tree Pick {
            fallback {
                holding
                pick
            }
        }
    }
}

fn door() {
    bt::bt! {
        leaves Door { action push }
        tree Enter { sequence { push knock } }
    }
}

bt_runtime::bt_file!("trees/lift.bt");
"#;

const LIFT: &str = "leaves Lift {\n    action up\n}\n\npub tree Ride {\n    up\n}\n";

fn btc() -> Command {
    let mut command = Command::cargo_bin("btc").expect("the btc binary is built");
    command.env("NO_COLOR", "1");
    command
}

/// A crate in a fresh temporary directory: `Cargo.toml`, `src/robot.rs` holding `robot`
/// and `trees/lift.bt`; the path of `src/robot.rs`.
fn crate_with(name: &str, robot: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("btc-rust-files-{}-{name}", std::process::id()));
    std::fs::create_dir_all(dir.join("src")).expect("temp dir");
    std::fs::create_dir_all(dir.join("trees")).expect("temp dir");
    std::fs::write(dir.join("Cargo.toml"), "[package]\n").expect("manifest");
    std::fs::write(dir.join("trees/lift.bt"), LIFT).expect("tree file");
    let path = dir.join("src/robot.rs");
    std::fs::write(&path, robot).expect("rust file");
    path
}

fn run(args: &[&str], path: &Path) -> (Option<i32>, String, String) {
    let output = btc().args(args).arg(path).output().expect("btc runs");
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn check_reports_each_call_at_the_rust_files_lines_and_columns() {
    let path = crate_with("check", ROBOT);
    let (code, stdout, stderr) = run(&["check", "--format", "json"], &path);
    assert_eq!(code, Some(1), "{stderr}");
    let reports: Vec<serde_json::Value> = stdout
        .lines()
        .map(|line| serde_json::from_str(line).expect("JSON lines"))
        .collect();
    let found: Vec<(String, String, u64, u64)> = reports
        .iter()
        .map(|report| {
            let label = &report["labels"][0];
            (
                report["code"].as_str().unwrap().to_owned(),
                report["file"].as_str().unwrap().to_owned(),
                label["line"].as_u64().unwrap(),
                label["column"].as_u64().unwrap(),
            )
        })
        .collect();
    let file = path.display().to_string();
    // Nothing from the comment or the string: only the three calls' own diagnostics.
    assert_eq!(
        found,
        [
            ("W0201".to_owned(), file.clone(), 11, 20),
            ("E0101".to_owned(), file, 26, 38),
        ],
        "{stdout}"
    );
    assert!(
        stderr.ends_with("1 error, 1 warning in 1 file\n"),
        "{stderr}"
    );

    // The human report quotes the Rust file.
    let (_, _, stderr) = run(&["check"], &path);
    assert!(stderr.contains("robot.rs:26:38]"), "{stderr}");
    assert!(
        stderr.contains("26 │         tree Enter { sequence { push knock } }"),
        "{stderr}"
    );
}

#[test]
fn check_reads_the_files_that_bt_file_names() {
    let path = crate_with("bt-file", ROBOT);
    let lift = path
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("trees/lift.bt");
    std::fs::write(&lift, "leaves Lift { action up }\npub tree Ride { down }\n").unwrap();
    let (code, _, stderr) = run(&["check"], &path);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("lift.bt:2:17]"), "{stderr}");
    assert!(
        stderr.contains("no leaf or tree is called `down`"),
        "{stderr}"
    );

    std::fs::remove_file(&lift).unwrap();
    let (code, _, stderr) = run(&["check"], &path);
    assert_eq!(code, Some(2), "a file it cannot read: {stderr}");
    assert!(stderr.contains("cannot read"), "{stderr}");
    // And which call of the Rust file names it, at its line and column.
    let source = std::fs::read_to_string(&path).unwrap();
    let at = source.find("bt_file!").unwrap();
    let line = source[..at].lines().count();
    assert!(
        stderr.contains(&format!("`{}`:{line}:", path.display()))
            && stderr.contains("this `bt_file!` call"),
        "{stderr}"
    );
    // The other calls are still checked: the unused leaf of `Arm`, the unknown `knock`.
    assert!(
        stderr.contains("W0201") && stderr.contains("knock"),
        "{stderr}"
    );
    assert!(
        stderr.ends_with("1 error, 1 warning in 1 file; 1 file could not be read\n"),
        "{stderr}"
    );
    // A tree named in a readable call is found; without a name, any call may be meant.
    let (code, stdout, stderr) = run(&["graph", "--tree", "Pick"], &path);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.starts_with("digraph \"Pick\""), "{stdout}");
    let (code, stdout, _) = run(&["graph"], &path);
    assert_eq!((code, stdout.as_str()), (Some(2), ""));
    let (code, _, stderr) = run(&["fmt", "--check"], &path);
    assert_eq!(code, Some(2), "{stderr}");
}

#[test]
fn a_valid_rust_file_checks_clean() {
    let fixed = ROBOT
        .replace("push knock", "push")
        .replace("            action unused\n", "");
    let path = crate_with("valid", &fixed);
    let (code, _, stderr) = run(&["check"], &path);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(stderr, "0 errors, 0 warnings in 1 file\n");
}

#[test]
fn graph_and_export_work_on_the_call_that_defines_the_tree() {
    let fixed = ROBOT.replace("push knock", "push");
    let path = crate_with("graph", &fixed);
    let (code, stdout, stderr) = run(&["graph", "--tree", "Pick"], &path);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.starts_with("digraph \"Pick\""), "{stdout}");
    // Only the chosen call's diagnostics are shown: its unused leaf.
    assert!(stderr.contains("W0201"), "{stderr}");

    let (code, stdout, stderr) = run(&["export", "--xml", "--tree", "Ride"], &path);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("<BehaviorTree ID=\"Ride\""), "{stdout}");
    assert_eq!(stderr, "");

    let (code, stdout, stderr) = run(&["graph"], &path);
    assert_eq!((code, stdout.as_str()), (Some(2), ""));
    assert!(stderr.contains("has 3 `bt!` or `bt_file!` calls: choose one with --tree NAME"));
    let (code, _, stderr) = run(&["export", "--xml", "--tree", "Nowhere"], &path);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("defines the tree `Nowhere`"), "{stderr}");
}

#[test]
fn fmt_check_names_each_call_whose_body_is_not_formatted() {
    let path = crate_with("fmt", ROBOT);
    let (code, stdout, stderr) = run(&["fmt", "--check"], &path);
    // `Pick` is formatted; `Enter`'s one-line leaves block is not.
    assert_eq!(code, Some(1), "{stderr}");
    assert_eq!(stdout, format!("{}:24\n", path.display()));

    let formatted = ROBOT.replace(
        "        leaves Door { action push }\n        tree Enter { sequence { push knock } }\n",
        "        leaves Door {\n            action push\n        }\n\n        tree Enter {\n            sequence {\n                push\n                knock\n            }\n        }\n",
    );
    let path = crate_with("fmt-ok", &formatted);
    let (code, stdout, stderr) = run(&["fmt", "--check"], &path);
    assert_eq!((code, stdout.as_str()), (Some(0), ""), "{stderr}");
    // The same file with CRLF endings, as a Windows checkout has it.
    let path_crlf = crate_with("fmt-crlf", &formatted.replace('\n', "\r\n"));
    let (code, stdout, stderr) = run(&["fmt", "--check"], &path_crlf);
    assert_eq!((code, stdout.as_str()), (Some(0), ""), "{stderr}");

    // Rust files are not rewritten.
    let (code, _, stderr) = run(&["fmt"], &path);
    assert_eq!(code, Some(2));
    assert!(stderr.contains("fmt rewrites `.bt` files only"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), formatted);
}
