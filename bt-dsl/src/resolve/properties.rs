//! Resolving `assert` items and `ensures` effects (LANGUAGE.md §6): the names they use
//! are the leaves of the leaves block, with the arguments of a leaf use.

use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

use super::nodes::Scope;
use crate::ast::{self, ArgKind, AssertDef, Item, LeafKind, PropertyKind};
use crate::diagnostic::{Code, Diagnostic};
use crate::interpret::{call_text, canonical};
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

/// The `assert` items of `file`. `broken[t]` says that tree `t` lost a node to an error,
/// so that the uses its asserts name may be in the part left out.
pub fn asserts(
    file: &ast::File,
    scope: &Scope<'_>,
    program: &ir::Program,
    broken: &[bool],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<ir::Assert> {
    file.items
        .iter()
        .filter_map(|item| match item {
            Item::Assert(def) => assert(def, scope, program, broken, diagnostics),
            _ => None,
        })
        .collect()
}

/// One leaf use of an asserted tree, in one instance: the tree it is written in, its
/// arguments as written there and as they run (the instance's arguments in place of
/// the parameters).
struct TreeUse {
    decl: usize,
    tree: usize,
    written: Vec<String>,
    actual: Vec<String>,
}

/// Every leaf use of tree `tree`, through its subtree uses, once per instance (a tree
/// used with two argument lists has its uses twice, with the arguments of each), and
/// the trees walked.
fn tree_uses(program: &ir::Program, tree: usize) -> (Vec<TreeUse>, HashSet<usize>) {
    struct Walk<'p> {
        program: &'p ir::Program,
        // (tree, arguments): each instance is walked once, however often it is used.
        seen: HashSet<(usize, Vec<String>)>,
        // The trees being walked: a cycle (reported by the checks) is not followed.
        stack: Vec<usize>,
        uses: Vec<TreeUse>,
    }
    impl Walk<'_> {
        fn tree(&mut self, tree: usize, env: Vec<String>) {
            if self.stack.contains(&tree) || !self.seen.insert((tree, env.clone())) {
                return;
            }
            self.stack.push(tree);
            let def = &self.program.trees[tree];
            self.node(tree, &def.root, &env);
            self.stack.pop();
        }

        fn node(&mut self, tree: usize, node: &ir::Node, env: &[String]) {
            let def = &self.program.trees[tree];
            let actual = |args: &[ast::Arg]| -> Vec<String> {
                args.iter()
                    .map(|arg| match def.param(arg) {
                        Some(i) => env.get(i).cloned().unwrap_or_else(|| arg.text.clone()),
                        None => arg.text.clone(),
                    })
                    .collect()
            };
            match node {
                ir::Node::Leaf { decl, args, .. } => self.uses.push(TreeUse {
                    decl: *decl,
                    tree,
                    written: args.iter().map(|a| a.text.clone()).collect(),
                    actual: actual(args),
                }),
                ir::Node::Subtree {
                    tree: used, args, ..
                } => {
                    let env = actual(args);
                    self.tree(*used, env);
                }
                _ => {
                    for child in node.children() {
                        self.node(tree, child, env);
                    }
                }
            }
        }
    }
    let mut walk = Walk {
        program,
        seen: HashSet::new(),
        stack: Vec::new(),
        uses: Vec::new(),
    };
    // An asserted tree with parameters is explored as written: each parameter is itself.
    let own = program.trees[tree]
        .params
        .iter()
        .map(|(name, _)| name.name.clone())
        .collect();
    walk.tree(tree, own);
    let trees = walk.seen.iter().map(|(tree, _)| *tree).collect();
    (walk.uses, trees)
}

/// The values of a property's parameter names for one use: (name, value), sorted.
type Binding = Vec<(String, String)>;

/// A leaf named in a property, with the arguments it was written with; `args` is `None`
/// for every use of a leaf with parameters written without arguments.
struct Named {
    leaf: LeafRef,
    args: Option<Vec<ast::Arg>>,
}

/// The uses of an asserted tree and the parameter names of the trees it uses, against
/// which a property's names are matched.
struct Uses<'p> {
    program: &'p ir::Program,
    uses: Vec<TreeUse>,
    /// The parameter names of every tree walked.
    params: HashSet<String>,
}

/// What a property's argument is: a tree parameter's name, which each instance binds
/// to its argument, or a value.
fn is_param(uses: &Uses<'_>, arg: &ast::Arg) -> bool {
    arg.kind == ArgKind::Path && uses.params.contains(&arg.text)
}

