//! `btc`, the behavior-tree compiler.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod export;
mod fmt;
mod graph;
mod import;
mod run;

/// The behavior-tree compiler.
#[derive(Debug, Parser)]
#[command(name = "btc", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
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
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run(args) => run::main(args),
        Command::Fmt(args) => fmt::main(args),
        Command::Graph(args) => graph::main(args),
        Command::Export(args) => export::main(args),
        Command::Import(args) => import::main(args),
    }
}
