//! Resolving nodes: keywords, counts, leaf and subtree uses.

use std::collections::HashMap;

use crate::ast::{self, ArgKind, LeafKind, NodeKind};
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::{self, Decorator};
use crate::names;

/// What names mean inside trees.
pub struct Scope<'a> {
    /// The declared leaves.
    pub leaves: Option<&'a ir::Leaves>,
    /// Each leaf name's first declaration in `leaves`, built once: a search of the
    /// declarations per lookup made 20,000 declarations quadratic.
    pub leaf_names: &'a HashMap<String, usize>,
    /// Tree names and their index in the program.
    pub trees: &'a HashMap<&'a str, usize>,
    /// Names declared by items that failed to parse.
    pub unparsed: &'a [String],
    /// Each tree's name and parameters, by its index in the program.
    pub tree_params: &'a [(ast::Ident, Vec<(ast::Ident, ast::TypeText)>)],
    /// The parameters of the tree being resolved.
    pub params: &'a [(ast::Ident, ast::TypeText)],
    /// Each tree's parameter modes, by its index in the program.
    pub tree_modes: &'a [Vec<Option<ast::Mode>>],
    /// The modes of the parameters of the tree being resolved.
    pub modes: &'a [Option<ast::Mode>],
    /// The variables of the tree being resolved.
    pub vars: &'a [ir::Var],
}

