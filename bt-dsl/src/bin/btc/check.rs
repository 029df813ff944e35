//! `btc check`: compile sources and report every diagnostic, without generating code.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::report::{self, Style};
use bt_dsl::{Diagnostic, Severity};

use crate::input::{self, ColorChoice};

/// The arguments of `btc check`.
///
/// Human reports go to stderr, one graphical report per diagnostic, then a summary
/// line (`2 errors, 1 warning in 3 files`). With `--format json`, stdout gets one JSON
/// object per diagnostic per line (JSON Lines), in file order and, within a file, in
/// source order; stderr still gets the summary and any file that cannot be read.
/// Each object: `file`, `code`, `severity` (`error` or `warning`), `title`, `message`,
/// `labels` (`message`, `primary`, byte offsets `start`/`end`, 1-based `line`/`column`
/// and `end_line`/`end_column`, columns in characters) and `help` (a string or null).
///
/// Exit status: 0 without errors, 1 when a source has errors (or warnings, with
/// `--deny-warnings`), 2 when a file cannot be read (the others are still checked).
#[derive(Debug, clap::Args)]
#[command(after_long_help = AFTER_HELP)]
pub struct CheckArgs {
    /// The `.bt` files; `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// How to write diagnostics.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Treat warnings as errors for the exit status.
    #[arg(long)]
    pub deny_warnings: bool,
    /// When to colour human reports.
    #[arg(long, value_enum, default_value_t = ColorChoice::Auto, value_name = "WHEN")]
    pub color: ColorChoice,
}

const AFTER_HELP: &str = "\
Human reports go to stderr, then a summary line. With --format json, stdout gets one
JSON object per diagnostic per line (file, code, severity, title, message, labels with
byte offsets and 1-based line/column, help); stderr keeps the summary.

Exit status: 0 without errors, 1 when a file has errors (or warnings, with
--deny-warnings), 2 for bad usage or a file that cannot be read.";

/// How diagnostics are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Graphical reports with source snippets, on stderr.
    Human,
    /// One JSON object per diagnostic per line, on stdout.
    Json,
}

/// Totals over all files.
#[derive(Debug, Default)]
struct Totals {
    errors: usize,
    warnings: usize,
    files: usize,
    unreadable: usize,
}

/// Runs `btc check`.
pub fn main(args: CheckArgs) -> ExitCode {
    let style = args.color.style();
    let mut out = Sink::new(std::io::stdout());
    let mut err = Sink::new(std::io::stderr());
    let mut totals = Totals::default();
    for path in &args.files {
        let source = match input::read(path) {
            Ok(source) => source,
            Err(message) => {
                err.line(&message);
                totals.unreadable += 1;
                continue;
            }
        };
        totals.files += 1;
        let compilation = bt_dsl::compile(&source.text);
        for diagnostic in &compilation.diagnostics {
            match diagnostic.severity() {
                Severity::Error => totals.errors += 1,
                Severity::Warning => totals.warnings += 1,
            }
            match args.format {
                Format::Human => err.text(&human(diagnostic, &source, style)),
                Format::Json => {
                    out.line(&report::render_json(diagnostic, &source.name, &source.text))
                }
            }
        }
    }
    err.line(&summary(&totals));
    let code = if totals.unreadable > 0 {
        input::TROUBLE
    } else if totals.errors > 0 || (args.deny_warnings && totals.warnings > 0) {
        input::FOUND
    } else {
        input::OK
    };
    input::exit(code)
}

/// One graphical report, ending in a blank line so that reports stand apart.
pub fn human(diagnostic: &Diagnostic, source: &input::Source, style: Style) -> String {
    let mut text = report::render(diagnostic, &source.name, &source.text, style);
    while text.ends_with('\n') {
        text.pop();
    }
    text.push_str("\n\n");
    text
}

fn summary(totals: &Totals) -> String {
    let mut line = format!(
        "{}, {} in {}",
        input::count(totals.errors, "error"),
        input::count(totals.warnings, "warning"),
        input::count(totals.files, "file"),
    );
    if totals.unreadable > 0 {
        line.push_str(&format!(
            "; {} could not be read",
            input::count(totals.unreadable, "file")
        ));
    }
    line
}

/// A writer that stops writing after the first failure (a closed pipe, as in
/// `btc check --format json | head -1`) instead of panicking as `println!` would.
pub struct Sink<W: Write> {
    writer: W,
    broken: bool,
}

impl<W: Write> Sink<W> {
    /// Wraps `writer`.
    pub fn new(writer: W) -> Self {
        Sink {
            writer,
            broken: false,
        }
    }

    /// Writes `text` as it is.
    pub fn text(&mut self, text: &str) {
        if !self.broken {
            self.broken = self
                .writer
                .write_all(text.as_bytes())
                .and_then(|()| self.writer.flush())
                .is_err();
        }
    }

    /// Writes `text` and a newline.
    pub fn line(&mut self, text: &str) {
        self.text(&format!("{text}\n"));
    }
}
