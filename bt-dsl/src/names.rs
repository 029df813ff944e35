//! Words: the language's keywords, the words users bring from other behavior-tree
//! libraries, "did you mean" suggestions, and the naming style.

/// The words that begin a control node.
pub const CONTROL_KEYWORDS: &[&str] = &["sequence", "fallback", "parallel"];

/// The decorator keywords.
pub const DECORATOR_KEYWORDS: &[&str] = &[
    "invert",
    "force_success",
    "force_failure",
    "retry",
    "repeat",
    "timeout",
    "delay",
];

/// Words that cannot name a leaf or a tree.
pub const RESERVED: &[&str] = &[
    "tree",
    "leaves",
    "pub",
    "condition",
    "action",
    "sequence",
    "fallback",
    "parallel",
    "invert",
    "force_success",
    "force_failure",
    "retry",
    "repeat",
    "timeout",
    "delay",
    "true",
    "false",
];

/// Words that begin an item, besides the ones in [`RESERVED`]: the parser starts a new
/// item at them, so they cannot name a leaf or a tree either.
pub const ITEM_KEYWORDS: &[&str] = &["import", "assert"];

/// Rust's strict and reserved keywords: they cannot name a method, parameter or type.
pub const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub",
    "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "gen", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
];

/// Whether the generated code can use `name` as it is for a Rust item, method or
/// parameter: an identifier that is not a keyword (raw identifiers would hide the
/// mistake, and `self`, `Self`, `super`, `crate` cannot even be raw) and not `_`.
///
/// Resolution reports every name for which this is false, and the code generator builds
/// identifiers only from names for which it is true: the one test both sides share.
pub fn is_rust_identifier(name: &str) -> bool {
    !RUST_KEYWORDS.contains(&name) && syn::parse_str::<syn::Ident>(name).is_ok()
}

/// What other behavior-tree libraries call our nodes, in lower case without `_`, and our word.
const FOREIGN: &[(&str, &str)] = &[
    ("selector", "fallback"),
    ("reactiveselector", "fallback"),
    ("priority", "fallback"),
    ("reactivefallback", "fallback"),
    ("select", "fallback"),
    ("fallbackstar", "fallback*"),
    ("memoryfallback", "fallback*"),
    ("memselector", "fallback*"),
    ("reactivesequence", "sequence"),
    ("seq", "sequence"),
    ("sequencestar", "sequence*"),
    ("memorysequence", "sequence*"),
    ("memsequence", "sequence*"),
    ("parallelall", "parallel"),
    ("inverter", "invert"),
    ("not", "invert"),
    ("negate", "invert"),
    ("forcesuccess", "force_success"),
    ("succeeder", "force_success"),
    ("alwayssucceed", "force_success"),
    ("forcefailure", "force_failure"),
    ("alwaysfail", "force_failure"),
    ("failer", "force_failure"),
    ("retryuntilsuccessful", "retry"),
    ("retryuntilsuccess", "retry"),
    ("retry", "retry"),
    ("repeater", "repeat"),
    ("repeat", "repeat"),
    ("loop", "repeat"),
    ("timeout", "timeout"),
    ("delay", "delay"),
    ("wait", "delay"),
];

/// Our word for a keyword of another library or a differently-cased one of ours
/// (`selector`, `ReactiveSequence`, `Sequence` → `fallback`, `sequence`, `sequence`).
pub fn foreign_keyword(word: &str) -> Option<&'static str> {
    let folded: String = word
        .chars()
        .filter(|&c| c != '_')
        .flat_map(char::to_lowercase)
        .collect();
    if let Some(&(_, ours)) = FOREIGN.iter().find(|(theirs, _)| *theirs == folded) {
        return Some(ours);
    }
    CONTROL_KEYWORDS
        .iter()
        .chain(DECORATOR_KEYWORDS)
        .find(|ours| ours.replace('_', "") == folded && **ours != word)
        .copied()
}

/// The Levenshtein distance between two words, in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = if ca == cb {
                diagonal
            } else {
                1 + diagonal.min(above).min(row[j])
            };
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The candidate closest to `word`, if it is close enough to be a likely typo: at most
/// a third of the word's length away (at least one edit), or equal ignoring case.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .filter(|candidate| *candidate != word)
        .map(|candidate| {
            let distance = if candidate.eq_ignore_ascii_case(word) {
                0
            } else {
                edit_distance(word, candidate)
            };
            (distance, candidate)
        })
        .filter(|&(distance, _)| distance <= limit)
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, candidate)| candidate)
}

/// Whether `name` is snake_case: lower-case letters, digits and single underscores.
pub fn is_snake_case(name: &str) -> bool {
    let trimmed = name.trim_start_matches('_');
    !trimmed.is_empty()
        && !trimmed.contains("__")
        && trimmed
            .chars()
            .all(|c| c.is_lowercase() || c.is_ascii_digit() || c == '_' || !c.is_alphabetic())
}

/// Whether `name` is UpperCamelCase: starts with a capital and has no underscores.
pub fn is_upper_camel_case(name: &str) -> bool {
    name.chars().next().is_some_and(char::is_uppercase) && !name.contains('_')
}

/// `name` in snake_case (`PickObject` → `pick_object`).
pub fn to_snake_case(name: &str) -> String {
    let mut out = String::new();
    let mut previous_lower = false;
    for c in name.chars() {
        if c.is_uppercase() {
            if previous_lower {
                out.push('_');
            }
            out.extend(c.to_lowercase());
            previous_lower = false;
        } else {
            previous_lower = c.is_lowercase() || c.is_ascii_digit();
            out.push(c);
        }
    }
    out
}

/// `name` in UpperCamelCase (`pick_and_place` → `PickAndPlace`).
pub fn to_upper_camel_case(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map(|first| first.to_uppercase().chain(chars).collect::<String>())
                .unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn foreign_words_point_to_ours() {
        assert_eq!(foreign_keyword("selector"), Some("fallback"));
        assert_eq!(foreign_keyword("ReactiveSequence"), Some("sequence"));
        assert_eq!(foreign_keyword("reactive_sequence"), Some("sequence"));
        assert_eq!(foreign_keyword("Sequence"), Some("sequence"));
        assert_eq!(foreign_keyword("inverter"), Some("invert"));
        assert_eq!(foreign_keyword("ForceSuccess"), Some("force_success"));
        assert_eq!(foreign_keyword("sequence"), None);
        assert_eq!(foreign_keyword("approach"), None);
    }

    #[test]
    fn rust_identifiers() {
        for name in ["a", "_a", "__", "Robot", "grüßen", "halt_x"] {
            assert!(is_rust_identifier(name), "{name}");
        }
        for name in [
            "_", "self", "Self", "super", "crate", "move", "gen", "", "a b", "1a",
        ] {
            assert!(!is_rust_identifier(name), "{name}");
        }
    }

    #[test]
    fn suggestions_are_close_words_only() {
        assert_eq!(
            did_you_mean("objct_close", ["object_close", "pick"]),
            Some("object_close")
        );
        assert_eq!(did_you_mean("xyz", ["object_close"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn naming_style() {
        assert!(is_snake_case("object_close"));
        assert!(!is_snake_case("ObjectClose"));
        assert!(is_upper_camel_case("PickAndPlace"));
        assert!(!is_upper_camel_case("pick_and_place"));
        assert_eq!(to_snake_case("PickObject"), "pick_object");
        assert_eq!(to_upper_camel_case("pick_and_place"), "PickAndPlace");
    }
}
