//! The checked program: names resolved, counts validated, every node in its final form.
//!
//! The code generator and the interpreter both read this, never the AST.

use std::time::Duration;

use crate::ast::{Arg, Ident, LeafKind, Mode, Span, TypeText, Visibility};

/// A program that passed every check.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// The leaves block; `None` when the source declares no leaves.
    pub leaves: Option<Leaves>,
    /// The trees, in source order; [`Node::Subtree`] indexes into this. After the trees
    /// of the source come the instances of trees with parameters (see [`Tree::instance_of`]),
    /// once the program is lowered.
    pub trees: Vec<Tree>,
    /// The `assert` items, in source order.
    pub asserts: Vec<Assert>,
}

impl Program {
    /// The tree called `name`, as written in the source (never an instance).
    pub fn tree(&self, name: &str) -> Option<&Tree> {
        self.trees
            .iter()
            .find(|tree| tree.instance_of.is_none() && tree.name.name == name)
    }

    /// The trees written in the source, with their indices: every tree but the instances.
    pub fn source_trees(&self) -> impl Iterator<Item = (usize, &Tree)> {
        self.trees
            .iter()
            .enumerate()
            .filter(|(_, tree)| tree.instance_of.is_none())
    }

    /// Whether tree number `index`, or a tree it uses, has a `timeout` or `delay`: then
    /// its ticks may read the clock.
    pub fn reads_clock(&self, index: usize) -> bool {
        self.reachable_timing(index)
    }

    /// For every tree, [`Program::reads_clock`], in one pass over the program: each tree's
    /// own timing nodes, then passed on to the trees that use it.
    pub fn clock_readers(&self) -> Vec<bool> {
        let mut reads = vec![false; self.trees.len()];
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); self.trees.len()];
        for (index, tree) in self.trees.iter().enumerate() {
            let mut nodes = vec![&tree.root];
            while let Some(node) = nodes.pop() {
                match node {
                    Node::Decorator { kind, .. } if kind.is_timing() => reads[index] = true,
                    Node::Subtree { tree, .. } => users[*tree].push(index),
                    _ => {}
                }
                nodes.extend(node.children());
            }
        }
        let mut pending: Vec<usize> = (0..reads.len()).filter(|&i| reads[i]).collect();
        while let Some(tree) = pending.pop() {
            for &user in &users[tree] {
                if !std::mem::replace(&mut reads[user], true) {
                    pending.push(user);
                }
            }
        }
        reads
    }

    fn reachable_timing(&self, index: usize) -> bool {
        let mut seen = vec![false; self.trees.len()];
        let mut pending = vec![index];
        while let Some(tree) = pending.pop() {
            if std::mem::replace(&mut seen[tree], true) {
                continue;
            }
            let mut nodes = vec![&self.trees[tree].root];
            while let Some(node) = nodes.pop() {
                match node {
                    Node::Decorator { kind, .. } if kind.is_timing() => return true,
                    Node::Subtree { tree, .. } => pending.push(*tree),
                    _ => {}
                }
                nodes.extend(node.children());
            }
        }
        false
    }

    /// The declaration of leaf number `index`.
    ///
    /// # Panics
    /// When the program has no leaves block or `index` is out of range; a checked
    /// program never refers to a leaf that is not declared.
    pub fn leaf(&self, index: usize) -> &LeafDecl {
        &self
            .leaves
            .as_ref()
            .expect("a program that uses leaves declares them")
            .decls[index]
    }
}

/// The leaves block: the trait the trees are generic over.
#[derive(Debug, Clone, PartialEq)]
pub struct Leaves {
    /// The trait's visibility.
    pub vis: Option<Visibility>,
    /// The trait's name.
    pub name: Ident,
    /// The declarations; [`Node::Leaf`] indexes into this.
    pub decls: Vec<LeafDecl>,
    /// The `clock name` method that `timeout` and `delay` read, if declared.
    pub clock: Option<Ident>,
}

