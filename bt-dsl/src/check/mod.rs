//! Checks of what the resolved structure implies: recursive trees, trees too large once
//! their subtrees are in place, unreachable children, unused leaves and tree parameters,
//! lifetimes the generated code does not declare, and naming style.

mod cycles;
mod lifetimes;
mod params;
mod reachability;
mod size;
mod style;
mod vars;

use crate::ast::File;
use crate::diagnostic::Diagnostic;
use crate::ir::Program;
use crate::resolve::Resolved;

pub use lifetimes::names_lifetime;
pub use reachability::{Statuses, statuses};

/// Runs every check, reporting into `diagnostics`.
pub fn check(file: &File, resolved: &Resolved, diagnostics: &mut Vec<Diagnostic>) {
    let _ = file;
    let program = &resolved.program;
    // Uses that failed to resolve are missing from the program, so the warnings that
    // depend on seeing every use wait until the errors are fixed.
    let complete = !diagnostics.iter().any(Diagnostic::is_error);
    lifetimes::check(program, diagnostics);
    let recursive = cycles::check(program, diagnostics);
    size::check(program, &recursive, diagnostics);
    if complete {
        reachability::check(program, &recursive, diagnostics);
    }
    style::check(program, complete, diagnostics);
    if complete {
        params::check(program, diagnostics);
        vars::check(program, diagnostics);
    }
}

/// The statuses each tree's root can return, for a checked program (where no tree is
/// recursive), indexed like [`Program::trees`].
pub fn root_statuses(program: &Program) -> Vec<Option<Statuses>> {
    reachability::tree_statuses(program, &vec![false; program.trees.len()])
}
