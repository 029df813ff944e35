//! The proof that no variable is read before it is written (LANGUAGE.md §7), against
//! brute force on random trees with memory nodes, retries, repeats, parallels, subtree
//! ports and timing nodes.
//!
//! Brute force runs the interpreter on every history of up to `TICKS` ticks (every
//! result of every leaf, and for timing nodes a clock that stands still or jumps an
//! hour), records each read that finds its variable unwritten, and merges histories
//! that reach the same interpreter state. Every read it finds must be one the proof
//! reports (the proof misses nothing brute force can see), and every read the proof
//! reports must be reached by replaying its counterexample in the interpreter (the
//! proof reports nothing that cannot happen; for trees with timing nodes, whose
//! deadlines the proof abstracts, when the counterexample is realisable).

use std::collections::{BTreeSet, HashSet};
use std::time::Duration;

use bt_dsl::ast::Span;
use bt_dsl::explore::written::{Outcome, prove_tree};
use bt_dsl::explore::{Limits, Lit};
use bt_dsl::interpret::{Interpreter, LeafCall, Leaves, Status};

const TICKS: usize = 4;

/// SplitMix64: a fixed seed gives the same trees on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The names a tree's uses may read, and those they may write.
struct Names {
    read: Vec<&'static str>,
    write: Vec<&'static str>,
    subtree: bool,
}

