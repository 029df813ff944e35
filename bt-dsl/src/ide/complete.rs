//! Completion: the names and keywords that may be written at a position.
//!
//! What may stand at a position is read from the text before it, not from the AST: the
//! item being typed usually does not parse yet. The item splitter finds where that item
//! begins, and a scan from there to the position counts the open braces and
//! parentheses, skipping comments and literals as the grammar does.

use super::hover::{signature, tree_signature};
use super::index::Index;
use super::keywords::{KEYWORDS, Place};
use crate::ast::{LeafKind, Param};
use crate::parse::{scan, split};

/// What a completion inserts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompletionKind {
    /// A declared condition or action.
    Leaf(LeafKind),
    /// A tree.
    Tree,
    /// A parameter of the tree around the position, as an argument.
    Param,
    /// A keyword, with a snippet of its construct.
    Keyword,
}

/// One completion.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Completion {
    /// The word shown and filtered on.
    pub label: String,
    /// What it is.
    pub kind: CompletionKind,
    /// A leaf's signature, a keyword's summary.
    pub detail: String,
    /// What to insert: an LSP snippet (`$1`, `${1:name}`, `$0`).
    pub snippet: String,
}

/// What may be written at a position.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Context {
    /// Where an item begins.
    Item,
    /// Where a declaration begins inside a leaves block, or one of these clauses of
    /// the action before (`state`, `ensures`) may stand.
    Declaration(Vec<&'static str>),
    /// Where a property begins inside an `assert` item.
    Property,
    /// Where a node begins inside the tree of this name.
    Node(Option<String>),
    /// Inside an argument list in the tree of this name.
    Argument(Option<String>),
    /// Inside a comment, a literal, an argument list, or where a new name is written.
    Nothing,
}

/// See [`super::Analysis::completions`].
pub(crate) fn completions(index: &Index, offset: usize) -> Vec<Completion> {
    // The position is in the source itself, which its imports follow.
    let context = context(index.root(), offset);
    let place = match &context {
        Context::Item => Place::Item,
        Context::Declaration(_) => Place::Declaration,
        Context::Property => Place::Property,
        Context::Node(_) => Place::Node,
        Context::Argument(tree) => return arguments(index, tree.as_deref()),
        Context::Nothing => return Vec::new(),
    };
    let mut out: Vec<Completion> = Vec::new();
    if matches!(context, Context::Node(_) | Context::Property) {
        for decl in index.leaf_decls() {
            out.push(Completion {
                label: decl.name.name.clone(),
                kind: CompletionKind::Leaf(decl.kind),
                detail: signature(decl),
                snippet: with_stops(&decl.name.name, &decl.params),
            });
        }
    }
    if let Context::Node(current) = &context {
        // A tree cannot use itself (E0115), so it is not offered inside itself.
        for tree in index.trees() {
            if current.as_deref() != Some(tree.name.name.as_str()) {
                out.push(Completion {
                    label: tree.name.name.clone(),
                    kind: CompletionKind::Tree,
                    detail: tree_signature(tree),
                    snippet: with_stops(&tree.name.name, &tree.params),
                });
            }
        }
    }
    let clauses = match &context {
        Context::Declaration(clauses) => clauses.as_slice(),
        _ => &[],
    };
    out.extend(
        KEYWORDS
            .iter()
            .filter(|k| k.place == place || (k.place == Place::Clause && clauses.contains(&k.word)))
            .map(|k| Completion {
                label: k.word.to_owned(),
                kind: CompletionKind::Keyword,
                detail: k.summary.to_owned(),
                snippet: k.snippet.to_owned(),
            }),
    );
    out
}

/// `name`, or `name(${1:a}, ${2:b})` with a snippet stop per parameter.
fn with_stops(name: &str, params: &[Param]) -> String {
    if params.is_empty() {
        return name.to_owned();
    }
    let stops: Vec<String> = params
        .iter()
        .enumerate()
        .map(|(i, p)| format!("${{{}:{}}}", i + 1, p.name.name))
        .collect();
    format!("{name}({})", stops.join(", "))
}

/// The parameters of the tree `name`, which may stand as arguments inside it.
fn arguments(index: &Index, tree: Option<&str>) -> Vec<Completion> {
    let Some(tree) = index.trees().find(|t| Some(t.name.name.as_str()) == tree) else {
        return Vec::new();
    };
    tree.params
        .iter()
        .map(|p| Completion {
            label: p.name.name.clone(),
            kind: CompletionKind::Param,
            detail: format!("{}: {}", p.name.name, p.ty.text),
            snippet: p.name.name.clone(),
        })
        .collect()
}

/// What may be written at `offset`, from the text of the item around it.
fn context(source: &str, offset: usize) -> Context {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    // The word being typed does not count: `seq|` completes where `seq` stands.
    let typed = source[..offset]
        .char_indices()
        .rev()
        .take_while(|&(_, c)| c == '_' || c.is_alphanumeric())
        .last()
        .map_or(offset, |(i, _)| i);
    let chunks = split::split(source, crate::MAX_DEPTH);
    let Some(chunk) = chunks
        .iter()
        .find(|c| c.has_tokens && c.span.start <= typed && typed <= c.span.end)
    else {
        return Context::Item;
    };
    scan_to(source, chunk.span.start, typed)
}

