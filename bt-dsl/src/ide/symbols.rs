//! Document symbols: the outline of a source, the leaves block with its leaves and
//! each tree.

use super::hover::{signature, tree_signature};
use super::index::Index;
use crate::ast::{Item, LeafKind, Span};

/// What an outline entry is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutlineKind {
    /// The leaves block: a trait.
    Leaves,
    /// A condition.
    Condition,
    /// An action.
    Action,
    /// A tree: a struct.
    Tree,
}

/// One entry of the outline.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Symbol {
    /// The name.
    pub name: String,
    /// What it is.
    pub kind: OutlineKind,
    /// A short description: a leaf's signature, a tree's root keyword.
    pub detail: String,
    /// The whole item or declaration.
    pub span: Span,
    /// The name in it.
    pub selection: Span,
    /// The leaves of a leaves block; empty otherwise.
    pub children: Vec<Symbol>,
}

/// See [`super::Analysis::symbols`].
pub(crate) fn symbols(index: &Index) -> Vec<Symbol> {
    index
        .file()
        .items
        .iter()
        // The items of the files imported are in their own outlines.
        .filter(|item| index.in_root(item_span(item)))
        .filter_map(|item| match item {
            // Properties declare nothing.
            Item::Assert(_) => None,
            Item::Import(_) => None,
            Item::Leaves(block) => Some(Symbol {
                name: block.name.name.clone(),
                kind: OutlineKind::Leaves,
                detail: "leaves".to_owned(),
                span: block.span.clone(),
                selection: block.name.span.clone(),
                children: block
                    .decls
                    .iter()
                    .map(|decl| Symbol {
                        name: decl.name.name.clone(),
                        kind: match decl.kind {
                            LeafKind::Condition => OutlineKind::Condition,
                            LeafKind::Action => OutlineKind::Action,
                        },
                        detail: signature(decl),
                        span: decl.span.clone(),
                        selection: decl.name.span.clone(),
                        children: Vec::new(),
                    })
                    .collect(),
            }),
            Item::Tree(tree) => Some(Symbol {
                name: tree.name.name.clone(),
                kind: OutlineKind::Tree,
                detail: tree_signature(tree),
                span: tree.span.clone(),
                selection: tree.name.span.clone(),
                children: Vec::new(),
            }),
        })
        .collect()
}

fn item_span(item: &Item) -> &Span {
    match item {
        Item::Leaves(block) => &block.span,
        Item::Tree(tree) => &tree.span,
        Item::Assert(assert) => &assert.span,
        Item::Import(import) => &import.span,
    }
}

#[cfg(test)]
mod tests {
    use super::OutlineKind;
    use crate::ide::symbols;

    #[test]
    fn the_outline_nests_leaves_in_their_block() {
        let source = "leaves L { condition c action a(x: u8) }\ntree T { a(1) }\ntree { broken }\ntree U(n: u8) { a(n) }";
        let outline = symbols(source);
        let names: Vec<(&str, OutlineKind)> =
            outline.iter().map(|s| (s.name.as_str(), s.kind)).collect();
        assert_eq!(
            names,
            [
                ("L", OutlineKind::Leaves),
                ("T", OutlineKind::Tree),
                ("U", OutlineKind::Tree)
            ]
        );
        let leaves: Vec<(&str, &str)> = outline[0]
            .children
            .iter()
            .map(|s| (s.name.as_str(), s.detail.as_str()))
            .collect();
        assert_eq!(leaves, [("c", "condition c"), ("a", "action a(x: u8)")]);
        assert_eq!(&source[outline[1].span.clone()], "tree T { a(1) }");
        assert_eq!(&source[outline[1].selection.clone()], "T");
        assert_eq!(outline[2].detail, "tree U(n: u8)");
    }
}
