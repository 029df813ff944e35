//! Building the AST from pest's pairs.
//!
//! The grammar has already accepted the text, so the shapes here are known; the
//! builder only records names, spans and literal values, and counts how deep nodes
//! nest (decorator chains are flat in the grammar but nested in the AST).

use pest::iterators::Pair;

use super::MAX_TYPE_DEPTH;
use super::Rule;
use super::scan;
use crate::ast::*;
use crate::diagnostic::{Code, Diagnostic};

/// Builds one item; `base` is the chunk's offset in the whole source.
pub struct Builder<'d> {
    /// Where the chunk starts in the source.
    pub base: usize,
    /// The deepest nesting of nodes allowed.
    pub max_depth: usize,
    /// Where problems found while building go.
    pub diagnostics: &'d mut Vec<Diagnostic>,
}

impl Builder<'_> {
    /// The pair's span, ending at its last token rather than at any whitespace or
    /// comment that pest skipped after it.
    fn span(&self, pair: &Pair<'_, Rule>) -> Span {
        let start = pair.as_span().start();
        let mut last = pair.clone();
        while let Some(inner) = last.clone().into_inner().last() {
            last = inner;
        }
        self.base + start..self.base + last.as_span().end()
    }

    fn ident(&self, pair: Pair<'_, Rule>) -> Ident {
        Ident {
            name: pair.as_str().to_owned(),
            span: self.span(&pair),
        }
    }

    /// `item = { SOI ~ (assert_def | visibility? ~ (leaves_block | tree_def)) ~ EOI }`;
    /// `None` when the item nests too deeply (already reported).
    pub fn item(&mut self, pair: Pair<'_, Rule>) -> Option<Item> {
        let mut vis = None;
        for inner in pair.into_inner() {
            match inner.as_rule() {
                Rule::visibility => vis = Some(self.visibility(inner)),
                Rule::leaves_block => return Some(Item::Leaves(self.leaves_block(vis, inner))),
                Rule::tree_def => return self.tree_def(vis, inner).map(Item::Tree),
                Rule::assert_def => return Some(Item::Assert(self.assert_def(inner))),
                Rule::import => return Some(Item::Import(self.import(inner))),
                _ => {}
            }
        }
        None
    }

    fn visibility(&self, pair: Pair<'_, Rule>) -> Visibility {
        let span = self.span(&pair);
        let text = pair
            .into_inner()
            .flat_map(|p| {
                if p.as_rule() == Rule::vis_restriction {
                    p.into_inner().collect()
                } else {
                    vec![p]
                }
            })
            .map(|p| {
                strip_comments(p.as_str())
                    .split_whitespace()
                    .collect::<String>()
            })
            .collect::<Vec<_>>();
        let text = match text.as_slice() {
            [pub_] => pub_.clone(),
            [pub_, rest @ ..] => {
                let inner: Vec<&str> = rest
                    .iter()
                    .map(String::as_str)
                    .filter(|t| *t != "(" && *t != ")")
                    .collect();
                format!("{pub_}({})", inner.join(" "))
            }
            [] => "pub".to_owned(),
        };
        Visibility { text, span }
    }

    fn leaves_block(&mut self, vis: Option<Visibility>, pair: Pair<'_, Rule>) -> LeavesBlock {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let keyword = self.span(&inner.next().expect("kw_leaves"));
        let name = self.ident(inner.next().expect("ident"));
        let mut decls = Vec::new();
        let mut clocks = Vec::new();
        for part in inner {
            match part.as_rule() {
                Rule::leaf_decl => decls.push(self.leaf_decl(part)),
                Rule::clock_decl => {
                    let span = self.span(&part);
                    let name = part.into_inner().nth(1).expect("ident");
                    clocks.push(ClockDecl {
                        name: self.ident(name),
                        span,
                    });
                }
                _ => {}
            }
        }
        LeavesBlock {
            vis,
            keyword,
            name,
            decls,
            clocks,
            span,
        }
    }

    fn leaf_decl(&mut self, pair: Pair<'_, Rule>) -> LeafDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let kind = match inner.next().expect("leaf_kind").as_str().trim() {
            "condition" => LeafKind::Condition,
            _ => LeafKind::Action,
        };
        let name = self.ident(inner.next().expect("ident"));
        let mut params = Vec::new();
        let mut state = None;
        let mut state_mode = None;
        let mut ensures = Vec::new();
        for part in inner {
            match part.as_rule() {
                Rule::params => {
                    params = part
                        .into_inner()
                        .filter(|p| p.as_rule() == Rule::param)
                        .map(|p| self.param(p))
                        .collect();
                }
                Rule::leaf_state => {
                    let moded = part.into_inner().nth(1).expect("type");
                    let (mode, ty) = self.moded_type(moded);
                    state_mode = mode;
                    state = Some(ty);
                }
                Rule::ensures => ensures = self.literals(part),
                _ => {}
            }
        }
        LeafDecl {
            kind,
            name,
            params,
            state,
            state_mode,
            ensures,
            span,
        }
    }

    /// The `literal`s among the pair's children.
    fn literals(&self, pair: Pair<'_, Rule>) -> Vec<Literal> {
        pair.into_inner()
            .filter(|p| p.as_rule() == Rule::literal)
            .map(|literal| {
                let span = self.span(&literal);
                let mut negated = false;
                let mut use_ = None;
                for part in literal.into_inner() {
                    match part.as_rule() {
                        Rule::bang => negated = true,
                        Rule::use_ => use_ = Some(self.use_(part)),
                        _ => {}
                    }
                }
                Literal {
                    negated,
                    use_: use_.expect("use"),
                    span,
                }
            })
            .collect()
    }

    /// `use_ = { ident ~ args? }`
    pub(crate) fn use_(&self, pair: Pair<'_, Rule>) -> Use {
        let mut parts = pair.into_inner();
        let name = self.ident(parts.next().expect("ident"));
        let args = parts.next().map(|p| self.args(p));
        Use { name, args }
    }

    /// `assert_def = { kw_assert ~ ident ~ lbrace ~ property* ~ rbrace }`
    fn assert_def(&self, pair: Pair<'_, Rule>) -> AssertDef {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let keyword = self.span(&inner.next().expect("kw_assert"));
        let tree = self.ident(inner.next().expect("ident"));
        let properties = inner
            .filter(|p| p.as_rule() == Rule::property)
            .map(|property| {
                let span = self.span(&property);
                let body = property.into_inner().next().expect("a property");
                let kind = match body.as_rule() {
                    Rule::converges => PropertyKind::Converges,
                    Rule::exclusive => PropertyKind::Exclusive {
                        uses: body
                            .into_inner()
                            .filter(|p| p.as_rule() == Rule::use_)
                            .map(|p| self.use_(p))
                            .collect(),
                    },
                    _ => {
                        let leaf = body
                            .clone()
                            .into_inner()
                            .find(|p| p.as_rule() == Rule::use_)
                            .map(|p| self.use_(p))
                            .expect("the leaf");
                        PropertyKind::Requires {
                            leaf,
                            conditions: self.literals(body),
                        }
                    }
                };
                Property { kind, span }
            })
            .collect();
        AssertDef {
            keyword,
            tree,
            properties,
            span,
        }
    }

    fn param(&mut self, pair: Pair<'_, Rule>) -> Param {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.ident(inner.next().expect("ident"));
        let moded = inner
            .find(|p| p.as_rule() == Rule::moded_type)
            .expect("type");
        let (mode, ty) = self.moded_type(moded);
        Param {
            name,
            mode,
            ty,
            span,
        }
    }

    /// `mode? type_`: the mode, if written, and the type.
    fn moded_type(&mut self, pair: Pair<'_, Rule>) -> (Option<ModeSpec>, TypeText) {
        let mut mode = None;
        let mut ty = None;
        for part in pair.into_inner() {
            match part.as_rule() {
                Rule::mode => mode = Some(self.mode(part)),
                Rule::type_ => ty = Some(self.type_text(part)),
                _ => {}
            }
        }
        (mode, ty.expect("type"))
    }

    fn mode(&self, pair: Pair<'_, Rule>) -> ModeSpec {
        let span = self.span(&pair);
        let mode = match pair.as_str().trim() {
            "in" => Mode::In,
            "out" => Mode::Out,
            _ => Mode::InOut,
        };
        ModeSpec { mode, span }
    }

    /// `var name: Type [= value]`.
    fn var_decl(&mut self, pair: Pair<'_, Rule>) -> VarDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let keyword = self.span(&inner.next().expect("kw_var"));
        let name = self.ident(inner.next().expect("ident"));
        let mut mode = None;
        let mut ty = None;
        let mut value = None;
        for part in inner {
            match part.as_rule() {
                Rule::moded_type => {
                    let (m, t) = self.moded_type(part);
                    mode = m;
                    ty = Some(t);
                }
                Rule::arg => value = Some(self.arg(part)),
                _ => {}
            }
        }
        VarDecl {
            keyword,
            name,
            mode,
            ty: ty.expect("type"),
            value,
            span,
        }
    }

    /// A Rust type as text, normalised; `_` when it nests too deeply (reported).
    fn type_text(&mut self, ty: Pair<'_, Rule>) -> TypeText {
        let ty_span = self.span(&ty);
        let text = if type_depth(&ty) > MAX_TYPE_DEPTH {
            self.diagnostics.push(
                Diagnostic::new(
                    Code::TooDeep,
                    format!("this type is nested more than {MAX_TYPE_DEPTH} levels deep"),
                    ty_span.clone(),
                    "too deep",
                )
                .with_help("name the inner part with a type alias in Rust and use the alias"),
            );
            // `_` is a valid type that says nothing, so no later pass trips over this one.
            "_".to_owned()
        } else {
            normalise_type(&strip_comments(ty.as_str()))
        };
        TypeText {
            text,
            span: ty_span,
        }
    }

    fn import(&mut self, pair: Pair<'_, Rule>) -> Import {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let keyword = self.span(&inner.next().expect("kw_import"));
        let literal = inner.next().expect("string_lit");
        Import {
            keyword,
            path: syn::parse_str::<syn::LitStr>(literal.as_str())
                .ok()
                .map(|lit| lit.value()),
            path_span: self.span(&literal),
            span,
        }
    }

    fn tree_def(&mut self, vis: Option<Visibility>, pair: Pair<'_, Rule>) -> Option<TreeDef> {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let keyword = self.span(&inner.next().expect("kw_tree"));
        let name = self.ident(inner.next().expect("ident"));
        let mut body_pair = inner.next().expect("tree_body");
        let mut params = Vec::new();
        if body_pair.as_rule() == Rule::params {
            params = body_pair
                .into_inner()
                .filter(|p| p.as_rule() == Rule::param)
                .map(|p| self.param(p))
                .collect();
            body_pair = inner.next().expect("tree_body");
        }
        let body_span = self.span(&body_pair);
        let mut body = Vec::new();
        let mut vars = Vec::new();
        for part in body_pair.into_inner() {
            match part.as_rule() {
                Rule::node => body.push(self.node(part, 1)?),
                Rule::var_decl => vars.push(self.var_decl(part)),
                _ => {}
            }
        }
        Some(TreeDef {
            vis,
            keyword,
            name,
            params,
            vars,
            body,
            body_span,
            span,
        })
    }

    fn too_deep(&mut self, span: Span) {
        self.diagnostics.push(
            Diagnostic::new(
                Code::TooDeep,
                format!("nodes are nested more than {} levels deep", self.max_depth),
                span,
                "this node is too deep",
            )
            .with_help("split the tree into smaller trees and use them by name"),
        );
    }

    /// `node = { decorator_prefix+ ~ node_base? | node_base }`, at nesting `depth`.
    fn node(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Option<Node> {
        let span = self.span(&pair);
        let mut prefixes = Vec::new();
        let mut base = None;
        for inner in pair.into_inner() {
            match inner.as_rule() {
                Rule::decorator_prefix => prefixes.push(inner),
                Rule::node_base => base = Some(inner),
                _ => {}
            }
        }
        let depth_of_base = depth + prefixes.len();
        if depth_of_base > self.max_depth {
            let deepest = prefixes
                .get(self.max_depth.saturating_sub(depth))
                .map_or(span, |p| self.span(p));
            self.too_deep(deepest);
            return None;
        }
        let mut node = match base {
            Some(base) => Some(self.node_base(base, depth_of_base)?),
            None => None,
        };
        // Fold the chain from the inside out: `invert retry(2) a` is invert(retry(2)(a)).
        for prefix in prefixes.into_iter().rev() {
            let prefix_span = self.span(&prefix);
            let end = node
                .as_ref()
                .map_or(prefix_span.end, |child| child.span.end);
            let mut inner = prefix.into_inner();
            let keyword_pair = inner.next().expect("decorator_kw");
            let keyword = self.span(&keyword_pair);
            let kind =
                DecoratorKind::from_keyword(keyword_pair.as_str()).expect("decorator keyword");
            let args = inner.next().map(|p| self.args(p));
            node = Some(Node {
                kind: NodeKind::Decorator(Decorator {
                    kind,
                    keyword,
                    args,
                    child: node.map(Box::new),
                }),
                span: prefix_span.start..end,
            });
        }
        node
    }

    fn node_base(&mut self, pair: Pair<'_, Rule>, depth: usize) -> Option<Node> {
        let inner = pair.into_inner().next().expect("control or use");
        let span = self.span(&inner);
        let kind = match inner.as_rule() {
            Rule::control => {
                let mut keyword = None;
                let mut star = None;
                let mut args = None;
                let mut children = Vec::new();
                let mut body = span.clone();
                for part in inner.into_inner() {
                    match part.as_rule() {
                        Rule::ident => keyword = Some(self.ident(part)),
                        Rule::star => star = Some(self.span(&part)),
                        Rule::args => args = Some(self.args(part)),
                        Rule::block => {
                            body = self.span(&part);
                            for child in part.into_inner().filter(|p| p.as_rule() == Rule::node) {
                                children.push(self.node(child, depth + 1)?);
                            }
                        }
                        _ => {}
                    }
                }
                NodeKind::Control(Control {
                    keyword: keyword.expect("keyword"),
                    star,
                    args,
                    children,
                    body,
                })
            }
            _ => NodeKind::Use(self.use_(inner)),
        };
        Some(Node { kind, span })
    }

    fn args(&self, pair: Pair<'_, Rule>) -> Args {
        let span = self.span(&pair);
        let mut items = Vec::new();
        let mut modes = Vec::new();
        for moded in pair.into_inner().filter(|p| p.as_rule() == Rule::moded_arg) {
            for part in moded.into_inner() {
                match part.as_rule() {
                    Rule::mode => modes.push((items.len(), self.mode(part))),
                    _ => items.push(self.arg(part)),
                }
            }
        }
        Args { items, modes, span }
    }

    fn arg(&self, pair: Pair<'_, Rule>) -> Arg {
        let literal = pair.into_inner().next().expect("literal");
        let span = self.span(&literal);
        let text: String = literal.as_str().to_owned();
        let kind = match literal.as_rule() {
            Rule::int_lit | Rule::float_lit => {
                let negative = text.starts_with('-');
                let token = literal
                    .into_inner()
                    .find(|p| p.as_rule() != Rule::minus)
                    .expect("number");
                let mut parts = token.into_inner();
                let body = parts.next().expect("number body").as_str();
                let suffix = parts.next().map(|p| p.as_str().to_owned());
                if token_is_float(body) {
                    ArgKind::Float { suffix }
                } else {
                    ArgKind::Int {
                        negative,
                        value: parse_int(body),
                        suffix,
                    }
                }
            }
            Rule::string_lit => ArgKind::Str,
            Rule::char_lit => ArgKind::Char,
            Rule::bool_lit => ArgKind::Bool(text == "true"),
            _ => ArgKind::Path,
        };
        // `- 5` (as rendered from macro tokens) and `Hand :: Left` become `-5`, `Hand::Left`.
        let text = match kind {
            ArgKind::Str | ArgKind::Char => text,
            _ => strip_comments(&text).split_whitespace().collect(),
        };
        Arg { kind, text, span }
    }
}