fn node(rng: &mut Rng, names: &Names, depth: usize, leaves: &mut usize, out: &mut String) {
    let pick = |rng: &mut Rng, from: &[&'static str]| from[rng.below(from.len())];
    if depth == 0 || *leaves >= 4 || rng.below(3) == 0 {
        *leaves += 1;
        let text = match rng.below(if names.subtree { 7 } else { 6 }) {
            0 => format!("r({})", pick(rng, &names.read)),
            1 => format!("w({})", pick(rng, &names.write)),
            2 => format!("rw({})", pick(rng, &names.write)),
            3 => format!("c({})", pick(rng, &names.read)),
            4 => format!("cw({})", pick(rng, &names.write)),
            5 => "n".to_owned(),
            _ => format!(
                "Sub({}, {})",
                pick(rng, &names.write),
                pick(rng, &names.read)
            ),
        };
        out.push_str(&text);
        out.push(' ');
        return;
    }
    let head = match rng.below(11) {
        0 | 1 => "sequence",
        2 | 3 => "fallback",
        4 => "sequence*",
        5 => "fallback*",
        6 => "parallel(1)",
        7 => "parallel*(1)",
        8 => "retry(2)",
        9 => "repeat(2)",
        _ => ["invert", "delay(1s)", "timeout(1s)"][rng.below(3)],
    };
    if matches!(
        head,
        "retry(2)" | "repeat(2)" | "invert" | "delay(1s)" | "timeout(1s)"
    ) {
        out.push_str(head);
        out.push(' ');
        node(rng, names, depth - 1, leaves, out);
        return;
    }
    out.push_str(head);
    out.push_str(" { ");
    for _ in 0..2 + rng.below(2) {
        node(rng, names, depth - 1, leaves, out);
    }
    out.push_str("} ");
}

fn source(rng: &mut Rng) -> String {
    let sub = Names {
        read: vec!["x", "y", "s"],
        write: vec!["x", "s"],
        subtree: false,
    };
    let main = Names {
        read: vec!["a", "b", "k"],
        write: vec!["a", "b", "k"],
        subtree: true,
    };
    let mut sub_body = String::new();
    node(rng, &sub, 2, &mut 0, &mut sub_body);
    let mut main_body = String::new();
    node(rng, &main, 3, &mut 0, &mut main_body);
    format!(
        "leaves L {{ clock now condition c(v: in u8) condition cw(v: out u8) action r(v: in u8) \
         action w(v: out u8) action rw(v: inout u8) action n }}\n\
         tree Sub(x: inout u8, y: in u8) {{ var s: u8 {sub_body}}}\n\
         pub tree Main {{ var a: u8 var b: u8 var k: u8 = 1 {main_body}}}\n"
    )
}

/// Leaves that answer with the choices of one history, recording how many each call had.
struct Chooser {
    choices: Vec<usize>,
    at: usize,
    arity: Vec<usize>,
    /// The clock's jumps, one per tick so far.
    time: Duration,
}

impl Chooser {
    fn choose(&mut self, arity: usize) -> usize {
        let choice = self.choices.get(self.at).copied().unwrap_or(0);
        if self.at == self.arity.len() {
            self.arity.push(arity);
        }
        self.at += 1;
        choice
    }
}

impl Leaves for Chooser {
    fn condition(&mut self, _leaf: LeafCall<'_>) -> bool {
        self.choose(2) == 0
    }
    fn action(&mut self, _leaf: LeafCall<'_>) -> Status {
        [Status::Success, Status::Failure, Status::Running][self.choose(3)]
    }
    fn now(&mut self) -> Duration {
        self.time
    }
}

/// Every read brute force finds unwritten within `TICKS` ticks, by span.
fn brute_force(program: &bt_dsl::ir::Program, tree: usize) -> BTreeSet<(usize, usize)> {
    let mut found = BTreeSet::new();
    let mut layer = vec![(Interpreter::new(program, tree), Duration::ZERO)];
    let mut seen: HashSet<String> = HashSet::new();
    for _ in 0..TICKS {
        let mut next = Vec::new();
        for (interpreter, time) in &layer {
            // Each way the clock goes, then each choice of every leaf, as an odometer.
            for jump in [Duration::ZERO, Duration::from_secs(3600)] {
                let mut choices: Vec<usize> = Vec::new();
                loop {
                    let mut run = interpreter.clone();
                    let mut leaves = Chooser {
                        choices: choices.clone(),
                        at: 0,
                        arity: Vec::new(),
                        time: *time + jump,
                    };
                    run.tick(&mut leaves);
                    run.take_written();
                    for (_, span) in run.variables().take_unwritten_reads() {
                        found.insert((span.start, span.end));
                    }
                    let key = format!("{:?}|{:?}", run_state(&run), *time + jump);
                    if seen.insert(key) {
                        next.push((run, *time + jump));
                    }
                    // The next history: the last choice that can go up goes up, and
                    // the choices after it start again from the first.
                    let mut used: Vec<usize> = (0..leaves.arity.len())
                        .map(|i| choices.get(i).copied().unwrap_or(0))
                        .collect();
                    let Some(i) = (0..used.len())
                        .rev()
                        .find(|&i| used[i] + 1 < leaves.arity[i])
                    else {
                        break;
                    };
                    used[i] += 1;
                    used.truncate(i + 1);
                    let chosen = used;
                    choices = chosen;
                }
            }
        }
        layer = next;
    }
    found
}

/// What distinguishes interpreter states: its state and the written bits, as text.
fn run_state(run: &Interpreter<'_>) -> String {
    run.state_text()
}

/// Leaves that replay one counterexample: each call takes the next result.
struct Replay {
    results: Vec<Status>,
    at: usize,
}

impl Leaves for Replay {
    fn condition(&mut self, _leaf: LeafCall<'_>) -> bool {
        self.action(_leaf) == Status::Success
    }
    fn action(&mut self, _leaf: LeafCall<'_>) -> Status {
        let status = self
            .results
            .get(self.at)
            .copied()
            .unwrap_or(Status::Failure);
        self.at += 1;
        status
    }
}

fn replays(program: &bt_dsl::ir::Program, tree: usize, ticks: &[Vec<Lit>], span: &Span) -> bool {
    let mut run = Interpreter::new(program, tree);
    for lits in ticks {
        let results = lits
            .iter()
            .filter_map(|lit| match lit {
                Lit::Leaf { status, .. } => Some(*status),
                Lit::Time { .. } => None,
            })
            .collect();
        run.tick(&mut Replay { results, at: 0 });
        if run
            .variables()
            .take_unwritten_reads()
            .iter()
            .any(|(_, s)| s == span)
        {
            return true;
        }
    }
    false
}

#[test]
fn the_proof_agrees_with_brute_force_on_random_trees() {
    let mut rng = Rng(0x5EED_0007);
    let (mut refuted, mut proved, mut checked) = (0, 0, 0);
    for _ in 0..40 {
        let source = source(&mut rng);
        let compilation = bt_dsl::compile(&source);
        let Some(program) = compilation.program else {
            continue;
        };
        let tree = program
            .source_trees()
            .find(|(_, t)| t.name.name == "Main")
            .map(|(i, _)| i)
            .expect("Main");
        checked += 1;
        let timing = source.contains("delay") || source.contains("timeout");
        let brute = brute_force(&program, tree);
        match prove_tree(&program, tree, Limits::default()) {
            Outcome::Proved => {
                proved += 1;
                assert!(
                    brute.is_empty(),
                    "brute force found {brute:?}, the proof none:\n{source}"
                );
            }
            Outcome::Refuted(reads) => {
                refuted += 1;
                let spans: BTreeSet<(usize, usize)> =
                    reads.iter().map(|r| (r.span.start, r.span.end)).collect();
                assert!(
                    brute.is_subset(&spans),
                    "brute force found {brute:?}, the proof {spans:?}:\n{source}"
                );
                for read in &reads {
                    // The replay gives the leaves' results, not the clock's times.
                    if !timing {
                        assert!(
                            replays(&program, tree, &read.counterexample.ticks, &read.span),
                            "the counterexample for {:?} does not reach it:\n{source}",
                            read.span
                        );
                    }
                }
            }
            Outcome::Undecided { reason, .. } => panic!("{reason}:\n{source}"),
        }
    }
    // The generator makes both kinds, and most trees compile.
    assert!(checked >= 25, "{checked} trees compiled");
    assert!(
        refuted >= 3 && proved >= 3,
        "{refuted} refuted, {proved} proved"
    );
}
