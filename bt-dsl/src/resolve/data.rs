//! Data between nodes (LANGUAGE.md §7): variables, ports and what each argument of a
//! use is bound to.
//!
//! A one-segment lower-case path in an argument is a name of the tree's scope: a
//! variable, a port or a constant parameter. Binding it here, once, means that the code
//! generator, the interpreter and the explorer never look a name up again; they read
//! [`ir::Binding`].

use crate::ast::{self, ArgKind, Mode};
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{self, Binding};
use crate::names;

use super::nodes::Scope;

/// Whether `arg` is written as a name of the tree's scope: a one-segment path that
/// starts in lower case. Rust constants and variants are capitalised, so such a path is
/// never a constant the user meant.
pub fn is_name(arg: &ast::Arg) -> bool {
    arg.kind == ArgKind::Path
        && !arg.text.contains("::")
        && arg.text.starts_with(|c: char| c.is_lowercase() || c == '_')
}

/// The variables of `def`, each checked: its name, its type, its value. `params` are
/// the tree's parameters, which share the variables' scope.
pub fn vars(
    def: &ast::TreeDef,
    params: &[(ast::Ident, ast::TypeText)],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<ir::Var> {
    let mut out: Vec<ir::Var> = Vec::new();
    let root = def.body.first().map(|node| node.span.start);
    for var in &def.vars {
        let name = &var.name;
        super::check_not_keyword(name, "a variable", diagnostics);
        let earlier = out
            .iter()
            .map(|v| &v.name)
            .chain(params.iter().map(|(p, _)| p))
            .find(|other| other.name == name.name);
        if let Some(other) = earlier {
            diagnostics.push(
                Diagnostic::new(
                    Code::DuplicateVariable,
                    format!(
                        "`{}` is declared twice in the tree `{}`",
                        name.name, def.name.name
                    ),
                    name.span.clone(),
                    "declared again here",
                )
                .with_label(other.span.clone(), "first declared here")
                .with_help("variables and parameters of a tree share one scope: rename one"),
            );
            continue;
        }
        if root.is_some_and(|root| root < var.span.start) {
            diagnostics.push(
                Diagnostic::new(
                    Code::VariableAfterRoot,
                    format!(
                        "the variable `{}` is declared after the root node",
                        name.name
                    ),
                    var.span.clone(),
                    "after the root node",
                )
                .with_help("write the `var` declarations at the start of the tree's body"),
            );
        }
        if let Err(error) = syn::parse_str::<syn::Type>(&var.ty.text) {
            diagnostics.push(
                Diagnostic::new(
                    Code::InvalidType,
                    format!("`{}` is not a Rust type", var.ty.text),
                    var.ty.span.clone(),
                    error.to_string(),
                )
                .with_help(
                    "a variable's type is a Rust type in scope where the trees are generated",
                ),
            );
        }
        if let Some(value) = &var.value {
            let names_one = is_name(value)
                && (out.iter().any(|v| v.name.name == value.text)
                    || params.iter().any(|(p, _)| p.name == value.text));
            let constant_param = params.iter().position(|(p, _)| p.name == value.text);
            let is_constant_param = constant_param.is_some_and(|i| def.params[i].mode.is_none());
            if names_one && !is_constant_param {
                diagnostics.push(
                    Diagnostic::new(
                        Code::VariableValue,
                        format!("the value of `{}` must be a constant", name.name),
                        value.span.clone(),
                        "a variable or port",
                    )
                    .with_help(
                        "a variable starts as a literal or a path (`0`, `Pose::ORIGIN`); to copy a value, write a leaf that does",
                    ),
                );
            } else if let Some(diagnostic) = super::args::check_literal(value) {
                diagnostics.push(diagnostic);
            } else if let Some(mut diagnostic) =
                super::args::check(value, name, &var.ty, &def.name.name)
            {
                diagnostic.message = format!(
                    "`{}` does not fit the variable `{}: {}`",
                    value.text, name.name, var.ty.text
                );
                diagnostics.push(diagnostic);
            }
        }
        out.push(ir::Var {
            name: name.clone(),
            ty: var.ty.clone(),
            value: var.value.clone(),
            span: var.span.clone(),
        });
    }
    out
}

/// The modes of `params`, by index.
pub fn modes(params: &[ast::Param]) -> Vec<Option<Mode>> {
    params
        .iter()
        .map(|param| param.mode.as_ref().map(|m| m.mode))
        .collect()
}

/// Reports every mode written where no parameter is: before a variable's type, a
/// state's type or an argument. The mode belongs to the declaration of the parameter.
pub fn misplaced_modes(file: &ast::File, diagnostics: &mut Vec<Diagnostic>) {
    let report = |spec: &ast::ModeSpec, what: &str, help: &str| {
        Diagnostic::new(
            Code::MisplacedMode,
            format!(
                "`{}` is written on parameters, not on {what}",
                spec.mode.keyword()
            ),
            spec.span.clone(),
            "not a parameter",
        )
        .with_help(help.to_owned())
    };
    for item in &file.items {
        match item {
            ast::Item::Leaves(block) => {
                for decl in &block.decls {
                    if let Some(spec) = &decl.state_mode {
                        diagnostics.push(report(
                            spec,
                            "a state",
                            "a state belongs to the use and is always readable and writable: remove the mode",
                        ));
                    }
                }
            }
            ast::Item::Tree(tree) => {
                for var in &tree.vars {
                    if let Some(spec) = &var.mode {
                        diagnostics.push(report(
                            spec,
                            "a variable",
                            "a variable is read and written by the uses it is passed to: remove the mode, and give it to the parameters of the leaves",
                        ));
                    }
                }
                let mut nodes: Vec<&ast::Node> = tree.body.iter().collect();
                while let Some(node) = nodes.pop() {
                    let args = match &node.kind {
                        ast::NodeKind::Control(control) => {
                            nodes.extend(&control.children);
                            control.args.as_ref()
                        }
                        ast::NodeKind::Decorator(decorator) => {
                            nodes.extend(decorator.child.as_deref());
                            decorator.args.as_ref()
                        }
                        ast::NodeKind::Use(use_) => use_.args.as_ref(),
                    };
                    for (_, spec) in args.iter().flat_map(|args| &args.modes) {
                        diagnostics.push(report(
                            spec,
                            "arguments",
                            "the declaration says how a parameter passes data (`path: out Path`); pass the variable alone",
                        ));
                    }
                }
            }
            ast::Item::Assert(_) | ast::Item::Import(_) => {}
        }
    }
}

/// What a use binds: for each argument, the binding and the mode of its parameter.
pub struct Params<'p> {
    /// The leaf or tree used.
    pub owner: &'p str,
    /// Its parameters.
    pub params: &'p [(ast::Ident, ast::TypeText)],
    /// Their modes.
    pub modes: &'p [Option<Mode>],
}

