//! Every name and keyword of a source, with its span: what the editor functions look
//! up the position in.
//!
//! The index is built from the AST alone, so it works on a source with errors: the
//! items that parse are indexed, the others are not. A use names a leaf when a leaf of
//! that name is declared and a tree otherwise, as resolution decides.

use crate::ast::{ArgKind, File, Item, LeafDecl, LeafKind, Node, NodeKind, Span, TreeDef};

/// What a name stands for: the thing that a definition declares and a use refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// A condition or action of the leaves block.
    Leaf,
    /// A tree.
    Tree,
    /// The leaves block's trait.
    Leaves,
    /// A parameter of a tree, used as an argument inside that tree.
    Param,
}

impl SymbolKind {
    /// How the symbol is called in messages: `leaf`, `tree`, `leaves trait`.
    pub const fn word(self) -> &'static str {
        match self {
            SymbolKind::Leaf => "leaf",
            SymbolKind::Tree => "tree",
            SymbolKind::Leaves => "leaves trait",
            SymbolKind::Param => "tree parameter",
        }
    }
}

/// One place a name is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Occurrence {
    /// The name as written.
    pub span: Span,
    /// What it names.
    pub kind: SymbolKind,
    /// The name.
    pub name: String,
    /// Whether this is the declaration rather than a use.
    pub declaration: bool,
    /// For a tree parameter, the tree it belongs to (its index among the trees): two
    /// trees may each have a parameter of one name.
    pub owner: Option<usize>,
}

impl Occurrence {
    /// Whether `other` names the same thing.
    pub fn same_symbol(&self, other: &Occurrence) -> bool {
        self.kind == other.kind && self.name == other.name && self.owner == other.owner
    }
}

/// One keyword as written, as the parser read it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct KeywordUse {
    /// The keyword as written.
    pub span: Span,
    /// The word (`sequence`, `retry`, `tree`).
    pub word: String,
}

/// The names and keywords of a source, in source order.
#[derive(Debug, Clone, Default)]
pub(crate) struct Index {
    /// The source.
    pub source: String,
    /// The parsed source.
    pub file: File,
    /// Every name written, declarations and uses.
    pub occurrences: Vec<Occurrence>,
    /// Every keyword written.
    pub keywords: Vec<KeywordUse>,
}

impl Index {
    /// Parses `source` and indexes what parsed.
    pub fn new(source: &str) -> Index {
        let (file, _) = crate::parse::parse(source, crate::MAX_DEPTH);
        let mut index = Index {
            source: source.to_owned(),
            file,
            ..Index::default()
        };
        let file = std::mem::take(&mut index.file);
        for item in &file.items {
            match item {
                Item::Leaves(block) => {
                    index.keyword(block.keyword.clone(), "leaves");
                    index.declare(
                        block.name.span.clone(),
                        SymbolKind::Leaves,
                        &block.name.name,
                    );
                    for decl in &block.decls {
                        let word = leaf_word(decl.kind);
                        index.keyword(decl.span.start..decl.span.start + word.len(), word);
                        index.declare(decl.name.span.clone(), SymbolKind::Leaf, &decl.name.name);
                    }
                }
                Item::Tree(tree) => {
                    index.keyword(tree.keyword.clone(), "tree");
                    index.declare(tree.name.span.clone(), SymbolKind::Tree, &tree.name.name);
                }
                Item::Assert(assert) => index.keyword(assert.keyword.clone(), "assert"),
            }
        }
        for (owner, tree) in trees(&file).enumerate() {
            for param in &tree.params {
                index.occurrences.push(Occurrence {
                    span: param.name.span.clone(),
                    kind: SymbolKind::Param,
                    name: param.name.name.clone(),
                    declaration: true,
                    owner: Some(owner),
                });
            }
            let scope = Scope {
                owner,
                params: tree.params.iter().map(|p| p.name.name.as_str()).collect(),
            };
            for node in &tree.body {
                index.node(node, &scope);
            }
        }
        index.occurrences.sort_by_key(|o| o.span.start);
        index.keywords.sort_by_key(|k| k.span.start);
        index.file = file;
        index
    }

    fn declare(&mut self, span: Span, kind: SymbolKind, name: &str) {
        self.occurrences.push(Occurrence {
            span,
            kind,
            name: name.to_owned(),
            declaration: true,
            owner: None,
        });
    }

