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

/// Every `.bt` of the examples, the valid fixtures and the XML fixtures: its name, its
/// program, and the text the program's spans index (the file and the files it imports).
fn every_source() -> Vec<(String, Program, String)> {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut out = Vec::new();
    for dir in [
        "../examples/trees",
        "tests/fixtures/valid",
        "tests/fixtures/xml",
    ] {
        let mut paths: Vec<_> = std::fs::read_dir(format!("{root}/{dir}"))
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|ext| ext == "bt"))
            .collect();
        paths.sort();
        for path in paths {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.display().to_string();
            let (compilation, sources) = bt_dsl::sources::compile_file(
                &name,
                &path,
                &text,
                &mut bt_dsl::sources::FileSystem,
            );
            assert!(
                !compilation.has_errors(),
                "{name}: {:#?}",
                compilation.diagnostics
            );
            out.push((name, compilation.program.unwrap(), sources.text));
        }
    }
    assert!(out.len() >= 8, "the sources are found");
    out
}

/// Generated code without the line and column of each node and tree (`NodeInfo::new(..,
/// 29, 5)`, `(line 28 of its source)`): where the source writes them, which the import
/// lays out anew and where comments that are not docs no longer push them down. Without
/// whitespace too, since a call breaks over lines by its length.
fn without_positions(code: &str) -> String {
    let mut text = String::new();
    for line in code.lines() {
        match (line.find(" (line "), line.find("of its source)")) {
            (Some(at), Some(end)) => {
                text.push_str(&line[..at]);
                text.push_str(&line[end + "of its source)".len()..]);
            }
            _ => text.push_str(line),
        }
    }
    let text: String = text.split_whitespace().collect();
    let mut out = String::new();
    let mut rest = text.as_str();
    while let Some(at) = rest.find("NodeInfo::new(") {
        out.push_str(&rest[..at]);
        // The call's end: the parenthesis that closes it, outside string literals.
        let call = &rest[at..];
        let (mut depth, mut in_string, mut escaped, mut end) = (0, false, false, call.len());
        for (i, c) in call.char_indices() {
            match (in_string, escaped, c) {
                (true, true, _) => escaped = false,
                (true, false, '\\') => escaped = true,
                (true, false, '"') => in_string = false,
                (false, _, '"') => in_string = true,
                (false, _, '(') => depth += 1,
                (false, _, ')') => {
                    depth -= 1;
                    if depth == 0 {
                        end = i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let args = call[..end].trim_end_matches(',');
        let kept: Vec<&str> = args.rsplitn(3, ',').collect();
        out.push_str(kept.last().unwrap());
        rest = &call[end..];
    }
    out.push_str(rest);
    out
}

/// The `assert` items of `program` as text: each tree's name and its properties.
fn asserts(program: &Program) -> Vec<String> {
    program
        .asserts
        .iter()
        .map(|a| {
            let properties: Vec<&str> = a.properties.iter().map(|p| p.text.as_str()).collect();
            format!(
                "{}: {}",
                program.trees[a.tree].name.name,
                properties.join("; ")
            )
        })
        .collect()
}

/// The acceptance test of a round trip: for every source, export (with its doc
/// comments) then import as recorded gives a program whose generated code (`btc emit`)
/// is the same, and the same `assert` items; the import says nothing.
#[test]
fn round_trips_keep_what_behaviortree_cpp_has_no_word_for() {
    let mut with = std::collections::BTreeSet::new();
    for (name, original, text) in every_source() {
        // A source with several trees to run names the first, as `btc export --tree`.
        let first = original.source_trees().next().unwrap().1.name.name.clone();
        let exported = xml::export(&original, &text, None)
            .or_else(|_| xml::export(&original, &text, Some(&first)))
            .unwrap();
        let imported = xml::import_as_recorded(&exported);
        assert!(
            imported.diagnostics.is_empty(),
            "{name}:\n{}",
            render_all(&imported, &exported)
        );
        let back = program(&imported.text);
        assert_eq!(
            without_positions(&bt_dsl::codegen::emit(&back, &imported.text)),
            without_positions(&bt_dsl::codegen::emit(&original, &text)),
            "{name}: the generated code differs; imported:\n{}",
            imported.text
        );
        assert_eq!(asserts(&back), asserts(&original), "{name}");
        // Which of the constructs were there to keep, so that none goes untested.
        let leaves = original.leaves.as_ref();
        let decls = || leaves.into_iter().flat_map(|l| &l.decls);
        for (construct, present) in [
            ("state", decls().any(|d| d.state.is_some())),
            ("ensures", decls().any(|d| !d.ensures.is_empty())),
            ("clock", leaves.is_some_and(|l| l.clock.is_some())),
            ("assert", !original.asserts.is_empty()),
            ("doc", text.contains("///") && text.contains("/**")),
            ("visibility", original.trees.iter().any(|t| t.vis.is_some())),
            ("parameters", original.trees.iter().any(|t| t.is_template())),
            (
                "parallel",
                original.trees.iter().any(|t| has_plain_parallel(&t.root)),
            ),
            (
                "import",
                text.len() > std::fs::read_to_string(&name).unwrap().len(),
            ),
        ] {
            if present {
                with.insert(construct);
            }
        }
    }
    assert_eq!(with.len(), 9, "only {with:?} were round-tripped");
}

/// The programs of the example trees, each with the files it imports.
fn example_programs() -> Vec<Program> {
    let examples = format!("{}/../examples/trees", env!("CARGO_MANIFEST_DIR"));
    let mut programs = Vec::new();
    for entry in std::fs::read_dir(&examples).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|ext| ext == "bt") {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.display().to_string();
            let (compilation, _) = bt_dsl::sources::compile_file(
                &name,
                &path,
                &text,
                &mut bt_dsl::sources::FileSystem,
            );
            assert!(
                !compilation.has_errors(),
                "{name}: {:#?}",
                compilation.diagnostics
            );
            programs.push(compilation.program.expect("no errors"));
        }
    }
    assert!(programs.len() >= 3, "the examples are found");
    programs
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
    let xml = xml::export(&program(&fixture("pick_and_place.bt")), "", None).unwrap();
    insta::assert_snapshot!(xml);
}

#[test]
fn export_every_construct() {
    let xml = xml::export(&program(&fixture("every_construct.bt")), "", None).unwrap();
    assert!(roxmltree::Document::parse(&xml).is_ok());
    insta::assert_snapshot!(xml);
}

#[test]
fn main_tree_is_the_requested_one_or_the_one_no_other_tree_uses() {
    let source = "leaves L { action a } tree Sub { a } tree Top { Sub } tree Other { Sub }";
    let p = program(source);
    let main = |xml: String| xml.contains(r#"main_tree_to_execute="Other""#);
    assert!(main(xml::export(&p, "", Some("Other")).unwrap()));
    // Top and Other are both unused: the rule of bt_dsl::select asks.
    assert!(matches!(
        xml::export(&p, "", None),
        Err(bt_dsl::select::SelectError::Ambiguous { .. })
    ));
    let error = xml::export(&p, "", Some("Nope")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "there is no tree `Nope`; the trees are: Sub, Top, Other"
    );
    assert_eq!(
        xml::export(&program("leaves L { action a }"), "", None),
        Err(bt_dsl::select::SelectError::NoTrees)
    );
}

#[test]
fn round_trips_give_back_the_same_program() {
    let mut programs = vec![
        program(&fixture("pick_and_place.bt")),
        program(&fixture("every_construct.bt")),
    ];
    programs.extend(example_programs());
    for original in programs {
        let leaves = original
            .leaves
            .as_ref()
            .map_or("Leaves", |l| l.name.name.as_str());
        let exported = xml::export(&original, "", None).unwrap();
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
        assert_eq!(xml::export(&back, "", main).unwrap(), exported);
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
    assert!(imported.text.contains("parallel*(2)"), "{}", imported.text);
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

/// A tree with parameters is exported once, its parameters read as ports (`{place}`);
/// each use is a `<SubTree>` with its ports set to the literal, or passed on.
#[test]
fn export_tree_parameters_as_subtree_ports() {
    let program = program(
        "leaves Robot { condition at(place: Place) action navigate(goal: Place) }\n\
         tree GoTo(place: Place) { fallback { at(place) navigate(place) } }\n\
         tree Visit(first: Place) { sequence { GoTo(first) GoTo(Place::Door) } }\n\
         tree Main { sequence { GoTo(Place::Kitchen) Visit(Place::Desk) GoTo(Place::Kitchen) } }",
    );
    let out = xml::export(&program, "", Some("Main")).expect("exports");
    assert_eq!(
        out.matches(r#"<BehaviorTree ID="GoTo">"#).count(),
        1,
        "{out}"
    );
    for line in [
        r#"<at place="{place}"/>"#,
        r#"<navigate goal="{place}"/>"#,
        r#"<SubTree ID="GoTo" place="{first}"/>"#,
        r#"<SubTree ID="GoTo" place="Place::Door"/>"#,
        r#"<SubTree ID="Visit" first="Place::Desk"/>"#,
    ] {
        assert!(out.contains(line), "{line} missing in\n{out}");
    }
    assert_eq!(
        out.matches(r#"<SubTree ID="GoTo" place="Place::Kitchen"/>"#)
            .count(),
        2
    );
}

/// Whether `node` or a node under it is a `parallel` without memory, which exports to a
/// `<Parallel _memory="false">`.
fn has_plain_parallel(node: &Node) -> bool {
    matches!(node, Node::Parallel { memory: false, children, .. } if children.len() > 1)
        || node.children().iter().any(has_plain_parallel)
}

/// The names of the leaves `node` uses, through the trees it uses.
fn used_leaves(program: &Program, node: &Node, out: &mut std::collections::BTreeSet<String>) {
    match node {
        Node::Leaf { decl, .. } => {
            out.insert(program.leaf(*decl).name.name.clone());
        }
        Node::Subtree { tree, .. } => used_leaves(program, &program.trees[*tree].root, out),
        _ => {}
    }
    for child in node.children() {
        used_leaves(program, child, out);
    }
}

/// Export, import, compile: each tree of each source then ticks exactly as before under
/// the interpreter, on several scripts (the clock stepping when there is one).
#[test]
fn round_trips_tick_the_same() {
    use bt_dsl::interpret::{Script, Ticks, run_script};
    let mut programs: Vec<Program> = [
        fixture("timing_and_parameters.bt"),
        fixture("pick_and_place.bt"),
        fixture("every_construct.bt"),
    ]
    .iter()
    .map(|source| program(source))
    .collect();
    programs.extend(example_programs());
    let mut compared = 0;
    for original in programs {
        let leaves = original
            .leaves
            .as_ref()
            .map_or("Leaves", |l| l.name.name.as_str());
        let exported = xml::export(&original, "", None).unwrap();
        let imported = xml::import(&exported, leaves);
        assert!(
            !imported.has_errors(),
            "{}",
            render_all(&imported, &exported)
        );
        let back = program(&imported.text);
        let clock = original
            .leaves
            .as_ref()
            .and_then(|l| l.clock.as_ref())
            .map(|clock| clock.name.clone());
        for statuses in [&["R", "S"][..], &["F"], &["R", "R", "F", "S", "R"], &["S"]] {
            for (_, tree) in original.source_trees().filter(|(_, t)| !t.is_template()) {
                // Conditions are never Running: theirs fail where the actions run.
                let mut used = std::collections::BTreeSet::new();
                used_leaves(&original, &tree.root, &mut used);
                let mut entries: Vec<String> = Vec::new();
                for decl in original
                    .leaves
                    .iter()
                    .flat_map(|l| &l.decls)
                    .filter(|d| used.contains(&d.name.name))
                {
                    let list: Vec<String> = statuses
                        .iter()
                        .map(|s| match (decl.kind, *s) {
                            (bt_dsl::ast::LeafKind::Condition, "R") => "\"F\"".to_owned(),
                            (_, s) => format!("\"{s}\""),
                        })
                        .collect();
                    entries.push(format!("\"{}\": [{}]", decl.name.name, list.join(",")));
                }
                if let Some(clock) = &clock {
                    entries.push(format!(r#""{clock}": "700ms""#));
                }
                let script = format!("{{{}}}", entries.join(", "));
                let script = Script::parse(&script).unwrap();
                let name = &tree.name.name;
                let before = run_script(&original, name, &script, Ticks::Exactly(12)).unwrap();
                let after = run_script(&back, name, &script, Ticks::Exactly(12))
                    .unwrap_or_else(|e| panic!("{name}: {e:?}\n{}", imported.text));
                let json = |records: &[bt_dsl::interpret::TickRecord]| {
                    records.iter().map(|r| r.to_json()).collect::<Vec<_>>()
                };
                assert_eq!(json(&after), json(&before), "{name}\n{}", imported.text);
                compared += 1;
            }
        }
    }
    assert!(compared >= 12, "only {compared} runs compared");
}

#[test]
fn timeout_and_delay_import_with_a_clock_whose_name_is_free() {
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>
        <Timeout msec="250"><Action ID="now"/></Timeout>
        <Delay delay_msec="0"><Action ID="wave"/></Delay>
    </Sequence></BehaviorTree></root>"#;
    let imported = xml::import(source, "Leaves");
    assert!(!imported.has_errors(), "{}", render_all(&imported, source));
    for line in ["clock now_2", "timeout(250ms) now", "delay(0ms) wave"] {
        assert!(imported.text.contains(line), "{}", imported.text);
    }
    program(&imported.text);
}

#[test]
fn parallel_imports_as_parallel_with_memory() {
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Parallel success_count="1" failure_count="2"><Action ID="walk"/><Action ID="talk"/></Parallel>
    </BehaviorTree></root>"#;
    let imported = xml::import(source, "Leaves");
    assert!(!imported.has_errors(), "{}", render_all(&imported, source));
    assert!(
        imported.text.contains("parallel*(1) {"),
        "{}",
        imported.text
    );
}

/// What cannot be imported of timing nodes and subtree ports: each an error at its
/// attribute or element.
#[test]
fn bad_durations_and_blackboard_ports_are_errors_where_they_stand() {
    let cases = [
        (
            r#"<Timeout msec="-5"><A/></Timeout>"#,
            bt_dsl::Code::XmlBadValue,
            r#"msec="-5""#,
        ),
        (
            r#"<Timeout msec="1.5"><A/></Timeout>"#,
            bt_dsl::Code::XmlBadValue,
            r#"msec="1.5""#,
        ),
        (
            r#"<Delay delay_msec="soon"><A/></Delay>"#,
            bt_dsl::Code::XmlBadValue,
            r#"delay_msec="soon""#,
        ),
        (
            r#"<Delay><A/></Delay>"#,
            bt_dsl::Code::XmlBadValue,
            "<Delay",
        ),
        (
            r#"<Timeout msec="{t}"><A/></Timeout>"#,
            bt_dsl::Code::XmlBlackboard,
            r#"msec="{t}""#,
        ),
        (
            r#"<SubTree ID="Sub" p="{target}"/>"#,
            bt_dsl::Code::XmlBlackboard,
            r#"p="{target}""#,
        ),
        (
            r#"<Sequence><SubTree ID="Sub" p="1"/><SubTree ID="Sub"/></Sequence>"#,
            bt_dsl::Code::XmlPortMismatch,
            r#"<SubTree"#,
        ),
        (
            r#"<SubTree ID="Sub" p="1" _autoremap="true"/>"#,
            bt_dsl::Code::XmlBlackboard,
            r#"_autoremap="true""#,
        ),
    ];
    for (body, code, at) in cases {
        let source = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree><BehaviorTree ID="Sub"><A x="{{p}}"/></BehaviorTree></root>"#
        );
        let imported = xml::import(&source, "Leaves");
        let found = imported
            .diagnostics
            .iter()
            .filter(|d| d.code == code)
            .map(|d| &source[d.span()])
            .collect::<Vec<_>>();
        assert!(
            found.contains(&at),
            "{body}: {found:?}\n{}",
            render_all(&imported, &source)
        );
        assert!(imported.has_errors(), "{body}");
    }
}

#[test]
fn subtree_ports_become_tree_parameters() {
    let source = r#"<root BTCPP_format="4">
        <BehaviorTree ID="Main"><Sequence>
            <SubTree ID="go_to" place="Kitchen" speed="2"/>
            <SubTree ID="go_to" place="Desk" speed="3"/>
        </Sequence></BehaviorTree>
        <BehaviorTree ID="go_to"><Navigate goal="{place}" speed="{speed}"/></BehaviorTree>
        <TreeNodesModel><Action ID="Navigate">
            <input_port name="goal" type="std::string"/><input_port name="speed" type="int"/>
        </Action></TreeNodesModel>
    </root>"#;
    let imported = xml::import(source, "Leaves");
    assert!(!imported.has_errors(), "{}", render_all(&imported, source));
    for line in [
        "tree GoTo(place: &str, speed: i32) {",
        "navigate(place, speed)",
        r#"GoTo("Kitchen", 2)"#,
        r#"GoTo("Desk", 3)"#,
    ] {
        assert!(imported.text.contains(line), "{}", imported.text);
    }
    program(&imported.text);
}

#[test]
fn autoremap_false_is_the_default_and_imports_silently() {
    // Groot2 writes `_autoremap="false"` on every `<SubTree>` it saves: that is
    // BehaviorTree.CPP's default, no remapping, and means what the plain use means.
    for value in ["false", "0", "False", "FALSE"] {
        let source = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><SubTree ID="Sub" p="1" _autoremap="{value}"/></BehaviorTree><BehaviorTree ID="Sub"><A x="{{p}}"/></BehaviorTree></root>"#
        );
        let imported = xml::import(&source, "Leaves");
        assert!(
            !imported.has_errors(),
            "{value}: {}",
            render_all(&imported, &source)
        );
        assert!(imported.text.contains(r#"Sub("1")"#), "{}", imported.text);
        program(&imported.text);
    }
}

#[test]
fn main_tree_to_execute_stays_the_tree_chosen() {
    // Two trees no other tree uses: the file's choice becomes the `pub` one, so that
    // export (and run) choose it again instead of asking for `--tree`.
    let source = r#"<root BTCPP_format="4" main_tree_to_execute="Second">
        <BehaviorTree ID="First"><A/></BehaviorTree>
        <BehaviorTree ID="Second"><SubTree ID="Sub"/></BehaviorTree>
        <BehaviorTree ID="Sub"><B/></BehaviorTree>
    </root>"#;
    let imported = xml::import(source, "Leaves");
    assert!(!imported.has_errors(), "{}", render_all(&imported, source));
    assert!(
        imported.text.contains("pub tree Second {"),
        "{}",
        imported.text
    );
    assert!(
        imported.text.contains("\ntree First {"),
        "{}",
        imported.text
    );
    let exported = xml::export(&program(&imported.text), "", None).unwrap();
    assert!(
        exported.contains(r#"main_tree_to_execute="Second""#),
        "{exported}"
    );
    // The only tree no other uses is chosen anyway: nothing is added.
    let single = source.replace(r#"<BehaviorTree ID="First"><A/></BehaviorTree>"#, "");
    assert!(!xml::import(&single, "Leaves").text.contains("pub"));
    // A name that is no tree's is said, not silently dropped.
    let wrong = source.replace(
        r#"main_tree_to_execute="Second""#,
        r#"main_tree_to_execute="Secnd""#,
    );
    let imported = xml::import(&wrong, "Leaves");
    let warning = imported
        .diagnostics
        .iter()
        .find(|d| d.code == bt_dsl::Code::XmlIgnoredAttribute)
        .unwrap_or_else(|| panic!("{}", render_all(&imported, &wrong)));
    assert_eq!(&wrong[warning.span()], r#"main_tree_to_execute="Secnd""#);
    assert_eq!(warning.help.as_deref(), Some("did you mean `Second`?"));
    assert!(!imported.has_errors() && !imported.text.contains("pub"));
}

#[test]
fn an_output_port_is_one_blackboard_error_at_the_model_and_one_at_each_use() {
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <ComputePath path="{path}"/>
    </BehaviorTree><TreeNodesModel>
        <Action ID="ComputePath"><output_port name="path" type="Path"/></Action>
    </TreeNodesModel></root>"#;
    let imported = xml::import(source, "Leaves");
    let found: Vec<(&str, &str)> = imported
        .diagnostics
        .iter()
        .map(|d| (d.code.as_str(), &source[d.span()]))
        .collect();
    // Not "no port `path` in the model": the model has it, as an output.
    assert_eq!(
        found,
        [("E0304", r#"path="{path}""#), ("E0304", "<output_port")],
        "{}",
        render_all(&imported, source)
    );
}

#[test]
fn a_default_that_reads_the_blackboard_is_an_error_at_the_use() {
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Sequence><Go/><Go target="dock"/></Sequence>
    </BehaviorTree><TreeNodesModel>
        <Action ID="Go"><input_port name="target" type="std::string" default="{goal}"/></Action>
    </TreeNodesModel></root>"#;
    let imported = xml::import(source, "Leaves");
    let found: Vec<(&str, &str)> = imported
        .diagnostics
        .iter()
        .map(|d| (d.code.as_str(), &source[d.span()]))
        .collect();
    // The node that is not imported says why; the one that sets the port is imported.
    assert_eq!(
        found,
        [("E0304", "<Go")],
        "{}",
        render_all(&imported, source)
    );
    assert!(imported.text.contains(r#"go("dock")"#), "{}", imported.text);
}

#[test]
fn cpp_std_types_are_not_taken_for_rust_types() {
    for (ty, rust) in [
        ("std::vector&lt;double&gt;", None),
        ("std::chrono::milliseconds", None),
        ("std::shared_ptr&lt;Pose&gt;", None),
        ("std::string", Some("&str")),
        ("std::time::Duration", Some("std::time::Duration")),
        ("Pose2D", Some("Pose2D")),
    ] {
        let source = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="Main"><Go/></BehaviorTree>
            <TreeNodesModel><Action ID="Go"><input_port name="p" type="{ty}"/></Action></TreeNodesModel></root>"#
        );
        let imported = xml::import(&source, "Leaves");
        let bad_type = imported.diagnostics.iter().any(|d| {
            d.code == bt_dsl::Code::XmlBadValue && d.message.contains("is not a Rust type")
        });
        match rust {
            None => assert!(bad_type, "{ty}: {}", render_all(&imported, &source)),
            Some(rust) => {
                assert!(!bad_type, "{ty}: {}", render_all(&imported, &source));
                assert!(
                    imported.text.contains(&format!("go(p: {rust})")),
                    "{}",
                    imported.text
                );
            }
        }
    }
}

/// One cause, one warning: an attribute ignored on each of many siblings is one W0305 at
/// the first, with the next two labelled and every other place counted in its help;
/// errors keep one report each.
#[test]
fn a_warning_repeated_on_siblings_is_reported_once() {
    let source = "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\"><Sequence>\n\
                  <Beep _note=\"a\"/>\n<Beep _note=\"b\"/>\n<Beep _note=\"c\"/>\n\
                  <Beep _note=\"d\"/>\n<Beep loud=\"1\"/>\n<Beep loud=\"1\"/>\n\
                  </Sequence></BehaviorTree>\
                  <TreeNodesModel><Action ID=\"Beep\"/></TreeNodesModel></root>";
    let imported = xml::import(source, "Leaves");
    let warnings: Vec<_> = imported
        .diagnostics
        .iter()
        .filter(|d| d.code.as_str() == "W0305")
        .collect();
    assert_eq!(warnings.len(), 1, "{}", render_all(&imported, source));
    let warning = warnings[0];
    assert_eq!(warning.span().start, source.find("_note").unwrap());
    assert_eq!(warning.labels.len(), 3, "the first place and the next two");
    assert_eq!(
        warning.help.as_deref(),
        Some("the same at 3 more places (3:7, 4:7, 5:7)")
    );
    // The port the model lacks is an error at each use.
    let errors = imported
        .diagnostics
        .iter()
        .filter(|d| d.code.as_str() == "E0308")
        .count();
    assert_eq!(errors, 2);
}

/// What the document records must be what export writes: anything else is E0312 at
/// the attribute, and the source printed holds none of it.
#[test]
fn annotations_that_are_not_what_export_writes_are_errors_at_the_attribute() {
    let source = r#"<root BTCPP_format="4"><BehaviorTree ID="Main" visibility="pub(crate) struct">
        <Beep/></BehaviorTree>
        <TreeNodesModel leaves="Door" clock="not a name">
          <Action ID="Beep" state="u8" ensures="beeped } tree Evil { Beep" doc="/// ok&#10;tree X { Beep }"/>
          <Condition ID="beeped"/>
        </TreeNodesModel>
        <Assert tree="Main"><Property>converges } tree Evil {</Property></Assert></root>"#;
    let imported = xml::import_as_recorded(source);
    let at = |attribute: &str| source.find(attribute).unwrap();
    let errors: Vec<(usize, &str)> = imported
        .diagnostics
        .iter()
        .map(|d| (d.span().start, d.code.as_str()))
        .collect();
    assert_eq!(
        errors,
        [
            (at("visibility="), "E0312"),
            (at("clock="), "E0312"),
            (at("ensures="), "E0312"),
            (at("doc="), "E0312"),
            (at("<Property"), "E0312"),
        ],
        "{}",
        render_all(&imported, source)
    );
    assert!(!imported.text.contains("Evil"), "{}", imported.text);
    assert!(!imported.text.contains("tree X"), "{}", imported.text);
    // What is right is kept: the recorded name and the state.
    assert!(imported.text.contains("leaves Door {"), "{}", imported.text);
    assert!(
        imported.text.contains("action beep state u8"),
        "{}",
        imported.text
    );
}

/// Documents that declare a DTD, each a way to make an XML reader read files, reach the
/// network or expand entities without bound.
const DTD_DOCUMENTS: [(&str, &str); 8] = [
    (
        "bare_doctype",
        "<!DOCTYPE root>\n<root BTCPP_format=\"4\"/>\n",
    ),
    (
        "after_declaration",
        "<?xml version=\"1.0\"?>\n<!DOCTYPE root>\n<root BTCPP_format=\"4\"/>\n",
    ),
    (
        "internal_entity",
        "<!DOCTYPE root [<!ENTITY a \"b\">]>\n<root BTCPP_format=\"4\"><BehaviorTree ID=\"&a;\"><A/></BehaviorTree></root>\n",
    ),
    (
        "external_entity",
        "<!DOCTYPE root [<!ENTITY xxe SYSTEM \"file:///etc/passwd\">]>\n<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\"><Say text=\"&xxe;\"/></BehaviorTree></root>\n",
    ),
    (
        "external_dtd",
        "<!DOCTYPE root SYSTEM \"http://127.0.0.1:1/evil.dtd\">\n<root BTCPP_format=\"4\"/>\n",
    ),
    (
        "public_dtd",
        "<!DOCTYPE root PUBLIC \"-//X//Y//EN\" \"http://127.0.0.1:1/evil.dtd\">\n<root BTCPP_format=\"4\"/>\n",
    ),
    (
        "parameter_entity",
        "<!DOCTYPE root [<!ENTITY % p SYSTEM \"http://127.0.0.1:1/p.dtd\"> %p;]>\n<root BTCPP_format=\"4\"/>\n",
    ),
    (
        "billion_laughs",
        "<!DOCTYPE lolz [\n<!ENTITY lol \"lol\">\n<!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n<!ENTITY lol3 \"&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;\">\n<!ENTITY lol4 \"&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;\">\n<!ENTITY lol5 \"&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;\">\n<!ENTITY lol6 \"&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;\">\n<!ENTITY lol7 \"&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;\">\n<!ENTITY lol8 \"&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;\">\n<!ENTITY lol9 \"&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;\">\n]>\n<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\"><Say text=\"&lol9;\"/></BehaviorTree></root>\n",
    ),
];

#[test]
fn a_dtd_is_one_malformed_xml_error_at_the_doctype_and_nothing_imported() {
    for (name, source) in DTD_DOCUMENTS {
        let imported = xml::import(source, "Leaves");
        let codes: Vec<_> = imported.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, [bt_dsl::Code::XmlSyntax], "{name}");
        let d = &imported.diagnostics[0];
        let doctype = source.find("<!DOCTYPE").unwrap();
        assert_eq!(
            report::line_col(source, d.span().start),
            report::line_col(source, doctype),
            "{name}: {}",
            d.message
        );
        assert!(d.message.contains("DTD"), "{name}: {}", d.message);
        assert_eq!(imported.text, "", "{name}");
    }
}

#[test]
fn btc_import_refuses_a_dtd_with_e0301_and_writes_nothing_to_stdout() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("xml_dtd");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, source) in DTD_DOCUMENTS {
        let path = dir.join(format!("{name}.xml"));
        std::fs::write(&path, source).unwrap();
        let output = assert_cmd::Command::cargo_bin("btc")
            .unwrap()
            .env("NO_COLOR", "1")
            .arg("import")
            .arg(&path)
            .timeout(std::time::Duration::from_secs(20))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{name}: {stderr}");
        assert!(output.stdout.is_empty(), "{name}: {:?}", output.stdout);
        assert!(stderr.contains("E0301"), "{name}: {stderr}");
        assert!(
            stderr.contains(&format!("{name}.xml:")),
            "{name}: the file at fault is named: {stderr}"
        );
        assert!(!stderr.contains("root:x:0:0"), "{name}: {stderr}");
    }
}