impl Uses<'_> {
    /// The bindings of the parameter names in `named` for each use it names, in the
    /// order of the uses: a parameter name matches an argument written as that parameter
    /// (binding it to the instance's argument) or an argument that is that name; any
    /// other argument matches the argument as it runs.
    fn bindings(&self, named: &Named) -> Vec<Vec<(String, String)>> {
        let mut out = Vec::new();
        for use_ in self.uses.iter().filter(|u| u.decl == named.leaf.decl) {
            let Some(args) = &named.args else {
                out.push(Vec::new());
                continue;
            };
            if args.len() != use_.actual.len() {
                continue;
            }
            let mut binding: Vec<(String, String)> = Vec::new();
            let matched = args.iter().enumerate().all(|(p, arg)| {
                let actual = canonical(&use_.actual[p]);
                if is_param(self, arg) {
                    let written_as_param = use_.written[p] == arg.text
                        && self.program.trees[use_.tree]
                            .params
                            .iter()
                            .any(|(name, _)| name.name == arg.text);
                    if !written_as_param && actual != arg.text {
                        return false;
                    }
                    match binding.iter().find(|(name, _)| *name == arg.text) {
                        Some((_, value)) => *value == actual,
                        None => {
                            binding.push((arg.text.clone(), actual));
                            true
                        }
                    }
                } else {
                    actual == canonical(&arg.text)
                }
            });
            if matched {
                binding.sort();
                out.push(binding);
            }
        }
        out
    }
}

/// The parameter names among `named`'s arguments, in order, each once.
fn param_names(uses: &Uses<'_>, named: &Named) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for arg in named.args.iter().flatten() {
        if is_param(uses, arg) && !out.contains(&arg.text) {
            out.push(arg.text.clone());
        }
    }
    out
}

/// `named` with `binding`'s values in place of its parameter names.
fn bound(program: &ir::Program, named: &Named, binding: &[(String, String)]) -> LeafRef {
    let Some(args) = &named.args else {
        return named.leaf.clone();
    };
    let args: Vec<ast::Arg> = args
        .iter()
        .map(|arg| {
            let mut arg = arg.clone();
            if arg.kind == ArgKind::Path
                && let Some((_, value)) = binding.iter().find(|(name, _)| *name == arg.text)
            {
                arg.text = value.clone();
            }
            arg
        })
        .collect();
    LeafRef {
        decl: named.leaf.decl,
        call: Some(call_text(&program.leaf(named.leaf.decl).name.name, &args)),
        span: named.leaf.span.clone(),
    }
}

/// Every combination of the values the parameter names take, each name with the values
/// of the bindings that have it: `[[]]` when there are none.
fn combinations(bindings: &[Vec<(String, String)>]) -> Vec<Vec<(String, String)>> {
    let mut values: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (name, value) in bindings.iter().flatten() {
        values.entry(name).or_default().insert(value);
    }
    let mut out: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for (name, values) in values {
        out = out
            .iter()
            .flat_map(|binding| {
                values.iter().map(move |value| {
                    let mut binding = binding.clone();
                    binding.push((name.to_owned(), (*value).to_owned()));
                    binding
                })
            })
            .collect();
    }
    out
}

