//! `btc fsm`: the finite-state machine equivalent to a tree (LANGUAGE.md §6), or its counts.

use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::explore::{self, Limits, fsm};

use crate::input;

/// The formats `btc fsm` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FsmFormat {
    /// Graphviz (render with `dot -Tsvg`).
    Dot,
    /// A Mermaid state diagram.
    Mermaid,
    /// One JSON object.
    Json,
}

/// The arguments of `btc fsm`.
#[derive(Debug, clap::Args)]
pub struct FsmArgs {
    /// The `.bt` file; `-` reads standard input.
    pub file: PathBuf,
    /// The tree; by default the tree no other tree uses (else the `pub` one).
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    /// The output format.
    #[arg(long, value_enum, default_value_t = FsmFormat::Dot)]
    pub format: FsmFormat,
    /// Print only the counts: nodes, states, transitions, paths, guard literals (one
    /// line, or one JSON object with `--format json`).
    #[arg(long)]
    pub stats: bool,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc fsm`: the FSM on standard output; exit 1 when the file has errors, 2 when
/// it cannot be read, the tree cannot be chosen or the exploration limit is reached.
pub fn main(args: FsmArgs) -> ExitCode {
    let input::Compiled {
        source, program, ..
    } = match input::compile_tree(&args.file, args.color.style(), args.tree.as_deref()) {
        Ok(compiled) => compiled,
        Err(failure) => return failure.into(),
    };
    let output =
        crate::run::pick_tree(&program, args.tree.as_deref(), &source.name).and_then(|tree| {
            let exploration =
                explore::explore(&program, tree, Limits::default()).map_err(|e| e.to_string())?;
            let name = exploration.tree_name();
            Ok(match (args.stats, args.format) {
                (true, FsmFormat::Json) => {
                    let stats = fsm::stats_json(&exploration.stats());
                    // The tree's name first, then the counts.
                    format!("{{\"tree\":{},{}\n", fsm::json_string(name), &stats[1..])
                }
                (true, _) => format!("{}\n", fsm::stats_text(name, &exploration.stats())),
                (false, FsmFormat::Dot) => fsm::dot(&exploration),
                (false, FsmFormat::Mermaid) => fsm::mermaid(&exploration),
                (false, FsmFormat::Json) => format!("{}\n", fsm::json(&exploration)),
            })
        });
    input::finish(output)
}
