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
