//! Diagrams: snapshots of dot, Mermaid and SVG output, escaping, tree selection, and
//! the SVG's geometry read back from the document.

use bt_dsl::graph::{GraphError, dot, mermaid, svg};
use bt_dsl::ir::Program;

fn program(source: &str) -> Program {
    let compilation = bt_dsl::compile(source);
    compilation
        .program
        .unwrap_or_else(|| panic!("{:?}", compilation.diagnostics))
}

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/tests/format/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn pick_and_place() {
    let program = program(&fixture("paper.bt"));
    insta::assert_snapshot!(
        "pick_and_place_dot",
        dot(&program, Some("PickAndPlace")).unwrap()
    );
    insta::assert_snapshot!(
        "pick_and_place_mermaid",
        mermaid(&program, Some("PickAndPlace")).unwrap()
    );
    insta::assert_snapshot!(
        "pick_and_place_svg",
        svg(&program, Some("PickAndPlace")).unwrap()
    );
}

#[test]
fn every_construct_as_clusters() {
    let program = program(&fixture("every_construct.bt"));
    insta::assert_snapshot!("every_construct_dot", dot(&program, None).unwrap());
    insta::assert_snapshot!("every_construct_mermaid", mermaid(&program, None).unwrap());
    insta::assert_snapshot!("every_construct_svg", svg(&program, None).unwrap());
}

#[test]
fn the_only_tree_is_drawn_without_a_cluster() {
    let program = program("leaves L { action a } tree T { a }");
    let drawn = dot(&program, None).unwrap();
    assert!(drawn.starts_with("digraph \"T\" {"), "{drawn}");
    assert!(!drawn.contains("subgraph"), "{drawn}");
    assert!(!mermaid(&program, None).unwrap().contains("subgraph"));
}

