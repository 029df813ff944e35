//! `btc view`: a self-contained HTML page that steps through a trace of a tree.
//!
//! Exit codes: 0 when the page was written (a trace of another tree too: the page says
//! so, and so does a warning), 1 when the source has errors, 2 for files that cannot be
//! read or written, traces that are not JSON lines, and trees that cannot be chosen.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bt_dsl::ir::Program;

use crate::input;

/// The arguments of `btc view`.
#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    /// The `.bt` file.
    pub file: PathBuf,
    /// The tree the trace is of; may be left out when the file has only one.
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    /// The JSON-lines trace (`btc run --json`, `bt_runtime::trace::JsonLinesTrace`);
    /// `-` reads standard input.
    #[arg(long, value_name = "TRACE.jsonl")]
    pub trace: PathBuf,
    /// Where to write the page.
    #[arg(short, long, value_name = "VIEW.html")]
    pub output: PathBuf,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc view`.
pub fn main(args: ViewArgs) -> ExitCode {
    if input::is_stdin(&args.file) && input::is_stdin(&args.trace) {
        eprintln!("error: FILE and --trace cannot both be `-` (standard input)");
        return input::exit(input::TROUBLE);
    }
    let input::Compiled {
        source, program, ..
    } = match input::compile_tree(&args.file, args.color.style(), args.tree.as_deref()) {
        Ok(compiled) => compiled,
        Err(failure) => return failure.into(),
    };
    let tree = match crate::run::pick_tree(&program, args.tree.as_deref(), &source.name) {
        Ok(tree) => tree,
        Err(message) => {
            eprintln!("error: {message}");
            return input::exit(input::TROUBLE);
        }
    };
    let trace = match input::open(&args.trace) {
        Ok(trace) => trace,
        Err(failure) => return failure.into(),
    };
    let records = match bt_dsl::view::read_trace(&trace.text) {
        Ok(records) => records,
        Err(errors) => {
            for error in errors {
                eprintln!("error: {}:{error}", trace.name);
            }
            return input::exit(input::TROUBLE);
        }
    };
    input::exit(write(&program, tree, &source, &records, &args.output))
}

/// Writes the page for `records` to `output`, warning when the trace is not of the tree;
/// the exit code: [`input::TROUBLE`] when the page cannot be written.
pub fn write(
    program: &Program,
    tree: usize,
    source: &input::Source,
    records: &[serde_json::Value],
    output: &Path,
) -> u8 {
    if let Some(mismatch) = bt_dsl::view::mismatch(program, tree, records) {
        eprintln!("warning: {mismatch}; the page says so");
    }
    let page = bt_dsl::view::page(program, tree, &source.text, &source.name, records);
    match std::fs::write(output, page) {
        Ok(()) => input::OK,
        Err(error) => {
            eprintln!(
                "btc: cannot write `{}`: {}",
                output.display(),
                input::describe(&error)
            );
            input::TROUBLE
        }
    }
}
