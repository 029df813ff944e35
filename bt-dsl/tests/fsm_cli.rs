//! `btc fsm` as a user runs it.

use assert_cmd::Command;

fn btc() -> Command {
    let mut command = Command::cargo_bin("btc").unwrap();
    command.env("NO_COLOR", "1");
    command
}

fn workspace(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path)
}

fn stdout(args: &[&str], file: &str) -> String {
    let out = btc().args(args).arg(workspace(file)).assert().code(0);
    String::from_utf8(out.get_output().stdout.clone()).unwrap()
}

#[test]
fn stats_of_the_fifty_pairs_as_json_in_well_under_a_second() {
    let start = std::time::Instant::now();
    let text = stdout(
        &["fsm", "--stats", "--format", "json"],
        "tests/benches/trees/pairs50.bt",
    );
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    let stats: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(stats["tree"], "Pairs50");
    assert_eq!(stats["nodes"], 151);
    assert_eq!(stats["states"], 51);
    // 3 x 2^50 - 2 paths from each of the 51 states.
    assert!(text.contains("\"paths\":172262685746921370,"), "{text}");
    assert!(stats["transitions"].as_u64().unwrap() > 0);
}

#[test]
fn the_paper_fsm_in_every_format() {
    let file = "examples/trees/pick_and_place.bt";
    let dot = stdout(&["fsm", "--tree", "PickAndPlace"], file);
    assert!(dot.starts_with("digraph \"PickAndPlace FSM\" {"), "{dot}");
    assert!(dot.contains("s0 [label=\"idle\"];"), "{dot}");
    assert!(
        dot.contains("s1 -> s1 [label=\"¬object_close ∧ approach_object=R\"];"),
        "{dot}"
    );
    let mermaid = stdout(
        &["fsm", "--tree", "PickAndPlace", "--format", "mermaid"],
        file,
    );
    assert!(mermaid.starts_with("stateDiagram-v2\n"), "{mermaid}");
    assert!(mermaid.contains("    [*] --> s0\n"), "{mermaid}");
    let json = stdout(&["fsm", "--tree", "PickAndPlace", "--format", "json"], file);
    let fsm: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(fsm["stats"]["states"], 4);
    assert_eq!(fsm["states"].as_array().unwrap().len(), 4);
    assert_eq!(fsm["states"][2]["running"][0], "pick_object");
    let transitions = fsm["transitions"].as_array().unwrap();
    assert_eq!(transitions.len(), 20);
    let paths: u64 = transitions
        .iter()
        .map(|t| t["paths"].as_u64().unwrap())
        .sum();
    assert_eq!(paths, 88);
    let text = stdout(&["fsm", "--tree", "PickAndPlace", "--stats"], file);
    assert_eq!(
        text,
        "PickAndPlace: 10 nodes, 4 states, 20 transitions, 88 paths, 376 guard literals\n"
    );
}

#[test]
fn a_tree_that_cannot_be_chosen_is_exit_2() {
    // Two trees that no tree uses, neither of them `pub`.
    let out = btc()
        .arg("fsm")
        .arg(workspace("bt-dsl/tests/fixtures/run/pick_and_place.bt"))
        .assert()
        .code(2);
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("pick one with --tree NAME"), "{stderr}");
    btc()
        .args(["fsm", "--tree", "Nope"])
        .arg(workspace("examples/trees/pick_and_place.bt"))
        .assert()
        .code(2);
}

#[test]
fn a_source_with_errors_is_exit_1() {
    btc()
        .args(["fsm", "-"])
        .write_stdin("tree T { nothing }")
        .assert()
        .code(1);
}

#[test]
fn timing_nodes_and_parallel_star_in_every_format() {
    let dir = std::env::temp_dir().join(format!("btc-fsm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("door.bt");
    std::fs::write(
        &file,
        "leaves L { clock now condition door_open action open_door action beep }
         tree T { parallel*(2) { fallback { door_open timeout(5s) open_door } delay(1s) beep } }",
    )
    .unwrap();
    let run = |args: &[&str]| {
        let out = btc().args(args).arg(&file).assert().code(0);
        String::from_utf8(out.get_output().stdout.clone()).unwrap()
    };
    let stats: serde_json::Value =
        serde_json::from_str(&run(&["fsm", "--stats", "--format", "json"])).unwrap();
    // idle; the delay waiting, with open_door Running beside it or with the fallback's
    // Success kept; open_door; beep (the fallback kept); open_door and beep.
    assert_eq!(stats["states"], 6, "{stats}");
    let dot = run(&["fsm"]);
    assert!(dot.contains("delay(1s) waiting"), "{dot}");
    assert!(dot.contains("timeout(5s) expired"), "{dot}");
    let mermaid = run(&["fsm", "--format", "mermaid"]);
    assert!(mermaid.contains("¬delay(1s) passed"), "{mermaid}");
    let json: serde_json::Value = serde_json::from_str(&run(&["fsm", "--format", "json"])).unwrap();
    assert_eq!(json["states"].as_array().unwrap().len(), 6);
}

#[test]
fn counts_of_one_are_singular() {
    let out = btc()
        .args(["fsm", "--stats", "-"])
        .write_stdin("leaves L { condition c } tree T { c }")
        .assert()
        .code(0);
    assert_eq!(
        String::from_utf8(out.get_output().stdout.clone()).unwrap(),
        "T: 1 node, 1 state, 2 transitions, 2 paths, 2 guard literals\n"
    );
    let out = btc()
        .args(["verify", "-"])
        .write_stdin("leaves L { condition c } tree T { c }")
        .assert()
        .code(0);
    assert!(
        String::from_utf8(out.get_output().stdout.clone())
            .unwrap()
            .starts_with("tree T: 1 state;")
    );
}
