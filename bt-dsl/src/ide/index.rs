//! Every name and keyword of a source, with its span: what the editor functions look
//! up the position in.
//!
//! The index is built from the AST alone, so it works on a source with errors: the
//! items that parse are indexed, the others are not. A use names a leaf when a leaf of
//! that name is declared and a tree otherwise, as resolution decides.
//!
//! A source is indexed with the files it imports, as [`crate::sources`] reads them: the
//! texts one after the other, every span an offset into [`Sources::text`], so that a
//! name declared in one file and used in another is one symbol.

use std::collections::HashSet;

use crate::ast::{
    ArgKind, AssertDef, File, Item, LeafDecl, LeafKind, Node, NodeKind, PropertyKind, Span,
    TreeDef, Use,
};
use crate::sources::{ImportLink, Loaded, Sources};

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

/// The names and keywords of a source and its imports, in the order of
/// [`Sources::text`].
#[derive(Debug, Clone)]
pub(crate) struct Index {
    /// The source and its imports, parsed.
    pub loaded: Loaded,
    /// Every name written, declarations and uses.
    pub occurrences: Vec<Occurrence>,
    /// Every keyword written.
    pub keywords: Vec<KeywordUse>,
    /// The names of the leaves declared.
    leaves: HashSet<String>,
}

impl Index {
    /// Indexes what parsed of a loaded source.
    pub fn new(loaded: Loaded) -> Index {
        let mut index = Index {
            loaded,
            occurrences: Vec::new(),
            keywords: Vec::new(),
            leaves: HashSet::new(),
        };
        let file = std::mem::take(&mut index.loaded.file);
        let imports = std::mem::take(&mut index.loaded.imports);
        for link in &imports {
            index.keyword(link.import.keyword.clone(), "import");
        }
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
                    for clock in &block.clocks {
                        index.keyword(clock.span.start..clock.name.span.start, "clock");
                    }
                }
                Item::Tree(tree) => {
                    index.keyword(tree.keyword.clone(), "tree");
                    index.declare(tree.name.span.clone(), SymbolKind::Tree, &tree.name.name);
                }
                Item::Assert(assert) => index.keyword(assert.keyword.clone(), "assert"),
                // Loading replaced each import by the file it reads: see the links above.
                Item::Import(_) => {}
            }
        }
        // The uses, once every leaf is declared: a use names a leaf or a tree by that.
        for decl in file.items.iter().flat_map(|item| match item {
            Item::Leaves(block) => block.decls.as_slice(),
            Item::Tree(_) | Item::Import(_) | Item::Assert(_) => &[],
        }) {
            index.clauses(decl);
        }
        for item in &file.items {
            if let Item::Assert(assert) = item {
                index.assert(assert);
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
        index.loaded.file = file;
        index.loaded.imports = imports;
        index
    }

    /// The source and its imports, one after the other.
    pub fn text(&self) -> &str {
        &self.loaded.sources.text
    }

    /// The files read.
    pub fn sources(&self) -> &Sources {
        &self.loaded.sources
    }

    /// The parsed items of every file.
    pub fn file(&self) -> &File {
        &self.loaded.file
    }

    /// The text of the source itself, without its imports; its offsets are those of
    /// [`Index::text`], since it comes first.
    pub fn root(&self) -> &str {
        self.loaded.sources.file_text(0)
    }

    /// Whether `span` is in the source itself rather than in a file it imports.
    pub fn in_root(&self, span: &Span) -> bool {
        span.start <= self.loaded.sources.files[0].range.end
    }

    /// The import whose path literal is at byte `offset`.
    pub fn import_at(&self, offset: usize) -> Option<&ImportLink> {
        self.loaded.imports.iter().find(|link| {
            link.import.path_span.contains(&offset) || link.import.path_span.end == offset
        })
    }

    fn declare(&mut self, span: Span, kind: SymbolKind, name: &str) {
        if kind == SymbolKind::Leaf {
            self.leaves.insert(name.to_owned());
        }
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
            NodeKind::Use(use_) => self.use_(use_, Some(scope)),
        }
    }

    /// A use of a leaf or a tree, and its arguments: a one-segment path that is a
    /// parameter of the tree it is in is a use of that parameter, as resolution
    /// substitutes it.
    fn use_(&mut self, use_: &Use, scope: Option<&Scope<'_>>) {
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
        let Some(scope) = scope else {
            return;
        };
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

    /// The `state` and `ensures` clauses of a declaration: keywords, and the
    /// conditions its effects name.
    fn clauses(&mut self, decl: &LeafDecl) {
        let text = &self.loaded.sources.text;
        // Neither keyword keeps its span in the AST: each is the last word of its
        // name before what it introduces.
        let before = |word: &str, end: usize| {
            text[decl.span.start..end]
                .rfind(word)
                .map(|at| decl.span.start + at..decl.span.start + at + word.len())
        };
        let state = decl
            .state
            .as_ref()
            .and_then(|s| before("state", s.span.start));
        let ensures = decl
            .ensures
            .first()
            .and_then(|f| before("ensures", f.span.start));
        if let Some(span) = state {
            self.keyword(span, "state");
        }
        if let Some(span) = ensures {
            self.keyword(span, "ensures");
        }
        for literal in &decl.ensures {
            self.use_(&literal.use_, None);
        }
    }

    /// An `assert` item: the tree it is about, and the leaves its properties name.
    fn assert(&mut self, assert: &AssertDef) {
        self.occurrences.push(Occurrence {
            span: assert.tree.span.clone(),
            kind: SymbolKind::Tree,
            name: assert.tree.name.clone(),
            declaration: false,
            owner: None,
        });
        for property in &assert.properties {
            let start = property.span.start;
            match &property.kind {
                PropertyKind::Requires { leaf, conditions } => {
                    self.use_(leaf, None);
                    let keyword = conditions.first().and_then(|first| {
                        let between = &self.loaded.sources.text[start..first.span.start];
                        between
                            .rfind("requires")
                            .map(|at| start + at..start + at + "requires".len())
                    });
                    if let Some(span) = keyword {
                        self.keyword(span, "requires");
                    }
                    for literal in conditions {
                        self.use_(&literal.use_, None);
                    }
                }
                PropertyKind::Exclusive { uses } => {
                    self.keyword(start..start + "exclusive".len(), "exclusive");
                    for use_ in uses {
                        self.use_(use_, None);
                    }
                }
                PropertyKind::Converges => {
                    self.keyword(start..start + "converges".len(), "converges");
                }
            }
        }
    }

    fn is_leaf(&self, name: &str) -> bool {
        self.leaves.contains(name)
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
        self.loaded.file.items.iter().flat_map(|item| match item {
            Item::Leaves(block) => block.decls.as_slice(),
            Item::Tree(_) | Item::Import(_) | Item::Assert(_) => &[],
        })
    }

    /// The trees, in source order.
    pub fn trees(&self) -> impl Iterator<Item = &TreeDef> {
        trees(&self.loaded.file)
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
        Item::Leaves(_) | Item::Import(_) | Item::Assert(_) => None,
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
