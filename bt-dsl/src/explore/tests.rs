//! The explorer against known counts and against an independent brute force: the
//! interpreter run over every path, tick after tick, up to a depth, on random trees.

use super::*;
use std::time::Duration;

use crate::interpret::{Interpreter, LeafCall, Leaves, Status};

pub(super) const PICK_AND_PLACE: &str = "leaves M {
    condition object_close condition object_picked condition object_placed
    action approach_object action pick_object action place_object
}
tree PickAndPlace { sequence {
    fallback { object_close approach_object }
    fallback { object_picked pick_object }
    fallback { object_placed place_object }
} }";

pub(super) fn program(source: &str) -> Program {
    let compilation = crate::compile(source);
    compilation
        .program
        .unwrap_or_else(|| panic!("{source}\n{:?}", compilation.diagnostics))
}

fn pairs(n: usize) -> String {
    let mut source = String::from("leaves L {");
    for i in 1..=n {
        source.push_str(&format!(" condition c{i} action a{i}"));
    }
    source.push_str(" } tree Pairs { sequence {");
    for i in 1..=n {
        source.push_str(&format!(" fallback {{ c{i} a{i} }}"));
    }
    source.push_str(" } }");
    source
}

#[test]
fn the_paper_tree_has_four_states_and_22_paths_per_state() {
    let program = program(PICK_AND_PLACE);
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let stats = exploration.stats();
    assert_eq!(stats.nodes, 10);
    assert_eq!(stats.states, 4);
    // From every state: Success, Failure, and Running at each of the three actions.
    assert_eq!(stats.transitions, 20);
    assert_eq!(stats.paths.to_u128(), Some(4 * 22));
    let names: Vec<&str> = exploration.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        ["idle", "approach_object", "pick_object", "place_object"]
    );
    assert_eq!(
        exploration.root_results(),
        [Status::Success, Status::Failure, Status::Running]
    );
    assert!(exploration.ticked.iter().all(|&t| t));
}

#[test]
fn guards_name_the_results_on_each_path() {
    let program = program(PICK_AND_PLACE);
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let to_pick = exploration
        .transitions
        .iter()
        .find(|t| t.from == 0 && t.to == Target::State(2))
        .unwrap();
    let lit = |l| exploration.lit_text(l);
    assert_eq!(
        to_pick.guard.formula(16, &lit),
        "object_close ∧ ¬object_picked ∧ pick_object=R ∨ \
         ¬object_close ∧ approach_object=S ∧ ¬object_picked ∧ pick_object=R"
    );
}

#[test]
fn fifty_pairs_have_three_times_two_to_the_fifty_minus_two_paths_per_state() {
    let program = program(&pairs(50));
    let start = std::time::Instant::now();
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let stats = exploration.stats();
    assert!(start.elapsed().as_secs() < 5, "{:?}", start.elapsed());
    assert_eq!(stats.nodes, 151);
    assert_eq!(stats.states, 51);
    let per_state = 3 * (1u128 << 50) - 2;
    assert_eq!(stats.paths.to_u128(), Some(51 * per_state));
}

#[test]
fn retry_counts_and_memory_indices_are_state() {
    let program = program(
        "leaves L { condition c action a action b }
         tree T { sequence* { retry(3) c a b } }",
    );
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let names: Vec<&str> = exploration.states.iter().map(|s| s.name.as_str()).collect();
    // idle, retry waiting after one and after two failures, a Running, b Running.
    assert_eq!(
        names,
        [
            "idle [none]",
            "idle [retry(3):1]",
            "a",
            "b",
            "idle [retry(3):2]"
        ]
        .map(|n| n.replace(" [none]", ""))
    );
}

#[test]
fn the_state_limit_stops_the_exploration() {
    let program = program(&pairs(5));
    let limits = Limits {
        states: 3,
        ..Limits::default()
    };
    let error = explore(&program, 0, limits).unwrap_err();
    assert!(matches!(
        error,
        ExploreError::TooManyStates { limit: 3, .. }
    ));
    assert!(error.to_string().contains("more than 3 reachable states"));
}

#[test]
fn the_outcome_limit_stops_a_wide_parallel() {
    let mut source = String::from("leaves L {");
    for i in 0..12 {
        source.push_str(&format!(" action a{i}"));
    }
    source.push_str(" } tree T { parallel(12) {");
    for i in 0..12 {
        source.push_str(&format!(" a{i}"));
    }
    source.push_str(" } }");
    let program = program(&source);
    let limits = Limits {
        outcomes: 1000,
        ..Limits::default()
    };
    let error = explore(&program, 0, limits).unwrap_err();
    assert!(matches!(
        error,
        ExploreError::TooManyOutcomes { limit: 1000, .. }
    ));
}

