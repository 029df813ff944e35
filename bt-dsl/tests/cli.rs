//! `btc fmt` and `btc graph` as a user runs them.

use assert_cmd::Command;

fn btc() -> Command {
    let mut command = Command::cargo_bin("btc").unwrap();
    command.env("NO_COLOR", "1");
    command
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("btc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn fmt_rewrites_in_place_and_check_reports() {
    let messy = temp("messy.bt", "tree T{sequence{a b}}");
    let tidy = temp("tidy.bt", "tree T {\n    a\n}\n");
    let out = btc()
        .args(["fmt", "--check"])
        .arg(&messy)
        .arg(&tidy)
        .assert()
        .code(1);
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert_eq!(stdout.trim(), messy.display().to_string());
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        "tree T{sequence{a b}}"
    );
    btc().arg("fmt").arg(&messy).arg(&tidy).assert().code(0);
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        "tree T {\n    sequence {\n        a\n        b\n    }\n}\n"
    );
    btc().args(["fmt", "--check"]).arg(&messy).assert().code(0);
}

#[test]
fn fmt_reads_stdin_and_leaves_broken_files_alone() {
    btc()
        .args(["fmt", "-"])
        .write_stdin("tree T { a }")
        .assert()
        .code(0)
        .stdout("tree T {\n    a\n}\n");
    let broken = temp("broken.bt", "tree T { a ) }");
    let out = btc().arg("fmt").arg(&broken).assert().code(1);
    let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("E0001") && !stderr.contains("\u{1b}["),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&broken).unwrap(), "tree T { a ) }");
}

#[test]
fn graph_draws_or_explains() {
    let file = temp(
        "graph.bt",
        "leaves L { condition c action a } tree Main { fallback { c a } }",
    );
    let out = btc().arg("graph").arg(&file).assert().code(0);
    assert!(String::from_utf8_lossy(&out.get_output().stdout).contains("ordering=out"));
    let out = btc()
        .arg("graph")
        .arg(&file)
        .args(["--format", "mermaid"])
        .assert()
        .code(0);
    assert!(String::from_utf8_lossy(&out.get_output().stdout).starts_with("flowchart TB"));
    let out = btc()
        .arg("graph")
        .arg(&file)
        .args(["--format", "svg"])
        .assert()
        .code(0);
    let drawn = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    assert!(
        drawn.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""),
        "{drawn}"
    );
    assert_eq!(drawn.matches("class=\"bt-node ").count(), 3, "{drawn}");
    let out = btc()
        .arg("graph")
        .arg(&file)
        .args(["--tree", "Mainn"])
        .assert()
        .code(2);
    assert!(String::from_utf8_lossy(&out.get_output().stderr).contains("did you mean `Main`?"));
    let bad = temp("bad.bt", "tree Main { nope }");
    let out = btc().arg("graph").arg(&bad).assert().code(1);
    assert!(String::from_utf8_lossy(&out.get_output().stderr).contains("E0101"));
}
