//! `btc export` and `btc import` as a user runs them.

use assert_cmd::Command;

fn fixture(name: &str) -> String {
    format!("{}/tests/fixtures/xml/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn btc() -> Command {
    let mut cmd = Command::cargo_bin("btc").expect("the btc binary");
    cmd.env("NO_COLOR", "1");
    cmd
}

#[test]
fn export_writes_xml_with_the_chosen_main_tree() {
    let out = btc()
        .args(["export", "--xml", "--tree", "Grasp"])
        .arg(fixture("pick_and_place.bt"))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let xml = String::from_utf8(out).unwrap();
    assert!(xml.contains(r#"main_tree_to_execute="Grasp""#), "{xml}");
}

#[test]
fn export_of_an_unknown_tree_fails() {
    let assert = btc()
        .args(["export", "--xml", "--tree", "Nope"])
        .arg(fixture("pick_and_place.bt"))
        .assert()
        .code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("there is no tree `Nope`"), "{stderr}");
}

#[test]
fn import_exits_0_with_warnings_and_1_with_errors() {
    let ok = btc()
        .arg("import")
        .arg(fixture("without_model.xml"))
        .assert()
        .success();
    let output = ok.get_output();
    assert!(String::from_utf8_lossy(&output.stdout).starts_with("leaves Leaves {"));
    assert!(String::from_utf8_lossy(&output.stderr).contains("W0301"));

    let bad = btc()
        .arg("import")
        .arg(fixture("unsupported.xml"))
        .assert()
        .code(1);
    let output = bad.get_output();
    // The draft is still printed.
    assert!(String::from_utf8_lossy(&output.stdout).contains("tree Sub(place: &str) {"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("E0303") && stderr.contains("unsupported.xml:6:7"),
        "{stderr}"
    );
}

#[test]
fn export_then_import_on_the_command_line() {
    let xml = btc()
        .args(["export", "--xml"])
        .arg(fixture("pick_and_place.bt"))
        .output()
        .unwrap()
        .stdout;
    let dir = std::env::temp_dir().join(format!("btc-xml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pp.xml");
    std::fs::write(&path, xml).unwrap();
    let out = btc()
        .args(["import", "--leaves", "Manipulator"])
        .arg(&path)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    assert!(
        text.contains("action grasp(hand: Hand)") && text.contains("tree Grasp {"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn export_warns_where_behaviortree_cpp_differs_and_writes_the_xml() {
    let dir = format!("{}/tests/fixtures/diagnostics", env!("CARGO_MANIFEST_DIR"));
    for (file, code, element) in [
        ("W0204-export-parallel.bt", "W0204", "<Parallel"),
        ("W0205-export-retry.bt", "W0205", "<RetryUntilSuccessful"),
    ] {
        let assert = btc()
            .args(["export", "--xml"])
            .arg(format!("{dir}/{file}"))
            .assert()
            .success();
        let output = assert.get_output();
        let stderr = String::from_utf8(output.stderr.clone()).unwrap();
        let xml = String::from_utf8(output.stdout.clone()).unwrap();
        assert_eq!(
            stderr.matches(&format!("{code}\n")).count(),
            1,
            "{file}: {stderr}"
        );
        assert!(stderr.contains(&format!("{file}:")), "{file}: {stderr}");
        assert!(xml.contains(element), "{file}: {xml}");
    }
    // A tree without such nodes exports silently.
    let assert = btc()
        .args(["export", "--xml"])
        .arg(fixture("pick_and_place.bt"))
        .assert()
        .success();
    assert!(assert.get_output().stderr.is_empty());
}

#[test]
fn export_refuses_a_character_xml_cannot_hold_and_writes_nothing() {
    let source = "leaves L { action say(text: &'static str) }\ntree T { say(\"a\\u{0}b\") }\n";
    let assert = btc()
        .args(["export", "--xml", "-"])
        .write_stdin(source)
        .assert()
        .code(1);
    let output = assert.get_output();
    assert!(output.stdout.is_empty(), "{:?}", output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("E0309"), "{stderr}");
    assert!(stderr.contains("<stdin>:2:14"), "{stderr}");
    // Tab, newline and carriage return are escaped instead, and read back.
    let source = "leaves L { action say(text: &'static str) }\ntree T { say(\"a\\tb\\nc\\rd\") }\n";
    let assert = btc()
        .args(["export", "--xml", "-"])
        .write_stdin(source)
        .assert()
        .success();
    let xml = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    assert!(xml.contains(r#"text="a&#9;b&#10;c&#13;d""#), "{xml}");
}

#[test]
fn import_refuses_a_leaves_name_that_is_not_an_identifier() {
    for leaves in ["", "a b", "self", "X { action pwn } tree Y"] {
        let assert = btc()
            .args(["import", "--leaves", leaves])
            .arg(fixture("with_model.xml"))
            .assert()
            .code(1);
        let output = assert.get_output();
        assert!(output.stdout.is_empty(), "{leaves:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("E0310"), "{leaves:?}: {stderr}");
    }
}

/// `btc export` then `btc import` without `--leaves`: the file's own trees and the ones
/// it imports come back in one source, with what BehaviorTree.CPP has no word for.
#[test]
fn export_then_import_keeps_what_only_the_language_has() {
    let export = |path: &str| {
        let out = btc()
            .args(["export", "--xml"])
            .arg(path)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        String::from_utf8(out).unwrap()
    };
    let import = |xml: String, leaves: Option<&str>| {
        let mut cmd = btc();
        cmd.arg("import");
        if let Some(leaves) = leaves {
            cmd.args(["--leaves", leaves]);
        }
        let out = cmd
            .arg("-")
            .write_stdin(xml)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        String::from_utf8(out).unwrap()
    };
    let manipulator = format!(
        "{}/../examples/trees/mobile_manipulator.bt",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = import(export(&manipulator), None);
    for line in [
        "pub leaves Robot {",
        "    action navigate_to(place: Place) state Goal",
        "    clock now",
        "pub tree Mission {",
        "pub(crate) tree FetchTask {",
        "        parallel(2) {",
        // From `parts/navigation.bt`, which the file imports.
        "tree GoTo(place: Place) {",
        "                timeout(8s) navigate_to(place)",
    ] {
        assert!(text.lines().any(|l| l == line), "{line:?} in:\n{text}");
    }
    let text = import(export(&fixture("source_only.bt")), None);
    for line in [
        "/// What the door robot can sense and do.",
        "pub(crate) leaves Door {",
        "     * Pushes the door; each use keeps its push count.",
        "    action push(force: u8) state Pushes ensures door_open, !busy",
        "    /// The robot's monotonic clock.",
        "pub(in crate::door) tree GoTo(place: Place, count: u8) {",
        "assert Enter {",
        "    exclusive push(3), say(\"in\")",
    ] {
        assert!(text.lines().any(|l| l == line), "{line:?} in:\n{text}");
    }
    // `--leaves` names the trait all the same.
    let text = import(export(&fixture("source_only.bt")), Some("Robot"));
    assert!(text.contains("pub(crate) leaves Robot {"), "{text}");
}
