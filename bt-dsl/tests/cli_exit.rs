//! What every `btc` command does alike: its exit code for each kind of trouble, the
//! one-line message for a file that cannot be read, and the colours of its diagnostics.

use std::process::Output;

use assert_cmd::cargo::cargo_bin_cmd;

const DOOR: &str = "tests/fixtures/run/door.bt";
const DOOR_SCRIPT: &str = "tests/fixtures/run/door.json";
const MISSING: &str = "no/such/file.bt";

/// Runs `btc ARGS` from the crate's directory with `stdin`, `NO_COLOR` set or removed.
fn btc(args: &[&str], stdin: &str, no_color: bool) -> Output {
    let mut command = cargo_bin_cmd!("btc");
    command
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .write_stdin(stdin);
    if no_color {
        command.env("NO_COLOR", "1");
    } else {
        command.env_remove("NO_COLOR");
    }
    command.output().expect("btc runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Each command, with `file` in the place of its input.
fn every_command(file: &str) -> Vec<Vec<&str>> {
    vec![
        vec!["check", file],
        vec!["emit", file],
        vec!["run", file, "--script", DOOR_SCRIPT],
        vec!["fmt", file],
        vec!["graph", file],
        vec!["export", "--xml", file],
        vec!["import", file],
    ]
}

#[test]
fn an_unreadable_file_is_exit_2_with_one_line_naming_it() {
    for args in every_command(MISSING) {
        let output = btc(&args, "", true);
        let stderr = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            stderr.lines().next(),
            Some("btc: cannot read `no/such/file.bt`: No such file or directory"),
            "{args:?}"
        );
    }
}

#[test]
fn errors_in_the_input_are_exit_1_with_diagnostics_coloured_only_when_asked() {
    let broken_bt = "tree T { a ) }";
    let broken_xml = "<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\">";
    for args in every_command("-") {
        let (input, code) = if args[0] == "import" {
            (broken_xml, "E0301")
        } else {
            (broken_bt, "E0001")
        };
        // Colours with `--color always` only: `NO_COLOR`, `--color never` and a stderr
        // that is not a terminal (as here) all make plain reports.
        for (extra, no_color, coloured) in [
            (&[][..], true, false),
            (&["--color", "always"], true, true),
            (&["--color", "never"], false, false),
            (&[], false, false),
        ] {
            let output = btc(&[args.as_slice(), extra].concat(), input, no_color);
            let stderr = stderr(&output);
            let case = format!("{args:?} {extra:?} NO_COLOR={no_color}");
            assert_eq!(output.status.code(), Some(1), "{case}: {stderr}");
            assert!(stderr.contains(code), "{case}: {stderr}");
            assert!(stderr.contains("<stdin>:1:"), "{case}: {stderr}");
            assert_eq!(stderr.contains('\u{1b}'), coloured, "{case}: {stderr}");
        }
    }
}

#[test]
fn a_tree_that_does_not_exist_is_exit_2() {
    for command in [
        &["emit", DOOR][..],
        &["run", DOOR, "--script", DOOR_SCRIPT],
        &["graph", DOOR],
        &["export", "--xml", DOOR],
    ] {
        let args = [command, &["--tree", "Nope"]].concat();
        let output = btc(&args, "", true);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(stderr(&output).contains("`Nope`"), "{args:?}");
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn a_file_without_trees_is_exit_2_where_a_tree_is_needed() {
    let no_trees = "leaves L { action a }\n";
    for args in [
        &["run", "-", "--script", DOOR_SCRIPT][..],
        &["graph", "-"],
        &["export", "--xml", "-"],
    ] {
        let output = btc(args, no_trees, true);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(output.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn graph_export_and_run_read_standard_input() {
    let door = std::fs::read_to_string(format!("{}/{DOOR}", env!("CARGO_MANIFEST_DIR")))
        .expect("the door fixture");
    for args in [
        &["graph", "-"][..],
        &["export", "--xml", "-"],
        &["run", "-", "--script", DOOR_SCRIPT, "--ticks", "1"],
    ] {
        let output = btc(args, &door, true);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{args:?}: {}",
            stderr(&output)
        );
        assert!(
            String::from_utf8_lossy(&output.stdout).contains("Enter"),
            "{args:?}"
        );
    }
}

#[test]
fn run_cannot_read_both_inputs_from_standard_input() {
    let output = btc(&["run", "-", "--script", "-"], "", true);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        stderr(&output),
        "error: FILE and --script cannot both be `-` (standard input)\n"
    );
}

#[test]
fn fmt_gives_2_for_an_unreadable_file_over_1_for_one_that_would_change() {
    let output = btc(&["fmt", "--check", "-", MISSING], "tree T{a}", true);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert_eq!(String::from_utf8_lossy(&output.stdout), "<stdin>\n");
    let output = btc(&["fmt", "--check", "-"], "tree T{a}", true);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
}

#[cfg(target_os = "linux")]
#[test]
fn fmt_gives_2_when_its_output_cannot_be_written() {
    // Every write to `/dev/full` fails with "No space left on device".
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full opens");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_btc"))
        .args(["fmt", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(full)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("btc runs");
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().expect("stdin");
        stdin.write_all(b"tree T { a }").expect("written");
    }
    let output = child.wait_with_output().expect("btc ends");
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert!(
        stderr(&output).starts_with("btc: cannot write `<stdout>`: No space left on device"),
        "{}",
        stderr(&output)
    );
}
