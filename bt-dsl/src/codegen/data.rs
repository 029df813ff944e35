//! A tree with variables or ports (LANGUAGE.md §7): its public struct holds the state
//! and `pub vars`, the variables and, for a tree that is run, its ports.
//!
//! The tick code is the same as for any tree, written against `__bt_v`, a struct of
//! references to the variables and ports (`__BtRefs`), which every method of the state
//! takes. Splitting the state from the variables is what lets a tick borrow both at
//! once: `self.__bt_t` (the state, whose methods tick) and `self.vars.path` are two
//! fields. Where a tree is run, the references point into its own `vars`; where it is
//! used by another tree, its ports point into the caller's variables, passed down by
//! `__bt_tick_ports`, and its variables into its own `vars`. Every reference is to a
//! field fixed at compile time: nothing is looked up, nothing allocated.

use proc_macro2::TokenStream;
use quote::{quote, quote_spanned};

use super::SpanMap;
use super::tokens::{checked_ident, internal, runtime, user_text};
use crate::ast::Mode;
use crate::ir::{Binding, Program, Tree};

/// What `super::tree::tree` built for a tree, handed over to be assembled here.
pub(crate) struct Parts<'a> {
    pub name: &'a proc_macro2::Ident,
    pub vis: TokenStream,
    pub fields: Vec<TokenStream>,
    pub inits: Vec<TokenStream>,
    pub tick_body: TokenStream,
    pub halt_body: TokenStream,
    pub halt_fn: TokenStream,
    pub node_fns: Vec<TokenStream>,
    pub info: TokenStream,
    pub doc: String,
    pub written: TokenStream,
    pub arg_consts: TokenStream,
    pub style: TokenStream,
    pub new_const: Option<TokenStream>,
    /// Whether the struct a using tree holds can be built by a `const fn`.
    pub use_const: bool,
    /// Whether the tree's ticks read the clock: its state's tick then takes `__bt_now`.
    pub clock: bool,
    pub bound: TokenStream,
    /// The leaves and observer type parameters and parameters.
    pub names: (
        proc_macro2::Ident,
        proc_macro2::Ident,
        proc_macro2::Ident,
        proc_macro2::Ident,
    ),
}

/// The field of `__BtRefs` (and of `vars`) that `binding` names in `tree`.
pub(crate) fn binding_field(tree: &Tree, binding: Binding) -> proc_macro2::Ident {
    let name = match binding {
        Binding::Var(v) => &tree.vars[v].name,
        Binding::Port(p) => &tree.params[p].0,
        Binding::Const => unreachable!("a constant is passed by value, not through a field"),
    };
    checked_ident(&name.name, proc_macro2::Span::call_site())
}

/// One field of `vars`: a port or a variable, with its type and first value.
struct Field {
    ident: proc_macro2::Ident,
    ty: TokenStream,
    /// `None` for a variable, else the port's mode.
    port: Option<Mode>,
    init: TokenStream,
    doc: String,
}

