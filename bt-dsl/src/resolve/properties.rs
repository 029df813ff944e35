//! Resolving `assert` items and `ensures` effects (LANGUAGE.md §6): the names they use
//! are the leaves of the leaves block, with the arguments of a leaf use.

use std::collections::HashMap;

use super::nodes::Scope;
use crate::ast::{self, ArgKind, AssertDef, Item, LeafKind, PropertyKind};
use crate::diagnostic::{Code, Diagnostic};
use crate::interpret::call_text;
use crate::ir::{self, EffectArg, LeafRef};

/// The effects of every declaration, by declaration index: the first declaration of
/// each name in the leaves blocks of `file` is the one that counts.
pub fn effects(
    file: &ast::File,
    scope: &Scope<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Vec<ir::Effect>> {
    let count = scope.leaves.map_or(0, |l| l.decls.len());
    let mut out: Vec<Option<Vec<ir::Effect>>> = vec![None; count];
    let decls = file.items.iter().flat_map(|item| match item {
        Item::Leaves(block) => block.decls.as_slice(),
        _ => &[],
    });
    for decl in decls {
        let Some(index) = scope.leaf_index(&decl.name.name) else {
            continue;
        };
        if out[index].is_some() {
            continue;
        }
        out[index] = Some(decl_effects(decl, scope, diagnostics));
    }
    out.into_iter().map(Option::unwrap_or_default).collect()
}

fn decl_effects(
    decl: &ast::LeafDecl,
    scope: &Scope<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<ir::Effect> {
    if decl.kind == LeafKind::Condition {
        if let (Some(first), Some(last)) = (decl.ensures.first(), decl.ensures.last()) {
            diagnostics.push(
                Diagnostic::new(
                    Code::EffectOfCondition,
                    format!("the condition `{}` cannot have effects", decl.name.name),
                    first.span.start..last.span.end,
                    "a condition only reads the world",
                )
                .with_help("declare the effects on the actions that change the world"),
            );
        }
        return Vec::new();
    }
    let params: HashMap<&str, usize> = decl
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.name.as_str(), i))
        .collect();
    decl.ensures
        .iter()
        .filter_map(|literal| {
            let (condition, args) = condition(scope, &literal.use_, diagnostics)?;
            let args = args
                .iter()
                .map(|arg| match (&arg.kind, params.get(arg.text.as_str())) {
                    (ArgKind::Path, Some(&i)) => EffectArg::Param(i),
                    _ => EffectArg::Value(arg.text.clone()),
                })
                .collect();
            Some(ir::Effect {
                negated: literal.negated,
                condition,
                args,
                span: literal.span.clone(),
            })
        })
        .collect()
}

