//! `btc emit`: print the Rust code generated for a source.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::ir::{Node, Program};

use crate::input::{self, Sink};

/// The arguments of `btc emit`.
///
/// The code goes to stdout. Diagnostics go to stderr as with `btc check`; with any
/// error nothing is printed to stdout and the exit status is 1.
#[derive(Debug, clap::Args)]
#[command(after_long_help = "\
The code goes to stdout, diagnostics to stderr. With any error nothing is emitted and
the exit status is 1; 2 for bad usage, an unknown --tree or a file that cannot be read.")]
pub struct EmitArgs {
    /// The `.bt` file; `-` reads standard input.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Emit only this tree, with the leaves trait and the trees it uses.
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc emit`.
pub fn main(args: EmitArgs) -> ExitCode {
    let input::Compiled {
        source,
        sources,
        program,
    } = match input::compile(&args.file, args.color.style()) {
        Ok(compiled) => compiled,
        Err(input::Failure::Errors(errors)) => {
            Sink::stderr().line(&format!(
                "{} in `{}`; nothing emitted",
                input::count(errors, "error"),
                input::name(&args.file)
            ));
            return input::exit(input::FOUND);
        }
        Err(failure) => return failure.into(),
    };
    let program = match &args.tree {
        None => program,
        Some(name) => match only(&program, name) {
            Some(program) => program,
            None => {
                let names: Vec<&str> = program
                    .source_trees()
                    .map(|(_, tree)| tree.name.name.as_str())
                    .collect();
                let known = if names.is_empty() {
                    "it has none".to_owned()
                } else {
                    names.join(", ")
                };
                Sink::stderr().line(&format!(
                    "btc: no tree `{name}` in `{}` (trees: {known})",
                    source.name
                ));
                return input::exit(input::TROUBLE);
            }
        },
    };
    let mut out = Sink::stdout();
    out.text(&bt_dsl::codegen::emit_with(
        &program,
        &sources.text,
        &sources,
    ));
    out.close(input::OK)
}

/// `program` cut down to the tree `name` and the trees it uses, in source order.
fn only(program: &Program, name: &str) -> Option<Program> {
    let root = program
        .source_trees()
        .find(|(_, tree)| tree.name.name == name)?
        .0;
    let mut keep = BTreeSet::new();
    let mut pending = vec![root];
    while let Some(index) = pending.pop() {
        if keep.insert(index) {
            let mut uses = Vec::new();
            subtrees(&program.trees[index].root, &mut uses);
            pending.extend(uses);
            pending.extend(program.trees[index].instance_of);
        }
    }
    // Subtree nodes index into `trees`, so they are renumbered for the shorter list.
    let mut renumber: Vec<Option<usize>> = vec![None; program.trees.len()];
    for (new, &old) in keep.iter().enumerate() {
        renumber[old] = Some(new);
    }
    let trees = keep
        .iter()
        .map(|&i| {
            let mut tree = program.trees[i].clone();
            renumber_subtrees(&mut tree.root, &renumber);
            tree.instance_of = tree.instance_of.and_then(|template| renumber[template]);
            tree
        })
        .collect();
    // Properties are proved, not generated: the emitted code has none.
    Some(Program {
        leaves: program.leaves.clone(),
        trees,
        asserts: Vec::new(),
    })
}

fn subtrees(node: &Node, out: &mut Vec<usize>) {
    if let Node::Subtree { tree, .. } = node {
        out.push(*tree);
    }
    for child in node.children() {
        subtrees(child, out);
    }
}

fn renumber_subtrees(node: &mut Node, renumber: &[Option<usize>]) {
    match node {
        Node::Subtree { tree, .. } => *tree = renumber[*tree].unwrap_or(*tree),
        Node::Sequence { children, .. }
        | Node::Fallback { children, .. }
        | Node::Parallel { children, .. } => {
            children
                .iter_mut()
                .for_each(|child| renumber_subtrees(child, renumber));
        }
        Node::Decorator { child, .. } => renumber_subtrees(child, renumber),
        Node::Leaf { .. } => {}
    }
}
