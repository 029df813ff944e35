//! Properties against the interpreter: every counterexample, replayed as a `btc run`
//! script, shows the violation; every property that holds is not violated by any run
//! of the interpreter over every path up to a depth, on random trees.

use std::time::Duration;

use super::tests::{JUMP, PICK_AND_PLACE, RANDOM_LEAVES, Rng, program, random_node};
use super::verify::{Counterexample, Verdict, verify};
use super::*;
use crate::interpret::{
    Interpreter, LeafCall, Leaves, Script, ScriptedLeaves, Status, Ticks, run_script,
};

/// What a property looks at in a run: the leaves ticked, with results, and halted.
#[derive(Debug, Clone)]
enum Check {
    /// `leaf requires` each `(negated, condition)`; names compared as call texts, a
    /// bare name standing for every call of that leaf.
    Requires(String, Vec<(bool, String)>),
    /// `exclusive` of these call texts.
    Exclusive(Vec<String>),
    /// Every one of these: a property naming tree parameters, one check per instance.
    All(Vec<Check>),
}

fn named(pattern: &str, text: &str) -> bool {
    pattern == text || (!pattern.contains('(') && text.split('(').next() == Some(pattern))
}

impl Check {
    /// Whether this tick (what it ticked, in order) violates a `requires`.
    fn tick_violates(&self, ticked: &[(String, Status)]) -> bool {
        if let Check::All(checks) = self {
            return checks.iter().any(|check| check.tick_violates(ticked));
        }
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
        if let Check::All(checks) = self {
            return checks.iter().any(|check| check.running_violates(running));
        }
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
            Check::All(checks) => checks
                .iter()
                .map(Check::text)
                .collect::<Vec<_>>()
                .join(" and "),
        }
    }
}

/// Watches which leaf uses are Running, each use apart (two uses of one leaf can be
/// Running at once), by its node.
struct RunningUses<'p> {
    program: &'p Program,
    running: Vec<(usize, String)>,
}

impl<'p> RunningUses<'p> {
    fn new(program: &'p Program) -> Self {
        RunningUses {
            program,
            running: Vec::new(),
        }
    }

    fn texts(&self) -> Vec<String> {
        self.running.iter().map(|(_, text)| text.clone()).collect()
    }
}

impl crate::interpret::Observer for RunningUses<'_> {
    fn exit(&mut self, node: &crate::ir::Node, _: usize, status: Status) {
        if let crate::ir::Node::Leaf { .. } = node {
            let at = std::ptr::from_ref(node) as usize;
            self.running.retain(|(n, _)| *n != at);
            if status == Status::Running {
                let text = crate::interpret::node_label(self.program, node);
                self.running.push((at, text));
            }
        }
    }

    fn halted(&mut self, node: &crate::ir::Node, _: usize) {
        let at = std::ptr::from_ref(node) as usize;
        self.running.retain(|(n, _)| *n != at);
    }
}