/// One declared leaf.
#[derive(Debug, Clone, PartialEq)]
pub struct LeafDecl {
    /// Condition or action.
    pub kind: LeafKind,
    /// The name, which is also the method's name.
    pub name: Ident,
    /// The parameters: names and Rust types.
    pub params: Vec<(Ident, TypeText)>,
    /// The mode of each parameter, by index (`None`: a constant); may be shorter than
    /// `params`, the rest being constants.
    pub modes: Vec<Option<Mode>>,
    /// For an action declared with `state Type`: the type of the value each use keeps,
    /// set to `Type::default()` at every start of the use.
    pub state: Option<TypeText>,
    /// What an action's success makes true or false (`ensures`); empty for conditions.
    pub ensures: Vec<Effect>,
    /// The whole declaration.
    pub span: Span,
}

/// One effect of an action: a condition use that its success makes true, or false.
#[derive(Debug, Clone, PartialEq)]
pub struct Effect {
    /// `!c`: the success makes the condition false.
    pub negated: bool,
    /// The index of the condition's declaration.
    pub condition: usize,
    /// The condition's arguments, one per parameter.
    pub args: Vec<EffectArg>,
    /// The effect as written.
    pub span: Span,
}

/// An argument of an effect's condition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum EffectArg {
    /// The action's parameter with this index: the value of the use's argument.
    Param(usize),
    /// A literal or path, as Rust text.
    Value(String),
}

/// `assert Tree { .. }`: properties of one tree, proved by exploring its states.
#[derive(Debug, Clone, PartialEq)]
pub struct Assert {
    /// The index of the tree.
    pub tree: usize,
    /// The properties, in source order.
    pub properties: Vec<Property>,
    /// The whole item.
    pub span: Span,
}

/// One property.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// What it says.
    pub kind: PropertyKind,
    /// The property in canonical form: `place_object requires !object_placed`.
    pub text: String,
    /// What is decided: `kind` with each instance's arguments in place of the tree
    /// parameters it names (`place(item) requires holding(item)` is `place(1) requires
    /// holding(1)` for the instance `Fetch(1)`), one kind per instance; `kind` alone when
    /// it names no parameter. The property holds when every one of them does.
    pub instances: Vec<PropertyKind>,
    /// The property as written.
    pub span: Span,
}

/// The properties of LANGUAGE.md §6.
#[derive(Debug, Clone, PartialEq)]
pub enum PropertyKind {
    /// Whenever a use of `leaf` is ticked, every literal (`true`: negated) was seen
    /// before it in that tick: a use of the condition returned Success (Failure).
    Requires {
        /// The leaf.
        leaf: LeafRef,
        /// The literals: whether negated, and the condition.
        conditions: Vec<(bool, LeafRef)>,
    },
    /// Never two of the uses Running after a tick.
    Exclusive(Vec<LeafRef>),
    /// With the leaves' effects, the tree reaches Success from every reachable state.
    Converges,
}

/// The leaf uses a property names: every use of a leaf, or those with given arguments.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LeafRef {
    /// The index of the declaration.
    pub decl: usize,
    /// The call text the uses must have (`grasp(Hand::Left)`); `None` for every use.
    pub call: Option<String>,
    /// Where it is written.
    pub span: Span,
}

/// One tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    /// The struct's visibility.
    pub vis: Option<Visibility>,
    /// The struct's name.
    pub name: Ident,
    /// The parameters: names and Rust types. A tree with constant parameters is a
    /// template: it has no struct of its own, and each distinct list of constant
    /// arguments it is used with is an instance, a tree of its own with the arguments in
    /// place of the parameters. Ports (parameters with a mode) stay parameters of the
    /// instance: they are bound at each use, to the caller's variables.
    pub params: Vec<(Ident, TypeText)>,
    /// The mode of each parameter, by index (`None`: a constant); may be shorter than
    /// `params`, the rest being constants.
    pub modes: Vec<Option<Mode>>,
    /// The variables (`var name: T [= value]`), in source order; [`Binding::Var`]
    /// indexes into this.
    pub vars: Vec<Var>,
    /// The root node.
    pub root: Node,
    /// The whole definition.
    pub span: Span,
    /// For an instance, the index of the tree with parameters it was made from; its
    /// arguments are those of the [`Node::Subtree`] uses that index it.
    pub instance_of: Option<usize>,
}

