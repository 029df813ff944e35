//! Diagrams of trees in the notation of Colledanchise & Ögren: what `btc graph` draws.
//!
//! | node | drawn as |
//! |---|---|
//! | `sequence`, `sequence*` | a square labelled `→`, `→*` |
//! | `fallback`, `fallback*` | a square labelled `?`, `?*` |
//! | `parallel(M)` | a square labelled `⇉ M` |
//! | decorator | a diamond labelled `invert`, `force_success`, `force_failure`, `retry(n)`, `repeat(n)` |
//! | action | a rectangle labelled with its use, arguments included: `grasp(Hand::Left)` |
//! | condition | an ellipse labelled with its use |
//! | subtree use | a dashed, rounded box with the tree's name; not expanded (the used tree is drawn on its own) |
//!
//! Children are drawn left to right in order, below their parent. With no tree named,
//! a program with one tree draws it; with several, each is drawn as a cluster titled
//! with its name.
//!
//! [`dot`] and [`mermaid`] leave the layout to Graphviz or Mermaid; [`svg`] lays the
//! tree out itself ([`layout`]) and needs nothing installed.

use std::fmt;

pub mod layout;
mod svg;

pub use svg::svg;

use crate::ast::LeafKind;
use crate::ir::{Node, Program, Tree};

/// Why no diagram could be drawn.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GraphError {
    /// The program has no trees.
    NoTrees,
    /// No tree has the name asked for.
    UnknownTree {
        /// The name asked for.
        name: String,
        /// A tree with a close name, if any.
        suggestion: Option<String>,
        /// Every tree's name, in source order.
        trees: Vec<String>,
    },
}

impl fmt::Display for GraphError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GraphError::NoTrees => f.write_str("the source defines no trees"),
            GraphError::UnknownTree {
                name,
                suggestion,
                trees,
            } => {
                write!(f, "no tree is called `{name}`")?;
                match suggestion {
                    Some(suggestion) => write!(f, "; did you mean `{suggestion}`?"),
                    None => write!(f, "; the trees are: {}", trees.join(", ")),
                }
            }
        }
    }
}

impl std::error::Error for GraphError {}

/// The shapes of the notation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Control,
    Decorator,
    Action,
    Condition,
    Subtree,
}

/// A diagram independent of its output syntax: boxes, and edges from parent to child.
struct Diagram<'p> {
    /// The trees drawn, each with its nodes `(id, label, shape)` and edges in order.
    clusters: Vec<Cluster<'p>>,
    /// Whether the trees are drawn as titled clusters.
    titled: bool,
}

struct Cluster<'p> {
    tree: &'p Tree,
    nodes: Vec<(usize, String, Shape)>,
    edges: Vec<(usize, usize)>,
}

fn diagram<'p>(program: &'p Program, tree: Option<&str>) -> Result<Diagram<'p>, GraphError> {
    let trees: Vec<&Tree> = match tree {
        Some(name) => vec![program.tree(name).ok_or_else(|| {
            let names = program.source_trees().map(|(_, t)| t.name.name.as_str());
            GraphError::UnknownTree {
                name: name.to_owned(),
                suggestion: crate::names::did_you_mean(name, names).map(str::to_owned),
                trees: program
                    .source_trees()
                    .map(|(_, t)| t.name.name.clone())
                    .collect(),
            }
        })?],
        None if program.trees.is_empty() => return Err(GraphError::NoTrees),
        // The trees as written: instances are their templates with the arguments in place.
        None => program.source_trees().map(|(_, t)| t).collect(),
    };
    let mut next_id = 0;
    let clusters = trees
        .iter()
        .map(|tree| {
            let mut cluster = Cluster {
                tree,
                nodes: Vec::new(),
                edges: Vec::new(),
            };
            walk(program, &tree.root, &mut cluster, &mut next_id);
            cluster
        })
        .collect();
    Ok(Diagram {
        clusters,
        titled: trees.len() > 1,
    })
}

/// Adds `node` and its descendants, depth first so that ids read in source order.
fn walk(program: &Program, node: &Node, cluster: &mut Cluster<'_>, next_id: &mut usize) {
    let id = *next_id;
    *next_id += 1;
    let (label, shape) = label(program, node);
    cluster.nodes.push((id, label, shape));
    for child in node.children() {
        cluster.edges.push((id, *next_id));
        walk(program, child, cluster, next_id);
    }
}

fn label(program: &Program, node: &Node) -> (String, Shape) {
    let star = |memory: bool| if memory { "*" } else { "" };
    match node {
        Node::Sequence { memory, .. } => (format!("→{}", star(*memory)), Shape::Control),
        Node::Fallback { memory, .. } => (format!("?{}", star(*memory)), Shape::Control),
        Node::Parallel {
            memory, threshold, ..
        } => (format!("⇉{} {threshold}", star(*memory)), Shape::Control),
        // Timing nodes are decorators too: the paper's diamond, with the duration.
        Node::Decorator { kind, .. } => (kind.text(), Shape::Decorator),
        Node::Leaf { decl, args, .. } => {
            let decl = program.leaf(*decl);
            let mut text = decl.name.name.clone();
            if !args.is_empty() {
                let args: Vec<&str> = args.iter().map(|a| a.text.as_str()).collect();
                text = format!("{text}({})", args.join(", "));
            }
            let shape = match decl.kind {
                LeafKind::Action => Shape::Action,
                LeafKind::Condition => Shape::Condition,
            };
            (text, shape)
        }
        Node::Subtree { tree, args, .. } => (
            crate::interpret::call_text(&program.trees[*tree].name.name, args),
            Shape::Subtree,
        ),
    }
}

