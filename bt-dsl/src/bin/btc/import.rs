//! `btc import`: BehaviorTree.CPP 4 XML to the language.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::input;

/// The arguments of `btc import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The XML file; `-` reads standard input.
    pub file: PathBuf,
    /// The name of the leaves trait; by default the one the document records (`btc
    /// export` writes it), else `Leaves`.
    #[arg(long, value_name = "NAME")]
    pub leaves: Option<String>,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc import`: the program on stdout, diagnostics on stderr.
///
/// The text is printed even when there are errors, as a draft with a comment in the
/// place of each node that could not be converted; the exit code is then 1. A file that
/// cannot be read exits 2.
pub fn main(args: ImportArgs) -> ExitCode {
    let xml = match input::open(&args.file) {
        Ok(xml) => xml,
        Err(failure) => return failure.into(),
    };
    let imported = match &args.leaves {
        Some(name) => bt_dsl::xml::import(&xml.text, name),
        None => bt_dsl::xml::import_as_recorded(&xml.text),
    };
    input::print_diagnostics(&imported.diagnostics, &xml, args.color.style());
    let mut out = input::Sink::stdout();
    out.text(&imported.text);
    out.close(if imported.has_errors() {
        input::FOUND
    } else {
        input::OK
    })
}