impl Tree {
    /// The index of the parameter that `arg` names, when it is one: inside a tree with
    /// parameters, a path of one segment that names a parameter is that parameter.
    pub fn param(&self, arg: &Arg) -> Option<usize> {
        if arg.kind != crate::ast::ArgKind::Path {
            return None;
        }
        self.params
            .iter()
            .position(|(name, _)| name.name == arg.text)
    }

    /// Whether this tree has constant parameters, so that only its instances are
    /// generated and run. An instance keeps its ports (and, for the reader's sake, the
    /// constant parameters it was made with), and is never a template.
    pub fn is_template(&self) -> bool {
        self.instance_of.is_none() && (0..self.params.len()).any(|i| self.mode(i).is_none())
    }

    /// The mode of parameter `index`: `None` for a constant.
    pub fn mode(&self, index: usize) -> Option<Mode> {
        self.modes.get(index).copied().flatten()
    }

    /// The indices of the ports: the parameters with a mode, in order.
    pub fn ports(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.params.len()).filter(|&i| self.mode(i).is_some())
    }

    /// Whether the tree has variables or ports: then its struct has `pub vars`.
    pub fn has_data(&self) -> bool {
        !self.vars.is_empty() || self.ports().next().is_some()
    }
}

impl LeafDecl {
    /// The mode of parameter `index`: `None` for a constant.
    pub fn mode(&self, index: usize) -> Option<Mode> {
        self.modes.get(index).copied().flatten()
    }
}

/// A variable of a tree: a typed field of each of its instances (LANGUAGE.md §7).
#[derive(Debug, Clone, PartialEq)]
pub struct Var {
    /// The name.
    pub name: Ident,
    /// The Rust type.
    pub ty: TypeText,
    /// The initial value, a literal or a path; `None`: `T::default()`, never observed.
    pub value: Option<Arg>,
    /// The whole declaration.
    pub span: Span,
}

/// What one argument of a use is bound to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Binding {
    /// A constant: a literal or a path, passed by value (or by reference to an `in`).
    Const,
    /// Variable number `n` of the tree the use is in ([`Tree::vars`]).
    Var(usize),
    /// Parameter number `n` of the tree the use is in, a port ([`Tree::params`]).
    Port(usize),
}

/// A checked node. Every variant carries the span of the node as written.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// `sequence { .. }` (`memory: false`) or `sequence* { .. }` (`memory: true`).
    Sequence {
        /// The memory form.
        memory: bool,
        /// One or more children.
        children: Vec<Node>,
        /// The node as written.
        span: Span,
    },
    /// `fallback { .. }` or `fallback* { .. }`.
    Fallback {
        /// The memory form.
        memory: bool,
        /// One or more children.
        children: Vec<Node>,
        /// The node as written.
        span: Span,
    },
    /// `parallel(threshold) { .. }` (`memory: false`) or `parallel*(threshold) { .. }`
    /// (`memory: true`), with `1 <= threshold <= children.len()`.
    Parallel {
        /// The memory form: a child that finished is not ticked again until the
        /// parallel finishes or is halted; its result still counts.
        memory: bool,
        /// How many children must succeed.
        threshold: usize,
        /// One or more children.
        children: Vec<Node>,
        /// The node as written.
        span: Span,
    },
    /// A decorator and its child.
    Decorator {
        /// Which decorator, with its count.
        kind: Decorator,
        /// The decorated node.
        child: Box<Node>,
        /// The node as written.
        span: Span,
    },
    /// A use of a declared leaf.
    Leaf {
        /// Index into [`Leaves::decls`].
        decl: usize,
        /// The arguments, one per parameter.
        args: Vec<Arg>,
        /// What each argument is bound to, one per parameter; empty when every argument
        /// is a constant.
        binds: Vec<Binding>,
        /// The node as written.
        span: Span,
    },
    /// A use of another tree, which runs with its own state.
    Subtree {
        /// Index into [`Program::trees`]: the tree that runs. In a lowered program a use
        /// with arguments outside a template indexes the instance made for them.
        tree: usize,
        /// The arguments, one per parameter of the tree used (none for most trees).
        args: Vec<Arg>,
        /// What each argument is bound to, one per parameter; empty when every argument
        /// is a constant.
        binds: Vec<Binding>,
        /// The node as written.
        span: Span,
    },
}

