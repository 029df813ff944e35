//! One tree: its struct, and the straight-line code of `tick_with` and `halt_with`.
//!
//! Every node compiles to statements that leave its status in a local `__bt_s` and then
//! report it to the observer. A sequence or fallback is a labeled block that breaks out
//! at its deciding child; nothing loops and nothing recurses at tick time. Nodes with more
//! than [`SPLIT_NODES`] nodes below them get methods of their own, and so do the children
//! of a node with more than [`CHUNK_CHILDREN`] of them, in chunks (see there).

use std::cell::RefCell;
use std::collections::HashMap;

use proc_macro2::TokenStream;
use quote::quote;

use super::SpanMap;
use super::info::tree_info;
use super::layout::{Layout, Range, UInt};
use super::tokens::{checked_ident, int, internal, primitive, runtime, user_text, visibility};
use crate::ast::LeafKind;
use crate::ir::{Decorator, Node, Program, Tree};

/// The struct and impls of `program.trees[index]`.
pub(crate) fn tree(
    program: &Program,
    index: usize,
    clock_readers: &[bool],
    const_new: &[bool],
    source: &str,
    docs: &super::docs::Docs<'_>,
    spans: &dyn SpanMap,
) -> TokenStream {
    let rt = runtime();
    let tree = &program.trees[index];
    let layout = Layout::new(program, &tree.root);
    let name = struct_name(program, index, spans);
    let bound = leaves_bound(program, spans);
    let id_ty = uint(layout.id_type());
    let Names { gl, go, vl, vo } = names(program);
    let clock = clock_readers[index]
        .then(|| {
            program
                .leaves
                .as_ref()
                .and_then(|leaves| leaves.clock.as_ref())
        })
        .flatten()
        .map(|clock| checked_ident(&clock.name, spans.span(&clock.span)));
    let data = tree.has_data().then(|| quote! { __BtRefs });
    let generator = Generator {
        clock: clock.clone(),
        clock_readers,
        program,
        tree,
        data: data.clone(),
        layout: &layout,
        spans,
        sizes: subtree_sizes(&layout),
        signature: (bound.clone(), id_ty.clone(), gl.clone(), go.clone()),
        locals: (vl.clone(), vo.clone()),
        methods: RefCell::new(Vec::new()),
        arg_consts: ArgConsts::new(program, &layout, spans),
    };

    let mut fields = Vec::new();
    let mut inits = Vec::new();
    for region in (0..layout.regions.len()).filter(|&r| layout.regions[r]) {
        let field = internal("__bt_r", region);
        fields.push(quote! { #field: #id_ty });
        inits.push(quote! { #field: 0 });
    }
    for (element, count) in layout.counters() {
        let field = internal("__bt_c", element);
        let ty = uint(UInt::fitting(u64::from(count)));
        fields.push(quote! { #field: #ty });
        inits.push(quote! { #field: 0 });
    }
    for (element, subtree) in layout.subtrees() {
        let field = internal("__bt_s", element);
        let ty = match program.trees[subtree].has_data() {
            true => super::data::use_name(program, subtree),
            false => struct_name(program, subtree, &super::CallSite),
        };
        fields.push(quote! { #field: #ty });
        inits.push(quote! { #field: #ty::new() });
    }
    for element in layout.timers() {
        let field = internal("__bt_d", element);
        fields.push(quote! { #field: ::core::time::Duration });
        inits.push(quote! { #field: ::core::time::Duration::ZERO });
    }
    for (element, children) in layout.memory_parallels() {
        let field = internal("__bt_m", element);
        let n = int(children as u64);
        fields.push(quote! { #field: [::core::option::Option<#rt::Status>; #n] });
        inits.push(quote! { #field: [::core::option::Option::None; #n] });
    }
    for (element, ty) in layout.states(program) {
        let field = internal("__bt_u", element);
        let ty = user_text(&ty.text, &ty.span, spans).unwrap_or_else(|| quote! { () });
        // `None` until the use first starts: `new` is a `const fn`, `Default` is not.
        fields.push(quote! { #field: ::core::option::Option<#ty> });
        inits.push(quote! { #field: ::core::option::Option::None });
    }
    if fields.is_empty() {
        // Keeps the struct impossible to build except through `new`.
        fields.push(quote! { __bt_private: () });
        inits.push(quote! { __bt_private: () });
    }

    let root = generator.node(0);
    let tick_body = match layout.regions[0] {
        true => quote! {
            let __bt_p0 = self.__bt_r0;
            self.__bt_r0 = 0;
            #root
            __bt_s
        },
        false => quote! { #root __bt_s },
    };
    let (halt_body, halt_fn) = if layout.elements == 0 {
        (quote! { let _ = (#vl, #vo); }, TokenStream::new())
    } else {
        let va = generator.varg();
        let body = quote! {
            let __bt_id = self.__bt_r0;
            self.__bt_r0 = 0;
            if __bt_id != 0 {
                self.__bt_halt(#vl, #vo, __bt_id #va);
            }
        };
        (body, generator.halt_fn(&bound, &id_ty, (&gl, &go)))
    };
    let node_fns = generator.methods.take();
    let new_const = super::data::root_const(program, const_new, index).then(|| quote! { const });
    if tree.has_data() {
        let parts = super::data::Parts {
            name: &name,
            vis: visibility(tree.vis.as_ref(), spans),
            fields,
            inits,
            tick_body,
            halt_body,
            halt_fn,
            node_fns,
            info: tree_info(program, &tree.name.name, &layout, source, spans),
            doc: struct_doc(tree, source, spans),
            written: docs.before(tree.name.span.start),
            arg_consts: generator.arg_consts.items.clone(),
            style: super::tokens::allow_style_of_type(&tree.name.name),
            new_const,
            use_const: const_new[index],
            clock: clock.is_some(),
            bound,
            names: (gl, go, vl, vo),
        };
        return super::data::data_tree(program, index, parts, spans);
    }
    // A tree that reads the clock keeps the time of the tick in `__bt_now`, shared with
    // the subtrees it ticks, so that the clock is read at most once per tick.
    let (tick_body, tick_at) = match &clock {
        None => (tick_body, TokenStream::new()),
        Some(_) => (
            quote! { self.__bt_tick_at(#vl, #vo, &mut ::core::option::Option::None) },
            quote! {
                /// Ticks the tree once, with the time of the tick once it has been read.
                fn __bt_tick_at<#gl: #bound, #go: #rt::Observer>(
                    &mut self,
                    #vl: &mut #gl,
                    #vo: &mut #go,
                    __bt_now: &mut ::core::option::Option<::core::time::Duration>,
                ) -> #rt::Status {
                    #tick_body
                }
            },
        ),
    };

    let vis = visibility(tree.vis.as_ref(), spans);
    let info = tree_info(program, &tree.name.name, &layout, source, spans);
    let doc = struct_doc(tree, source, spans);
    let written = docs.before(tree.name.span.start);
    let allow = super::allowed_lints();
    let arg_consts = &generator.arg_consts.items;
    let style = super::tokens::allow_style_of_type(&tree.name.name);
    quote! {
        #written
        #[doc = #doc]
        #[derive(::core::fmt::Debug, ::core::clone::Clone)]
        #style
        #vis struct #name {
            #(#fields,)*
        }

        #allow
        const _: () = {
            static __BT_INFO: #rt::TreeInfo = #info;

            #arg_consts

            impl #name {
                /// The nodes of this tree in depth-first pre-order: what observers are told about.
                pub const INFO: &'static #rt::TreeInfo = &__BT_INFO;

                /// A tree that nothing has ticked yet.
                pub #new_const fn new() -> Self {
                    #name { #(#inits,)* }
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
                    #tick_body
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
                    #halt_body
                }

                #halt_fn

                #tick_at

                #(#node_fns)*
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

/// The name of the struct generated for `program.trees[index]`: the tree's own name, or
/// for an instance of a tree with parameters an internal name that no source can write.
pub(crate) fn struct_name(
    program: &Program,
    index: usize,
    spans: &dyn SpanMap,
) -> proc_macro2::Ident {
    let tree = &program.trees[index];
    match tree.instance_of {
        None => checked_ident(&tree.name.name, spans.span(&tree.name.span)),
        Some(_) => internal(&format!("__Bt{index}"), &tree.name.name),
    }
}

fn struct_doc(tree: &Tree, source: &str, spans: &dyn SpanMap) -> String {
    let (line, _) = spans.line_col(&super::LineIndex::new(source), tree.span.start);
    format!(
        " The behavior tree `{}` (line {line} of its source): create it with `new`, then \
         `tick` it with the leaves.",
        tree.name.name
    )
}

/// `Leaves + ?Sized`, or `?Sized` when the program declares no leaves (by full paths).
pub(crate) fn leaves_bound(program: &Program, spans: &dyn SpanMap) -> TokenStream {
    match &program.leaves {
        Some(leaves) => {
            let name = checked_ident(&leaves.name.name, spans.span(&leaves.name.span));
            quote! { #name + ?::core::marker::Sized }
        }
        None => quote! { ?::core::marker::Sized },
    }
}

/// The names the generated methods bind around the user's argument paths.
struct Names {
    /// The leaves type parameter.
    gl: proc_macro2::Ident,
    /// The observer type parameter.
    go: proc_macro2::Ident,
    /// The leaves parameter.
    vl: proc_macro2::Ident,
    /// The observer parameter.
    vo: proc_macro2::Ident,
}

/// The type parameters `L` and `O` and the parameters `leaves` and `observer`, as in
/// the docs, unless the program uses one of those names itself (a trait `L`, an argument
/// `O::X` or `observer`), which the parameter would shadow.
fn names(program: &Program) -> Names {
    let mut used: Vec<&str> = program.trees.iter().map(|t| t.name.name.as_str()).collect();
    used.extend(program.leaves.iter().map(|l| l.name.name.as_str()));
    let mut args = String::new();
    for tree in &program.trees {
        collect_args(&tree.root, &mut args);
    }
    used.extend(args.split(|c: char| !(c.is_alphanumeric() || c == '_')));
    let pick = |short: &str, long: &str| {
        let name = if used.contains(&short) { long } else { short };
        proc_macro2::Ident::new(name, proc_macro2::Span::call_site())
    };
    Names {
        gl: pick("L", "__BtL"),
        go: pick("O", "__BtO"),
        vl: pick("leaves", "__bt_leaves"),
        vo: pick("observer", "__bt_observer"),
    }
}

fn collect_args(node: &Node, out: &mut String) {
    if let Node::Leaf { args, .. } = node {
        for arg in args {
            out.push_str(&arg.text);
            out.push(' ');
        }
    }
    for child in node.children() {
        collect_args(child, out);
    }
}

/// The arguments of a leaf or subtree use.
fn args_of(node: &Node) -> &[crate::ast::Arg] {
    match node {
        Node::Leaf { args, .. } | Node::Subtree { args, .. } => args,
        _ => &[],
    }
}

/// A `Duration` constant: `Duration::from_millis(250)`, or from whole nanoseconds.
fn duration(value: std::time::Duration) -> TokenStream {
    let nanos = value.as_nanos();
    if nanos.is_multiple_of(1_000_000) && nanos / 1_000_000 <= u128::from(u64::MAX) {
        let millis = int((nanos / 1_000_000) as u64);
        quote! { ::core::time::Duration::from_millis(#millis) }
    } else {
        let (secs, sub) = (int(value.as_secs()), int(value.subsec_nanos()));
        quote! { ::core::time::Duration::new(#secs, #sub) }
    }
}

/// One typed constant per argument of the leaf uses of a tree: `const __BT_ARG_5_0: Hand
/// = Hand::Left;`. The tick, start and halt calls of a use name the constant, so rustc
/// checks the argument once, at its tokens: one mistake, one error. Uses whose argument
/// is the same text at the same place for the same type (a tree parameter's argument, in
/// an instance) share one. Each use of a constant is a fresh value, as each evaluation of
/// the argument was, so parameter types still need neither `Clone` nor `Copy`.
struct ArgConsts {
    /// The constant of argument `i` of the use at node `id`, by `(id, i)`.
    names: HashMap<(usize, usize), proc_macro2::Ident>,
    /// The constants' items.
    items: TokenStream,
}

impl ArgConsts {
    fn new(program: &Program, layout: &Layout<'_>, spans: &dyn SpanMap) -> Self {
        let mut names = HashMap::new();
        // Each constant's name, type, value and the uses it serves, in node order.
        let mut consts: Vec<(proc_macro2::Ident, TokenStream, TokenStream, Vec<String>)> =
            Vec::new();
        let mut shared = HashMap::new();
        for (id, slot) in layout.nodes.iter().enumerate() {
            let Node::Leaf { decl, args, .. } = slot.node else {
                continue;
            };
            let decl = program.leaf(*decl);
            for (i, (arg, (param, ty))) in args.iter().zip(&decl.params).enumerate() {
                if slot.node.binding(i) != crate::ir::Binding::Const {
                    continue;
                }
                let key = (arg.span.clone(), arg.text.as_str(), ty.text.as_str());
                let index = *shared.entry(key).or_insert_with(|| {
                    let value = user_text(&arg.text, &arg.span, spans)
                        .expect("the parser accepts only literals and paths as arguments");
                    let value = match spans.elsewhere(arg.span.start) {
                        Some(place) if crate::resolve::args::left_to_rustc(arg, &ty.text) => {
                            located(&place, value)
                        }
                        _ => value,
                    };
                    let ty = user_text(&ty.text, &ty.span, spans)
                        .expect("resolution rejects parameter types that are not Rust tokens");
                    let name = internal("__BT_ARG_", format!("{id}_{i}"));
                    consts.push((name, ty, value, Vec::new()));
                    consts.len() - 1
                });
                let (name, .., uses) = &mut consts[index];
                uses.push(format!(
                    "`{}` of `{}` (node {id})",
                    param.name, decl.name.name
                ));
                names.insert((id, i), name.clone());
            }
        }
        let items = consts.iter().map(|(name, ty, value, uses)| {
            let doc = format!(" {}.", uses.join(", "));
            quote! {
                #[doc = #doc]
                const #name: #ty = #value;
            }
        });
        let items = quote! { #(#items)* };
        ArgConsts { names, items }
    }
}

/// `value` passed through an identity function named after `place` (`trees/mission.bt:12:9`
/// gives `mission_bt_12_9`: the file's name, line and column), for an argument whose span
/// cannot point into its file. When the argument has the wrong type, rustc's help says
/// "this argument influences the return type of `mission_bt_12_9`": the one place in its
/// message that names the use.
fn located(place: &str, value: TokenStream) -> TokenStream {
    let file_name = place.rsplit(['/', '\\']).next().unwrap_or(place);
    let mut name: String = file_name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        name.insert_str(0, "at_");
    }
    let name = proc_macro2::Ident::new(&name, proc_macro2::Span::call_site());
    quote! {
        {
            #[allow(non_snake_case)]
            const fn #name<T>(argument: T) -> T {
                argument
            }
            #name(#value)
        }
    }
}

fn uint(ty: UInt) -> TokenStream {
    primitive(ty.name())
}

struct Generator<'a> {
    /// The clock method, when this tree or a tree it uses has a timing node.
    clock: Option<proc_macro2::Ident>,
    /// The tree generated.
    tree: &'a Tree,
    /// For a tree with variables or ports, the type of the references to them that
    /// every method of its state takes (`__bt_v`, see `super::data`).
    data: Option<TokenStream>,
    /// Whether each tree of the program reads the clock ([`Program::clock_readers`]).
    clock_readers: &'a [bool],
    program: &'a Program,
    layout: &'a Layout<'a>,
    spans: &'a dyn SpanMap,
    /// The number of nodes in each node's subtree (itself included).
    sizes: Vec<usize>,
    /// The leaves bound, the element id type and the two generic parameter names.
    signature: (
        TokenStream,
        TokenStream,
        proc_macro2::Ident,
        proc_macro2::Ident,
    ),
    /// The names of the leaves and observer parameters.
    locals: (proc_macro2::Ident, proc_macro2::Ident),
    /// Methods holding large nodes, split out of `tick_with` (see [`SPLIT_NODES`]).
    methods: RefCell<Vec<TokenStream>>,
    /// The constants that the leaf calls pass.
    arg_consts: ArgConsts,
}

/// A node with more nodes than this below it gets a method of its own. One function per
/// tree would grow with the tree, and the optimiser's time grows faster than linearly
/// with the size of a function; methods of bounded size keep `cargo build --release`
/// linear in the tree. Smaller trees, the common case, stay one straight-line function.
const SPLIT_NODES: usize = 64;

/// A node with more children than this ticks them in methods, each holding at most this
/// many children (or, for very wide nodes, this many such methods). A sequence of 5,000
/// leaves as one block made rustc's debug build overflow its stack and the release
/// build's time and memory grow faster than the number of children; in bounded methods
/// both grow linearly. A chunk of a sequence or fallback is the same node on fewer
/// children: it returns the deciding child's status, having halted what that child
/// preempts, or the passing status when every child in it passed. The bound is that of
/// [`SPLIT_NODES`], so that nodes of up to 64 children (the fifty pairs of the tick
/// benchmarks) stay one straight-line function, as fast as before.
const CHUNK_CHILDREN: usize = SPLIT_NODES;

/// The size of every node's subtree, children before parents (ids are pre-order).
fn subtree_sizes(layout: &Layout<'_>) -> Vec<usize> {
    let mut sizes = vec![1; layout.nodes.len()];
    for id in (0..layout.nodes.len()).rev() {
        sizes[id] += layout.nodes[id]
            .children
            .iter()
            .map(|&c| sizes[c])
            .sum::<usize>();
    }
    sizes
}

const SUCCESS: &str = "Success";
const FAILURE: &str = "Failure";

fn status(name: &str) -> TokenStream {
    let rt = runtime();
    let name = proc_macro2::Ident::new(name, proc_macro2::Span::call_site());
    quote! { #rt::Status::#name }
}

impl Generator<'_> {
    /// The statements of node `id`: they leave its status in `__bt_s` and report it.
    /// A large node below the root is moved into a method of its own and called.
    fn node(&self, id: usize) -> TokenStream {
        let rt = runtime();
        if id == 0 || self.sizes[id] <= SPLIT_NODES {
            return self.node_inline(id);
        }
        let body = self.node_inline(id);
        let doc = format!(" Ticks node {id}, which is too large to inline into its parent.");
        let call = self.split_out(
            internal("__bt_node", id),
            &doc,
            quote! { #body __bt_s },
            quote! { #rt::Status },
            self.reads_prev(id).then(|| self.prev(id)),
        );
        quote! { let __bt_s = #call; }
    }

    /// Whether code in the region of node `id` may read the region's saved Running
    /// element: only when the region has elements.
    fn reads_prev(&self, id: usize) -> bool {
        self.layout.regions[self.layout.nodes[id].region]
    }

    /// Moves `body`, an expression of type `ret`, into a method `name` of its own and
    /// returns the call. The method gets the leaves and the observer, and `prev` (the
    /// saved Running element of the caller's region) when the body may read it.
    fn split_out(
        &self,
        name: proc_macro2::Ident,
        doc: &str,
        body: TokenStream,
        ret: TokenStream,
        prev: Option<proc_macro2::Ident>,
    ) -> TokenStream {
        let rt = runtime();
        let (vl, vo) = &self.locals;
        let (bound, id_ty, gl, go) = &self.signature;
        let (mut param, mut arg) = match &prev {
            Some(prev) => (quote! { , #prev: #id_ty }, quote! { , #prev }),
            None => (TokenStream::new(), TokenStream::new()),
        };
        if self.clock.is_some() {
            // The time of this tick, read at most once, shared with the caller.
            param
                .extend(quote! { , __bt_now: &mut ::core::option::Option<::core::time::Duration> });
            arg.extend(quote! { , __bt_now });
        }
        param.extend(self.vparam());
        arg.extend(self.varg());
        self.methods.borrow_mut().push(quote! {
            #[doc = #doc]
            #[inline(never)]
            fn #name<#gl: #bound, #go: #rt::Observer>(
                &mut self,
                #vl: &mut #gl,
                #vo: &mut #go
                #param
            ) -> #ret {
                #body
            }
        });
        quote! { self.#name(#vl, #vo #arg) }
    }

    /// The children of node `id` at `range` cut into at most [`CHUNK_CHILDREN`] runs of
    /// consecutive children; each run is `CHUNK_CHILDREN` long, but the last.
    fn chunks(range: std::ops::Range<usize>) -> Vec<std::ops::Range<usize>> {
        // Runs of a size that makes at most CHUNK_CHILDREN of them: one level of
        // methods per factor of CHUNK_CHILDREN in the number of children.
        let mut size = CHUNK_CHILDREN;
        while range.len().div_ceil(size) > CHUNK_CHILDREN {
            size *= CHUNK_CHILDREN;
        }
        (range.start..range.end)
            .step_by(size)
            .map(|start| start..(start + size).min(range.end))
            .collect()
    }

    /// The statements of node `id`, written out in place.
    fn node_inline(&self, id: usize) -> TokenStream {
        let rt = runtime();
        let (vl, vo) = &self.locals;
        let slot = &self.layout.nodes[id];
        let body = match slot.node {
            Node::Leaf {
                decl, args, span, ..
            } => {
                let decl_info = self.program.leaf(*decl);
                let method = checked_ident(&decl_info.name.name, self.spans.span(span));
                let args = self.args(id, args.len());
                match decl_info.kind {
                    LeafKind::Condition => quote! {
                        let __bt_s = #rt::Status::from_bool(#vl.#method(#(#args),*));
                    },
                    LeafKind::Action => self.action(id, decl_info, method, &args),
                }
            }
            Node::Subtree { tree, .. } => {
                let field = internal("__bt_s", slot.element.expect("subtree uses are elements"));
                let store = self.store(id);
                let now = self.clock_readers[*tree].then(|| quote! { , __bt_now });
                let tick = match (
                    self.program.trees[*tree].has_data(),
                    self.clock_readers[*tree],
                ) {
                    (true, _) => {
                        let ports = self.port_args(id);
                        quote! { self.#field.__bt_tick_ports(#vl, #vo #now #(, #ports)*) }
                    }
                    (false, true) => quote! { self.#field.__bt_tick_at(#vl, #vo, __bt_now) },
                    (false, false) => quote! { self.#field.tick_with(#vl, #vo) },
                };
                quote! {
                    let __bt_s = #tick;
                    #store
                }
            }
            Node::Sequence { memory, .. } => self.sequence(id, *memory, SUCCESS),
            Node::Fallback { memory, .. } => self.sequence(id, *memory, FAILURE),
            Node::Parallel {
                memory, threshold, ..
            } => self.parallel(id, *memory, *threshold),
            Node::Decorator { kind, .. } => self.decorator(id, *kind),
        };
        let node = int(id as u64);
        quote! {
            #body
            #vo.on_tick(Self::INFO, #node, __bt_s);
        }
    }

    /// The arguments of the leaf use `id`, as the names of their constants (see
    /// [`ArgConsts`]).
    fn args(&self, id: usize, count: usize) -> Vec<TokenStream> {
        let node = self.layout.nodes[id].node;
        let Node::Leaf { decl, .. } = node else {
            return Vec::new();
        };
        let decl = self.program.leaf(*decl);
        (0..count)
            .map(|i| match node.binding(i) {
                crate::ir::Binding::Const => {
                    let name = &self.arg_consts.names[&(id, i)];
                    match decl.mode(i) {
                        None => quote! { #name },
                        Some(_) => quote! { &#name },
                    }
                }
                binding => self.place(binding, decl.mode(i), &args_of(node)[i].span),
            })
            .collect()
    }

    /// `&*__bt_v.x` or `&mut *__bt_v.x`: the variable or port `binding` names, borrowed
    /// as a parameter of `mode` takes it, spanned at the argument `at` so that rustc's
    /// type errors land there.
    fn place(
        &self,
        binding: crate::ir::Binding,
        mode: Option<crate::ast::Mode>,
        at: &crate::ast::Span,
    ) -> TokenStream {
        let mut name = super::data::binding_field(self.tree, binding);
        let span = self.spans.span(at);
        name.set_span(span);
        // `__bt_v` keeps the call-site span, which the parameter has: an input token's
        // span would not see it (hygiene). The tokens around it carry the argument's.
        let borrow = match mode {
            Some(crate::ast::Mode::Out | crate::ast::Mode::InOut) => {
                quote::quote_spanned! { span=> &mut * }
            }
            _ => quote::quote_spanned! { span=> &* },
        };
        let dot = quote::quote_spanned! { span=> . };
        quote! { #borrow __bt_v #dot #name }
    }

    /// The references the subtree use `id` passes to the ports of the tree it uses, in
    /// the order of its ports: a variable or port of this tree, or a constant.
    fn port_args(&self, id: usize) -> Vec<TokenStream> {
        let node = self.layout.nodes[id].node;
        let Node::Subtree { tree, args, .. } = node else {
            return Vec::new();
        };
        let used = &self.program.trees[*tree];
        used.ports()
            .map(|p| match node.binding(p) {
                crate::ir::Binding::Const => {
                    let value = user_text(&args[p].text, &args[p].span, self.spans)
                        .expect("the parser accepts only literals and paths as arguments");
                    quote! { &#value }
                }
                binding => self.place(binding, used.mode(p), &args[p].span),
            })
            .collect()
    }

    /// `, __bt_v: &mut __BtRefs<'_>` for a tree with data, else nothing.
    fn vparam(&self) -> TokenStream {
        match &self.data {
            Some(refs) => quote! { , __bt_v: &mut #refs<'_> },
            None => TokenStream::new(),
        }
    }

    /// `, __bt_v` for a tree with data, else nothing.
    fn varg(&self) -> TokenStream {
        match &self.data {
            Some(_) => quote! { , __bt_v },
            None => TokenStream::new(),
        }
    }

    /// An action use: on a start (the use was not its region's Running element after
    /// the previous tick) its state, if it has one, becomes `Default::default()`, its
    /// start hook is called and the observer told; then the action is ticked.
    fn action(
        &self,
        id: usize,
        decl: &crate::ir::LeafDecl,
        method: proc_macro2::Ident,
        args: &[TokenStream],
    ) -> TokenStream {
        let (vl, vo) = &self.locals;
        let slot = &self.layout.nodes[id];
        let element = slot.element.expect("action uses are elements");
        let node = int(id as u64);
        let start = checked_ident(&format!("start_{}", decl.name.name), method.span());
        let store = self.store(id);
        let prev = self.prev(id);
        let element_lit = int(element);
        let Some(ty) = &decl.state else {
            return quote! {
                if #prev != #element_lit {
                    #vl.#start(#(#args),*);
                    #vo.on_start(Self::INFO, #node);
                }
                let __bt_s = #vl.#method(#(#args),*);
                #store
            };
        };
        let default = self.state_default(ty);
        let field = internal("__bt_u", element);
        // A resume finds the state its start stored; the `None` arm says so without a
        // panic path.
        quote! {
            let __bt_st = if #prev != #element_lit {
                let __bt_st = self.#field.insert(#default);
                #vl.#start(__bt_st, #(#args),*);
                #vo.on_start(Self::INFO, #node);
                __bt_st
            } else {
                match &mut self.#field {
                    ::core::option::Option::Some(__bt_st) => __bt_st,
                    __bt_none => __bt_none.insert(#default),
                }
            };
            let __bt_s = #vl.#method(__bt_st, #(#args),*);
            #store
        }
    }

    /// `<Type as Default>::default()` for a per-use state, every token at the state's type
    /// where it is declared: a type without `Default` is then one error, at that type,
    /// however many uses start and halt it (rustc reports an error once per span).
    fn state_default(&self, ty: &crate::ast::TypeText) -> TokenStream {
        let span = self.spans.span(&ty.span);
        let ty = user_text(&ty.text, &ty.span, self.spans).unwrap_or_else(|| quote! { () });
        quote::quote_spanned! { span=> <#ty as ::core::default::Default>::default() }
    }

    /// The time of this tick: read from the clock by the first timing node reached.
    fn now(&self) -> TokenStream {
        let (vl, _) = &self.locals;
        let clock = self
            .clock
            .as_ref()
            .expect("a tree with a timing node reads the clock");
        quote! {
            let __bt_t = *__bt_now.get_or_insert_with(|| #vl.#clock());
        }
    }

    /// `timeout(limit)`: the deadline is set at a start; a resume past it halts the
    /// child's Running element and fails without ticking the child.
    fn timeout(&self, id: usize, limit: std::time::Duration) -> TokenStream {
        let (vl, vo) = &self.locals;
        let slot = &self.layout.nodes[id];
        let field = internal("__bt_d", slot.element.expect("timing nodes are elements"));
        let running_before = self.in_range(id, slot.range.expect("an element's range holds it"));
        let prev = self.prev(id);
        let now = self.now();
        let limit = duration(limit);
        let child = self.node(slot.children[0]);
        let rt = runtime();
        let va = self.varg();
        quote! {
            #now
            let __bt_expired = if !(#running_before) {
                self.#field = __bt_t.saturating_add(#limit);
                false
            } else {
                __bt_t >= self.#field
            };
            let __bt_s = if __bt_expired {
                self.__bt_halt(#vl, #vo, #prev #va);
                #rt::Status::Failure
            } else {
                #child
                __bt_s
            };
        }
    }

    /// `delay(wait)`: the deadline is set at a start; until it passes the delay is its
    /// region's Running element, and from then on it ticks the child.
    fn delay(&self, id: usize, wait: std::time::Duration) -> TokenStream {
        let slot = &self.layout.nodes[id];
        let element = slot.element.expect("timing nodes are elements");
        let field = internal("__bt_d", element);
        let store = internal("__bt_r", slot.region);
        let prev = self.prev(id);
        let now = self.now();
        let wait = duration(wait);
        let element = int(element);
        // Once the child is Running the wait is over, whatever the clock says now.
        let child_running = match self.layout.children_range(id, 0) {
            Some(range) => self.in_range(id, range),
            None => quote! { false },
        };
        let child = self.node(slot.children[0]);
        let rt = runtime();
        quote! {
            #now
            let __bt_wait = if #child_running {
                false
            } else {
                if #prev != #element {
                    self.#field = __bt_t.saturating_add(#wait);
                }
                __bt_t < self.#field
            };
            let __bt_s = if __bt_wait {
                self.#store = #element;
                #rt::Status::Running
            } else {
                #child
                __bt_s
            };
        }
    }

    /// Records element `id` as its region's Running element when `__bt_s` is Running.
    fn store(&self, id: usize) -> TokenStream {
        let rt = runtime();
        let slot = &self.layout.nodes[id];
        let field = internal("__bt_r", slot.region);
        let element = int(slot.element.expect("only elements are stored"));
        quote! {
            if __bt_s == #rt::Status::Running {
                self.#field = #element;
            }
        }
    }

    fn prev(&self, id: usize) -> proc_macro2::Ident {
        internal("__bt_p", self.layout.nodes[id].region)
    }

    /// `prev` lies in `range`: plain comparisons, leaving out those the type makes true.
    fn in_range(&self, id: usize, (lo, hi): Range) -> TokenStream {
        let prev = self.prev(id);
        let max = match self.layout.id_type() {
            UInt::U8 => u32::from(u8::MAX),
            UInt::U16 => u32::from(u16::MAX),
            UInt::U32 => u32::MAX,
        };
        let (lo_lit, hi_lit) = (int(lo), int(hi));
        match (lo == hi, hi == max) {
            (true, _) => quote! { #prev == #lo_lit },
            (false, true) => quote! { #prev >= #lo_lit },
            (false, false) => quote! { #prev >= #lo_lit && #prev <= #hi_lit },
        }
    }

    /// A sequence (`pass` = Success) or a fallback (`pass` = Failure): the first child
    /// that does not return `pass` decides.
    fn sequence(&self, id: usize, memory: bool, pass: &str) -> TokenStream {
        let children = &self.layout.nodes[id].children;
        let body = self.sequence_children(id, memory, pass, 0..children.len());
        if children.len() == 1 {
            return body;
        }
        let label = Self::label(id);
        quote! {
            let __bt_s = #label: {
                #body
                __bt_s
            };
        }
    }

    fn label(id: usize) -> syn::Lifetime {
        syn::Lifetime::new(&format!("'__bt_n{id}"), proc_macro2::Span::call_site())
    }

    /// The statements that tick the children at `range` of the sequence or fallback
    /// `id`: written out, or, for more than [`CHUNK_CHILDREN`], as calls of chunks.
    fn sequence_children(
        &self,
        id: usize,
        memory: bool,
        pass_name: &str,
        range: std::ops::Range<usize>,
    ) -> TokenStream {
        let rt = runtime();
        let (vl, vo) = &self.locals;
        let children = &self.layout.nodes[id].children;
        let pass = status(pass_name);
        let label = Self::label(id);
        let last = children.len() - 1;
        if range.len() > CHUNK_CHILDREN {
            let mut body = TokenStream::new();
            for chunk in Self::chunks(range) {
                let (start, holds_last) = (chunk.start, chunk.end == children.len());
                let inner = self.sequence_children(id, memory, pass_name, chunk.clone());
                // Only the node's last child is not followed by a check that may break.
                // A chunk without it that does not break passed: each of its children
                // passed, or was skipped by a memory node as having passed before.
                let inner = if chunk.len() == 1 && holds_last {
                    quote! { #inner __bt_s }
                } else if holds_last {
                    quote! { #label: { #inner __bt_s } }
                } else {
                    quote! { #label: { #inner #pass } }
                };
                let prev = self.reads_prev(id).then(|| self.prev(id));
                let keep = prev.as_ref().map(|prev| quote! { let _ = #prev; });
                let doc = format!(
                    " Ticks children {start} to {} of node {id}, too many to inline.",
                    chunk.end - 1
                );
                let call = self.split_out(
                    internal("__bt_chunk", format!("{id}_{start}_{}", chunk.end)),
                    &doc,
                    quote! { #keep #inner },
                    quote! { #rt::Status },
                    prev,
                );
                body.extend(if holds_last {
                    quote! { let __bt_s = #call; }
                } else {
                    quote! {
                        let __bt_s = #call;
                        if __bt_s != #pass {
                            break #label __bt_s;
                        }
                    }
                });
            }
            return body;
        }
        let mut body = TokenStream::new();
        for (i, &child) in children
            .iter()
            .enumerate()
            .take(range.end)
            .skip(range.start)
        {
            let code = self.node(child);
            if i == last {
                body.extend(code);
                break;
            }
            let later = self.layout.children_range(id, i + 1);
            // A reactive node halts the element that was Running to the right of the
            // deciding child. A memory node never needs to: it resumed at the child that
            // held the Running element, so nothing to the right of it can be Running.
            let halt = match later {
                Some(range) if !memory => {
                    let check = self.in_range(id, range);
                    let prev = self.prev(id);
                    let va = self.varg();
                    quote! {
                        if #check {
                            self.__bt_halt(#vl, #vo, #prev #va);
                        }
                    }
                }
                _ => TokenStream::new(),
            };
            let step = quote! {
                #code
                if __bt_s != #pass {
                    #halt
                    break #label __bt_s;
                }
            };
            // A memory node skips the children before the one it resumes at.
            match later {
                Some(range) if memory => {
                    let check = self.in_range(id, range);
                    body.extend(quote! {
                        if !(#check) {
                            #step
                        }
                    });
                }
                _ => body.extend(step),
            }
        }
        body
    }

    /// `parallel(M)`; with `memory`, `parallel*(M)`, whose children that finished keep
    /// their result in `__bt_m` and are not ticked again while the parallel runs.
    fn parallel(&self, id: usize, memory: bool, threshold: usize) -> TokenStream {
        let rt = runtime();
        let count = primitive("usize");
        let (vl, vo) = &self.locals;
        let slot = &self.layout.nodes[id];
        let element = slot.element.expect("parallel nodes are elements");
        let mut body = TokenStream::new();
        if memory {
            // The results belong to a run that is over unless this node was Running.
            let results = internal("__bt_m", element);
            let n = int(slot.children.len() as u64);
            let running_before = self.in_range(id, (element, element));
            body.extend(quote! {
                if !(#running_before) {
                    self.#results = [::core::option::Option::None; #n];
                }
            });
        }
        body.extend(self.parallel_children(id, memory, 0..slot.children.len()));
        let element = int(element);
        let va = self.varg();
        let halt = slot
            .child_regions
            .iter()
            .any(|&r| self.layout.regions[r])
            .then(|| quote! { self.__bt_halt(#vl, #vo, #element #va); });
        let needed = int(threshold as u64);
        let tolerated = int((slot.children.len() - threshold) as u64);
        let store = internal("__bt_r", slot.region);
        // A block, so that a nested parallel's counts do not shadow these.
        quote! {
            let __bt_s = {
                let mut __bt_ok: #count = 0;
                let mut __bt_ko: #count = 0;
                #body
                if __bt_ok >= #needed {
                    #halt
                    #rt::Status::Success
                } else if __bt_ko > #tolerated {
                    #halt
                    #rt::Status::Failure
                } else {
                    self.#store = #element;
                    #rt::Status::Running
                }
            };
        }
    }

    /// The statements that tick the children at `range` of the parallel `id` and count
    /// their results into `__bt_ok` and `__bt_ko`: written out, or, for more than
    /// [`CHUNK_CHILDREN`], as calls of chunks that return their counts.
    fn parallel_children(
        &self,
        id: usize,
        memory: bool,
        range: std::ops::Range<usize>,
    ) -> TokenStream {
        let rt = runtime();
        let slot = &self.layout.nodes[id];
        let mut body = TokenStream::new();
        if range.len() > CHUNK_CHILDREN {
            let count = primitive("usize");
            for chunk in Self::chunks(range) {
                let start = chunk.start;
                let inner = self.parallel_children(id, memory, chunk.clone());
                let doc = format!(
                    " Ticks children {start} to {} of node {id}, too many to inline.",
                    chunk.end - 1
                );
                // Each child of a parallel has a region of its own: no `prev` to pass.
                let call = self.split_out(
                    internal("__bt_chunk", format!("{id}_{start}_{}", chunk.end)),
                    &doc,
                    quote! {
                        let mut __bt_ok: #count = 0;
                        let mut __bt_ko: #count = 0;
                        #inner
                        (__bt_ok, __bt_ko)
                    },
                    quote! { (#count, #count) },
                    None,
                );
                body.extend(quote! {
                    let (__bt_a, __bt_b) = #call;
                    __bt_ok += __bt_a;
                    __bt_ko += __bt_b;
                });
            }
            return body;
        }
        let children = slot.children.iter().zip(&slot.child_regions).enumerate();
        for (i, (&child, &region)) in children.take(range.end).skip(range.start) {
            let mut code = TokenStream::new();
            if self.layout.regions[region] {
                let (prev, field) = (internal("__bt_p", region), internal("__bt_r", region));
                code.extend(quote! {
                    let #prev = self.#field;
                    self.#field = 0;
                });
            }
            code.extend(self.node(child));
            if memory {
                // A child that finished keeps its result until the parallel finishes.
                let results =
                    internal("__bt_m", slot.element.expect("parallel nodes are elements"));
                let i = int(i as u64);
                code = quote! {
                    let __bt_s = match self.#results[#i] {
                        ::core::option::Option::Some(__bt_s) => __bt_s,
                        ::core::option::Option::None => {
                            #code
                            if __bt_s != #rt::Status::Running {
                                self.#results[#i] = ::core::option::Option::Some(__bt_s);
                            }
                            __bt_s
                        }
                    };
                };
            }
            body.extend(quote! {
                #code
                match __bt_s {
                    #rt::Status::Success => __bt_ok += 1,
                    #rt::Status::Failure => __bt_ko += 1,
                    #rt::Status::Running => {}
                }
            });
        }
        body
    }

    fn decorator(&self, id: usize, kind: Decorator) -> TokenStream {
        let rt = runtime();
        let slot = &self.layout.nodes[id];
        let child = || self.node(slot.children[0]);
        let (counted, again, n) = match kind {
            Decorator::Timeout(limit) => return self.timeout(id, limit),
            Decorator::Delay(wait) => return self.delay(id, wait),
            Decorator::Invert => {
                let child = child();
                return quote! {
                    #child
                    let __bt_s = match __bt_s {
                        #rt::Status::Success => #rt::Status::Failure,
                        #rt::Status::Failure => #rt::Status::Success,
                        #rt::Status::Running => #rt::Status::Running,
                    };
                };
            }
            Decorator::ForceSuccess | Decorator::ForceFailure => {
                let child = child();
                let to = status(if kind == Decorator::ForceSuccess {
                    SUCCESS
                } else {
                    FAILURE
                });
                return quote! {
                    #child
                    let __bt_s = match __bt_s {
                        #rt::Status::Running => #rt::Status::Running,
                        _ => #to,
                    };
                };
            }
            Decorator::Retry(n) => (status(FAILURE), status(FAILURE), n),
            Decorator::Repeat(n) => (status(SUCCESS), status(SUCCESS), n),
        };
        let child = child();
        let element = slot.element.expect("retry and repeat are elements");
        let counter = internal("__bt_c", element);
        let store = internal("__bt_r", slot.region);
        let range = slot.range.expect("an element's range holds it");
        let running_before = self.in_range(id, range);
        let (element, n) = (int(element), int(n));
        // The count belongs to a run that is over unless this node was Running.
        quote! {
            if !(#running_before) {
                self.#counter = 0;
            }
            #child
            let __bt_s = if __bt_s == #counted {
                self.#counter += 1;
                if self.#counter < #n {
                    self.#store = #element;
                    #rt::Status::Running
                } else {
                    #again
                }
            } else {
                __bt_s
            };
        }
    }

    /// `__bt_halt(id)`: halts element `id`, which was Running.
    fn halt_fn(
        &self,
        bound: &TokenStream,
        id_ty: &TokenStream,
        (gl, go): (&proc_macro2::Ident, &proc_macro2::Ident),
    ) -> TokenStream {
        let rt = runtime();
        let (vl, vo) = &self.locals;
        let arms: Vec<TokenStream> = self
            .layout
            .nodes
            .iter()
            .enumerate()
            .filter_map(|(node, slot)| {
                let element = int(slot.element?);
                let body = match slot.node {
                    Node::Leaf {
                decl, args, span, ..
            } => {
                        let decl = self.program.leaf(*decl);
                        if decl.kind == LeafKind::Condition {
                            return None;
                        }
                        let halt = checked_ident(
                            &format!("halt_{}", decl.name.name),
                            self.spans.span(span),
                        );
                        let args = self.args(node, args.len());
                        let node = int(node as u64);
                        // A use is halted only while Running, so after its start: its
                        // state is there.
                        let call = match decl.state {
                            Some(_) => {
                                let field = internal("__bt_u", slot.element?);
                                quote! {
                                    if let ::core::option::Option::Some(__bt_st) = &mut self.#field {
                                        #vl.#halt(__bt_st, #(#args),*);
                                    }
                                }
                            }
                            None => quote! { #vl.#halt(#(#args),*); },
                        };
                        quote! {
                            #call
                            #vo.on_halt(Self::INFO, #node);
                        }
                    }
                    Node::Subtree { tree, .. } if self.program.trees[*tree].has_data() => {
                        let field = internal("__bt_s", slot.element?);
                        let ports = self.port_args(node);
                        quote! { self.#field.__bt_halt_ports(#vl, #vo #(, #ports)*); }
                    }
                    Node::Subtree { .. } => {
                        let field = internal("__bt_s", slot.element?);
                        quote! { self.#field.halt_with(#vl, #vo); }
                    }
                    Node::Parallel { .. } => {
                        let regions = slot
                            .child_regions
                            .iter()
                            .filter(|&&r| self.layout.regions[r]);
                        let va = self.varg();
                        let halts = regions.map(|&r| {
                            let field = internal("__bt_r", r);
                            quote! {
                                let __bt_child = self.#field;
                                self.#field = 0;
                                if __bt_child != 0 {
                                    self.__bt_halt(#vl, #vo, __bt_child #va);
                                }
                            }
                        });
                        quote! { #(#halts)* }
                    }
                    // A retry or repeat waiting for its next attempt has nothing Running.
                    _ => return None,
                };
                Some(quote! { #element => { #body } })
            })
            .collect();
        let body = if arms.is_empty() {
            quote! { let _ = (#vl, #vo, __bt_id); }
        } else {
            quote! {
                match __bt_id {
                    #(#arms)*
                    _ => {}
                }
            }
        };
        let vp = self.vparam();
        quote! {
            /// Halts element `__bt_id`, the Running one of its region.
            fn __bt_halt<#gl: #bound, #go: #rt::Observer>(
                &mut self,
                #vl: &mut #gl,
                #vo: &mut #go,
                __bt_id: #id_ty
                #vp
            ) {
                #body
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{CHUNK_CHILDREN, Generator};

    #[test]
    fn chunks_cover_the_children_in_at_most_chunk_children_runs() {
        for n in [CHUNK_CHILDREN + 1, 100, 1024, 1025, 5000, 40_000] {
            let chunks = Generator::chunks(3..3 + n);
            assert!(
                chunks.len() <= CHUNK_CHILDREN,
                "{n}: {} chunks",
                chunks.len()
            );
            assert_eq!(chunks.first().unwrap().start, 3);
            assert_eq!(chunks.last().unwrap().end, 3 + n);
            assert!(chunks.windows(2).all(|w| w[0].end == w[1].start), "{n}");
        }
        assert_eq!(Generator::chunks(0..100).len(), 2);
        assert_eq!(Generator::chunks(0..5000).len(), 2);
        assert_eq!(Generator::chunks(0..5000)[0], 0..4096);
    }
}
