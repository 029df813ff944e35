//! Reading a long script (`btc run --script`) and importing a long XML document (`btc
//! import`: many actions, many attributes on one element, many siblings on one line),
//! each at a size N and at 4N in one run: linear code takes four times as long
//! at 4N, code that scans from the start for each line number sixteen times. Run with
//! `cargo bench -p bt-dsl --bench linear`.

use std::fmt::Write;

use bt_dsl::interpret::ScriptedLeaves;

fn main() {
    divan::main();
}

/// Statuses in the script: 800,000 (7.2 MB), and four times as many (28.8 MB, past the
/// 26 MB script that scanning for lines never finished).
const STATUSES: &[usize] = &[800_000, 3_200_000];
/// Uses of one leaf with distinct arguments, and a key in the script for each.
const KEYED_USES: &[usize] = &[5_000, 20_000];
/// Actions in the document: the 40,000 (9.5 MB here), and four times as many
/// (38 MB, past the 37 MB document that scanning for lines never finished).
const ACTIONS: &[usize] = &[40_000, 160_000];

/// Attributes on one element: the 40,000, and four times as many.
const ATTRIBUTES: &[usize] = &[40_000, 160_000];
/// Sibling leaves on one line: the 70,000, and four times as many.
const SIBLINGS: &[usize] = &[70_000, 280_000];

/// A script of `n` statuses for the four leaves of a door tree, one per line.
fn script(n: usize) -> String {
    let mut out = String::from("{\n");
    for (i, leaf) in ["door_open", "open_door", "walk_through", "knock"]
        .iter()
        .enumerate()
    {
        let statuses = vec![if i == 0 { "\"F\"" } else { "\"R\"" }; n / 4];
        let comma = if i == 3 { "" } else { "," };
        writeln!(
            out,
            "  \"{leaf}\": [\n    {}\n  ]{comma}",
            statuses.join(",\n    ")
        )
        .unwrap();
    }
    out.push('}');
    out
}

/// A document of `n` actions with two ports each, 1,000 to a tree (the trees used in
/// a chain from the main one), with a model.
fn document(n: usize) -> String {
    let mut out = String::from("<root BTCPP_format=\"4\" main_tree_to_execute=\"T0\">\n");
    let trees = n.div_ceil(1_000);
    for t in 0..trees {
        writeln!(out, "  <BehaviorTree ID=\"T{t}\">\n    <Sequence>").unwrap();
        for i in 0..1_000.min(n - t * 1_000) {
            writeln!(
                out,
                "      <MoveArm name=\"step {i} of tree {t}: move the arm to the home pose at this speed, \
                 then wait for the controller to settle before the next step begins, as the safety \
                 rules of the work cell require it\" \
                 speed=\"{}\" target=\"Pose::Home\"/>",
                i % 7
            )
            .unwrap();
        }
        if t + 1 < trees {
            writeln!(out, "      <SubTree ID=\"T{}\"/>", t + 1).unwrap();
        }
        out.push_str("    </Sequence>\n  </BehaviorTree>\n");
    }
    out.push_str(
        "  <TreeNodesModel>\n    <Action ID=\"MoveArm\">\n      \
         <input_port name=\"speed\" type=\"int\"/>\n      \
         <input_port name=\"target\" type=\"Pose\"/>\n    </Action>\n  </TreeNodesModel>\n</root>\n",
    );
    out
}

#[divan::bench(args = STATUSES, sample_count = 10, sample_size = 1)]
fn run_script_statuses(bencher: divan::Bencher, n: usize) {
    let source = "leaves Door { condition door_open action open_door action walk_through action knock }\n\
                  tree Enter { sequence { fallback { door_open open_door } walk_through knock } }";
    let program = bt_dsl::compile(source)
        .program
        .expect("the door tree compiles");
    let json = script(n);
    bencher.bench(|| {
        ScriptedLeaves::from_json(&program, 0, divan::black_box(&json)).expect("the script fits")
    });
}

/// A tree of `n` uses `go(0)` .. `go(n - 1)` and a script with a key for each use: fitting
/// the keys to the uses looks each one up instead of searching all the others.
#[divan::bench(args = KEYED_USES, sample_count = 5, sample_size = 1)]
fn run_script_keys(bencher: divan::Bencher, n: usize) {
    let mut source = String::from("leaves Robot { action go(step: u32) }\ntree Walk { sequence {");
    for i in 0..n {
        write!(source, " go({i})").unwrap();
    }
    source.push_str(" } }");
    let program = bt_dsl::compile(&source)
        .program
        .expect("the walk tree compiles");
    let mut json = String::from("{");
    for i in 0..n {
        let comma = if i + 1 == n { "" } else { "," };
        write!(json, "\n  \"go({i})\": [\"R\", \"S\"]{comma}").unwrap();
    }
    json.push_str("\n}");
    bencher.bench(|| {
        ScriptedLeaves::from_json(&program, 0, divan::black_box(&json)).expect("the script fits")
    });
}

#[divan::bench(args = ACTIONS, sample_count = 3, sample_size = 1)]
fn import_actions(bencher: divan::Bencher, n: usize) {
    let xml = document(n);
    bencher.bench(|| {
        let imported = bt_dsl::xml::import(divan::black_box(&xml), "Leaves");
        assert!(!imported.has_errors(), "{:?}", imported.diagnostics.first());
        imported
    });
}

/// One element with `n` attributes: refused (E0313) by the scan that measures nesting,
/// before the XML parser, which compares each attribute with those before it.
#[divan::bench(args = ATTRIBUTES, sample_count = 5, sample_size = 1)]
fn import_attributes(bencher: divan::Bencher, n: usize) {
    let mut xml = String::from("<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\"><Move");
    for i in 0..n {
        write!(xml, " port{i}=\"{i}\"").unwrap();
    }
    xml.push_str("/></BehaviorTree></root>\n");
    bencher.bench(|| {
        let imported = bt_dsl::xml::import(divan::black_box(&xml), "Leaves");
        assert_eq!(imported.diagnostics.len(), 1, "one E0313");
        imported
    });
}

/// `n` sibling leaves on one line, each with the same ignored attribute: one warning
/// (W0305) for the one cause, the other places in its help.
#[divan::bench(args = SIBLINGS, sample_count = 3, sample_size = 1)]
fn import_siblings(bencher: divan::Bencher, n: usize) {
    let mut xml = String::from("<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\"><Sequence>");
    for _ in 0..n {
        xml.push_str("<Beep _note=\"x\"/>");
    }
    xml.push_str(
        "</Sequence></BehaviorTree><TreeNodesModel><Action ID=\"Beep\"/></TreeNodesModel></root>\n",
    );
    bencher.bench(|| {
        let imported = bt_dsl::xml::import(divan::black_box(&xml), "Leaves");
        let warnings = imported
            .diagnostics
            .iter()
            .filter(|d| !d.is_error())
            .count();
        assert_eq!(warnings, 1, "one warning for the one cause");
        imported
    });
}