/// A decorator with its count where it has one (always at least 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Decorator {
    /// Swaps Success and Failure.
    Invert,
    /// Turns Failure into Success.
    ForceSuccess,
    /// Turns Success into Failure.
    ForceFailure,
    /// Up to `n` attempts, one per tick.
    Retry(u32),
    /// Up to `n` successful runs, one per tick.
    Repeat(u32),
    /// `timeout(D)`: Failure, with the child halted, once `D` has passed since the start.
    Timeout(Duration),
    /// `delay(D)`: Running for `D` from the start, then the child.
    Delay(Duration),
}

impl Decorator {
    /// The decorator as written, with its count or duration: `retry(3)`, `timeout(2s)`.
    pub fn text(self) -> String {
        let duration = crate::resolve::duration::text;
        match self {
            Decorator::Invert => "invert".to_owned(),
            Decorator::ForceSuccess => "force_success".to_owned(),
            Decorator::ForceFailure => "force_failure".to_owned(),
            Decorator::Retry(n) => format!("retry({n})"),
            Decorator::Repeat(n) => format!("repeat({n})"),
            Decorator::Timeout(d) => format!("timeout({})", duration(d)),
            Decorator::Delay(d) => format!("delay({})", duration(d)),
        }
    }

    /// Whether the decorator reads the clock: `timeout` and `delay`.
    pub const fn is_timing(self) -> bool {
        matches!(self, Decorator::Timeout(_) | Decorator::Delay(_))
    }
}

impl Node {
    /// The control keyword of a parallel node as written: `parallel(2)`, `parallel*(2)`.
    pub fn parallel_text(memory: bool, threshold: usize) -> String {
        format!("parallel{}({threshold})", if memory { "*" } else { "" })
    }

    /// The span of the node as written.
    pub fn span(&self) -> &Span {
        match self {
            Node::Sequence { span, .. }
            | Node::Fallback { span, .. }
            | Node::Parallel { span, .. }
            | Node::Decorator { span, .. }
            | Node::Leaf { span, .. }
            | Node::Subtree { span, .. } => span,
        }
    }

    /// What argument `index` of a leaf or subtree use is bound to: a constant unless
    /// the resolver bound it to a variable or a port.
    pub fn binding(&self, index: usize) -> Binding {
        match self {
            Node::Leaf { binds, .. } | Node::Subtree { binds, .. } => {
                binds.get(index).copied().unwrap_or(Binding::Const)
            }
            _ => Binding::Const,
        }
    }

    /// The node's children, left to right.
    pub fn children(&self) -> &[Node] {
        match self {
            Node::Sequence { children, .. }
            | Node::Fallback { children, .. }
            | Node::Parallel { children, .. } => children,
            Node::Decorator { child, .. } => std::slice::from_ref(child),
            Node::Leaf { .. } | Node::Subtree { .. } => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn clock_readers_agree_with_reads_clock_for_every_tree() {
        let source = "leaves L { action a clock now }
            tree Waits { delay(1s) a }
            tree UsesWaits { sequence { a Waits } }
            tree UsesBoth { fallback { UsesWaits Plain } }
            tree Plain { sequence { a a } }
            tree AlsoPlain { Plain }";
        let program = crate::compile(source)
            .program
            .expect("the program compiles");
        let readers = program.clock_readers();
        let by_tree: Vec<bool> = (0..program.trees.len())
            .map(|index| program.reads_clock(index))
            .collect();
        assert_eq!(readers, by_tree);
        let named = |name: &str| {
            let index = program.trees.iter().position(|t| t.name.name == name);
            readers[index.expect("the tree exists")]
        };
        assert!(named("Waits") && named("UsesWaits") && named("UsesBoth"));
        assert!(!named("Plain") && !named("AlsoPlain"));
    }
}
