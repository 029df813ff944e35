//! Resolution: names to declarations, arguments to parameters, counts validated; the
//! AST becomes the checked [`crate::ir`].
//!
//! Resolution never stops at the first problem: a node that cannot be resolved is
//! reported and left out of its parent, so the checks after it still see the rest.

pub(crate) mod args;
mod data;
pub mod duration;
mod nodes;
mod properties;

use std::collections::HashMap;

use crate::ast::{self, File, Ident, Item};
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{self, Program};
use crate::names;

/// What resolution made of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The program, as complete as the errors allow. It is only handed to the code
    /// generator when no error was found anywhere.
    pub program: Program,
}

/// Resolves `file`, reporting into `diagnostics`.
pub fn resolve(file: &File, diagnostics: &mut Vec<Diagnostic>) -> Resolved {
    let mut leaves = leaves(file, diagnostics);
    let (trees, kept) = tree_names(file, leaves.as_ref(), diagnostics);
    // Every tree's parameters first: a use may come before the tree it uses.
    let tree_params: Vec<_> = kept
        .iter()
        .map(|def| {
            (
                def.name.clone(),
                params(&def.name, &def.params, diagnostics),
            )
        })
        .collect();
    let tree_modes: Vec<_> = kept.iter().map(|def| data::modes(&def.params)).collect();
    data::misplaced_modes(file, diagnostics);
    let leaf_names = leaf_names(leaves.as_ref());
    let effects = {
        let scope = nodes::Scope {
            leaves: leaves.as_ref(),
            leaf_names: &leaf_names,
            trees: &trees,
            unparsed: &file.unparsed_names,
            tree_params: &tree_params,
            params: &[],
            tree_modes: &tree_modes,
            modes: &[],
            vars: &[],
        };
        properties::effects(file, &scope, diagnostics)
    };
    let mut program_trees = Vec::new();
    // Which trees lost a node to an error: their asserts cannot tell a missing use from
    // one left out with the node.
    let mut broken = Vec::new();
    // Trees keep their source order; a duplicate is left out (uses resolve to the first).
    for ((def, (_, params)), modes) in kept.iter().zip(&tree_params).zip(&tree_modes) {
        check_visibility(def.vis.as_ref(), diagnostics);
        let vars = data::vars(def, params, diagnostics);
        let scope = nodes::Scope {
            leaves: leaves.as_ref(),
            leaf_names: &leaf_names,
            trees: &trees,
            unparsed: &file.unparsed_names,
            tree_params: &tree_params,
            params,
            tree_modes: &tree_modes,
            modes,
            vars: &vars,
        };
        let errors = diagnostics.iter().filter(|d| d.is_error()).count();
        let root = root(def, &scope, diagnostics);
        broken.push(diagnostics.iter().filter(|d| d.is_error()).count() > errors);
        program_trees.push(ir::Tree {
            vis: def.vis.clone(),
            name: def.name.clone(),
            params: params.clone(),
            modes: modes.clone(),
            vars,
            root,
            span: def.span.clone(),
            instance_of: None,
        });
    }
    if let Some(leaves) = &mut leaves {
        for (decl, effects) in leaves.decls.iter_mut().zip(effects) {
            decl.ensures = effects;
        }
    }
    let mut program = Program {
        leaves,
        trees: program_trees,
        asserts: Vec::new(),
    };
    let scope = nodes::Scope {
        leaves: program.leaves.as_ref(),
        leaf_names: &leaf_names,
        trees: &trees,
        unparsed: &file.unparsed_names,
        tree_params: &tree_params,
        params: &[],
        tree_modes: &tree_modes,
        modes: &[],
        vars: &[],
    };
    let asserts = properties::asserts(file, &scope, &program, &broken, diagnostics);
    program.asserts = asserts;
    Resolved { program }
}

/// Each leaf name's index in `leaves`; a name declared twice is its first declaration,
/// the one uses resolve to.
fn leaf_names(leaves: Option<&ir::Leaves>) -> HashMap<String, usize> {
    let mut names = HashMap::new();
    for (index, decl) in leaves.iter().flat_map(|l| l.decls.iter().enumerate()) {
        names.entry(decl.name.name.clone()).or_insert(index);
    }
    names
}