impl Scope<'_> {
    fn leaf(&self, name: &str) -> Option<(usize, &ir::LeafDecl)> {
        let index = *self.leaf_names.get(name)?;
        Some((index, &self.leaves?.decls[index]))
    }

    /// The index of the leaf called `name`.
    pub fn leaf_index(&self, name: &str) -> Option<usize> {
        self.leaf(name).map(|(index, _)| index)
    }

    /// Resolves `node`; `None` when it cannot be (already reported).
    pub fn node(&self, node: &ast::Node, diagnostics: &mut Vec<Diagnostic>) -> Option<ir::Node> {
        let span = node.span.clone();
        match &node.kind {
            NodeKind::Control(control) => self.control(control, span, diagnostics),
            NodeKind::Decorator(decorator) => self.decorator(decorator, span, diagnostics),
            NodeKind::Use(use_) => self.use_(use_, span, diagnostics),
        }
    }

    fn children(&self, control: &ast::Control, diagnostics: &mut Vec<Diagnostic>) -> Vec<ir::Node> {
        if control.children.is_empty() {
            let word = control.keyword.name.as_str();
            diagnostics.push(
                Diagnostic::new(
                    Code::EmptyControl,
                    format!("`{word}` has no children"),
                    control.body.clone(),
                    "nothing here",
                )
                .with_help(format!("a `{word}` holds one or more nodes")),
            );
        }
        control
            .children
            .iter()
            .filter_map(|child| self.node(child, diagnostics))
            .collect()
    }

    fn control(
        &self,
        control: &ast::Control,
        span: ast::Span,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<ir::Node> {
        let word = control.keyword.name.as_str();
        let memory = control.star.is_some();
        match word {
            "sequence" | "fallback" => {
                if let Some(args) = &control.args {
                    diagnostics.push(unexpected_arguments(
                        args,
                        &format!("`{word}` takes no arguments"),
                    ));
                }
                let children = self.children(control, diagnostics);
                Some(if word == "sequence" {
                    ir::Node::Sequence {
                        memory,
                        children,
                        span,
                    }
                } else {
                    ir::Node::Fallback {
                        memory,
                        children,
                        span,
                    }
                })
            }
            "parallel" => {
                let children = self.children(control, diagnostics);
                let threshold = self.threshold(control, control.children.len(), diagnostics)?;
                (!children.is_empty()).then_some(ir::Node::Parallel {
                    memory,
                    threshold,
                    children,
                    span,
                })
            }
            _ => {
                diagnostics.push(self.unknown_control(control));
                // Check the children anyway: their errors are independent of this one.
                let _ = self.children(control, diagnostics);
                None
            }
        }
    }

    fn unknown_control(&self, control: &ast::Control) -> Diagnostic {
        let word = control.keyword.name.as_str();
        let span = control.keyword.span.clone();
        if self.leaf(word).is_some() || self.trees.contains_key(word) {
            let what = if self.leaf(word).is_some() {
                "a leaf"
            } else {
                "a tree"
            };
            return Diagnostic::new(
                Code::UnknownKeyword,
                format!("`{word}` is {what} and cannot have children"),
                span,
                "followed by `{ .. }`",
            )
            .with_help("only `sequence`, `fallback` and `parallel(M)` take children in braces");
        }
        let diagnostic = Diagnostic::new(
            Code::UnknownKeyword,
            format!("`{word}` is not a control node"),
            span,
            "unknown keyword",
        );
        let ours = names::foreign_keyword(word).or_else(|| {
            names::did_you_mean(
                word,
                ["sequence", "fallback", "parallel"]
                    .into_iter()
                    .chain(names::DECORATOR_KEYWORDS.iter().copied()),
            )
        });
        match ours {
            Some(ours) => diagnostic.with_help(format!("did you mean `{ours}`?")),
            None => diagnostic.with_help("the control nodes are `sequence`, `fallback`, `sequence*`, `fallback*`, `parallel(M)` and `parallel*(M)`"),
        }
    }

    fn threshold(
        &self,
        control: &ast::Control,
        count: usize,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<usize> {
        let help = format!(
            "with {count} children, M is between 1 and {count}: `parallel({count})` needs all to succeed"
        );
        let Some(args) = &control.args else {
            diagnostics.push(
                Diagnostic::new(
                    Code::ParallelThreshold,
                    "`parallel` needs a success threshold",
                    control.keyword.span.clone(),
                    "write `parallel(M)`",
                )
                .with_help(help),
            );
            return None;
        };
        let value = match args.items.as_slice() {
            [arg] => match arg.kind {
                ArgKind::Int {
                    negative: false,
                    value: Some(value),
                    suffix: None,
                } => Some((value, arg)),
                _ => None,
            },
            _ => None,
        };
        match value {
            Some((m, _)) if m >= 1 && m <= count as u128 => Some(m as usize),
            Some((m, arg)) => {
                if count > 0 {
                    diagnostics.push(
                        Diagnostic::new(
                            Code::ParallelThreshold,
                            format!(
                                "`parallel({m})` with {count} children can never succeed as written"
                            ),
                            arg.span.clone(),
                            format!("must be between 1 and {count}"),
                        )
                        .with_help(help),
                    );
                }
                None
            }
            None => {
                diagnostics.push(
                    Diagnostic::new(
                        Code::ParallelThreshold,
                        "the threshold of `parallel` is one whole number",
                        args.span.clone(),
                        "expected a number such as `(2)`",
                    )
                    .with_help(help),
                );
                None
            }
        }
    }

    fn decorator(
        &self,
        decorator: &ast::Decorator,
        span: ast::Span,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<ir::Node> {
        let word = decorator.kind.keyword();
        let kind = match decorator.kind {
            ast::DecoratorKind::Timeout | ast::DecoratorKind::Delay => {
                let duration = self.duration(decorator, diagnostics);
                match decorator.kind {
                    ast::DecoratorKind::Timeout => duration.map(Decorator::Timeout),
                    _ => duration.map(Decorator::Delay),
                }
            }
            ast::DecoratorKind::Retry | ast::DecoratorKind::Repeat => {
                let count = count(decorator, diagnostics);
                match decorator.kind {
                    ast::DecoratorKind::Retry => count.map(Decorator::Retry),
                    _ => count.map(Decorator::Repeat),
                }
            }
            other => {
                if let Some(args) = &decorator.args {
                    diagnostics.push(unexpected_arguments(
                        args,
                        &format!("`{word}` takes no arguments"),
                    ));
                }
                Some(match other {
                    ast::DecoratorKind::Invert => Decorator::Invert,
                    ast::DecoratorKind::ForceSuccess => Decorator::ForceSuccess,
                    _ => Decorator::ForceFailure,
                })
            }
        };
        let Some(child) = &decorator.child else {
            diagnostics.push(
                Diagnostic::new(
                    Code::MissingChild,
                    format!("`{word}` has nothing to decorate"),
                    decorator.keyword.clone(),
                    "no node after this",
                )
                .with_help(format!(
                    "a decorator applies to the one node after it: `{word}{} object_close`",
                    match decorator.kind {
                        ast::DecoratorKind::Retry | ast::DecoratorKind::Repeat => "(3)",
                        ast::DecoratorKind::Timeout | ast::DecoratorKind::Delay => "(2s)",
                        _ => "",
                    }
                )),
            );
            return None;
        };
        let child = self.node(child, diagnostics)?;
        Some(ir::Node::Decorator {
            kind: kind?,
            child: Box::new(child),
            span,
        })
    }

    /// The duration of a `timeout` or `delay`, which needs the leaves' clock.
    fn duration(
        &self,
        decorator: &ast::Decorator,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<std::time::Duration> {
        let word = decorator.kind.keyword();
        if self.leaves.is_none_or(|leaves| leaves.clock.is_none()) {
            let help = match self.leaves {
                Some(leaves) => format!(
                    "declare the clock in `leaves {}`: `clock now`, a method returning the time as a `Duration`",
                    leaves.name.name
                ),
                None => {
                    "declare a clock in a leaves block: `leaves Robot { clock now }`".to_owned()
                }
            };
            diagnostics.push(
                Diagnostic::new(
                    Code::MissingClock,
                    format!("`{word}` needs a clock, and the leaves declare none"),
                    decorator.keyword.clone(),
                    "reads the clock",
                )
                .with_help(help),
            );
        }
        let help = "a duration is a number and a unit: `250ms`, `2s`, `1.5s`, `100us`, `2min`";
        let Some(args) = &decorator.args else {
            diagnostics.push(
                Diagnostic::new(
                    Code::BadDuration,
                    format!("`{word}` needs a duration"),
                    decorator.keyword.clone(),
                    format!("write `{word}(2s)`"),
                )
                .with_help(help),
            );
            return None;
        };
        let [arg] = args.items.as_slice() else {
            diagnostics.push(
                Diagnostic::new(
                    Code::BadDuration,
                    format!("`{word}` takes one duration"),
                    args.span.clone(),
                    "expected one duration",
                )
                .with_help(help),
            );
            return None;
        };
        use super::duration::DurationError;
        let (message, label) = match super::duration::parse(arg) {
            Ok(duration) => return Some(duration),
            Err(DurationError::NotADuration) => (
                format!("`{}` is not a duration", arg.text),
                "expected a number and a unit",
            ),
            Err(DurationError::Negative) => (
                format!("the duration of `{word}` cannot be negative"),
                "negative",
            ),
            Err(DurationError::TooLarge) => (
                format!("`{}` is too long for a `Duration`", arg.text),
                "at most 18446744073709551615s",
            ),
            Err(DurationError::NotWhole) => (
                format!("`{}` is not a whole number of nanoseconds", arg.text),
                "write the digits out, in a finer unit if needed",
            ),
        };
        diagnostics.push(
            Diagnostic::new(Code::BadDuration, message, arg.span.clone(), label).with_help(help),
        );
        None
    }

    /// Resolves a use: a leaf use with its arguments checked, or a subtree use; `None`
    /// when it cannot be (already reported).
    pub fn use_(
        &self,
        use_: &ast::Use,
        span: ast::Span,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<ir::Node> {
        let name = use_.name.name.as_str();
        if let Some((index, decl)) = self.leaf(name) {
            let args = Signature::leaf(decl).args(use_, diagnostics)?;
            let binds = self.bind(
                &args,
                &super::data::Params {
                    owner: name,
                    params: &decl.params,
                    modes: &decl.modes,
                },
                diagnostics,
            )?;
            return Some(ir::Node::Leaf {
                decl: index,
                args,
                binds,
                span,
            });
        }
        if let Some(&tree) = self.trees.get(name) {
            let (tree_name, params) = &self.tree_params[tree];
            let signature = Signature {
                kind: "tree",
                name: tree_name,
                params,
            };
            let args = signature.args(use_, diagnostics)?;
            let binds = self.bind(
                &args,
                &super::data::Params {
                    owner: name,
                    params,
                    modes: self.tree_modes.get(tree).map_or(&[], Vec::as_slice),
                },
                diagnostics,
            )?;
            return Some(ir::Node::Subtree {
                tree,
                args,
                binds,
                span,
            });
        }
        // A name declared in an item with a syntax error is not unknown, only unchecked.
        if !self.unparsed.iter().any(|unparsed| unparsed == name) {
            diagnostics.push(self.unknown_name(use_));
        }
        None
    }

    fn unknown_name(&self, use_: &ast::Use) -> Diagnostic {
        let name = use_.name.name.as_str();
        let span = use_.name.span.clone();
        if names::CONTROL_KEYWORDS.contains(&name) {
            return Diagnostic::new(
                Code::EmptyControl,
                format!("`{name}` has no children"),
                span,
                "expected `{ .. }` after this",
            )
            .with_help(format!(
                "a `{name}` holds one or more nodes in braces: `{name} {{ a b }}`"
            ));
        }
        let diagnostic = Diagnostic::new(
            Code::UnknownName,
            format!("no leaf or tree is called `{name}`"),
            span,
            "not declared",
        );
        if let Some(ours) = names::foreign_keyword(name) {
            return diagnostic.with_help(format!(
                "`{name}` is not a keyword here; did you mean `{ours}`?"
            ));
        }
        let leaf_names = self
            .leaves
            .into_iter()
            .flat_map(|leaves| leaves.decls.iter().map(|d| d.name.name.as_str()));
        let candidates = leaf_names.chain(self.trees.keys().copied());
        match names::did_you_mean(name, candidates) {
            Some(close) => diagnostic.with_help(format!("did you mean `{close}`?")),
            None => match self.leaves {
                Some(leaves) => diagnostic.with_help(format!(
                    "declare it in `leaves {}`: `action {name}` or `condition {name}`",
                    leaves.name.name
                )),
                None => diagnostic.with_help(format!(
                    "declare it in a leaves block: `leaves Robot {{ action {name} }}`"
                )),
            },
        }
    }
}

fn count(decorator: &ast::Decorator, diagnostics: &mut Vec<Diagnostic>) -> Option<u32> {
    let word = decorator.kind.keyword();
    let what = match decorator.kind {
        ast::DecoratorKind::Retry => "attempts",
        _ => "runs",
    };
    let Some(args) = &decorator.args else {
        diagnostics.push(
            Diagnostic::new(
                Code::BadCount,
                format!("`{word}` needs a count"),
                decorator.keyword.clone(),
                format!("write `{word}(n)`"),
            )
            .with_help(format!("`{word}(3)` allows 3 {what}")),
        );
        return None;
    };
    let problem = match args.items.as_slice() {
        [arg] => match arg.kind {
            ArgKind::Int {
                negative: false,
                value: Some(0),
                ..
            } => Some((
                arg.span.clone(),
                format!("`{word}(0)` would never tick its child"),
                "zero",
            )),
            ArgKind::Int {
                negative: false,
                value: Some(n),
                suffix: None,
            } if n <= u32::MAX as u128 => {
                return Some(n as u32);
            }
            ArgKind::Int {
                negative: false,
                value: Some(_),
                suffix: None,
            }
            | ArgKind::Int { value: None, .. } => Some((
                arg.span.clone(),
                format!("the count of `{word}` is too large"),
                "at most 4294967295",
            )),
            _ => Some((
                arg.span.clone(),
                format!("the count of `{word}` is a whole number"),
                "not a count",
            )),
        },
        _ => Some((
            args.span.clone(),
            format!("`{word}` takes one count"),
            "expected one number",
        )),
    };
    if let Some((span, message, label)) = problem {
        diagnostics.push(
            Diagnostic::new(Code::BadCount, message, span, label).with_help(format!(
                "the count is the number of {what}, at least 1: `{word}(3)`"
            )),
        );
    }
    None
}

fn unexpected_arguments(args: &ast::Args, message: &str) -> Diagnostic {
    Diagnostic::new(
        Code::UnexpectedArguments,
        message,
        args.span.clone(),
        "remove these arguments",
    )
}

/// The declaration a use's arguments are checked against: a leaf's or a tree's.
struct Signature<'a> {
    /// `action`, `condition` or `tree`.
    kind: &'static str,
    name: &'a ast::Ident,
    params: &'a [(ast::Ident, ast::TypeText)],
}

impl<'a> Signature<'a> {
    fn leaf(decl: &'a ir::LeafDecl) -> Self {
        let kind = match decl.kind {
            LeafKind::Condition => "condition",
            LeafKind::Action => "action",
        };
        Signature {
            kind,
            name: &decl.name,
            params: &decl.params,
        }
    }

    /// The arguments of `use_` checked against the parameters: their number, and each
    /// literal against its parameter's type; `None` when any is wrong (reported).
    fn args(&self, use_: &ast::Use, diagnostics: &mut Vec<Diagnostic>) -> Option<Vec<ast::Arg>> {
        let given = use_.args.as_ref().map_or(&[][..], |args| &args.items[..]);
        if given.len() != self.params.len() {
            diagnostics.push(self.argument_count(use_));
            return None;
        }
        let mut ok = true;
        for (arg, (param, ty)) in given.iter().zip(self.params) {
            if let Some(diagnostic) = super::args::check_literal(arg)
                .or_else(|| super::args::check(arg, param, ty, &self.name.name))
            {
                diagnostics.push(diagnostic);
                ok = false;
            }
        }
        ok.then(|| given.to_vec())
    }

    fn argument_count(&self, use_: &ast::Use) -> Diagnostic {
        let given = use_.args.as_ref().map_or(0, |args| args.items.len());
        let expected = self.params.len();
        let plural = |n: usize| if n == 1 { "argument" } else { "arguments" };
        let span = use_
            .args
            .as_ref()
            .map_or(use_.name.span.clone(), |args| args.span.clone());
        let signature = self
            .params
            .iter()
            .map(|(name, ty)| format!("{}: {}", name.name, ty.text))
            .collect::<Vec<_>>()
            .join(", ");
        let name = &self.name.name;
        let help = if expected == 0 {
            format!("`{name}` takes no arguments: write `{name}`")
        } else {
            format!("the declaration is `{} {name}({signature})`", self.kind)
        };
        Diagnostic::new(
            Code::ArgumentCount,
            format!(
                "`{name}` takes {expected} {} but {given} {} given",
                plural(expected),
                if given == 1 { "was" } else { "were" }
            ),
            span,
            format!("{given} {}", plural(given)),
        )
        .with_label(self.name.span.clone(), "declared here")
        .with_help(help)
    }
}