/// Scans the item that begins at `start` up to `end`.
fn scan_to(source: &str, start: usize, end: usize) -> Context {
    let bytes = source.as_bytes();
    let mut words: Vec<&str> = Vec::new();
    let (mut braces, mut parens) = (0usize, 0usize);
    // Closed: the item is finished (its braces, or an import's path), and another may follow.
    let mut closed = false;
    let mut i = start;
    while i < end {
        let b = bytes[i];
        let next = match b {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                source[i..].find('\n').map_or(source.len(), |n| i + n + 1)
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                scan::block_comment_end(bytes, i, usize::MAX).0
            }
            b'"' => {
                closed |= words == ["import"];
                scan::quoted_end(bytes, i)
            }
            b'\'' => scan::char_or_lifetime_end(source, i),
            _ => i + source[i..].chars().next().map_or(1, char::len_utf8),
        };
        if next > end && i + 1 < next {
            // The position is inside a comment or a literal.
            return Context::Nothing;
        }
        match b {
            b'{' => braces += 1,
            b'}' => {
                braces = braces.saturating_sub(1);
                closed |= braces == 0;
            }
            b'(' | b'[' | b'<' => parens += 1,
            b')' | b']' | b'>' => parens = parens.saturating_sub(1),
            _ if b == b'_' || b.is_ascii_alphabetic() || b >= 0x80 => {
                let word_end = source[i..]
                    .char_indices()
                    .find(|&(_, c)| !(c == '_' || c.is_alphanumeric()))
                    .map_or(source.len(), |(j, _)| i + j)
                    .min(end);
                if word_end > i {
                    words.push(&source[i..word_end]);
                    i = word_end;
                    continue;
                }
            }
            _ => {}
        }
        i = next;
    }
    let item = words
        .iter()
        .position(|w| matches!(*w, "tree" | "leaves" | "assert"));
    let Some(item) = item else {
        // Nothing but a visibility (or nothing) so far, or a whole import.
        return if closed
            || words
                .iter()
                .all(|w| *w == "pub" || *w == "crate" || *w == "in" || *w == "super")
        {
            Context::Item
        } else {
            Context::Nothing
        };
    };
    if closed {
        return Context::Item;
    }
    let tree = || words.get(item + 1).map(|w| (*w).to_owned());
    if braces == 0 || (parens > 0 && words[item] != "tree") {
        return Context::Nothing;
    }
    if parens > 0 {
        return Context::Argument(tree());
    }
    match words[item] {
        "leaves" if matches!(words.last(), Some(&"condition" | &"action" | &"clock")) => {
            Context::Nothing
        }
        // The type after `state` is a new word too.
        "leaves" if words.last() == Some(&"state") => Context::Nothing,
        "leaves" => Context::Declaration(clauses(&words[item..])),
        "assert" => Context::Property,
        _ => Context::Node(tree()),
    }
}

/// The clauses that may follow the declaration `words` end with: an action takes
/// `state` and then `ensures`, each once; a condition or a clock neither.
fn clauses(words: &[&str]) -> Vec<&'static str> {
    let Some(last) = words
        .iter()
        .rposition(|w| matches!(*w, "condition" | "action" | "clock"))
    else {
        return Vec::new();
    };
    if words[last] != "action" || words.len() < last + 2 {
        return Vec::new();
    }
    let after = &words[last + 2..];
    if after.contains(&"ensures") {
        Vec::new()
    } else if after.contains(&"state") {
        vec!["ensures"]
    } else {
        vec!["state", "ensures"]
    }
}

#[cfg(test)]
mod tests {
    use super::CompletionKind;
    use crate::ast::LeafKind;
    use crate::ide::completions;

    const SOURCE: &str = "leaves L {\n    condition close\n    action grasp(hand: Hand, speed: f32)\n    \n}\ntree Pick { sequence { close  } }\ntree Main { fallback { Pick gr } }\n";

    fn labels(source: &str, offset: usize) -> Vec<String> {
        completions(source, offset)
            .into_iter()
            .map(|c| c.label)
            .collect()
    }

    fn after(needle: &str) -> usize {
        after_in(SOURCE, needle)
    }

    fn after_in(source: &str, needle: &str) -> usize {
        source.find(needle).unwrap() + needle.len()
    }

    #[test]
    fn in_a_tree_leaves_other_trees_and_node_keywords() {
        let here = labels(SOURCE, after("{ close "));
        assert!(here.contains(&"close".to_owned()) && here.contains(&"grasp".to_owned()));
        assert!(here.contains(&"Main".to_owned()));
        assert!(
            !here.contains(&"Pick".to_owned()),
            "a tree does not use itself"
        );
        assert!(here.contains(&"retry".to_owned()) && here.contains(&"sequence*".to_owned()));
        assert!(!here.contains(&"tree".to_owned()) && !here.contains(&"action".to_owned()));
        // While a word is typed, what may stand where it begins.
        let mut typing = labels(SOURCE, after("Pick gr"));
        let mut expected = here;
        expected.retain(|l| l != "Main");
        expected.push("Pick".into());
        typing.sort();
        expected.sort();
        assert_eq!(typing, expected);
    }

