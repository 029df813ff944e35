//! `btc`, the behavior-tree compiler.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run(args) => run::main(args),
    }
}
