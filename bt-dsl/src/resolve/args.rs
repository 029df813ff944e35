//! Checking literal arguments against primitive parameter types.
//!
//! Only what is certain is checked here: a literal that no value of a primitive type
//! can hold (a string for `u32`, `-1` or `-0` for `u8`, `300` for `u8`, `1e39` for
//! `f32`, a float for `bool`).
//! Paths (`Hand::Left`, `MAX`) and non-primitive types are left to rustc, whose errors
//! land on the argument's tokens.

use crate::ast::{Arg, ArgKind, Ident, TypeText};
use crate::diagnostic::{Code, Diagnostic};

/// The primitive types an argument literal can be checked against.
enum Primitive {
    /// An integer type: signed or not, and its width in bits.
    Int {
        signed: bool,
        bits: u32,
    },
    /// `f32` or `f64`.
    Float {
        /// Whether it is `f32`.
        single: bool,
    },
    Bool,
    Char,
    Str,
}

fn primitive(ty: &str) -> Option<Primitive> {
    let ty = ty
        .trim_start_matches("::core::primitive::")
        .trim_start_matches("core::primitive::");
    let ty = ty
        .trim_start_matches("::std::primitive::")
        .trim_start_matches("std::primitive::");
    Some(match ty {
        "u8" => Primitive::Int {
            signed: false,
            bits: 8,
        },
        "u16" => Primitive::Int {
            signed: false,
            bits: 16,
        },
        "u32" => Primitive::Int {
            signed: false,
            bits: 32,
        },
        "u64" | "usize" => Primitive::Int {
            signed: false,
            bits: 64,
        },
        "u128" => Primitive::Int {
            signed: false,
            bits: 128,
        },
        "i8" => Primitive::Int {
            signed: true,
            bits: 8,
        },
        "i16" => Primitive::Int {
            signed: true,
            bits: 16,
        },
        "i32" => Primitive::Int {
            signed: true,
            bits: 32,
        },
        "i64" | "isize" => Primitive::Int {
            signed: true,
            bits: 64,
        },
        "i128" => Primitive::Int {
            signed: true,
            bits: 128,
        },
        "f32" => Primitive::Float { single: true },
        "f64" => Primitive::Float { single: false },
        "bool" => Primitive::Bool,
        "char" => Primitive::Char,
        "&str" | "&'static str" => Primitive::Str,
        _ => return None,
    })
}

fn describe(arg: &Arg) -> &'static str {
    match arg.kind {
        ArgKind::Int { negative: true, .. } => "a negative integer",
        ArgKind::Int { .. } => "an integer",
        ArgKind::Float { .. } => "a floating-point number",
        ArgKind::Str => "a string",
        ArgKind::Char => "a character",
        ArgKind::Bool(_) => "a boolean",
        ArgKind::Path => "a path",
    }
}

fn fits(arg: &Arg, ty: &str, primitive: &Primitive) -> Result<(), String> {
    let suffix_ok = |suffix: &Option<String>| match suffix {
        Some(suffix) if suffix != ty => Err(format!("the suffix says `{suffix}`")),
        _ => Ok(()),
    };
    match (primitive, &arg.kind) {
        (_, ArgKind::Path) => Ok(()),
        (
            Primitive::Int { signed, bits },
            ArgKind::Int {
                negative,
                value,
                suffix,
            },
        ) => {
            suffix_ok(suffix)?;
            let max = |bits: u32| {
                if bits == 128 {
                    u128::MAX
                } else {
                    (1u128 << bits) - 1
                }
            };
            let limit = match (signed, negative) {
                // Even `-0`: Rust has no unary minus for unsigned types.
                (false, true) => {
                    return Err(format!(
                        "`{ty}` is unsigned and takes no sign, not even `-0`"
                    ));
                }
                (false, _) => max(*bits),
                (true, false) => max(bits - 1),
                (true, true) => max(bits - 1) + 1,
            };
            match value {
                Some(value) if *value <= limit => Ok(()),
                _ => {
                    let high = max(bits - u32::from(*signed));
                    let low = if *signed {
                        format!("-{}", high + 1)
                    } else {
                        "0".to_owned()
                    };
                    Err(format!("a `{ty}` holds {low} to {high}"))
                }
            }
        }
        (Primitive::Float { single }, ArgKind::Float { suffix }) => {
            suffix_ok(suffix)?;
            if finite(&arg.text, *single) {
                Ok(())
            } else {
                let max = if *single {
                    format!("{:e}", f32::MAX)
                } else {
                    format!("{:e}", f64::MAX)
                };
                Err(format!(
                    "an `{ty}` holds at most {max} in magnitude; this would be infinity"
                ))
            }
        }
        (Primitive::Float { .. }, ArgKind::Int { .. }) => {
            Err(format!("write `{}.0` for a `{ty}`", arg.text))
        }
        (Primitive::Bool, ArgKind::Bool(_))
        | (Primitive::Char, ArgKind::Char)
        | (Primitive::Str, ArgKind::Str) => Ok(()),
        _ => Err(format!("{} cannot be a `{ty}`", describe(arg))),
    }
}

