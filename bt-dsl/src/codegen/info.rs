//! The node table of a tree: one `NodeInfo` per node, in depth-first pre-order.

use proc_macro2::TokenStream;
use quote::quote;

use super::layout::Layout;
use crate::ast::LeafKind;
use crate::ir::{Decorator, Node, Program};

/// The initializer of the tree's static `TreeInfo`.
pub(crate) fn tree_info(
    program: &Program,
    name: &str,
    layout: &Layout<'_>,
    source: &str,
    spans: &dyn super::SpanMap,
) -> TokenStream {
    let rt = super::tokens::runtime();
    let lines = super::LineIndex::new(source);
    let nodes = layout.nodes.iter().map(|slot| {
        let (kind, label) = describe(program, slot.node);
        let kind = proc_macro2::Ident::new(kind, proc_macro2::Span::call_site());
        let parent = match slot.parent {
            Some(parent) => {
                let parent = super::tokens::int(parent as u64);
                quote! { Some(#parent) }
            }
            None => quote! { None },
        };
        let (line, column) = spans.line_col(&lines, slot.node.span().start);
        let (line, column) = (
            super::tokens::int(line as u64),
            super::tokens::int(column as u64),
        );
        quote! { NodeInfo::new(#kind, #label, #parent, #line, #column) }
    });
    // The imports are local to this initializer, which holds no user tokens.
    quote! {
        {
            use #rt::NodeInfo;
            use #rt::NodeKind::*;
            use ::core::option::Option::{None, Some};
            #rt::TreeInfo {
                name: #name,
                nodes: &[#(#nodes),*],
            }
        }
    }
}

/// The `NodeKind` variant and the name of a node.
fn describe(program: &Program, node: &Node) -> (&'static str, String) {
    match node {
        Node::Sequence { memory: false, .. } => ("Sequence", "sequence".into()),
        Node::Sequence { memory: true, .. } => ("SequenceWithMemory", "sequence*".into()),
        Node::Fallback { memory: false, .. } => ("Fallback", "fallback".into()),
        Node::Fallback { memory: true, .. } => ("FallbackWithMemory", "fallback*".into()),
        Node::Parallel {
            memory: false,
            threshold,
            ..
        } => ("Parallel", Node::parallel_text(false, *threshold)),
        Node::Parallel {
            memory: true,
            threshold,
            ..
        } => ("ParallelWithMemory", Node::parallel_text(true, *threshold)),
        Node::Decorator { kind, .. } => (
            match kind {
                Decorator::Invert => "Invert",
                Decorator::ForceSuccess => "ForceSuccess",
                Decorator::ForceFailure => "ForceFailure",
                Decorator::Retry(_) => "Retry",
                Decorator::Repeat(_) => "Repeat",
                Decorator::Timeout(_) => "Timeout",
                Decorator::Delay(_) => "Delay",
            },
            kind.text(),
        ),
        Node::Leaf { decl, args, .. } => {
            let decl = program.leaf(*decl);
            let kind = match decl.kind {
                LeafKind::Condition => "Condition",
                LeafKind::Action => "Action",
            };
            (kind, leaf_call_text(&decl.name.name, args))
        }
        Node::Subtree { tree, args, .. } => (
            "Subtree",
            leaf_call_text(&program.trees[*tree].name.name, args),
        ),
    }
}

/// `grasp(Hand::Left)`, or just `approach_object` without arguments.
pub(crate) fn leaf_call_text(name: &str, args: &[crate::ast::Arg]) -> String {
    if args.is_empty() {
        name.to_owned()
    } else {
        let args: Vec<&str> = args.iter().map(|arg| arg.text.as_str()).collect();
        format!("{name}({})", args.join(", "))
    }
}
