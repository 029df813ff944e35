//! Which variables are written (LANGUAGE.md §7). The interpreter knows no values: each
//! variable of each instance is one bit, set once a use that binds it as `out` or `inout`
//! returns Success (a condition: true).
//!
//! The variables are numbered when the interpreter's state is built: the root's ports
//! and variables, then, for each subtree use, the variables of that use's instance; a
//! port of a subtree is the number of the caller's variable it is bound to. Each leaf
//! use then holds the numbers it reads and writes, so a tick looks nothing up.

use crate::ast::Span;
use crate::ir::{Binding, Node, Program, Tree};

/// The numbers of the variables and ports a tree's uses see, for one instance of it.
#[derive(Debug, Clone, Default)]
pub(super) struct Scope {
    /// For each variable of the tree, its number.
    vars: Vec<usize>,
    /// For each parameter of the tree, the number of the variable it is bound to, when
    /// it is a port bound to one (not to a constant).
    ports: Vec<Option<usize>>,
}

impl Scope {
    /// The number `binding` names here, if any.
    fn get(&self, binding: Binding) -> Option<usize> {
        match binding {
            Binding::Const => None,
            Binding::Var(v) => self.vars.get(v).copied(),
            Binding::Port(p) => self.ports.get(p).copied().flatten(),
        }
    }
}

/// The variables of one run of a tree: names, and which are written.
#[derive(Debug, Clone, Default)]
pub struct Variables {
    /// Each variable's name: `target` for the root's, `GoTo(target).path` for those of a
    /// subtree use (the use's call text, a dot, the variable).
    pub names: Vec<String>,
    /// Whether each is written. Variables with a value, and the root's ports (which the
    /// program sets), are written from the start.
    pub written: Vec<bool>,
    /// The variables first written since [`Variables::take_written`], in order.
    newly: Vec<usize>,
    /// The reads of variables not written yet, since [`Variables::take_unwritten_reads`]:
    /// the variable's number and the span of the reading argument.
    unwritten_reads: Vec<(usize, Span)>,
}

impl Variables {
    /// The scope of the root tree `tree`: its ports and variables numbered from 0.
    pub(super) fn root(&mut self, tree: &Tree) -> Scope {
        let ports = (0..tree.params.len())
            .map(|p| {
                tree.mode(p)
                    .map(|_| self.push(tree.params[p].0.name.clone(), true))
            })
            .collect();
        let vars = tree
            .vars
            .iter()
            .map(|var| self.push(var.name.name.clone(), var.value.is_some()))
            .collect();
        Scope { vars, ports }
    }

    /// The scope of the instance that the subtree use `node` (in a tree whose scope is
    /// `caller`) ticks: its ports bound to the caller's variables, its variables new.
    pub(super) fn subtree(&mut self, program: &Program, node: &Node, caller: &Scope) -> Scope {
        let Node::Subtree { tree, args, .. } = node else {
            return Scope::default();
        };
        let used = &program.trees[*tree];
        let ports = (0..used.params.len())
            .map(|p| used.mode(p).and_then(|_| caller.get(node.binding(p))))
            .collect();
        let prefix = super::call_text(&used.name.name, args);
        let vars = used
            .vars
            .iter()
            .map(|var| self.push(format!("{prefix}.{}", var.name.name), var.value.is_some()))
            .collect();
        Scope { vars, ports }
    }

    fn push(&mut self, name: String, written: bool) -> usize {
        self.names.push(name);
        self.written.push(written);
        self.names.len() - 1
    }

    /// The variables first written since the last call, by name, in order.
    pub fn take_written(&mut self) -> Vec<String> {
        std::mem::take(&mut self.newly)
            .into_iter()
            .map(|v| self.names[v].clone())
            .collect()
    }

    /// The reads of a variable that was not written yet since the last call: its name
    /// and the span of the argument that read it, in order.
    pub fn take_unwritten_reads(&mut self) -> Vec<(String, Span)> {
        std::mem::take(&mut self.unwritten_reads)
            .into_iter()
            .map(|(v, span)| (self.names[v].clone(), span))
            .collect()
    }

    /// A leaf use with `data` was ticked: its reads are checked before it runs.
    pub(super) fn read(&mut self, data: &UseData) {
        for (v, span) in &data.reads {
            if !self.written[*v] {
                self.unwritten_reads.push((*v, span.clone()));
            }
        }
    }

    /// A leaf use with `data` returned Success: what it writes is written.
    pub(super) fn wrote(&mut self, data: &UseData) {
        for &v in &data.writes {
            if !std::mem::replace(&mut self.written[v], true) {
                self.newly.push(v);
            }
        }
    }
}

/// For each leaf use of tree `tree` run as the root, in pre-order with every subtree use
/// in place (the order of the explorer's uses), what it reads and writes; and the
/// variables, numbered as an interpreter of the tree numbers them.
pub fn use_data(program: &Program, tree: usize) -> (Variables, Vec<UseData>) {
    let mut vars = Variables::default();
    let scope = vars.root(&program.trees[tree]);
    let mut out = Vec::new();
    let mut pending = vec![(&program.trees[tree].root, scope)];
    while let Some((node, scope)) = pending.pop() {
        match node {
            Node::Leaf { .. } => out.push(
                UseData::of(program, node, &scope).map_or_else(UseData::default, |data| *data),
            ),
            Node::Subtree { tree, .. } => {
                let inner = vars.subtree(program, node, &scope);
                pending.push((&program.trees[*tree].root, inner));
            }
            _ => pending.extend(
                node.children()
                    .iter()
                    .rev()
                    .map(|child| (child, scope.clone())),
            ),
        }
    }
    (vars, out)
}

