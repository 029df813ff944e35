//! Hand-worked tick-by-tick runs of every node kind, the worked example of the language
//! reference, script errors, and property tests of the invariants of the semantics.

use super::*;
use crate::ast::{ArgKind, Ident, TypeText};
use crate::ir;

fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_owned(),
        span: 0..0,
    }
}

/// A program with the leaves `decls` (a trailing `?` makes a condition, `(T)` one
/// parameter of type `T`) and the trees `trees`.
fn program(decls: &[&str], trees: Vec<(&str, Node)>) -> Program {
    let decls = decls
        .iter()
        .map(|decl| {
            let (decl, kind) = match decl.strip_suffix('?') {
                Some(name) => (name, LeafKind::Condition),
                None => (*decl, LeafKind::Action),
            };
            let (name, params) = match decl.split_once('(') {
                Some((name, ty)) => {
                    let ty = TypeText {
                        text: ty.trim_end_matches(')').to_owned(),
                        span: 0..0,
                    };
                    (name, vec![(ident("p"), ty)])
                }
                None => (decl, Vec::new()),
            };
            ir::LeafDecl {
                kind,
                name: ident(name),
                params,
                modes: Vec::new(),
                state: None,
                ensures: Vec::new(),
                span: 0..0,
            }
        })
        .collect();
    Program {
        leaves: Some(ir::Leaves {
            vis: None,
            name: ident("Robot"),
            decls,
            clock: None,
        }),
        trees: trees
            .into_iter()
            .map(|(name, root)| ir::Tree {
                vis: None,
                name: ident(name),
                params: Vec::new(),
                modes: Vec::new(),
                vars: Vec::new(),
                root,
                span: 0..0,
                instance_of: None,
            })
            .collect(),
        asserts: Vec::new(),
    }
}

fn leaf(decl: usize) -> Node {
    Node::Leaf {
        decl,
        args: Vec::new(),
        binds: Vec::new(),
        span: 0..0,
    }
}

fn leaf_with(decl: usize, arg: &str) -> Node {
    let arg = Arg {
        kind: ArgKind::Path,
        text: arg.to_owned(),
        span: 0..0,
    };
    Node::Leaf {
        decl,
        args: vec![arg],
        binds: Vec::new(),
        span: 0..0,
    }
}

fn seq(children: Vec<Node>) -> Node {
    Node::Sequence {
        memory: false,
        children,
        span: 0..0,
    }
}

fn seq_mem(children: Vec<Node>) -> Node {
    Node::Sequence {
        memory: true,
        children,
        span: 0..0,
    }
}

fn fb(children: Vec<Node>) -> Node {
    Node::Fallback {
        memory: false,
        children,
        span: 0..0,
    }
}

fn fb_mem(children: Vec<Node>) -> Node {
    Node::Fallback {
        memory: true,
        children,
        span: 0..0,
    }
}

fn par(threshold: usize, children: Vec<Node>) -> Node {
    Node::Parallel {
        memory: false,
        threshold,
        children,
        span: 0..0,
    }
}

fn dec(kind: Decorator, child: Node) -> Node {
    Node::Decorator {
        kind,
        child: Box::new(child),
        span: 0..0,
    }
}

fn sub(tree: usize) -> Node {
    Node::Subtree {
        tree,
        args: Vec::new(),
        binds: Vec::new(),
        span: 0..0,
    }
}

/// One line per tick: `leaf:S leaf:R halt:leaf => R`.
fn show(records: &[TickRecord]) -> Vec<String> {
    records
        .iter()
        .map(|record| {
            let mut parts: Vec<String> = record
                .ticked
                .iter()
                .map(|(text, status)| format!("{text}:{}", status.letter()))
                .collect();
            parts.extend(record.halted.iter().map(|text| format!("halt:{text}")));
            parts.push(format!("=> {}", record.status.letter()));
            parts.join(" ")
        })
        .collect()
}

