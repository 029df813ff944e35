//! `--tree 'GoTo(Place::ShelfA, 0.5)'`: `btc run`, `fsm`, `verify` and `view` work on an
//! instance of a tree with parameters, so a part file needs no tree around it; the use
//! is checked as a use in a tree is.

use assert_cmd::cargo::cargo_bin_cmd;

const PART: &str = "tests/fixtures/instance/go_to.bt";
const SCRIPT: &str = "tests/fixtures/instance/go_to.json";
const USE: &str = "GoTo(Place::ShelfA, 0.5)";

/// Runs `btc ARGS` from the crate's directory, so that paths in messages are stable.
fn btc(args: &[&str]) -> (i32, String, String) {
    let output = cargo_bin_cmd!("btc")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .args(args)
        .output()
        .expect("btc runs");
    let text = |bytes: Vec<u8>| String::from_utf8(bytes).expect("btc prints UTF-8");
    (
        output.status.code().unwrap_or(-1),
        text(output.stdout),
        text(output.stderr),
    )
}

#[test]
fn run_takes_an_instance_with_the_keys_of_its_uses() {
    // No warning either: the leaves the instance uses are used.
    let (code, stdout, stderr) = btc(&["run", PART, "--tree", USE, "--script", SCRIPT, "--json"]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    assert!(
        lines[0].starts_with(
            r#"{"tick":1,"status":"R","ticked":["at(Place::ShelfA)","navigate(Place::ShelfA, 0.5)"],"statuses":["F","R"]"#
        ),
        "{stdout}"
    );
    assert!(
        lines[1].starts_with(r#"{"tick":2,"status":"S""#),
        "{stdout}"
    );
}

#[test]
fn fsm_verify_and_view_take_an_instance() {
    let (code, stdout, stderr) = btc(&["fsm", PART, "--tree", USE, "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with(r#"{"tree":"GoTo","#), "{stdout}");

    let (code, stdout, stderr) = btc(&["verify", PART, "--tree", USE]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.starts_with("tree GoTo: 2 states; the root can return"),
        "{stdout}"
    );

    let dir = std::env::temp_dir().join(format!("bt-instance-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("trace.jsonl");
    let (code, stdout, stderr) = btc(&["run", PART, "--tree", USE, "--script", SCRIPT, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    std::fs::write(&trace, stdout).unwrap();
    let page = dir.join("view.html");
    let (code, _, stderr) = btc(&[
        "view",
        PART,
        "--tree",
        USE,
        "--trace",
        trace.to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("navigate(Place::ShelfA, 0.5)"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_wrong_use_gets_the_diagnostics_of_a_use() {
    let cases = [
        // Wrong arity, at the arguments.
        (
            "GoTo(Place::ShelfA)",
            "E0107",
            "`GoTo` takes 2 arguments but 1 was given",
        ),
        // An unknown tree, with the close name.
        ("Goto(Place::ShelfA, 0.5)", "E0101", "did you mean `GoTo`?"),
        // A literal of the wrong type.
        ("GoTo(Place::ShelfA, \"fast\")", "E0", "speed: f32"),
        // Not one use.
        ("GoTo(Place::ShelfA, 0.5", "E0001", "expected"),
    ];
    for (text, code_text, message) in cases {
        let (code, stdout, stderr) = btc(&["run", PART, "--tree", text, "--script", SCRIPT]);
        assert_eq!((code, stdout.as_str()), (1, ""), "{text}: {stderr}");
        assert!(stderr.contains(code_text), "{text}: {stderr}");
        assert!(stderr.contains(message), "{text}: {stderr}");
        // The report quotes the use as given, in a file of its own.
        assert!(stderr.contains("[--tree:1:"), "{text}: {stderr}");
    }
}

#[test]
fn a_leaf_or_a_tree_without_its_arguments_is_refused() {
    let (code, _, stderr) = btc(&[
        "run",
        PART,
        "--tree",
        "at(Place::ShelfA)",
        "--script",
        SCRIPT,
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("`at(Place::ShelfA)` is a use of a leaf"),
        "{stderr}"
    );
    let (code, _, stderr) = btc(&["fsm", PART, "--tree", "GoTo"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains(
            "the tree `GoTo` has parameters: give their arguments, as in --tree 'GoTo(...)'"
        ),
        "{stderr}"
    );
}