    fn keyword(&mut self, span: Span, word: &str) {
        self.keywords.push(KeywordUse {
            span,
            word: word.to_owned(),
        });
    }

    fn node(&mut self, node: &Node, scope: &Scope<'_>) {
        match &node.kind {
            NodeKind::Control(control) => {
                let mut span = control.keyword.span.clone();
                let mut word = control.keyword.name.clone();
                if let Some(star) = &control.star {
                    span.end = star.end;
                    word.push('*');
                }
                self.keyword(span, &word);
                for child in &control.children {
                    self.node(child, scope);
                }
            }
            NodeKind::Decorator(decorator) => {
                self.keyword(decorator.keyword.clone(), decorator.kind.keyword());
                if let Some(child) = &decorator.child {
                    self.node(child, scope);
                }
            }
            NodeKind::Use(use_) => {
                let name = &use_.name.name;
                let kind = if self.is_leaf(name) {
                    SymbolKind::Leaf
                } else {
                    SymbolKind::Tree
                };
                self.occurrences.push(Occurrence {
                    span: use_.name.span.clone(),
                    kind,
                    name: name.clone(),
                    declaration: false,
                    owner: None,
                });
                // A one-segment path that is a parameter's name is a use of it, as
                // resolution substitutes it.
                let args = use_.args.iter().flat_map(|args| &args.items);
                for arg in args.filter(|a| a.kind == ArgKind::Path) {
                    if scope.params.contains(&arg.text.as_str()) {
                        self.occurrences.push(Occurrence {
                            span: arg.span.clone(),
                            kind: SymbolKind::Param,
                            name: arg.text.clone(),
                            declaration: false,
                            owner: Some(scope.owner),
                        });
                    }
                }
            }
        }
    }

    fn is_leaf(&self, name: &str) -> bool {
        self.occurrences
            .iter()
            .any(|o| o.declaration && o.kind == SymbolKind::Leaf && o.name == name)
    }

    /// The name written at byte `offset`: the one that contains it, or the one that
    /// ends there (the cursor just after a word).
    pub fn occurrence_at(&self, offset: usize) -> Option<&Occurrence> {
        at(&self.occurrences, offset, |o| &o.span)
    }

    /// The keyword written at byte `offset`, as [`Index::occurrence_at`] finds names.
    pub fn keyword_at(&self, offset: usize) -> Option<&KeywordUse> {
        at(&self.keywords, offset, |k| &k.span)
    }

    /// Every occurrence of the symbol that `of` names, declarations first.
    pub fn occurrences_of(&self, of: &Occurrence) -> Vec<&Occurrence> {
        let mut found: Vec<&Occurrence> = self
            .occurrences
            .iter()
            .filter(|o| o.same_symbol(of))
            .collect();
        found.sort_by_key(|o| (!o.declaration, o.span.start));
        found
    }

    /// The declarations of leaves, in source order.
    pub fn leaf_decls(&self) -> impl Iterator<Item = &LeafDecl> {
        self.file.items.iter().flat_map(|item| match item {
            Item::Leaves(block) => block.decls.as_slice(),
            Item::Tree(_) | Item::Assert(_) => &[],
        })
    }

    /// The trees, in source order.
    pub fn trees(&self) -> impl Iterator<Item = &TreeDef> {
        trees(&self.file)
    }
}

/// The tree whose body is being indexed.
struct Scope<'a> {
    owner: usize,
    params: Vec<&'a str>,
}

fn trees(file: &File) -> impl Iterator<Item = &TreeDef> {
    file.items.iter().filter_map(|item| match item {
        Item::Tree(tree) => Some(tree),
        Item::Leaves(_) | Item::Assert(_) => None,
    })
}

/// The keyword that declares a leaf of `kind`.
pub(crate) const fn leaf_word(kind: LeafKind) -> &'static str {
    match kind {
        LeafKind::Condition => "condition",
        LeafKind::Action => "action",
    }
}

/// The element of `sorted` (by start) whose span holds `offset`; one that contains it
/// wins over one that only ends there.
fn at<T>(sorted: &[T], offset: usize, span: impl Fn(&T) -> &Span) -> Option<&T> {
    let after = sorted.partition_point(|x| span(x).start <= offset);
    let before = &sorted[..after];
    let last = before.last()?;
    if offset < span(last).end {
        return Some(last);
    }
    // `a|b`: the cursor at the end of one word and not inside the next.
    before.iter().rev().find(|x| span(x).end == offset)
}