    #[test]
    fn a_leaf_with_parameters_completes_to_a_snippet() {
        let grasp = completions(SOURCE, after("{ close "))
            .into_iter()
            .find(|c| c.label == "grasp")
            .unwrap();
        assert_eq!(grasp.snippet, "grasp(${1:hand}, ${2:speed})");
        assert_eq!(grasp.detail, "action grasp(hand: Hand, speed: f32)");
        assert_eq!(grasp.kind, CompletionKind::Leaf(LeafKind::Action));
    }

    #[test]
    fn in_the_leaves_block_declaration_keywords() {
        // After an action: its clauses too.
        let here = labels(SOURCE, after("speed: f32)\n    "));
        assert_eq!(here, ["condition", "action", "clock", "state", "ensures"]);
        let here = labels(SOURCE, after("condition close\n    "));
        assert_eq!(here, ["condition", "action", "clock"]);
        let source = "leaves L { action go state Nav  }";
        assert_eq!(
            labels(source, source.len() - 2),
            ["condition", "action", "clock", "ensures"]
        );
        assert!(
            labels(source, source.find(" Nav").unwrap() + 1).is_empty(),
            "a type"
        );
        let source = "leaves L { action go ensures a  }";
        assert_eq!(
            labels(source, source.len() - 2),
            ["condition", "action", "clock"]
        );
        assert!(labels(SOURCE, after("condition ")).is_empty(), "a new name");
        assert!(labels(SOURCE, after("hand: ")).is_empty(), "a type");
    }

    #[test]
    fn in_an_assert_item_properties_and_leaves() {
        let source = format!("{SOURCE}assert Main {{  }}\n");
        let here = labels(&source, source.len() - 3);
        assert_eq!(
            here,
            ["close", "grasp", "requires", "exclusive", "converges"]
        );
    }

    const ITEMS: [&str; 5] = ["pub", "leaves", "tree", "import", "assert"];

    #[test]
    fn at_the_top_level_item_keywords() {
        assert_eq!(labels(SOURCE, SOURCE.len()), ITEMS);
        assert_eq!(labels(SOURCE, 0), ITEMS);
        assert_eq!(labels("pub tr", 6), ITEMS);
        assert_eq!(labels(SOURCE, after("}\n")), ITEMS);
        // After an import, the next item; in its path, nothing.
        let source = "import \"lib.bt\"\n\ntree T { a }\n";
        assert_eq!(labels(source, after_in(source, "\"lib.bt\"\n")), ITEMS);
        assert_eq!(labels(source, after_in(source, "\"lib.bt\"")), ITEMS);
        assert!(labels(source, after_in(source, "\"lib")).is_empty());
        assert!(labels("import ", 7).is_empty(), "a path is expected");
    }

    #[test]
    fn nothing_in_comments_literals_arguments_and_names() {
        let source =
            "leaves L { action say(s: &str) }\ntree T { sequence { /* a */ say(\"x y\") // c\n } }";
        assert!(labels(source, source.find("a */").unwrap()).is_empty());
        assert!(labels(source, source.find("x y").unwrap() + 2).is_empty());
        assert!(
            labels(source, source.find("say(").unwrap() + 4).is_empty(),
            "no parameters"
        );
        assert!(labels(source, source.find("// c").unwrap() + 4).is_empty());
        assert!(labels(source, source.find("T {").unwrap()).is_empty());
        assert!(!labels(source, source.find("\n }").unwrap() + 1).is_empty());
    }

    #[test]
    fn tree_parameters_in_arguments_and_trees_with_parameters() {
        let source = "leaves L { action go(p: Place) }\ntree GoTo(place: Place, speed: f32) { go() }\ntree Main { sequence {  } }";
        let args = completions(source, source.find("go()").unwrap() + 3);
        let args: Vec<(&str, &str)> = args
            .iter()
            .map(|c| (c.label.as_str(), c.detail.as_str()))
            .collect();
        assert_eq!(args, [("place", "place: Place"), ("speed", "speed: f32")]);
        let in_main = completions(source, source.find("{  }").unwrap() + 2);
        let goto = in_main.iter().find(|c| c.label == "GoTo").unwrap();
        assert_eq!(goto.snippet, "GoTo(${1:place}, ${2:speed})");
        assert_eq!(goto.detail, "tree GoTo(place: Place, speed: f32)");
        // Main has no parameters: nothing to offer in its argument lists.
        assert!(labels("tree Main { go( }", 15).is_empty());
    }

    #[test]
    fn an_unfinished_item_still_completes() {
        let source = "leaves L { condition c }\ntree T { sequence { fallback { ";
        let here = labels(source, source.len());
        assert!(here.contains(&"c".to_owned()) && here.contains(&"invert".to_owned()));
        assert!(labels("tree T { s\u{e9}q", 14).contains(&"sequence".to_owned()));
        assert!(labels("tree T { \u{e9}", 10).contains(&"sequence".to_owned()));
    }
}
