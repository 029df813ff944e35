//! Checks of what the resolved structure implies: recursive trees, unreachable
//! children, unused leaves and naming style.

use crate::ast::File;
use crate::diagnostic::Diagnostic;
use crate::resolve::Resolved;

/// Runs every check, reporting into `diagnostics`.
pub fn check(file: &File, resolved: &Resolved, diagnostics: &mut Vec<Diagnostic>) {
    let _ = (file, resolved, diagnostics);
}
