//! The `bt!` and `bt_file!` macros: a shim over `bt-dsl`, which does the work.
//!
//! Both compile their source with [`bt_dsl::compile`] and generate code with
//! [`bt_dsl::codegen::generate`]. Errors become `compile_error!`s at the tokens they are
//! about, next to a skeleton of the items so that the code using them still
//! type-checks. Warnings are not reported by the macros: `btc check` shows them.
//!
//! The runtime's `bt!` and `bt_file!` call these with their own `$crate` and a `;` before
//! the input, and the generated code reaches the runtime through that path.
#![warn(missing_docs)]

mod spans;

use std::path::PathBuf;

use bt_dsl::Diagnostic;
use bt_dsl::codegen::{self, CallSite, SpanMap};
use bt_dsl::report::render_plain;
use proc_macro2::{Span, TokenStream, TokenTree};
use quote::{quote, quote_spanned};

use spans::Rendered;

/// Compiles behavior trees written inline: a leaves block and trees, in the language's
/// syntax, become a trait and one struct per tree.
///
/// ```ignore
/// bt_runtime::bt! {
///     leaves Door { condition open  action push }
///     tree Enter { fallback { open push } }
/// }
/// ```
#[proc_macro]
pub fn bt(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let (runtime, input) = runtime_path(input.into());
    let rendered = Rendered::new(input);
    let errors = |diagnostics: &[Diagnostic]| {
        diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| {
                let (first, last) = rendered.ends(&d.span());
                compile_error(&inline_message(d, &rendered), first, last)
            })
            .collect::<TokenStream>()
    };
    codegen::with_runtime(runtime, || expand(&rendered.text, &rendered, errors)).into()
}

/// Compiles behavior trees from a file, given relative to the calling crate's
/// `CARGO_MANIFEST_DIR`; the crate is rebuilt when the file changes.
///
/// ```ignore
/// bt_runtime::bt_file!("trees/pick_and_place.bt");
/// ```
#[proc_macro]
pub fn bt_file(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let (runtime, input) = runtime_path(input.into());
    let literal = match syn::parse2::<syn::LitStr>(input) {
        Ok(literal) => literal,
        Err(error) => return error.to_compile_error().into(),
    };
    let span = literal.span();
    let relative = literal.value();
    let path =
        PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default()).join(&relative);
    let source = match std::fs::read_to_string(&path) {
        Ok(source) => source,
        Err(error) => {
            let message = format!("cannot read `{}`: {error}", path.display());
            return compile_error(&message, span, span).into();
        }
    };
    let tracked = path.to_string_lossy().into_owned();
    let errors = |diagnostics: &[Diagnostic]| {
        diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| compile_error(&render_plain(d, &relative, &source), span, span))
            .collect::<TokenStream>()
    };
    let code = codegen::with_runtime(runtime, || expand(&source, &CallSite, errors));
    quote! {
        const _: &::core::primitive::str = ::core::include_str!(#tracked);
        #code
    }
    .into()
}

/// The runtime's path before the first top-level `;` of `input` (the runtime's macros
/// put their `$crate` there), and the rest; `::bt_runtime` when there is no `;`, which
/// the language itself never has outside brackets.
fn runtime_path(input: TokenStream) -> (TokenStream, TokenStream) {
    let tokens: Vec<TokenTree> = input.into_iter().collect();
    let semicolon = tokens
        .iter()
        .position(|token| matches!(token, TokenTree::Punct(p) if p.as_char() == ';'));
    match semicolon {
        Some(at) => (
            tokens[..at].iter().cloned().collect(),
            tokens[at + 1..].iter().cloned().collect(),
        ),
        None => (quote! { ::bt_runtime }, tokens.into_iter().collect()),
    }
}

/// Compiles `source`: the generated code, or the errors and a skeleton.
fn expand(
    source: &str,
    spans: &dyn SpanMap,
    errors: impl Fn(&[Diagnostic]) -> TokenStream,
) -> TokenStream {
    let compilation = bt_dsl::compile(source);
    match compilation.program {
        Some(program) if !compilation.has_errors() => codegen::generate(&program, source, spans),
        _ => {
            let (file, _) = bt_dsl::parse::parse(source, bt_dsl::MAX_DEPTH);
            let errors = errors(&compilation.diagnostics);
            let skeleton = codegen::skeleton(&file, spans);
            quote! { #errors #skeleton }
        }
    }
}

/// `message [E0101]` (rustc puts `error: ` before it), the help line, and the secondary
/// labels with their place.
fn inline_message(diagnostic: &Diagnostic, rendered: &Rendered) -> String {
    let mut message = format!("{} [{}]", diagnostic.message, diagnostic.code);
    if let Some(help) = &diagnostic.help {
        message.push_str(&format!("\n= help: {help}"));
    }
    for label in diagnostic.labels.iter().skip(1) {
        let (span, _) = rendered.ends(&label.span);
        let place = span.unwrap();
        message.push_str(&format!(
            "\n= note: {} (line {}, column {})",
            label.message,
            place.line(),
            place.column()
        ));
    }
    message
}

/// `::core::compile_error!{"message"}` spanning from `first` to `last`: rustc joins the
/// spans of the macro's path and of its braces, which is how one error underlines
/// several tokens on stable Rust.
fn compile_error(message: &str, first: Span, last: Span) -> TokenStream {
    let path = quote_spanned! {first=> ::core::compile_error! };
    let body = quote_spanned! {last=> { #message } };
    quote! { #path #body }
}