fn counts(source: &str) -> (usize, usize, u128, Vec<String>) {
    let program = program(source);
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let stats = exploration.stats();
    let names = exploration.states.iter().map(|s| s.name.clone()).collect();
    (
        stats.states,
        stats.transitions,
        stats.paths.to_u128().unwrap(),
        names,
    )
}

const TIMED: &str = "leaves L { clock now condition c action a action b }";

#[test]
fn a_resumed_timeout_may_or_may_not_have_expired() {
    // idle: a=S, a=F, a=R. Running a: expired (Failure), or not and a=S, a=F, a=R.
    let (states, transitions, paths, names) =
        counts(&format!("{TIMED} tree T {{ timeout(1s) a }}"));
    assert_eq!((states, transitions, paths), (2, 6, 3 + 4));
    assert_eq!(names, ["idle", "a"]);
    let program = program(&format!("{TIMED} tree T {{ timeout(1s) a }}"));
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let to_failure = exploration
        .transitions
        .iter()
        .find(|t| t.from == 1 && t.to == Target::Failure)
        .unwrap();
    let lit = |l| exploration.lit_text(l);
    assert_eq!(
        to_failure.guard.formula(16, &lit),
        "timeout(1s) expired ∨ ¬timeout(1s) expired ∧ a=F"
    );
}

#[test]
fn a_timeout_of_zero_expires_on_every_resume() {
    let (states, transitions, paths, _) = counts(&format!("{TIMED} tree T {{ timeout(0ms) a }}"));
    assert_eq!((states, transitions, paths), (2, 4, 3 + 1));
}

#[test]
fn a_waiting_delay_may_or_may_not_pass() {
    // idle: waiting (one path). Waiting: still (¬passed), or passed and a=S, a=F, a=R.
    // Running a: a=S, a=F, a=R, without looking at the time again.
    let (states, transitions, paths, names) = counts(&format!("{TIMED} tree T {{ delay(1s) a }}"));
    assert_eq!((states, transitions, paths), (3, 1 + 4 + 3, 1 + 4 + 3));
    assert_eq!(names, ["idle", "delay(1s) waiting", "a"]);
    // `delay(0ms)` ticks its child at once: it is its child.
    let (states, transitions, paths, _) = counts(&format!("{TIMED} tree T {{ delay(0ms) a }}"));
    assert_eq!((states, transitions, paths), (2, 6, 6));
}

#[test]
fn a_parallel_star_keeps_its_finished_children_results() {
    // From idle (and from both Running) 9 paths; with one child kept, 3.
    let (states, _, paths, names) = counts(&format!("{TIMED} tree T {{ parallel*(2) {{ a b }} }}"));
    assert_eq!((states, paths), (4, 9 + 3 + 3 + 9));
    assert_eq!(names, ["idle", "b", "a", "a, b"]);
    // A name says what is kept where two states would share one.
    let (_, _, _, names) =
        counts("leaves L { action a action b action d } tree T { parallel*(2) { a b d } }");
    assert!(
        names.contains(&"b [parallel*(2): a=S, parallel*(2): d=F]".to_owned())
            && names.contains(&"b [parallel*(2): a=F, parallel*(2): d=S]".to_owned()),
        "{names:?}"
    );
    // Without memory a finished child is ticked again: 9 paths from every state.
    let (states, _, paths, _) = counts(&format!("{TIMED} tree T {{ parallel(2) {{ a b }} }}"));
    assert_eq!((states, paths), (4, 4 * 9));
    // With threshold 1 a failure is kept too: b Running after a=F.
    let (_, _, _, names) = counts(&format!("{TIMED} tree T {{ parallel*(1) {{ a b }} }}"));
    assert!(names.contains(&"b".to_owned()), "{names:?}");
}

// ---- the brute force ----

/// Leaves that follow a list of choices (an index into the results a leaf can return)
/// and extend it with the first choice when it runs out, noting how many there were.
struct Chooser {
    choices: Vec<usize>,
    arities: Vec<usize>,
    at: usize,
    ticked: Vec<String>,
    /// The time the clock last gave.
    clock: Duration,
}

/// Past every duration the random trees use: a clock that jumps by it lets every
/// deadline pass, one that stands still lets none but those of zero pass.
pub(super) const JUMP: Duration = Duration::from_secs(3600);

impl Chooser {
    fn choose(&mut self, arity: usize) -> usize {
        if self.at == self.choices.len() {
            self.choices.push(0);
            self.arities.push(arity);
        }
        self.at += 1;
        self.choices[self.at - 1]
    }

