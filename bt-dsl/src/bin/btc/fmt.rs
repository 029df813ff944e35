//! `btc fmt`: rewrites `.bt` files in the canonical layout.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bt_dsl::report::Style;

use crate::input;

/// The arguments of `btc fmt`.
#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Rewrite nothing: name the files that would change, and exit 1 if any would.
    #[arg(long)]
    pub check: bool,
    /// The `.bt` files; `-` reads standard input and writes standard output.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc fmt`: 0 when every file is (or now is) formatted; 1 when a file has syntax
/// errors or, with `--check`, would change; 2 when a file cannot be read or written,
/// which wins over 1.
pub fn main(args: FmtArgs) -> ExitCode {
    let style = args.color.style();
    let mut code = input::OK;
    for path in &args.files {
        code = code.max(one(path, args.check, style));
    }
    input::exit(code)
}

/// Formats the file at `path`, or checks it; the exit code for it.
fn one(path: &Path, check: bool, style: Style) -> u8 {
    let source = match input::open(path) {
        Ok(source) => source,
        Err(failure) => return failure.code(),
    };
    let formatted = match bt_dsl::format::format(&source.text) {
        Ok(formatted) => formatted,
        Err(diagnostics) => {
            input::print_diagnostics(&diagnostics, &source, style);
            return input::FOUND;
        }
    };
    if check {
        if formatted != source.text {
            println!("{}", source.name);
            return input::FOUND;
        }
        return input::OK;
    }
    let written = if input::is_stdin(path) {
        std::io::stdout().write_all(formatted.as_bytes())
    } else if formatted == source.text {
        Ok(())
    } else {
        std::fs::write(path, formatted)
    };
    match written {
        Ok(()) => input::OK,
        Err(error) => {
            let name = if input::is_stdin(path) {
                "<stdout>"
            } else {
                &source.name
            };
            eprintln!("btc: cannot write `{name}`: {}", input::describe(&error));
            input::TROUBLE
        }
    }
}
