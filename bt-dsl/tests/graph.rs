//! Diagrams: snapshots of dot and Mermaid output, escaping, and tree selection.

use bt_dsl::graph::{GraphError, dot, mermaid};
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
}

#[test]
fn every_construct_as_clusters() {
    let program = program(&fixture("every_construct.bt"));
    insta::assert_snapshot!("every_construct_dot", dot(&program, None).unwrap());
    insta::assert_snapshot!("every_construct_mermaid", mermaid(&program, None).unwrap());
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