fn tree_defs(file: &File) -> Vec<&ast::TreeDef> {
    file.items
        .iter()
        .filter_map(|item| match item {
            Item::Tree(tree) => Some(tree),
            Item::Leaves(_) | Item::Import(_) | Item::Assert(_) => None,
        })
        .collect()
}

/// The leaves block. A second block is an error, but its declarations still count, so
/// that uses of them are not reported as unknown as well.
fn leaves(file: &File, diagnostics: &mut Vec<Diagnostic>) -> Option<ir::Leaves> {
    let mut blocks = file.items.iter().filter_map(|item| match item {
        Item::Leaves(block) => Some(block),
        Item::Tree(_) | Item::Import(_) | Item::Assert(_) => None,
    });
    let first = blocks.next()?;
    check_visibility(first.vis.as_ref(), diagnostics);
    check_not_keyword(&first.name, "a leaves block", diagnostics);
    let mut decls: Vec<ir::LeafDecl> = Vec::new();
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for block in std::iter::once(first).chain(blocks) {
        if !std::ptr::eq(block, first) {
            diagnostics.push(
                Diagnostic::new(
                    Code::SecondLeavesBlock,
                    "a source can have only one leaves block",
                    block.keyword.start..block.name.span.end,
                    "second leaves block",
                )
                .with_label(
                    first.keyword.start..first.name.span.end,
                    "the first is here",
                )
                .with_help(format!(
                    "move these declarations into `leaves {}`",
                    first.name.name
                )),
            );
        }
        for decl in &block.decls {
            if let Some(&previous) = by_name.get(decl.name.name.as_str()) {
                diagnostics.push(
                    Diagnostic::new(
                        Code::DuplicateLeaf,
                        format!("the leaf `{}` is declared twice", decl.name.name),
                        decl.name.span.clone(),
                        "declared again here",
                    )
                    .with_label(decls[previous].name.span.clone(), "first declared here")
                    .with_help("remove one of the declarations, or rename one"),
                );
                continue;
            }
            check_not_keyword(&decl.name, "a leaf", diagnostics);
            let params = params(&decl.name, &decl.params, diagnostics);
            let state = state(decl, diagnostics);
            by_name.insert(&decl.name.name, decls.len());
            decls.push(ir::LeafDecl {
                kind: decl.kind,
                name: decl.name.clone(),
                params,
                modes: data::modes(&decl.params),
                state,
                ensures: Vec::new(),
                span: decl.span.clone(),
            });
        }
    }
    // An action's start and halt hooks are methods of the same trait: a leaf with one
    // of their names would be a second method of that name.
    for decl in &decls {
        if decl.kind != ast::LeafKind::Action {
            continue;
        }
        for which in ["start", "halt"] {
            let hook = format!("{which}_{}", decl.name.name);
            if let Some(&clash) = by_name.get(hook.as_str()) {
                diagnostics.push(
                    Diagnostic::new(
                        Code::DuplicateLeaf,
                        format!(
                            "the leaf `{hook}` has the name of the {which} hook of `{}`",
                            decl.name.name
                        ),
                        decls[clash].name.span.clone(),
                        "declared here",
                    )
                    .with_label(
                        decl.name.span.clone(),
                        format!("an action, whose {which} hook is `{hook}`"),
                    )
                    .with_help(format!("rename `{hook}`")),
                );
            }
        }
    }
    let clock = clock(first, &decls, diagnostics);
    Some(ir::Leaves {
        vis: first.vis.clone(),
        name: first.name.clone(),
        decls,
        clock,
    })
}

