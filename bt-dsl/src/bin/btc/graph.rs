//! `btc graph`: draws a tree as a Graphviz or Mermaid diagram.

use std::path::PathBuf;
use std::process::ExitCode;

/// The diagram languages `btc graph` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GraphFormat {
    /// Graphviz (render with `dot -Tsvg`).
    Dot,
    /// A Mermaid flowchart.
    Mermaid,
}

/// The arguments of `btc graph`.
#[derive(Debug, clap::Args)]
pub struct GraphArgs {
    /// The `.bt` file.
    pub file: PathBuf,
    /// The tree to draw; without it, the only tree, or every tree as a cluster.
    #[arg(long)]
    pub tree: Option<String>,
    /// The diagram language.
    #[arg(long, value_enum, default_value_t = GraphFormat::Dot)]
    pub format: GraphFormat,
}

/// Runs `btc graph`: the diagram on standard output, or diagnostics and exit 1.
pub fn main(args: GraphArgs) -> ExitCode {
    let name = args.file.display().to_string();
    let source = match std::fs::read_to_string(&args.file) {
        Ok(source) => source,
        Err(error) => {
            eprintln!("error: cannot read {name}: {error}");
            return ExitCode::FAILURE;
        }
    };
    let compilation = bt_dsl::compile(&source);
    let Some(program) = &compilation.program else {
        let errors: Vec<_> = compilation
            .diagnostics
            .into_iter()
            .filter(bt_dsl::Diagnostic::is_error)
            .collect();
        crate::fmt::print_diagnostics(&errors, &name, &source);
        return ExitCode::FAILURE;
    };
    let drawn = match args.format {
        GraphFormat::Dot => bt_dsl::graph::dot(program, args.tree.as_deref()),
        GraphFormat::Mermaid => bt_dsl::graph::mermaid(program, args.tree.as_deref()),
    };
    match drawn {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}
