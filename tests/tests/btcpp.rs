//! Exported trees run in the real BehaviorTree.CPP 4 and tick as the interpreter does.
//!
//! Every tree of every example (but those that read the clock, whose timing nodes run on
//! the wall clock there) and random trees of the differential test's generator
//! (`bt_tests::random_trees`, without timing nodes and states: see `FOR_BTCPP`) is exported with `bt_dsl::xml::export`, loaded into
//! BehaviorTree.CPP through its Python bindings (PyPI `behaviortreepy`, in a virtual
//! environment under `target/`, made on first use) by `tests/btcpp/harness.py`, and
//! ticked with scripted leaves; the interpreter runs the same tree against the same
//! script. Every tick must agree on the root's status, the leaves ticked in order with
//! what they returned, and the halts in order; so must each halt of the whole tree.
//! Trees with parameters are among them (about half the random trees), exported once and
//! used through `<SubTree>` ports.
//!
//! Where the two differ by design (`docs/interop.md`), the exporter warns (W0204, W0205):
//! trees with such a warning are only checked to load, and every tree on which the two
//! disagree must have one.
//!
//! The engine counts as missing, and the test is skipped with a line saying why (or
//! fails under `BT_REQUIRE_ENGINES`, see [`engine`]), when there is no `python3` on
//! `PATH`, when it cannot make a virtual environment (Debian's `python3-venv` is not
//! installed), or when pip cannot install the bindings (no access to PyPI, or no wheel
//! for this Python). Once they are installed, a failure to run them is a failure.

#[path = "../../bt-dsl/tests/support/engine.rs"]
mod engine;

use std::collections::HashSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use bt_dsl::interpret::{Status, call_text};
use bt_dsl::ir::{Node, Program, Tree};
use bt_tests::diff::{Script, Step, StepKind, run_interpreted};
use bt_tests::random_trees::{self, Nodes, Rng, TICKS};
use serde_json::{Value, json};

/// The version of the bindings the test was written against (BehaviorTree.CPP 4).
const BINDINGS: &str = "behaviortreepy==0.1.4";

/// The seed of the random trees without the nodes that differ.
const PLAIN_SEED: u64 = 0xB7C9_9000_0000_0002;

/// How many random trees without those nodes; about half of them have tree parameters.
const PLAIN_CASES: usize = 2 * random_trees::CASES;

/// How many trees without a warning must be compared tick by tick.
const MIN_COMPARED_TREES: usize = 200;

/// How many scripts each example tree runs against.
const EXAMPLE_SCRIPTS: usize = 6;

