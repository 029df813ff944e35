//! Which tree a command works on when it needs one (`btc run`, `btc export`, `btc fsm`):
//! one rule for every command, here.
//!
//! The tree named by `--tree` if given; else the tree that no other tree uses; if several
//! trees are unused, the one among them that is `pub`; else the command asks for
//! `--tree`. Trees with parameters run only through the uses that give them arguments,
//! so they are never chosen by the rule; `--tree` may give such a use itself
//! (`--tree 'GoTo(Place::ShelfA)'`), which [`compile_with_use`] adds to the program.

use std::fmt;
use std::path::Path;

use crate::Compilation;
use crate::ast::{self, Item, TreeDef};
use crate::ir::{Node, Program};
use crate::names::did_you_mean;
use crate::sources::{self, Reader, Sources};

/// The name, in reports, of the file that holds a use given to `--tree`.
pub const USE_FILE: &str = "--tree";

/// Whether a `--tree` argument is a use with arguments (`GoTo(Place::ShelfA)`) rather
/// than a tree's name.
pub fn is_use(requested: &str) -> bool {
    requested.contains('(')
}

/// The tree's name in a `--tree` argument: the whole name, or the name of a use.
pub fn requested_name(requested: &str) -> &str {
    requested
        .split_once('(')
        .map_or(requested, |(name, _)| name)
        .trim()
}

/// Compiles the source `text` as [`sources::compile_file`] does, with the use `use_text`
/// (`GoTo(Place::ShelfA)`) as the root of one more tree, read from a file of its own named
/// [`USE_FILE`]: the use is checked as any use is (unknown tree, arity, literal types),
/// its tree's instance is made, and the leaves that instance uses count as used.
/// [`main_tree`] then picks that instance for the same `use_text`.
pub fn compile_with_use(
    name: &str,
    path: &Path,
    text: &str,
    reader: &mut dyn Reader,
    use_text: &str,
) -> (Compilation, Sources) {
    let mut loaded = sources::load(name, path, text, reader);
    let file = loaded.sources.push_text(USE_FILE, use_text.trim());
    let range = loaded.sources.files[file].range.clone();
    match crate::parse::parse_use(&loaded.sources.text, range) {
        Ok(use_) => {
            let taken = |name: &str| {
                loaded
                    .file
                    .items
                    .iter()
                    .any(|item| matches!(item, Item::Tree(tree) if tree.name.name == name))
            };
            // A name no tree of the source has; [`main_tree`] finds the tree by its spans.
            let name = (1..)
                .map(|n| match n {
                    1 => "CommandLineTree".to_owned(),
                    n => format!("CommandLineTree{n}"),
                })
                .find(|name| !taken(name))
                .expect("some name is free");
            let span = use_.name.span.start
                ..use_
                    .args
                    .as_ref()
                    .map_or(use_.name.span.end, |a| a.span.end);
            loaded.file.items.push(Item::Tree(TreeDef {
                vis: None,
                keyword: span.clone(),
                name: ast::Ident {
                    name,
                    span: span.clone(),
                },
                params: Vec::new(),
                vars: Vec::new(),
                body: vec![ast::Node {
                    kind: ast::NodeKind::Use(use_),
                    span: span.clone(),
                }],
                body_span: span.clone(),
                span,
            }));
        }
        Err(diagnostic) => loaded.diagnostics.push(diagnostic),
    }
    (loaded.compile(), loaded.sources)
}

/// The tree that [`compile_with_use`] added for a use: the one whose name, definition and
/// root are the same text, which no tree written in a source can be.
fn added_use(program: &Program) -> Option<&crate::ir::Tree> {
    program
        .source_trees()
        .map(|(_, tree)| tree)
        .find(|tree| tree.name.span == tree.span && tree.root.span() == &tree.span)
}

/// Why no tree could be chosen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SelectError {
    /// The program has no tree that can run on its own.
    NoTrees,
    /// `--tree` named a tree the program does not have.
    UnknownTree {
        /// The name asked for.
        name: String,
        /// A close name, if there is one.
        suggestion: Option<String>,
        /// The trees there are.
        available: Vec<String>,
    },
    /// `--tree` named a tree with parameters.
    Template {
        /// Its name.
        name: String,
    },
    /// `--tree` gave a use of a leaf, not of a tree.
    NotATree {
        /// The use as given.
        text: String,
    },
    /// `--tree` gave a use, and the program was compiled without it (see
    /// [`compile_with_use`]).
    UseNotCompiled {
        /// The use as given.
        text: String,
    },
    /// Several trees are unused and not exactly one of them is `pub`.
    Ambiguous {
        /// The trees to choose from.
        candidates: Vec<String>,
    },
}

