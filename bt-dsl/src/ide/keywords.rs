//! The keywords an editor explains and completes: one line of the reference each, and
//! the snippet that writes one.

/// Where a keyword may be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// Where an item begins.
    Item,
    /// Inside a leaves block, where a declaration begins.
    Declaration,
    /// Inside a tree, where a node begins.
    Node,
    /// After a declaration's parameters.
    Clause,
    /// Inside an `assert` item.
    Property,
}

/// One keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Keyword {
    /// The word as written, `*` included for the memory forms.
    pub word: &'static str,
    /// Where it may stand.
    pub place: Place,
    /// One line of the language reference.
    pub summary: &'static str,
    /// An LSP snippet that writes the construct (`$1` the first stop, `$0` the last).
    pub snippet: &'static str,
}

/// Every keyword, in the order the reference lists them.
pub const KEYWORDS: &[Keyword] = &[
    Keyword {
        word: "pub",
        place: Place::Item,
        summary: "Makes the generated trait or struct visible outside its module; any Rust visibility such as `pub(crate)` may stand here.",
        snippet: "pub ",
    },
    Keyword {
        word: "leaves",
        place: Place::Item,
        summary: "`leaves Name { .. }` declares the conditions and actions: one Rust trait named `Name`, at most one per source.",
        snippet: "leaves ${1:Name} {\n\t$0\n}",
    },
    Keyword {
        word: "tree",
        place: Place::Item,
        summary: "`tree Name { node }` defines a tree with exactly one root node: one Rust struct named `Name`.",
        snippet: "tree ${1:Name} {\n\t$0\n}",
    },
    Keyword {
        word: "import",
        place: Place::Item,
        summary: "`import \"file.bt\"` makes the trees and the leaves block of that file usable here; the path is relative to this file's directory.",
        snippet: "import \"${1:file.bt}\"",
    },
    Keyword {
        word: "assert",
        place: Place::Item,
        summary: "`assert Tree { .. }` states properties of a tree (`requires`, `exclusive`, `converges`), proved by `btc verify` and by `bt!`.",
        snippet: "assert ${1:Tree} {\n\t$0\n}",
    },
    Keyword {
        word: "condition",
        place: Place::Declaration,
        summary: "`condition name(p: Type, ..)` declares a leaf that returns Success or Failure, never Running: a method returning `bool`.",
        snippet: "condition ${1:name}",
    },
    Keyword {
        word: "action",
        place: Place::Declaration,
        summary: "`action name(p: Type, ..)` declares a leaf that may return Running and is halted through `halt_name` when preempted.",
        snippet: "action ${1:name}",
    },
    Keyword {
        word: "sequence",
        place: Place::Node,
        summary: "Reactive sequence: ticks children from the left; the first Failure or Running decides; Success if all succeed.",
        snippet: "sequence {\n\t$0\n}",
    },
    Keyword {
        word: "fallback",
        place: Place::Node,
        summary: "Reactive fallback: ticks children from the left; the first Success or Running decides; Failure if all fail.",
        snippet: "fallback {\n\t$0\n}",
    },
    Keyword {
        word: "sequence*",
        place: Place::Node,
        summary: "Sequence with memory: children that succeeded are not ticked again until the sequence finishes or is halted.",
        snippet: "sequence* {\n\t$0\n}",
    },
    Keyword {
        word: "fallback*",
        place: Place::Node,
        summary: "Fallback with memory: children that failed are not ticked again until the fallback finishes or is halted.",
        snippet: "fallback* {\n\t$0\n}",
    },
    Keyword {
        word: "parallel",
        place: Place::Node,
        summary: "`parallel(M)` ticks all N children every tick: Success once M succeed, Failure once more than N-M fail.",
        snippet: "parallel(${1:1}) {\n\t$0\n}",
    },
    Keyword {
        word: "invert",
        place: Place::Node,
        summary: "Swaps Success and Failure of its one child; Running passes through.",
        snippet: "invert $0",
    },
    Keyword {
        word: "force_success",
        place: Place::Node,
        summary: "Turns any finished result of its one child into Success; Running passes through.",
        snippet: "force_success $0",
    },
    Keyword {
        word: "force_failure",
        place: Place::Node,
        summary: "Turns any finished result of its one child into Failure; Running passes through.",
        snippet: "force_failure $0",
    },
    Keyword {
        word: "retry",
        place: Place::Node,
        summary: "`retry(n)`: one attempt per tick; Failure after the n-th failed attempt, Success when the child succeeds.",
        snippet: "retry(${1:3}) $0",
    },
    Keyword {
        word: "repeat",
        place: Place::Node,
        summary: "`repeat(n)`: one run per tick; Success after the n-th success, Failure when the child fails.",
        snippet: "repeat(${1:2}) $0",
    },
    Keyword {
        word: "parallel*",
        place: Place::Node,
        summary: "`parallel*(M)`: as `parallel(M)`, but a child that finished is not ticked again until the parallel finishes or is halted.",
        snippet: "parallel*(${1:1}) {\n\t$0\n}",
    },
    Keyword {
        word: "timeout",
        place: Place::Node,
        summary: "`timeout(D)`: the deadline is set at a start; a resume past it halts the child and fails without ticking it.",
        snippet: "timeout(${1:2s}) $0",
    },
    Keyword {
        word: "delay",
        place: Place::Node,
        summary: "`delay(D)`: Running for D from a start without ticking the child, then ticks the child until it finishes.",
        snippet: "delay(${1:500ms}) $0",
    },
    Keyword {
        word: "clock",
        place: Place::Declaration,
        summary: "`clock now`: the method returning the time as a `Duration` that `timeout` and `delay` read, at most once per tick.",
        snippet: "clock ${1:now}",
    },
    Keyword {
        word: "state",
        place: Place::Clause,
        summary: "`action name(..) state Type`: each use keeps a `Type`, reset to `Type::default()` at each start and passed to `start_name`, `name` and `halt_name`.",
        snippet: "state ${1:Type}",
    },
    Keyword {
        word: "ensures",
        place: Place::Clause,
        summary: "`action name(..) ensures c, !d`: the conditions the action's success makes true (`!`: false), which `converges` reasons with.",
        snippet: "ensures ${1:condition}",
    },
    Keyword {
        word: "requires",
        place: Place::Property,
        summary: "`leaf requires c, !d`: whenever the leaf is ticked, each condition was seen with that result earlier in the same tick.",
        snippet: "requires ${1:condition}",
    },
    Keyword {
        word: "exclusive",
        place: Place::Property,
        summary: "`exclusive a, b`: after no tick are two of these leaves Running at once.",
        snippet: "exclusive ${1:a}, ${2:b}",
    },
    Keyword {
        word: "converges",
        place: Place::Property,
        summary: "`converges`: with the actions' effects, the tree reaches Success from every state of the conditions.",
        snippet: "converges",
    },
];

/// The keyword written `word`, if it is one.
pub fn keyword(word: &str) -> Option<&'static Keyword> {
    KEYWORDS.iter().find(|k| k.word == word)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_of_the_language_is_explained() {
        for word in crate::names::RESERVED {
            if matches!(*word, "true" | "false") {
                continue;
            }
            assert!(keyword(word).is_some(), "`{word}` has no summary");
        }
    }

    #[test]
    fn snippets_begin_with_their_keyword() {
        for k in KEYWORDS {
            let bare = k.word.trim_end_matches('*');
            assert!(k.snippet.starts_with(bare), "{k:?}");
        }
    }
}