/// Runs the first tree of `program` for `ticks` ticks against the script `json`.
fn run(program: &Program, json: &str, ticks: usize) -> Vec<String> {
    let script = Script::parse(json).unwrap_or_else(|errors| panic!("bad test script: {errors:?}"));
    let tree = &program.trees[0].name.name;
    let records = run_script(program, tree, &script, Ticks::Exactly(ticks))
        .unwrap_or_else(|errors| panic!("script rejected: {errors:?}"));
    show(&records)
}

fn pick_and_place() -> Program {
    let decls = [
        "object_close?",
        "object_picked?",
        "object_placed?",
        "approach_object",
        "pick_object",
        "place_object",
    ];
    let root = seq(vec![
        fb(vec![leaf(0), leaf(3)]),
        fb(vec![leaf(1), leaf(4)]),
        fb(vec![leaf(2), leaf(5)]),
    ]);
    program(&decls, vec![("PickAndPlace", root)])
}

#[test]
fn worked_example_of_the_reference() {
    let script = r#"{
        "object_close": ["F", "F", "S", "F", "F", "S", "S"],
        "approach_object": ["R", "S", "R", "S"],
        "object_picked": ["F", "F", "F", "F", "S"],
        "pick_object": ["R", "R", "R", "S"],
        "object_placed": ["F"],
        "place_object": ["R", "S"]
    }"#;
    let program = pick_and_place();
    let script = Script::parse(script).unwrap();
    let records = run_script(
        &program,
        "PickAndPlace",
        &script,
        Ticks::UntilDone { max: 100 },
    )
    .unwrap();
    assert_eq!(
        show(&records),
        [
            "object_close:F approach_object:R => R",
            "object_close:F approach_object:S object_picked:F pick_object:R => R",
            "object_close:S object_picked:F pick_object:R => R",
            "object_close:F approach_object:R halt:pick_object => R",
            "object_close:F approach_object:S object_picked:F pick_object:R => R",
            "object_close:S object_picked:F pick_object:S object_placed:F place_object:R => R",
            "object_close:S object_picked:S object_placed:F place_object:S => S",
        ]
    );
    assert_eq!(
        records[3].to_json(),
        r#"{"tick":4,"status":"R","ticked":["object_close","approach_object"],"statuses":["F","R"],"halted":["pick_object"],"started":["approach_object"],"nodes":"RRFR--H---"}"#
    );
}