/// Whether the float literal `text` (a sign, `_` separators and a suffix allowed) is a
/// finite `f32` (`single`) or `f64`, as Rust rounds it. Text Rust's parser does not
/// take is given the benefit of the doubt: rustc judges it.
fn finite(text: &str, single: bool) -> bool {
    // The magnitude starts at the first digit, after the sign and any space after it.
    let magnitude = text
        .find(|c: char| c.is_ascii_digit())
        .map_or("", |at| &text[at..]);
    let digits: String = magnitude
        .trim_end_matches("f32")
        .trim_end_matches("f64")
        .chars()
        .filter(|&c| c != '_')
        .collect();
    if single {
        digits.parse::<f32>().map_or(true, f32::is_finite)
    } else {
        digits.parse::<f64>().map_or(true, f64::is_finite)
    }
}

/// A diagnostic when the literal `arg` is not one Rust accepts. The grammar takes any
/// escape (`"\q"`, `'\u{110000}'`) and a radix prefix without digits (`0x`), and the
/// generated code could not hold them.
pub fn check_literal(arg: &Arg) -> Option<Diagnostic> {
    if let Some(diagnostic) = check_path(arg) {
        return Some(diagnostic);
    }
    let (what, help) = match arg.kind {
        ArgKind::Str | ArgKind::Char => (
            describe(arg),
            "escapes are `\\n`, `\\r`, `\\t`, `\\\\`, `\\0`, `\\'`, `\\\"`, `\\x00` to `\\x7F` and `\\u{...}` naming a character",
        ),
        ArgKind::Int { .. } | ArgKind::Float { .. } => (
            describe(arg),
            "a `0x`, `0o` or `0b` prefix needs digits of its base after it",
        ),
        ArgKind::Bool(_) | ArgKind::Path => return None,
    };
    if arg.text.parse::<proc_macro2::TokenStream>().is_ok() {
        return None;
    }
    Some(
        Diagnostic::new(
            Code::Syntax,
            format!("`{}` is not a valid Rust literal", arg.text),
            arg.span.clone(),
            format!("{what} Rust does not accept"),
        )
        .with_help(help),
    )
}

/// Whether only rustc can tell that `arg` has the type `ty`: a path, or a literal for a
/// type that is not a primitive this module knows.
pub(crate) fn left_to_rustc(arg: &Arg, ty: &str) -> bool {
    arg.kind == ArgKind::Path || primitive(ty).is_none()
}

/// A diagnostic when the literal `arg` cannot be a value of `param`'s type, a parameter
/// of the leaf or tree `owner`.
pub fn check(arg: &Arg, param: &Ident, ty: &TypeText, owner: &str) -> Option<Diagnostic> {
    let primitive = primitive(&ty.text)?;
    let reason = fits(arg, &ty.text, &primitive).err()?;
    Some(
        Diagnostic::new(
            Code::ArgumentType,
            format!(
                "`{}` does not fit the parameter `{}: {}` of `{}`",
                arg.text, param.name, ty.text, owner
            ),
            arg.span.clone(),
            format!("{} here", describe(arg)),
        )
        .with_label(ty.span.clone(), "the parameter's type")
        .with_help(reason),
    )
}

/// A path argument that would name the generated code's own items: `self` is the tree,
/// `Self::INFO` its node table. Arguments are evaluated inside the tree's methods, so
/// such a path compiles and silently means something else than the user meant.
fn check_path(arg: &Arg) -> Option<Diagnostic> {
    if arg.kind != ArgKind::Path {
        return None;
    }
    let first = arg
        .text
        .trim_start_matches("::")
        .split("::")
        .next()
        .unwrap_or("");
    (first == "self" || first == "Self").then(|| {
        Diagnostic::new(
            Code::RustKeyword,
            format!("`{first}` cannot begin an argument"),
            arg.span.clone(),
            "a Rust keyword",
        )
        .with_help(format!(
            "arguments are evaluated inside the generated tree, where `{first}` is the tree itself; \
             name the item by its path (`crate::...` or its own name)"
        ))
    })
}
