//! `btc verify` as a user runs it: the verdicts, the counterexample that `btc run`
//! replays, and the exit codes.

use assert_cmd::Command;

fn btc() -> Command {
    let mut command = Command::cargo_bin("btc").unwrap();
    command.env("NO_COLOR", "1");
    command
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("btc-verify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const PAPER: &str = "leaves Manipulator {
    condition object_close
    condition object_picked
    condition object_placed
    action approach_object ensures object_close
    action pick_object ensures object_picked
    action place_object ensures object_placed
}

tree PickAndPlace {
    sequence {
        fallback { object_close approach_object }
        fallback { object_picked pick_object }
        fallback { object_placed place_object }
    }
}
";

#[test]
fn properties_that_hold_exit_0() {
    let file = temp(
        "holds.bt",
        &format!(
            "{PAPER}\nassert PickAndPlace {{\n    place_object requires !object_placed\n    converges\n}}\n"
        ),
    );
    let out = btc().arg("verify").arg(&file).assert().code(0);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert_eq!(
        stdout,
        "tree PickAndPlace: 4 states; the root can return Success, Failure, Running\n  \
         holds    place_object requires !object_placed\n  holds    converges\n"
    );
}

#[test]
fn a_refuted_property_exits_1_with_a_script_that_btc_run_replays() {
    let file = temp(
        "refuted.bt",
        &format!(
            "{PAPER}\nassert PickAndPlace {{\n    place_object requires !object_placed\n    place_object requires object_close\n}}\n"
        ),
    );
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(1);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let report: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["tree"], "PickAndPlace");
    let properties = report["properties"].as_array().unwrap();
    assert_eq!(
        properties[0]["property"],
        "place_object requires !object_placed"
    );
    assert_eq!(properties[0]["holds"], true);
    assert!(properties[0]["counterexample"].is_null());
    assert_eq!(
        properties[1]["property"],
        "place_object requires object_close"
    );
    assert_eq!(properties[1]["holds"], false);
    assert_eq!(report["unreachable"], serde_json::json!([]));
    let counterexample = &properties[1]["counterexample"];
    let ticks = counterexample["ticks"].as_u64().unwrap();
    let script = temp("counterexample.json", &counterexample["script"].to_string());
    let out = btc()
        .args(["run", "--json", "--ticks", &ticks.to_string(), "--script"])
        .arg(&script)
        .arg(&file)
        .assert()
        .code(0);
    let records = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let last: serde_json::Value = serde_json::from_str(records.lines().last().unwrap()).unwrap();
    // place_object is ticked in a tick where object_close never returned S.
    let ticked: Vec<&str> = last["ticked"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert!(ticked.contains(&"place_object"), "{records}");
    assert!(ticked.contains(&"approach_object"), "{records}");
}

#[test]
fn unreachable_uses_are_warned_and_listed() {
    let file = temp(
        "unreachable.bt",
        "leaves D { condition open action knock action enter }\n\
         tree T { sequence { fallback { open knock } invert force_success knock enter } }\n",
    );
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(0);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("W0230"), "{stderr}");
    let report: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["unreachable"], serde_json::json!(["enter"]));
    assert_eq!(report["results"], serde_json::json!(["Failure", "Running"]));
}

/// `sequence { c0 ... c(n-1) act }` with `act ensures c0`, asserted to converge and
/// `act` asserted exclusive with itself in another item.
fn wide(n: usize) -> String {
    let mut source = String::from("leaves L {");
    for i in 0..n {
        source.push_str(&format!(" condition c{i}"));
    }
    source.push_str(" action act ensures c0 } tree T { sequence {");
    for i in 0..n {
        source.push_str(&format!(" c{i}"));
    }
    source.push_str(" act } } assert T { converges } assert T { exclusive act, act }");
    source
}

