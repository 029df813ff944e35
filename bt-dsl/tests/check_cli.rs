//! `btc check` and `btc emit` as a user runs them: exit codes, where reports go,
//! colours, JSON.

use std::path::PathBuf;

use assert_cmd::Command;

const VALID: &str = "tests/fixtures/valid/pick_and_place.bt";
const EVERY_CONSTRUCT: &str = "tests/fixtures/valid/every_construct.bt";
const SYNTAX: &str = "tests/fixtures/diagnostics/syntax_misspelled_tree.bt";
const WARNING: &str = "leaves L { action a action b }\ntree A { a }\n";

fn btc() -> Command {
    let mut command = Command::cargo_bin("btc").expect("the btc binary is built");
    command.env_remove("NO_COLOR");
    command
}

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn stdout(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// A file with `text` in a fresh temporary directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("btc-check-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("temp file");
    path
}

#[test]
fn a_valid_file_exits_0_with_a_summary() {
    let output = btc()
        .args(["check", VALID, EVERY_CONSTRUCT])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stderr(&output), "0 errors, 0 warnings in 2 files\n");
    assert_eq!(stdout(&output), "");
}

#[test]
fn errors_exit_1_with_reports_on_stderr() {
    let output = btc().args(["check", SYNTAX, VALID]).output().unwrap();
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert!(err.contains("E0001"), "{err}");
    assert!(err.contains("did you mean `tree`?"), "{err}");
    assert!(
        err.contains("syntax_misspelled_tree.bt:"),
        "the snippet names the file: {err}"
    );
    assert!(err.ends_with("1 error, 0 warnings in 2 files\n"), "{err}");
    assert_eq!(stdout(&output), "");
}

#[test]
fn warnings_exit_0_unless_denied() {
    let path = temp_file("warning.bt", WARNING);
    let output = btc().arg("check").arg(&path).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(stderr(&output).contains("W0201"), "{}", stderr(&output));
    assert!(
        stderr(&output).ends_with("0 errors, 1 warning in 1 file\n"),
        "{}",
        stderr(&output)
    );
    let output = btc()
        .arg("check")
        .arg("--deny-warnings")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
}

#[test]
fn a_missing_file_exits_2_and_the_others_are_still_checked() {
    let output = btc()
        .args(["check", "no/such/file.bt", SYNTAX])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    let first = err.lines().next().unwrap();
    assert_eq!(
        first,
        "btc: cannot read `no/such/file.bt`: No such file or directory"
    );
    assert!(err.contains("E0001"), "the other file was checked: {err}");
    assert!(
        err.ends_with("1 error, 0 warnings in 1 file; 1 file could not be read\n"),
        "{err}"
    );
}

