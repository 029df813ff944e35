//! Properties against the interpreter: every counterexample, replayed as a `btc run`
//! script, shows the violation; every property that holds is not violated by any run
//! of the interpreter over every path up to a depth, on random trees.

use super::tests::{PICK_AND_PLACE, Rng, program, random_node};
use super::verify::{Counterexample, Verdict, verify};
use super::*;
use crate::interpret::{
    Interpreter, LeafCall, Leaves, Script, Status, TickRecord, Ticks, run_script,
};

/// What a property looks at in a run: the leaves ticked, with results, and halted.
#[derive(Debug, Clone)]
enum Check {
    /// `leaf requires` each `(negated, condition)`; names compared as call texts, a
    /// bare name standing for every call of that leaf.
    Requires(String, Vec<(bool, String)>),
    /// `exclusive` of these call texts.
    Exclusive(Vec<String>),
}

fn named(pattern: &str, text: &str) -> bool {
    pattern == text || (!pattern.contains('(') && text.split('(').next() == Some(pattern))
}

impl Check {
    /// Whether this tick (what it ticked, in order) violates a `requires`.
    fn tick_violates(&self, ticked: &[(String, Status)]) -> bool {
        let Check::Requires(leaf, conditions) = self else {
            return false;
        };
        let mut seen = vec![false; conditions.len()];
        for (text, status) in ticked {
            if named(leaf, text) && !seen.iter().all(|&s| s) {
                return true;
            }
            for (j, (negated, condition)) in conditions.iter().enumerate() {
                let wanted = if *negated {
                    Status::Failure
                } else {
                    Status::Success
                };
                if *status == wanted && named(condition, text) {
                    seen[j] = true;
                }
            }
        }
        false
    }

    /// Whether the Running actions after a tick violate an `exclusive`.
    fn running_violates(&self, running: &[String]) -> bool {
        let Check::Exclusive(uses) = self else {
            return false;
        };
        uses.iter()
            .filter(|u| running.iter().any(|r| named(u, r)))
            .count()
            >= 2
    }

    fn text(&self) -> String {
        match self {
            Check::Requires(leaf, conditions) => {
                let literals: Vec<String> = conditions
                    .iter()
                    .map(|(n, c)| format!("{}{c}", if *n { "!" } else { "" }))
                    .collect();
                format!("{leaf} requires {}", literals.join(", "))
            }
            Check::Exclusive(uses) => format!("exclusive {}", uses.join(", ")),
        }
    }
}

/// The Running actions after each record, from what was ticked and halted.
fn running_after(records: &[TickRecord]) -> Vec<Vec<String>> {
    let mut running: Vec<String> = Vec::new();
    records
        .iter()
        .map(|record| {
            for (text, status) in &record.ticked {
                running.retain(|r| r != text);
                if *status == Status::Running {
                    running.push(text.clone());
                }
            }
            for text in &record.halted {
                running.retain(|r| r != text);
            }
            running.clone()
        })
        .collect()
}

/// Replays the counterexample through `btc run`'s path (script text, parse, run) and
/// asserts that its last tick shows the violation.
fn assert_replays(program: &Program, tree: &str, counterexample: &Counterexample, check: &Check) {
    let script = Script::parse(&counterexample.script_json()).expect("a valid script");
    let ticks = counterexample.ticks.len();
    let records = run_script(program, tree, &script, Ticks::Exactly(ticks)).expect("it runs");
    let last = records.last().expect("one tick at least");
    let shown = match check {
        Check::Requires(..) => check.tick_violates(&last.ticked),
        Check::Exclusive(..) => check.running_violates(running_after(&records).last().unwrap()),
    };
    assert!(
        shown,
        "{}: the replay does not show it: {records:?}",
        check.text()
    );
}

