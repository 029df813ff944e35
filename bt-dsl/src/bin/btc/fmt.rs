//! `btc fmt`: rewrites `.bt` files in the canonical layout.

use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bt_dsl::report::{self, Style};

/// The arguments of `btc fmt`.
#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Rewrite nothing: name the files that would change, and exit 1 if any would.
    #[arg(long)]
    pub check: bool,
    /// The `.bt` files; `-` reads standard input and writes standard output.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// Runs `btc fmt`: 0 when every file is (or now is) formatted, 1 otherwise.
pub fn main(args: FmtArgs) -> ExitCode {
    let mut ok = true;
    for path in &args.files {
        ok &= one(path, args.check);
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn one(path: &Path, check: bool) -> bool {
    let stdin = path == Path::new("-");
    let name = if stdin {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    };
    let mut source = String::new();
    let read = if stdin {
        std::io::stdin().read_to_string(&mut source).map(drop)
    } else {
        std::fs::read_to_string(path).map(|text| source = text)
    };
    if let Err(error) = read {
        eprintln!("error: cannot read {name}: {error}");
        return false;
    }
    let formatted = match bt_dsl::format::format(&source) {
        Ok(formatted) => formatted,
        Err(diagnostics) => {
            print_diagnostics(&diagnostics, &name, &source);
            return false;
        }
    };
    if check {
        if formatted != source {
            println!("{name}");
            return false;
        }
        return true;
    }
    if stdin {
        return std::io::stdout().write_all(formatted.as_bytes()).is_ok();
    }
    if formatted == source {
        return true;
    }
    match std::fs::write(path, formatted) {
        Ok(()) => true,
        Err(error) => {
            eprintln!("error: cannot write {name}: {error}");
            false
        }
    }
}

/// Writes `diagnostics` to standard error, in colour only on a terminal without `NO_COLOR`.
pub fn print_diagnostics(diagnostics: &[bt_dsl::Diagnostic], name: &str, source: &str) {
    let plain = !std::io::stderr().is_terminal() || std::env::var_os("NO_COLOR").is_some();
    let style = if plain { Style::Plain } else { Style::Color };
    for diagnostic in diagnostics {
        eprint!("{}", report::render(diagnostic, name, source, style));
    }
}
