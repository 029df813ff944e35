//! `btc import` checks its own output: whatever the XML, a source imported without
//! errors compiles, names it makes up avoid the names already taken, and a leaves trait
//! name that is not an identifier is refused.

use bt_dsl::Code;
use bt_dsl::xml;

/// IDs, port names and values chosen to clash with what the importer writes: keywords
/// of Rust and of the language, hook names, the default trait name, names that differ
/// only in case or in `_`, and text that is not a name at all.
const IDS: &[&str] = &[
    "Foo",
    "foo",
    "HaltFoo",
    "halt_foo",
    "StartFoo",
    "start_foo",
    "FOO",
    "f_o_o",
    "leaves",
    "Leaves",
    "Main",
    "main",
    "self",
    "Self",
    "super",
    "crate",
    "_",
    "__",
    "move",
    "type",
    "tree",
    "sequence",
    "timeout",
    "delay",
    "clock",
    "now",
    "state",
    "import",
    "assert",
    "a b",
    "9lives",
    "été",
    "x{y}",
    "Tree1",
    "Leaves2",
    "halt_",
    "start_",
];
const PORTS: &[&str] = &[
    "p", "P", "self", "type", "a_b", "aB", "_", "state", "now", "x1", "ID", "name",
];
const VALUES: &[&str] = &[
    "1",
    "-0",
    "300",
    "-1",
    "1e39",
    "1.5",
    "true",
    "x",
    "Self::X",
    "self",
    "a\"b",
    "\\",
    "*/ tree X { a } /*",
    "{bb}",
    "",
    " ",
    "é",
    "🙂",
];
const TYPES: &[&str] = &[
    "u8",
    "f32",
    "int",
    "std::string",
    "bool",
    "char",
    "Pose",
    "&str",
    "Vec<u8>",
];
const LEAVES: &[&str] = &["Leaves", "Main", "Foo", "L"];
/// Names that give no trouble, which most of a document is made of so that enough of
/// them import without errors.
const PLAIN_IDS: &[&str] = &[
    "Foo", "HaltFoo", "StartFoo", "Main", "leaves", "Leaves", "Bar",
];
const PLAIN_VALUES: &[&str] = &["1", "2", "x", "true"];

