//! The leaves trait implemented for `bt_runtime::testing::Scripted<S>`: every leaf
//! method, start hook, halt hook and the clock pass the call on to the script `S`, so a
//! tree can be tested against scripted leaves without writing them (see
//! `docs/testing.md`).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::SpanMap;
use super::leaves::LeafSig;
use super::tokens::{ident, runtime, user_text};
use crate::ast::{self, LeafKind};

/// `impl<S: Script> Trait for Scripted<S>`. Not behind `#[cfg(test)]`: an integration
/// test in `tests/` is another crate, which sees the library built without `cfg(test)`.
/// Generic, so no code is generated for it until a test instantiates it with a script.
pub(crate) fn scripted_impl(
    trait_name: &proc_macro2::Ident,
    leaves: &[LeafSig<'_>],
    clock: Option<&ast::Ident>,
    spans: &dyn SpanMap,
) -> TokenStream {
    let rt = runtime();
    let methods = leaves.iter().filter_map(|leaf| methods(leaf, spans));
    let clock = clock
        .and_then(|clock| ident(&clock.name, spans.span(&clock.span)))
        .map(|name| {
            quote! {
                fn #name(&mut self) -> ::core::time::Duration {
                    #rt::testing::Script::now(&mut self.0)
                }
            }
        });
    // The explicit borrows of `__BtArg` pick the fallback for types without `Debug`.
    // No `#[diagnostic::do_not_recommend]` to keep this impl out of the help of an
    // unimplemented trait: the `diagnostic` namespace does not resolve in a module with
    // `#![no_implicit_prelude]`.
    quote! {
        #[automatically_derived]
        #[allow(clippy::needless_borrow)]
        impl<__BtS: #rt::testing::Script> #trait_name for #rt::testing::Scripted<__BtS> {
            #(#methods)*
            #clock
        }
    }
}

/// The methods of one leaf: the tick, and for an action its start and halt hooks.
fn methods(leaf: &LeafSig<'_>, spans: &dyn SpanMap) -> Option<TokenStream> {
    let rt = runtime();
    let name = ident(&leaf.name.name, spans.span(&leaf.name.span))?;
    let mut params = Vec::new();
    let mut args = Vec::new();
    for (i, (param, ty)) in leaf.params.iter().enumerate() {
        let param = ident(&param.name, spans.span(&param.span))?;
        let ty = super::leaves::param_type(ty, leaf.modes.get(i).copied().flatten(), spans)?;
        params.push(quote! { #param: #ty });
        args.push(quote! { (&#rt::testing::__BtArg(&#param)).__bt_arg() });
    }
    let mut state = quote! { ::core::option::Option::None };
    if let (LeafKind::Action, Some(ty)) = (leaf.kind, leaf.state) {
        let ty = user_text(&ty.text, &ty.span, spans)?;
        params.insert(0, quote! { state: &mut #ty });
        state = quote! {
            ::core::option::Option::Some((&#rt::testing::__BtArg(&*state)).__bt_arg())
        };
    }
    let text = &leaf.name.name;
    // The arguments and the state as `&dyn Debug`, through `__BtArg`'s two traits (see
    // there), which must be in scope.
    let traits = (!args.is_empty() || leaf.state.is_some()).then(|| {
        // One of the two is unused when every type has `Debug`, or none has.
        quote! {
            #[allow(unused_imports)]
            use #rt::testing::{__BtDebugArg as _, __BtOpaqueArg as _};
        }
    });
    let leaf_value = match leaf.kind {
        LeafKind::Condition => quote! { #rt::testing::Leaf::condition(#text, &[#(#args),*]) },
        LeafKind::Action => quote! { #rt::testing::Leaf::action(#text, &[#(#args),*], #state) },
    };
    // A leaf with parameters names its uses, so that a script keyed by them
    // (`at(Place::ShelfA)`, as `btc run` and counterexamples write) can be matched.
    let uses = &leaf.uses;
    let leaf_value = match leaf.params.is_empty() || uses.is_empty() {
        true => leaf_value,
        false => quote! { #leaf_value.with_uses(&[#(#uses),*]) },
    };
    let call = |method: TokenStream| {
        quote! {
            #traits
            #rt::testing::Script::#method(&mut self.0, #leaf_value)
        }
    };
    Some(match leaf.kind {
        LeafKind::Condition => {
            let tick = call(quote! { tick });
            quote! {
                fn #name(&mut self, #(#params),*) -> ::core::primitive::bool {
                    #tick == #rt::Status::Success
                }
            }
        }
        LeafKind::Action => {
            let start = format_ident!("start_{}", leaf.name.name, span = name.span());
            let halt = format_ident!("halt_{}", leaf.name.name, span = name.span());
            let (tick_call, start_call, halt_call) = (
                call(quote! { tick }),
                call(quote! { start }),
                call(quote! { halt }),
            );
            quote! {
                fn #name(&mut self, #(#params),*) -> #rt::Status {
                    #tick_call
                }
                fn #start(&mut self, #(#params),*) {
                    #start_call
                }
                fn #halt(&mut self, #(#params),*) {
                    #halt_call
                }
            }
        }
    })
}
