//! `Record` takes the scripts `btc run` takes: keys for one use as the trees write it
//! (`at(Place::ShelfA)`, as counterexamples print it), bare names, and the default `*`;
//! a key that names no use is an error, as it is for `btc run`.

use bt_runtime::Status;
use bt_runtime::testing::{Record, Scripted};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    ShelfA,
    Dock,
}

bt_runtime::bt! {
    leaves Warehouse {
        condition at(place: Place)
        action go(to: Place)
        action beep
    }
    tree GoTo(place: Place) {
        fallback { at(place) go(place) }
    }
    pub tree Mission {
        sequence { GoTo(Place::ShelfA) GoTo(Place::Dock) beep }
    }
}

/// The same program, for the interpreter behind `btc run`.
const SOURCE: &str = "
    leaves Warehouse {
        condition at(place: Place)
        action go(to: Place)
        action beep
    }
    tree GoTo(place: Place) {
        fallback { at(place) go(place) }
    }
    pub tree Mission {
        sequence { GoTo(Place::ShelfA) GoTo(Place::Dock) beep }
    }
";

/// One tick of `Mission` against `record`: the root's status and the leaves ticked.
fn tick(leaves: &mut Scripted<Record>, tree: &mut Mission) -> (Status, Vec<String>) {
    leaves.tick(tree)
}

#[test]
fn keys_for_one_use_as_written_come_before_the_name_and_the_default() {
    // A counterexample's keys, pasted: `at(Place::ShelfA)` fails, every other use
    // answers from `*`.
    let mut leaves = Scripted(
        Record::new()
            .returns("at(Place::ShelfA)", "F")
            .returns("go", "RS")
            .returns("*", "S"),
    );
    let mut tree = Mission::new();
    assert_eq!(
        tick(&mut leaves, &mut tree),
        (
            Status::Running,
            vec![
                "at(ShelfA) → F".to_owned(),
                "start go(ShelfA)".to_owned(),
                "go(ShelfA) → R".to_owned()
            ]
        )
    );
    assert_eq!(
        tick(&mut leaves, &mut tree),
        (
            Status::Success,
            vec![
                "at(ShelfA) → F".to_owned(),
                "go(ShelfA) → S".to_owned(),
                "at(Dock) → S".to_owned(),
                "start beep".to_owned(),
                "beep → S".to_owned()
            ]
        )
    );
}

#[test]
fn record_and_btc_run_answer_the_same_script_alike() {
    let keys = [
        ("at( Place :: Dock )", "F"),
        ("at", "F"),
        ("go(Place::Dock)", "RRS"),
        ("*", "S"),
    ];
    let mut record = Record::new();
    for (key, statuses) in keys {
        record = record.returns(key, statuses);
    }
    let mut leaves = Scripted(record);
    let mut tree = Mission::new();
    let mut generated = Vec::new();
    for _ in 0..4 {
        generated.push(tick(&mut leaves, &mut tree).0);
    }

    let program = bt_dsl::compile(SOURCE)
        .program
        .expect("the source compiles");
    let json: Vec<String> = keys
        .iter()
        .map(|(key, statuses)| {
            let list: Vec<String> = statuses.chars().map(|c| format!("\"{c}\"")).collect();
            format!("\"{key}\": [{}]", list.join(", "))
        })
        .collect();
    let script = bt_dsl::interpret::Script::parse(&format!("{{{}}}", json.join(", ")))
        .expect("a valid script");
    let records = bt_dsl::interpret::run_script(
        &program,
        "Mission",
        &script,
        bt_dsl::interpret::Ticks::Exactly(4),
    )
    .expect("the script fits the tree");
    let dry: Vec<Status> = records
        .iter()
        .map(|record| match record.status {
            bt_dsl::interpret::Status::Success => Status::Success,
            bt_dsl::interpret::Status::Failure => Status::Failure,
            bt_dsl::interpret::Status::Running => Status::Running,
        })
        .collect();
    assert_eq!(generated, dry);
    // go(Place::Dock) runs for two ticks before it succeeds: its key was used.
    assert_eq!(
        generated,
        [
            Status::Running,
            Status::Running,
            Status::Success,
            Status::Success
        ]
    );
}

#[test]
#[should_panic(
    expected = "the trees have no use `at(Place::Kitchen)`; the uses of `at` are: at(Place::ShelfA), at(Place::Dock)"
)]
fn a_key_for_no_use_is_an_error() {
    let mut leaves = Scripted(
        Record::new()
            .returns("at(Place::Kitchen)", "S")
            .returns("*", "S"),
    );
    tick(&mut leaves, &mut Mission::new());
}

#[test]
#[should_panic(expected = "the trees have no use `beep(1)`: `beep` takes no arguments")]
fn a_key_with_arguments_for_a_leaf_without_parameters_is_an_error() {
    let mut leaves = Scripted(Record::new().returns("beep(1)", "S").returns("*", "S"));
    let mut tree = Mission::new();
    for _ in 0..3 {
        tick(&mut leaves, &mut tree);
    }
}

#[test]
#[should_panic(expected = "`go Place` is not a leaf name")]
fn a_malformed_key_is_an_error() {
    let _ = Record::new().returns("go Place", "S");
}

#[test]
#[should_panic(expected = "`at( Place::Dock )` is given twice")]
fn a_key_given_twice_is_an_error() {
    let _ = Record::new()
        .returns("at(Place::Dock)", "S")
        .returns("at( Place::Dock )", "F");
}