/// One tree to export and run.
struct Case {
    /// Where it comes from, for messages.
    label: String,
    source: String,
    tree: String,
    scripts: Vec<Script>,
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The virtual environment's python with the bindings installed, made on first use;
/// `None` when the engine is missing (the test is then skipped, see [`engine::missing`]).
fn python() -> Option<PathBuf> {
    let Some(python3) = engine::on_path(&["python3"]) else {
        engine::missing(
            "`python3` is not on PATH",
            "apt install python3 python3-venv, or run .ci/run",
        );
        return None;
    };
    let venv = workspace().join("target/btcpp-venv");
    let python = venv.join("bin/python");
    let has_bindings = |python: &Path| {
        Command::new(python)
            .args(["-c", "import behaviortreepy"])
            .output()
            .is_ok_and(|out| out.status.success())
    };
    if has_bindings(&python) {
        return Some(python);
    }
    // The last line a failed command wrote, which says why.
    let why = |output: &std::process::Output| {
        let stderr = String::from_utf8_lossy(&output.stderr);
        stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("")
            .trim()
            .to_owned()
    };
    let run = |command: &mut Command| {
        command
            .output()
            .unwrap_or_else(|error| panic!("cannot run {command:?} ({error})"))
    };
    // Debian's python3 makes no virtual environment without python3-venv (ensurepip).
    let made = run(Command::new(&python3).args(["-m", "venv"]).arg(&venv));
    if !made.status.success() {
        engine::missing(
            &format!("`python3 -m venv` failed: {}", why(&made)),
            "apt install python3-venv, or run .ci/run",
        );
        return None;
    }
    let installed = run(Command::new(&python).args(["-m", "pip", "install", "--quiet", BINDINGS]));
    if !installed.status.success() {
        engine::missing(
            &format!("pip could not install {BINDINGS}: {}", why(&installed)),
            "it is fetched from PyPI, so the machine needs access to it; or run .ci/run",
        );
        return None;
    }
    assert!(
        has_bindings(&python),
        "{BINDINGS} installed but cannot be imported"
    );
    Some(python)
}

/// Every leaf element of the exported document, in document order (the trees as
/// written, each node before its children), as the harness reads it: the leaf's name and
/// its arguments, each written out or, for a tree parameter, the port it is read from.
fn document_uses(program: &Program) -> Vec<Value> {
    fn walk(node: &Node, owner: &Tree, program: &Program, out: &mut Vec<Value>) {
        if let Node::Leaf { decl, args, .. } = node {
            let args: Vec<Value> = args
                .iter()
                .map(|arg| match owner.param(arg) {
                    Some(index) => json!({ "port": owner.params[index].0.name }),
                    None => json!({ "text": arg.text }),
                })
                .collect();
            out.push(json!({ "name": program.leaf(*decl).name.name, "args": args }));
        }
        for child in node.children() {
            walk(child, owner, program, out);
        }
    }
    let mut out = Vec::new();
    for (_, tree) in program.source_trees() {
        walk(&tree.root, tree, program, &mut out);
    }
    out
}

/// The distinct call texts that ticking tree `tree` can reach, through its subtrees,
/// with whether each is a condition.
fn reachable_uses(program: &Program, tree: usize) -> Vec<(String, bool)> {
    fn walk(
        node: &Node,
        program: &Program,
        seen: &mut HashSet<String>,
        out: &mut Vec<(String, bool)>,
    ) {
        match node {
            Node::Leaf { decl, args, .. } => {
                let decl = program.leaf(*decl);
                let text = call_text(&decl.name.name, args);
                if seen.insert(text.clone()) {
                    out.push((text, decl.kind == bt_dsl::ast::LeafKind::Condition));
                }
            }
            Node::Subtree { tree, .. } => walk(&program.trees[*tree].root, program, seen, out),
            _ => {}
        }
        for child in node.children() {
            walk(child, program, seen, out);
        }
    }
    let mut out = Vec::new();
    walk(
        &program.trees[tree].root,
        program,
        &mut HashSet::new(),
        &mut out,
    );
    out
}

fn leak<T>(value: T) -> &'static T {
    Box::leak(Box::new(value))
}

/// A script giving each of `uses` a random list, from `rng`.
fn random_script(uses: &[(String, bool)], rng: &mut Rng, halt: bool) -> Script {
    let lists: Vec<(&'static str, &'static str)> = uses
        .iter()
        .map(|(text, condition)| {
            let letters: String = (0..random_trees::LIST_LEN)
                .map(|_| {
                    let choices: &[char] = if *condition {
                        &['S', 'F']
                    } else {
                        &['S', 'F', 'R', 'R']
                    };
                    choices[rng.below(choices.len())]
                })
                .collect();
            (leak(text.clone()).as_str(), leak(letters).as_str())
        })
        .collect();
    let json: serde_json::Map<String, Value> = lists
        .iter()
        .map(|(key, letters)| {
            (
                key.to_string(),
                json!(letters.chars().map(String::from).collect::<Vec<_>>()),
            )
        })
        .collect();
    let json = Value::Object(json).to_string();
    Script {
        json: leak(json).as_str(),
        lists: Box::leak(lists.into_boxed_slice()),
        halt_after: halt.then(|| 1 + rng.below(TICKS)),
        clock: None,
    }
}