#[test]
fn a_file_that_is_not_utf8_exits_2() {
    let path = temp_file("latin1.bt", "tree A { caf\u{e9} }");
    std::fs::write(&path, b"tree A { caf\xe9 }").unwrap();
    let output = btc().arg("check").arg(&path).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("not UTF-8 text (invalid byte at offset 12)"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn bad_usage_exits_2() {
    for args in [
        &["check"][..],
        &["check", "--format", "xml", VALID],
        &["frobnicate"],
        &[],
        &["check", "--nope", VALID],
    ] {
        let output = btc().args(args).output().unwrap();
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
    }
}

#[test]
fn stdin_is_read_for_a_dash() {
    let output = btc()
        .args(["check", "-"])
        .write_stdin("tree A { sequence { a ) }")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert!(err.contains("<stdin>:1:"), "{err}");
    let output = btc()
        .args(["check", "-"])
        .write_stdin(std::fs::read_to_string(VALID).unwrap())
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
}

#[test]
fn piped_output_is_plain_and_colour_can_be_forced() {
    // stderr is a pipe here, so `auto` means no colour.
    let plain = btc().args(["check", SYNTAX]).output().unwrap();
    assert!(!stderr(&plain).contains('\u{1b}'), "{}", stderr(&plain));
    let forced = btc()
        .args(["check", "--color", "always", SYNTAX])
        .output()
        .unwrap();
    assert!(stderr(&forced).contains('\u{1b}'), "{}", stderr(&forced));
    let never = btc()
        .args(["check", "--color", "never", SYNTAX])
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(stderr(&never), stderr(&plain));
}

#[test]
fn json_is_one_object_per_diagnostic_on_stdout() {
    let warning = temp_file("json.bt", WARNING);
    let output = btc()
        .args(["check", "--format", "json", SYNTAX])
        .arg(&warning)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let out = stdout(&output);
    let objects: Vec<serde_json::Value> = out
        .lines()
        .map(|line| serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}")))
        .collect();
    assert_eq!(objects.len(), 2, "{out}");
    assert_eq!(stderr(&output), "1 error, 1 warning in 2 files\n");

    let syntax = &objects[0];
    assert_eq!(syntax["file"], SYNTAX);
    assert_eq!(syntax["code"], "E0001");
    assert_eq!(syntax["severity"], "error");
    assert_eq!(syntax["title"], "syntax error");
    assert_eq!(syntax["help"], "did you mean `tree`?");
    assert!(syntax["message"].as_str().unwrap().contains("found `tre`"));
    let source = std::fs::read_to_string(SYNTAX).unwrap();
    let label = &syntax["labels"][0];
    let (start, end) = (
        label["start"].as_u64().unwrap() as usize,
        label["end"].as_u64().unwrap() as usize,
    );
    assert_eq!(&source[start..end], "tre");
    assert_eq!(label["primary"], true);
    let line = source[..start].matches('\n').count() + 1;
    assert_eq!(label["line"], line);
    assert_eq!(label["column"], 1);
    assert_eq!(label["end_line"], line);
    assert_eq!(label["end_column"], 4);

    let unused = &objects[1];
    assert_eq!(unused["file"], warning.display().to_string());
    assert_eq!(unused["code"], "W0201");
    assert_eq!(unused["severity"], "warning");
    assert_eq!(unused["labels"][0]["line"], 1);
    assert_eq!(unused["labels"][0]["column"], 28);
}

#[test]
fn json_columns_count_characters() {
    let output = btc()
        .args(["check", "--format", "json", "-"])
        .write_stdin("// é😀\ntree A { é ) }")
        .output()
        .unwrap();
    let object: serde_json::Value =
        serde_json::from_str(stdout(&output).lines().next().unwrap()).unwrap();
    let label = &object["labels"][0];
    assert_eq!(label["line"], 2);
    assert_eq!(label["column"], 12, "{object}");
    assert_eq!(label["start"], "// é😀\ntree A { é ".len(), "{object}");
}

#[test]
fn deep_and_large_inputs_are_reported_not_crashed() {
    let deep = format!(
        "tree A {{ {} a {} }}",
        "sequence { ".repeat(10_000),
        "} ".repeat(10_000)
    );
    let chain = format!("tree A {{ {} a }}", "invert ".repeat(10_000));
    let mixed = format!(
        "tree A {{ {} a {} }}",
        "invert fallback { ".repeat(5_000),
        "} ".repeat(5_000)
    );
    for source in [deep, chain, mixed] {
        let output = btc()
            .args(["check", "--format", "json", "-"])
            .write_stdin(source)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
        assert!(
            stdout(&output).contains("\"code\":\"E0002\""),
            "{}",
            stdout(&output)
        );
    }
    let mut large = String::from("leaves L { action a condition c }\n");
    for i in 0..20_000 {
        large.push_str(&format!(
            "tree T{i} {{ fallback {{ c sequence {{ a invert c }} }} }}\n"
        ));
    }
    assert!(large.len() > 1 << 20);
    let output = btc()
        .args(["check", "-"])
        .write_stdin(large)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
}

#[test]
fn emit_prints_code_for_a_valid_file_and_refuses_a_broken_one() {
    let output = btc().args(["emit", VALID]).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let output = btc()
        .args(["emit", VALID, "--tree", "Grasp"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let output = btc()
        .args(["emit", VALID, "--tree", "Nope"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        stderr(&output),
        "btc: no tree `Nope` in `tests/fixtures/valid/pick_and_place.bt` (trees: PickAndPlace, Grasp)\n"
    );
    let output = btc().args(["emit", SYNTAX]).output().unwrap();
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(stdout(&output), "");
    assert!(stderr(&output).contains("E0001"), "{}", stderr(&output));
    let output = btc().args(["emit", "no/such/file.bt"]).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn emit_survives_the_deepest_tree_allowed() {
    let levels = bt_dsl::MAX_DEPTH - 2;
    let source = format!(
        "leaves L {{ action a }}\ntree A {{ {} a {} }}",
        "sequence { invert ".repeat(levels / 2),
        "} ".repeat(levels / 2)
    );
    let output = btc()
        .args(["emit", "-"])
        .write_stdin(source)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
}

/// A program of three files: `main.bt` uses `Part` of `part.bt`, which imports the
/// leaves and holds a tree whose name breaks the style (W0202), a use never ticked
/// (W0230 for `btc verify`) and two `retry` that BehaviorTree.CPP reads otherwise (W0205
/// for `btc export`).
fn program_of_three_files(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("btc-check-cli-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let main = dir.join("main.bt");
    std::fs::write(&main, "import \"part.bt\"\npub tree Main { Part }\n").unwrap();
    std::fs::write(
        dir.join("leaves.bt"),
        "leaves L {\n    action a\n    action b\n    action c\n}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("part.bt"),
        "import \"leaves.bt\"\ntree Part { fallback { retry(2) a retry(2) b c } }\ntree extra_part { c }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("script.json"),
        "{\"a\": \"F\", \"b\": \"F\", \"c\": \"S\"}",
    )
    .unwrap();
    std::fs::write(dir.join("trace.jsonl"), "").unwrap();
    main
}

#[test]
fn every_command_names_the_imported_file_at_fault() {
    let main = program_of_three_files("names");
    let dir = main.parent().unwrap();
    let file = |name: &str| dir.join(name).display().to_string();
    let main_name = file("main.bt");
    let (script, trace, page) = (file("script.json"), file("trace.jsonl"), file("view.html"));
    let commands: [&[&str]; 8] = [
        &["check", &main_name],
        &["verify", &main_name],
        &["export", "--xml", &main_name],
        &["fsm", &main_name, "--tree", "Main"],
        &["run", &main_name, "--tree", "Main", "--script", &script],
        &["emit", &main_name],
        &["graph", &main_name],
        &[
            "view", &main_name, "--tree", "Main", "--trace", &trace, "-o", &page,
        ],
    ];
    for args in commands {
        let output = btc().args(args).arg("--color=never").output().unwrap();
        let err = stderr(&output);
        // The style warning, at `extra_part` in `part.bt`, from every command.
        assert!(err.contains("part.bt:3:6]"), "{args:?}: {err}");
        assert!(!err.contains("main.bt:"), "{args:?}: {err}");
        let count = |code: &str| err.matches(code).count();
        match args[0] {
            // `c` is never ticked: once, in `part.bt`, though Part, Main and extra_part
            // are all verified and two of them tick it never.
            "verify" => {
                assert_eq!(count("W0230"), 1, "{err}");
                assert!(err.contains("part.bt:2:46]"), "{err}");
            }
            "export" => {
                assert_eq!(count("W0205"), 2, "{err}");
                assert!(
                    err.contains("part.bt:2:24]") && err.contains("part.bt:2:35]"),
                    "{err}"
                );
            }
            _ => assert_eq!(count("W0230") + count("W0205"), 0, "{args:?}: {err}"),
        }
    }
}

#[test]
fn a_part_of_a_program_checked_alone_does_not_warn_about_unused_leaves() {
    let main = program_of_three_files("parts");
    let dir = main.parent().unwrap();
    for part in ["leaves.bt", "part.bt"] {
        let output = btc().arg("check").arg(dir.join(part)).output().unwrap();
        let err = stderr(&output);
        assert_eq!(output.status.code(), Some(0), "{err}");
        assert!(!err.contains("W0201"), "{part}: {err}");
    }
    // The program with its entry point warns about the leaf no tree uses.
    std::fs::write(
        dir.join("leaves.bt"),
        "leaves L {\n    action a\n    action b\n    action c\n    action d\n}\n",
    )
    .unwrap();
    let output = btc().arg("check").arg(&main).output().unwrap();
    let err = stderr(&output);
    assert_eq!(err.matches("W0201").count(), 1, "{err}");
    assert!(err.contains("leaves.bt:5:12]"), "{err}");
}

#[test]
fn a_source_larger_than_16_mib_is_refused_before_it_is_read() {
    let path = temp_file("huge.bt", "");
    // Sparse: 4 GiB that take no room on the disk.
    std::fs::File::options()
        .write(true)
        .open(&path)
        .unwrap()
        .set_len(4 << 30)
        .unwrap();
    let output = btc().arg("check").arg(&path).output().unwrap();
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(
        err.contains("it has 4294967296 bytes, more than the 16 MiB a file may have"),
        "{err}"
    );
    // The same for an import of it, at the import.
    let main = temp_file("imports_huge.bt", "import \"huge.bt\"\n");
    std::fs::rename(&path, main.parent().unwrap().join("huge.bt")).unwrap();
    let output = btc()
        .args(["check", "--format", "json"])
        .arg(&main)
        .output()
        .unwrap();
    let json = stdout(&output);
    assert_eq!(output.status.code(), Some(1), "{json}");
    assert!(
        json.contains("\"E0151\"")
            && json.contains("it has 4294967296 bytes, more than the 16 MiB a file may have"),
        "{json}"
    );
}

/// A diagnostic on a line of more than 65,535 columns is reported with a window of the
/// line around it, for `btc check` of a source and `btc import` of a one-line XML file,
/// not a panic (exit 101) with nothing written.
#[test]
fn a_diagnostic_on_a_very_long_line_is_reported() {
    let source = format!(
        "leaves L {{ action a }}\ntree T {{ sequence {{ {} b }} }}\n",
        "a ".repeat(40_000)
    );
    let path = temp_file("long_line.bt", &source);
    let output = btc()
        .args(["check", "--color", "never"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let err = stderr(&output);
    assert!(err.contains("long_line.bt:2:80022]"), "{err}");
    assert!(err.contains("a a  b } }"), "{err}");
    assert!(err.lines().all(|row| row.len() < 1000), "windowed");

    let xml = format!(
        "<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\"><Sequence>{}<Go speed=\"2\"/></Sequence></BehaviorTree></root>",
        "<Action ID=\"Go\"/>".repeat(4_000)
    );
    let path = temp_file("one_line.xml", &xml);
    let output = btc()
        .args(["import", "--color", "never"])
        .arg(&path)
        .output()
        .unwrap();
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{err}");
    let column = xml.find("speed").unwrap() + 1;
    assert!(err.contains(&format!("one_line.xml:1:{column}]")), "{err}");
    assert!(err.contains("unknown port"), "{err}");
    assert!(err.lines().all(|row| row.len() < 1000), "windowed");
}