fn assert(
    def: &AssertDef,
    scope: &Scope<'_>,
    program: &ir::Program,
    broken: &[bool],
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
    let (uses, trees) = tree_uses(program, tree);
    // A use left out with a node that had an error is not missing: the error says what
    // to fix, and the property is checked again once it is fixed.
    let complete = !trees
        .iter()
        .any(|&t| broken.get(t).copied().unwrap_or(false));
    let uses = Uses {
        program,
        params: trees
            .iter()
            .flat_map(|&t| &program.trees[t].params)
            .map(|(name, _)| name.name.clone())
            .collect(),
        uses,
    };
    let tree_name = &def.tree.name;
    let mut properties = Vec::new();
    for property in &def.properties {
        // The bindings of the uses `named` names; an error when it names none.
        let named_uses = |named: &Named, diagnostics: &mut Vec<Diagnostic>| {
            let bindings = uses.bindings(named);
            if bindings.is_empty() && complete {
                let text = named
                    .leaf
                    .call
                    .clone()
                    .unwrap_or_else(|| program.leaf(named.leaf.decl).name.name.clone());
                diagnostics.push(
                    Diagnostic::new(
                        Code::UseNotInTree,
                        format!("the tree `{tree_name}` never uses `{text}`"),
                        named.leaf.span.clone(),
                        "no such use in the tree",
                    )
                    .with_help(
                        "a property names the uses of its tree, subtrees included, as their \
                         tree writes them (`place(item)`) or as they run (`place(1)`)",
                    ),
                );
                return None;
            }
            Some(bindings)
        };
        let (kind, instances) = match &property.kind {
            PropertyKind::Converges => (
                Some(ir::PropertyKind::Converges),
                vec![ir::PropertyKind::Converges],
            ),
            PropertyKind::Exclusive { uses: written } => {
                let named: Vec<Option<Named>> = written
                    .iter()
                    .map(|u| leaf(scope, u, diagnostics))
                    .collect();
                let found: Vec<Option<Vec<Binding>>> = named
                    .iter()
                    .map(|n| n.as_ref().and_then(|n| named_uses(n, diagnostics)))
                    .collect();
                match named.into_iter().collect::<Option<Vec<Named>>>() {
                    Some(named) if found.iter().all(Option::is_some) => {
                        let bindings: Vec<Vec<(String, String)>> =
                            found.into_iter().flatten().flatten().collect();
                        let instances = combinations(&bindings)
                            .iter()
                            .map(|binding| {
                                ir::PropertyKind::Exclusive(
                                    named.iter().map(|n| bound(program, n, binding)).collect(),
                                )
                            })
                            .collect();
                        (
                            Some(ir::PropertyKind::Exclusive(
                                named.into_iter().map(|n| n.leaf).collect(),
                            )),
                            instances,
                        )
                    }
                    _ => (None, Vec::new()),
                }
            }
            PropertyKind::Requires {
                leaf: written,
                conditions,
            } => {
                let named = leaf(scope, written, diagnostics);
                let bindings = named.as_ref().and_then(|n| named_uses(n, diagnostics));
                let bound_names = named
                    .as_ref()
                    .map(|n| param_names(&uses, n))
                    .unwrap_or_default();
                let literals: Vec<Option<(bool, Named)>> = conditions
                    .iter()
                    .map(|literal| {
                        let (decl, args) = condition(scope, &literal.use_, diagnostics)?;
                        let condition = Named {
                            leaf: LeafRef {
                                decl,
                                call: Some(call_text(&program.leaf(decl).name.name, &args)),
                                span: literal.span.clone(),
                            },
                            args: Some(args),
                        };
                        let unbound: Vec<String> = param_names(&uses, &condition)
                            .into_iter()
                            .filter(|name| !bound_names.contains(name))
                            .collect();
                        if let Some(name) = unbound.first() {
                            let leaf_text = named.as_ref().map_or_else(
                                || written.name.name.clone(),
                                |n| property_use_text(program, &n.leaf),
                            );
                            diagnostics.push(
                                Diagnostic::new(
                                    Code::UnboundParam,
                                    format!(
                                        "`{name}` is a tree parameter, and `{leaf_text}` does not \
                                         say which instance's"
                                    ),
                                    condition
                                        .args
                                        .iter()
                                        .flatten()
                                        .find(|arg| arg.text == *name)
                                        .map_or(literal.span.clone(), |arg| arg.span.clone()),
                                    "the leaf does not bind it",
                                )
                                .with_help(format!(
                                    "name it in the leaf too (in `place({name}) requires \
                                     holding({name})` each instance's `place` requires that \
                                     instance's `holding`), or write the value"
                                )),
                            );
                            return None;
                        }
                        named_uses(&condition, diagnostics)?;
                        Some((literal.negated, condition))
                    })
                    .collect();
                match (
                    named,
                    bindings,
                    literals.into_iter().collect::<Option<Vec<_>>>(),
                ) {
                    (Some(named), Some(bindings), Some(literals)) => {
                        let mut distinct = bindings;
                        distinct.sort();
                        distinct.dedup();
                        if distinct.is_empty() {
                            // An incomplete tree: nothing is decided, so one instance will do.
                            distinct.push(Vec::new());
                        }
                        let instances = distinct
                            .iter()
                            .map(|binding| ir::PropertyKind::Requires {
                                leaf: bound(program, &named, binding),
                                conditions: literals
                                    .iter()
                                    .map(|(negated, c)| (*negated, bound(program, c, binding)))
                                    .collect(),
                            })
                            .collect();
                        let kind = ir::PropertyKind::Requires {
                            leaf: named.leaf,
                            conditions: literals
                                .into_iter()
                                .map(|(negated, c)| (negated, c.leaf))
                                .collect(),
                        };
                        (Some(kind), instances)
                    }
                    _ => (None, Vec::new()),
                }
            }
        };
        if let Some(kind) = kind {
            let text = property_text(program, &kind);
            properties.push(ir::Property {
                kind,
                text,
                span: property.span.clone(),
                instances,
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
fn leaf(scope: &Scope<'_>, use_: &ast::Use, diagnostics: &mut Vec<Diagnostic>) -> Option<Named> {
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
        return Some(Named {
            leaf: LeafRef { decl, call, span },
            args: (!every).then(Vec::new),
        });
    }
    match scope.use_(use_, span.clone(), diagnostics)? {
        ir::Node::Leaf { decl, args, .. } => {
            let name = &scope.leaves.expect("a leaf was found").decls[decl]
                .name
                .name;
            Some(Named {
                leaf: LeafRef {
                    decl,
                    call: Some(call_text(name, &args)),
                    span,
                },
                args: Some(args),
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

/// A leaf named in a property as the property writes it: its call, or its bare name.
fn property_use_text(program: &ir::Program, leaf: &LeafRef) -> String {
    leaf.call
        .clone()
        .unwrap_or_else(|| program.leaf(leaf.decl).name.name.clone())
}

/// A property in canonical form.
fn property_text(program: &ir::Program, kind: &ir::PropertyKind) -> String {
    let name = |leaf: &LeafRef| property_use_text(program, leaf);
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