/// Replays the counterexample through `btc run`'s path (script text, parse, run) and
/// asserts that its last tick shows the violation.
fn assert_replays(program: &Program, tree: &str, counterexample: &Counterexample, check: &Check) {
    let script = Script::parse(&counterexample.script_json()).expect("a valid script");
    let ticks = counterexample.ticks.len();
    let records = run_script(program, tree, &script, Ticks::Exactly(ticks)).expect("it runs");
    let last = records.last().expect("one tick at least");
    let shown = check.tick_violates(&last.ticked) || {
        // The same script again, watching each use.
        let index = program
            .trees
            .iter()
            .position(|t| t.name.name == tree)
            .expect("the tree exists");
        let mut leaves = ScriptedLeaves::new(program, index, &script).expect("a valid script");
        let mut interpreter = Interpreter::new(program, index);
        let mut running = RunningUses::new(program);
        for _ in 0..ticks {
            interpreter.tick_with(&mut leaves, &mut running);
        }
        check.running_violates(&running.texts())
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

#[test]
fn a_counterexample_through_an_expired_timeout_gives_the_clock() {
    // `b` is ticked only once the timeout has expired: force_success makes `a` end in
    // Success, so the fallback goes on to `b` only on the timeout's Failure (and to `c`
    // only after that, so `c` is never seen before `b`).
    let program = program(
        "leaves L { clock now condition c action a action b }
         tree T { fallback { timeout(2s) force_success a  b  c } }
         assert T { b requires c }",
    );
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    assert!(counterexample.realisable);
    // Tick 1 starts `a` (Running) and the deadline; tick 2, two seconds on, expires it.
    assert_eq!(
        counterexample.script_json(),
        r#"{"a": ["R"], "b": ["S"], "c": ["F"], "now": ["0ms", "2s"]}"#
    );
    let check = Check::Requires("b".into(), vec![(false, "c".into())]);
    assert_replays(&program, "T", counterexample, &check);
}

#[test]
fn deadlines_in_an_order_no_clock_gives_are_said_so() {
    // `a` runs only once the delay has passed, two seconds after the start, inside a
    // timeout of one second that has not expired: the abstraction of deadlines has that
    // path, no clock has.
    let program = program(
        "leaves L { clock now condition c action a }
         tree T { fallback { c timeout(1s) delay(2s) a } }
         assert T { a requires c }",
    );
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    assert!(!counterexample.realisable);
    assert!(
        counterexample
            .to_json()
            .ends_with(r#""ticks": 2, "realisable": false}"#),
        "{}",
        counterexample.to_json()
    );
    let proofs = super::verify::prove(&program);
    assert!(
        proofs[0]
            .help
            .as_deref()
            .is_some_and(|h| h.contains("no clock gives")),
        "{proofs:?}"
    );
}

#[test]
fn a_parallel_star_does_each_action_once() {
    // `a` and `b` at once, each once: after `a` succeeded it is not ticked again while `b`
    // runs, so `a` cannot be Running beside `b` after `a` finished; with `parallel` it can.
    let holds = program(
        "leaves L { condition c action a action b }
         tree T { sequence { parallel*(2) { a b } c } }
         assert T { a requires !c }",
    );
    let report = verify(&holds, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    let check = Check::Requires("a".into(), vec![(true, "c".into())]);
    assert_replays(&holds, "T", counterexample, &check);
    // Counted runs of `a` over two ticks: the explorer's transitions into states where a
    // kept Success sits beside Running `b` never tick `a` again.
    let exploration = &report.exploration;
    let kept = exploration
        .states
        .iter()
        .position(|s| s.name == "b")
        .expect("b Running with a kept");
    let a = exploration
        .flat
        .uses
        .iter()
        .position(|u| u.text == "a")
        .unwrap();
    for transition in exploration.transitions.iter().filter(|t| t.from == kept) {
        let paths = transition.guard.paths_upto(64).unwrap();
        assert!(
            paths
                .iter()
                .flatten()
                .all(|lit| !matches!(lit, Lit::Leaf { use_, .. } if *use_ == a)),
            "{paths:?}"
        );
    }
}

const PICK_AND_PLACE_TIMED: &str = "leaves M {
    clock now
    condition object_close condition object_picked condition object_placed
    action approach_object ensures object_close
    action pick_object ensures object_picked
    action place_object ensures object_placed
}
tree PickAndPlace { sequence {
    fallback { object_close timeout(30s) approach_object }
    fallback { object_picked delay(1s) pick_object }
    fallback { object_placed place_object }
} }
assert PickAndPlace { converges }";

#[test]
fn timeouts_that_never_expire_and_delays_that_pass_converge() {
    let program = program(PICK_AND_PLACE_TIMED);
    let report = verify(&program, 0, Limits::default()).unwrap();
    assert!(report.all_hold(), "{:?}", report.verdicts);
    // Without the effect of picking, the tree waits and picks for ever: the
    // counterexample's clock lets the delay pass on the tick after it started.
    let source = PICK_AND_PLACE_TIMED.replace(
        "action pick_object ensures object_picked",
        "action pick_object",
    );
    let program = super::tests::program(&source);
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    assert!(counterexample.realisable);
    let script = Script::parse(&counterexample.script_json()).unwrap();
    let records = run_script(
        &program,
        "PickAndPlace",
        &script,
        Ticks::Exactly(counterexample.ticks.len()),
    )
    .unwrap();
    assert!(
        records.iter().all(|r| r.status != Status::Success),
        "{records:?}"
    );
    assert!(
        records
            .iter()
            .any(|r| r.ticked.iter().any(|(t, _)| t == "pick_object")),
        "the delay passes: {records:?}"
    );
}

#[test]
fn parallel_star_does_each_once_and_converges_where_parallel_does_not() {
    let source = |parallel: &str| {
        format!(
            "leaves L {{ clock now condition open action open_door ensures open action beep ensures open }}
             tree Both {{ {parallel}(2) {{ timeout(5s) open_door delay(1s) beep }} }}
             assert Both {{ converges }}"
        )
    };
    let program = super::tests::program(&source("parallel*"));
    let report = verify(&program, 0, Limits::default()).unwrap();
    assert!(report.all_hold(), "{:?}", report.verdicts);
    // Without memory a finished child starts again, and the two can take turns for ever.
    let program = super::tests::program(&source("parallel"));
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    assert!(counterexample.realisable);
    let script = Script::parse(&counterexample.script_json()).unwrap();
    let records = run_script(
        &program,
        "Both",
        &script,
        Ticks::Exactly(counterexample.ticks.len()),
    )
    .unwrap();
    assert!(
        records.iter().all(|r| r.status == Status::Running),
        "{records:?}"
    );
}

// ---- against the brute force ----

/// Leaves that follow a list of choices and record every tick's results.
#[derive(Default)]
struct Recorder {
    choices: Vec<usize>,
    arities: Vec<usize>,
    at: usize,
    ticked: Vec<(String, Status)>,
    clock: Duration,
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

    /// Stands still or jumps past every deadline.
    fn now(&mut self) -> Duration {
        if self.choose(2) == 1 {
            self.clock += JUMP;
        }
        self.clock
    }
}

/// Whether some run of at most `ticks` ticks violates `check`, trying every path.
fn brute_force_violates(program: &Program, ticks: usize, check: &Check) -> bool {
    let mut leaves = Recorder::default();
    loop {
        leaves.at = 0;
        leaves.clock = Duration::ZERO;
        let mut interpreter = Interpreter::new(program, 0);
        let mut running = RunningUses::new(program);
        for _ in 1..=ticks {
            interpreter.tick_with(&mut leaves, &mut running);
            let ticked = std::mem::take(&mut leaves.ticked);
            if check.tick_violates(&ticked) || check.running_violates(&running.texts()) {
                return true;
            }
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
    let (mut refuted, mut held, mut timed) = (0, 0, 0);
    for case in 0..300 {
        let mut body = String::new();
        // One timing node at most: then the explorer's paths are the runs of a clock
        // that stands or jumps, and every counterexample has a clock that replays it.
        random_node(&mut rng, 0, &mut body, &mut 1);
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
            "{RANDOM_LEAVES}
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
                    assert!(counterexample.realisable, "case {case}: {body}");
                    assert_replays(&program, "T", counterexample, check);
                    refuted += 1;
                    timed += usize::from(counterexample.clock.is_some());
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
    assert!(
        refuted > 30 && held > 30 && timed > 10,
        "refuted {refuted}, held {held}, {timed} of the refuted with a clock"
    );
}

/// A random node of at most depth 2 below `depth` over `words`, without timing nodes.
fn random_words_node(rng: &mut Rng, depth: usize, words: &[&str], out: &mut String) {
    if depth >= 2 || rng.below(3) == 0 {
        out.push_str(words[rng.below(words.len())]);
        return;
    }
    match rng.below(6) {
        0..=2 => {
            let keyword = ["sequence", "fallback", "sequence*", "fallback*"][rng.below(4)];
            out.push_str(keyword);
            out.push_str(" {");
            for _ in 0..1 + rng.below(3) {
                out.push(' ');
                random_words_node(rng, depth + 1, words, out);
            }
            out.push_str(" }");
        }
        3 => {
            let children = 1 + rng.below(2);
            let star = if rng.below(2) == 0 { "" } else { "*" };
            out.push_str(&format!("parallel{star}({}) {{", 1 + rng.below(children)));
            for _ in 0..children {
                out.push(' ');
                random_words_node(rng, depth + 1, words, out);
            }
            out.push_str(" }");
        }
        4 => {
            out.push_str(["invert ", "force_success ", "retry(2) "][rng.below(3)]);
            random_words_node(rng, depth + 1, words, out);
        }
        _ => {
            out.push_str("repeat(2) ");
            random_words_node(rng, depth + 1, words, out);
        }
    }
}

#[test]
fn properties_naming_tree_parameters_agree_with_the_interpreter_over_every_path() {
    // `S(x)` and `R(y)` (which uses `S(y)`) are used with different arguments, and the
    // tree uses some leaves with arguments of its own. `a(x) requires c(x)` is, for each
    // value `v` that some instance of `S` gives `x`, `a(v) requires c(v)`: the brute force
    // checks each of those on every path of up to three ticks.
    let mut rng = Rng(0x0009_A8A1_1E7E_0018);
    let (mut refuted, mut held) = (0, 0);
    for case in 0..800 {
        let mut s = String::new();
        random_words_node(
            &mut rng,
            0,
            &["c(x)", "a(x)", "b(x)", "d", "c(1)", "a(x)", "c(x)"],
            &mut s,
        );
        let mut r = String::new();
        random_words_node(&mut rng, 1, &["d", "b(y)", "c(y)"], &mut r);
        let r = format!("{} {{ {r} S(y) }}", ["sequence", "fallback"][rng.below(2)]);
        let mut t = String::new();
        random_words_node(
            &mut rng,
            0,
            &["S(1)", "S(2)", "R(2)", "R(1)", "S(1)", "c(1)", "a(2)", "d"],
            &mut t,
        );
        let values: Vec<u8> = [1, 2]
            .into_iter()
            .filter(|v| t.contains(&format!("S({v})")) || t.contains(&format!("R({v})")))
            .collect();
        let (Some(&first), true) = (values.first(), s.contains("a(x)")) else {
            continue;
        };
        let each = |f: &dyn Fn(u8) -> Check| Check::All(values.iter().map(|&v| f(v)).collect());
        let mut properties: Vec<(String, Check)> = Vec::new();
        if s.contains("c(x)") {
            let negated = rng.below(2) == 0;
            let bang = if negated { "!" } else { "" };
            properties.push((
                format!("a(x) requires {bang}c(x)"),
                each(&|v| Check::Requires(format!("a({v})"), vec![(negated, format!("c({v})"))])),
            ));
            // The same property for one instance, named as the runs name its uses.
            properties.push((
                format!("a({first}) requires {bang}c({first})"),
                Check::Requires(
                    format!("a({first})"),
                    vec![(negated, format!("c({first})"))],
                ),
            ));
        }
        if s.contains("b(x)") {
            properties.push((
                "exclusive a(x), b(x)".to_owned(),
                each(&|v| Check::Exclusive(vec![format!("a({v})"), format!("b({v})")])),
            ));
        }
        if properties.is_empty() {
            continue;
        }
        let asserts: Vec<&str> = properties.iter().map(|(text, _)| text.as_str()).collect();
        let source = format!(
            "leaves P {{ condition c(x: u8) condition d action a(x: u8) action b(x: u8) }}
             tree T {{ {t} }}
             tree S(x: u8) {{ {s} }}
             tree R(y: u8) {{ {r} }}
             assert T {{ {} }}",
            asserts.join("\n")
        );
        let program = program(&source);
        let report = verify(&program, 0, Limits::default()).unwrap();
        let paths_per_tick = report.exploration.stats().paths.to_u128().unwrap();
        for (verdict, (text, check)) in report.verdicts.iter().zip(&properties) {
            assert_eq!(verdict.property, *text);
            match &verdict.counterexample {
                Some(counterexample) => {
                    assert_replays(&program, "T", counterexample, check);
                    refuted += 1;
                }
                None if paths_per_tick < 60 => {
                    assert!(
                        !brute_force_violates(&program, 3, check),
                        "case {case}: `{text}` holds, but a run violates it:\n{source}"
                    );
                    held += 1;
                }
                None => {}
            }
        }
    }
    assert!(refuted > 30 && held > 30, "refuted {refuted}, held {held}");
}

#[test]
fn a_counterexample_whose_deadline_is_past_duration_max_replays() {
    // The delay passes at 1.5 s, where the timeout starts `a`; it expires only at
    // 1.5 s + u64::MAX s, past `Duration::MAX`, where the interpreter's deadline stops.
    let program = program(
        "leaves L { clock now condition c action a action b }
         tree T { fallback { delay(1500ms) timeout(18446744073709551615s) force_success a  b  c } }
         assert T { b requires c }",
    );
    let report = verify(&program, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    let (_, times) = counterexample.clock.as_ref().expect("a clock");
    assert_eq!(times.last(), Some(&Duration::MAX), "{times:?}");
    let check = Check::Requires("b".into(), vec![(false, "c".into())]);
    assert_replays(&program, "T", counterexample, &check);
}
