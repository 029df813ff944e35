//! `btc`, the behavior-tree compiler.
//!
//! Exit codes, for every command: 0 when nothing is wrong; 1 when the input has errors,
//! their diagnostics printed (or warnings, with `check --deny-warnings`), or when
//! `fmt --check` finds files that would change; 2 for bad usage, a file that cannot be
//! read or written (standard output too: a full disk, a closed pipe), a tree that does
//! not exist, or a script that does not fit the tree.
//! Diagnostics go to stderr, coloured as `--color` says: by default only when stderr is a
//! terminal and `NO_COLOR` is unset or empty.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod check;
mod emit;
mod export;
mod fmt;
mod fsm;
mod graph;
mod import;
mod input;
mod lsp;
mod run;
mod verify;
mod view;

/// The behavior-tree compiler.
#[derive(Debug, Parser)]
#[command(name = "btc", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Checks sources and reports every error and warning.
    Check(check::CheckArgs),
    /// Prints the Rust code generated for a source.
    Emit(emit::EmitArgs),
    /// Runs a tree against scripted leaves.
    Run(run::RunArgs),
    /// Rewrites files in the canonical layout.
    Fmt(fmt::FmtArgs),
    /// Draws a tree as a Graphviz or Mermaid diagram.
    Graph(graph::GraphArgs),
    /// Writes a `.bt` file as BehaviorTree.CPP 4 XML.
    Export(export::ExportArgs),
    /// Reads BehaviorTree.CPP 4 XML into the language.
    Import(import::ImportArgs),
    /// Prints the finite-state machine equivalent to a tree, or its counts.
    Fsm(fsm::FsmArgs),
    /// Proves or refutes the properties of a source's `assert` items.
    Verify(verify::VerifyArgs),
    /// Serves editors over stdio as a language server (LSP).
    Lsp(lsp::LspArgs),
    /// Writes an HTML page that steps through a trace of a tree.
    View(view::ViewArgs),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Check(args) => check::main(args),
        Command::Emit(args) => emit::main(args),
        Command::Run(args) => run::main(args),
        Command::Fmt(args) => fmt::main(args),
        Command::Graph(args) => graph::main(args),
        Command::Export(args) => export::main(args),
        Command::Import(args) => import::main(args),
        Command::Fsm(args) => fsm::main(args),
        Command::Verify(args) => verify::main(args),
        Command::Lsp(args) => lsp::main(args),
        Command::View(args) => view::main(args),
    }
}