fn fields(tree: &Tree, spans: &dyn SpanMap) -> Vec<Field> {
    let default = |ty: &crate::ast::TypeText| {
        // One expression, every token at the type: a type without `Default` is one
        // error there, however many instances are made.
        let span = spans.span(&ty.span);
        let tokens = user_text(&ty.text, &ty.span, spans).unwrap_or_else(|| quote! { () });
        quote_spanned! { span=> <#tokens as ::core::default::Default>::default() }
    };
    let mut out = Vec::new();
    for p in tree.ports() {
        let (name, ty) = &tree.params[p];
        let mode = tree.mode(p).expect("a port has a mode");
        out.push(Field {
            ident: checked_ident(&name.name, spans.span(&name.span)),
            ty: user_text(&ty.text, &ty.span, spans).unwrap_or_else(|| quote! { () }),
            port: Some(mode),
            init: default(ty),
            doc: format!(
                " The port `{}` (`{}`): set by the program when the tree is run, the caller's variable when it is used by another tree.",
                name.name,
                mode.keyword()
            ),
        });
    }
    for var in &tree.vars {
        let init = match &var.value {
            Some(value) => user_text(&value.text, &value.span, spans)
                .expect("the parser accepts only literals and paths as values"),
            None => default(&var.ty),
        };
        out.push(Field {
            ident: checked_ident(&var.name.name, spans.span(&var.name.span)),
            ty: user_text(&var.ty.text, &var.ty.span, spans).unwrap_or_else(|| quote! { () }),
            port: None,
            init,
            doc: format!(" The variable `{}`.", var.name.name),
        });
    }
    out
}

/// The name of the `vars` struct of `program.trees[index]`: `<Tree>Vars`, or for an
/// instance an internal name.
pub(crate) fn vars_name(
    program: &Program,
    index: usize,
    spans: &dyn SpanMap,
) -> proc_macro2::Ident {
    let tree = &program.trees[index];
    match tree.instance_of {
        None => proc_macro2::Ident::new(
            &format!("{}Vars", tree.name.name),
            spans.span(&tree.name.span),
        ),
        Some(_) => internal(&format!("__Bt{index}"), format!("{}Vars", tree.name.name)),
    }
}

/// The name of the struct that a tree using `program.trees[index]` (a tree with data)
/// holds for each use: internal, since no source can name it.
pub(crate) fn use_name(program: &Program, index: usize) -> proc_macro2::Ident {
    internal(&format!("__BtUse{index}"), &program.trees[index].name.name)
}

/// The items of a tree with data: `<Tree>Vars`, the state struct, and the tree's struct
/// with the API of every tree (`new`, `tick`, `halt`, the `Tree` impl) plus `pub vars`.
pub(crate) fn data_tree(
    program: &Program,
    index: usize,
    parts: Parts<'_>,
    spans: &dyn SpanMap,
) -> TokenStream {
    let rt = runtime();
    let tree = &program.trees[index];
    let Parts {
        name,
        vis,
        fields: state_fields,
        inits,
        tick_body,
        halt_body,
        halt_fn,
        node_fns,
        info,
        doc,
        written,
        arg_consts,
        style,
        new_const,
        use_const,
        clock,
        bound,
        names: (gl, go, vl, vo),
    } = parts;
    let vars = fields(tree, spans);
    let vars_name = vars_name(program, index, spans);
    let state = internal("__BtState", name);
    let idents: Vec<_> = vars.iter().map(|f| &f.ident).collect();
    let var_fields = vars.iter().map(|f| {
        let (ident, ty, doc) = (&f.ident, &f.ty, &f.doc);
        quote! {
            #[doc = #doc]
            pub #ident: #ty
        }
    });
    let var_inits = vars.iter().map(|f| {
        let (ident, init) = (&f.ident, &f.init);
        quote! { #ident: #init }
    });
    let ref_fields = vars.iter().map(|f| {
        let (ident, ty) = (&f.ident, &f.ty);
        match f.port {
            Some(Mode::In) => quote! { #ident: &'__bt #ty },
            _ => quote! { #ident: &'__bt mut #ty },
        }
    });
    // The references when the tree is run: into its own `vars`.
    let own_refs = vars.iter().map(|f| {
        let ident = &f.ident;
        match f.port {
            Some(Mode::In) => quote! { #ident: &self.vars.#ident },
            _ => quote! { #ident: &mut self.vars.#ident },
        }
    });
    let own_refs = quote! { __BtRefs { #(#own_refs,)* } };
    // The references when the tree is used: its ports are the caller's.
    let port_params: Vec<TokenStream> = vars
        .iter()
        .filter_map(|f| {
            let (ident, ty) = (&f.ident, &f.ty);
            let param = internal("__bt_port_", ident);
            Some(match f.port? {
                Mode::In => quote! { #param: &#ty },
                Mode::Out | Mode::InOut => quote! { #param: &mut #ty },
            })
        })
        .collect();
    let used_refs = vars.iter().map(|f| {
        let ident = &f.ident;
        match f.port {
            Some(_) => {
                let param = internal("__bt_port_", ident);
                quote! { #ident: #param }
            }
            None => quote! { #ident: &mut self.#ident },
        }
    });
    let use_name = use_name(program, index);
    let own_fields = vars.iter().filter(|f| f.port.is_none()).map(|f| {
        let (ident, ty) = (&f.ident, &f.ty);
        quote! { #ident: #ty }
    });
    let own_inits = vars.iter().filter(|f| f.port.is_none()).map(|f| {
        let (ident, init) = (&f.ident, &f.init);
        quote! { #ident: #init }
    });
    let used_refs = quote! { __BtRefs { #(#used_refs,)* } };
    let use_const = use_const.then(|| quote! { const });
    let (now_param, now_arg, fresh_now) = if clock {
        (
            quote! { __bt_now: &mut ::core::option::Option<::core::time::Duration>, },
            quote! { __bt_now, },
            quote! { &mut ::core::option::Option::None, },
        )
    } else {
        (TokenStream::new(), TokenStream::new(), TokenStream::new())
    };
    let allow = super::allowed_lints();
    let vars_doc = format!(
        " The ports and variables of [`{}`]: read and written between ticks through its `vars`.",
        name
    );
    let _ = &idents;
    quote! {
        #[doc = #vars_doc]
        #[derive(::core::fmt::Debug, ::core::clone::Clone)]
        #vis struct #vars_name {
            #(#var_fields,)*
        }

        #[doc(hidden)]
        #[derive(::core::fmt::Debug, ::core::clone::Clone)]
        struct #state {
            #(#state_fields,)*
        }

        /// The tree as another tree uses it: its state and its own variables; its ports
        /// are the caller's.
        #[doc(hidden)]
        #[derive(::core::fmt::Debug, ::core::clone::Clone)]
        struct #use_name {
            __bt_t: #state,
            #(#own_fields,)*
        }

        #written
        #[doc = #doc]
        #[derive(::core::fmt::Debug, ::core::clone::Clone)]
        #style
        #vis struct #name {
            __bt_t: #state,
            /// The tree's ports and variables, read and written between ticks.
            pub vars: #vars_name,
        }

        #allow
        #[allow(unused_variables)]
        const _: () = {
            static __BT_INFO: #rt::TreeInfo = #info;

            #arg_consts

            /// The tree's ports and variables, borrowed for one tick or halt.
            #[allow(dead_code)]
            struct __BtRefs<'__bt> {
                #(#ref_fields,)*
            }

            impl #state {
                const INFO: &'static #rt::TreeInfo = &__BT_INFO;

                #use_const fn new() -> Self {
                    #state { #(#inits,)* }
                }

                /// Ticks the tree once from its root.
                #[inline]
                fn __bt_run<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                    #now_param
                    __bt_v: &mut __BtRefs<'_>,
                ) -> #rt::Status {
                    #tick_body
                }

                /// Halts the Running leaves, if any.
                #[inline]
                fn __bt_stop<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                    __bt_v: &mut __BtRefs<'_>,
                ) {
                    #halt_body
                }

                #halt_fn

                #(#node_fns)*
            }

            impl #name {
                /// The nodes of this tree in depth-first pre-order: what observers are told about.
                pub const INFO: &'static #rt::TreeInfo = &__BT_INFO;

                /// A tree that nothing has ticked yet, its variables at their values.
                pub #new_const fn new() -> Self {
                    #name {
                        __bt_t: #state::new(),
                        vars: #vars_name { #(#var_inits,)* },
                    }
                }

                /// Ticks the tree once from its root.
                #[inline]
                pub fn tick<#gl: #bound>(&mut self, #vl: &mut #gl) -> #rt::Status {
                    self.tick_with(#vl, &mut #rt::NoObserver)
                }

                /// Ticks the tree once, reporting each node's status to `observer`.
                #[inline]
                pub fn tick_with<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                ) -> #rt::Status {
                    self.__bt_t.__bt_run(#vl, #vo, #fresh_now &mut #own_refs)
                }

                /// Halts the Running leaves, if any, and resets every counter and memory.
                #[inline]
                pub fn halt<#gl: #bound>(&mut self, #vl: &mut #gl) {
                    self.halt_with(#vl, &mut #rt::NoObserver)
                }

                /// Halts the tree like `halt`, reporting each halted leaf to `observer`.
                pub fn halt_with<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                ) {
                    self.__bt_t.__bt_stop(#vl, #vo, &mut #own_refs)
                }

            }

            #[allow(dead_code)]
            impl #use_name {
                #use_const fn new() -> Self {
                    #use_name {
                        __bt_t: #state::new(),
                        #(#own_inits,)*
                    }
                }

                /// Ticks the tree as used by another, its ports bound to the caller's variables.
                #[inline]
                fn __bt_tick_ports<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                    #now_param
                    #(#port_params,)*
                ) -> #rt::Status {
                    self.__bt_t.__bt_run(#vl, #vo, #now_arg &mut #used_refs)
                }

                /// Halts the tree as used by another, its ports bound to the caller's variables.
                fn __bt_halt_ports<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                    #(#port_params,)*
                ) {
                    self.__bt_t.__bt_stop(#vl, #vo, &mut #used_refs)
                }
            }

            #[automatically_derived]
            impl ::core::default::Default for #name {
                #[inline]
                fn default() -> Self {
                    Self::new()
                }
            }

            #[automatically_derived]
            impl<#gl: #bound> #rt::Tree<#gl> for #name {
                #[inline]
                fn tick(&mut self, #vl: &mut #gl) -> #rt::Status {
                    Self::tick(self, #vl)
                }

                #[inline]
                fn tick_with<#go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                ) -> #rt::Status {
                    Self::tick_with(self, #vl, #vo)
                }

                #[inline]
                fn halt(&mut self, #vl: &mut #gl) {
                    Self::halt(self, #vl)
                }

                #[inline]
                fn halt_with<#go: #rt::Observer>(&mut self, #vl: &mut #gl, #vo: &mut #go) {
                    Self::halt_with(self, #vl, #vo)
                }

                #[inline]
                fn info(&self) -> &'static #rt::TreeInfo {
                    Self::INFO
                }
            }
        };
    }
}