#[test]
fn convergence_past_its_limit_is_undecided_and_exits_2_while_the_other_items_are_decided() {
    // 17 conditions are decided (the old enumeration stopped at 16): refuted, since
    // nothing makes c1 true.
    let file = temp("seventeen.bt", &wide(17));
    let out = btc().arg("verify").arg(&file).assert().code(1);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("REFUTED  converges"), "{stdout}");

    let file = temp("limit.bt", &wide(129));
    let out = btc().arg("verify").arg(&file).assert().code(2);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(
        stdout.contains("UNDECIDED converges\n           tree `T` has more than 128 conditions"),
        "{stdout}"
    );
    assert!(stdout.contains("holds    exclusive act, act"), "{stdout}");
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(2);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let report: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["properties"][0]["holds"], serde_json::Value::Null);
    assert!(
        report["properties"][0]["undecided"]
            .as_str()
            .unwrap()
            .contains("more than 128 conditions"),
        "{stdout}"
    );
    assert_eq!(report["properties"][1]["holds"], serde_json::json!(true));
}

#[test]
fn the_warehouse_mission_converges() {
    let mission = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benches/fixtures/warehouse/mission.bt");
    let out = btc().arg("verify").arg(&mission).assert().code(0);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("holds    converges"), "{stdout}");
    assert!(
        stdout.contains("holds    exclusive navigate, charge"),
        "{stdout}"
    );
}

#[test]
fn the_exploration_limit_and_usage_errors_exit_2() {
    // `requires` follows at most 31 literals: the tree's properties are not decided.
    let mut source = String::from("leaves L {");
    for i in 0..32 {
        source.push_str(&format!(" condition c{i}"));
    }
    let literals: Vec<String> = (0..32).map(|i| format!("c{i}")).collect();
    source.push_str(&format!(
        " action act }} tree T {{ sequence {{ {} act }} }} assert T {{ act requires ",
        literals.join(" ")
    ));
    source.push_str(&literals.join(", "));
    source.push_str(" }");
    let file = temp("requires.bt", &source);
    let out = btc().arg("verify").arg(&file).assert().code(2);
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("more than 31 conditions"), "{stderr}");
    btc()
        .args(["verify", "--tree", "Nope"])
        .arg(&file)
        .assert()
        .code(2);
    btc().args(["verify", "/nonexistent/x.bt"]).assert().code(2);
}

/// A door that opens within a timeout while a beep waits for a delay, both in a
/// `parallel*`, then `enter`.
const DOOR: &str = "leaves L {
    clock now
    condition door_open
    action open_door
    action enter
    action beep
}

tree T {
    sequence {
        parallel*(2) {
            fallback { door_open timeout(5s) open_door }
            delay(1s) beep
        }
        enter
    }
}

assert T {
    enter requires door_open
}
";

