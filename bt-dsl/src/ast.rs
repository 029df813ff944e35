//! The syntax tree: what the parser read, with the byte range of every part.
//!
//! The AST keeps the text as written (keywords may be unknown, counts unchecked);
//! [`crate::resolve`] turns it into the checked [`crate::ir`].

/// A byte range in the source text.
pub type Span = std::ops::Range<usize>;

/// A name as written, with its span.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// A whole source: a `.bt` file or the input of one `bt!` call.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct File {
    /// The items, in source order.
    pub items: Vec<Item>,
    /// Names that items which failed to parse seem to declare (`tree X`, `action y`).
    /// Uses of them are not reported as unknown: the syntax error already explains them.
    pub unparsed_names: Vec<String>,
}

/// A top-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// `leaves Name { ... }`
    Leaves(LeavesBlock),
    /// `tree Name { ... }`
    Tree(TreeDef),
    /// `assert Tree { ... }`
    Assert(AssertDef),
    /// `import "file.bt"`
    Import(Import),
}

/// `import "file.bt"`: the trees and leaves block of another file, as if written here.
#[derive(Debug, Clone, PartialEq)]
pub struct Import {
    /// The span of the `import` keyword.
    pub keyword: Span,
    /// The path, the string literal's value; `None` when the literal is not one Rust accepts.
    pub path: Option<String>,
    /// Where the string literal is written.
    pub path_span: Span,
    /// The whole item.
    pub span: Span,
}

/// A Rust visibility as written: `pub`, `pub(crate)`, `pub(in crate::a)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Visibility {
    /// The text, normalised to single spaces between tokens.
    pub text: String,
    /// Where it is written.
    pub span: Span,
}

/// `[vis] leaves Name { decl* }`
#[derive(Debug, Clone, PartialEq)]
pub struct LeavesBlock {
    /// The visibility of the generated trait.
    pub vis: Option<Visibility>,
    /// The span of the `leaves` keyword.
    pub keyword: Span,
    /// The trait's name.
    pub name: Ident,
    /// The declarations, in source order.
    pub decls: Vec<LeafDecl>,
    /// The `clock name` declarations, in source order: at most one when well formed.
    pub clocks: Vec<ClockDecl>,
    /// The whole block.
    pub span: Span,
}

/// Whether a leaf is a condition or an action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LeafKind {
    /// Returns Success or Failure, never Running.
    Condition,
    /// Returns any status, and can be halted while Running.
    Action,
}

/// `condition name(params)` or `action name(params)`
#[derive(Debug, Clone, PartialEq)]
pub struct LeafDecl {
    /// Condition or action.
    pub kind: LeafKind,
    /// The leaf's name, which is also its method's name.
    pub name: Ident,
    /// The typed parameters.
    pub params: Vec<Param>,
    /// The type after `state`, for an action whose every use keeps a value of it.
    pub state: Option<TypeText>,
    /// A mode written before the state's type (`state out Nav`): an error, kept so
    /// that it is reported by name and printed back as written.
    pub state_mode: Option<ModeSpec>,
    /// The conditions an action's success makes true or false (`ensures at(p)`).
    pub ensures: Vec<Literal>,
    /// The whole declaration.
    pub span: Span,
}

/// `clock name`: the method that timing nodes read the time from.
#[derive(Debug, Clone, PartialEq)]
pub struct ClockDecl {
    /// The method's name.
    pub name: Ident,
    /// The whole declaration, `clock` included.
    pub span: Span,
}

/// How a parameter passes data (LANGUAGE.md §7): read, written, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// `in`: the leaf or tree reads the value (`&T`).
    In,
    /// `out`: the leaf or tree writes the value (`&mut T`).
    Out,
    /// `inout`: the leaf or tree reads and writes the value (`&mut T`).
    InOut,
}

impl Mode {
    /// The keyword.
    pub const fn keyword(self) -> &'static str {
        match self {
            Mode::In => "in",
            Mode::Out => "out",
            Mode::InOut => "inout",
        }
    }

    /// Whether a binding of this mode reads the value.
    pub const fn reads(self) -> bool {
        matches!(self, Mode::In | Mode::InOut)
    }

    /// Whether a binding of this mode writes the value.
    pub const fn writes(self) -> bool {
        matches!(self, Mode::Out | Mode::InOut)
    }
}