/// For every tree, whether the struct a using tree holds for it can be built by a
/// `const fn`: it has no variable that starts at `Default::default()` (not a `const fn`),
/// and neither has any tree it uses. Ports are the caller's, so they do not count. A
/// tree without variables whose subtrees have none stays as it always was.
pub(crate) fn use_const(program: &Program) -> Vec<bool> {
    let own: Vec<bool> = program
        .trees
        .iter()
        .map(|tree| tree.vars.iter().all(|v| v.value.is_some()))
        .collect();
    let mut memo: Vec<Option<bool>> = vec![None; program.trees.len()];
    (0..program.trees.len())
        .map(|index| const_of(program, index, &own, &mut memo))
        .collect()
}

/// Whether `new` of tree `index` can be a `const fn`: as [`use_const`], and the tree has
/// no port, which when the tree is run starts at `Default::default()` in its `vars`.
pub(crate) fn root_const(program: &Program, use_const: &[bool], index: usize) -> bool {
    use_const[index] && program.trees[index].ports().next().is_none()
}

fn const_of(program: &Program, index: usize, own: &[bool], memo: &mut Vec<Option<bool>>) -> bool {
    if let Some(known) = memo[index] {
        return known;
    }
    // A checked program has no cycles; mark first so a broken one cannot recurse forever.
    memo[index] = Some(own[index]);
    let mut ok = own[index];
    let mut nodes = vec![&program.trees[index].root];
    while let Some(node) = nodes.pop() {
        if let crate::ir::Node::Subtree { tree, .. } = node {
            ok &= const_of(program, *tree, own, memo);
        }
        nodes.extend(node.children());
    }
    memo[index] = Some(ok);
    ok
}
