//! Code generation: a checked program to Rust tokens.
//!
//! The leaves block becomes a trait (module `leaves`), each tree a struct whose
//! `tick_with` is straight-line code (module `tree`) over a state laid out in module
//! `layout`, with a static node table for observers (module `info`). When a source has
//! errors, [`skeleton`] gives the same items with no behaviour, so code around a `bt!`
//! call keeps type-checking.

mod data;
pub(crate) mod docs;
mod info;
mod layout;
mod leaves;
mod scripted;
mod skeleton;
mod tokens;
mod tree;

use proc_macro2::{Span, TokenStream};
use quote::quote;

use crate::ast;
use crate::ir::Program;

pub use crate::report::LineIndex;
pub use skeleton::skeleton;
pub use tokens::with_runtime;

/// Where generated tokens get their spans: the macro maps byte ranges of its input back
/// to the tokens they came from; elsewhere every token gets [`Span::call_site`].
pub trait SpanMap {
    /// The span for the source bytes `range`.
    fn span(&self, range: &ast::Span) -> Span;

    /// The 1-based line and column (in characters) of byte `offset` of the source in the
    /// file the user wrote: by default found in `lines`, the source's line index; the
    /// macro asks the compiler, since its source is rebuilt from tokens.
    fn line_col(&self, lines: &LineIndex<'_>, offset: usize) -> (usize, usize) {
        lines.line_col(offset)
    }

    /// Where byte `offset` of the source is, as `file:line:column`, when the span that
    /// [`SpanMap::span`] gives it is not there: a `bt_file!` file, a file imported into
    /// `bt!`. rustc quotes only the `.rs` line of a span, so an error that rustc itself
    /// finds (an argument of the wrong type) names this place in a generated helper
    /// instead. `None`, the default, where the span points at the source itself.
    fn elsewhere(&self, offset: usize) -> Option<String> {
        let _ = offset;
        None
    }
}

/// The [`SpanMap`] that gives every token the call-site span.
#[derive(Debug, Clone, Copy, Default)]
pub struct CallSite;

impl SpanMap for CallSite {
    fn span(&self, _range: &ast::Span) -> Span {
        Span::call_site()
    }
}

/// Generates the trait for the leaves and one struct per tree.
pub fn generate(program: &Program, source: &str, spans: &dyn SpanMap) -> TokenStream {
    let docs = docs::Docs::new(source);
    let trees: Vec<&str> = program
        .source_trees()
        .map(|(_, tree)| tree.name.name.as_str())
        .collect();
    let leaves = program.leaves.as_ref().and_then(|block| {
        let mut uses = leaf_uses(program, block.decls.len());
        let sigs: Vec<leaves::LeafSig<'_>> = block
            .decls
            .iter()
            .zip(&mut uses)
            .map(|(decl, uses)| leaves::LeafSig {
                kind: decl.kind,
                name: &decl.name,
                params: decl.params.iter().map(|(name, ty)| (name, ty)).collect(),
                modes: decl.modes.clone(),
                state: decl.state.as_ref(),
                uses: std::mem::take(uses),
            })
            .collect();
        leaves::leaves_trait(
            block.vis.as_ref(),
            &block.name,
            &sigs,
            block.clock.as_ref(),
            &trees,
            Some(&docs),
            spans,
        )
    });
    // A tree with parameters has no struct of its own: its instances do.
    let clock_readers = program.clock_readers();
    let const_new = data::use_const(program);
    let trees = (0..program.trees.len())
        .filter(|&index| !program.trees[index].is_template())
        .map(|index| {
            tree::tree(
                program,
                index,
                &clock_readers,
                &const_new,
                source,
                &docs,
                spans,
            )
        });
    quote! {
        #leaves
        #(#trees)*
    }
}

/// For each of the `count` declared leaves, its uses in the trees that run (instances
/// included), as scripts name them, each once, in the order of first use.
fn leaf_uses(program: &Program, count: usize) -> Vec<Vec<String>> {
    let mut uses = vec![Vec::new(); count];
    let mut seen = std::collections::HashSet::new();
    for index in (0..program.trees.len()).filter(|&i| !program.trees[i].is_template()) {
        for (decl, text) in crate::interpret::leaf_uses(program, index) {
            if seen.insert(text.clone()) {
                uses[decl].push(text);
            }
        }
    }
    uses
}

/// The lints that generated code allows, on the items that hold code.
///
/// - `clippy::manual_range_contains`, `clippy::nonminimal_bool`: "was this node Running"
///   is written as plain comparisons on an element id, which read well in `btc emit`.
/// - `clippy::single_match`: `__bt_halt` has one arm per element that can be halted,
///   even when there is just one.
/// - `clippy::too_many_lines`, `clippy::cognitive_complexity`: `tick_with` is the whole
///   tree, inlined; its length follows the tree's.
pub(crate) fn allowed_lints() -> TokenStream {
    quote! {
        #[allow(
            clippy::manual_range_contains,
            clippy::nonminimal_bool,
            clippy::single_match,
            clippy::too_many_lines,
            clippy::cognitive_complexity
        )]
    }
}

/// The generated code for `program`, formatted as Rust source (what `btc emit` prints).
#[cfg(feature = "cli")]
pub fn emit(program: &Program, source: &str) -> String {
    emit_with(program, source, &CallSite)
}

/// The generated code for `program`, formatted as [`emit`] does, with `spans` telling
/// where each node is written (for a program read from several files, see
/// [`crate::sources::Sources`]).
#[cfg(feature = "cli")]
pub fn emit_with(program: &Program, source: &str, spans: &dyn SpanMap) -> String {
    let tokens = generate(program, source, spans);
    match syn::parse2::<syn::File>(tokens.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => tokens.to_string(),
    }
}
