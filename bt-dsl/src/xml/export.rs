//! A checked program to BehaviorTree.CPP 4 XML.

use std::fmt::Write as _;

use crate::ast::{Arg, ArgKind, Ident, LeafKind, TypeText, Visibility};
use crate::codegen::docs::Docs;
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{Decorator, Effect, EffectArg, Node, Program, Tree};

use super::escape;
use crate::select::{SelectError, main_tree};

/// The program as a `BTCPP_format="4"` document: every tree, the main one chosen by
/// [`main_tree`] (the rule every command follows), and a `<TreeNodesModel>` declaring every leaf with its typed ports.
///
/// What BehaviorTree.CPP has no word for is written where it and Groot2 skip it, so that
/// [`import`](super::import()) gives the same program back: the leaves trait's name,
/// visibility and clock as attributes of the `<TreeNodesModel>`; each leaf's `state` and
/// `ensures` as attributes of its entry; each tree's visibility on its `<BehaviorTree>`
/// and its parameters' types in a `<SubTree>` entry of the model; a `parallel` without
/// memory as `_memory="false"`; the `assert` items as `<Assert>` elements; the doc
/// comments of `source` (the text the program's spans index; empty for none) as `doc`
/// attributes. `docs/interop.md` has the table.
///
/// An argument holding a character XML 1.0 cannot hold, not even as a character
/// reference, is written as it is: [`unwritable`] finds them, and `btc export` refuses
/// to write a program that has any.
pub fn export(
    program: &Program,
    source: &str,
    requested: Option<&str>,
) -> Result<String, SelectError> {
    let main = main_tree(program, requested)?;
    let docs = Docs::new(source);
    // A doc comment before the name at `at`, as the `doc` attribute, when there is one.
    let doc = |at: usize| -> String {
        let comments = docs.comments_before(at);
        match comments.is_empty() {
            true => String::new(),
            false => format!(r#" doc="{}""#, escape(&comments.join("\n"))),
        }
    };
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<root BTCPP_format="4" main_tree_to_execute="{}">"#,
        escape(&program.trees[main].name.name)
    );
    // The trees as written: a tree with parameters once, its parameters read as ports.
    for (_, tree) in program.source_trees() {
        let _ = writeln!(
            out,
            r#"  <BehaviorTree ID="{}"{}{}>"#,
            escape(&tree.name.name),
            visibility(tree.vis.as_ref()),
            doc(tree.name.span.start)
        );
        node(&mut out, program, tree, &tree.root, 2);
        out.push_str("  </BehaviorTree>\n");
    }
    match &program.leaves {
        Some(leaves) => {
            let clock = leaves.clock.as_ref().map_or_else(String::new, |clock| {
                let clock_doc = docs.comments_before(clock.span.start);
                let clock_doc = match clock_doc.is_empty() {
                    true => String::new(),
                    false => format!(r#" clock_doc="{}""#, escape(&clock_doc.join("\n"))),
                };
                format!(r#" clock="{}"{clock_doc}"#, escape(&clock.name))
            });
            let _ = writeln!(
                out,
                r#"  <TreeNodesModel leaves="{}"{}{clock}{}>"#,
                escape(&leaves.name.name),
                visibility(leaves.vis.as_ref()),
                doc(leaves.name.span.start)
            );
        }
        None => out.push_str("  <TreeNodesModel>\n"),
    }
    for decl in program.leaves.iter().flat_map(|leaves| &leaves.decls) {
        let element = element_of(decl.kind);
        let _ = write!(out, r#"    <{element} ID="{}""#, escape(&decl.name.name));
        if let Some(state) = &decl.state {
            let _ = write!(out, r#" state="{}""#, escape(&state.text));
        }
        if !decl.ensures.is_empty() {
            let effects: Vec<String> = decl
                .ensures
                .iter()
                .map(|effect| effect_text(program, decl, effect))
                .collect();
            let _ = write!(out, r#" ensures="{}""#, escape(&effects.join(", ")));
        }
        out.push_str(&doc(decl.name.span.start));
        if decl.params.is_empty() {
            out.push_str("/>\n");
            continue;
        }
        out.push_str(">\n");
        input_ports(&mut out, &decl.params);
        let _ = writeln!(out, "    </{element}>");
    }
    // Groot2 declares the ports of a subtree here; BehaviorTree.CPP reads them too, and
    // every use sets them all, so the types ride along without changing a tick.
    for (_, tree) in program.source_trees().filter(|(_, t)| t.is_template()) {
        let _ = writeln!(out, r#"    <SubTree ID="{}">"#, escape(&tree.name.name));
        input_ports(&mut out, &tree.params);
        out.push_str("    </SubTree>\n");
    }
    out.push_str("  </TreeNodesModel>\n");
    for assert in &program.asserts {
        let _ = writeln!(
            out,
            r#"  <Assert tree="{}">"#,
            escape(&program.trees[assert.tree].name.name)
        );
        for property in &assert.properties {
            let _ = writeln!(out, "    <Property>{}</Property>", escape(&property.text));
        }
        out.push_str("  </Assert>\n");
    }
    out.push_str("</root>\n");
    Ok(out)
}

/// ` visibility="pub(crate)"`, or nothing for an item without one.
fn visibility(vis: Option<&Visibility>) -> String {
    vis.map_or_else(String::new, |vis| {
        format!(r#" visibility="{}""#, escape(&vis.text))
    })
}

/// One `<input_port>` per parameter, the Rust type as written.
fn input_ports(out: &mut String, params: &[(Ident, TypeText)]) {
    for (name, ty) in params {
        let _ = writeln!(
            out,
            r#"      <input_port name="{}" type="{}"/>"#,
            escape(&name.name),
            escape(&ty.text)
        );
    }
}

/// An effect of `decl` as the source writes it: `at(place)`, `!path_blocked`.
fn effect_text(program: &Program, decl: &crate::ir::LeafDecl, effect: &Effect) -> String {
    let mut text = String::new();
    if effect.negated {
        text.push('!');
    }
    text.push_str(&program.leaf(effect.condition).name.name);
    if !effect.args.is_empty() {
        let args: Vec<&str> = effect
            .args
            .iter()
            .map(|arg| match arg {
                EffectArg::Param(i) => decl.params[*i].0.name.as_str(),
                EffectArg::Value(value) => value.as_str(),
            })
            .collect();
        let _ = write!(text, "({})", args.join(", "));
    }
    text
}

fn element_of(kind: LeafKind) -> &'static str {
    match kind {
        LeafKind::Condition => "Condition",
        LeafKind::Action => "Action",
    }
}

/// Writes `node`, a node of `owner`.
fn node(out: &mut String, program: &Program, owner: &Tree, node: &Node, depth: usize) {
    let indent = "  ".repeat(depth);
    let (element, attributes, children): (&str, String, &[Node]) = match node {
        Node::Sequence {
            memory, children, ..
        } => {
            let element = if *memory {
                "Sequence"
            } else {
                "ReactiveSequence"
            };
            (element, String::new(), children)
        }
        Node::Fallback {
            memory, children, ..
        } => {
            let element = if *memory {
                "Fallback"
            } else {
                "ReactiveFallback"
            };
            (element, String::new(), children)
        }
        Node::Parallel {
            memory,
            threshold,
            children,
            ..
        } => {
            // Ours fails as soon as success can no longer be reached.
            let failures = children.len() - threshold + 1;
            let mut attributes =
                format!(r#" success_count="{threshold}" failure_count="{failures}""#);
            // `Parallel` is `parallel*`; BehaviorTree.CPP skips attributes that begin
            // with `_` and are not its own.
            if !memory {
                attributes.push_str(r#" _memory="false""#);
            }
            ("Parallel", attributes, children)
        }
        Node::Decorator { kind, child, .. } => {
            let (element, attributes) = match kind {
                Decorator::Invert => ("Inverter", String::new()),
                Decorator::ForceSuccess => ("ForceSuccess", String::new()),
                Decorator::ForceFailure => ("ForceFailure", String::new()),
                Decorator::Retry(n) => ("RetryUntilSuccessful", format!(r#" num_attempts="{n}""#)),
                Decorator::Repeat(n) => ("Repeat", format!(r#" num_cycles="{n}""#)),
                Decorator::Timeout(d) => ("Timeout", format!(r#" msec="{}""#, millis(*d))),
                Decorator::Delay(d) => ("Delay", format!(r#" delay_msec="{}""#, millis(*d))),
            };
            (element, attributes, std::slice::from_ref(&**child))
        }
        Node::Leaf { decl, args, .. } => {
            // The compact form `<grasp hand="Left"/>`: BehaviorTree.CPP 4 refuses
            // `<Action ID=".."/>` under its reactive nodes, which look the child's tag up
            // as a node type.
            let decl = program.leaf(*decl);
            let attributes = ports(owner, &decl.params, args);
            (decl.name.name.as_str(), attributes, &[])
        }
        Node::Subtree { tree, args, .. } => {
            // A use with arguments is a SubTree with its ports set: to the literal, or to
            // `{p}`, the port of the tree around it that a parameter passes on.
            let used = &program.trees[*tree];
            let params = match used.instance_of {
                Some(template) => &program.trees[template].params,
                None => &used.params,
            };
            let attributes = format!(
                r#" ID="{}"{}"#,
                escape(&used.name.name),
                ports(owner, params, args)
            );
            ("SubTree", attributes, &[])
        }
    };
    if children.is_empty() {
        let _ = writeln!(out, "{indent}<{element}{attributes}/>");
        return;
    }
    let _ = writeln!(out, "{indent}<{element}{attributes}>");
    for child in children {
        self::node(out, program, owner, child, depth + 1);
    }
    let _ = writeln!(out, "{indent}</{element}>");
}

/// ` name="value"` for each parameter and its argument; an argument that is a parameter of
/// `owner` is `{name}`, the port of the subtree it is passed into.
fn ports(owner: &Tree, params: &[(Ident, TypeText)], args: &[Arg]) -> String {
    let mut attributes = String::new();
    for ((param, _), arg) in params.iter().zip(args) {
        let value = match owner.param(arg) {
            Some(index) => format!("{{{}}}", owner.params[index].0.name),
            None => port_value(&arg.kind, &arg.text),
        };
        let _ = write!(attributes, r#" {}="{}""#, param.name, escape(&value));
    }
    attributes
}

/// E0309 for each argument of `program` whose port value holds a character that XML 1.0
/// cannot hold at all (NUL and the other C0 controls but tab, newline and carriage return,
/// U+FFFE, U+FFFF): no character reference stands for them, so no reader of the document
/// could get the value back. Arguments are as written, each once.
pub fn unwritable(program: &Program) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (_, tree) in program.source_trees() {
        unwritable_in(&tree.root, &mut out);
        out.extend(data_not_exported(tree));
    }
    out
}

/// Variables and ports (LANGUAGE.md §7) are not written to BehaviorTree.CPP yet: rather
/// than export their names as constants, export refuses the tree, at each variable and
/// port.
fn data_not_exported(tree: &crate::ir::Tree) -> Vec<Diagnostic> {
    let ports = tree.ports().map(|p| &tree.params[p].0);
    let vars = tree.vars.iter().map(|var| &var.name);
    ports
        .chain(vars)
        .map(|name| {
            Diagnostic::new(
                Code::ExportData,
                format!(
                    "`btc export` does not write variables and ports yet: `{}` of `{}`",
                    name.name, tree.name.name
                ),
                name.span.clone(),
                "not exported",
            )
            .with_help("export a tree without variables and ports, or write its blackboard ports in the XML by hand")
        })
        .collect()
}

fn unwritable_in(node: &Node, out: &mut Vec<Diagnostic>) {
    if let Node::Leaf { args, .. } | Node::Subtree { args, .. } = node {
        for arg in args {
            let value = port_value(&arg.kind, &arg.text);
            if let Some(c) = value.chars().find(|&c| !is_xml_char(c)) {
                out.push(
                    Diagnostic::new(
                        Code::XmlUnwritable,
                        format!("`{}` cannot be written in XML", arg.text),
                        arg.span.clone(),
                        format!("holds U+{:04X}, which XML 1.0 cannot hold", u32::from(c)),
                    )
                    .with_help(
                        "XML 1.0 has no character, raw or escaped, for NUL, the other control \
                         characters but tab, newline and carriage return, U+FFFE and U+FFFF",
                    ),
                );
            }
        }
    }
    for child in node.children() {
        unwritable_in(child, out);
    }
}

/// Whether XML 1.0 can hold `c` (its production `Char`; a Rust `char` is never a
/// surrogate).
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{FFFD}' | '\u{10000}'..)
}

/// A duration in BehaviorTree.CPP's whole milliseconds, rounded up: a sub-millisecond
/// part never makes a timeout or delay shorter than written.
fn millis(duration: std::time::Duration) -> u128 {
    duration.as_nanos().div_ceil(1_000_000)
}

/// An argument as BehaviorTree.CPP reads a port: string and character literals by
/// their value (`"a b"` → `a b`), everything else as written (`Hand::Left`, `-3`).
pub(crate) fn port_value(kind: &ArgKind, text: &str) -> String {
    match kind {
        ArgKind::Str => syn::parse_str::<syn::LitStr>(text)
            .map(|lit| lit.value())
            .unwrap_or_else(|_| text.to_owned()),
        ArgKind::Char => syn::parse_str::<syn::LitChar>(text)
            .map(|lit| lit.value().to_string())
            .unwrap_or_else(|_| text.to_owned()),
        _ => text.to_owned(),
    }
}