#[test]
fn labels_are_escaped() {
    let program = program(
        r#"leaves L { action say(text: &'static str) } tree T { say("a \"q\" \\ #1 <b> & {x}") }"#,
    );
    let drawn = dot(&program, None).unwrap();
    assert!(
        drawn.contains(r#"label="say(\"a \\\"q\\\" \\\\ #1 <b> & {x}\")""#),
        "{drawn}"
    );
    let drawn = mermaid(&program, None).unwrap();
    assert!(
        drawn.contains(r#"n0["say(#quot;a \#quot;q\#quot; \\ #35;1 #lt;b#gt; #amp; {x}#quot;)"]"#),
        "{drawn}"
    );
    assert_eq!(bt_dsl::graph::dot_escape("a\nb\\n"), "a\\nb\\\\n");
    let drawn = svg(&program, None).unwrap();
    assert!(
        drawn.contains(
            r#"<title>say(&quot;a \&quot;q\&quot; \\ #1 &lt;b&gt; &amp; {x}&quot;)</title>"#
        ),
        "{drawn}"
    );
    roxmltree::Document::parse(&drawn).expect("well-formed XML");
}

#[test]
fn an_unknown_tree_gets_a_suggestion() {
    let paper = program(&fixture("paper.bt"));
    let error = dot(&paper, Some("PickAndPlac")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "no tree is called `PickAndPlac`; did you mean `PickAndPlace`?"
    );
    let error = mermaid(&paper, Some("Zzz")).unwrap_err();
    assert!(matches!(
        error,
        GraphError::UnknownTree {
            suggestion: None,
            ..
        }
    ));
    assert_eq!(
        error.to_string(),
        "no tree is called `Zzz`; the trees are: PickAndPlace, Grasp"
    );
    let empty = program("leaves L { action a }");
    assert_eq!(dot(&empty, None).unwrap_err(), GraphError::NoTrees);
}

/// A node box read back from the SVG: its `data-node`, class, bounds and label.
#[derive(Debug)]
struct SvgBox {
    id: usize,
    class: String,
    left: f64,
    right: f64,
    top: f64,
    label: String,
}

fn boxes(document: &str) -> Vec<SvgBox> {
    let document = roxmltree::Document::parse(document).expect("well-formed SVG");
    let number = |node: roxmltree::Node, name: &str| -> f64 {
        node.attribute(name).map_or(0.0, |v| v.parse().unwrap())
    };
    document
        .descendants()
        .filter(|node| node.attribute("data-node").is_some())
        .map(|group| {
            let shape = group
                .children()
                .find(|c| c.attribute("class") == Some("bt-shape"))
                .expect("every node has a shape");
            let (left, right, top) = match shape.tag_name().name() {
                "rect" => {
                    let x = number(shape, "x");
                    (x, x + number(shape, "width"), number(shape, "y"))
                }
                "ellipse" => {
                    let (cx, rx) = (number(shape, "cx"), number(shape, "rx"));
                    (cx - rx, cx + rx, number(shape, "cy") - number(shape, "ry"))
                }
                "polygon" => {
                    let points: Vec<(f64, f64)> = shape
                        .attribute("points")
                        .unwrap()
                        .split(' ')
                        .map(|p| {
                            let (x, y) = p.split_once(',').unwrap();
                            (x.parse().unwrap(), y.parse().unwrap())
                        })
                        .collect();
                    let xs = points.iter().map(|p| p.0);
                    (
                        xs.clone().fold(f64::MAX, f64::min),
                        xs.fold(f64::MIN, f64::max),
                        points.iter().map(|p| p.1).fold(f64::MAX, f64::min),
                    )
                }
                other => panic!("unexpected shape {other}"),
            };
            SvgBox {
                id: group.attribute("data-node").unwrap().parse().unwrap(),
                class: group.attribute("class").unwrap().to_owned(),
                left,
                right,
                top,
                label: group
                    .children()
                    .find(|c| c.has_tag_name("text"))
                    .and_then(|t| t.text())
                    .unwrap_or_default()
                    .to_owned(),
            }
        })
        .collect()
}

#[test]
fn svg_draws_the_notation_left_to_right() {
    let program = program(&fixture("paper.bt"));
    let drawn = boxes(&svg(&program, Some("PickAndPlace")).unwrap());
    let labels: Vec<&str> = drawn.iter().map(|b| b.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "→",
            "?",
            "object_close",
            "approach_object",
            "?",
            "object_picked",
            "pick_object",
            "?",
            "object_placed",
            "place_object"
        ]
    );
    let ids: Vec<usize> = drawn.iter().map(|b| b.id).collect();
    assert_eq!(
        ids,
        (0..10).collect::<Vec<_>>(),
        "ids in pre-order, as in TreeInfo"
    );
    assert!(drawn[0].class.contains("bt-control"));
    assert!(drawn[2].class.contains("bt-condition"));
    assert!(drawn[3].class.contains("bt-action"));
    // Children below their parent, siblings left to right without overlapping.
    for (parent, children) in [(0, vec![1, 4, 7]), (1, vec![2, 3]), (4, vec![5, 6])] {
        for pair in children.windows(2) {
            assert!(drawn[pair[0]].right < drawn[pair[1]].left, "{pair:?}");
        }
        for child in children {
            assert!(drawn[child].top > drawn[parent].top);
        }
    }
}

#[test]
fn svg_of_a_thousand_nodes_has_no_overlaps() {
    let source = wide_source(250);
    let program = program(&source);
    let drawn = boxes(&svg(&program, None).unwrap());
    assert!(drawn.len() > 1000, "{}", drawn.len());
    let mut rows: std::collections::BTreeMap<i64, Vec<&SvgBox>> = Default::default();
    for b in &drawn {
        rows.entry((b.top * 10.0) as i64).or_default().push(b);
    }
    assert!(rows.len() >= 4);
    for row in rows.values_mut() {
        row.sort_by(|a, b| a.left.total_cmp(&b.left));
        for pair in row.windows(2) {
            assert!(
                pair[0].right < pair[1].left,
                "{:?} overlaps {:?}",
                pair[0],
                pair[1]
            );
        }
    }
}

/// A tree of `groups` fallbacks of a condition and a decorated action with arguments,
/// ten groups to a sequence, under one sequence: 4 * groups + groups / 10 + 1 nodes.
fn wide_source(groups: usize) -> String {
    let mut out =
        String::from("leaves L { condition ready(n: u32) action work(n: u32, speed: f32) }\n");
    out.push_str("tree Wide {\n  sequence {\n");
    for chunk in 0..groups / 10 {
        out.push_str("    sequence {\n");
        for i in chunk * 10..chunk * 10 + 10 {
            out.push_str(&format!(
                "      fallback {{ ready({i}) retry(2) work({i}, 0.5) }}\n"
            ));
        }
        out.push_str("    }\n");
    }
    out.push_str("  }\n}\n");
    out
}