/// The clock of the leaves block: at most one, and a method of the trait like the
/// leaves, so its name must not be one of theirs.
fn clock(
    block: &ast::LeavesBlock,
    decls: &[ir::LeafDecl],
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Ident> {
    let first = &block.clocks.first()?.name;
    for again in block.clocks[1..].iter().map(|clock| &clock.name) {
        diagnostics.push(
            Diagnostic::new(
                Code::SecondClock,
                "a leaves block can declare only one clock",
                again.span.clone(),
                "second clock",
            )
            .with_label(first.span.clone(), "the first is here")
            .with_help("every timing node reads the one clock; remove this declaration"),
        );
    }
    check_not_keyword(first, "a clock", diagnostics);
    let hooks = |decl: &ir::LeafDecl| {
        let name = decl.name.name.clone();
        match decl.kind {
            ast::LeafKind::Action => vec![format!("start_{name}"), format!("halt_{name}"), name],
            ast::LeafKind::Condition => vec![name],
        }
    };
    if let Some(decl) = decls.iter().find(|decl| hooks(decl).contains(&first.name)) {
        diagnostics.push(
            Diagnostic::new(
                Code::DuplicateLeaf,
                format!(
                    "the clock `{}` has the name of a method of `{}`",
                    first.name, decl.name.name
                ),
                first.span.clone(),
                "the clock",
            )
            .with_label(decl.name.span.clone(), "the leaf")
            .with_help(
                "the clock is a method of the leaves trait too: rename it, for example `now`",
            ),
        );
    }
    Some(first.clone())
}

/// The parameters of the leaf or tree `owner`, each checked.
fn params(
    owner: &Ident,
    params: &[ast::Param],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<(Ident, ast::TypeText)> {
    let mut out: Vec<(Ident, ast::TypeText)> = Vec::new();
    for param in params {
        if let Some((first, _)) = out.iter().find(|(name, _)| name.name == param.name.name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::DuplicateParam,
                    format!(
                        "`{}` has two parameters named `{}`",
                        owner.name, param.name.name
                    ),
                    param.name.span.clone(),
                    "used again here",
                )
                .with_label(first.span.clone(), "first used here")
                .with_help("give each parameter its own name"),
            );
        }
        check_not_keyword(&param.name, "a parameter", diagnostics);
        if let Err(error) = syn::parse_str::<syn::Type>(&param.ty.text) {
            diagnostics.push(
                Diagnostic::new(
                    Code::InvalidType,
                    format!("`{}` is not a Rust type", param.ty.text),
                    param.ty.span.clone(),
                    error.to_string(),
                )
                .with_help("parameter types are Rust types in scope where the trees are generated"),
            );
        }
        out.push((param.name.clone(), param.ty.clone()));
    }
    out
}

/// The per-use state type of an action: a Rust type. A condition returns at once, so it
/// never starts a run that a state would last for.
fn state(decl: &ast::LeafDecl, diagnostics: &mut Vec<Diagnostic>) -> Option<ast::TypeText> {
    let ty = decl.state.as_ref()?;
    if decl.kind == ast::LeafKind::Condition {
        diagnostics.push(
            Diagnostic::new(
                Code::ConditionState,
                format!("the condition `{}` cannot have a state", decl.name.name),
                ty.span.clone(),
                "a state",
            )
            .with_help(format!(
                "a condition is never Running, so each tick is a fresh start: declare `action {}` if it takes time",
                decl.name.name
            )),
        );
        return None;
    }
    if let Err(error) = syn::parse_str::<syn::Type>(&ty.text) {
        diagnostics.push(
            Diagnostic::new(
                Code::InvalidType,
                format!("`{}` is not a Rust type", ty.text),
                ty.span.clone(),
                error.to_string(),
            )
            .with_help(
                "the state is a Rust type in scope where the trees are generated, with `Default`",
            ),
        );
        return None;
    }
    Some(ty.clone())
}

