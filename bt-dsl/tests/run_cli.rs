//! `btc run`: its outputs for the worked example of the language reference, the choice
//! of tree and of the number of ticks, and every kind of error with its exit code.

use assert_cmd::cargo::cargo_bin_cmd;

const PICK: &str = "tests/fixtures/run/pick_and_place.bt";

/// Runs `btc run ARGS` from the crate's directory, so that paths in messages are stable.
fn btc_run(args: &[&str]) -> (i32, String, String) {
    let output = cargo_bin_cmd!("btc")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .arg("run")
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

fn fixture(name: &str) -> String {
    format!("tests/fixtures/run/{name}")
}

#[test]
fn json_output_of_the_worked_example() {
    let script = fixture("worked_example.json");
    let (code, stdout, stderr) = btc_run(&[
        PICK,
        "--tree",
        "PickAndPlace",
        "--script",
        &script,
        "--json",
    ]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    let expected = [
        r#"{"tick":1,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":[],"started":["approach_object"],"nodes":"RRFR------"}"#,
        r#"{"tick":2,"status":"R","ticked":["object_close","approach_object","object_picked","pick_object"],"statuses":["F","S","F","R"],"halted":[],"started":["pick_object"],"nodes":"RSFSRFR---"}"#,
        r#"{"tick":3,"status":"R","ticked":["object_close","object_picked","pick_object"],"statuses":["S","F","R"],"halted":[],"started":[],"nodes":"RSS-RFR---"}"#,
        r#"{"tick":4,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":["pick_object"],"started":["approach_object"],"nodes":"RRFR--H---"}"#,
        r#"{"tick":5,"status":"R","ticked":["object_close","approach_object","object_picked","pick_object"],"statuses":["F","S","F","R"],"halted":[],"started":["pick_object"],"nodes":"RSFSRFR---"}"#,
        r#"{"tick":6,"status":"R","ticked":["object_close","object_picked","pick_object","object_placed","place_object"],"statuses":["S","F","S","F","R"],"halted":[],"started":["place_object"],"nodes":"RSS-SFSRFR"}"#,
        r#"{"tick":7,"status":"S","ticked":["object_close","object_picked","object_placed","place_object"],"statuses":["S","S","F","S"],"halted":[],"started":[],"nodes":"SSS-SS-SFS"}"#,
    ];
    assert_eq!(stdout.lines().collect::<Vec<_>>(), expected);
}

#[test]
fn human_output_of_the_worked_example() {
    let script = fixture("worked_example.json");
    let (code, stdout, stderr) = btc_run(&[PICK, "--tree", "PickAndPlace", "--script", &script]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    insta::assert_snapshot!(stdout);
}

#[test]
fn leaves_with_arguments_are_keyed_and_printed_with_them() {
    let script = fixture("grasp.json");
    let (code, stdout, _) = btc_run(&[PICK, "--tree", "Grasp", "--script", &script, "--json"]);
    assert_eq!(code, 0);
    assert_eq!(
        stdout.lines().collect::<Vec<_>>(),
        [
            r#"{"tick":1,"status":"R","ticked":["grasp(Hand::Right)","grasp(Hand::Left)"],"statuses":["F","R"],"halted":[],"started":["grasp(Hand::Right)","grasp(Hand::Left)"],"nodes":"RFR-"}"#,
            r#"{"tick":2,"status":"S","ticked":["grasp(Hand::Right)","grasp(Hand::Left)"],"statuses":["F","S"],"halted":[],"started":["grasp(Hand::Right)"],"nodes":"SFS-"}"#,
        ]
    );
}

#[test]
fn the_only_tree_runs_and_ticks_counts_exactly() {
    let (code, stdout, stderr) = btc_run(&[
        "tests/fixtures/run/door.bt",
        "--script",
        &fixture("door.json"),
        "--ticks",
        "3",
        "--json",
    ]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    assert_eq!(stdout.lines().count(), 3);
    assert!(
        stdout
            .lines()
            .all(|line| line.contains(r#""ticked":["door_open","open_door"]"#)),
        "{stdout}"
    );
}

#[test]
fn until_done_stops_at_the_cap_with_a_note() {
    let args = [
        "tests/fixtures/run/door.bt",
        "--script",
        &fixture("door.json"),
        "--until-done",
        "--ticks",
        "2",
    ];
    let (code, stdout, stderr) = btc_run(&args);
    assert_eq!(code, 0);
    assert_eq!(stdout.matches("tick ").count(), 2);
    assert_eq!(stderr, "note: `Enter` was still Running after 2 ticks\n");
}

#[test]
fn several_trees_need_a_choice() {
    let (code, stdout, stderr) = btc_run(&[PICK, "--script", &fixture("worked_example.json")]);
    assert_eq!((code, stdout.as_str()), (2, ""));
    assert_eq!(
        stderr,
        "error: tests/fixtures/run/pick_and_place.bt: 2 trees are used by no other tree (PickAndPlace, Grasp): pick one with --tree NAME, or make it the only `pub` one\n"
    );
}

#[test]
fn an_unknown_tree_gets_a_suggestion() {
    let (code, _, stderr) = btc_run(&[
        PICK,
        "--tree",
        "PickAndPlac",
        "--script",
        &fixture("worked_example.json"),
    ]);
    assert_eq!(code, 2);
    assert_eq!(
        stderr,
        "error: tests/fixtures/run/pick_and_place.bt: there is no tree `PickAndPlac`; did you mean `PickAndPlace`?\n"
    );
    let (code, _, stderr) = btc_run(&[
        PICK,
        "--tree",
        "Zzz",
        "--script",
        &fixture("worked_example.json"),
    ]);
    assert_eq!(code, 2);
    assert_eq!(
        stderr,
        "error: tests/fixtures/run/pick_and_place.bt: there is no tree `Zzz`; the trees are: PickAndPlace, Grasp\n"
    );
}

#[test]
fn source_errors_are_reported_like_check_and_exit_1() {
    let (code, stdout, stderr) = btc_run(&[
        "tests/fixtures/run/broken.bt",
        "--script",
        &fixture("door.json"),
    ]);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("E0101"), "{stderr}");
    assert!(
        stderr.contains("no leaf or tree is called `door_opn`"),
        "{stderr}"
    );
    assert!(stderr.contains("did you mean `door_open`?"), "{stderr}");
    assert!(
        !stderr.contains('\u{1b}'),
        "colours with NO_COLOR set: {stderr}"
    );
}

/// Runs PickAndPlace (or `tree`) with the script `name` and returns stderr, checking
/// that the run stopped with exit code 2 before printing anything.
fn script_error(tree: &str, name: &str) -> String {
    let (code, stdout, stderr) = btc_run(&[PICK, "--tree", tree, "--script", &fixture(name)]);
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    stderr
}

#[test]
fn malformed_json() {
    assert_eq!(
        script_error("PickAndPlace", "malformed.json"),
        "error: tests/fixtures/run/malformed.json:3:1: invalid script: expected `,` or `]`\n"
    );
}

#[test]
fn a_status_that_does_not_exist() {
    assert_eq!(
        script_error("PickAndPlace", "unknown_status.json"),
        "error: tests/fixtures/run/unknown_status.json:3:30: `done` is not a status: use S, F, R (or success, failure, running)\n"
    );
}

#[test]
fn running_for_a_condition() {
    assert_eq!(
        script_error("PickAndPlace", "running_condition.json"),
        "error: tests/fixtures/run/running_condition.json:2:27: `object_close` is a condition, which cannot be Running: use S or F\n"
    );
}

#[test]
fn leaves_without_a_key() {
    let stderr = script_error("PickAndPlace", "uncovered.json");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 3, "{stderr}");
    assert_eq!(
        lines[0],
        "error: tests/fixtures/run/uncovered.json: tree `PickAndPlace` uses `approach_object`, which no key of the script covers: add \"approach_object\": [\"S\"], or a default \"*\": [\"S\"]"
    );
    assert!(
        lines[1].contains("`pick_object`") && lines[2].contains("`place_object`"),
        "{stderr}"
    );
}

#[test]
fn a_key_for_a_leaf_the_tree_does_not_have() {
    let stderr = script_error("PickAndPlace", "unknown_leaf.json");
    assert!(
        stderr.starts_with(
            "error: tests/fixtures/run/unknown_leaf.json:7:5: there is no leaf `place_objects`; did you mean `place_object`?\n"
        ),
        "{stderr}"
    );
    // A leaf declared in the file but used only by another tree.
    let stderr = script_error("Grasp", "worked_example.json");
    assert!(
        stderr.contains("2:5: tree `Grasp` does not use leaf `object_close`"),
        "{stderr}"
    );
}

#[test]
fn a_key_for_a_use_that_does_not_exist() {
    assert_eq!(
        script_error("Grasp", "unknown_use.json"),
        "error: tests/fixtures/run/unknown_use.json:3:5: tree `Grasp` has no use `grasp(Hand::Top)`; its uses of `grasp` are: grasp(Hand::Right), grasp(Hand::Left), grasp(Hand::Both)\n"
    );
}

#[test]
fn a_script_that_cannot_be_read() {
    let stderr = script_error("PickAndPlace", "missing.json");
    assert!(
        stderr.starts_with("btc: cannot read `tests/fixtures/run/missing.json`: "),
        "{stderr}"
    );
}

#[test]
fn ticks_must_be_positive() {
    let (code, _, stderr) = btc_run(&[
        PICK,
        "--script",
        &fixture("worked_example.json"),
        "--ticks",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("--ticks"), "{stderr}");
}

#[test]
fn a_default_covers_the_leaves_without_a_key() {
    let script = std::env::temp_dir().join(format!("bt-default-{}.json", std::process::id()));
    std::fs::write(
        &script,
        r#"{"object_close": "F", "object_picked": "F", "object_placed": "F", "*": ["R", "S"]}"#,
    )
    .unwrap();
    let (code, stdout, stderr) = btc_run(&[
        PICK,
        "--tree",
        "PickAndPlace",
        "--script",
        script.to_str().unwrap(),
        "--json",
        "--ticks",
        "2",
    ]);
    std::fs::remove_file(&script).unwrap();
    assert_eq!((code, stderr.as_str()), (0, ""));
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(
        lines[0].starts_with(
            r#"{"tick":1,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":[]"#
        ),
        "{stdout}"
    );
}

#[test]
fn every_script_error_is_reported_in_one_run_with_valid_json_suggestions() {
    let dir = std::env::temp_dir().join(format!("bt-all-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tree = dir.join("t.bt");
    std::fs::write(
        &tree,
        "leaves L { condition log action pick action upload_logs(url: &'static str) }\n\
         tree T { sequence { log pick upload_logs(\"http://fleet.local/logs\") upload_logs(\"x\") } }\n",
    )
    .unwrap();
    let script = dir.join("s.json");
    std::fs::write(&script, r#"{"log":"S","bogus":"S","pick":"X"}"#).unwrap();
    let (code, _, stderr) =
        btc_run(&[tree.to_str().unwrap(), "--script", script.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, 2);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 3, "{stderr}");
    assert!(lines[0].contains("`X` is not a status"), "{stderr}");
    assert!(lines[1].contains("there is no leaf `bogus`"), "{stderr}");
    // One error for the leaf, not one per use, and a suggestion that is valid JSON.
    assert!(
        lines[2].ends_with(
            r#"uses `upload_logs` (`upload_logs("http://fleet.local/logs")`, `upload_logs("x")`), which no key of the script covers: add "upload_logs": ["S"], or a default "*": ["S"]"#
        ),
        "{stderr}"
    );
}
