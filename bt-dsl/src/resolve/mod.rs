//! Resolution: names to declarations, arguments to parameters, counts validated; the
//! AST becomes the checked [`crate::ir`].

use crate::ast::File;
use crate::diagnostic::Diagnostic;
use crate::ir::Program;

/// What resolution made of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The program, as complete as the errors allow: a node that could not be resolved
    /// is left out of its parent, so later checks still see the rest.
    pub program: Option<Program>,
}

/// Resolves `file`, reporting into `diagnostics`.
pub fn resolve(file: &File, diagnostics: &mut Vec<Diagnostic>) -> Resolved {
    let _ = (file, diagnostics);
    Resolved { program: None }
}
