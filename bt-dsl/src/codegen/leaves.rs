//! The leaves trait: one method per condition, three per action (tick, and the start
//! and halt hooks, which default to nothing), and the clock if one is declared; and,
//! for tests, its implementation for scripted leaves (module `scripted`).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::SpanMap;
use super::docs::Docs;
use super::tokens::{
    allow_style_of_method, allow_style_of_type, ident, primitive, runtime, user_text, visibility,
};
use crate::ast::{self, LeafKind};

/// What the trait needs to know about one declared leaf; built from the checked program
/// or, for the skeleton emitted on errors, straight from the syntax tree.
pub(crate) struct LeafSig<'a> {
    pub kind: LeafKind,
    pub name: &'a ast::Ident,
    pub params: Vec<(&'a ast::Ident, &'a ast::TypeText)>,
    /// The mode of each parameter (`None` or missing: a constant, passed by value).
    pub modes: Vec<Option<ast::Mode>>,
    /// The per-use state type, for an action declared with `state Type`.
    pub state: Option<&'a ast::TypeText>,
    /// Every use of the leaf in the trees, as scripts name it (`at(Place::ShelfA)`); none
    /// in the skeleton.
    pub uses: Vec<String>,
}

/// The trait `name` with the methods of `leaves`. Leaves whose names or parameter types
/// are not Rust tokens are left out, and so is the trait when its own name is not: that
/// was reported, and leaving them out keeps one mistake to one error. The doc comments
/// of the source (`docs`) go on the trait and its methods.
pub(crate) fn leaves_trait(
    vis: Option<&ast::Visibility>,
    name: &ast::Ident,
    leaves: &[LeafSig<'_>],
    clock: Option<&ast::Ident>,
    trees: &[&str],
    docs: Option<&Docs<'_>>,
    spans: &dyn SpanMap,
) -> Option<TokenStream> {
    let written = |name: &ast::Ident| docs.map(|docs| docs.before(name.span.start));
    let vis = visibility(vis, spans);
    let trait_name = ident(&name.name, spans.span(&name.span))?;
    let trait_doc = written(name);
    let methods = leaves
        .iter()
        .filter_map(|leaf| method(leaf, written(leaf.name), spans));
    let clock_name = clock;
    let clock = clock.map(|clock| {
        let doc = written(clock);
        let name = ident(&clock.name, spans.span(&clock.span));
        quote! {
            #doc
            /// The clock that `timeout` and `delay` read: monotonic, from any fixed origin.
            /// A tree reads it at most once per tick, when it reaches its first timing node.
            fn #name(&mut self) -> ::core::time::Duration;
        }
    });
    let used_by = match trees {
        [] => String::new(),
        trees => format!(
            " of {}",
            trees
                .iter()
                .map(|t| format!("[`{t}`]"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let doc = format!(" The leaves{used_by}: the conditions and actions the trees tick.");
    let scripted = super::scripted::scripted_impl(&trait_name, leaves, clock_name, spans);
    let style = allow_style_of_type(&name.name);
    Some(quote! {
        #trait_doc
        #[doc = #doc]
        #style
        #vis trait #trait_name {
            #(#methods)*
            #clock
        }

        #scripted
    })
}

/// The methods of `leaf`, its tick method with the doc comments `written` in the source.
fn method(
    leaf: &LeafSig<'_>,
    written: Option<TokenStream>,
    spans: &dyn SpanMap,
) -> Option<TokenStream> {
    let rt = runtime();
    let bool = primitive("bool");
    let name = ident(&leaf.name.name, spans.span(&leaf.name.span))?;
    let mut params = Vec::new();
    for (i, (param, ty)) in leaf.params.iter().enumerate() {
        let param = ident(&param.name, spans.span(&param.span))?;
        let ty = param_type(ty, leaf.modes.get(i).copied().flatten(), spans)?;
        params.push(quote! { #param: #ty });
    }
    let style = allow_style_of_method(&leaf.name.name);
    Some(match leaf.kind {
        LeafKind::Condition => {
            let doc = format!(" The condition `{}`: whether it holds now.", leaf.name.name);
            quote! {
                #written
                #[doc = #doc]
                #style
                fn #name(&mut self, #(#params),*) -> #bool;
            }
        }
        LeafKind::Action => {
            if let Some(ty) = leaf.state {
                let ty = user_text(&ty.text, &ty.span, spans)?;
                params.insert(0, quote! { state: &mut #ty });
            }
            let doc = format!(" The action `{}`: one step of it.", leaf.name.name);
            let start = format_ident!("start_{}", leaf.name.name, span = name.span());
            let start_doc = format!(
                " Starts the action `{}`, called right before its first tick in a run of \
                 one use: when the use was not Running after the previous tick. The default \
                 does nothing.",
                leaf.name.name
            );
            let halt = format_ident!("halt_{}", leaf.name.name, span = name.span());
            let halt_doc = format!(
                " Stops the action `{}`, called once when a tree no longer ticks it while it \
                 is Running. The default does nothing.",
                leaf.name.name
            );
            // The default body ignores its parameters, and naming them keeps the docs readable.
            let allow = (!params.is_empty()).then(|| quote! { #[allow(unused_variables)] });
            quote! {
                #written
                #[doc = #doc]
                #style
                fn #name(&mut self, #(#params),*) -> #rt::Status;
                #[doc = #start_doc]
                #allow
                #style
                fn #start(&mut self, #(#params),*) {}
                #[doc = #halt_doc]
                #allow
                #style
                fn #halt(&mut self, #(#params),*) {}
            }
        }
    })
}

/// The type a method takes for a parameter: the type itself for a constant, `&T` for an
/// `in` port, `&mut T` for an `out` or `inout` one (LANGUAGE.md §7).
pub(crate) fn param_type(
    ty: &ast::TypeText,
    mode: Option<ast::Mode>,
    spans: &dyn SpanMap,
) -> Option<TokenStream> {
    let ty = user_text(&ty.text, &ty.span, spans)?;
    Some(match mode {
        None => ty,
        Some(ast::Mode::In) => quote! { &#ty },
        Some(ast::Mode::Out | ast::Mode::InOut) => quote! { &mut #ty },
    })
}
