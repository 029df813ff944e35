//! `btc graph`: draws a tree as a Graphviz or Mermaid diagram, or as SVG.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::input;

/// The diagram languages `btc graph` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GraphFormat {
    /// Graphviz (render with `dot -Tsvg`).
    Dot,
    /// A Mermaid flowchart.
    Mermaid,
    /// SVG, laid out by btc itself (no Graphviz needed).
    Svg,
}

/// The arguments of `btc graph`.
#[derive(Debug, clap::Args)]
pub struct GraphArgs {
    /// The `.bt` file, or a `.rs` file with `bt!` calls; `-` reads standard input.
    pub file: PathBuf,
    /// The tree to draw; without it, the only tree, or every tree as a cluster.
    #[arg(long)]
    pub tree: Option<String>,
    /// The diagram language.
    #[arg(long, value_enum, default_value_t = GraphFormat::Dot)]
    pub format: GraphFormat,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc graph`: the diagram on standard output; diagnostics on stderr and exit 1
/// when the file has errors; exit 2 when it cannot be read or has no such tree.
pub fn main(args: GraphArgs) -> ExitCode {
    let program = match input::compile_tree(&args.file, args.color.style(), args.tree.as_deref()) {
        Ok(compiled) => compiled.program,
        Err(failure) => return failure.into(),
    };
    input::finish(match args.format {
        GraphFormat::Dot => bt_dsl::graph::dot(&program, args.tree.as_deref()),
        GraphFormat::Mermaid => bt_dsl::graph::mermaid(&program, args.tree.as_deref()),
        GraphFormat::Svg => bt_dsl::graph::svg(&program, args.tree.as_deref()),
    })
}