/// A mode as written, with the span of its keyword.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModeSpec {
    /// Which mode.
    pub mode: Mode,
    /// Where the keyword is written.
    pub span: Span,
}

/// `name: Type` or `name: mode Type`
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The parameter's name.
    pub name: Ident,
    /// The mode before the type, if any: `in`, `out` or `inout` make it a port.
    pub mode: Option<ModeSpec>,
    /// The Rust type, as text.
    pub ty: TypeText,
    /// The whole parameter.
    pub span: Span,
}

/// A Rust type written in a declaration, kept as text for the code generator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TypeText {
    /// The type, normalised to the tokens' text joined by single spaces where needed.
    pub text: String,
    /// Where it is written.
    pub span: Span,
}

/// `[vis] tree Name { node }`
#[derive(Debug, Clone, PartialEq)]
pub struct TreeDef {
    /// The visibility of the generated struct.
    pub vis: Option<Visibility>,
    /// The span of the `tree` keyword.
    pub keyword: Span,
    /// The tree's name.
    pub name: Ident,
    /// The parameters in parentheses after the name (`tree GoTo(place: Place)`), if any.
    pub params: Vec<Param>,
    /// The `var` declarations of the body, in source order.
    pub vars: Vec<VarDecl>,
    /// The nodes of the body: exactly one when the tree is well formed.
    pub body: Vec<Node>,
    /// The braces of the body and what they hold.
    pub body_span: Span,
    /// The whole definition.
    pub span: Span,
}

/// `var name: Type [= value]`: a variable of each instance of a tree (LANGUAGE.md §7).
#[derive(Debug, Clone, PartialEq)]
pub struct VarDecl {
    /// The span of the `var` keyword.
    pub keyword: Span,
    /// The variable's name.
    pub name: Ident,
    /// A mode written before the type (`var x: out T`): an error, kept to report it.
    pub mode: Option<ModeSpec>,
    /// The Rust type, as text.
    pub ty: TypeText,
    /// The initial value, a literal or a path, if given.
    pub value: Option<Arg>,
    /// The whole declaration.
    pub span: Span,
}

/// A node of a tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// What the node is.
    pub kind: NodeKind,
    /// The whole node, its children included.
    pub span: Span,
}

/// The kinds of node as written.
#[derive(Debug, Clone, PartialEq)]
pub enum NodeKind {
    /// A word followed by a braced block: `sequence { ... }`, `fallback* { ... }`,
    /// `parallel(2) { ... }`, or a word that is not one of ours (`selector { ... }`).
    Control(Control),
    /// A decorator keyword and its child, if any: `invert x`, `retry(3) x`.
    Decorator(Decorator),
    /// A leaf or subtree use: `name` or `name(args)`.
    Use(Use),
}

/// A control node as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Control {
    /// The keyword (`sequence`, `fallback`, `parallel`, or anything else).
    pub keyword: Ident,
    /// The span of the `*` after the keyword, for the memory forms.
    pub star: Option<Span>,
    /// The arguments in parentheses after the keyword, if any.
    pub args: Option<Args>,
    /// The children, in order.
    pub children: Vec<Node>,
    /// The braces and what they hold.
    pub body: Span,
}

/// The decorators of the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DecoratorKind {
    /// `invert`
    Invert,
    /// `force_success`
    ForceSuccess,
    /// `force_failure`
    ForceFailure,
    /// `retry(n)`
    Retry,
    /// `repeat(n)`
    Repeat,
    /// `timeout(D)`
    Timeout,
    /// `delay(D)`
    Delay,
}

