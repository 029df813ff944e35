//! Export to and import from BehaviorTree.CPP 4 XML.

use bt_dsl::ir::{Node, Program};
use bt_dsl::report::{self, Style};
use bt_dsl::xml;

fn fixture(name: &str) -> String {
    let path = format!("{}/tests/fixtures/xml/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn program(source: &str) -> Program {
    let compilation = bt_dsl::compile(source);
    assert!(!compilation.has_errors(), "{:#?}", compilation.diagnostics);
    compilation.program.expect("no errors")
}

/// The program without spans or visibilities: what must survive a round trip.
fn shape(program: &Program) -> String {
    fn node(program: &Program, n: &Node, out: &mut String) {
        match n {
            Node::Sequence { memory, .. } => out.push_str(&format!("seq{memory}(")),
            Node::Fallback { memory, .. } => out.push_str(&format!("fb{memory}(")),
            Node::Parallel { threshold, .. } => out.push_str(&format!("par{threshold}(")),
            Node::Decorator { kind, .. } => out.push_str(&format!("{kind:?}(")),
            Node::Leaf { decl, args, .. } => {
                let args: Vec<_> = args
                    .iter()
                    .map(|a| format!("{:?}={}", a.kind, a.text))
                    .collect();
                out.push_str(&format!(
                    "{}[{}](",
                    program.leaf(*decl).name.name,
                    args.join(",")
                ));
            }
            Node::Subtree { tree, .. } => {
                out.push_str(&format!("{}(", program.trees[*tree].name.name))
            }
        }
        for child in n.children() {
            node(program, child, out);
            out.push(' ');
        }
        out.push(')');
    }
    let mut out = String::new();
    if let Some(leaves) = &program.leaves {
        out.push_str(&leaves.name.name);
        for decl in &leaves.decls {
            let params: Vec<_> = decl
                .params
                .iter()
                .map(|(n, t)| format!("{}:{}", n.name, t.text))
                .collect();
            out.push_str(&format!(
                " {:?} {}({})",
                decl.kind,
                decl.name.name,
                params.join(",")
            ));
        }
    }
    for tree in &program.trees {
        out.push_str(&format!("\ntree {} ", tree.name.name));
        node(program, &tree.root, &mut out);
    }
    out
}

fn render_all(import: &xml::Import, source: &str) -> String {
    import
        .diagnostics
        .iter()
        .map(|d| report::render(d, "input.xml", source, Style::Plain))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn export_pick_and_place() {
    let xml = xml::export(&program(&fixture("pick_and_place.bt")), None).unwrap();
    insta::assert_snapshot!(xml);
}

#[test]
fn export_every_construct() {
    let xml = xml::export(&program(&fixture("every_construct.bt")), None).unwrap();
    assert!(roxmltree::Document::parse(&xml).is_ok());
    insta::assert_snapshot!(xml);
}

#[test]
fn main_tree_is_the_requested_one_or_the_one_no_other_tree_uses() {
    let source = "leaves L { action a } tree Sub { a } tree Top { Sub } tree Other { Sub }";
    let p = program(source);
    let main = |xml: String| xml.contains(r#"main_tree_to_execute="Other""#);
    assert!(main(xml::export(&p, Some("Other")).unwrap()));
    // Top and Other are both unused: the rule of bt_dsl::select asks.
    assert!(matches!(
        xml::export(&p, None),
        Err(bt_dsl::select::SelectError::Ambiguous { .. })
    ));
    let error = xml::export(&p, Some("Nope")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "there is no tree `Nope`; the trees are: Sub, Top, Other"
    );
    assert_eq!(
        xml::export(&program("leaves L { action a }"), None),
        Err(bt_dsl::select::SelectError::NoTrees)
    );
}

#[test]
fn round_trips_give_back_the_same_program() {
    let examples = format!("{}/../examples/trees", env!("CARGO_MANIFEST_DIR"));
    let mut sources = vec![fixture("pick_and_place.bt"), fixture("every_construct.bt")];
    for entry in std::fs::read_dir(&examples).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|ext| ext == "bt") {
            sources.push(std::fs::read_to_string(path).unwrap());
        }
    }
    assert!(sources.len() > 2, "the examples are found");
    for source in sources {
        let original = program(&source);
        let leaves = original
            .leaves
            .as_ref()
            .map_or("Leaves", |l| l.name.name.as_str());
        let exported = xml::export(&original, None).unwrap();
        let imported = xml::import(&exported, leaves);
        assert!(
            imported.diagnostics.is_empty(),
            "{}",
            render_all(&imported, &exported)
        );
        let back = program(&imported.text);
        assert_eq!(shape(&back), shape(&original), "{}", imported.text);
        // And the import exports to the same XML again (visibilities are not in the XML,
        // so the main tree is named).
        let main = bt_dsl::select::main_tree(&original, None).unwrap();
        let main = Some(original.trees[main].name.name.as_str());
        assert_eq!(xml::export(&back, main).unwrap(), exported);
    }
}

#[test]
fn import_with_model() {
    let source = fixture("with_model.xml");
    let imported = xml::import(&source, "Leaves");
    insta::assert_snapshot!(format!(
        "{}\n---\n{}",
        imported.text,
        render_all(&imported, &source)
    ));
    assert!(!imported.has_errors());
    program(&imported.text);
}

#[test]
fn import_without_model() {
    let source = fixture("without_model.xml");
    let imported = xml::import(&source, "Leaves");
    insta::assert_snapshot!(format!(
        "{}\n---\n{}",
        imported.text,
        render_all(&imported, &source)
    ));
    assert!(!imported.has_errors());
    assert!(
        imported
            .diagnostics
            .iter()
            .all(|d| d.code == bt_dsl::Code::XmlUndeclaredLeaf)
    );
    program(&imported.text);
}

/// Each line of `unsupported.xml` that ends in `<!-- CODE -->` must get a diagnostic with
/// that code on that line, and no other line may get one.
#[test]
fn import_reports_every_unsupported_construct_at_its_line() {
    let source = fixture("unsupported.xml");
    let imported = xml::import(&source, "Leaves");
    let mut expected: Vec<(usize, String)> = Vec::new();
    for (i, line) in source.lines().enumerate() {
        if let Some(rest) = line.split("<!-- ").nth(1) {
            for code in rest.trim_end_matches("-->").split_whitespace() {
                expected.push((i + 1, code.to_owned()));
            }
        }
    }
    let mut got: Vec<(usize, String)> = imported
        .diagnostics
        .iter()
        .map(|d| {
            (
                report::line_col(&source, d.span().start).0,
                d.code.as_str().to_owned(),
            )
        })
        .collect();
    expected.sort();
    got.sort();
    assert_eq!(got, expected, "{}", render_all(&imported, &source));
    assert!(imported.has_errors());
    insta::assert_snapshot!(imported.text);
}

#[test]
fn malformed_xml_is_one_error_with_line_and_column() {
    let source = "<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"A\">\n    <Sequence>\n  </BehaviorTree>\n</root>\n";
    let imported = xml::import(source, "Leaves");
    assert_eq!(imported.diagnostics.len(), 1);
    let d = &imported.diagnostics[0];
    assert_eq!(d.code, bt_dsl::Code::XmlSyntax);
    assert!(d.message.contains("4:3"), "{}", d.message);
    assert_eq!(report::line_col(source, d.span().start), (4, 3));
    assert_eq!(imported.text, "");
}

#[test]
fn import_never_panics_on_odd_input() {
    for source in [
        "",
        "<",
        "<other/>",
        "<root/>",
        "<root BTCPP_format=\"3\"><BehaviorTree/></root>",
        "<root><BehaviorTree ID=\"a b\"><Action/></BehaviorTree></root>",
        "<root><BehaviorTree ID=\"X\"><Parallel success_count=\"x\"/></BehaviorTree></root>",
        "<root><BehaviorTree ID=\"X\"><Repeat num_cycles=\"99999999999\"><A/><B/></Repeat></BehaviorTree></root>",
        "<root><TreeNodesModel><Action/><Action ID=\"A\"><input_port/></Action></TreeNodesModel></root>",
        "<!DOCTYPE x [<!ENTITY a \"b\">]><root/>",
    ] {
        let imported = xml::import(source, "Leaves");
        assert!(!imported.diagnostics.is_empty(), "{source}");
    }
    let deep = format!(
        "<root><BehaviorTree ID=\"D\">{}<A/>{}</BehaviorTree></root>",
        "<Inverter>".repeat(100_000),
        "</Inverter>".repeat(100_000)
    );
    let imported = xml::import(&deep, "Leaves");
    assert!(
        imported
            .diagnostics
            .iter()
            .any(|d| d.code == bt_dsl::Code::TooDeep)
    );
}

#[test]
fn a_parallel_without_counts_needs_all_its_children() {
    // BehaviorTree.CPP's defaults: success_count -1 (all children), failure_count 1.
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Parallel><Action ID="walk"/><Action ID="talk"/></Parallel>
    </BehaviorTree></root>"#;
    let imported = xml::import(source, "Leaves");
    assert!(
        imported.diagnostics.iter().all(|d| !d.is_error()),
        "{:?}",
        imported.diagnostics
    );
    assert!(imported.text.contains("parallel(2)"), "{}", imported.text);
}

#[test]
fn a_tag_span_covers_the_prefixed_name() {
    let source = "<root BTCPP_format=\"4\" xmlns:ab=\"u\"><ab:\u{e9}\u{e9}/></root>";
    let imported = xml::import(source, "Leaves");
    let spans: Vec<&str> = imported
        .diagnostics
        .iter()
        .filter_map(|d| source.get(d.span()))
        .collect();
    assert!(spans.contains(&"<ab:\u{e9}\u{e9}"), "{spans:?}");
}
