//! The Rust testing API on a compiled file: the worked example of the language reference.

use bt_dsl::interpret::{Script, ScriptErrorKind, Status, Ticks, run_script};

#[test]
fn the_worked_example_from_source() {
    let source = include_str!("fixtures/run/pick_and_place.bt");
    let program = bt_dsl::compile(source)
        .program
        .expect("the fixture compiles");
    let script =
        Script::parse(include_str!("fixtures/run/worked_example.json")).expect("the script parses");
    let records = run_script(
        &program,
        "PickAndPlace",
        &script,
        Ticks::UntilDone { max: 100 },
    )
    .expect("it fits");
    let table: Vec<(Vec<String>, Vec<String>, Status)> = records
        .iter()
        .map(|record| {
            let ticked = record
                .ticked
                .iter()
                .map(|(text, status)| format!("{text} → {}", status.letter()))
                .collect();
            (ticked, record.halted.clone(), record.status)
        })
        .collect();
    let row = |ticked: &[&str], halted: &[&str], status| {
        (
            ticked.iter().map(|s| s.to_string()).collect(),
            halted.iter().map(|s| s.to_string()).collect(),
            status,
        )
    };
    use Status::{Running as R, Success as S};
    assert_eq!(
        table,
        [
            row(&["object_close → F", "approach_object → R"], &[], R),
            row(
                &[
                    "object_close → F",
                    "approach_object → S",
                    "object_picked → F",
                    "pick_object → R"
                ],
                &[],
                R
            ),
            row(
                &["object_close → S", "object_picked → F", "pick_object → R"],
                &[],
                R
            ),
            row(
                &["object_close → F", "approach_object → R"],
                &["pick_object"],
                R
            ),
            row(
                &[
                    "object_close → F",
                    "approach_object → S",
                    "object_picked → F",
                    "pick_object → R"
                ],
                &[],
                R
            ),
            row(
                &[
                    "object_close → S",
                    "object_picked → F",
                    "pick_object → S",
                    "object_placed → F",
                    "place_object → R"
                ],
                &[],
                R
            ),
            row(
                &[
                    "object_close → S",
                    "object_picked → S",
                    "object_placed → F",
                    "place_object → S"
                ],
                &[],
                S
            ),
        ]
    );
}

/// A tree with a timeout and a delay, dry-run against a scripted clock: the clock is read
/// from the script, each start is recorded, and a missing or misplaced clock is an error.
#[test]
fn scripts_give_the_clock_and_records_name_the_starts() {
    let source = "leaves Dock { action approach state u32  action plug  clock now }
                  tree Charge { sequence* { timeout(1s) approach  delay(500ms) plug } }";
    let program = bt_dsl::compile(source).program.expect("it compiles");
    let run = |json: &str| {
        let script = Script::parse(json).expect("the script parses");
        run_script(&program, "Charge", &script, Ticks::Exactly(5))
    };
    // A step of 400 ms: ticks at 0, 400, 800, 1200 and 1600 ms.
    let records =
        run(r#"{"approach": ["R", "R", "S"], "plug": "S", "now": "400ms"}"#).expect("it fits");
    let lines: Vec<String> = records.iter().map(|r| r.to_json()).collect();
    assert_eq!(
        lines,
        [
            r#"{"tick":1,"status":"R","ticked":["approach"],"statuses":["R"],"halted":[],"started":["approach"],"nodes":"RRR--"}"#,
            r#"{"tick":2,"status":"R","ticked":["approach"],"statuses":["R"],"halted":[],"started":[],"nodes":"RRR--"}"#,
            // 800 ms: the timeout (deadline 1000 ms) has not expired; the delay starts.
            r#"{"tick":3,"status":"R","ticked":["approach"],"statuses":["S"],"halted":[],"started":[],"nodes":"RSSR-"}"#,
            // 1200 ms: the delay waits until 1300 ms.
            r#"{"tick":4,"status":"R","ticked":[],"statuses":[],"halted":[],"started":[],"nodes":"R--R-"}"#,
            r#"{"tick":5,"status":"S","ticked":["plug"],"statuses":["S"],"halted":[],"started":["plug"],"nodes":"S--SS"}"#,
        ]
    );
    // A list of times, the last repeating: the timeout expires at tick 2 and halts.
    let records = run(r#"{"approach": "R", "plug": "S", "now": ["0s", "1s"]}"#).expect("it fits");
    assert_eq!(records[1].status, Status::Failure);
    assert_eq!(records[1].halted, ["approach"]);
    assert_eq!(records[1].ticked, Vec::<(String, Status)>::new());
    assert_eq!(records[2].started, ["approach"]);

    let kinds = |json: &str| -> Vec<ScriptErrorKind> {
        run(json)
            .expect_err("the script does not fit")
            .iter()
            .map(|e| e.kind)
            .collect()
    };
    assert_eq!(
        kinds(r#"{"approach": "R", "plug": "S"}"#),
        [ScriptErrorKind::MissingClock]
    );
    assert_eq!(
        kinds(r#"{"approach": "R", "plug": "1s", "now": "S"}"#),
        [ScriptErrorKind::BadClock, ScriptErrorKind::BadClock]
    );
}

/// A clock time longer than a `Duration` is the script's E0141, at its position, for a
/// step and in a list, not a panic and not a wrapped-around time.
#[test]
fn a_clock_time_too_long_for_a_duration_is_an_error() {
    let too_long = "340282366920938463463374607431.999999999s";
    for json in [
        format!("{{\"approach\": \"R\",\n \"now\": \"{too_long}\"}}"),
        format!("{{\"approach\": \"R\",\n \"now\": [\"0s\", \"{too_long}\"]}}"),
    ] {
        let errors = Script::parse(&json).expect_err("the time does not fit");
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert_eq!(errors[0].kind, ScriptErrorKind::TooLong);
        let shown = errors[0].to_string();
        assert!(shown.starts_with("2:"), "{shown}");
        assert!(
            shown.contains(&format!(
                "`{too_long}` is too long for a `Duration` (E0141)"
            )),
            "{shown}"
        );
    }
}
