//! Small builders for generated tokens: the runtime's path, primitive types,
//! identifiers, literals and user text with spans.

use std::cell::RefCell;

use proc_macro2::{Ident, Literal, Span, TokenStream, TokenTree};
use quote::quote;

use super::SpanMap;
use crate::ast;

thread_local! {
    /// The path of the runtime crate for the code being generated; `None` for `::bt_runtime`.
    static RUNTIME: RefCell<Option<TokenStream>> = const { RefCell::new(None) };
}

/// Runs `generate` with `path` as the runtime's path in everything it generates.
///
/// The runtime's `bt!` passes its own `$crate` here, so the generated code works
/// whatever name the user's crate gives the dependency (`bt = { package = "bt-runtime" }`).
/// A scoped setting rather than a parameter, so that every builder of generated code
/// gets the path from [`runtime`] alone; the previous path comes back afterwards, even
/// when `generate` panics.
pub fn with_runtime<R>(path: TokenStream, generate: impl FnOnce() -> R) -> R {
    struct Restore(Option<TokenStream>);
    impl Drop for Restore {
        fn drop(&mut self) {
            RUNTIME.with(|runtime| *runtime.borrow_mut() = self.0.take());
        }
    }
    let _restore = Restore(RUNTIME.with(|runtime| runtime.borrow_mut().replace(path)));
    generate()
}

/// The path of the runtime crate: `::bt_runtime`, or the path set by [`with_runtime`].
/// Every path into the runtime in generated code starts with this.
pub(crate) fn runtime() -> TokenStream {
    RUNTIME.with(|runtime| {
        runtime
            .borrow()
            .clone()
            .unwrap_or_else(|| quote! { ::bt_runtime })
    })
}

/// A primitive type by its full path (`::core::primitive::u8`), so that a user's
/// `struct u8;` or `#![no_implicit_prelude]` beside the generated code changes nothing.
pub(crate) fn primitive(name: &str) -> TokenStream {
    let name = Ident::new(name, Span::call_site());
    quote! { ::core::primitive::#name }
}

/// The identifier `name`, when it is one the generated code can use
/// ([`crate::names::is_rust_identifier`]); `None` otherwise, as for a name in a source
/// with errors that resolution reported.
pub(crate) fn ident(name: &str, span: Span) -> Option<Ident> {
    crate::names::is_rust_identifier(name).then(|| Ident::new(name, span))
}

/// The identifier of a name in a checked program: resolution reported every name that
/// is not a Rust identifier, and a program with errors is never generated.
pub(crate) fn checked_ident(name: &str, span: Span) -> Ident {
    ident(name, span).expect("resolution rejects names that are not Rust identifiers")
}

/// An internal identifier such as `__bt_r0`.
pub(crate) fn internal(prefix: &str, index: impl std::fmt::Display) -> Ident {
    Ident::new(&format!("{prefix}{index}"), Span::call_site())
}

/// An unsuffixed integer literal, so its type comes from where it is used.
pub(crate) fn int(value: impl Into<u64>) -> Literal {
    Literal::u64_unsuffixed(value.into())
}

/// The user's text written at `range` (an argument, a type), as tokens. The first token
/// gets the span of the range's start and the others the span of its end, so rustc
/// underlines the whole range when it reports an error there (as `syn::Error` does).
/// `None` when the text is not Rust tokens.
pub(crate) fn user_text(text: &str, range: &ast::Span, spans: &dyn SpanMap) -> Option<TokenStream> {
    let tokens: TokenStream = text.parse().ok()?;
    let first = spans.span(&(range.start..range.start + 1));
    let last =
        spans.span(&(range.end.saturating_sub(1).max(range.start)..range.end.max(range.start + 1)));
    let mut is_first = true;
    Some(respan(tokens, &mut |_| {
        let span = if is_first { first } else { last };
        is_first = false;
        span
    }))
}

fn respan(tokens: TokenStream, next: &mut dyn FnMut(&TokenTree) -> Span) -> TokenStream {
    tokens
        .into_iter()
        .map(|mut token| {
            let span = next(&token);
            if let TokenTree::Group(group) = &token {
                let inner = respan(group.stream(), next);
                let mut new = proc_macro2::Group::new(group.delimiter(), inner);
                new.set_span(span);
                token = TokenTree::Group(new);
            } else {
                token.set_span(span);
            }
            token
        })
        .collect()
}

/// A visibility as written (`pub`, `pub(crate)`); nothing for private items.
pub(crate) fn visibility(vis: Option<&ast::Visibility>, spans: &dyn SpanMap) -> TokenStream {
    vis.and_then(|vis| user_text(&vis.text, &vis.span, spans))
        .unwrap_or_default()
}

/// `#[allow(non_snake_case)]` for a method named `name` that is not snake_case, nothing
/// otherwise: the checker's W0202 reports the name once already, and rustc would warn
/// again for the method and each of its hooks.
pub(crate) fn allow_style_of_method(name: &str) -> TokenStream {
    match crate::names::is_snake_case(name) {
        true => TokenStream::new(),
        false => quote! { #[allow(non_snake_case)] },
    }
}

/// `#[allow(non_camel_case_types)]` for a trait or struct named `name` that is not
/// UpperCamelCase, nothing otherwise, for the reason of [`allow_style_of_method`].
pub(crate) fn allow_style_of_type(name: &str) -> TokenStream {
    match crate::names::is_upper_camel_case(name) {
        true => TokenStream::new(),
        false => quote! { #[allow(non_camel_case_types)] },
    }
}
