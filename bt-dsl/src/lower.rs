//! Lowering: the last step before code generation and interpretation, where trees with
//! parameters become instances.
//!
//! A tree with parameters is a template. Each distinct argument list it is used with
//! outside a template becomes an instance: a tree of its own, appended to
//! [`Program::trees`], with the arguments written in place of the parameters, so that
//! `GoTo(Place::Kitchen)` runs exactly as the tree written with `Place::Kitchen` in place
//! of `place`. Uses with equal arguments share the instance's code, never its state:
//! each use is a node of its own, as any subtree use. Everything after this step (the
//! code generator, the interpreter, the explorer) sees trees without parameters only.

use std::collections::HashMap;

use crate::ast::Arg;
use crate::ir::{Node, Program, Tree};

/// `program` with an instance for every use of a tree with parameters that can run.
///
/// The program must be checked: no tree uses itself, so instantiating terminates.
pub fn instantiate(mut program: Program) -> Program {
    let mut instances = Instances {
        made: HashMap::new(),
        trees: program.trees.clone(),
    };
    for index in 0..program.trees.len() {
        if program.trees[index].is_template() {
            continue;
        }
        let mut root = program.trees[index].root.clone();
        instances.uses(&mut root);
        instances.trees[index].root = root;
    }
    program.trees = instances.trees;
    program
}

struct Instances {
    /// The instance made for a template and the text of its arguments.
    made: HashMap<(usize, Vec<String>), usize>,
    /// The program's trees, with the instances made so far after them.
    trees: Vec<Tree>,
}

impl Instances {
    /// Points every use of a template below `node` at its instance.
    fn uses(&mut self, node: &mut Node) {
        match node {
            Node::Subtree { tree, args, .. } if self.trees[*tree].is_template() => {
                *tree = self.instance(*tree, args);
            }
            Node::Sequence { children, .. }
            | Node::Fallback { children, .. }
            | Node::Parallel { children, .. } => {
                children.iter_mut().for_each(|child| self.uses(child));
            }
            Node::Decorator { child, .. } => self.uses(child),
            Node::Leaf { .. } | Node::Subtree { .. } => {}
        }
    }

    /// The instance of `template` for `args`, made on first use.
    fn instance(&mut self, template: usize, args: &[Arg]) -> usize {
        // Only the constants make instances differ: ports are bound at each use.
        let constants = args
            .iter()
            .enumerate()
            .filter(|&(i, _)| self.trees[template].mode(i).is_none());
        let key = (
            template,
            constants.map(|(_, arg)| arg.text.clone()).collect(),
        );
        if let Some(&made) = self.made.get(&key) {
            return made;
        }
        let source = &self.trees[template];
        let mut root = source.root.clone();
        substitute(source, args, &mut root);
        let (name, span) = (source.name.clone(), source.span.clone());
        // The ports stay parameters, bound at each use; the constants are in place.
        let mut vars = source.vars.clone();
        for var in &mut vars {
            if let Some(value) = &mut var.value
                && let Some(param) = source.param(value).filter(|&p| source.mode(p).is_none())
            {
                *value = args[param].clone();
            }
        }
        let (params, modes) = (source.params.clone(), source.modes.clone());
        // Templates used inside the template, now with arguments of their own; no tree
        // uses itself, so this never comes back to `key`.
        self.uses(&mut root);
        let index = self.trees.len();
        self.trees.push(Tree {
            vis: None,
            name,
            params,
            modes,
            vars,
            root,
            span,
            instance_of: Some(template),
        });
        self.made.insert(key, index);
        index
    }
}

/// Writes `args` in place of the parameters of `template` everywhere below `node`.
fn substitute(template: &Tree, values: &[Arg], node: &mut Node) {
    match node {
        Node::Leaf { args, .. } | Node::Subtree { args, .. } => {
            for arg in args.iter_mut() {
                // A port is not substituted: the use binds it to the caller's variable.
                if let Some(param) = template.param(arg).filter(|&p| template.mode(p).is_none()) {
                    *arg = values[param].clone();
                }
            }
        }
        Node::Sequence { children, .. }
        | Node::Fallback { children, .. }
        | Node::Parallel { children, .. } => {
            children
                .iter_mut()
                .for_each(|child| substitute(template, values, child));
        }
        Node::Decorator { child, .. } => substitute(template, values, child),
    }
}