/// The tree named `tree` (or, without a name, the only tree or all of them) in
/// Graphviz's dot language. Render it with `dot -Tsvg`.
pub fn dot(program: &Program, tree: Option<&str>) -> Result<String, GraphError> {
    let diagram = diagram(program, tree)?;
    let name = match (&diagram.titled, diagram.clusters.first()) {
        (false, Some(cluster)) => cluster.tree.name.name.as_str(),
        _ => "trees",
    };
    let mut out = format!("digraph \"{}\" {{\n", dot_escape(name));
    out.push_str(
        "    rankdir=TB;\n    ordering=out;\n    nodesep=0.3;\n    fontname=\"Helvetica\";\n",
    );
    out.push_str("    node [fontname=\"Helvetica\", fontsize=12];\n");
    out.push_str("    edge [arrowhead=none];\n");
    for (i, cluster) in diagram.clusters.iter().enumerate() {
        let indent = if diagram.titled { "        " } else { "    " };
        if diagram.titled {
            out.push_str(&format!(
                "    subgraph cluster_{i} {{\n        label=\"{}\";\n        style=rounded;\n",
                dot_escape(&cluster.tree.name.name)
            ));
        }
        for (id, label, shape) in &cluster.nodes {
            let attributes = match shape {
                Shape::Control => "shape=square, fontsize=16, margin=0.02, width=0.4",
                Shape::Decorator => "shape=diamond",
                Shape::Action => "shape=box",
                Shape::Condition => "shape=ellipse",
                Shape::Subtree => "shape=box, style=\"dashed,rounded\"",
            };
            out.push_str(&format!(
                "{indent}n{id} [label=\"{}\", {attributes}];\n",
                dot_escape(label)
            ));
        }
        for (from, to) in &cluster.edges {
            out.push_str(&format!("{indent}n{from} -> n{to};\n"));
        }
        if diagram.titled {
            out.push_str("    }\n");
        }
    }
    out.push_str("}\n");
    Ok(out)
}

/// The tree named `tree` (or, without a name, the only tree or all of them) as a
/// Mermaid flowchart.
pub fn mermaid(program: &Program, tree: Option<&str>) -> Result<String, GraphError> {
    let diagram = diagram(program, tree)?;
    let mut out = String::from("flowchart TB\n");
    let mut controls = Vec::new();
    let mut subtrees = Vec::new();
    for (i, cluster) in diagram.clusters.iter().enumerate() {
        let indent = if diagram.titled { "        " } else { "    " };
        if diagram.titled {
            out.push_str(&format!(
                "    subgraph tree{i}[\"{}\"]\n",
                mermaid_escape(&cluster.tree.name.name)
            ));
        }
        for (id, label, shape) in &cluster.nodes {
            let label = mermaid_escape(label);
            let node = match shape {
                Shape::Control | Shape::Action => format!("n{id}[\"{label}\"]"),
                Shape::Decorator => format!("n{id}{{\"{label}\"}}"),
                Shape::Condition => format!("n{id}([\"{label}\"])"),
                Shape::Subtree => format!("n{id}[[\"{label}\"]]"),
            };
            out.push_str(&format!("{indent}{node}\n"));
            match shape {
                Shape::Control => controls.push(format!("n{id}")),
                Shape::Subtree => subtrees.push(format!("n{id}")),
                _ => {}
            }
        }
        for (from, to) in &cluster.edges {
            out.push_str(&format!("{indent}n{from} --- n{to}\n"));
        }
        if diagram.titled {
            out.push_str("    end\n");
        }
    }
    out.push_str("    classDef control font-size:18px,font-weight:bold\n");
    out.push_str("    classDef subtree stroke-dasharray:5 5\n");
    for (ids, class) in [(controls, "control"), (subtrees, "subtree")] {
        if !ids.is_empty() {
            out.push_str(&format!("    class {} {class}\n", ids.join(",")));
        }
    }
    Ok(out)
}

/// `text` inside a dot double-quoted string: backslashes and quotes escaped, line
/// breaks as `\n` (a label's only escape sequences are the ones written here).
pub fn dot_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}

/// `text` inside a Mermaid double-quoted label: the characters Mermaid would read as
/// markup or as the end of the label become entity codes (`#quot;`, `#35;`, ...).
pub fn mermaid_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '"' => out.push_str("#quot;"),
            '#' => out.push_str("#35;"),
            '&' => out.push_str("#amp;"),
            '<' => out.push_str("#lt;"),
            '>' => out.push_str("#gt;"),
            '\n' => out.push_str("<br>"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}
