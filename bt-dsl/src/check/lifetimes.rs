//! Lifetimes in the types of parameters and states.
//!
//! The generated trait, structs and functions declare no lifetime parameters, so a type
//! that names one (`&'a str`) fails in every place the type is written: rustc then
//! reports the same undeclared lifetime several times, at the macro call. One error at
//! the type says it once, and `btc check` sees it too.

use proc_macro2::{TokenStream, TokenTree};

use crate::ast::{Ident, TypeText};
use crate::diagnostic::{Code, Diagnostic};
use crate::ir::Program;

/// Reports each parameter or state type that names a lifetime other than `'static`.
pub fn check(program: &Program, diagnostics: &mut Vec<Diagnostic>) {
    if let Some(leaves) = &program.leaves {
        for decl in &leaves.decls {
            for (name, ty) in &decl.params {
                check_type(&decl.name, Some(name), ty, diagnostics);
            }
            if let Some(state) = &decl.state {
                check_type(&decl.name, None, state, diagnostics);
            }
        }
    }
    for tree in &program.trees {
        for (name, ty) in &tree.params {
            check_type(&tree.name, Some(name), ty, diagnostics);
        }
    }
}

/// Whether a parameter or the state of `decl` names a lifetime other than `'static`
/// (reported by this check): code written for it would fail again, the same way.
pub fn names_lifetime(decl: &crate::ast::LeafDecl) -> bool {
    let named = |ty: &TypeText| !undeclared(&ty.text).is_empty();
    decl.params.iter().any(|param| named(&param.ty)) || decl.state.as_ref().is_some_and(named)
}

/// The lifetimes other than `'static` that the type `text` names, each once; none for
/// a type that does not parse (E0116 already).
fn undeclared(text: &str) -> Vec<String> {
    let Ok(tokens) = text.parse::<TokenStream>() else {
        return Vec::new();
    };
    let mut all = Vec::new();
    lifetimes(tokens, &mut all);
    let mut named: Vec<String> = Vec::new();
    for lifetime in all {
        if lifetime != "'static" && !named.contains(&lifetime) {
            named.push(lifetime);
        }
    }
    named
}

/// The check of the type `ty` of the parameter `param` of `owner` (its state when `None`).
fn check_type(
    owner: &Ident,
    param: Option<&Ident>,
    ty: &TypeText,
    diagnostics: &mut Vec<Diagnostic>,
) {
    let named = undeclared(&ty.text);
    let Some(first) = named.first() else {
        return;
    };
    let what = match param {
        Some(param) => format!("the type of `{}` of `{}`", param.name, owner.name),
        None => format!("the state of `{}`", owner.name),
    };
    let names: Vec<String> = named.iter().map(|l| format!("`{l}`")).collect();
    diagnostics.push(
        Diagnostic::new(
            Code::InvalidType,
            format!(
                "{what}, `{}`, names the lifetime {}, which the generated code does not declare",
                ty.text,
                names.join(", ")
            ),
            ty.span.clone(),
            format!("`{first}` is not declared"),
        )
        .with_help(format!(
            "the generated trait and structs have no lifetime parameters: write `'static` for `{first}`, or use an owned type (`String` for `&{first} str`)"
        )),
    );
}

/// The lifetimes in `tokens`, in order: a `'` joined to the identifier after it.
fn lifetimes(tokens: TokenStream, out: &mut Vec<String>) {
    let mut tokens = tokens.into_iter().peekable();
    while let Some(token) = tokens.next() {
        match token {
            TokenTree::Group(group) => lifetimes(group.stream(), out),
            TokenTree::Punct(punct) if punct.as_char() == '\'' => {
                if let Some(TokenTree::Ident(ident)) = tokens.peek() {
                    out.push(format!("'{ident}"));
                    tokens.next();
                }
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Code;

    fn lifetime_errors(source: &str) -> Vec<(String, String)> {
        let compilation = crate::compile(source);
        compilation
            .diagnostics
            .iter()
            .filter(|d| d.code == Code::InvalidType)
            .map(|d| (source[d.span()].to_owned(), d.message.clone()))
            .collect()
    }

    #[test]
    fn a_named_lifetime_in_a_parameter_type_is_one_error_at_the_type() {
        let errors = lifetime_errors(
            "leaves L { action say(text: &'a str, n: u8) action keep state Vec<&'b str> action fine(t: &'static str) }\n\
             tree T(word: Option<&'c [&'c u8]>) { sequence { say(\"x\", 1) say(\"y\", 2) keep fine(\"z\") } }\n\
             tree Main { T(None) }",
        );
        let spans: Vec<&str> = errors.iter().map(|(span, _)| span.as_str()).collect();
        assert_eq!(
            spans,
            ["&'a str", "Vec<&'b str>", "Option<&'c [&'c u8]>"],
            "{errors:?}"
        );
        assert_eq!(
            errors[0].1,
            "the type of `text` of `say`, `&'a str`, names the lifetime `'a`, which the generated code does not declare"
        );
        assert!(errors[1].1.starts_with("the state of `keep`"), "{errors:?}");
        assert!(
            errors[2].1.contains("the lifetime `'c`, which"),
            "{errors:?}"
        );
    }

    #[test]
    fn the_skeleton_after_the_error_leaves_out_the_leaf_so_rustc_says_nothing_more() {
        let source = "leaves L { action say(text: &'a str) action keep state Vec<&'b str> action go(n: &'static u8) }\n\
                      tree T { sequence { say(\"x\") keep go(&1) } }";
        let (file, _) = crate::parse::parse(source, crate::MAX_DEPTH);
        let skeleton = crate::codegen::skeleton(&file, &crate::codegen::CallSite).to_string();
        assert!(
            !skeleton.contains("'a") && !skeleton.contains("'b"),
            "{skeleton}"
        );
        assert!(
            !skeleton.contains("fn say") && !skeleton.contains("fn keep"),
            "{skeleton}"
        );
        assert!(skeleton.contains("fn go"), "{skeleton}");
    }
}