fn example_cases() -> Vec<Case> {
    let dir = workspace().join("examples/trees");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("examples/trees")
        .map(|entry| entry.expect("an entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "bt"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty());
    let mut rng = Rng::new(0xB7C9_9000_0000_0001);
    let mut cases = Vec::new();
    for path in paths {
        let source = std::fs::read_to_string(&path).expect("a readable example");
        let (compilation, sources) = bt_dsl::sources::compile_file(
            &path.display().to_string(),
            &path,
            &source,
            &mut bt_dsl::sources::FileSystem,
        );
        let program = compilation
            .program
            .unwrap_or_else(|| panic!("{} does not compile", path.display()));
        for (index, tree) in program.trees.iter().enumerate() {
            // BehaviorTree.CPP's Timeout and Delay run on its wall clock, which a script
            // cannot set: trees that read the clock are left out (the interpreter and
            // the generated code agree on them in the differential test).
            if program.reads_clock(index) {
                continue;
            }
            assert_eq!(
                sources.files.len(),
                1,
                "{}: the interpreter's side compiles the file's text alone",
                path.display()
            );
            let uses = reachable_uses(&program, index);
            let scripts = (0..EXAMPLE_SCRIPTS)
                .map(|i| random_script(&uses, &mut rng, i % 2 == 1))
                .collect();
            cases.push(Case {
                label: format!("{} tree {}", path.display(), tree.name.name),
                source: source.clone(),
                tree: tree.name.name.clone(),
                scripts,
            });
        }
    }
    cases
}

/// The nodes of the random trees here: no `timeout` or `delay`, whose clock is the wall
/// clock in BehaviorTree.CPP and a script's in the interpreter, and no actions with a
/// per-use state, which the differential test's leaves let change what they return
/// (BehaviorTree.CPP's scripted leaves have no state).
const FOR_BTCPP: Nodes = Nodes {
    timing: false,
    states: false,
    ..Nodes::ALL
};

/// The random trees of the differential test, with the nodes of [`FOR_BTCPP`]; and [`PLAIN_CASES`]
/// without `parallel`, `parallel*`, `retry` and `repeat`, the nodes that differ, so that many trees
/// are compared tick by tick.
fn random_cases() -> Vec<Case> {
    let plain = Nodes {
        parallel: false,
        memory_parallel: false,
        loops: false,
        ..FOR_BTCPP
    };
    let specs = random_trees::cases_from(random_trees::SEED, random_trees::CASES, FOR_BTCPP)
        .into_iter()
        .map(|spec| ("random", spec));
    let plain_specs = random_trees::cases_from(PLAIN_SEED, PLAIN_CASES, plain)
        .into_iter()
        .map(|spec| ("random without parallel/retry/repeat", spec));
    specs
        .chain(plain_specs)
        .enumerate()
        .map(|(index, (kind, spec))| Case {
            label: format!("{kind} case {index}: {}", spec.tree),
            source: spec.source(),
            tree: spec.tree.clone(),
            scripts: spec
                .scripts
                .iter()
                .map(|script| {
                    let lists: Vec<(&'static str, &'static str)> = script
                        .entries
                        .iter()
                        .map(|(key, _, letters)| {
                            (leak(key.clone()).as_str(), leak(letters.clone()).as_str())
                        })
                        .collect();
                    Script {
                        json: leak(script.to_json()).as_str(),
                        lists: Box::leak(lists.into_boxed_slice()),
                        halt_after: script.halt_after,
                        clock: None,
                    }
                })
                .collect(),
        })
        .collect()
}

fn letter(status: Status) -> String {
    status.letter().to_string()
}

/// A step as the harness prints it.
fn step_json(step: &Step) -> Value {
    json!({
        "status": step.status.map(letter),
        "ticked": step.ticked.iter().map(|(text, s)| json!([text, letter(*s)])).collect::<Vec<_>>(),
        "halted": step.halted,
    })
}

fn describe(kind: StepKind) -> String {
    match kind {
        StepKind::Tick(n) => format!("tick {n}"),
        StepKind::Halt => "the halt of the tree".to_owned(),
    }
}

#[test]
fn exported_trees_tick_in_behaviortree_cpp_as_in_the_interpreter() {
    let Some(python) = python() else {
        return;
    };
    let cases: Vec<Case> = example_cases().into_iter().chain(random_cases()).collect();
    assert!(cases.len() >= 200 + 3, "{} cases", cases.len());
    // Trees with parameters are exported once, their uses as `<SubTree>`s with ports.
    let with_parameters: Vec<bool> = cases
        .iter()
        .map(|case| {
            let program = bt_dsl::compile(&case.source).program;
            program.is_some_and(|p| p.trees.iter().any(|tree| tree.is_template()))
        })
        .collect();

    // Export every case, and note which carry a warning about a difference.
    let mut requests = Vec::new();
    let mut warned = Vec::new();
    let mut expected = Vec::new();
    for case in &cases {
        let program = bt_dsl::compile(&case.source)
            .program
            .unwrap_or_else(|| panic!("{} does not compile", case.label));
        let xml = bt_dsl::xml::export(&program, &case.source, Some(&case.tree))
            .expect("the tree exports");
        warned.push(!bt_dsl::xml::differences(&program).is_empty());
        let runs: Vec<Vec<Step>> = case
            .scripts
            .iter()
            .map(|script| {
                run_interpreted(&case.source, &case.tree, script)
                    .unwrap_or_else(|error| panic!("{}: {error}", case.label))
            })
            .collect();
        expected.push(runs);
        let scripts: Vec<Value> = case
            .scripts
            .iter()
            .map(|script| {
                let lists: serde_json::Map<String, Value> = script
                    .lists
                    .iter()
                    .map(|(key, letters)| (key.to_string(), json!(letters)))
                    .collect();
                json!({ "lists": lists, "halt_after": script.halt_after })
            })
            .collect();
        requests.push(json!({
            "xml": xml,
            "uses": document_uses(&program),
            "scripts": scripts,
            "ticks": TICKS,
        }));
    }

    let harness = workspace().join("tests/btcpp/harness.py");
    let mut child = Command::new(&python)
        .arg(&harness)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the harness starts");
    let request = json!({ "cases": requests }).to_string();
    child
        .stdin
        .take()
        .expect("a stdin")
        .write_all(request.as_bytes())
        .expect("the harness reads its request");
    let output = child.wait_with_output().expect("the harness finishes");
    assert!(output.status.success(), "the harness failed");
    let response: Value = serde_json::from_slice(&output.stdout).expect("the harness prints JSON");
    let results = response["results"].as_array().expect("results");
    assert_eq!(results.len(), cases.len());

    let compared_trees = warned.iter().filter(|warned| !**warned).count();
    assert!(
        compared_trees >= MIN_COMPARED_TREES,
        "only {compared_trees} trees without a warning to compare"
    );
    let compared_with_parameters = warned
        .iter()
        .zip(&with_parameters)
        .filter(|(warned, parameters)| !**warned && **parameters)
        .count();
    assert!(
        compared_with_parameters >= MIN_COMPARED_TREES / 2,
        "only {compared_with_parameters} trees with parameters and without a warning to compare"
    );
    let mut failures = Vec::new();
    let (mut agreed, mut differed_with_warning, mut runs_total) = (0, 0, 0);
    assert_eq!(results.len(), cases.len(), "a result per tree");
    for (((case, runs), expected), warned) in cases.iter().zip(results).zip(&expected).zip(&warned)
    {
        let runs = runs.as_array().expect("runs");
        assert_eq!(
            runs.len(),
            case.scripts.len(),
            "{}: a run per script",
            case.label
        );
        assert_eq!(expected.len(), case.scripts.len(), "{}", case.label);
        for (script, (run, steps)) in case.scripts.iter().zip(runs.iter().zip(expected)) {
            runs_total += 1;
            if let Some(error) = run.get("error") {
                failures.push(format!(
                    "{}: BehaviorTree.CPP refused the tree: {error}",
                    case.label
                ));
                continue;
            }
            let theirs = run["steps"].as_array().expect("steps");
            let first_difference = steps
                .iter()
                .zip(theirs)
                .find(|(ours, theirs)| step_json(ours) != **theirs)
                .map(|(ours, theirs)| (describe(ours.kind), step_json(ours), theirs.clone()))
                .or_else(|| {
                    (steps.len() != theirs.len()).then(|| {
                        (
                            "the number of steps".to_owned(),
                            json!(steps.len()),
                            json!(theirs.len()),
                        )
                    })
                });
            match (first_difference, warned) {
                (None, _) => agreed += 1,
                (Some(_), true) => differed_with_warning += 1,
                (Some((at, ours, theirs)), false) => failures.push(format!(
                    "{}: BehaviorTree.CPP differs from the interpreter at {at}, and the export \
                     gave no warning\n  ours:   {ours}\n  theirs: {theirs}\n  script: {}\n  source:\n{}",
                    case.label, script.json, case.source
                )),
            }
        }
    }
    eprintln!(
        "BehaviorTree.CPP: {} trees ({} with tree parameters; {compared_trees} without a \
         warning, {compared_with_parameters} of them with tree parameters), {runs_total} runs \
         of {TICKS} ticks: {agreed} agreed, {differed_with_warning} differed where the export \
         warned",
        cases.len(),
        with_parameters.iter().filter(|p| **p).count(),
    );
    assert!(
        failures.is_empty(),
        "{} of {runs_total} runs failed; the first:\n{}",
        failures.len(),
        failures[0]
    );
}

/// Every `.bt` of the examples and of the valid and XML fixtures of `bt-dsl`, exported
/// whole with what only the language has (`state`, `ensures`, `assert` items, doc
/// comments, visibilities, the clock, typed `<SubTree>` models, `_memory="false"`), as
/// `btc export` writes it: BehaviorTree.CPP loads each document, model included, and
/// makes an instance of every tree. The trees that read the clock are among them: they
/// are loaded, not ticked.
#[test]
fn every_exported_program_loads_in_behaviortree_cpp() {
    let Some(python) = python() else {
        eprintln!(
            "\n\nSKIPPED: python3 is not installed, so exported programs were NOT loaded in \
             BehaviorTree.CPP.\n"
        );
        return;
    };
    let mut labels = Vec::new();
    let mut requests = Vec::new();
    for dir in [
        "examples/trees",
        "bt-dsl/tests/fixtures/valid",
        "bt-dsl/tests/fixtures/xml",
    ] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(workspace().join(dir))
            .expect("a directory of sources")
            .map(|entry| entry.expect("an entry").path())
            .filter(|path| path.extension().is_some_and(|ext| ext == "bt"))
            .collect();
        paths.sort();
        for path in paths {
            let text = std::fs::read_to_string(&path).expect("a readable source");
            let (compilation, sources) = bt_dsl::sources::compile_file(
                &path.display().to_string(),
                &path,
                &text,
                &mut bt_dsl::sources::FileSystem,
            );
            let program = compilation
                .program
                .unwrap_or_else(|| panic!("{} does not compile", path.display()));
            let first = program.source_trees().next().expect("a tree").1;
            let xml = bt_dsl::xml::export(&program, &sources.text, None)
                .or_else(|_| bt_dsl::xml::export(&program, &sources.text, Some(&first.name.name)))
                .expect("the program exports");
            labels.push(path.display().to_string());
            requests.push(json!({
                "xml": xml,
                "uses": document_uses(&program),
                "scripts": [],
                "load": true,
                "ticks": 0,
            }));
        }
    }
    assert!(requests.len() >= 8, "{} sources", requests.len());
    let mut child = Command::new(&python)
        .arg(workspace().join("tests/btcpp/harness.py"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("the harness starts");
    child
        .stdin
        .take()
        .expect("a stdin")
        .write_all(json!({ "cases": requests }).to_string().as_bytes())
        .expect("the harness reads its request");
    let output = child.wait_with_output().expect("the harness finishes");
    assert!(output.status.success(), "the harness failed");
    let response: Value = serde_json::from_slice(&output.stdout).expect("the harness prints JSON");
    let results = response["results"].as_array().expect("results");
    assert_eq!(results.len(), labels.len(), "a result per program");
    let refused: Vec<String> = labels
        .iter()
        .zip(results)
        .filter_map(|(label, runs)| {
            let run = &runs.as_array().expect("runs")[0];
            run.get("error").map(|error| format!("{label}: {error}"))
        })
        .collect();
    assert!(
        refused.is_empty(),
        "BehaviorTree.CPP refused:\n{}",
        refused.join("\n")
    );
    eprintln!("BehaviorTree.CPP loaded {} exported programs", labels.len());
}