impl fmt::Display for SelectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SelectError::NoTrees => f.write_str("the program has no tree to run"),
            SelectError::UnknownTree {
                name,
                suggestion: Some(close),
                ..
            } => write!(f, "there is no tree `{name}`; did you mean `{close}`?"),
            SelectError::UnknownTree {
                name, available, ..
            } => write!(
                f,
                "there is no tree `{name}`; the trees are: {}",
                available.join(", ")
            ),
            SelectError::Template { name } => write!(
                f,
                "the tree `{name}` has parameters: give their arguments, as in --tree '{name}(...)', or pick a tree that uses it"
            ),
            SelectError::NotATree { text } => write!(
                f,
                "`{text}` is a use of a leaf: --tree takes a tree, or a use of a tree with its arguments"
            ),
            SelectError::UseNotCompiled { text } => write!(
                f,
                "`{text}` was not compiled with the program: this command takes only the name of a tree"
            ),
            SelectError::Ambiguous { candidates } => write!(
                f,
                "{} trees are used by no other tree ({}): pick one with --tree NAME, or make \
                 it the only `pub` one",
                candidates.len(),
                candidates.join(", ")
            ),
        }
    }
}

impl std::error::Error for SelectError {}

/// The index of the tree to work on, by the rule of this module.
pub fn main_tree(program: &Program, requested: Option<&str>) -> Result<usize, SelectError> {
    let runnable: Vec<(usize, &crate::ir::Tree)> = program
        .source_trees()
        .filter(|(_, tree)| !tree.is_template())
        .collect();
    if let Some(text) = requested.filter(|text| is_use(text)) {
        let added = added_use(program).ok_or_else(|| SelectError::UseNotCompiled {
            text: text.to_owned(),
        })?;
        return match &added.root {
            Node::Subtree { tree, .. } => Ok(*tree),
            _ => Err(SelectError::NotATree {
                text: text.to_owned(),
            }),
        };
    }
    if let Some(name) = requested {
        if let Some(tree) = program.tree(name).filter(|tree| tree.is_template()) {
            return Err(SelectError::Template {
                name: tree.name.name.clone(),
            });
        }
        let names = runnable.iter().map(|(_, tree)| tree.name.name.as_str());
        return runnable
            .iter()
            .find(|(_, tree)| tree.name.name == name)
            .map(|(index, _)| *index)
            .ok_or_else(|| SelectError::UnknownTree {
                name: name.to_owned(),
                suggestion: did_you_mean(name, names.clone()).map(str::to_owned),
                available: names.map(str::to_owned).collect(),
            });
    }
    let mut used = vec![false; program.trees.len()];
    for tree in &program.trees {
        mark_subtrees(program, &tree.root, &mut used);
    }
    let unused: Vec<(usize, &crate::ir::Tree)> = runnable
        .into_iter()
        .filter(|(index, _)| !used[*index])
        .collect();
    let public: Vec<&(usize, &crate::ir::Tree)> = unused
        .iter()
        .filter(|(_, tree)| tree.vis.is_some())
        .collect();
    match (unused.as_slice(), public.as_slice()) {
        ([], _) => Err(SelectError::NoTrees),
        ([(index, _)], _) | (_, [(index, _)]) => Ok(*index),
        (_, []) => Err(ambiguous(&unused)),
        _ => Err(ambiguous(&public.into_iter().copied().collect::<Vec<_>>())),
    }
}

fn ambiguous(trees: &[(usize, &crate::ir::Tree)]) -> SelectError {
    SelectError::Ambiguous {
        candidates: trees.iter().map(|(_, t)| t.name.name.clone()).collect(),
    }
}

/// Marks every tree `node` uses; an instance counts as a use of its template.
fn mark_subtrees(program: &Program, node: &Node, used: &mut [bool]) {
    if let Node::Subtree { tree, .. } = node {
        used[*tree] = true;
        if let Some(template) = program.trees[*tree].instance_of {
            used[template] = true;
        }
    }
    for child in node.children() {
        mark_subtrees(program, child, used);
    }
}

