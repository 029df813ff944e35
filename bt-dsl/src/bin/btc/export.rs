//! `btc export`: a `.bt` file to BehaviorTree.CPP 4 XML.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::input;

/// The arguments of `btc export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The `.bt` file, or a `.rs` file with `bt!` calls; `-` reads standard input.
    pub file: PathBuf,
    /// Write BehaviorTree.CPP 4 XML (the only format so far).
    #[arg(long, required = true)]
    pub xml: bool,
    /// The tree to execute; by default the tree no other tree uses (else the `pub` one).
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc export`: the XML on stdout, diagnostics on stderr (with a warning for each
/// node whose meaning differs in BehaviorTree.CPP); exit 1 when the file has errors or
/// an argument XML cannot hold (E0309, nothing written), 2 when it cannot be read or
/// has no such tree.
pub fn main(args: ExportArgs) -> ExitCode {
    let style = args.color.style();
    let compiled = match input::compile_tree(&args.file, style, args.tree.as_deref()) {
        Ok(compiled) => compiled,
        Err(failure) => return failure.into(),
    };
    let program = &compiled.program;
    let unwritable = bt_dsl::xml::unwritable(program);
    if !unwritable.is_empty() {
        compiled.print_diagnostics(&unwritable, style);
        return input::exit(input::FOUND);
    }
    let xml = bt_dsl::xml::export(program, &compiled.source.text, args.tree.as_deref());
    if xml.is_ok() {
        compiled.print_diagnostics(&bt_dsl::xml::differences(program), style);
    }
    input::finish(xml)
}
