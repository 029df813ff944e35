//! What a source with errors still generates: the trait and the structs, with the
//! signatures users call and bodies that never run.
//!
//! The macro emits this next to its `compile_error!`s, so a mistake in a tree gives
//! that one error instead of one more for every use of the tree's struct.

use std::collections::HashSet;

use proc_macro2::TokenStream;
use quote::quote;

use super::SpanMap;
use super::leaves::{LeafSig, leaves_trait};
use super::tokens::{ident, visibility};
use crate::ast::{File, Item};

/// The trait (when a leaves block parsed) and one struct per tree name in `file`, with
/// the generated API and bodies that are never reached.
pub fn skeleton(file: &File, spans: &dyn SpanMap) -> TokenStream {
    let mut seen = HashSet::new();
    let trees: Vec<_> = file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Tree(tree) if seen.insert(tree.name.name.as_str()) => Some(tree),
            _ => None,
        })
        .collect();
    let block = file.items.iter().find_map(|item| match item {
        Item::Leaves(block) => Some(block),
        Item::Tree(_) => None,
    });

    let leaves = block.map(|block| {
        let mut seen = HashSet::new();
        let sigs: Vec<LeafSig<'_>> = block
            .decls
            .iter()
            .filter(|decl| seen.insert(decl.name.name.as_str()))
            .map(|decl| LeafSig {
                kind: decl.kind,
                name: &decl.name,
                params: decl.params.iter().map(|p| (&p.name, &p.ty)).collect(),
                state: decl.state.as_ref(),
            })
            .collect();
        let names: Vec<&str> = trees.iter().map(|tree| tree.name.name.as_str()).collect();
        let clock = block.clocks.first().map(|clock| &clock.name);
        leaves_trait(block.vis.as_ref(), &block.name, &sigs, clock, &names, spans)
    });
    let bound = match block {
        Some(block) => {
            let name = ident(&block.name.name, spans.span(&block.name.span));
            quote! { #name + ?Sized }
        }
        None => quote! { ?Sized },
    };

    let trees = trees.iter().map(|tree| {
        let vis = visibility(tree.vis.as_ref(), spans);
        let name = ident(&tree.name.name, spans.span(&tree.name.span));
        let label = &tree.name.name;
        quote! {
            /// A behavior tree that did not compile.
            #[derive(Debug, Clone)]
            #vis struct #name {
                __bt_private: (),
            }

            const _: () = {
                impl #name {
                    /// The nodes of this tree: none, as it did not compile.
                    pub const INFO: &'static ::bt_runtime::TreeInfo =
                        &::bt_runtime::TreeInfo { name: #label, nodes: &[] };

                    /// A tree that nothing has ticked yet.
                    pub const fn new() -> Self {
                        #name { __bt_private: () }
                    }

                    /// Ticks the tree once from its root.
                    pub fn tick<__BtL: #bound>(&mut self, _leaves: &mut __BtL) -> ::bt_runtime::Status {
                        ::core::unreachable!()
                    }

                    /// Ticks the tree once, reporting each node's status to `observer`.
                    pub fn tick_with<__BtL: #bound, __BtO: ::bt_runtime::Observer>(
                        &mut self,
                        _leaves: &mut __BtL,
                        _observer: &mut __BtO,
                    ) -> ::bt_runtime::Status {
                        ::core::unreachable!()
                    }

                    /// Halts the Running leaves, if any.
                    pub fn halt<__BtL: #bound>(&mut self, _leaves: &mut __BtL) {
                        ::core::unreachable!()
                    }

                    /// Halts the tree, reporting each halted leaf to `observer`.
                    pub fn halt_with<__BtL: #bound, __BtO: ::bt_runtime::Observer>(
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
                impl<__BtL: #bound> ::bt_runtime::Tree<__BtL> for #name {
                    fn tick(&mut self, _leaves: &mut __BtL) -> ::bt_runtime::Status {
                        ::core::unreachable!()
                    }

                    fn tick_with<__BtO: ::bt_runtime::Observer>(
                        &mut self,
                        _leaves: &mut __BtL,
                        _observer: &mut __BtO,
                    ) -> ::bt_runtime::Status {
                        ::core::unreachable!()
                    }

                    fn halt(&mut self, _leaves: &mut __BtL) {
                        ::core::unreachable!()
                    }

                    fn halt_with<__BtO: ::bt_runtime::Observer>(&mut self, _leaves: &mut __BtL, _observer: &mut __BtO) {
                        ::core::unreachable!()
                    }

                    fn info(&self) -> &'static ::bt_runtime::TreeInfo {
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
