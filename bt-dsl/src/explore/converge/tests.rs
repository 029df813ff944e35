//! The symbolic convergence check against the enumerating one ([`super::oracle`]) on
//! random trees with effects, and its counterexamples replayed by the interpreter.

use super::super::tests::{Rng, program, random_node};
use super::super::verify::{Counterexample, verify};
use super::super::{Limits, explore};
use super::{MAX_WORLD_PAIRS, converges, oracle};
use crate::interpret::{Script, Status, Ticks, run_script};
use crate::ir::Program;

/// The counterexample, run as a `btc run` script: as many ticks as it says, none of them
/// a root Success, and a world for each.
fn assert_replays(program: &Program, counterexample: &Counterexample, case: &str) {
    let worlds = counterexample.worlds.as_ref().expect("worlds");
    assert_eq!(worlds.len(), counterexample.ticks.len(), "{case}");
    let script = Script::parse(&counterexample.script_json()).unwrap();
    let records = run_script(
        program,
        "T",
        &script,
        Ticks::Exactly(counterexample.ticks.len()),
    )
    .unwrap();
    assert_eq!(records.len(), counterexample.ticks.len(), "{case}");
    assert!(
        records.iter().all(|r| r.status != Status::Success),
        "{case}: {records:?}"
    );
}

/// The effects of the random leaves, one list per action, drawn from what the random
/// trees read.
fn random_effects(rng: &mut Rng) -> [String; 4] {
    let literals = ["c0", "!c0", "c1", "!c1", "at(1)", "!at(2)"];
    std::array::from_fn(|_| {
        let count = rng.below(3);
        let mut chosen: Vec<&str> = Vec::new();
        for _ in 0..count {
            let literal = literals[rng.below(literals.len())];
            let name = literal.trim_start_matches('!');
            if !chosen.iter().any(|c| c.trim_start_matches('!') == name) {
                chosen.push(literal);
            }
        }
        if chosen.is_empty() {
            String::new()
        } else {
            format!(" ensures {}", chosen.join(", "))
        }
    })
}

#[test]
fn the_symbolic_check_agrees_with_the_enumerating_one_on_random_trees() {
    let mut rng = Rng(0x00C0_4E26_E5EE_D001);
    let (mut held, mut failed, mut looped) = (0, 0, 0);
    for case in 0..400 {
        let mut body = String::new();
        random_node(&mut rng, 0, &mut body, &mut 2);
        let [e0, e1, e2, e3] = random_effects(&mut rng);
        // A parameterised subtree around the body, before or after it, in some cases.
        let body = match rng.below(3) {
            0 => format!("sequence {{ {body} Go(1) }}"),
            1 => format!("fallback {{ Go(2) {body} }}"),
            _ => body,
        };
        let source = format!(
            "leaves L {{ clock now condition c0 condition c1 condition at(x: u8)
                 action a0{e0} action a1{e1} action a2{e2}
                 action set(x: u8) ensures at(x){} }}
             tree T {{ {body} }}
             tree Go(p: u8) {{ fallback {{ at(p) sequence {{ set(p) a2 }} }} }}
             assert T {{ converges }}",
            e3.replacen(" ensures", ",", 1)
        );
        let program = program(&source);
        let exploration = explore(&program, 0, Limits::default()).unwrap();
        let expected = oracle::converges_by_worlds(&exploration).unwrap();
        let found = converges(&exploration, MAX_WORLD_PAIRS).unwrap();
        assert_eq!(
            found.is_none(),
            expected.is_none(),
            "case {case}: symbolic {found:?}, enumerating {expected:?}: {source}"
        );
        match (&found, &expected) {
            (None, _) => held += 1,
            (Some(found), Some(expected)) => {
                assert_replays(&program, found, &format!("case {case}: {source}"));
                // Both end in root Failure or both in a cycle: the same kind of failure
                // need not be the same run, but a tree that can fail fails in both.
                let fails = |c: &Counterexample| {
                    let script = Script::parse(&c.script_json()).unwrap();
                    run_script(&program, "T", &script, Ticks::Exactly(c.ticks.len()))
                        .unwrap()
                        .last()
                        .is_some_and(|r| r.status == Status::Failure)
                };
                if fails(found) {
                    failed += 1;
                } else {
                    assert!(!fails(expected), "case {case}: {source}");
                    looped += 1;
                }
            }
            (Some(_), None) => unreachable!(),
        }
    }
    assert!(
        held > 60 && failed > 60 && looped > 10,
        "held {held}, failed {failed}, looped {looped}"
    );
}

/// `sequence { fallback { c1 a1 } ... fallback { cN aN } }` with `ai ensures ci`, and
/// the assert; with `stuck`, a last child `done` that no action makes true.
pub(in super::super) fn chain(n: usize, stuck: bool) -> String {
    let mut source = String::from("leaves L { condition done");
    for i in 1..=n {
        source.push_str(&format!(" condition c{i} action a{i} ensures c{i}"));
    }
    source.push_str(" } tree T { sequence {");
    for i in 1..=n {
        source.push_str(&format!(" fallback {{ c{i} a{i} }}"));
    }
    if stuck {
        source.push_str(" done");
    }
    source.push_str(" } } assert T { converges }");
    source
}

#[test]
fn fifty_pairs_converge_and_do_not_with_a_condition_nothing_restores() {
    let converging = program(&chain(50, false));
    let report = verify(&converging, 0, Limits::default()).unwrap();
    assert!(report.all_hold(), "{:?}", report.verdicts);

    let stuck = program(&chain(50, true));
    let report = verify(&stuck, 0, Limits::default()).unwrap();
    let counterexample = report.verdicts[0].counterexample.as_ref().expect("refuted");
    assert_replays(&stuck, counterexample, "50 pairs and done");
    // Nothing makes `done` true: from a world where it is false the sequence fails
    // once every pair holds.
    let last = counterexample.worlds.as_ref().unwrap().last().unwrap();
    assert!(last.contains(&("done".to_owned(), false)), "{last:?}");
}

#[test]
fn the_pair_budget_stops_the_check_not_the_exploration() {
    let program = program(&chain(8, false));
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let error = converges(&exploration, 4).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("more than 4 (state, world) pairs"),
        "{error}"
    );
    assert!(converges(&exploration, MAX_WORLD_PAIRS).unwrap().is_none());
}

#[test]
fn a_build_warns_at_the_converges_it_cannot_prove_and_proves_the_other_items() {
    // 129 conditions: past what convergence follows. Before, the whole tree failed with
    // E0171 at every `assert` item, the one without `converges` too.
    let mut source = String::from("leaves L {");
    for i in 0..129 {
        source.push_str(&format!(" condition c{i}"));
    }
    source.push_str(" action act ensures c0 } tree T { sequence {");
    for i in 0..129 {
        source.push_str(&format!(" fallback {{ c{i} act }}"));
    }
    source.push_str(" } }\nassert T { converges }\nassert T { exclusive act, act }");
    let program = program(&source);
    let diagnostics = super::super::verify::prove(&program);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let warning = &diagnostics[0];
    assert_eq!(warning.code.as_str(), "W0235");
    assert!(!warning.is_error());
    let at = source.find("converges }").unwrap();
    assert_eq!(warning.span(), at..at + "converges".len(), "{warning:?}");
    assert!(
        warning
            .message
            .contains("`converges` is not proved for tree `T`")
            && warning.message.contains("more than 128 conditions"),
        "{warning:?}"
    );
}