#[cfg(test)]
mod tests {
    use super::{SelectError, main_tree};

    fn pick(source: &str, requested: Option<&str>) -> Result<String, SelectError> {
        let program = crate::compile(source).program.expect("a valid source");
        main_tree(&program, requested).map(|i| program.trees[i].name.name.clone())
    }

    const LEAVES: &str = "leaves L { action a }\n";

    #[test]
    fn the_tree_no_other_uses_then_the_pub_one_then_ask() {
        let used = format!("{LEAVES} tree Sub {{ a }} tree Top {{ Sub }}");
        assert_eq!(pick(&used, None).as_deref(), Ok("Top"));
        let two = format!("{LEAVES} tree One {{ a }} pub tree Two {{ a }}");
        assert_eq!(pick(&two, None).as_deref(), Ok("Two"));
        assert_eq!(pick(&two, Some("One")).as_deref(), Ok("One"));
        let neither = format!("{LEAVES} tree One {{ a }} tree Two {{ a }}");
        assert_eq!(
            pick(&neither, None).unwrap_err().to_string(),
            "2 trees are used by no other tree (One, Two): pick one with --tree NAME, or make \
             it the only `pub` one"
        );
        let both = format!("{LEAVES} pub tree One {{ a }} pub tree Two {{ a }} tree Three {{ a }}");
        assert_eq!(
            pick(&both, None),
            Err(SelectError::Ambiguous {
                candidates: vec!["One".to_owned(), "Two".to_owned()]
            })
        );
    }

    #[test]
    fn a_use_given_with_the_program_picks_its_instance() {
        let source = "leaves L { action go(to: u8) }\ntree GoTo(to: u8) { go(to) }\n";
        let path = std::path::Path::new("part.bt");
        let compile = |text: &str| {
            super::compile_with_use("part.bt", path, source, &mut crate::sources::NoFiles, text)
        };
        let (compilation, sources) = compile(" GoTo(7) ");
        let program = compilation.program.expect("the use fits");
        let index = main_tree(&program, Some("GoTo(7)")).expect("the instance");
        assert_eq!(
            program.trees[index].instance_of,
            program.trees.iter().position(|t| t.name.name == "GoTo")
        );
        assert_eq!(
            sources.files.last().map(|f| f.name.as_str()),
            Some(super::USE_FILE)
        );
        assert!(
            compilation.diagnostics.is_empty(),
            "{:?}",
            compilation.diagnostics
        );
        // Without the use compiled in, the command says so instead of guessing.
        let plain = crate::compile(source).program.expect("a valid source");
        assert_eq!(
            main_tree(&plain, Some("GoTo(7)")),
            Err(SelectError::UseNotCompiled {
                text: "GoTo(7)".to_owned()
            })
        );
        // A use of a leaf is no tree.
        let (compilation, _) = compile("go(7)");
        let program = compilation.program.expect("a valid use of a leaf");
        assert_eq!(
            main_tree(&program, Some("go(7)")),
            Err(SelectError::NotATree {
                text: "go(7)".to_owned()
            })
        );
        // An argument that does not fit is the diagnostic of any use, in the use's file.
        let (compilation, sources) = compile("GoTo(300)");
        let error = compilation
            .diagnostics
            .iter()
            .find(|d| d.is_error())
            .expect("an error");
        assert_eq!(
            sources.files[sources.file_at(error.span().start)].name,
            super::USE_FILE
        );
    }

    #[test]
    fn unknown_names_get_a_suggestion_and_no_trees_is_an_error() {
        let two = format!("{LEAVES} tree PickAndPlace {{ a }} tree Grasp {{ a }}");
        assert_eq!(
            pick(&two, Some("PickAndPlac")).unwrap_err().to_string(),
            "there is no tree `PickAndPlac`; did you mean `PickAndPlace`?"
        );
        assert_eq!(
            pick(&two, Some("Zzz")).unwrap_err().to_string(),
            "there is no tree `Zzz`; the trees are: PickAndPlace, Grasp"
        );
        assert_eq!(pick(LEAVES, None), Err(SelectError::NoTrees));
    }
}