/// How many types nest inside `ty` (`u8` is 0, `&u8` 1); counted without recursion.
fn type_depth(ty: &Pair<'_, Rule>) -> usize {
    let mut deepest = 0;
    let mut pending = vec![(ty.clone(), 0)];
    while let Some((pair, depth)) = pending.pop() {
        deepest = deepest.max(depth);
        for inner in pair.into_inner() {
            let deeper = depth + usize::from(inner.as_rule() == Rule::type_);
            pending.push((inner, deeper));
        }
    }
    deepest
}

fn token_is_float(body: &str) -> bool {
    !body.starts_with("0x")
        && !body.starts_with("0b")
        && !body.starts_with("0o")
        && body.contains(['.', 'e', 'E'])
}

fn parse_int(body: &str) -> Option<u128> {
    let digits: String = body.chars().filter(|&c| c != '_').collect();
    let (radix, digits) = match digits.get(..2) {
        Some("0x") => (16, &digits[2..]),
        Some("0o") => (8, &digits[2..]),
        Some("0b") => (2, &digits[2..]),
        _ => (10, &digits[..]),
    };
    u128::from_str_radix(digits, radix).ok()
}

/// `text` with each comment replaced by a space. Pest lets comments sit between the
/// tokens of a type, a path or a number (and its spans of those may end with one), but
/// they are not part of the type or value the text stands for.
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find('/') {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        if tail.starts_with("//") {
            rest = tail.find('\n').map_or("", |end| &tail[end..]);
            out.push(' ');
        } else if tail.starts_with("/*") {
            let (end, _) = scan::block_comment_end(tail.as_bytes(), 0, usize::MAX);
            rest = &tail[end..];
            out.push(' ');
        } else {
            out.push('/');
            rest = &tail[1..];
        }
    }
    out.push_str(rest);
    out
}