/// What one leaf use reads and writes, by variable number.
#[derive(Debug, Clone, Default)]
pub struct UseData {
    /// The variables read (`in` and `inout` bindings), with the reading argument's span.
    pub reads: Vec<(usize, Span)>,
    /// The variables written (`out` and `inout` bindings).
    pub writes: Vec<usize>,
}

impl UseData {
    /// The data of the leaf use `node` in `scope`; `None` when it binds no variable.
    pub(super) fn of(program: &Program, node: &Node, scope: &Scope) -> Option<Box<UseData>> {
        let Node::Leaf { decl, args, .. } = node else {
            return None;
        };
        let decl = program.leaf(*decl);
        let mut data = UseData::default();
        for (i, arg) in args.iter().enumerate() {
            let (Some(v), Some(mode)) = (scope.get(node.binding(i)), decl.mode(i)) else {
                continue;
            };
            if mode.reads() {
                data.reads.push((v, arg.span.clone()));
            }
            if mode.writes() {
                data.writes.push(v);
            }
        }
        (!data.reads.is_empty() || !data.writes.is_empty()).then(|| Box::new(data))
    }
}

#[cfg(test)]
mod tests {
    use crate::interpret::{Interpreter, LeafCall, Leaves, Status};

    /// Answers each leaf by name: `Success` unless listed as failing.
    struct Answers(Vec<&'static str>);

    impl Leaves for Answers {
        fn condition(&mut self, leaf: LeafCall<'_>) -> bool {
            !self.0.contains(&leaf.name())
        }
        fn action(&mut self, leaf: LeafCall<'_>) -> Status {
            match self.0.contains(&leaf.name()) {
                true => Status::Failure,
                false => Status::Success,
            }
        }
    }

    const SOURCE: &str = "leaves Nav {
            action compute_path(goal: in Pose, path: out Path)
            action follow_path(path: in Path)
            action pick_target(target: out Pose)
        }
        tree GoTo(goal: in Pose) {
            var path: Path
            sequence { compute_path(goal, path) follow_path(path) }
        }
        pub tree Fetch {
            var target: Pose
            var spare: Pose = Pose::ORIGIN
            fallback { sequence { pick_target(target) GoTo(target) } GoTo(spare) GoTo(target) }
        }";

    #[test]
    fn a_variable_is_written_when_a_use_that_writes_it_succeeds() {
        let program = crate::compile(SOURCE).program.expect("compiles");
        let (fetch, _) = program
            .source_trees()
            .find(|(_, t)| t.name.name == "Fetch")
            .expect("Fetch");
        let mut run = Interpreter::new(&program, fetch);
        assert_eq!(
            run.variables().names,
            [
                "target",
                "spare",
                "GoTo(target).path",
                "GoTo(spare).path",
                "GoTo(target).path"
            ]
        );
        // `spare` has a value: written from the start.
        assert_eq!(run.variables().written, [false, true, false, false, false]);
        // pick_target fails: nothing is written, and the second GoTo's path is written
        // by its own compute_path.
        let mut leaves = Answers(vec!["pick_target"]);
        assert_eq!(run.tick(&mut leaves), Status::Success);
        assert_eq!(
            run.take_written(),
            Some(vec!["GoTo(spare).path".to_owned()])
        );
        assert!(run.variables().take_unwritten_reads().is_empty());
        // Now every leaf succeeds: `target` and the first GoTo's path are written.
        let mut leaves = Answers(vec![]);
        assert_eq!(run.tick(&mut leaves), Status::Success);
        assert_eq!(
            run.take_written(),
            Some(vec!["target".to_owned(), "GoTo(target).path".to_owned()])
        );
        assert_eq!(run.take_written(), Some(vec![]));
    }

    #[test]
    fn a_read_before_any_write_is_recorded_at_the_reading_argument() {
        let program = crate::compile(SOURCE).program.expect("compiles");
        let (fetch, _) = program
            .source_trees()
            .find(|(_, t)| t.name.name == "Fetch")
            .expect("Fetch");
        let mut run = Interpreter::new(&program, fetch);
        // pick_target and the spare's compute_path fail: the third GoTo reads `target`.
        let mut leaves = Answers(vec!["pick_target", "follow_path"]);
        assert_eq!(run.tick(&mut leaves), Status::Failure);
        let reads = run.variables().take_unwritten_reads();
        let names: Vec<&str> = reads.iter().map(|(name, _)| name.as_str()).collect();
        assert_eq!(names, ["target"]);
        let span = reads[0].1.clone();
        assert_eq!(
            &SOURCE[span.clone()],
            "goal",
            "the reading argument, in GoTo"
        );
    }
}
