//! Code generation: a checked program to Rust tokens.

use proc_macro2::{Span, TokenStream};

use crate::ast;
use crate::ir::Program;

/// Where generated tokens get their spans: the macro maps byte ranges of its input back
/// to the tokens they came from; elsewhere every token gets [`Span::call_site`].
pub trait SpanMap {
    /// The span for the source bytes `range`.
    fn span(&self, range: &ast::Span) -> Span;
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
    let _ = (program, source, spans);
    TokenStream::new()
}

/// The generated code for `program`, formatted as Rust source (what `btc emit` prints).
pub fn emit(program: &Program, source: &str) -> String {
    let tokens = generate(program, source, &CallSite);
    match syn::parse2::<syn::File>(tokens.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => tokens.to_string(),
    }
}