#[test]
fn the_paper_properties() {
    let source = format!(
        "{PICK_AND_PLACE}
         assert PickAndPlace {{
             place_object requires !object_placed
             pick_object requires !object_picked
             place_object requires object_close
             exclusive pick_object, place_object
         }}"
    );
    let program = program(&source);
    let report = verify(&program, 0, Limits::default()).unwrap();
    let holds: Vec<bool> = report.verdicts.iter().map(Verdict::holds).collect();
    assert_eq!(holds, [true, true, false, true]);
    let counterexample = report.verdicts[2].counterexample.as_ref().unwrap();
    // One tick: approach_object succeeds, and the sequence goes on without asking again.
    assert_eq!(counterexample.ticks.len(), 1);
    let check = Check::Requires("place_object".into(), vec![(false, "object_close".into())]);
    assert_replays(&program, "PickAndPlace", counterexample, &check);
    assert!(report.unreachable().is_empty());
}

#[test]
fn an_exclusive_counterexample_leads_to_the_state() {
    let program = program(
        "leaves L { condition c action a action b }
         tree T { parallel(2) { a b } }
         assert T { exclusive a, b }",
    );
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    let check = Check::Exclusive(vec!["a".into(), "b".into()]);
    assert_replays(&program, "T", counterexample, &check);
}

const PICK_AND_PLACE_EFFECTS: &str = "leaves M {
    condition object_close condition object_picked condition object_placed
    action approach_object ensures object_close
    action pick_object ensures object_picked
    action place_object ensures object_placed
}
tree PickAndPlace { sequence {
    fallback { object_close approach_object }
    fallback { object_picked pick_object }
    fallback { object_placed place_object }
} }
assert PickAndPlace { converges }";

#[test]
fn the_paper_tree_converges_with_its_effects() {
    let program = program(PICK_AND_PLACE_EFFECTS);
    let report = verify(&program, 0, Limits::default()).unwrap();
    assert!(report.all_hold(), "{:?}", report.verdicts);
}

#[test]
fn a_tree_that_cannot_restore_its_condition_does_not_converge() {
    // Nothing makes object_close true again: from a world where it is false, the
    // sequence fails.
    let source =
        PICK_AND_PLACE_EFFECTS.replace("fallback { object_close approach_object }", "object_close");
    let program = program(&source);
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    let worlds = counterexample.worlds.as_ref().expect("worlds");
    assert_eq!(worlds.len(), counterexample.ticks.len());
    let script = Script::parse(&counterexample.script_json()).unwrap();
    let records = run_script(
        &program,
        "PickAndPlace",
        &script,
        Ticks::Exactly(counterexample.ticks.len()),
    )
    .unwrap();
    assert_eq!(
        records.last().unwrap().status,
        Status::Failure,
        "{records:?}"
    );
    // The world the last tick began with has object_close false, as the run shows.
    let last = worlds.last().unwrap();
    assert!(
        last.contains(&("object_close".to_owned(), false)),
        "{last:?}"
    );
}

#[test]
fn a_tree_that_loops_does_not_converge() {
    // `wait` never makes `ready` true: the tree runs it for ever.
    let program = program(
        "leaves L { condition ready condition done action wait action work ensures done }
         tree T { sequence { fallback { ready wait } fallback { done work } } }
         assert T { converges }",
    );
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    let script = Script::parse(&counterexample.script_json()).unwrap();
    let records = run_script(
        &program,
        "T",
        &script,
        Ticks::Exactly(counterexample.ticks.len()),
    )
    .unwrap();
    assert!(
        records.iter().all(|r| r.status != Status::Success),
        "{records:?}"
    );
}

// ---- against the brute force ----

/// Leaves that follow a list of choices and record every tick's results and halts.
#[derive(Default)]
struct Recorder {
    choices: Vec<usize>,
    arities: Vec<usize>,
    at: usize,
    ticked: Vec<(String, Status)>,
    halted: Vec<String>,
}

impl Recorder {
    fn choose(&mut self, arity: usize) -> usize {
        if self.at == self.choices.len() {
            self.choices.push(0);
            self.arities.push(arity);
        }
        self.at += 1;
        self.choices[self.at - 1]
    }
}