impl Scope<'_> {
    /// What each of `args` is bound to, checked against the modes of the parameters:
    /// an `out` or `inout` argument must be a variable or a port that may be written, a
    /// parameter without a mode takes a constant, a name must be one of the scope, and
    /// one use may not pass one variable twice when it writes through either. Empty
    /// when every argument is a constant (the common case); `None` after an error.
    pub fn bind(
        &self,
        args: &[ast::Arg],
        params: &Params<'_>,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<Vec<Binding>> {
        let mode = |i: usize| params.modes.get(i).copied().flatten();
        let mut binds = Vec::with_capacity(args.len());
        let mut ok = true;
        for (i, arg) in args.iter().enumerate() {
            let binding = self.binding_of(arg);
            let (name, ty) = &params.params[i];
            match (mode(i), binding) {
                (Some(m), Some(Binding::Const)) if m.writes() => {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::OutArgument,
                            format!(
                                "`{}` of `{}` is `{}`: it needs a variable, not a constant",
                                name.name,
                                params.owner,
                                m.keyword()
                            ),
                            arg.span.clone(),
                            "a constant cannot be written",
                        )
                        .with_help(format!(
                            "declare a variable at the start of the tree (`var {}: {}`) and pass it",
                            name.name, ty.text
                        )),
                    );
                    ok = false;
                }
                (Some(m), Some(Binding::Port(p))) if m.writes() && !self.port_writes(p) => {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::OutArgument,
                            format!(
                                "`{}` of `{}` is `{}`, and the port `{}` is only read",
                                name.name,
                                params.owner,
                                m.keyword(),
                                arg.text
                            ),
                            arg.span.clone(),
                            "a read-only port",
                        )
                        .with_label(self.params[p].0.span.clone(), "declared `in` here")
                        .with_help(format!(
                            "declare the port `{}: inout {}` (or `out`) to let this use write it",
                            arg.text, self.params[p].1.text
                        )),
                    );
                    ok = false;
                }
                (None, Some(Binding::Var(_) | Binding::Port(_))) => {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::VariableAsConstant,
                            format!(
                                "`{}` of `{}` takes a constant, and `{}` is a variable",
                                name.name, params.owner, arg.text
                            ),
                            arg.span.clone(),
                            "a variable",
                        )
                        .with_help(format!(
                            "declare the parameter with a mode to pass data through it: `{}: in {}`",
                            name.name, ty.text
                        )),
                    );
                    ok = false;
                }
                (m, None) if m.is_some() || self.has_names() => {
                    diagnostics.push(self.unknown_variable(arg, m.is_some()));
                    ok = false;
                }
                _ => {}
            }
            binds.push(binding.unwrap_or(Binding::Const));
        }
        // Two bindings of one variable in one call are two borrows of one field: fine
        // when both read, a conflict as soon as one writes.
        for (i, a) in binds.iter().enumerate() {
            if *a == Binding::Const {
                continue;
            }
            if let Some(j) = (0..i).find(|&j| binds[j] == *a) {
                let writes = |k: usize| mode(k).is_some_and(Mode::writes);
                if writes(i) || writes(j) {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::AliasedBinding,
                            format!(
                                "`{}` is passed twice to `{}`, which writes it",
                                args[i].text, params.owner
                            ),
                            args[i].span.clone(),
                            "passed again here",
                        )
                        .with_label(args[j].span.clone(), "first passed here")
                        .with_help(
                            "a use that writes a variable must have it alone: pass a second variable, or a copy",
                        ),
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        Some(if binds.iter().all(|b| *b == Binding::Const) {
            Vec::new()
        } else {
            binds
        })
    }

    /// What `arg` names: a variable, a port, a constant (a literal, a path, or a
    /// constant parameter, written in place by lowering); `None` for a name of the
    /// scope's form that the scope does not have.
    fn binding_of(&self, arg: &ast::Arg) -> Option<Binding> {
        if !is_name(arg) {
            return Some(Binding::Const);
        }
        if let Some(v) = self.vars.iter().position(|v| v.name.name == arg.text) {
            return Some(Binding::Var(v));
        }
        match self.params.iter().position(|(p, _)| p.name == arg.text) {
            Some(p) if self.modes.get(p).copied().flatten().is_some() => Some(Binding::Port(p)),
            Some(_) => Some(Binding::Const),
            None => None,
        }
    }

    fn port_writes(&self, port: usize) -> bool {
        self.modes
            .get(port)
            .copied()
            .flatten()
            .is_some_and(Mode::writes)
    }

    /// Whether the tree has names an argument can mean: parameters or variables.
    pub fn has_names(&self) -> bool {
        !self.params.is_empty() || !self.vars.is_empty()
    }

    fn unknown_variable(&self, arg: &ast::Arg, port: bool) -> Diagnostic {
        let names = || {
            self.vars
                .iter()
                .map(|v| v.name.name.as_str())
                .chain(self.params.iter().map(|(p, _)| p.name.as_str()))
        };
        // A constant parameter's misspelling keeps its code of §5.
        let (code, message) = if port || !self.vars.is_empty() {
            (
                Code::UnknownVariable,
                format!("this tree has no variable or port `{}`", arg.text),
            )
        } else {
            (
                Code::UnknownParam,
                format!("this tree has no parameter `{}`", arg.text),
            )
        };
        let label = match code {
            Code::UnknownParam => "not a parameter",
            _ => "not declared",
        };
        let diagnostic = Diagnostic::new(code, message, arg.span.clone(), label);
        let list = || {
            names()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match names::did_you_mean(&arg.text, names()) {
            Some(close) => diagnostic.with_help(format!("did you mean `{close}`?")),
            None if code == Code::UnknownParam => {
                diagnostic.with_help(format!("the parameters are {}", list()))
            }
            None if names().next().is_some() => diagnostic.with_help(format!(
                "the names of this tree are {}; declare a variable with `var {}: Type`",
                list(),
                arg.text
            )),
            None => diagnostic.with_help(format!(
                "declare it at the start of the tree: `var {}: Type`",
                arg.text
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::ast::Mode;
    use crate::ir::{Binding, Node};

    const NAV: &str = "leaves Nav {
            action compute_path(goal: in Pose, path: out Path)
            action follow_path(path: in Path, speed: f32)
            action pick_target(target: out Pose)
        }
        tree GoTo(goal: in Pose) {
            var path: Path
            sequence { compute_path(goal, path) follow_path(path, 0.5) }
        }
        pub tree Fetch {
            var target: Pose
            sequence { pick_target(target) GoTo(target) GoTo(Pose::ORIGIN) }
        }";

    fn uses(node: &Node) -> Vec<&Node> {
        let mut out = vec![];
        let mut pending = vec![node];
        while let Some(node) = pending.pop() {
            if matches!(node, Node::Leaf { .. } | Node::Subtree { .. }) {
                out.push(node);
            }
            pending.extend(node.children().iter().rev());
        }
        out
    }

    #[test]
    fn each_argument_is_bound_to_a_variable_a_port_or_a_constant() {
        let compilation = crate::compile(NAV);
        assert!(!compilation.has_errors(), "{:?}", compilation.diagnostics);
        let program = compilation.program.expect("compiles");
        let go_to = program.tree("GoTo").expect("GoTo");
        assert!(!go_to.is_template(), "a tree with ports only has a struct");
        assert_eq!(go_to.modes, vec![Some(Mode::In)]);
        assert_eq!(go_to.vars.len(), 1);
        let binds: Vec<Vec<Binding>> = uses(&go_to.root)
            .iter()
            .map(|u| (0..2).map(|i| u.binding(i)).collect())
            .collect();
        assert_eq!(
            binds,
            vec![
                vec![Binding::Port(0), Binding::Var(0)],
                vec![Binding::Var(0), Binding::Const],
            ]
        );
        let fetch = program.tree("Fetch").expect("Fetch");
        let binds: Vec<Binding> = uses(&fetch.root).iter().map(|u| u.binding(0)).collect();
        assert_eq!(
            binds,
            vec![Binding::Var(0), Binding::Var(0), Binding::Const]
        );
        let decl = program.leaf(0);
        assert_eq!(decl.modes, vec![Some(Mode::In), Some(Mode::Out)]);
    }

    #[test]
    fn constant_parameters_still_make_instances_and_ports_stay_ports() {
        let source = "leaves L { action go(place: Place, at: out Pose) }
            tree GoTo(place: Place, at: out Pose) { go(place, at) }
            pub tree Main { var a: Pose sequence { GoTo(Place::A, a) GoTo(Place::B, a) GoTo(Place::A, a) } }";
        let compilation = crate::compile(source);
        assert!(!compilation.has_errors(), "{:?}", compilation.diagnostics);
        let program = compilation.program.expect("compiles");
        let instances: Vec<_> = program
            .trees
            .iter()
            .filter(|t| t.instance_of.is_some())
            .collect();
        assert_eq!(instances.len(), 2, "one instance per list of constants");
        for instance in instances {
            let [leaf] = uses(&instance.root)[..] else {
                panic!("one use")
            };
            assert_eq!(leaf.binding(1), Binding::Port(1));
            let Node::Leaf { args, .. } = leaf else {
                panic!("a leaf")
            };
            assert!(args[0].text.starts_with("Place::"), "{}", args[0].text);
            assert_eq!(args[1].text, "at");
        }
    }
}
