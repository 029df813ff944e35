//! `btc run`: a dry run of a tree against scripted leaves.

use std::process::ExitCode;

/// The arguments of `btc run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The `.bt` file.
    pub file: std::path::PathBuf,
}

/// Runs `btc run`.
pub fn main(args: RunArgs) -> ExitCode {
    let _ = args;
    ExitCode::from(2)
}