impl Leaves for Recorder {
    fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
        let holds = self.choose(2) == 0;
        self.ticked.push((leaf.text(), Status::from_bool(holds)));
        holds
    }

    fn action(&mut self, leaf: LeafCall<'_>) -> Status {
        let status = [Status::Success, Status::Failure, Status::Running][self.choose(3)];
        self.ticked.push((leaf.text(), status));
        status
    }

    fn halt(&mut self, leaf: LeafCall<'_>) {
        self.halted.push(leaf.text());
    }
}

/// Whether some run of at most `ticks` ticks violates `check`, trying every path.
fn brute_force_violates(program: &Program, ticks: usize, check: &Check) -> bool {
    let mut leaves = Recorder::default();
    loop {
        leaves.at = 0;
        let mut interpreter = Interpreter::new(program, 0);
        let mut records = Vec::new();
        for tick in 1..=ticks {
            let status = interpreter.tick(&mut leaves);
            records.push(TickRecord {
                tick,
                status,
                ticked: std::mem::take(&mut leaves.ticked),
                halted: std::mem::take(&mut leaves.halted),
                started: Vec::new(),
                nodes: None,
            });
        }
        let running = running_after(&records);
        if records.iter().zip(&running).any(|(record, running)| {
            check.tick_violates(&record.ticked) || check.running_violates(running)
        }) {
            return true;
        }
        leaves.choices.truncate(leaves.at);
        leaves.arities.truncate(leaves.at);
        // The next list of choices in counting order.
        loop {
            match (leaves.choices.last_mut(), leaves.arities.last()) {
                (Some(choice), Some(&arity)) if *choice + 1 < arity => {
                    *choice += 1;
                    break;
                }
                (Some(_), _) => {
                    leaves.choices.pop();
                    leaves.arities.pop();
                }
                _ => return false,
            }
        }
    }
}

#[test]
fn verdicts_agree_with_the_interpreter_over_every_path() {
    let mut rng = Rng(0x0005_EED0_F0C0_0012);
    let (mut refuted, mut held) = (0, 0);
    for case in 0..200 {
        let mut body = String::new();
        random_node(&mut rng, 0, &mut body);
        let words: Vec<&str> = ["c0", "c1", "a0", "a1", "a2", "set(1)", "set(2)"]
            .into_iter()
            .filter(|w| body.contains(w))
            .collect();
        let actions: Vec<&str> = words
            .iter()
            .copied()
            .filter(|w| !w.starts_with('c'))
            .collect();
        let conditions: Vec<&str> = words
            .iter()
            .copied()
            .filter(|w| w.starts_with('c'))
            .collect();
        let mut checks = Vec::new();
        if let (Some(&leaf), false) = (actions.first(), conditions.is_empty()) {
            let literals = (0..1 + rng.below(2))
                .map(|_| {
                    (
                        rng.below(2) == 0,
                        conditions[rng.below(conditions.len())].to_owned(),
                    )
                })
                .collect();
            checks.push(Check::Requires(leaf.to_owned(), literals));
        }
        if actions.len() >= 2 {
            checks.push(Check::Exclusive(vec![actions[0].into(), actions[1].into()]));
        }
        if checks.is_empty() {
            continue;
        }
        let properties: Vec<String> = checks.iter().map(Check::text).collect();
        let source = format!(
            "leaves L {{ condition c0 condition c1 action a0 action a1 action a2 action set(x: u8) }}
             tree T {{ {body} }}
             assert T {{ {} }}",
            properties.join("\n")
        );
        let program = program(&source);
        let report = verify(&program, 0, Limits::default()).unwrap();
        let paths_per_tick = report.exploration.stats().paths.to_u128().unwrap();
        for (verdict, check) in report.verdicts.iter().zip(&checks) {
            match &verdict.counterexample {
                Some(counterexample) => {
                    assert_replays(&program, "T", counterexample, check);
                    refuted += 1;
                }
                None => {
                    // No run of up to three ticks violates it, when there are few enough.
                    if paths_per_tick < 40 {
                        assert!(
                            !brute_force_violates(&program, 3, check),
                            "case {case}: `{}` holds, but a run violates it: {body}",
                            check.text()
                        );
                        held += 1;
                    }
                }
            }
        }
    }
    assert!(refuted > 30 && held > 30, "refuted {refuted}, held {held}");
}
