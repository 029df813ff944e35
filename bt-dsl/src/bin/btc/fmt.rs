//! `btc fmt`: rewrites `.bt` files in the canonical layout.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bt_dsl::report::Style;

use crate::input::{self, Sink};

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
/// errors or, with `--check`, would change; 2 when a file cannot be read or written
/// (standard output too), which wins over 1.
pub fn main(args: FmtArgs) -> ExitCode {
    let style = args.color.style();
    let mut out = Sink::stdout();
    let mut code = input::OK;
    for path in &args.files {
        code = code.max(one(path, args.check, style, &mut out));
    }
    out.close(code)
}

/// Formats the file at `path`, or checks it, writing on `out` what goes to standard
/// output; the exit code for it.
fn one(path: &Path, check: bool, style: Style, out: &mut Sink<std::io::Stdout>) -> u8 {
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
            out.line(&source.name);
            return input::FOUND;
        }
        return input::OK;
    }
    if input::is_stdin(path) {
        out.text(&formatted);
        return input::OK;
    }
    if formatted == source.text {
        return input::OK;
    }
    match std::fs::write(path, formatted) {
        Ok(()) => input::OK,
        Err(error) => {
            Sink::stderr().line(&format!(
                "btc: cannot write `{}`: {}",
                source.name,
                input::describe(&error)
            ));
            input::TROUBLE
        }
    }
}