#[test]
fn a_counterexample_through_timing_nodes_gives_the_clock_that_btc_run_replays() {
    let file = temp("door.bt", DOOR);
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(1);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let report: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let counterexample = &report["properties"][0]["counterexample"];
    // door_open succeeds on tick 1 and parallel* keeps it; on tick 2 the delay has
    // passed, one second on, and the sequence reaches `enter` without asking again.
    assert_eq!(
        counterexample["script"]["now"],
        serde_json::json!(["0ms", "1s"])
    );
    assert!(
        counterexample.get("realisable").is_none(),
        "{counterexample}"
    );
    let ticks = counterexample["ticks"].as_u64().unwrap();
    let script = temp(
        "door-counterexample.json",
        &counterexample["script"].to_string(),
    );
    let out = btc()
        .args(["run", "--json", "--ticks", &ticks.to_string(), "--script"])
        .arg(&script)
        .arg(&file)
        .assert()
        .code(0);
    let records = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let last: serde_json::Value = serde_json::from_str(records.lines().last().unwrap()).unwrap();
    let ticked: Vec<&str> = last["ticked"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert!(ticked.contains(&"enter"), "{records}");
    assert!(!ticked.contains(&"door_open"), "{records}");
    // The text says which way time went.
    let out = btc().arg("verify").arg(&file).assert().code(1);
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(
        text.contains("tick 2: delay(1s) passed, beep → S, enter → F"),
        "{text}"
    );
}

#[test]
fn a_counterexample_that_no_clock_gives_says_so() {
    // `a` runs once the delay has passed (2 s) inside a timeout (1 s) that has not expired.
    let file = temp(
        "unrealisable.bt",
        "leaves L { clock now condition c action a }\n\
         tree T { sequence { c timeout(1s) delay(2s) a } }\n\
         assert T { a requires !c }\n",
    );
    let out = btc().arg("verify").arg(&file).assert().code(1);
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(text.contains("REFUTED  a requires !c"), "{text}");
    assert!(
        text.contains("note: no clock gives these deadlines in this order"),
        "{text}"
    );
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(1);
    let report: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(
        report["properties"][0]["counterexample"]["realisable"],
        false
    );
}

/// The tree of a new user's trial: `Fetch(1)` places the item after grabbing it, whether
/// or not it was holding it.
const FETCH: &str =
    "leaves L { condition holding(item: u8)  action grab(item: u8)  action place(item: u8) }
tree Fetch(item: u8) { sequence { fallback { holding(item) grab(item) } place(item) } }
pub tree Main { Fetch(1) }
";

#[test]
fn a_property_names_uses_as_their_tree_writes_them_and_as_they_run() {
    let file = temp(
        "fetch.bt",
        &format!(
            "{FETCH}assert Main {{\n    place(item) requires holding(item)\n    place(1) requires holding(1)\n    \
             place requires holding(1)\n    grab(item) requires !holding(item)\n}}\n"
        ),
    );
    let out = btc()
        .args(["verify", "--format", "json"])
        .arg(&file)
        .assert()
        .code(1);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let report: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let properties = report["properties"].as_array().unwrap();
    let verdicts: Vec<(&str, bool)> = properties
        .iter()
        .map(|p| {
            (
                p["property"].as_str().unwrap(),
                p["holds"].as_bool().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        verdicts,
        [
            ("place(item) requires holding(item)", false),
            ("place(1) requires holding(1)", false),
            ("place requires holding(1)", false),
            ("grab(item) requires !holding(item)", true),
        ]
    );
    // holding(1) F, grab(1) S, then place(1): the same run refutes all three.
    for property in &properties[..3] {
        assert_eq!(
            property["counterexample"]["script"],
            serde_json::json!({"holding(1)": ["F"], "grab(1)": ["S"], "place(1)": ["F"]}),
            "{stdout}"
        );
    }
}

#[test]
fn a_property_naming_a_use_that_exists_nowhere_is_an_error() {
    let file = temp(
        "nowhere.bt",
        &format!(
            "{FETCH}assert Main {{\n    place(2) requires holding(1)\n    place(1) requires holding(2)\n    \
             place requires holding(item)\n    exclusive grab(3), place(item)\n}}\n"
        ),
    );
    let out = btc().arg("check").arg(&file).assert().code(1);
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    for message in [
        "the tree `Main` never uses `place(2)`",
        "the tree `Main` never uses `holding(2)`",
        "`item` is a tree parameter, and `place` does not say which instance's",
        "the tree `Main` never uses `grab(3)`",
    ] {
        assert!(stderr.contains(message), "{message}:\n{stderr}");
    }
    assert_eq!(stderr.matches("E0162").count(), 3, "{stderr}");
    assert_eq!(stderr.matches("E0165").count(), 1, "{stderr}");
}

#[test]
fn a_tree_with_errors_does_not_make_its_asserts_report_missing_uses() {
    for (source, code) in [
        (
            "leaves L { condition ok action a }\n\
             pub tree M { sequence { ok fallbak { a } } }\n\
             assert M { a requires ok }\n",
            "E0102",
        ),
        (
            "leaves L { clock now condition ok action a }\n\
             pub tree M { sequence { ok timeout(2) a } }\n\
             assert M { a requires ok }\n",
            "E0141",
        ),
        (
            "leaves L { condition ok action a }\n\
             tree S { fallbak { a } }\n\
             pub tree M { sequence { ok S } }\n\
             assert M { a requires ok }\n",
            "E0102",
        ),
    ] {
        let file = temp("broken.bt", source);
        let out = btc().arg("check").arg(&file).assert().code(1);
        let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
        assert!(stderr.contains(code), "{stderr}");
        assert!(!stderr.contains("E0162"), "{source}\n{stderr}");
    }
}
