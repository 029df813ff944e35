//! Differential tests: random trees compiled by `bt!` and run by the interpreter must
//! agree on every tick — the root's status and every event in order: the leaves ticked
//! with what they returned, the start hooks with the per-use states they were given, the
//! halts, the clock reads, and what the observer was told — against random scripts with
//! irregular clocks. The trees and scripts come from a fixed seed
//! (`bt_tests::random_trees`); `build.rs` writes them into `bt!` calls. When runs
//! disagree, the smallest disagreeing tree is reported.

use std::collections::BTreeMap;

use bt_dsl::interpret::Status;
use bt_dsl::ir::{Decorator, Node, Program};
use bt_tests::diff::{Event, StepKind, check};
use bt_tests::random_trees;

include!(concat!(env!("OUT_DIR"), "/differential.rs"));

#[test]
fn generated_code_and_interpreter_agree_on_every_tick() {
    let mut failures = Vec::new();
    let (mut runs, mut ticks, mut halts, mut nodes) = (0, 0, 0, 0);
    let (mut starts, mut clock_reads, mut restarted_states) = (0, 0, 0);
    // Timeouts that failed and delays that held their child back.
    let (mut expired, mut waited) = (0, 0);
    let mut roots: BTreeMap<char, usize> = BTreeMap::new();
    for case in CASES {
        for script in 0..case.scripts.len() {
            runs += 1;
            match check(case, script) {
                Ok(steps) => {
                    for step in &steps {
                        halts += step.halted.len();
                        for event in &step.events {
                            match event {
                                Event::Start(_, state) => {
                                    starts += 1;
                                    restarted_states += usize::from(state.is_some());
                                }
                                Event::Clock(_) => clock_reads += 1,
                                Event::Returned(label, status) => {
                                    expired += usize::from(
                                        label.starts_with("timeout(") && *status == Status::Failure,
                                    );
                                    waited += usize::from(
                                        label.starts_with("delay(") && *status == Status::Running,
                                    );
                                }
                                _ => {}
                            }
                        }
                        nodes += step.events.iter().filter(|e| !e.is_leaf_event()).count();
                        if let (StepKind::Tick(_), Some(status)) = (step.kind, step.status) {
                            ticks += 1;
                            *roots.entry(status.letter()).or_default() += 1;
                        }
                    }
                }
                Err(mismatch) => failures.push(mismatch),
            }
        }
    }
    println!(
        "{} trees, {runs} runs, {ticks} ticks compared, {nodes} observer events, {halts} halts, \
         {starts} starts ({restarted_states} with a state), {clock_reads} clock reads, \
         {expired} timeouts failing, {waited} delays waiting; \
         roots: {roots:?}",
        CASES.len()
    );
    if let Some(smallest) = failures.iter().min_by_key(|m| m.size) {
        panic!(
            "{} of {runs} runs disagree; the smallest tree:\n{}",
            failures.len(),
            smallest.report
        );
    }
    // The runs must exercise what they compare.
    assert!(ticks >= random_trees::CASES * random_trees::TICKS);
    assert!(halts > runs, "few halts: {halts} in {runs} runs");
    assert!(starts > 2 * runs, "few starts: {starts} in {runs} runs");
    assert!(
        restarted_states > runs / 2,
        "few starts of uses with a state: {restarted_states} in {runs} runs"
    );
    assert!(
        clock_reads > runs,
        "few clock reads: {clock_reads} in {runs} runs"
    );
    assert!(
        expired > runs / 4 && waited > runs / 4,
        "{expired} {waited}"
    );
    assert!(
        nodes > 5 * ticks,
        "few observer events: {nodes} in {ticks} ticks"
    );
    for letter in ['S', 'F', 'R'] {
        assert!(
            roots.get(&letter).copied().unwrap_or(0) > ticks / 20,
            "roots: {roots:?}"
        );
    }
}

/// What the generated cases contain, counted over every tree with its subtrees inlined.
#[derive(Debug, Default)]
struct Coverage {
    kinds: BTreeMap<&'static str, usize>,
    /// Trees (with subtrees inlined) at least this deep.
    deepest: usize,
    /// Trees that use one subtree more than once.
    shared_subtrees: usize,
}