    /// Moves to the next list of choices in counting order; false after the last.
    fn advance(&mut self) -> bool {
        while let (Some(choice), Some(&arity)) = (self.choices.last_mut(), self.arities.last()) {
            if *choice + 1 < arity {
                *choice += 1;
                self.at = 0;
                return true;
            }
            self.choices.pop();
            self.arities.pop();
        }
        false
    }
}

impl Leaves for Chooser {
    fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
        self.ticked.push(leaf.text());
        self.choose(2) == 0
    }

    fn action(&mut self, leaf: LeafCall<'_>) -> Status {
        self.ticked.push(leaf.text());
        [Status::Success, Status::Failure, Status::Running][self.choose(3)]
    }

    /// A clock that stands still or jumps past every deadline: with one timing node in
    /// the tree, every way time can go for it.
    fn now(&mut self) -> Duration {
        if self.choose(2) == 1 {
            self.clock += JUMP;
        }
        self.clock
    }
}

/// What a run did, node by node: each node's result and each halt, tick after tick.
/// Runs that differ only in clock readings that changed nothing (on a timing node's
/// start) do the same, so they are one path.
#[derive(Default)]
pub(super) struct Events(pub(super) Vec<(usize, u8)>);

impl crate::interpret::Observer for Events {
    fn exit(&mut self, node: &crate::ir::Node, _: usize, status: Status) {
        self.0
            .push((std::ptr::from_ref(node) as usize, status.letter() as u8));
    }

    fn halted(&mut self, node: &crate::ir::Node, _: usize) {
        self.0.push((std::ptr::from_ref(node) as usize, b'h'));
    }
}

/// What the interpreter does over every run of `ticks` ticks: how many different runs
/// there are, the root results seen in the last tick, and the leaves ticked.
fn brute_force(program: &Program, ticks: usize) -> (u128, Vec<Status>, Vec<String>) {
    let mut chooser = Chooser {
        choices: Vec::new(),
        arities: Vec::new(),
        at: 0,
        ticked: Vec::new(),
        clock: Duration::ZERO,
    };
    let mut runs = std::collections::HashSet::new();
    let mut results = Vec::new();
    loop {
        chooser.at = 0;
        chooser.clock = Duration::ZERO;
        let mut interpreter = Interpreter::new(program, 0);
        let mut last = Status::Running;
        let mut events = Events::default();
        for _ in 0..ticks {
            last = interpreter.tick_with(&mut chooser, &mut events);
            events.0.push((0, b'|'));
        }
        // Choices past the ones this run used belong to no run: drop them.
        chooser.choices.truncate(chooser.at);
        chooser.arities.truncate(chooser.at);
        runs.insert(events.0);
        if !results.contains(&last) {
            results.push(last);
        }
        if !chooser.advance() {
            break;
        }
    }
    let mut ticked = std::mem::take(&mut chooser.ticked);
    ticked.sort();
    ticked.dedup();
    results.sort_by_key(|s| s.letter());
    (runs.len() as u128, results, ticked)
}

/// What the FSM predicts: the runs of `ticks` ticks (walks weighted by paths, a finished
/// root starting again from the initial state) and the root results of the last tick.
fn predicted(exploration: &Exploration<'_>, ticks: usize) -> (u128, Vec<Status>) {
    let n = exploration.states.len();
    let mut ways = vec![0u128; n];
    ways[0] = 1;
    let mut results = Vec::new();
    let mut runs = 0;
    for tick in 1..=ticks {
        let mut next = vec![0u128; n];
        runs = 0;
        for t in &exploration.transitions {
            let weight = ways[t.from] * t.guard.paths().to_u128().unwrap();
            if weight == 0 {
                continue;
            }
            runs += weight;
            let (to, status) = match t.to {
                Target::State(s) => (s, Status::Running),
                Target::Success => (0, Status::Success),
                Target::Failure => (0, Status::Failure),
            };
            next[to] += weight;
            if tick == ticks && !results.contains(&status) {
                results.push(status);
            }
        }
        ways = next;
    }
    results.sort_by_key(|s| s.letter());
    (runs, results)
}

/// SplitMix64.
pub(super) struct Rng(pub(super) u64);

