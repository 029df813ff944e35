//! What a source with errors still generates: the trait and the structs, with the
//! signatures users call and bodies that never run.
//!
//! The macro emits this next to its `compile_error!`s, so a mistake in a tree gives
//! that one error instead of one more for every use of the tree's struct. For the same
//! reason it leaves out whatever the errors make impossible to write (a name that is
//! not a Rust identifier, a tree with the trait's name, a leaf named like a halt hook, a
//! leaf with two parameters of one name or a lifetime in a type): each of those was
//! reported once already.

use std::collections::HashSet;

use proc_macro2::TokenStream;
use quote::quote;

use super::SpanMap;
use super::leaves::{LeafSig, leaves_trait};
use super::tokens::{checked_ident, ident, runtime, visibility};
use crate::ast::{File, Item, LeafKind};
use crate::names::is_rust_identifier;

/// The trait (when a leaves block parsed) and one struct per tree name in `file`, with
/// the generated API and bodies that are never reached.
pub fn skeleton(file: &File, spans: &dyn SpanMap) -> TokenStream {
    let rt = runtime();
    let block = file.items.iter().find_map(|item| match item {
        Item::Leaves(block) => Some(block),
        Item::Tree(_) | Item::Import(_) | Item::Assert(_) => None,
    });
    let trait_name = block.map(|block| block.name.name.as_str());
    let mut seen = HashSet::new();
    let trees: Vec<_> = file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Tree(tree)
                if Some(tree.name.name.as_str()) != trait_name
                    && is_rust_identifier(&tree.name.name)
                    && seen.insert(tree.name.name.as_str()) =>
            {
                Some(tree)
            }
            _ => None,
        })
        .collect();

    let leaves = block.and_then(|block| {
        let hooks: HashSet<String> = block
            .decls
            .iter()
            .filter(|decl| decl.kind == LeafKind::Action)
            .map(|decl| format!("halt_{}", decl.name.name))
            .collect();
        let mut seen = HashSet::new();
        let sigs: Vec<LeafSig<'_>> = block
            .decls
            .iter()
            .filter(|decl| {
                let mut params = HashSet::new();
                !hooks.contains(&decl.name.name)
                    && !crate::check::names_lifetime(decl)
                    && decl
                        .params
                        .iter()
                        .all(|p| params.insert(p.name.name.as_str()))
                    && seen.insert(decl.name.name.as_str())
            })
            .map(|decl| LeafSig {
                kind: decl.kind,
                name: &decl.name,
                params: decl.params.iter().map(|p| (&p.name, &p.ty)).collect(),
                modes: decl
                    .params
                    .iter()
                    .map(|p| p.mode.as_ref().map(|m| m.mode))
                    .collect(),
                state: decl.state.as_ref(),
                uses: Vec::new(),
            })
            .collect();
        let names: Vec<&str> = trees.iter().map(|tree| tree.name.name.as_str()).collect();
        let clock = block.clocks.first().map(|clock| &clock.name);
        leaves_trait(
            block.vis.as_ref(),
            &block.name,
            &sigs,
            clock,
            &names,
            None,
            spans,
        )
    });
    let bound = match block.and_then(|block| ident(&block.name.name, spans.span(&block.name.span)))
    {
        Some(name) => quote! { #name + ?::core::marker::Sized },
        None => quote! { ?::core::marker::Sized },
    };

    let trees = trees.iter().map(|tree| {
        let vis = visibility(tree.vis.as_ref(), spans);
        let name = checked_ident(&tree.name.name, spans.span(&tree.name.span));
        let label = &tree.name.name;
        quote! {
            /// A behavior tree that did not compile.
            #[derive(::core::fmt::Debug, ::core::clone::Clone)]
            #vis struct #name {
                __bt_private: (),
            }

            const _: () = {
                impl #name {
                    /// The nodes of this tree: none, as it did not compile.
                    pub const INFO: &'static #rt::TreeInfo =
                        &#rt::TreeInfo { name: #label, nodes: &[] };

                    /// A tree that nothing has ticked yet.
                    pub const fn new() -> Self {
                        #name { __bt_private: () }
                    }

                    /// Ticks the tree once from its root.
                    pub fn tick<__BtL: #bound>(&mut self, _leaves: &mut __BtL) -> #rt::Status {
                        ::core::unreachable!()
                    }

                    /// Ticks the tree once, reporting each node's status to `observer`.
                    pub fn tick_with<__BtL: #bound, __BtO: #rt::Observer>(
                        &mut self,
                        _leaves: &mut __BtL,
                        _observer: &mut __BtO,
                    ) -> #rt::Status {
                        ::core::unreachable!()
                    }

                    /// Halts the Running leaves, if any.
                    pub fn halt<__BtL: #bound>(&mut self, _leaves: &mut __BtL) {
                        ::core::unreachable!()
                    }

                    /// Halts the tree, reporting each halted leaf to `observer`.
                    pub fn halt_with<__BtL: #bound, __BtO: #rt::Observer>(
                        &mut self,
                        _leaves: &mut __BtL,
                        _observer: &mut __BtO,
                    ) {
                        ::core::unreachable!()
                    }
                }

                #[automatically_derived]
                impl ::core::default::Default for #name {
                    fn default() -> Self {
                        Self::new()
                    }
                }

                #[automatically_derived]
                impl<__BtL: #bound> #rt::Tree<__BtL> for #name {
                    fn tick(&mut self, _leaves: &mut __BtL) -> #rt::Status {
                        ::core::unreachable!()
                    }

                    fn tick_with<__BtO: #rt::Observer>(
                        &mut self,
                        _leaves: &mut __BtL,
                        _observer: &mut __BtO,
                    ) -> #rt::Status {
                        ::core::unreachable!()
                    }

                    fn halt(&mut self, _leaves: &mut __BtL) {
                        ::core::unreachable!()
                    }

                    fn halt_with<__BtO: #rt::Observer>(&mut self, _leaves: &mut __BtL, _observer: &mut __BtO) {
                        ::core::unreachable!()
                    }

                    fn info(&self) -> &'static #rt::TreeInfo {
                        Self::INFO
                    }
                }
            };
        }
    });
    quote! {
        #leaves
        #(#trees)*
    }
}
