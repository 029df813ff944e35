//! Turning pest's errors into diagnostics in the language's own words.

use pest::error::{ErrorVariant, InputLocation};

use super::Rule;
use crate::diagnostic::{Code, Diagnostic};
use crate::names;

const ITEM: &str = "an item — `tree Name { .. }`, `leaves Name { .. }` or `import \"file.bt\"`";
const NODE: &str = "a node — `sequence`, `fallback`, `parallel(M)`, a decorator or a leaf name";

/// What the user should have written where pest expected `rule`; `None` for rules
/// that only ever appear together with a better-worded one.
fn expected_words(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::node
        | Rule::node_base
        | Rule::control
        | Rule::use_
        | Rule::decorator_prefix
        | Rule::decorator_kw => NODE,
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen | Rule::args | Rule::params => "`(`",
        Rule::rparen => "`)`",
        Rule::comma => "`,`",
        Rule::rangle => "`>`",
        Rule::rbracket => "`]`",
        Rule::colon => "`:`",
        Rule::star => "`*`",
        Rule::ident => "a name",
        Rule::kw_pub | Rule::visibility => "`pub`",
        Rule::item => ITEM,
        Rule::kw_leaves | Rule::leaves_block => "`leaves`",
        Rule::kw_tree | Rule::tree_def => "`tree`",
        Rule::kw_import | Rule::import => "`import`",
        Rule::leaf_decl | Rule::leaf_kind | Rule::kw_condition | Rule::kw_action => {
            "a declaration — `condition name` or `action name`"
        }
        Rule::clock_decl | Rule::kw_clock => "`clock name`",
        Rule::leaf_state | Rule::kw_state => "`state Type`",
        Rule::param => "a parameter — `name: Type`",
        Rule::mode | Rule::kw_inout | Rule::kw_out => "a mode — `in`, `out` or `inout`",
        Rule::moded_type => "a type",
        Rule::eq => "`=`",
        Rule::moded_arg => "an argument — a literal or a path",
        Rule::type_
        | Rule::ref_type
        | Rule::tuple_type
        | Rule::array_type
        | Rule::path_type
        | Rule::path_segment
        | Rule::generic_args
        | Rule::generic_arg
        | Rule::lifetime => "a type",
        Rule::arg
        | Rule::float_lit
        | Rule::int_lit
        | Rule::string_lit
        | Rule::char_lit
        | Rule::bool_lit
        | Rule::path => "an argument — a literal or a path",
        Rule::int_token | Rule::array_len => "a number",
        Rule::EOI => "the end of the item",
        _ => return None,
    })
}

/// The keywords that were possible where the error happened, for "did you mean".
fn expected_keywords(rule: Rule) -> &'static [&'static str] {
    match rule {
        Rule::kw_leaves | Rule::leaves_block => &["leaves"],
        Rule::kw_tree | Rule::tree_def => &["tree"],
        Rule::kw_pub | Rule::visibility => &["pub"],
        Rule::item => &["tree", "leaves", "pub", "import"],
        Rule::kw_import | Rule::import => &["import"],
        Rule::leaf_decl | Rule::leaf_kind => &["condition", "action", "clock"],
        Rule::clock_decl | Rule::kw_clock => &["clock"],
        Rule::leaf_state | Rule::kw_state => &["state"],
        Rule::kw_condition => &["condition"],
        Rule::kw_action => &["action"],
        _ => &[],
    }
}

/// The token that starts at `offset`, for "found ...".
fn found_token(source: &str, offset: usize) -> (String, usize) {
    let rest = &source[offset.min(source.len())..];
    let Some(first) = rest.chars().next() else {
        return ("the end of the input".to_owned(), 0);
    };
    let len = if first.is_alphanumeric() || first == '_' {
        rest.find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len())
    } else {
        first.len_utf8()
    };
    (format!("`{}`", &rest[..len]), len)
}