fn cover(
    program: &Program,
    node: &Node,
    depth: usize,
    cov: &mut Coverage,
    uses: &mut BTreeMap<usize, usize>,
) {
    cov.deepest = cov.deepest.max(depth);
    let kind = match node {
        Node::Sequence { memory: false, .. } => "sequence",
        Node::Sequence { memory: true, .. } => "sequence*",
        Node::Fallback { memory: false, .. } => "fallback",
        Node::Fallback { memory: true, .. } => "fallback*",
        Node::Parallel { memory: false, .. } => "parallel",
        Node::Parallel { memory: true, .. } => "parallel*",
        Node::Decorator { kind, .. } => match kind {
            Decorator::Invert => "invert",
            Decorator::ForceSuccess => "force_success",
            Decorator::ForceFailure => "force_failure",
            Decorator::Retry(_) => "retry",
            Decorator::Repeat(_) => "repeat",
            Decorator::Timeout(_) => "timeout",
            Decorator::Delay(_) => "delay",
        },
        Node::Leaf { decl, args, .. } => {
            let decl = program.leaf(*decl);
            match (decl.kind, args.is_empty()) {
                (bt_dsl::ast::LeafKind::Action, _) if decl.state.is_some() => "action with a state",
                (bt_dsl::ast::LeafKind::Condition, true) => "condition",
                (bt_dsl::ast::LeafKind::Condition, false) => "condition with arguments",
                (bt_dsl::ast::LeafKind::Action, true) => "action",
                (bt_dsl::ast::LeafKind::Action, false) => "action with arguments",
            }
        }
        Node::Subtree { tree, args, .. } => {
            *uses.entry(*tree).or_default() += 1;
            cover(program, &program.trees[*tree].root, depth + 1, cov, uses);
            if args.is_empty() {
                "subtree use"
            } else {
                "subtree use with arguments"
            }
        }
    };
    *cov.kinds.entry(kind).or_default() += 1;
    for child in node.children() {
        cover(program, child, depth + 1, cov, uses);
    }
}

#[test]
fn the_cases_cover_every_node_kind() {
    assert!(CASES.len() >= 300, "{} cases", CASES.len());
    let mut cov = Coverage::default();
    let mut deep = 0;
    let mut split = 0;
    let mut chunked = 0;
    for case in CASES {
        let program = bt_dsl::compile(case.source)
            .program
            .expect("every case compiles");
        // Large nodes become methods of their own: those must be compared too.
        let code = bt_dsl::codegen::emit(&program, case.source);
        split += code.matches("fn __bt_node").count();
        chunked += code.matches("fn __bt_chunk").count();
        let tree = program
            .tree(case.tree)
            .expect("the case's tree is in its source");
        let before = cov.deepest;
        cov.deepest = 0;
        let mut uses = BTreeMap::new();
        cover(&program, &tree.root, 1, &mut cov, &mut uses);
        if cov.deepest >= 4 {
            deep += 1;
        }
        if uses.values().any(|&n| n >= 2) {
            cov.shared_subtrees += 1;
        }
        cov.deepest = cov.deepest.max(before);
        assert!(
            case.scripts
                .iter()
                .all(|s| s.lists.len() + usize::from(s.clock.is_some())
                    == s.json.matches("\": [").count())
        );
    }
    println!("{cov:?}; {deep} trees of depth 4 or more");
    for kind in [
        "sequence",
        "sequence*",
        "fallback",
        "fallback*",
        "parallel",
        "parallel*",
        "timeout",
        "delay",
        "action with a state",
        "invert",
        "force_success",
        "force_failure",
        "retry",
        "repeat",
        "condition",
        "condition with arguments",
        "action",
        "action with arguments",
        "subtree use",
        "subtree use with arguments",
    ] {
        let n = cov.kinds.get(kind).copied().unwrap_or(0);
        assert!(n >= 30, "only {n} uses of {kind}: {cov:?}");
    }
    assert!(
        deep >= CASES.len() / 2,
        "only {deep} trees of depth 4 or more"
    );
    assert!(cov.deepest >= 6, "{cov:?}");
    assert!(cov.shared_subtrees >= 30, "{cov:?}");
    assert!(split >= 10, "only {split} nodes split into methods");
    // Wide nodes tick their children in chunks: those must be compared too.
    assert!(
        chunked >= 20,
        "only {chunked} chunks of children in methods"
    );
}

/// The embedded cases are what the generator makes now (build.rs ran on this source).
#[test]
fn the_embedded_cases_are_the_generators() {
    let specs = random_trees::cases();
    assert_eq!(specs.len(), CASES.len());
    for (spec, case) in specs.iter().zip(CASES) {
        assert_eq!(spec.tree, case.tree);
        assert_eq!(spec.source(), case.source);
        let jsons: Vec<String> = spec.scripts.iter().map(|s| s.to_json()).collect();
        let embedded: Vec<&str> = case.scripts.iter().map(|s| s.json).collect();
        assert_eq!(jsons, embedded);
    }
}
