//! The `bt!` and `bt_file!` macros: a shim over `bt-dsl`, which does the work.
//!
//! Both compile their source, with the files it imports, with
//! [`bt_dsl::sources::compile_file`] and generate code with
//! [`bt_dsl::codegen::generate`]. Errors become `compile_error!`s at the tokens they are
//! about, next to a skeleton of the items so that the code using them still
//! type-checks. Warnings become rustc warnings at their tokens (see [`warning`]).
//! Every file read is `include_str!`ed, so that cargo rebuilds when one changes.
//!
//! The runtime's `bt!` and `bt_file!` call these with their own `$crate` and a `;` before
//! the input, and the generated code reaches the runtime through that path.
#![warn(missing_docs)]

mod spans;

use std::path::PathBuf;

use bt_dsl::codegen::{self, SpanMap};
use bt_dsl::report::render_plain;
use bt_dsl::sources::{self, FileSystem, Imported, Sources};
use bt_dsl::{Compilation, Diagnostic};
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
    // Imports are relative to the crate's manifest directory, as `bt_file!` paths are:
    // the macro's input is a file there with no name of its own.
    let root = manifest_dir().join("bt!");
    let (compilation, sources) =
        sources::compile_file("bt!", &root, &rendered.text, &mut FileSystem);
    let report = |d: &Diagnostic| {
        let (first, last) = rendered.ends(&sources.root_span(&d.span()));
        let (file, local) = sources.localize(d);
        let message = match file {
            0 => inline_message(d, &rendered),
            _ => render_plain(&local, &sources.files[file].name, sources.file_text(file)),
        };
        (message, first, last)
    };
    let spans = Imported {
        root: &rendered,
        sources: &sources,
    };
    codegen::with_runtime(runtime, || expand(compilation, &sources, &spans, report)).into()
}

fn manifest_dir() -> PathBuf {
    PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default())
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
    let path = manifest_dir().join(&relative);
    let source = match std::fs::read_to_string(&path) {
        Ok(source) => source,
        Err(error) => {
            let message = format!("cannot read `{}`: {error}", path.display());
            return compile_error(&message, span, span).into();
        }
    };
    let (compilation, sources) = sources::compile_file(&relative, &path, &source, &mut FileSystem);
    let report = |d: &Diagnostic| {
        let (file, local) = sources.localize(d);
        let name = &sources.files[file].name;
        (
            render_plain(&local, name, sources.file_text(file)),
            span,
            span,
        )
    };
    let spans = InFile(&sources);
    codegen::with_runtime(runtime, || expand(compilation, &sources, &spans, report)).into()
}

/// The spans of a `bt_file!` program, every one the path's: each node's line and column,
/// and each argument's place, are those in its own file.
struct InFile<'a>(&'a Sources);

impl SpanMap for InFile<'_> {
    fn span(&self, range: &bt_dsl::ast::Span) -> Span {
        self.0.span(range)
    }

    fn line_col(&self, lines: &codegen::LineIndex<'_>, offset: usize) -> (usize, usize) {
        SpanMap::line_col(self.0, lines, offset)
    }

    fn elsewhere(&self, offset: usize) -> Option<String> {
        Some(self.0.place(offset))
    }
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

/// The generated code of `compilation` once its `assert` items are proved, or its errors
/// (a refuted property among them, at the property) and a skeleton; its warnings; after
/// it, an `include_str!` of every file imported, so that cargo rebuilds when one changes.
/// `report` gives a diagnostic's message and the spans of its first and last tokens.
fn expand(
    compilation: Compilation,
    sources: &Sources,
    spans: &dyn SpanMap,
    report: impl Fn(&Diagnostic) -> (String, Span, Span),
) -> TokenStream {
    let compilation = bt_dsl::with_proofs(compilation);
    let source = &sources.text;
    let warnings: TokenStream = compilation
        .diagnostics
        .iter()
        .filter(|d| !d.is_error())
        .map(|d| {
            let (message, first, _) = report(d);
            warning(d.code.as_str(), &message, first)
        })
        .collect();
    let code = match compilation.program {
        Some(program) if !compilation.has_errors() => codegen::generate(&program, source, spans),
        _ => {
            let (file, _) = bt_dsl::parse::parse(source, bt_dsl::MAX_DEPTH);
            let errors: TokenStream = compilation
                .diagnostics
                .iter()
                .filter(|d| d.is_error())
                .map(|d| {
                    let (message, first, last) = report(d);
                    compile_error(&message, first, last)
                })
                .collect();
            let skeleton = codegen::skeleton(&file, spans);
            quote! { #errors #skeleton }
        }
    };
    // The root of `bt!` is the macro's input, not a file: only files are tracked.
    let tracked = sources
        .files
        .iter()
        .filter(|file| file.imported_at.is_some() || file.path.is_file())
        .map(|file| file.path.to_string_lossy().into_owned());
    quote! {
        #(const _: &::core::primitive::str = ::core::include_str!(#tracked);)*
        #warnings
        #code
    }
}

/// A warning of the checker as a rustc warning: the use, at `at`, of a
/// constant deprecated with the message as its note, the one way a proc macro has to
/// warn on stable Rust. rustc prints ``use of deprecated constant `_::W0201`:
/// message [W0201]`` at the token; `#[allow(deprecated)]` on the module or function
/// around the macro call silences it (rustc ignores lint attributes on the call itself).
fn warning(code: &str, message: &str, at: Span) -> TokenStream {
    let name = proc_macro2::Ident::new(code, at);
    let def = proc_macro2::Ident::new(code, Span::call_site());
    quote! {
        const _: () = {
            #[deprecated(note = #message)]
            #[allow(non_upper_case_globals)]
            const #def: () = ();
            let _ = #name;
        };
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
