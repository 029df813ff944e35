//! The behavior-tree language: parser, checker, code generator and interpreter.
//!
//! Everything reads through one pipeline, [`compile`]: [`parse`] the text into a
//! spanned [`ast`], [`resolve`] names into the checked [`ir`], [`check`] what the
//! structure implies (cycles, unreachable children, unused leaves, naming), and
//! [`lower`] trees with parameters into instances. The
//! [`codegen`] module turns a checked program into Rust tokens; the [`interpret`]
//! module runs it directly; the [`explore`] module walks every state a tree can reach,
//! for `btc fsm`, `btc verify` and the proofs of `bt!`. The `btc` binary and the `bt!`
//! macro are thin front ends over these; [`ide`] answers an editor's questions for `btc
//! lsp`. The [`xml`] module exchanges trees with BehaviorTree.CPP 4; [`graph`] draws them
//! and [`view`] makes a page that steps through a trace of one.
//!
//! The default feature `cli` carries what only the `btc` tool needs: the formatter,
//! graphs, XML exchange, the editor functions, scripts and reports in JSON, and
//! formatted `emit` output. The `bt!` macro uses the crate without it, so a crate using the macro compiles only the
//! parser, the checker, the code generator and plain-text reports.
#![warn(missing_docs)]

pub mod ast;
pub mod check;
pub mod codegen;
pub mod diagnostic;
pub mod explore;
#[cfg(feature = "cli")]
pub mod format;
#[cfg(feature = "cli")]
pub mod graph;
#[cfg(feature = "cli")]
pub mod ide;
pub mod interpret;
pub mod ir;
pub mod lower;
pub mod names;
pub mod parse;
pub mod report;
pub mod resolve;
#[cfg(feature = "cli")]
pub mod rust_file;
pub mod select;
pub mod sources;
#[cfg(feature = "cli")]
pub mod view;
#[cfg(feature = "cli")]
pub mod xml;

pub use diagnostic::{Code, Diagnostic, Label, Severity};

/// How deeply nodes may nest: each control node, decorator and leaf is one level.
///
/// Deeper sources get [`Code::TooDeep`] instead of a stack overflow in the parser.
pub const MAX_DEPTH: usize = 256;

/// How many nodes a tree may have once every subtree use is counted with the nodes of
/// the tree it uses (each use has its own state, so the state grows with this count).
///
/// A chain of trees that each use the next twice doubles at every link; past this count
/// such a tree gets [`Code::TreeTooLarge`] instead of exhausting memory.
pub const MAX_EXPANDED_NODES: u64 = 1 << 20;

/// How deeply nodes may nest once subtree uses are counted with the depth of the tree
/// they use: the depth of the calls a tick makes. Deeper trees get [`Code::TreeTooLarge`].
pub const MAX_EXPANDED_DEPTH: u64 = 4 * MAX_DEPTH as u64;

/// The outcome of compiling one source.
#[derive(Debug, Clone, PartialEq)]
pub struct Compilation {
    /// The checked program; `None` when any error was found.
    pub program: Option<ir::Program>,
    /// Every error and warning, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Compilation {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Compiles `source` as [`compile`] does, then proves the properties of its `assert`
/// items by exploring the trees they name ([`explore::verify::prove`]): what `bt!` and
/// `bt_file!` do. A refuted property is an error, so the program is then `None`.
pub fn compile_and_prove(source: &str) -> Compilation {
    with_proofs(compile(source))
}

/// `compilation` with the proof that no variable is read before it is written
/// ([`explore::written::prove`]): what `btc check` adds to [`compile`]. A read that may
/// find its variable unwritten is an error, so the program is then `None`. `btc run`
/// and the other tools compile without it, so that the run it gives as a counterexample
/// can be replayed.
pub fn with_data_proofs(mut compilation: Compilation) -> Compilation {
    if let Some(program) = &compilation.program {
        let proofs = explore::written::prove(program);
        if proofs.iter().any(Diagnostic::is_error) {
            compilation.program = None;
        }
        compilation.diagnostics.extend(proofs);
        compilation
            .diagnostics
            .sort_by_key(|d| (d.span().start, d.code));
    }
    compilation
}

/// `compilation` with the properties of its `assert` items proved, as
/// [`compile_and_prove`] does (for a compilation of a file with its imports, from
/// [`sources::compile_file`]), and with [`with_data_proofs`].
pub fn with_proofs(compilation: Compilation) -> Compilation {
    let mut compilation = with_data_proofs(compilation);
    if let Some(program) = &compilation.program {
        let proofs = explore::verify::prove(program);
        if proofs.iter().any(Diagnostic::is_error) {
            compilation.program = None;
        }
        compilation.diagnostics.extend(proofs);
        compilation
            .diagnostics
            .sort_by_key(|d| (d.span().start, d.code));
    }
    compilation
}

/// Parses, resolves and checks `source`, collecting every diagnostic on the way.
///
/// A source given as text has no directory, so an `import` in it is an error
/// ([`Code::ImportMissing`]); [`sources::compile_file`] compiles a file with its imports.
pub fn compile(source: &str) -> Compilation {
    sources::compile_file(
        "<source>",
        std::path::Path::new(""),
        source,
        &mut sources::NoFiles,
    )
    .0
}

/// Resolves and checks the parsed `file` (the items of a source and of the files it
/// imports), after the diagnostics of parsing it.
fn compile_parsed(file: &ast::File, mut diagnostics: Vec<Diagnostic>) -> Compilation {
    let resolved = resolve::resolve(file, &mut diagnostics);
    check::check(file, &resolved, &mut diagnostics);
    diagnostics.sort_by_key(|d| (d.span().start, d.code));
    let ok = !diagnostics.iter().any(Diagnostic::is_error);
    Compilation {
        program: ok.then(|| lower::instantiate(resolved.program)),
        diagnostics,
    }
}
