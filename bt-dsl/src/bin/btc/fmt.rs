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
    /// The `.bt` files; `-` reads standard input and writes standard output. With
    /// `--check`, also `.rs` files: the bodies of their `bt!` calls are checked.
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
    if input::is_rust(path) {
        return rust(path, check, style, out);
    }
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

/// `fmt --check` on a Rust file: names `file:line` for each `bt!` call whose body is not
/// in the canonical layout, indented as a whole. Rust files are not rewritten: the
/// layout of the code around a call is rustfmt's business.
fn rust(path: &Path, check: bool, style: Style, out: &mut Sink<std::io::Stdout>) -> u8 {
    if !check {
        Sink::stderr().line(&format!(
            "btc: `{}`: fmt rewrites `.bt` files only; `fmt --check` checks the `bt!` calls of a Rust file",
            input::name(path)
        ));
        return input::TROUBLE;
    }
    let (units, mut code) = match input::units(path) {
        Ok(input::Units {
            units,
            unreadable: 0,
        }) => (units, input::OK),
        Ok(input::Units { units, .. }) => (units, input::TROUBLE),
        Err(failure) => return failure.code(),
    };
    // A `bt_file!`'s file is checked as a `.bt` file is.
    for unit in units {
        let shown = input::Source {
            name: unit.name.clone(),
            text: unit.shown.clone(),
        };
        let body = match unit.line {
            Some(_) => dedent(&unit.text),
            None => unit.text.clone(),
        };
        match bt_dsl::format::format(&unit.text) {
            Ok(formatted) if formatted == body => {}
            Ok(_) => {
                match unit.line {
                    Some(line) => out.line(&format!("{}:{line}", unit.name)),
                    None => out.line(&unit.name),
                }
                code = code.max(input::FOUND);
            }
            Err(diagnostics) => {
                input::print_diagnostics(&diagnostics, &shown, style);
                code = code.max(input::FOUND);
            }
        }
    }
    code
}

/// `text` without its leading and trailing blank lines, without the indentation its
/// lines share, and with a final line break, lines ending as the text's first does: how
/// a formatted body reads once the call around it is taken away.
fn dedent(text: &str) -> String {
    let lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    let first = lines
        .iter()
        .position(|l| !l.is_empty())
        .unwrap_or(lines.len());
    let last = lines
        .iter()
        .rposition(|l| !l.is_empty())
        .map_or(first, |l| l + 1);
    let lines = &lines[first..last.max(first)];
    let indent = lines
        .iter()
        .filter(|l| !l.is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    let ending = bt_dsl::format::line_ending(text);
    let mut body = String::new();
    for line in lines {
        body.push_str(line.get(indent..).unwrap_or(""));
        body.push_str(ending);
    }
    body
}
