//! `btc import`: BehaviorTree.CPP 4 XML to the language.

use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::report;

/// The arguments of `btc import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The XML file.
    pub file: PathBuf,
    /// The name of the leaves trait, which the XML does not give.
    #[arg(long, value_name = "NAME", default_value = "Leaves")]
    pub leaves: String,
}

/// Runs `btc import`: the program on stdout, diagnostics on stderr.
///
/// The text is printed even when there are errors, as a draft with a comment in the
/// place of each node that could not be converted; the exit code is then 1.
pub fn main(args: ImportArgs) -> ExitCode {
    let name = args.file.display().to_string();
    let xml = match std::fs::read_to_string(&args.file) {
        Ok(xml) => xml,
        Err(error) => {
            eprintln!("error: cannot read {name}: {error}");
            return ExitCode::FAILURE;
        }
    };
    let imported = bt_dsl::xml::import(&xml, &args.leaves);
    for diagnostic in &imported.diagnostics {
        eprintln!(
            "{}",
            report::render(diagnostic, &name, &xml, crate::export::style())
        );
    }
    print!("{}", imported.text);
    if imported.has_errors() {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
