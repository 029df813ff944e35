//! The JSON-lines trace has one format and two writers: `bt_runtime::trace::JsonLinesTrace`
//! for generated trees and `btc run --json` (the interpreter's `TickRecord::to_json`).
//! Both run one tree against one script here and must write the same lines, `"nodes"`
//! included.

use std::collections::HashMap;

use bt_runtime::Status;
use bt_runtime::trace::{JsonLinesTrace, tick_traced};

bt_runtime::bt! {
    leaves Robot {
        condition ready
        condition near(place: u8)
        action go(place: u8)
        action grip
        action beep
    }
    tree Main {
        sequence {
            fallback { near(1) go(1) }
            parallel(1) { retry(2) grip beep }
            fallback* { invert ready Tail }
        }
    }
    tree Tail { sequence { go(2) beep } }
}

/// The script, as the interpreter reads it and as the generated tree's leaves answer.
const SCRIPT: &[(&str, &str)] = &[
    ("ready", "SFSFFSFS"),
    ("near(1)", "FFSSFSSS"),
    ("go(1)", "RS"),
    ("go(2)", "RRSFS"),
    ("grip", "FRRSFRS"),
    ("beep", "RRSRSRRSS"),
];

const TICKS: usize = 8;

/// Leaves answering from [`SCRIPT`], the last answer repeating, as the interpreter's do.
struct Scripted(HashMap<&'static str, (Vec<Status>, usize)>);

impl Scripted {
    fn new() -> Self {
        Scripted(
            SCRIPT
                .iter()
                .map(|(key, letters)| {
                    let statuses = letters
                        .chars()
                        .map(|c| match c {
                            'S' => Status::Success,
                            'F' => Status::Failure,
                            _ => Status::Running,
                        })
                        .collect();
                    (*key, (statuses, 0))
                })
                .collect(),
        )
    }

    fn next(&mut self, key: &str) -> Status {
        let (statuses, at) = self.0.get_mut(key).expect("every use is scripted");
        let status = statuses[(*at).min(statuses.len() - 1)];
        *at += 1;
        status
    }
}

impl Robot for Scripted {
    fn ready(&mut self) -> bool {
        self.next("ready") == Status::Success
    }
    fn near(&mut self, place: u8) -> bool {
        self.next(&format!("near({place})")) == Status::Success
    }
    fn go(&mut self, place: u8) -> Status {
        self.next(&format!("go({place})"))
    }
    fn grip(&mut self) -> Status {
        self.next("grip")
    }
    fn beep(&mut self) -> Status {
        self.next("beep")
    }
}

const SOURCE: &str = "
    leaves Robot {
        condition ready
        condition near(place: u8)
        action go(place: u8)
        action grip
        action beep
    }
    tree Main {
        sequence {
            fallback { near(1) go(1) }
            parallel(1) { retry(2) grip beep }
            fallback* { invert ready Tail }
        }
    }
    tree Tail { sequence { go(2) beep } }
";

#[test]
fn both_writers_write_the_same_lines() {
    let mut tree = Main::new();
    let mut leaves = Scripted::new();
    let mut trace = JsonLinesTrace::new(Vec::new());
    for _ in 0..TICKS {
        tick_traced(&mut tree, &mut leaves, &mut trace).unwrap();
    }
    let generated = String::from_utf8(trace.into_inner()).unwrap();

    let program = bt_dsl::compile(SOURCE)
        .program
        .expect("the source compiles");
    let json: Vec<String> = SCRIPT
        .iter()
        .map(|(key, letters)| {
            let list: Vec<String> = letters.chars().map(|c| format!("\"{c}\"")).collect();
            format!("\"{key}\": [{}]", list.join(", "))
        })
        .collect();
    let script = bt_dsl::interpret::Script::parse(&format!("{{{}}}", json.join(", "))).unwrap();
    let records = bt_dsl::interpret::run_script(
        &program,
        "Main",
        &script,
        bt_dsl::interpret::Ticks::Exactly(TICKS),
    )
    .unwrap();
    let interpreted: String = records.iter().map(|r| r.to_json() + "\n").collect();

    assert_eq!(generated, interpreted);
    // The trace is not trivial: halts, starts, nodes not ticked, every status, a subtree use.
    let nodes: Vec<&str> = generated
        .lines()
        .map(|l| l.split_once("\"nodes\":").expect("a nodes field").1)
        .collect();
    assert!(generated.contains("\"halted\":[\"") && nodes.iter().any(|n| n.contains('H')));
    assert!(generated.contains("\"started\":[\"go(2)\"]"));
    for letter in ['S', 'F', 'R', '-'] {
        assert!(
            nodes.iter().any(|n| n.contains(letter)),
            "no `{letter}` in nodes"
        );
    }
    assert_eq!(generated.lines().count(), TICKS);
}

/// The pick-and-place trace the viewer's browser test opens
/// (`examples/trees/pick_and_place.jsonl`) is what the example prints with `--json`:
/// the page is tested on a real program's trace, and the file follows the format.
#[test]
fn the_committed_trace_is_what_the_example_prints() {
    // `cargo test` builds the examples before it runs the tests, next to `deps/`.
    let exe = std::env::current_exe().unwrap();
    let example = exe
        .parent()
        .and_then(|deps| deps.parent())
        .map(|profile| {
            profile
                .join("examples")
                .join(format!("pick_and_place{}", std::env::consts::EXE_SUFFIX))
        })
        .unwrap();
    assert!(
        example.is_file(),
        "{} is not built: run `cargo test -p bt-examples` (which builds the examples)",
        example.display()
    );
    let output = std::process::Command::new(&example)
        .arg("--json")
        .output()
        .unwrap();
    assert!(output.status.success());
    let printed = String::from_utf8(output.stdout).unwrap();
    let committed = include_str!("../trees/pick_and_place.jsonl");
    assert_eq!(
        printed, committed,
        "the trace format changed: regenerate the file with \
         `cargo run --example pick_and_place -- --json > examples/trees/pick_and_place.jsonl`"
    );
    assert!(
        printed
            .lines()
            .nth(3)
            .unwrap()
            .contains("\"halted\":[\"pick_object\"]")
    );
}