impl DecoratorKind {
    /// The keyword.
    pub const fn keyword(self) -> &'static str {
        match self {
            DecoratorKind::Invert => "invert",
            DecoratorKind::ForceSuccess => "force_success",
            DecoratorKind::ForceFailure => "force_failure",
            DecoratorKind::Retry => "retry",
            DecoratorKind::Repeat => "repeat",
            DecoratorKind::Timeout => "timeout",
            DecoratorKind::Delay => "delay",
        }
    }

    /// The decorator named by `word`, if it is one.
    pub fn from_keyword(word: &str) -> Option<Self> {
        Some(match word {
            "invert" => DecoratorKind::Invert,
            "force_success" => DecoratorKind::ForceSuccess,
            "force_failure" => DecoratorKind::ForceFailure,
            "retry" => DecoratorKind::Retry,
            "repeat" => DecoratorKind::Repeat,
            "timeout" => DecoratorKind::Timeout,
            "delay" => DecoratorKind::Delay,
            _ => return None,
        })
    }
}

/// A decorator as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Decorator {
    /// Which decorator.
    pub kind: DecoratorKind,
    /// The span of the keyword.
    pub keyword: Span,
    /// The arguments in parentheses after the keyword, if any.
    pub args: Option<Args>,
    /// The decorated node; `None` when it is missing.
    pub child: Option<Box<Node>>,
}

/// A leaf or subtree use as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Use {
    /// The name used.
    pub name: Ident,
    /// The arguments, when parentheses follow the name.
    pub args: Option<Args>,
}

/// A parenthesised argument list.
#[derive(Debug, Clone, PartialEq)]
pub struct Args {
    /// The arguments, in order.
    pub items: Vec<Arg>,
    /// Modes written before arguments (`compute_path(out path)`), by the index of the
    /// argument: an error, since the mode belongs to the parameter; kept to report it.
    pub modes: Vec<(usize, ModeSpec)>,
    /// The parentheses and what they hold.
    pub span: Span,
}

/// One argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Arg {
    /// What kind of literal or path it is.
    pub kind: ArgKind,
    /// The argument as Rust source text (`-5`, `"a\n"`, `Hand::Left`).
    pub text: String,
    /// Where it is written.
    pub span: Span,
}

/// The kinds of argument.
#[derive(Debug, Clone, PartialEq)]
pub enum ArgKind {
    /// An integer literal, possibly negative, with its type suffix if any.
    /// `value` is `None` when the magnitude does not fit in 128 bits.
    Int {
        /// Written with a leading `-`.
        negative: bool,
        /// The magnitude.
        value: Option<u128>,
        /// A type suffix such as `u8`.
        suffix: Option<String>,
    },
    /// A floating-point literal, possibly negative, with its suffix if any.
    Float {
        /// A type suffix such as `f32`.
        suffix: Option<String>,
    },
    /// A string literal.
    Str,
    /// A character literal.
    Char,
    /// `true` or `false`.
    Bool(bool),
    /// A path such as `Hand::Left` or `MAX`.
    Path,
}

/// `c`, `!c` or `at(p)`: a condition use that holds, or with `!` does not.
#[derive(Debug, Clone, PartialEq)]
pub struct Literal {
    /// Written with `!`.
    pub negated: bool,
    /// The condition use.
    pub use_: Use,
    /// The whole literal.
    pub span: Span,
}

/// `assert Tree { property* }`
#[derive(Debug, Clone, PartialEq)]
pub struct AssertDef {
    /// The span of the `assert` keyword.
    pub keyword: Span,
    /// The tree the properties are about.
    pub tree: Ident,
    /// The properties, in source order.
    pub properties: Vec<Property>,
    /// The whole item.
    pub span: Span,
}

/// One property of an `assert` item.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// What it says.
    pub kind: PropertyKind,
    /// The whole property.
    pub span: Span,
}

/// The properties of LANGUAGE.md §6.
#[derive(Debug, Clone, PartialEq)]
pub enum PropertyKind {
    /// `leaf requires c, !d`: whenever the leaf is ticked, each literal was seen before
    /// it in that tick.
    Requires {
        /// The leaf (every use of it, or the uses with these arguments).
        leaf: Use,
        /// The literals, at least one.
        conditions: Vec<Literal>,
    },
    /// `exclusive a, b`: never two of them Running after a tick.
    Exclusive {
        /// The leaves, at least two.
        uses: Vec<Use>,
    },
    /// `converges`: with the leaves' effects, the tree reaches Success from everywhere.
    Converges,
}
