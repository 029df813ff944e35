//! `btc check`: compile sources and report every diagnostic, without generating code.

use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::Severity;

use crate::input::{self, Sink};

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
    /// The `.bt` files, or `.rs` files: the bodies of their `bt!` calls and the files
    /// their `bt_file!` calls name; `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// How to write diagnostics.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Treat warnings as errors for the exit status.
    #[arg(long)]
    pub deny_warnings: bool,
    #[command(flatten)]
    pub color: input::Color,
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
    let mut out = Sink::stdout();
    let mut err = Sink::stderr();
    let mut totals = Totals::default();
    for path in &args.files {
        let Ok((loaded, unreadable)) = input::load_proved(path) else {
            totals.unreadable += 1;
            continue;
        };
        // A Rust file's `bt_file!` files that could not be read; its other calls count.
        totals.unreadable += unreadable;
        totals.files += 1;
        let mut reporters = input::Reporters::default();
        for (diagnostic, source) in loaded.iter().flat_map(|loaded| &loaded.reports) {
            match diagnostic.severity() {
                Severity::Error => totals.errors += 1,
                Severity::Warning => totals.warnings += 1,
            }
            match args.format {
                Format::Human => err.text(&reporters.human(diagnostic, source, style)),
                Format::Json => out.line(&reporters.of(source).render_json(diagnostic)),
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
    out.close(code)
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