/// The trees that are not duplicates, and each one's index among them by name.
fn tree_names<'a>(
    file: &'a File,
    leaves: Option<&ir::Leaves>,
    diagnostics: &mut Vec<Diagnostic>,
) -> (HashMap<&'a str, usize>, Vec<&'a ast::TreeDef>) {
    let mut names: HashMap<&str, usize> = HashMap::new();
    let mut kept: Vec<&ast::TreeDef> = Vec::new();
    for def in tree_defs(file) {
        let name = def.name.name.as_str();
        if let Some(&first) = names.get(name) {
            diagnostics.push(
                Diagnostic::new(
                    Code::DuplicateTree,
                    format!("the tree `{name}` is defined twice"),
                    def.name.span.clone(),
                    "defined again here",
                )
                .with_label(kept[first].name.span.clone(), "first defined here")
                .with_help("rename one of the trees"),
            );
            continue;
        }
        check_not_keyword(&def.name, "a tree", diagnostics);
        if let Some(leaves) = leaves {
            if let Some(leaf) = leaves.decls.iter().find(|leaf| leaf.name.name == name) {
                diagnostics.push(
                    Diagnostic::new(
                        Code::LeafAndTree,
                        format!("`{name}` is both a leaf and a tree"),
                        def.name.span.clone(),
                        "the tree",
                    )
                    .with_label(leaf.name.span.clone(), "the leaf")
                    .with_help("a use of the name could mean either: rename one of them"),
                );
            } else if leaves.name.name == name {
                diagnostics.push(
                    Diagnostic::new(
                        Code::LeafAndTree,
                        format!("`{name}` names both the leaves trait and a tree"),
                        def.name.span.clone(),
                        "the tree's struct",
                    )
                    .with_label(leaves.name.span.clone(), "the leaves trait")
                    .with_help("the trait and the struct would clash in Rust: rename one of them"),
                );
            }
        }
        names.insert(name, kept.len());
        kept.push(def);
    }
    (names, kept)
}

fn root(
    def: &ast::TreeDef,
    scope: &nodes::Scope<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> ir::Node {
    match def.body.as_slice() {
        [] => diagnostics.push(
            Diagnostic::new(
                Code::TreeRoot,
                format!("the tree `{}` is empty", def.name.name),
                def.body_span.clone(),
                "no root node",
            )
            .with_help("a tree holds exactly one node, such as `sequence { .. }`"),
        ),
        [_] => {}
        [_, second, ..] => diagnostics.push(
            Diagnostic::new(
                Code::TreeRoot,
                format!("the tree `{}` has {} root nodes", def.name.name, def.body.len()),
                second.span.clone(),
                "a second root node",
            )
            .with_help("a tree holds exactly one node: wrap these in `sequence { .. }` or `fallback { .. }`"),
        ),
    }
    let mut roots: Vec<ir::Node> = def
        .body
        .iter()
        .filter_map(|node| scope.node(node, diagnostics))
        .collect();
    if roots.len() == 1 {
        roots.remove(0)
    } else {
        // Stands in for a broken body so the checks can go on; never generated.
        ir::Node::Sequence {
            memory: false,
            children: roots,
            span: def.body_span.clone(),
        }
    }
}

fn check_visibility(vis: Option<&ast::Visibility>, diagnostics: &mut Vec<Diagnostic>) {
    let Some(vis) = vis else { return };
    if let Err(error) = syn::parse_str::<syn::Visibility>(&vis.text) {
        diagnostics.push(
            Diagnostic::new(
                Code::InvalidVisibility,
                format!("`{}` is not a Rust visibility", vis.text),
                vis.span.clone(),
                error.to_string(),
            )
            .with_help("write `pub`, `pub(crate)`, `pub(super)` or `pub(in path)`"),
        );
    }
}

/// Every name the generated code turns into a Rust identifier passes through here, so
/// that code generation never meets a name it cannot write (see
/// [`names::is_rust_identifier`]).
pub(crate) fn check_not_keyword(name: &Ident, what: &str, diagnostics: &mut Vec<Diagnostic>) {
    if name.name == "_" {
        diagnostics.push(
            Diagnostic::new(
                Code::RustKeyword,
                format!("`_` cannot name {what}"),
                name.span.clone(),
                "not a name in Rust",
            )
            .with_help("the generated code uses this name as a Rust identifier: give it a word"),
        );
    } else if !names::is_rust_identifier(&name.name) {
        diagnostics.push(
            Diagnostic::new(
                Code::RustKeyword,
                format!("`{}` is a Rust keyword and cannot name {what}", name.name),
                name.span.clone(),
                "a Rust keyword",
            )
            .with_help(format!(
                "the generated code uses this name as a Rust identifier: try `{}_`",
                name.name
            )),
        );
    }
}
