//! The Rust testing API on a compiled file: the worked example of the language reference.

use bt_dsl::interpret::{Script, Status, Ticks, run_script};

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
