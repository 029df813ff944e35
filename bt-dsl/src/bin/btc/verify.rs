//! `btc verify`: proves or refutes the `assert` items of a source (LANGUAGE.md §6).
//!
//! Exit codes: 0 when every property holds, 1 when one is refuted (or the source has
//! errors), 2 for usage, a file that cannot be read, or an exploration past its limits
//! (a property whose own check goes past its limits is reported as undecided, the
//! others are still decided, and the exit is 2 unless one is refuted).

use std::path::PathBuf;
use std::process::ExitCode;

use bt_dsl::explore::Limits;
use bt_dsl::explore::verify::{self, Report};

use crate::input;

/// The formats `btc verify` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum VerifyFormat {
    /// One block of lines per tree.
    Text,
    /// One JSON object per tree, one per line.
    Json,
}

/// The arguments of `btc verify`.
#[derive(Debug, clap::Args)]
pub struct VerifyArgs {
    /// The `.bt` file; `-` reads standard input.
    pub file: PathBuf,
    /// The tree to verify; without it, every tree that an `assert` item names (every
    /// tree when there is none).
    #[arg(long, value_name = "NAME")]
    pub tree: Option<String>,
    /// The output format.
    #[arg(long, value_enum, default_value_t = VerifyFormat::Text)]
    pub format: VerifyFormat,
    #[command(flatten)]
    pub color: input::Color,
}

/// Runs `btc verify`.
pub fn main(args: VerifyArgs) -> ExitCode {
    let style = args.color.style();
    let compiled = match input::compile_tree(&args.file, style, args.tree.as_deref()) {
        Ok(compiled) => compiled,
        Err(failure) => return failure.into(),
    };
    let (source, program) = (&compiled.source, &compiled.program);
    let trees = match &args.tree {
        Some(_) => match crate::run::pick_tree(program, args.tree.as_deref(), &source.name) {
            Ok(tree) => vec![tree],
            Err(message) => {
                input::Sink::stderr().line(&format!("error: {message}"));
                return input::exit(input::TROUBLE);
            }
        },
        None => {
            let mut asserted: Vec<usize> = program.asserts.iter().map(|a| a.tree).collect();
            asserted.sort_unstable();
            asserted.dedup();
            if asserted.is_empty() {
                (0..program.trees.len()).collect()
            } else {
                asserted
            }
        }
    };
    let mut out = input::Sink::stdout();
    let mut refuted = false;
    // A use never ticked in a subtree is never ticked in the trees that use it either:
    // one warning, for the first tree verified, not one per tree.
    let mut warned = std::collections::HashSet::new();
    let mut undecided = false;
    for tree in trees {
        let report = match verify::verify(program, tree, Limits::default()) {
            Ok(report) => report,
            Err(error) => {
                input::Sink::stderr().line(&format!("error: {error}"));
                return input::exit(input::TROUBLE);
            }
        };
        let mut warnings = report.unreachable_warnings();
        warnings.retain(|warning| warned.insert(warning.span()));
        compiled.print_diagnostics(&warnings, style);
        refuted |= report.verdicts.iter().any(|v| v.counterexample.is_some());
        undecided |= report.verdicts.iter().any(|v| v.undecided.is_some());
        match args.format {
            VerifyFormat::Json => out.line(&report.to_json()),
            VerifyFormat::Text => out.text(&text(&report, &source.name)),
        }
    }
    out.close(if refuted {
        input::FOUND
    } else if undecided {
        input::TROUBLE
    } else {
        input::OK
    })
}

/// The report as lines: the tree's counts, then one line per property, and for a
/// refuted one its counterexample and the command that replays it.
fn text(report: &Report<'_>, file: &str) -> String {
    let exploration = &report.exploration;
    let name = exploration.tree_name();
    let results: Vec<String> = exploration
        .root_results()
        .iter()
        .map(ToString::to_string)
        .collect();
    let mut out = format!(
        "tree {name}: {}; the root can return {}\n",
        bt_dsl::explore::counted(exploration.states.len(), "state"),
        results.join(", ")
    );
    for (text, _) in report.unreachable() {
        out.push_str(&format!("  never ticked: {text}\n"));
    }
    for verdict in &report.verdicts {
        if let Some(error) = &verdict.undecided {
            out.push_str(&format!(
                "  UNDECIDED {}\n           {error}\n",
                verdict.property
            ));
            continue;
        }
        let Some(counterexample) = &verdict.counterexample else {
            out.push_str(&format!("  holds    {}\n", verdict.property));
            continue;
        };
        out.push_str(&format!("  REFUTED  {}\n", verdict.property));
        let ticks = counterexample.ticks.len();
        for (i, tick) in counterexample.ticks.iter().enumerate() {
            let results: Vec<String> = tick
                .iter()
                .map(|&lit| exploration.result_text(lit))
                .collect();
            let world = counterexample.worlds.as_ref().map(|worlds| {
                let values: Vec<String> = worlds[i]
                    .iter()
                    .map(|(c, v)| if *v { c.clone() } else { format!("¬{c}") })
                    .collect();
                format!(" [world: {}]", values.join(", "))
            });
            out.push_str(&format!(
                "           tick {}{}: {}\n",
                i + 1,
                world.unwrap_or_default(),
                results.join(", ")
            ));
        }
        if !counterexample.realisable {
            out.push_str(
                "           note: no clock gives these deadlines in this order: \
                 the counterexample holds for the abstraction of time only\n",
            );
        }
        out.push_str(&format!(
            "           replay: btc run {file} --tree {name} --ticks {ticks} --script S.json, with S.json:\n           {}\n",
            counterexample.script_json()
        ));
    }
    out
}
