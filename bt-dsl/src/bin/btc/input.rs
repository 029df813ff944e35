//! What the commands share: reading sources, choosing colours, exit codes.

use std::io::{IsTerminal, Read};
use std::path::Path;
use std::process::ExitCode;

use bt_dsl::report::Style;

/// No errors (and no warnings, with `--deny-warnings`).
pub const OK: u8 = 0;
/// A source has errors, or warnings with `--deny-warnings`.
pub const FOUND: u8 = 1;
/// Bad usage, or a file that cannot be read.
pub const TROUBLE: u8 = 2;

/// The exit code for `code`.
pub fn exit(code: u8) -> ExitCode {
    ExitCode::from(code)
}

/// One source to compile.
pub struct Source {
    /// The name in reports: the path as given, or `<stdin>`.
    pub name: String,
    /// The text.
    pub text: String,
}

/// Reads `path`, or standard input for `-`. The error is one line that names the file.
pub fn read(path: &Path) -> Result<Source, String> {
    let stdin = path.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    };
    let bytes = if stdin {
        let mut bytes = Vec::new();
        std::io::stdin().read_to_end(&mut bytes).map(|_| bytes)
    } else {
        std::fs::read(path)
    };
    let bytes =
        bytes.map_err(|error| format!("btc: cannot read `{name}`: {}", describe(&error)))?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(Source { name, text }),
        Err(error) => Err(format!(
            "btc: cannot read `{name}`: not UTF-8 text (invalid byte at offset {})",
            error.utf8_error().valid_up_to()
        )),
    }
}

/// `std::io::Error`'s message without the `(os error 2)` tail.
fn describe(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(at) => text[..at].to_owned(),
        None => text,
    }
}

/// When to colour reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    /// Colour when stderr is a terminal and `NO_COLOR` is unset or empty.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

impl ColorChoice {
    /// The style of reports written to stderr.
    pub fn style(self) -> Style {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|value| !value.is_empty());
        match self {
            ColorChoice::Always => Style::Color,
            ColorChoice::Never => Style::Plain,
            ColorChoice::Auto if !no_color && std::io::stderr().is_terminal() => Style::Color,
            ColorChoice::Auto => Style::Plain,
        }
    }
}

/// `n` and the noun, plural when `n` is not 1.
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}