/// A small deterministic generator, so that a failure can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) as usize
    }

    fn pick<'a>(&mut self, from: &[&'a str]) -> &'a str {
        from[self.next() % from.len()]
    }

    /// From `hostile` one time in four, else from `plain`.
    fn mostly<'a>(&mut self, plain: &[&'a str], hostile: &[&'a str]) -> &'a str {
        if self.next().is_multiple_of(4) {
            self.pick(hostile)
        } else {
            self.pick(plain)
        }
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// One document: a model (sometimes), two or three trees of leaf and subtree uses.
fn document(rng: &mut Rng) -> String {
    let trees: Vec<&str> = (0..2 + rng.next() % 2)
        .map(|_| rng.mostly(PLAIN_IDS, IDS))
        .collect();
    let leaves: Vec<&str> = (0..1 + rng.next() % 4)
        .map(|_| rng.mostly(PLAIN_IDS, IDS))
        .collect();
    let model = rng.next().is_multiple_of(2);
    let mut xml = String::from("<root BTCPP_format=\"4\">\n");
    if model {
        xml.push_str("<TreeNodesModel>\n");
        for leaf in &leaves {
            let kind = if rng.next().is_multiple_of(3) {
                "Condition"
            } else {
                "Action"
            };
            xml.push_str(&format!("<{kind} ID=\"{}\">", escape(leaf)));
            for _ in 0..rng.next() % 3 {
                xml.push_str(&format!(
                    "<input_port name=\"{}\" type=\"{}\" default=\"{}\"/>",
                    escape(rng.mostly(&["p"], PORTS)),
                    escape(rng.mostly(&["int", "std::string"], TYPES)),
                    escape(rng.mostly(PLAIN_VALUES, VALUES)),
                ));
            }
            xml.push_str(&format!("</{kind}>\n"));
        }
        xml.push_str("</TreeNodesModel>\n");
    }
    for (i, tree) in trees.iter().enumerate() {
        xml.push_str(&format!("<BehaviorTree ID=\"{}\"><Sequence>", escape(tree)));
        for _ in 0..1 + rng.next() % 4 {
            if rng.next().is_multiple_of(4) && i + 1 < trees.len() {
                let used = trees[i + 1 + rng.next() % (trees.len() - i - 1)];
                xml.push_str(&format!("<SubTree ID=\"{}\"/>", escape(used)));
                continue;
            }
            let leaf = rng.pick(&leaves);
            xml.push_str(&format!("<Action ID=\"{}\"", escape(leaf)));
            // With a model, the ports are given by their defaults.
            for port in 0..if model { 0 } else { rng.next() % 3 } {
                xml.push_str(&format!(
                    " {}=\"{}\"",
                    [["p", "a_b"], ["P", "aB"], ["x1", "state"]][port][rng.next() % 2],
                    escape(rng.mostly(PLAIN_VALUES, VALUES))
                ));
            }
            xml.push_str("/>");
        }
        xml.push_str("</Sequence></BehaviorTree>\n");
    }
    xml.push_str("</root>\n");
    xml
}

#[test]
fn a_source_imported_without_errors_always_compiles() {
    let mut rng = Rng(10);
    let (mut clean, mut renamed, mut caught) = (0, 0, 0);
    for case in 0..3000 {
        let xml = document(&mut rng);
        let leaves = rng.pick(LEAVES);
        let imported = xml::import(&xml, leaves);
        if imported.has_errors() {
            caught += usize::from(
                imported
                    .diagnostics
                    .iter()
                    .any(|d| d.code == Code::XmlOutputRejected),
            );
            continue;
        }
        clean += 1;
        renamed += usize::from(
            imported
                .diagnostics
                .iter()
                .any(|d| d.code == Code::XmlRenamed),
        );
        let compilation = bt_dsl::compile(&imported.text);
        assert!(
            !compilation.has_errors(),
            "case {case}, --leaves {leaves}:\n{xml}\n{}\n{:#?}",
            imported.text,
            compilation.diagnostics
        );
    }
    // Enough documents get through, many of them only by renaming, for the test to say
    // something.
    assert!(clean > 200, "only {clean} clean imports");
    assert!(renamed > 100, "only {renamed} imports with a renamed name");
    eprintln!("{clean} clean imports, {renamed} with a renamed name, {caught} caught by compiling");
}

#[test]
fn names_made_up_from_ids_avoid_the_names_already_taken() {
    let cases = [
        // The halt and start hooks of the action `foo`.
        (
            "<Sequence><Foo/><HaltFoo/><StartFoo/></Sequence>",
            "Leaves",
            &["action halt_foo_2", "action start_foo_2"][..],
        ),
        // A tree named like the leaves trait.
        (
            "<SubTree ID=\"leaves\"/>",
            "Leaves",
            &["tree Leaves2 {"][..],
        ),
        // `--leaves Main` beside the tree `Main`.
        ("<Foo/>", "Main", &["leaves Main {", "tree Main2 {"][..]),
    ];
    for (body, leaves, expected) in cases {
        let xml = format!(
            "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\">{body}</BehaviorTree>\
             <BehaviorTree ID=\"leaves\"><Bar/></BehaviorTree></root>"
        );
        let imported = xml::import(&xml, leaves);
        assert!(
            !imported.has_errors(),
            "{body}: {:#?}",
            imported.diagnostics
        );
        for line in expected {
            assert!(imported.text.contains(line), "{body}: {}", imported.text);
        }
        assert!(
            imported
                .diagnostics
                .iter()
                .any(|d| d.code == Code::XmlRenamed),
            "{body}: a warning says so"
        );
        let compilation = bt_dsl::compile(&imported.text);
        assert!(!compilation.has_errors(), "{}", imported.text);
    }
}

#[test]
fn a_leaves_name_that_is_not_an_identifier_is_refused() {
    let xml = "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\"><Foo/></BehaviorTree></root>";
    for leaves in [
        "",
        "a b",
        "self",
        "X { action pwn } tree Y",
        "_",
        "tree",
        "9x",
    ] {
        let imported = xml::import(xml, leaves);
        assert_eq!(imported.text, "", "{leaves:?}");
        let codes: Vec<Code> = imported.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [Code::XmlLeavesName], "{leaves:?}");
    }
}

#[test]
fn what_the_importer_cannot_see_is_caught_by_compiling_its_output() {
    // `300` converts as an integer, but no `u8` holds it: the compiler says so, at the
    // element the use came from.
    let xml = "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"Main\">\n<Lift height=\"300\"/>\n\
               </BehaviorTree>\n<TreeNodesModel><Action ID=\"Lift\">\
               <input_port name=\"height\" type=\"uint8_t\"/></Action></TreeNodesModel>\n</root>";
    let imported = xml::import(xml, "Leaves");
    let rejected: Vec<_> = imported
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::XmlOutputRejected)
        .collect();
    assert_eq!(rejected.len(), 1, "{:#?}", imported.diagnostics);
    assert!(
        rejected[0].message.contains("E0108"),
        "{}",
        rejected[0].message
    );
    assert_eq!(&xml[rejected[0].span()], "<Lift");
}
