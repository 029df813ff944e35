//! `btc export`: a `.bt` file to BehaviorTree.CPP 4 XML.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::report::{self, Style};

/// The arguments of `btc export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The `.bt` file.
    pub file: PathBuf,
    /// Write BehaviorTree.CPP 4 XML (the only format so far).
    #[arg(long, required = true)]
    pub xml: bool,
    /// The tree to execute; by default the first tree that no other tree uses.
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
}

pub(crate) fn style() -> Style {
    if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
        Style::Color
    } else {
        Style::Plain
    }
}

/// Runs `btc export`: the XML on stdout, diagnostics on stderr; exit 1 on any error.
pub fn main(args: ExportArgs) -> ExitCode {
    let name = args.file.display().to_string();
    let source = match std::fs::read_to_string(&args.file) {
        Ok(source) => source,
        Err(error) => {
            eprintln!("error: cannot read {name}: {error}");
            return ExitCode::FAILURE;
        }
    };
    let compilation = bt_dsl::compile(&source);
    for diagnostic in &compilation.diagnostics {
        eprintln!("{}", report::render(diagnostic, &name, &source, style()));
    }
    let Some(program) = compilation.program else {
        return ExitCode::FAILURE;
    };
    match bt_dsl::xml::export(&program, args.tree.as_deref()) {
        Ok(xml) => {
            print!("{xml}");
            ExitCode::SUCCESS
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}
