//! `btc run`: a dry run of a tree against scripted leaves.
//!
//! Exit codes: 0 when the run happened, 1 when the source has errors, 2 for usage
//! errors, files that cannot be read, trees that cannot be chosen, and scripts that do
//! not fit the tree.

use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::interpret::{Interpreter, NodeStatuses, ScriptError, ScriptedLeaves, Ticks, Trace};
use bt_dsl::ir::Program;

use crate::input;

/// How many ticks a run lasts at most when `--ticks` does not say.
const DEFAULT_MAX_TICKS: usize = 100;

/// The arguments of `btc run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The `.bt` file; `-` reads standard input.
    pub file: PathBuf,
    /// The tree to run; by default the tree no other tree uses (else the `pub` one).
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    /// The JSON script: for each leaf, the statuses it returns tick by tick; `-` reads
    /// standard input.
    #[arg(long, value_name = "SCRIPT.json")]
    pub script: PathBuf,
    /// Run exactly K ticks (with --until-done: stop earlier when the tree finishes).
    /// Without it the run stops when the tree finishes, after at most 100 ticks.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    pub ticks: Option<u32>,
    /// Stop after the tick in which the root returns Success or Failure.
    #[arg(long)]
    pub until_done: bool,
    /// Print one JSON object per tick instead of the tree-shaped trace.
    #[arg(long)]
    pub json: bool,
    /// Also write the run as a trace-viewer page (as `btc view` does).
    #[arg(long, value_name = "VIEW.html")]
    pub html: Option<PathBuf>,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc run`.
pub fn main(args: RunArgs) -> ExitCode {
    match run(&args) {
        Ok(code) => code,
        Err(Failure::Reported(failure)) => failure.into(),
        Err(Failure::Usage(message)) => {
            eprintln!("error: {message}");
            input::exit(input::TROUBLE)
        }
    }
}

/// Why a run did not happen.
enum Failure {
    /// The source has errors, or a file cannot be read; this has been printed.
    Reported(input::Failure),
    /// Anything else, with the message to print.
    Usage(String),
}

impl From<input::Failure> for Failure {
    fn from(failure: input::Failure) -> Self {
        Failure::Reported(failure)
    }
}

fn run(args: &RunArgs) -> Result<ExitCode, Failure> {
    if input::is_stdin(&args.file) && input::is_stdin(&args.script) {
        return Err(Failure::Usage(
            "FILE and --script cannot both be `-` (standard input)".to_owned(),
        ));
    }
    let input::Compiled {
        source, program, ..
    } = input::compile_tree(&args.file, args.color.style(), args.tree.as_deref())?;
    let tree = pick_tree(&program, args.tree.as_deref(), &source.name).map_err(Failure::Usage)?;

    let script_file = input::open(&args.script)?;
    let script_errors = |errors: Vec<ScriptError>| {
        let lines: Vec<String> = errors
            .iter()
            .map(|error| located(&script_file.name, error))
            .collect();
        Failure::Usage(lines.join("\nerror: "))
    };
    let mut leaves =
        ScriptedLeaves::from_json(&program, tree, &script_file.text).map_err(script_errors)?;

    let ticks = match (args.ticks, args.until_done) {
        (Some(k), false) => Ticks::Exactly(k as usize),
        (Some(k), true) => Ticks::UntilDone { max: k as usize },
        (None, _) => Ticks::UntilDone {
            max: DEFAULT_MAX_TICKS,
        },
    };
    let tree_name = &program.trees[tree].name.name;
    let mut interpreter = Interpreter::new(&program, tree);
    let mut observers = (Trace::new(&program), NodeStatuses::new(&program, tree));
    let mut out = input::Sink::stdout();
    let mut last = None;
    let mut records = Vec::new();
    for tick in 1..=ticks.limit() {
        observers.0.clear();
        let status = interpreter.tick_with(&mut leaves, &mut observers);
        let mut record = leaves.take_record(tick, status);
        record.nodes = Some(observers.1.take());
        record.written = interpreter.take_written();
        let trace = &observers.0;
        if args.json {
            out.line(&record.to_json());
        } else {
            out.line(&format!(
                "tick {tick}: {tree_name} → {}\n{}",
                status.letter(),
                trace.render(2)
            ));
        }
        if args.html.is_some() {
            records.push(serde_json::from_str(&record.to_json()).expect("records are JSON"));
        } else if out.failed() {
            // The output is lost (`btc run ... | head`, a full disk): running on is pointless.
            return Ok(out.close(input::OK));
        }
        last = Some(status);
        if ticks.stops_after(status) {
            break;
        }
    }
    if let (Ticks::UntilDone { max }, Some(status)) = (ticks, last)
        && !status.is_finished()
    {
        eprintln!("note: `{tree_name}` was still Running after {max} ticks");
    }
    let code = match &args.html {
        Some(path) => crate::view::write(&program, tree, &source, &records, path),
        None => input::OK,
    };
    Ok(out.close(code))
}

/// The tree to run, by the rule every command follows ([`bt_dsl::select`]); the error
/// names the file and says why no tree could be chosen.
pub fn pick_tree(program: &Program, wanted: Option<&str>, file: &str) -> Result<usize, String> {
    bt_dsl::select::main_tree(program, wanted).map_err(|error| format!("{file}: {error}"))
}

/// `file:line:column: message`, or `file: message` for an error without a position.
fn located(file: &str, error: &ScriptError) -> String {
    match error.at {
        Some((line, column)) => format!("{file}:{line}:{column}: {}", error.message),
        None => format!("{file}: {}", error.message),
    }
}