fn join_alternatives(words: &[&str]) -> String {
    match words {
        [] => "something else".to_owned(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

/// A syntax diagnostic for `error`, raised while parsing the chunk of `source` that
/// starts at byte `base`.
pub fn syntax_error(error: &pest::error::Error<Rule>, source: &str, base: usize) -> Diagnostic {
    let offset = base
        + match error.location {
            InputLocation::Pos(pos) => pos,
            InputLocation::Span((start, _)) => start,
        };
    let (found, len) = found_token(source, offset);
    let span = offset..offset + len;
    let positives: &[Rule] = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => positives,
        ErrorVariant::CustomError { .. } => &[],
    };
    let mut words: Vec<&str> = Vec::new();
    for word in positives.iter().filter_map(|&rule| expected_words(rule)) {
        if !words.contains(&word) {
            words.push(word);
        }
    }
    // After a name, pest also lists what could have made it a control node or a call;
    // next to "a node" those alternatives are noise.
    if words.contains(&NODE) {
        words.retain(|w| !matches!(*w, "`{`" | "`(`" | "`*`"));
    }
    let message = format!("expected {}, found {}", join_alternatives(&words), found);
    let label = match words.as_slice() {
        [one] => format!("expected {one} here"),
        _ => "unexpected here".to_owned(),
    };
    let mut diagnostic = Diagnostic::new(Code::Syntax, message, span, label);

    let word = found.trim_matches('`');
    let keywords: Vec<&str> = positives
        .iter()
        .flat_map(|&rule| expected_keywords(rule).iter().copied())
        .collect();
    if let Some(suggestion) = names::did_you_mean(word, keywords.iter().copied()) {
        diagnostic = diagnostic.with_help(format!("did you mean `{suggestion}`?"));
    } else if words.contains(&NODE) && (word == "}" || word == ")") {
        diagnostic =
            diagnostic.with_help("every `{ .. }` of a control node holds one or more nodes");
    } else if word.starts_with('"') || word.starts_with('\'') {
        diagnostic = diagnostic.with_help("is a quote left open?");
    } else if let Some(hint) = hint(word, &words) {
        diagnostic = diagnostic.with_help(hint);
    }
    diagnostic
}

/// Help for the mistakes that syntax from other languages leads to, by the token found
/// and what was expected instead.
fn hint(found: &str, expected: &[&str]) -> Option<&'static str> {
    let node_expected = expected.contains(&NODE);
    let in_arguments = expected.iter().any(|w| matches!(*w, "`)`" | "`,`"));
    Some(match found {
        "," if node_expected || expected.contains(&"`}`") => {
            "children are separated by spaces, not commas: `sequence { a b }`"
        }
        // A BehaviorTree.CPP document given where a source is read.
        "<" if expected.contains(&ITEM) || expected.contains(&"`tree`") => {
            "this looks like XML: a BehaviorTree.CPP 4 document is converted with \
             `btc import FILE.xml > FILE.bt`"
        }
        "!" if node_expected => "to negate a condition, use `invert`: `invert door_open`",
        "{" if node_expected => {
            "a `{ .. }` block follows a control node only; a decorator takes one node, so \
             wrap several in `sequence`: `retry(2) sequence { a b }`"
        }
        "+" | "-" | "*" | "/" | "%" if in_arguments => {
            "arguments are literals or paths, not expressions: write the value (`25`), or \
             a path to a constant"
        }
        _ => return None,
    })
}

/// The syntax error of an item that ends before `}` closes its `{`s at `unclosed` (the
/// item splitter's [`super::split::Chunk::unclosed_braces`]): at the first of them, not
/// where the parser gave up, which is the next item's first word or the end of the
/// source, far from the mistake. `end` is where the item ends and `source_end` where the
/// source does.
pub fn unclosed_brace(
    source: &str,
    unclosed: &[usize],
    end: usize,
    source_end: usize,
) -> Diagnostic {
    let (first, others) = unclosed.split_first().expect("a brace is unclosed");
    let mut diagnostic = Diagnostic::new(
        Code::Syntax,
        "this `{` is never closed",
        *first..first + 1,
        "no `}` closes this `{`",
    );
    for &other in others {
        diagnostic = diagnostic.with_label(other..other + 1, "nor this `{`");
    }
    let (found, len) = found_token(source, end);
    diagnostic = if end < source_end {
        diagnostic.with_label(
            end..end + len,
            format!("the item ends here, where {found} begins the next one"),
        )
    } else {
        // The last character, since a label past it would not be drawn.
        let last = source[..end].trim_end();
        let at = last.char_indices().last().map_or(0, |(at, _)| at);
        diagnostic.with_label(at..last.len(), "the source ends after this")
    };
    diagnostic.with_help("add the missing `}`")
}