/// The `assert` items of `file`.
pub fn asserts(
    file: &ast::File,
    scope: &Scope<'_>,
    program: &ir::Program,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<ir::Assert> {
    file.items
        .iter()
        .filter_map(|item| match item {
            Item::Assert(def) => assert(def, scope, program, diagnostics),
            _ => None,
        })
        .collect()
}

fn assert(
    def: &AssertDef,
    scope: &Scope<'_>,
    program: &ir::Program,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<ir::Assert> {
    let Some(&tree) = scope.trees.get(def.tree.name.as_str()) else {
        let mut diagnostic = Diagnostic::new(
            Code::UnknownName,
            format!("there is no tree `{}` to assert about", def.tree.name),
            def.tree.span.clone(),
            "not a tree",
        );
        if let Some(close) = crate::names::did_you_mean(&def.tree.name, scope.trees.keys().copied())
        {
            diagnostic = diagnostic.with_help(format!("did you mean `{close}`?"));
        }
        diagnostics.push(diagnostic);
        return None;
    };
    let calls = crate::interpret::leaf_uses(program, tree);
    let tree_name = &def.tree.name;
    let mut properties = Vec::new();
    for property in &def.properties {
        let leaf_ref = |use_: &ast::Use, diagnostics: &mut Vec<Diagnostic>| {
            let leaf = leaf(scope, use_, diagnostics)?;
            let used = calls.iter().any(|(decl, call)| {
                *decl == leaf.decl && leaf.call.as_ref().is_none_or(|c| c == call)
            });
            if !used {
                let text = leaf.call.clone().unwrap_or_else(|| use_.name.name.clone());
                diagnostics.push(
                    Diagnostic::new(
                        Code::UseNotInTree,
                        format!("the tree `{tree_name}` never uses `{text}`"),
                        leaf.span.clone(),
                        "no such use in the tree",
                    )
                    .with_help("a property speaks of the leaf uses of its tree, subtrees included"),
                );
                return None;
            }
            Some(leaf)
        };
        let kind = match &property.kind {
            PropertyKind::Converges => Some(ir::PropertyKind::Converges),
            PropertyKind::Exclusive { uses } => {
                let refs: Vec<Option<LeafRef>> =
                    uses.iter().map(|u| leaf_ref(u, diagnostics)).collect();
                refs.into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(ir::PropertyKind::Exclusive)
            }
            PropertyKind::Requires { leaf, conditions } => {
                let leaf = leaf_ref(leaf, diagnostics);
                let conditions: Vec<Option<(bool, LeafRef)>> = conditions
                    .iter()
                    .map(|literal| {
                        let (decl, args) = condition(scope, &literal.use_, diagnostics)?;
                        let call = Some(call_text(&program.leaf(decl).name.name, &args));
                        Some((
                            literal.negated,
                            LeafRef {
                                decl,
                                call,
                                span: literal.span.clone(),
                            },
                        ))
                    })
                    .collect();
                match (leaf, conditions.into_iter().collect::<Option<Vec<_>>>()) {
                    (Some(leaf), Some(conditions)) => {
                        Some(ir::PropertyKind::Requires { leaf, conditions })
                    }
                    _ => None,
                }
            }
        };
        if let Some(kind) = kind {
            let text = property_text(program, &kind);
            properties.push(ir::Property {
                kind,
                text,
                span: property.span.clone(),
            });
        }
    }
    if properties
        .iter()
        .any(|p| p.kind == ir::PropertyKind::Converges)
        && program
            .leaves
            .iter()
            .flat_map(|l| &l.decls)
            .all(|d| d.ensures.is_empty())
    {
        let at = def
            .properties
            .iter()
            .find(|p| p.kind == PropertyKind::Converges)
            .map_or(def.span.clone(), |p| p.span.clone());
        diagnostics.push(
            Diagnostic::new(
                Code::NoEffects,
                "`converges` needs actions with effects",
                at,
                "no action declares `ensures`",
            )
            .with_help(
                "declare what each action achieves: `action approach_object ensures object_close`",
            ),
        );
    }
    Some(ir::Assert {
        tree,
        properties,
        span: def.span.clone(),
    })
}

/// A leaf named in a property: every use of it when written without arguments and it
/// has parameters, else the uses with exactly these arguments.
fn leaf(scope: &Scope<'_>, use_: &ast::Use, diagnostics: &mut Vec<Diagnostic>) -> Option<LeafRef> {
    let span = use_.args.as_ref().map_or(use_.name.span.clone(), |args| {
        use_.name.span.start..args.span.end
    });
    if use_.args.is_none()
        && let Some(decl) = scope.leaf_index(&use_.name.name)
    {
        let every = scope
            .leaves
            .is_some_and(|l| !l.decls[decl].params.is_empty());
        let call = (!every).then(|| use_.name.name.clone());
        return Some(LeafRef { decl, call, span });
    }
    match scope.use_(use_, span.clone(), diagnostics)? {
        ir::Node::Leaf { decl, args, .. } => {
            let name = &scope.leaves.expect("a leaf was found").decls[decl]
                .name
                .name;
            Some(LeafRef {
                decl,
                call: Some(call_text(name, &args)),
                span,
            })
        }
        _ => {
            diagnostics.push(
                Diagnostic::new(
                    Code::NotALeaf,
                    format!(
                        "`{}` is a tree, and properties speak of leaves",
                        use_.name.name
                    ),
                    span,
                    "a tree",
                )
                .with_help("name the leaves inside it: they are uses of this tree too"),
            );
            None
        }
    }
}

/// A condition use in a literal: its declaration and arguments.
fn condition(
    scope: &Scope<'_>,
    use_: &ast::Use,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<(usize, Vec<ast::Arg>)> {
    let span = use_.args.as_ref().map_or(use_.name.span.clone(), |args| {
        use_.name.span.start..args.span.end
    });
    match scope.use_(use_, span.clone(), diagnostics)? {
        ir::Node::Leaf { decl, args, .. } => {
            let leaves = scope.leaves.expect("a leaf was found");
            if leaves.decls[decl].kind == LeafKind::Condition {
                return Some((decl, args));
            }
            diagnostics.push(
                Diagnostic::new(
                    Code::NotACondition,
                    format!(
                        "`{}` is an action, and only conditions are true or false",
                        use_.name.name
                    ),
                    span,
                    "an action",
                )
                .with_help("name a condition that the action's success shows"),
            );
            None
        }
        _ => {
            diagnostics.push(
                Diagnostic::new(
                    Code::NotACondition,
                    format!(
                        "`{}` is a tree, and only conditions are true or false",
                        use_.name.name
                    ),
                    span,
                    "a tree",
                )
                .with_help("name a condition of the leaves block"),
            );
            None
        }
    }
}

/// A property in canonical form.
fn property_text(program: &ir::Program, kind: &ir::PropertyKind) -> String {
    let name = |leaf: &LeafRef| {
        leaf.call
            .clone()
            .unwrap_or_else(|| program.leaf(leaf.decl).name.name.clone())
    };
    match kind {
        ir::PropertyKind::Converges => "converges".to_owned(),
        ir::PropertyKind::Exclusive(uses) => {
            let uses: Vec<String> = uses.iter().map(name).collect();
            format!("exclusive {}", uses.join(", "))
        }
        ir::PropertyKind::Requires { leaf, conditions } => {
            let literals: Vec<String> = conditions
                .iter()
                .map(|(negated, c)| format!("{}{}", if *negated { "!" } else { "" }, name(c)))
                .collect();
            format!("{} requires {}", name(leaf), literals.join(", "))
        }
    }
}