impl Rng {
    pub(super) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub(super) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A random node of at most depth 3 over the leaves of [`RANDOM_LEAVES`], with at most
/// `*timers` timing nodes (the count goes down as they are written).
pub(super) fn random_node(rng: &mut Rng, depth: usize, out: &mut String, timers: &mut usize) {
    let leaf = depth >= 3 || rng.below(3) == 0;
    if leaf {
        let names = ["c0", "c1", "a0", "a1", "a2", "set(1)", "set(2)"];
        out.push_str(names[rng.below(names.len())]);
        return;
    }
    match rng.below(9) {
        0..=3 => {
            let keyword = ["sequence", "fallback", "sequence*", "fallback*"][rng.below(4)];
            let children = 1 + rng.below(3);
            out.push_str(keyword);
            out.push_str(" {");
            for _ in 0..children {
                out.push(' ');
                random_node(rng, depth + 1, out, timers);
            }
            out.push_str(" }");
        }
        4 | 7 => {
            let children = 1 + rng.below(3);
            let star = if rng.below(2) == 0 { "" } else { "*" };
            out.push_str(&format!("parallel{star}({}) {{", 1 + rng.below(children)));
            for _ in 0..children {
                out.push(' ');
                random_node(rng, depth + 1, out, timers);
            }
            out.push_str(" }");
        }
        8 if *timers > 0 => {
            *timers -= 1;
            let timing = ["timeout", "delay"][rng.below(2)];
            let duration = ["0ms", "1s", "2s"][rng.below(3)];
            out.push_str(&format!("{timing}({duration}) "));
            random_node(rng, depth + 1, out, timers);
        }
        5 | 8 => {
            let decorator = ["invert", "force_success", "force_failure"][rng.below(3)];
            out.push_str(decorator);
            out.push(' ');
            random_node(rng, depth + 1, out, timers);
        }
        _ => {
            let decorator = ["retry", "repeat"][rng.below(2)];
            out.push_str(&format!("{decorator}({}) ", 1 + rng.below(3)));
            random_node(rng, depth + 1, out, timers);
        }
    }
}

/// The leaves block of the random trees.
pub(super) const RANDOM_LEAVES: &str = "leaves L { clock now condition c0 condition c1 \
    action a0 action a1 action a2 action set(x: u8) }";

#[test]
fn the_explorer_agrees_with_the_interpreter_over_every_path() {
    let mut rng = Rng(0x00B7_E7A1_0000_0012);
    let mut compared = 0;
    let mut timed = 0;
    for case in 0..400 {
        let mut body = String::new();
        // One timing node at most: a clock that stands or jumps gives every way time can
        // go for one deadline, and the counts must agree exactly. With several (every
        // fourth case) the abstraction of §6 has paths that no clock gives, so the
        // interpreter's runs must be among the explorer's.
        let several = case % 4 == 3;
        let mut timers = if several { 3 } else { 1 };
        random_node(&mut rng, 0, &mut body, &mut timers);
        let source = format!(
            "{RANDOM_LEAVES}
             tree T {{ {body} }}
             tree Unused {{ sequence {{ c0 c1 a0 a1 a2 set(1) set(2) }} }}"
        );
        let program = program(&source);
        let exploration = explore(&program, 0, Limits::default()).unwrap();
        let used: Vec<String> = exploration
            .flat
            .uses
            .iter()
            .zip(&exploration.ticked)
            .filter(|(_, ticked)| **ticked)
            .map(|(u, _)| u.text.clone())
            .collect();
        let mut used: Vec<String> = used;
        used.sort();
        used.dedup();
        // k ticks reach every state that a shortest way of k - 1 transitions reaches.
        let deepest = (0..exploration.states.len())
            .map(|s| exploration.way_to(s).len())
            .max()
            .unwrap_or(0);
        if program.reads_clock(0) {
            timed += 1;
        }
        for ticks in 1..=4 {
            let (runs, results) = predicted(&exploration, ticks);
            // The brute force also tries both ways of the clock on every tick that reads it.
            let tries = if program.reads_clock(0) {
                runs << ticks
            } else {
                runs
            };
            if tries > 8_000 {
                break;
            }
            let (brute_runs, brute_results, brute_ticked) = brute_force(&program, ticks);
            if several {
                assert!(brute_runs <= runs, "case {case}, {ticks} ticks: {body}");
                assert!(
                    brute_results.iter().all(|r| results.contains(r)),
                    "case {case}, {ticks} ticks: {body}"
                );
                assert!(
                    brute_ticked.iter().all(|t| used.contains(t)),
                    "case {case}: {body}"
                );
                continue;
            }
            assert_eq!(runs, brute_runs, "case {case}, {ticks} ticks: {body}");
            assert_eq!(results, brute_results, "case {case}, {ticks} ticks: {body}");
            if ticks > deepest {
                assert_eq!(brute_ticked, used, "case {case}: {body}");
            } else {
                assert!(
                    brute_ticked.iter().all(|t| used.contains(t)),
                    "case {case}: {body}"
                );
            }
            compared += 1;
        }
    }
    assert!(compared > 500, "only {compared} comparisons");
    assert!(timed > 60, "only {timed} trees with timing nodes");
}

#[test]
fn mermaid_labels_escape_what_mermaid_reads_as_html() {
    let program = program(
        r#"leaves L { action say(text: &'static str) }
           tree T { say("<b> & </b>") }"#,
    );
    let exploration = explore(&program, 0, Limits::default()).unwrap();
    let mermaid = fsm::mermaid(&exploration);
    // The state Running the action and every guard name it; none may hold raw markup.
    assert!(
        mermaid.contains("say(#quot;#lt;b#gt; #amp; #lt;/b#gt;#quot;)"),
        "{mermaid}"
    );
    let labels: Vec<&str> = mermaid
        .lines()
        .filter_map(|line| line.split_once(" : ").map(|(_, label)| label))
        .collect();
    assert!(
        labels
            .iter()
            .all(|label| !label.replace("<br/>", "").contains(['<', '>', '&'])),
        "{mermaid}"
    );
}

/// `parallel(threshold)` of `width` actions, or two `parallel(6)` of six in a
/// `parallel(2)`, each with `assert T { exclusive a0, a1 }`.
fn wide(root: &str) -> String {
    let mut source = String::from("leaves L {");
    for i in 0..12 {
        source.push_str(&format!(" action a{i}"));
    }
    source.push_str(&format!(
        " }} tree T {{ {root} }} assert T {{ exclusive a0, a1 }}"
    ));
    source
}

fn actions(range: std::ops::Range<usize>) -> String {
    range.map(|i| format!("a{i}")).collect::<Vec<_>>().join(" ")
}

#[test]
fn wide_parallels_stop_at_the_work_budget_in_bounded_memory() {
    // Each has a few thousand states and as many outcomes from each: the product, and the
    // guards it needs, exhausted gigabytes before the budget.
    let trees = [
        format!("parallel(1) {{ {} }}", actions(0..11)),
        format!("parallel(10) {{ {} }}", actions(0..10)),
        format!(
            "parallel(2) {{ parallel(6) {{ {} }} parallel(6) {{ {} }} }}",
            actions(0..6),
            actions(6..12)
        ),
    ];
    let limits = Limits {
        work: 100_000,
        ..Limits::default()
    };
    for root in &trees {
        let program = program(&wide(root));
        let error = verify::verify(&program, 0, limits).unwrap_err();
        assert_eq!(
            error,
            ExploreError::TooMuchWork {
                tree: "T".into(),
                limit: 100_000
            },
            "{root}"
        );
        assert!(
            error
                .to_string()
                .starts_with("exploring tree `T` takes more than 100000 steps"),
            "{error}"
        );
        // In a build, that is a warning saying what was not proved, not an error.
        let proofs = verify::prove_within(&program, limits);
        assert_eq!(proofs.len(), 1, "{proofs:?}");
        assert_eq!(proofs[0].code, crate::Code::ProofBudget);
        assert!(!proofs[0].is_error());
        assert!(
            proofs[0]
                .message
                .contains("the properties of tree `T` are not proved"),
            "{proofs:?}"
        );
    }
}

#[test]
fn a_build_proves_within_a_tenth_of_the_work_of_btc_verify() {
    assert_eq!(Limits::proofs().work, PROOF_WORK);
    const { assert!(PROOF_WORK < MAX_WORK) };
    // 2^7 states and as many outcomes from each: within btc verify's budget, past a
    // build's, where it is a warning that names both budgets, not a refutation.
    let program = program(&wide(&format!("parallel(1) {{ {} }}", actions(0..7))));
    let report = verify::verify(&program, 0, Limits::default()).expect("within MAX_WORK");
    // `btc verify` decides it: both can be Running after the first tick.
    assert!(report.verdicts[0].undecided.is_none());
    assert!(report.verdicts[0].counterexample.is_some());
    let proofs = verify::prove(&program);
    let budget: Vec<_> = proofs
        .iter()
        .filter(|d| d.code == crate::Code::ProofBudget)
        .collect();
    assert_eq!(budget.len(), 1, "{proofs:?}");
    assert!(!budget[0].is_error());
    assert!(
        budget[0]
            .message
            .contains(&format!("more than {PROOF_WORK} steps")),
        "{proofs:?}"
    );
    let help = budget[0].help.as_deref().unwrap_or_default();
    assert!(
        help.contains("`btc verify FILE --tree T` takes up to 1000000") && help.contains("W0235"),
        "{help}"
    );
}
