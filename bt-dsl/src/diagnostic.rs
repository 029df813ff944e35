//! Diagnostics: what the compiler says about a source, with a stable code, a label on
//! the exact span, and a help line where one helps.

use std::fmt;

use crate::ast::Span;

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// The source compiles, but probably not to what was meant.
    Warning,
    /// The source cannot be compiled.
    Error,
}

macro_rules! codes {
    ($($(#[$doc:meta])* $variant:ident = $code:literal, $severity:ident, $title:literal;)*) => {
        /// Every diagnostic the compiler can emit. The code (`E0101`) never changes
        /// meaning; the language reference lists each with an example.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $($(#[$doc])* $variant,)*
        }

        impl Code {
            /// Every code, in order.
            pub const ALL: &'static [Code] = &[$(Code::$variant,)*];

            /// The code as printed: `E0101`, `W0201`.
            pub const fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)* }
            }

            /// Whether diagnostics with this code are errors or warnings.
            pub const fn severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$severity,)* }
            }

            /// A short title, as in the language reference.
            pub const fn title(self) -> &'static str {
                match self { $(Code::$variant => $title,)* }
            }
        }
    };
}

codes! {
    /// The text does not follow the grammar.
    Syntax = "E0001", Error, "syntax error";
    /// Nodes are nested deeper than [`crate::MAX_DEPTH`].
    TooDeep = "E0002", Error, "nesting too deep";
    /// A name that is neither a declared leaf nor a tree.
    UnknownName = "E0101", Error, "unknown leaf or tree";
    /// A word in the place of a control node or decorator that is not one of ours.
    UnknownKeyword = "E0102", Error, "unknown keyword";
    /// Two leaf declarations with one name.
    DuplicateLeaf = "E0103", Error, "duplicate leaf declaration";
    /// Two trees with one name.
    DuplicateTree = "E0104", Error, "duplicate tree";
    /// A second leaves block in one source.
    SecondLeavesBlock = "E0105", Error, "more than one leaves block";
    /// A name declared both as a leaf and as a tree.
    LeafAndTree = "E0106", Error, "name is both a leaf and a tree";
    /// A use with more or fewer arguments than the declaration has parameters.
    ArgumentCount = "E0107", Error, "wrong number of arguments";
    /// A literal argument that no value of the parameter's type can hold.
    ArgumentType = "E0108", Error, "argument does not fit the parameter type";
    /// `parallel(M)` with `M` outside `1..=N`.
    ParallelThreshold = "E0109", Error, "parallel threshold out of range";
    /// `retry` or `repeat` without a count of at least 1.
    BadCount = "E0110", Error, "invalid decorator count";
    /// A control node with no children.
    EmptyControl = "E0111", Error, "empty control node";
    /// A decorator with nothing to decorate.
    MissingChild = "E0112", Error, "decorator without a child";
    /// A tree whose body is not exactly one node.
    TreeRoot = "E0113", Error, "tree needs exactly one root node";
    /// Arguments where none are taken (`sequence(2)`, `invert(1)`, a subtree use).
    UnexpectedArguments = "E0114", Error, "unexpected arguments";
    /// A tree that uses itself, directly or through other trees.
    RecursiveTree = "E0115", Error, "recursive tree";
    /// A parameter type that is not a Rust type.
    InvalidType = "E0116", Error, "invalid parameter type";
    /// Two parameters of one leaf with one name.
    DuplicateParam = "E0117", Error, "duplicate parameter";
    /// A leaf, parameter or tree named with a Rust keyword (`move`, `type`, `Self`) or `_`.
    RustKeyword = "E0118", Error, "name is a Rust keyword or `_`";
    /// A visibility that is not Rust visibility syntax.
    InvalidVisibility = "E0119", Error, "invalid visibility";
    /// A tree that, with every subtree use in place, has too many nodes or nests too deep.
    TreeTooLarge = "E0120", Error, "tree too large once its subtrees are in place";
    /// A tree with more nodes of its own than the runtime's `u16` node ids can number.
    TooManyNodes = "E0130", Error, "tree has more nodes than node ids";
    /// A `timeout` or `delay` in a source whose leaves block declares no `clock`.
    MissingClock = "E0140", Error, "timing node without a clock";
    /// A duration that is not a literal such as `250ms`, is negative, or is too large.
    BadDuration = "E0141", Error, "invalid duration";
    /// A second `clock` in a leaves block.
    SecondClock = "E0142", Error, "more than one clock";
    /// `state Type` on a condition, which is never Running and so never starts.
    ConditionState = "E0143", Error, "state on a condition";
    /// A condition is needed (a literal of `requires` or `ensures`) and the name is an action.
    NotACondition = "E0160", Error, "not a condition";
    /// A property names a tree where it needs a leaf.
    NotALeaf = "E0161", Error, "not a leaf";
    /// A property names a leaf use that its tree never has.
    UseNotInTree = "E0162", Error, "the tree has no such use";
    /// A literal of `requires`, or a use of `exclusive`, names a tree parameter that the
    /// property's leaf does not bind to an instance.
    UnboundParam = "E0165", Error, "a parameter the property does not bind";
    /// `converges` in a source whose actions declare no effects.
    NoEffects = "E0163", Error, "converges without effects";
    /// `ensures` on a condition: conditions change nothing.
    EffectOfCondition = "E0164", Error, "a condition with effects";
    /// A property that exploring the tree refutes (`bt!`, `bt_file!`).
    PropertyRefuted = "E0170", Error, "property refuted";
    /// A tree whose states exceed the exploration's limits (`bt!`, `bt_file!`).
    ExplorationLimit = "E0171", Error, "exploration limit reached";
    /// `in`, `out` or `inout` written before something that is not a parameter.
    MisplacedMode = "E0180", Error, "mode on something that is not a parameter";
    /// An `out` or `inout` argument that is a constant or a port that is only read.
    OutArgument = "E0181", Error, "argument cannot be written";
    /// One variable passed twice to one use, which writes it through one of them.
    AliasedBinding = "E0182", Error, "variable passed twice to a use that writes it";
    /// A lower-case name in an argument that is no variable, port or parameter.
    UnknownVariable = "E0183", Error, "unknown variable";
    /// A variable or port passed to a parameter without a mode, which takes a constant.
    VariableAsConstant = "E0184", Error, "variable passed as a constant";
    /// A `var` declaration after the tree's root node.
    VariableAfterRoot = "E0185", Error, "variable declared after the root node";
    /// Two variables, or a variable and a parameter, of one tree with one name.
    DuplicateVariable = "E0186", Error, "duplicate variable";
    /// A variable's initial value that is not a constant.
    VariableValue = "E0187", Error, "variable value is not a constant";
    /// A read of a variable that, on some history, nothing has written yet.
    ReadBeforeWrite = "E0188", Error, "variable may be read before it is written";
    /// `btc export` of a tree with variables or ports, which it does not write yet.
    ExportData = "E0189", Error, "variables and ports are not exported yet";
    /// A lower-case name in the arguments of a tree with parameters that names none of them.
    UnknownParam = "E0150", Error, "unknown tree parameter";
    /// An `import` whose file cannot be read.
    ImportMissing = "E0151", Error, "imported file cannot be read";
    /// A file that imports itself, directly or through other files.
    ImportCycle = "E0152", Error, "import cycle";
    /// XML that is not well formed.
    XmlSyntax = "E0301", Error, "malformed XML";
    /// Well-formed XML that is not a BehaviorTree.CPP document (no `<root>`, a tree without an ID).
    XmlStructure = "E0302", Error, "not a BehaviorTree.CPP tree";
    /// A BehaviorTree.CPP node without an equivalent in the language (`Delay`, `Script`, ...).
    XmlUnsupportedNode = "E0303", Error, "node without an equivalent";
    /// Blackboard use: `{key}` values, output ports, SubTree port remapping, `_autoremap`.
    XmlBlackboard = "E0304", Error, "blackboard has no equivalent";
    /// Pre- and post-conditions: `_skipIf`, `_successIf`, `_onHalted`, ...
    XmlScriptAttribute = "E0305", Error, "pre/post condition has no equivalent";
    /// An attribute value that cannot be converted (a count that is not a number, `-1`).
    XmlBadValue = "E0306", Error, "attribute value cannot be converted";
    /// An ID that cannot become a leaf or tree name, or two IDs that become one name.
    XmlBadName = "E0307", Error, "ID cannot become a name";
    /// A use that does not match its model: a port missing, or one the model lacks.
    XmlPortMismatch = "E0308", Error, "ports do not match the model";
    /// An argument `btc export` cannot write: a character XML 1.0 cannot hold (`"\u{0}"`).
    XmlUnwritable = "E0309", Error, "character XML cannot hold";
    /// A leaves trait name for `btc import` (`--leaves`) that is not an identifier.
    XmlLeavesName = "E0310", Error, "leaves name is not an identifier";
    /// An imported source that the compiler rejects all the same: a limit of the importer.
    XmlOutputRejected = "E0311", Error, "imported source does not compile";
    /// What `btc export` writes for what BehaviorTree.CPP has no word for (`state`,
    /// `ensures`, `doc`, `visibility`, `<Assert>`), holding what the source cannot hold.
    XmlAnnotation = "E0312", Error, "source annotation cannot be read back";
    /// An element with more attributes than the importer reads.
    XmlTooManyAttributes = "E0313", Error, "too many attributes";
    /// A leaf declared and never used.
    UnusedLeaf = "W0201", Warning, "unused leaf";
    /// A name that does not follow the naming style.
    NamingStyle = "W0202", Warning, "naming style";
    /// A child that can never be ticked.
    UnreachableChild = "W0203", Warning, "unreachable child";
    /// An exported `parallel(M)` with several children: BehaviorTree.CPP's `Parallel`
    /// stops at the deciding child and does not tick finished children again.
    ExportParallel = "W0204", Warning, "parallel means something else in BehaviorTree.CPP";
    /// An exported `retry`/`repeat` around a child that can be Running, which
    /// BehaviorTree.CPP starts again in the same tick when it finishes.
    ExportLoop = "W0205", Warning, "retry/repeat mean something else in BehaviorTree.CPP";
    /// A leaf use that no path from any reachable state ticks (`btc verify`).
    UnreachableUse = "W0230", Warning, "leaf use never ticked";
    /// An `assert` item whose tree takes more exploring than a build spends on it
    /// (`bt!`, `bt_file!`): its properties are not proved.
    ProofBudget = "W0231", Warning, "properties not proved";
    /// A property that the proofs of a build leave undecided: its check went past its
    /// budget (`bt!`, `bt_file!`).
    NotProved = "W0235", Warning, "property not proved";
    /// A variable that no use reads, in a tree that is not `pub`.
    VariableNeverRead = "W0250", Warning, "variable never read";
    /// A variable that no use writes.
    VariableNeverWritten = "W0251", Warning, "variable never written";
    /// A read whose proof of a prior write stopped at the exploration's limits.
    ReadNotProved = "W0252", Warning, "read not proved to follow a write";
    /// A tree parameter that the tree's body never uses.
    UnusedParam = "W0225", Warning, "unused tree parameter";
    /// An ID whose name is taken (`HaltFoo` beside the action `foo`): imported with a number.
    XmlRenamed = "W0210", Warning, "imported under another name";
    /// A leaf that no `<TreeNodesModel>` declares: it is imported as an action.
    XmlUndeclaredLeaf = "W0301", Warning, "leaf not in the model";
    /// A port without a type in the model: it is imported as `&str`.
    XmlUntypedPort = "W0302", Warning, "port without a type";
    /// A node imported with slightly different semantics (`SequenceWithMemory`).
    XmlSemantics = "W0303", Warning, "semantics differ";
    /// A `BTCPP_format` other than 4, or none.
    XmlFormat = "W0304", Warning, "unexpected format version";
    /// An attribute that is ignored because it has no effect on ticking.
    XmlIgnoredAttribute = "W0305", Warning, "attribute ignored";
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A label: a span of the source and what to say about it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Label {
    /// The byte range the label points at.
    pub span: Span,
    /// The text shown next to it.
    pub message: String,
}

/// One diagnostic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The stable code; its severity is the diagnostic's.
    pub code: Code,
    /// The main message, one line.
    pub message: String,
    /// The primary label first, then secondary ones.
    pub labels: Vec<Label>,
    /// What to do about it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with one primary label.
    pub fn new(
        code: Code,
        message: impl Into<String>,
        span: Span,
        label: impl Into<String>,
    ) -> Self {
        Diagnostic {
            code,
            message: message.into(),
            labels: vec![Label {
                span,
                message: label.into(),
            }],
            help: None,
        }
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The severity, which follows from the code.
    pub fn severity(&self) -> Severity {
        self.code.severity()
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity() == Severity::Error
    }

    /// The primary span.
    pub fn span(&self) -> Span {
        self.labels
            .first()
            .map(|label| label.span.clone())
            .unwrap_or(0..0)
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::Code;

    #[test]
    fn every_code_is_in_the_language_reference() {
        let reference = include_str!("../docs/language.md");
        let missing: Vec<&str> = Code::ALL
            .iter()
            .map(|code| code.as_str())
            .filter(|code| !reference.contains(&format!("| {code} |")))
            .collect();
        assert!(
            missing.is_empty(),
            "codes missing from docs/language.md: {missing:?}"
        );
    }

    #[test]
    fn codes_are_unique() {
        let mut codes: Vec<&str> = Code::ALL.iter().map(|code| code.as_str()).collect();
        codes.sort_unstable();
        codes.dedup();
        assert_eq!(codes.len(), Code::ALL.len());
    }
}