#[test]
fn sequence_halts_later_running_children_left_to_right() {
    let program = program(
        &["c?", "a", "b"],
        vec![("T", seq(vec![leaf(0), par(2, vec![leaf(1), leaf(2)])]))],
    );
    assert_eq!(
        run(&program, r#"{"c": ["S", "F", "S"], "a": "R", "b": "R"}"#, 3),
        [
            "c:S a:R b:R => R",
            "c:F halt:a halt:b => F",
            "c:S a:R b:R => R"
        ]
    );
}

#[test]
fn sequence_halts_nothing_that_is_not_running() {
    let program = program(
        &["c?", "a", "b"],
        vec![("T", seq(vec![leaf(0), leaf(1), leaf(2)]))],
    );
    // `a` finished on tick 2, `b` was never Running: nothing to halt on tick 3.
    assert_eq!(
        run(
            &program,
            r#"{"c": ["S", "S", "F"], "a": ["R", "S"], "b": "F"}"#,
            3
        ),
        ["c:S a:R => R", "c:S a:S b:F => F", "c:F => F"]
    );
}

#[test]
fn fallback_halts_a_running_action_when_a_condition_starts_to_hold() {
    let program = program(&["c?", "a"], vec![("T", fb(vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(
            &program,
            r#"{"c": ["F", "F", "S", "F"], "a": ["R", "R", "R", "F"]}"#,
            4
        ),
        [
            "c:F a:R => R",
            "c:F a:R => R",
            "c:S halt:a => S",
            "c:F a:R => R"
        ]
    );
}

#[test]
fn sequence_with_memory_resumes_at_the_running_child() {
    let program = program(&["a", "b"], vec![("T", seq_mem(vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(&program, r#"{"a": "S", "b": ["R", "R", "S", "F"]}"#, 5),
        [
            "a:S b:R => R",
            "b:R => R",
            "b:S => S",
            "a:S b:F => F",
            "a:S b:F => F"
        ]
    );
}

#[test]
fn fallback_with_memory_resumes_at_the_running_child() {
    let program = program(&["a", "b"], vec![("T", fb_mem(vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(&program, r#"{"a": ["F", "S"], "b": ["R", "F"]}"#, 3),
        ["a:F b:R => R", "b:F => F", "a:S => S"]
    );
}

#[test]
fn halting_a_memory_node_forgets_where_it_was() {
    let program = program(
        &["c?", "a", "b"],
        vec![("T", fb(vec![leaf(0), seq_mem(vec![leaf(1), leaf(2)])]))],
    );
    assert_eq!(
        run(&program, r#"{"c": ["F", "S", "F"], "a": "S", "b": "R"}"#, 3),
        ["c:F a:S b:R => R", "c:S halt:b => S", "c:F a:S b:R => R"]
    );
}

#[test]
fn parallel_ticks_every_child_and_halts_the_running_ones_when_done() {
    let program = program(&["a", "b"], vec![("T", par(1, vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(&program, r#"{"a": ["R", "S"], "b": "R"}"#, 2),
        ["a:R b:R => R", "a:S b:R halt:b => S"]
    );
}

#[test]
fn parallel_fails_when_more_than_n_minus_m_failed() {
    let program = program(
        &["a", "b", "c"],
        vec![("T", par(2, vec![leaf(0), leaf(1), leaf(2)]))],
    );
    assert_eq!(
        run(&program, r#"{"a": "F", "b": ["R", "F"], "c": "R"}"#, 2),
        ["a:F b:R c:R => R", "a:F b:F c:R halt:c => F"]
    );
}

#[test]
fn parallel_re_ticks_children_that_finished() {
    let program = program(&["a", "b"], vec![("T", par(2, vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(
            &program,
            r#"{"a": ["S", "R", "S"], "b": ["R", "R", "S"]}"#,
            3
        ),
        ["a:S b:R => R", "a:R b:R => R", "a:S b:S => S"]
    );
}

#[test]
fn invert_and_force_map_finished_results_and_pass_running() {
    let trees = vec![(
        "T",
        seq(vec![
            dec(Decorator::Invert, leaf(0)),
            dec(Decorator::ForceSuccess, leaf(1)),
            dec(Decorator::ForceFailure, leaf(2)),
        ]),
    )];
    let program = program(&["c?", "a", "b"], trees);
    assert_eq!(
        run(
            &program,
            r#"{"c": ["F", "F", "S"], "a": ["R", "F"], "b": ["R"]}"#,
            3
        ),
        ["c:F a:R => R", "c:F a:F b:R => R", "c:S halt:b => F"]
    );
    let program = pick_and_place_free(Decorator::ForceFailure);
    assert_eq!(
        run(&program, r#"{"a": ["S", "F"]}"#, 2),
        ["a:S => F", "a:F => F"]
    );
    let program = pick_and_place_free(Decorator::ForceSuccess);
    assert_eq!(
        run(&program, r#"{"a": ["S", "F"]}"#, 2),
        ["a:S => S", "a:F => S"]
    );
    let program = pick_and_place_free(Decorator::Invert);
    assert_eq!(
        run(&program, r#"{"a": ["S", "F", "R"]}"#, 3),
        ["a:S => F", "a:F => S", "a:R => R"]
    );
}

/// One action under one decorator.
fn pick_and_place_free(kind: Decorator) -> Program {
    program(&["a"], vec![("T", dec(kind, leaf(0)))])
}

#[test]
fn retry_makes_one_attempt_per_tick() {
    let program = pick_and_place_free(Decorator::Retry(3));
    assert_eq!(
        run(&program, r#"{"a": ["F", "F", "S"]}"#, 3),
        ["a:F => R", "a:F => R", "a:S => S"]
    );
    let program = pick_and_place_free(Decorator::Retry(2));
    // Running keeps the count; the second failed attempt fails; then it starts afresh.
    assert_eq!(
        run(&program, r#"{"a": ["R", "F", "R", "F", "F"]}"#, 5),
        ["a:R => R", "a:F => R", "a:R => R", "a:F => F", "a:F => R"]
    );
    let program = pick_and_place_free(Decorator::Retry(1));
    assert_eq!(run(&program, r#"{"a": "F"}"#, 1), ["a:F => F"]);
}

#[test]
fn repeat_makes_one_run_per_tick() {
    let program = pick_and_place_free(Decorator::Repeat(3));
    assert_eq!(
        run(&program, r#"{"a": ["S", "R", "S", "S", "F"]}"#, 5),
        ["a:S => R", "a:R => R", "a:S => R", "a:S => S", "a:F => F"]
    );
}

#[test]
fn halting_a_retry_resets_its_count() {
    let root = fb(vec![leaf(0), dec(Decorator::Retry(2), leaf(1))]);
    let program = program(&["c?", "a"], vec![("T", root)]);
    // Tick 2 halts the retry, which is Running between attempts with no Running leaf:
    // no hook, but its count goes back to zero, so tick 4 is only the second attempt.
    assert_eq!(
        run(&program, r#"{"c": ["F", "S", "F", "F"], "a": "F"}"#, 4),
        ["c:F a:F => R", "c:S => S", "c:F a:F => R", "c:F a:F => F"]
    );
}

#[test]
fn each_subtree_use_has_its_own_state() {
    let inner = seq_mem(vec![leaf(0), leaf(1)]);
    let outer = par(2, vec![sub(1), sub(1)]);
    let program = program(&["a", "b"], vec![("Outer", outer), ("Inner", inner)]);
    // The uses share the key `b`; the first use stays Running, the second finishes, and
    // on tick 2 only the first resumes at `b`.
    assert_eq!(
        run(&program, r#"{"a": "S", "b": ["R", "S", "S", "S"]}"#, 2),
        ["a:S b:R a:S b:S => R", "b:S a:S b:S => S"]
    );
}

#[test]
fn halting_the_tree_halts_each_running_leaf_once_left_to_right() {
    let program = program(
        &["a", "b", "c?"],
        vec![("T", par(2, vec![leaf(0), leaf(2), leaf(1)]))],
    );
    let script = Script::parse(r#"{"a": "R", "b": "R", "c": "S"}"#).unwrap();
    let mut leaves = ScriptedLeaves::new(&program, 0, &script).unwrap();
    let mut interpreter = Interpreter::new(&program, 0);
    assert_eq!(interpreter.tick(&mut leaves), Status::Running);
    assert!(interpreter.is_running());
    leaves.take_record(1, Status::Running);
    interpreter.halt(&mut leaves);
    interpreter.halt(&mut leaves);
    assert!(!interpreter.is_running());
    assert_eq!(leaves.take_record(2, Status::Running).halted, ["a", "b"]);
}

#[test]
fn trace_draws_the_tick_as_a_tree() {
    let program = pick_and_place();
    let script = Script::parse(
        r#"{"object_close": ["S", "F"], "approach_object": "R", "object_picked": "F", "pick_object": "R",
            "object_placed": "F", "place_object": "R"}"#,
    )
    .unwrap();
    let mut leaves = ScriptedLeaves::new(&program, 0, &script).unwrap();
    let mut interpreter = Interpreter::new(&program, 0);
    let mut trace = Trace::new(&program);
    interpreter.tick_with(&mut leaves, &mut trace);
    trace.clear();
    interpreter.tick_with(&mut leaves, &mut trace);
    assert_eq!(
        trace.render(0),
        "sequence → R\n  fallback → R\n    object_close → F\n    approach_object → R\n  halt pick_object\n"
    );
}

// Scripts.

fn grasp_program() -> Program {
    let root = fb(vec![
        leaf_with(0, "Hand::Right"),
        leaf_with(0, "Hand::Left"),
        leaf(1),
        leaf(1),
    ]);
    program(&["grasp(Hand)", "ready?"], vec![("Grasp", root)])
}

fn errors(program: &Program, json: &str) -> Vec<(ScriptErrorKind, String)> {
    let result = Script::parse(json).and_then(|script| ScriptedLeaves::new(program, 0, &script));
    match result {
        Ok(_) => Vec::new(),
        Err(errors) => errors
            .into_iter()
            .map(|error| (error.kind, error.to_string()))
            .collect(),
    }
}

#[test]
fn a_key_with_arguments_takes_precedence_and_uses_of_a_key_share_its_list() {
    let program = grasp_program();
    // Both uses of `ready` share one list; `grasp(Hand::Left)` has its own, the other
    // use of `grasp` follows the bare key. Whitespace and case do not matter.
    let json =
        r#"{"grasp": "F", "grasp( Hand :: Left )": ["r", "failure"], "ready": ["F", "S", "F"]}"#;
    assert_eq!(
        run(&program, json, 3),
        [
            "grasp(Hand::Right):F grasp(Hand::Left):R => R",
            "grasp(Hand::Right):F grasp(Hand::Left):F ready:F ready:S => S",
            "grasp(Hand::Right):F grasp(Hand::Left):F ready:F ready:F => F",
        ]
    );
}

#[test]
fn a_halted_leaf_continues_its_list_where_it_was() {
    let program = program(&["c?", "a"], vec![("T", fb(vec![leaf(0), leaf(1)]))]);
    assert_eq!(
        run(
            &program,
            r#"{"c": ["F", "S", "F"], "a": ["R", "R", "S"]}"#,
            3
        ),
        ["c:F a:R => R", "c:S halt:a => S", "c:F a:R => R"]
    );
}

#[test]
fn malformed_json_is_reported_with_its_position() {
    let found = errors(&grasp_program(), "{\n  \"grasp\": [\"F\",]\n}");
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].0, ScriptErrorKind::Json);
    assert!(
        found[0]
            .1
            .starts_with("2:17: invalid script: trailing comma"),
        "{}",
        found[0].1
    );
    let found = errors(&grasp_program(), r#"["F"]"#);
    assert_eq!(found[0].0, ScriptErrorKind::Json);
    assert!(
        found[0].1.contains("expected an object mapping leaf names"),
        "{}",
        found[0].1
    );
    let found = errors(&grasp_program(), r#"{"grasp": [1]}"#);
    assert!(
        found[0].1.contains("expected a status: S, F or R"),
        "{}",
        found[0].1
    );
}

#[test]
fn script_errors_are_all_reported_with_positions() {
    let program = grasp_program();
    let json = "{\n  \"grasp\": [\"S\", \"maybe\"],\n  \"ready\": [\"R\"],\n  \"grsp\": \"S\",\n  \"grasp(Hand::Top)\": []\n}";
    assert_eq!(
        errors(&program, json),
        [
            (
                ScriptErrorKind::UnknownStatus,
                "2:18: `maybe` is not a status: use S, F, R (or success, failure, running)"
                    .to_owned()
            ),
            (
                ScriptErrorKind::EmptyList,
                "5:3: `grasp(Hand::Top)` has no statuses: give at least one of S, F, R".to_owned()
            ),
        ]
    );
    let json = "{\n  \"grasp\": \"S\",\n  \"ready\": [\"S\", \"R\"],\n  \"grsp\": \"S\",\n  \"grasp(Hand::Top)\": \"F\",\n  \"ready \": \"S\"\n}";
    assert_eq!(
        errors(&program, json),
        [(
            ScriptErrorKind::DuplicateKey,
            "6:3: `ready ` is given twice (first at 3:3)".to_owned()
        )]
    );
    let json = "{\n  \"grasp\": \"S\",\n  \"ready\": [\"S\", \"R\"],\n  \"grsp\": \"S\",\n  \"grasp(Hand::Top)\": \"F\"\n}";
    assert_eq!(
        errors(&program, json),
        [
            (ScriptErrorKind::RunningCondition, "3:18: `ready` is a condition, which cannot be Running: use S or F".to_owned()),
            (ScriptErrorKind::UnknownLeaf, "4:3: there is no leaf `grsp`; did you mean `grasp`?".to_owned()),
            (
                ScriptErrorKind::UnknownUse,
                "5:3: tree `Grasp` has no use `grasp(Hand::Top)`; its uses of `grasp` are: grasp(Hand::Right), grasp(Hand::Left)"
                    .to_owned()
            ),
        ]
    );
}

#[test]
fn an_escaped_status_is_read_but_has_no_position() {
    let program = grasp_program();
    // `\u0052` is `R`: the string does not borrow from the text, so it has no position.
    assert_eq!(
        errors(&program, r#"{"grasp": "S", "ready": "\u0052"}"#),
        [(
            ScriptErrorKind::RunningCondition,
            "`ready` is a condition, which cannot be Running: use S or F".to_owned()
        )]
    );
}

#[test]
fn every_use_needs_a_key() {
    let program = grasp_program();
    assert_eq!(
        errors(&program, r#"{"grasp(Hand::Left)": "S"}"#),
        [
            (
                ScriptErrorKind::UncoveredLeaf,
                "tree `Grasp` uses `grasp(Hand::Right)`, which no key of the script covers: add \"grasp\": [\"S\"] or \"grasp(Hand::Right)\": [\"S\"], or a default \"*\": [\"S\"]"
                    .to_owned()
            ),
            (
                ScriptErrorKind::UncoveredLeaf,
                "tree `Grasp` uses `ready`, which no key of the script covers: add \"ready\": [\"S\"], or a default \"*\": [\"S\"]".to_owned()
            ),
        ]
    );
}

#[test]
fn a_key_for_a_leaf_of_another_tree_is_an_error() {
    let program = program(&["a", "b"], vec![("T", leaf(0)), ("U", leaf(1))]);
    assert_eq!(
        errors(&program, r#"{"a": "S", "b": "S"}"#),
        [(
            ScriptErrorKind::UnknownLeaf,
            "1:12: tree `T` does not use leaf `b`; did you mean `a`?".to_owned()
        )]
    );
    assert_eq!(
        errors(&program, r#"{"a": "S", "a b": "S"}"#),
        [(
            ScriptErrorKind::BadKey,
            "1:12: `a b` is not a leaf name, or a leaf name with arguments in parentheses"
                .to_owned()
        )]
    );
}

#[test]
fn an_unknown_tree_gets_a_suggestion() {
    let program = pick_and_place();
    let script = Script::parse(r#"{"object_close": "S"}"#).unwrap();
    let error = run_script(&program, "PickAndPlce", &script, Ticks::Exactly(1)).unwrap_err();
    assert_eq!(
        error[0].to_string(),
        "there is no tree `PickAndPlce`; did you mean `PickAndPlace`?"
    );
}

#[test]
fn keys_are_matched_ignoring_whitespace_outside_literals() {
    assert_eq!(
        super::canonical(" say( \"a  b\" , 'c' ) "),
        "say(\"a  b\",'c')"
    );
    assert_eq!(
        super::canonical("say(\"a \\\" b\" , x)"),
        "say(\"a \\\" b\",x)"
    );
}

mod properties {
    //! The invariants of the semantics, on random trees and random scripts: no Running
    //! leaf under a node that returned Success or Failure; a halt only for a Running
    //! leaf, once; memory nodes never re-tick a finished child while Running.

    use std::cell::RefCell;
    use std::collections::{HashMap, HashSet};
    use std::rc::Rc;

    use proptest::prelude::*;

    use super::*;

    const DECLS: [&str; 5] = ["c0?", "c1?", "a0", "a1", "a2"];

    fn node() -> impl Strategy<Value = Node> {
        let leaf = (0..DECLS.len()).prop_map(leaf);
        leaf.prop_recursive(5, 40, 4, |inner| {
            let children = prop::collection::vec(inner.clone(), 1..4);
            prop_oneof![
                (any::<bool>(), children.clone()).prop_map(|(memory, children)| Node::Sequence {
                    memory,
                    children,
                    span: 0..0
                }),
                (any::<bool>(), children.clone()).prop_map(|(memory, children)| Node::Fallback {
                    memory,
                    children,
                    span: 0..0
                }),
                (children, any::<prop::sample::Index>()).prop_map(|(children, m)| {
                    let threshold = m.index(children.len()) + 1;
                    par(threshold, children)
                }),
                (0..5u8, 1..4u32, inner).prop_map(|(kind, n, child)| {
                    let kind = match kind {
                        0 => Decorator::Invert,
                        1 => Decorator::ForceSuccess,
                        2 => Decorator::ForceFailure,
                        3 => Decorator::Retry(n),
                        _ => Decorator::Repeat(n),
                    };
                    dec(kind, child)
                }),
            ]
        })
    }

    /// A script giving every leaf a random list (conditions get no `R`).
    fn script() -> impl Strategy<Value = String> {
        let list = |letters: &'static [&'static str]| {
            prop::collection::vec(prop::sample::select(letters), 1..8)
        };
        (
            list(&["S", "F"]),
            list(&["S", "F"]),
            list(&["S", "F", "R"]),
            list(&["S", "F", "R"]),
            list(&["S", "F", "R"]),
        )
            .prop_map(|(c0, c1, a0, a1, a2)| {
                serde_json::json!({ "c0": c0, "c1": c1, "a0": a0, "a1": a1, "a2": a2 }).to_string()
            })
    }

    /// What the leaves have seen, independently of the interpreter's own state.
    #[derive(Default)]
    struct Model {
        /// The uses whose last tick returned Running and that were not halted since.
        running: HashSet<*const Node>,
        /// For each memory node, the children that finished while it was Running.
        finished: HashMap<*const Node, HashSet<usize>>,
        /// The nodes entered and not yet returned.
        open: Vec<Open>,
        violations: Vec<String>,
    }

    struct Checked {
        inner: ScriptedLeaves,
        model: Rc<RefCell<Model>>,
    }

    impl Leaves for Checked {
        fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
            self.model
                .borrow_mut()
                .running
                .remove(&(leaf.node as *const Node));
            self.inner.condition(leaf)
        }

        fn action(&mut self, leaf: LeafCall<'_>) -> Status {
            let status = self.inner.action(leaf);
            let mut model = self.model.borrow_mut();
            if status == Status::Running {
                model.running.insert(leaf.node);
            } else {
                model.running.remove(&(leaf.node as *const Node));
            }
            status
        }

        fn halt(&mut self, leaf: LeafCall<'_>) {
            let mut model = self.model.borrow_mut();
            if !model.running.remove(&(leaf.node as *const Node)) {
                model
                    .violations
                    .push(format!("halt of `{}`, which is not Running", leaf.text()));
            }
            self.inner.halt(leaf);
        }
    }

    struct Watch(Rc<RefCell<Model>>);

    fn leaves_under(node: &Node, out: &mut Vec<*const Node>) {
        match node {
            Node::Leaf { .. } => out.push(node),
            _ => node
                .children()
                .iter()
                .for_each(|child| leaves_under(child, out)),
        }
    }

    fn memory_go_on(node: &Node) -> Option<Status> {
        match node {
            Node::Sequence { memory: true, .. } => Some(Status::Success),
            Node::Fallback { memory: true, .. } => Some(Status::Failure),
            _ => None,
        }
    }

    /// A node entered and not yet returned: itself, the status on which it goes on to
    /// its next child if it is a memory node, and its children.
    struct Open {
        node: *const Node,
        memory: Option<Status>,
        children: Vec<*const Node>,
    }

    impl Open {
        fn index_of(&self, child: &Node) -> Option<usize> {
            self.children.iter().position(|c| std::ptr::eq(*c, child))
        }
    }

    impl Observer for Watch {
        fn enter(&mut self, node: &Node, _depth: usize) {
            let mut model = self.0.borrow_mut();
            if let Some(parent) = model.open.last() {
                let index = parent.index_of(node);
                let done = model.finished.get(&parent.node);
                if parent.memory.is_some()
                    && index.is_some_and(|i| done.is_some_and(|done| done.contains(&i)))
                {
                    model.violations.push(format!(
                        "memory node re-ticked its finished child {index:?}"
                    ));
                }
            }
            let open = Open {
                node,
                memory: memory_go_on(node),
                children: node.children().iter().map(|c| c as *const Node).collect(),
            };
            model.open.push(open);
        }

        fn exit(&mut self, node: &Node, _depth: usize, status: Status) {
            let mut model = self.0.borrow_mut();
            model.open.pop();
            if status.is_finished() {
                let mut under = Vec::new();
                leaves_under(node, &mut under);
                if under.iter().any(|leaf| model.running.contains(leaf)) {
                    model.violations.push(format!(
                        "a node returned {status} with a Running leaf under it"
                    ));
                }
                model.finished.remove(&(node as *const Node));
            }
            let finished_child = model
                .open
                .last()
                .filter(|parent| parent.memory == Some(status))
                .and_then(|parent| Some((parent.node, parent.index_of(node)?)));
            if let Some((parent, index)) = finished_child {
                model.finished.entry(parent).or_default().insert(index);
            }
        }

        fn halted(&mut self, node: &Node, _depth: usize) {
            self.0.borrow_mut().finished.remove(&(node as *const Node));
        }
    }

    proptest! {
        #[test]
        fn the_invariants_hold(root in node(), json in script(), ticks in 1..25usize, halt_at in 0..25usize) {
            let program = program(&DECLS, vec![("T", root)]);
            let script = Script::parse(&json).unwrap();
            // A random tree need not use every leaf; keep only the keys it uses.
            let uses = super::leaf_uses(&program, 0);
            let script = Script {
                entries: script
                    .entries
                    .into_iter()
                    .filter(|entry| uses.iter().any(|(_, text)| *text == entry.name))
                    .collect(),
            };
            let model = Rc::new(RefCell::new(Model::default()));
            let mut leaves = Checked { inner: ScriptedLeaves::new(&program, 0, &script).unwrap(), model: model.clone() };
            let mut watch = Watch(model.clone());
            let mut interpreter = Interpreter::new(&program, 0);
            for tick in 0..ticks {
                if tick == halt_at {
                    interpreter.halt_with(&mut leaves, &mut watch);
                    prop_assert!(model.borrow().running.is_empty(), "a leaf still Running after the tree was halted");
                }
                let status = interpreter.tick_with(&mut leaves, &mut watch);
                prop_assert_eq!(status == Status::Running, interpreter.is_running());
                let violations = std::mem::take(&mut model.borrow_mut().violations);
                prop_assert!(violations.is_empty(), "tick {}: {:?}", tick + 1, violations);
            }
        }
    }
}