/// Joins a type's tokens the way Rust prints them: no spaces around `::`, `<`, `>`, `&`
/// and inside brackets, one after `,` and `;`.
fn normalise_type(text: &str) -> String {
    let mut out = String::new();
    let mut pending_space = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_whitespace() {
            pending_space = true;
            continue;
        }
        let previous = out.chars().last();
        let glue = matches!(c, ':' | '<' | '>' | ',' | ';' | ')' | ']')
            || matches!(previous, Some(':' | '<' | '&' | '(' | '[' | '\'') | None);
        if pending_space && !glue {
            out.push(' ');
        }
        pending_space = false;
        out.push(c);
        if matches!(c, ',' | ';') && chars.peek().is_some() {
            out.push(' ');
            while chars.peek().is_some_and(|c| c.is_whitespace()) {
                chars.next();
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{normalise_type, strip_comments};

    #[test]
    fn comments_are_not_part_of_types_or_paths() {
        assert_eq!(
            normalise_type(&strip_comments("Vec < /* a /* nested */ */ u8 > // b")),
            "Vec<u8>"
        );
        assert_eq!(
            strip_comments("Hand /*r*/ :: Left")
                .split_whitespace()
                .collect::<String>(),
            "Hand::Left"
        );
    }

    #[test]
    fn types_are_normalised() {
        assert_eq!(normalise_type("Vec < u8 >"), "Vec<u8>");
        assert_eq!(normalise_type("& 'a mut [ u8 ; 4 ]"), "&'a mut [u8; 4]");
        assert_eq!(normalise_type("( u8 , Hand )"), "(u8, Hand)");
        assert_eq!(
            normalise_type("std :: collections :: HashMap < K , V >"),
            "std::collections::HashMap<K, V>"
        );
        assert_eq!(normalise_type("&&str"), "&&str");
    }
}
