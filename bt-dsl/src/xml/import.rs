//! BehaviorTree.CPP 4 XML to the language.
//!
//! The converter walks the document once and says something about every construct it
//! cannot carry over: nothing is dropped silently. Spans in the diagnostics are byte
//! ranges into the XML, so [`crate::report::render`] with the XML text shows the line.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use roxmltree::{Document, Node, ParsingOptions};

use crate::MAX_DEPTH;
use crate::ast::{LeafKind, Span};
use crate::diagnostic::{Code, Diagnostic};
use crate::names;

/// The result of importing one XML document.
#[derive(Debug, Clone, PartialEq)]
pub struct Import {
    /// The program in the language. With errors it is a draft: every node that could
    /// not be converted is a `/* ... */` comment saying what it was.
    pub text: String,
    /// Every error and warning, in document order; spans index the XML text.
    pub diagnostics: Vec<Diagnostic>,
}

impl Import {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Pre- and post-condition attributes of BehaviorTree.CPP 4 (scripts on any node).
const SCRIPT_ATTRIBUTES: &[&str] = &[
    "_skipIf",
    "_successIf",
    "_failureIf",
    "_while",
    "_onHalted",
    "_onSuccess",
    "_onFailure",
    "_post",
];

/// Built-in nodes of BehaviorTree.CPP 4 that the language has no equivalent for.
const UNSUPPORTED: &[&str] = &[
    "AlwaysFailure",
    "AlwaysSuccess",
    "EntryUpdated",
    "IfThenElse",
    "KeepRunningUntilFailure",
    "LoopBool",
    "LoopDouble",
    "LoopInt",
    "LoopString",
    "ManualSelector",
    "ParallelAll",
    "Precondition",
    "ReactiveSequenceWithMemory",
    "RunOnce",
    "Script",
    "ScriptCondition",
    "SetBlackboard",
    "SkipUnlessUpdated",
    "Sleep",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "UnsetBlackboard",
    "WaitValueUpdate",
    "WasEntryUpdated",
    "WhileDoElse",
];

/// Converts the BehaviorTree.CPP 4 document `xml` to the language; the leaves trait
/// is called `leaves_name`, since the XML has no such name.
///
/// The text it gives without errors is a source that compiles: a name that is not an
/// identifier is an error (E0310 for `leaves_name`, E0307 for an ID), a name made up
/// from an ID that another name already has (`HaltFoo` beside the action `foo`, whose
/// halt hook is `halt_foo`) gets a number and a warning (W0210), and the text is then
/// compiled, anything the compiler still rejects becoming an error (E0311).
pub fn import(xml: &str, leaves_name: &str) -> Import {
    import_with(xml, Some(leaves_name))
}

/// As [`import`], the leaves trait named as the document records it (the `leaves`
/// attribute of its `<TreeNodesModel>`, which `btc export` writes), else `Leaves`.
pub fn import_as_recorded(xml: &str) -> Import {
    import_with(xml, None)
}

fn import_with(xml: &str, explicit: Option<&str>) -> Import {
    if let Some(leaves_name) = explicit.filter(|name| !valid_name(name)) {
        return Import {
            text: String::new(),
            diagnostics: vec![
                Diagnostic::new(
                    Code::XmlLeavesName,
                    format!("`{leaves_name}` cannot name the leaves trait"),
                    0..0,
                    "nothing imported",
                )
                .with_help(
                    "the leaves trait is a Rust trait: name it with an identifier that is not a \
                     keyword, such as `Leaves`",
                ),
            ],
        };
    }
    let options = ParsingOptions {
        allow_dtd: false,
        ..ParsingOptions::default()
    };
    match too_deep(xml) {
        Some(Limit::Depth(at)) => {
            return Import {
                text: String::new(),
                diagnostics: vec![Diagnostic::new(
                    Code::TooDeep,
                    format!("elements nested deeper than {XML_DEPTH}"),
                    at..at + 1,
                    "too deep",
                )],
            };
        }
        Some(Limit::Attributes(at)) => {
            return Import {
                text: String::new(),
                diagnostics: vec![
                    Diagnostic::new(
                        Code::XmlTooManyAttributes,
                        format!("an element with more than {MAX_ATTRIBUTES} attributes"),
                        at..at + 1,
                        "this element",
                    )
                    .with_help(format!(
                        "a node has a port per attribute, and leaves take at most {MAX_ATTRIBUTES} \
                         parameters here; nothing was imported"
                    )),
                ],
            };
        }
        None => {}
    }
    let doc = match Document::parse_with_options(xml, options) {
        Ok(doc) => doc,
        Err(error) => {
            return Import {
                text: String::new(),
                diagnostics: vec![syntax_error(xml, &error)],
            };
        }
    };
    let mut importer = Importer {
        lines: crate::report::LineIndex::new(xml),
        diagnostics: Vec::new(),
        leaves: Vec::new(),
        leaf_index: HashMap::new(),
        has_model: false,
        trees: HashMap::new(),
        names: Names::default(),
        leaves_name: String::new(),
        origins: Vec::new(),
        params: HashMap::new(),
        current: None,
        clock: false,
        recorded: Recorded::default(),
        subtree_models: HashMap::new(),
        tree_extras: Vec::new(),
        asserts: Vec::new(),
    };
    let text = importer.document(&doc, explicit);
    if !importer.diagnostics.iter().any(Diagnostic::is_error) {
        importer.check_output(&text, tag_span(doc.root_element()));
    }
    let mut diagnostics = importer.diagnostics;
    diagnostics.sort_by_key(|d| (d.span().start, d.code));
    Import {
        text,
        diagnostics: merge_repeats(diagnostics, &crate::report::LineIndex::new(xml)),
    }
}

/// The diagnostics with each repeat of a warning (the same code and message: one cause,
/// such as an attribute ignored on each of 70,000 siblings) folded into its first: a label at
/// the next two places, and the lines of the rest in its help. Nothing is lost, and the
/// report stays as long as the causes, not the document.
fn merge_repeats(
    diagnostics: Vec<Diagnostic>,
    lines: &crate::report::LineIndex<'_>,
) -> Vec<Diagnostic> {
    const LABELLED: usize = 2;
    const LISTED: usize = 5;
    let mut first: HashMap<(Code, String), usize> = HashMap::new();
    let mut out: Vec<Diagnostic> = Vec::new();
    let mut repeats: Vec<Vec<Span>> = Vec::new();
    for diagnostic in diagnostics {
        // An error is a place to fix; each keeps its own report.
        if diagnostic.is_error() {
            out.push(diagnostic);
            repeats.push(Vec::new());
            continue;
        }
        match first.get(&(diagnostic.code, diagnostic.message.clone())) {
            Some(&index) => repeats[index].push(diagnostic.span()),
            None => {
                first.insert((diagnostic.code, diagnostic.message.clone()), out.len());
                out.push(diagnostic);
                repeats.push(Vec::new());
            }
        }
    }
    for (diagnostic, spans) in out.iter_mut().zip(repeats) {
        if spans.is_empty() {
            continue;
        }
        for span in spans.iter().take(LABELLED) {
            diagnostic.labels.push(crate::diagnostic::Label {
                span: span.clone(),
                message: "the same here".into(),
            });
        }
        let listed: Vec<String> = spans
            .iter()
            .take(LISTED)
            .map(|span| {
                let (line, column) = lines.line_col(span.start);
                format!("{line}:{column}")
            })
            .collect();
        let rest = spans.len().saturating_sub(LISTED);
        let more = match rest {
            0 => String::new(),
            n => format!(" and {n} more"),
        };
        let note = format!(
            "the same at {} more place{} ({}{more})",
            spans.len(),
            if spans.len() == 1 { "" } else { "s" },
            listed.join(", ")
        );
        diagnostic.help = Some(match diagnostic.help.take() {
            Some(help) => format!("{help}; {note}"),
            None => note,
        });
    }
    out
}

/// The most attributes one element may have: a leaf's ports are its parameters, and
/// no node has this many. Refused before parsing, as the XML parser looks for a
/// duplicate among an element's attributes for each one.
const MAX_ATTRIBUTES: usize = 256;

/// What [`too_deep`] found past a limit, at the offset of the start tag.
enum Limit {
    Depth(usize),
    Attributes(usize),
}

/// How deeply elements may nest: the language's limit and room for `<root>` and
/// `<BehaviorTree>`. The XML parser recurses, so deeper input is refused before it.
const XML_DEPTH: usize = MAX_DEPTH + 8;

/// The first start tag nested deeper than [`XML_DEPTH`], or with more than
/// [`MAX_ATTRIBUTES`] attributes, by one scan that skips comments, CDATA, declarations
/// and quoted attribute values.
fn too_deep(xml: &str) -> Option<Limit> {
    let bytes = xml.as_bytes();
    let skip_past = |from: usize, end: &str| {
        xml[from..]
            .find(end)
            .map_or(bytes.len(), |i| from + i + end.len())
    };
    let mut depth = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &xml[i..];
        if rest.starts_with("<!--") {
            i = skip_past(i, "-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_past(i, "]]>");
        } else if rest.starts_with("<?") {
            i = skip_past(i, "?>");
        } else if rest.starts_with("<!") {
            i = skip_past(i, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_past(i, ">");
        } else {
            let start = i;
            let mut quote = None;
            let mut attributes = 0;
            i += 1;
            while i < bytes.len() {
                match (quote, bytes[i]) {
                    (Some(q), c) if c == q => quote = None,
                    (None, c @ (b'"' | b'\'')) => {
                        quote = Some(c);
                        attributes += 1;
                    }
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            if attributes > MAX_ATTRIBUTES {
                return Some(Limit::Attributes(start));
            }
            if bytes.get(i.wrapping_sub(1)) != Some(&b'/') {
                depth += 1;
                if depth > XML_DEPTH {
                    return Some(Limit::Depth(start));
                }
            }
            i += 1;
        }
    }
    None
}

fn syntax_error(xml: &str, error: &roxmltree::Error) -> Diagnostic {
    let pos = error.pos();
    // roxmltree places a refused DTD at the start of the document, which after an XML
    // declaration is not where the DTD is: the label goes on the `<!DOCTYPE` itself.
    let doctype = matches!(error, roxmltree::Error::DtdDetected)
        .then(|| xml.find("<!DOCTYPE"))
        .flatten();
    let offset = doctype.unwrap_or_else(|| offset_of(xml, pos.row as usize, pos.col as usize));
    let end = xml[offset..]
        .chars()
        .next()
        .map_or(offset, |c| offset + c.len_utf8());
    Diagnostic::new(
        Code::XmlSyntax,
        format!("malformed XML: {error}"),
        offset..end,
        "here",
    )
}

/// The byte offset of the 1-based `row` and `col` (in characters).
fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut line_start = 0;
    for _ in 1..row {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line = &text[line_start..];
    line.char_indices()
        .nth(col.saturating_sub(1))
        .map_or(text.len(), |(i, _)| line_start + i)
}

/// One leaf of the leaves block being built.
struct Leaf {
    kind: LeafKind,
    name: String,
    ports: Vec<Port>,
    /// The names of the model's output and inout ports, which have no equivalent.
    outputs: Vec<String>,
    /// Where it is declared: its model entry, or its first use.
    span: Span,
    /// What the model entry records that BehaviorTree.CPP has no word for: ` state T`,
    /// ` ensures c, !d` as they follow the parameters, and the doc comments.
    state: Option<String>,
    ensures: Option<String>,
    doc: Option<String>,
}

/// What the document records of the source that BehaviorTree.CPP has no word for, on
/// its `<TreeNodesModel>` (`docs/interop.md`, "What only the language has").
#[derive(Default)]
struct Recorded {
    leaves: Option<String>,
    vis: Option<String>,
    doc: Option<String>,
    clock: Option<String>,
    clock_doc: Option<String>,
}

/// An `<Assert tree="T">`: the XML ID of the tree, its properties with the spans of
/// their elements, and its own span.
struct AssertItem {
    tree: String,
    properties: Vec<(String, Span)>,
    span: Span,
}

/// The names the imported source declares in its one namespace, the leaves trait,
/// trees, leaves, the start and halt hooks of actions, with what each one is, so that a
/// name made up from an ID can avoid them.
#[derive(Default)]
struct Names {
    taken: HashMap<String, String>,
}

impl Names {
    /// Takes `name` as it is, for `what`.
    fn claim_exact(&mut self, name: &str, what: String) {
        self.taken.entry(name.to_owned()).or_insert(what);
    }

    /// Takes `wanted` for `what` when it (and for an action its hooks) is free, else the
    /// first of `wanted2`, `wanted3`, ... (`wanted_2`, ... with `separator` `_`) that is:
    /// the name taken, and what held `wanted` when it was not free.
    fn claim(
        &mut self,
        wanted: &str,
        separator: &str,
        action: bool,
        what: &str,
    ) -> (String, Option<String>) {
        let hooks = |name: &str| -> Vec<String> {
            if action {
                vec![format!("start_{name}"), format!("halt_{name}")]
            } else {
                Vec::new()
            }
        };
        let clash = |names: &Self, name: &str| {
            std::iter::once(name.to_owned())
                .chain(hooks(name))
                .find_map(|n| names.taken.get(&n).map(|held| format!("`{n}` is {held}")))
        };
        let first = clash(self, wanted);
        let mut name = wanted.to_owned();
        let mut n = 2;
        while clash(self, &name).is_some() {
            name = format!("{wanted}{separator}{n}");
            n += 1;
        }
        self.taken.insert(name.clone(), what.to_owned());
        for hook in hooks(&name) {
            self.taken.insert(
                hook,
                format!("the start or halt hook of the action `{name}`"),
            );
        }
        (name, first)
    }
}

struct Port {
    /// The name in the XML, which instances use as an attribute.
    xml_name: String,
    /// The parameter's name.
    name: String,
    /// The parameter's Rust type.
    ty: String,
    default: Option<String>,
}

/// A converted node, ready to print.
enum Out {
    Control(String, Vec<Out>),
    Decorator(String, Box<Out>),
    /// A leaf or tree use, its arguments, and the element it comes from.
    Use(String, Vec<String>, Span),
    /// What could not be converted, said in a comment.
    Missing(String),
}

struct Importer<'x> {
    /// The lines of the XML, for the line numbers in comments of the draft.
    lines: crate::report::LineIndex<'x>,
    diagnostics: Vec<Diagnostic>,
    leaves: Vec<Leaf>,
    /// XML ID to index into `leaves`.
    leaf_index: HashMap<String, usize>,
    has_model: bool,
    /// XML tree ID to our tree name.
    trees: HashMap<String, String>,
    names: Names,
    /// Where the printed text came from: byte ranges of the text, in order and not
    /// overlapping, and the XML spans they were made from.
    origins: Vec<(Span, Span)>,
    /// XML tree ID to the parameters of that tree: the ports its `<SubTree>` uses set.
    params: HashMap<String, Vec<TreeParam>>,
    /// The XML ID of the tree being converted.
    current: Option<String>,
    /// Whether a timing node was imported, so that the leaves block needs a clock.
    clock: bool,
    recorded: Recorded,
    /// XML tree ID to the ports its `<SubTree>` model entry declares: XML name, Rust type.
    subtree_models: HashMap<String, Vec<(String, String, Span)>>,
    /// The visibility and doc comments of each `<BehaviorTree>`, in document order.
    tree_extras: Vec<(Option<String>, Option<String>)>,
    asserts: Vec<AssertItem>,
    /// The leaves trait's name.
    leaves_name: String,
}

/// A parameter of an imported tree: a port that `<SubTree>` uses of it set.
struct TreeParam {
    /// The port's name in the XML.
    xml_name: String,
    /// The parameter's name.
    name: String,
    /// Its Rust type: that of the first leaf port in the tree that reads it (`{name}`),
    /// else `&str`.
    ty: String,
}

/// `<` and the tag's name as written, prefix included (`<bt:Sequence`).
fn tag_span(node: Node<'_, '_>) -> Span {
    let start = node.range().start;
    let name = node
        .document()
        .input_text()
        .get(start + 1..)
        .unwrap_or_default();
    let len = name
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .unwrap_or(name.len());
    start..start + 1 + len
}

fn elements<'a, 'input>(node: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
    node.children().filter(Node::is_element)
}

/// A name that can be written as a leaf, parameter, tree or trait name: what the
/// generated code can use as it is ([`names::is_rust_identifier`]) and not one of our
/// keywords.
fn valid_name(name: &str) -> bool {
    names::is_rust_identifier(name)
        && !names::RESERVED.contains(&name)
        && !names::ITEM_KEYWORDS.contains(&name)
}

impl Importer<'_> {
    /// The line `el` begins on.
    fn line_of(&self, el: Node<'_, '_>) -> usize {
        self.lines.line_col(el.range().start).0
    }

    fn error(&mut self, code: Code, message: String, span: Span, label: &str) -> &mut Diagnostic {
        self.diagnostics
            .push(Diagnostic::new(code, message, span, label));
        self.diagnostics.last_mut().expect("just pushed")
    }

    fn document(&mut self, doc: &Document<'_>, explicit: Option<&str>) -> String {
        let root = doc.root_element();
        if root.tag_name().name() != "root" {
            self.error(
                Code::XmlStructure,
                format!(
                    "the document element is `<{}>`, not `<root>`",
                    root.tag_name().name()
                ),
                tag_span(root),
                "expected `<root BTCPP_format=\"4\">`",
            );
            return String::new();
        }
        self.root_attributes(root);
        let models: Vec<Node<'_, '_>> = elements(root)
            .filter(|n| n.tag_name().name() == "TreeNodesModel")
            .collect();
        for model in &models {
            self.model_attributes(*model);
        }
        // `--leaves` wins over the name the document records.
        self.leaves_name = explicit
            .map(str::to_owned)
            .or_else(|| self.recorded.leaves.clone())
            .unwrap_or_else(|| "Leaves".to_owned());
        let leaves_name = self.leaves_name.clone();
        self.names
            .claim_exact(&leaves_name, "the leaves trait".to_owned());
        for model in models {
            self.has_model = true;
            self.model(model);
        }
        let trees: Vec<Node<'_, '_>> = elements(root)
            .filter(|n| n.tag_name().name() == "BehaviorTree")
            .collect();
        let mut names: Vec<(String, Span)> = Vec::new();
        for tree in &trees {
            let name = self.tree_name(*tree, &mut names);
            names.push((name, tag_span(*tree)));
        }
        for child in elements(root) {
            match child.tag_name().name() {
                "BehaviorTree" | "TreeNodesModel" => {}
                "Assert" => self.assert_item(child),
                "include" => {
                    self.error(
                        Code::XmlUnsupportedNode,
                        "`<include>` has no equivalent".into(),
                        tag_span(child),
                        "not imported",
                    )
                    .help = Some(
                        "import the included file separately and put the trees in one file".into(),
                    );
                }
                other => {
                    self.error(
                        Code::XmlStructure,
                        format!("unexpected `<{other}>` in `<root>`"),
                        tag_span(child),
                        "not imported",
                    );
                }
            }
        }
        self.tree_params(&trees);
        let main = self.main_tree(root, &trees);
        let mut bodies = Vec::new();
        for (tree, (name, span)) in trees.iter().zip(&names) {
            self.current = tree.attribute("ID").map(str::to_owned);
            let body = self.tree_body(*tree);
            let params = self.current.as_ref().and_then(|id| self.params.get(id));
            let header = match params {
                Some(params) if !params.is_empty() => {
                    let params: Vec<String> = params
                        .iter()
                        .map(|p| format!("{}: {}", p.name, p.ty))
                        .collect();
                    format!("{name}({})", params.join(", "))
                }
                _ => name.clone(),
            };
            let (vis, doc) = self
                .tree_extras
                .get(bodies.len())
                .cloned()
                .unwrap_or_default();
            // A document that records the source records its visibilities: the main
            // tree stays as the source wrote it (chosen there by `--tree`).
            let promote =
                main.is_some() && main == tree.attribute("ID") && self.recorded.leaves.is_none();
            let keyword = match (vis, promote) {
                (Some(vis), _) => format!("{vis} tree"),
                (None, true) => "pub tree".to_owned(),
                (None, false) => "tree".to_owned(),
            };
            bodies.push((format!("{keyword} {header}"), span.clone(), body, doc));
        }
        self.current = None;
        if trees.is_empty() {
            self.error(
                Code::XmlStructure,
                "the document has no `<BehaviorTree>`".into(),
                tag_span(root),
                "no tree in here",
            );
        }
        self.print(&leaves_name, &bodies)
    }

    /// What the `<TreeNodesModel>` records of the leaves block: `leaves`, `visibility`,
    /// `doc`, `clock` and `clock_doc`. Other attributes get W0305.
    fn model_attributes(&mut self, model: Node<'_, '_>) {
        for attribute in model.attributes() {
            let value = attribute.value();
            let range = attribute.range();
            match attribute.name() {
                "leaves" | "clock" => {
                    if valid_name(value) {
                        let slot = match attribute.name() {
                            "leaves" => &mut self.recorded.leaves,
                            _ => &mut self.recorded.clock,
                        };
                        *slot = Some(value.to_owned());
                    } else {
                        self.annotation_error(&attribute, "is not an identifier");
                    }
                }
                "visibility" => self.recorded.vis = self.visibility(&attribute),
                "doc" => self.recorded.doc = self.doc(&attribute),
                "clock_doc" => self.recorded.clock_doc = self.doc(&attribute),
                other => {
                    self.error(
                        Code::XmlIgnoredAttribute,
                        format!("attribute `{other}` of `<TreeNodesModel>` is ignored"),
                        range,
                        "ignored",
                    );
                }
            }
        }
    }

    /// E0312 at `attribute`, a value export writes, that `why` cannot be read back.
    fn annotation_error(&mut self, attribute: &roxmltree::Attribute<'_, '_>, why: &str) {
        self.error(
            Code::XmlAnnotation,
            format!("`{}=\"{}\"` {why}", attribute.name(), attribute.value()),
            attribute.range(),
            "not imported",
        )
        .help = Some(
            "`btc export` writes this attribute for what BehaviorTree.CPP has no word for; \
             write it as export does, or remove it"
                .into(),
        );
    }

    /// A `visibility` attribute: a Rust visibility, `pub` or `pub(...)`.
    fn visibility(&mut self, attribute: &roxmltree::Attribute<'_, '_>) -> Option<String> {
        let value = attribute.value().trim();
        match syn::parse_str::<syn::Visibility>(value) {
            Ok(syn::Visibility::Public(_) | syn::Visibility::Restricted(_)) => {
                Some(value.to_owned())
            }
            _ => {
                self.annotation_error(attribute, "is not a Rust visibility such as `pub`");
                None
            }
        }
    }

    /// A `doc` attribute: doc comments (`/// ...`, `/** ... */`) and whitespace only.
    fn doc(&mut self, attribute: &roxmltree::Attribute<'_, '_>) -> Option<String> {
        let value = attribute.value();
        let comments = crate::parse::comments::comments(value);
        let mut end = 0;
        let mut ok = !comments.is_empty();
        for comment in &comments {
            let text = &value[comment.span.clone()];
            ok &= value[end..comment.span.start].trim().is_empty()
                && crate::codegen::docs::doc_text(text).is_some()
                && !text.starts_with("/*") | text.ends_with("*/");
            end = comment.span.end;
        }
        if ok && value[end..].trim().is_empty() {
            Some(value.to_owned())
        } else {
            self.annotation_error(attribute, "is not doc comments");
            None
        }
    }

    /// A `state` or `ensures` attribute: text that stays inside its declaration, one
    /// line of Rust tokens without braces (the compiler checks the rest).
    fn declaration_part(&mut self, attribute: &roxmltree::Attribute<'_, '_>) -> Option<String> {
        let value = attribute.value().trim();
        if stays_inside(value)
            && (attribute.name() != "state" || syn::parse_str::<syn::Type>(value).is_ok())
        {
            Some(value.to_owned())
        } else {
            let why = match attribute.name() {
                "state" => "is not a Rust type",
                _ => "is not a list of conditions such as `at(p), !busy`",
            };
            self.annotation_error(attribute, why);
            None
        }
    }

    /// An `<Assert tree="T">` with a `<Property>` per property, as export writes the
    /// `assert` items.
    fn assert_item(&mut self, el: Node<'_, '_>) {
        let Some(tree) = el.attribute("tree") else {
            self.error(
                Code::XmlAnnotation,
                "an `<Assert>` without a `tree`".into(),
                tag_span(el),
                "needs `tree=\"...\"`",
            );
            return;
        };
        let mut properties = Vec::new();
        for property in elements(el) {
            let text = property.text().unwrap_or_default().trim();
            if property.tag_name().name() == "Property" && stays_inside(text) && !text.is_empty() {
                properties.push((text.to_owned(), tag_span(property)));
            } else {
                self.error(
                    Code::XmlAnnotation,
                    format!(
                        "`<{}>` in `<Assert>` is not a property",
                        property.tag_name().name()
                    ),
                    tag_span(property),
                    "not imported",
                )
                .help = Some(
                    "export writes one `<Property>` per property: `converges`, \
                     `a requires c`, `exclusive a, b`"
                        .into(),
                );
            }
        }
        self.asserts.push(AssertItem {
            tree: tree.to_owned(),
            properties,
            span: tag_span(el),
        });
    }

    fn root_attributes(&mut self, root: Node<'_, '_>) {
        match root.attribute("BTCPP_format") {
            Some("4") => {}
            Some(other) => {
                let span = root
                    .attributes()
                    .find(|a| a.name() == "BTCPP_format")
                    .map_or_else(|| tag_span(root), |a| a.range());
                self.error(
                    Code::XmlFormat,
                    format!("`BTCPP_format=\"{other}\"`: only format 4 is read"),
                    span,
                    "read as format 4",
                );
            }
            None => {
                self.error(
                    Code::XmlFormat,
                    "no `BTCPP_format` attribute: read as format 4".into(),
                    tag_span(root),
                    "format 3 names some nodes differently",
                );
            }
        }
        for attribute in root.attributes() {
            // Which tree runs first is the program's choice in the language, not the file's.
            if !matches!(attribute.name(), "BTCPP_format" | "main_tree_to_execute") {
                self.error(
                    Code::XmlIgnoredAttribute,
                    format!("attribute `{}` of `<root>` is ignored", attribute.name()),
                    attribute.range(),
                    "ignored",
                );
            }
        }
    }

    fn model(&mut self, model: Node<'_, '_>) {
        for entry in elements(model) {
            let kind = match entry.tag_name().name() {
                "Action" => LeafKind::Action,
                "Condition" => LeafKind::Condition,
                // Custom controls and decorators are reported where they are used.
                "Control" | "Decorator" => continue,
                "SubTree" => {
                    self.subtree_model(entry);
                    continue;
                }
                other => {
                    self.error(
                        Code::XmlIgnoredAttribute,
                        format!("`<{other}>` in `<TreeNodesModel>` is ignored"),
                        tag_span(entry),
                        "ignored",
                    );
                    continue;
                }
            };
            let Some(id) = entry.attribute("ID") else {
                self.error(
                    Code::XmlStructure,
                    "a model entry without an `ID`".into(),
                    tag_span(entry),
                    "needs `ID=\"...\"`",
                );
                continue;
            };
            if self.leaf_index.contains_key(id) {
                self.error(
                    Code::XmlBadName,
                    format!("`{id}` is declared twice in the model"),
                    tag_span(entry),
                    "second declaration, ignored",
                );
                continue;
            }
            let mut ports: Vec<Port> = Vec::new();
            let mut port_names = HashSet::new();
            let mut outputs = Vec::new();
            for port in elements(entry) {
                match port.tag_name().name() {
                    "input_port" => {
                        if let Some(port) = self.port(port, id, &port_names) {
                            port_names.insert(port.name.clone());
                            ports.push(port);
                        }
                    }
                    "output_port" | "inout_port" => {
                        outputs.extend(port.attribute("name").map(str::to_owned));
                        self.error(
                            Code::XmlBlackboard,
                            format!(
                                "`{id}` has an output port `{}`: leaves have no outputs here",
                                port.attribute("name").unwrap_or("?")
                            ),
                            tag_span(port),
                            "not imported",
                        )
                        .help =
                            Some("keep such state in the type that implements the leaves".into());
                    }
                    // Groot2 keeps descriptions and editor data here.
                    _ => {}
                }
            }
            let index = self.add_leaf(id, kind, ports, tag_span(entry));
            self.leaves[index].outputs = outputs;
            for attribute in entry.attributes() {
                match attribute.name() {
                    "state" => self.leaves[index].state = self.declaration_part(&attribute),
                    "ensures" => self.leaves[index].ensures = self.declaration_part(&attribute),
                    "doc" => self.leaves[index].doc = self.doc(&attribute),
                    // Groot2's `editable` and the like.
                    _ => {}
                }
            }
        }
    }

    /// A `<SubTree ID="T">` entry of the model, which Groot2 writes and export writes for
    /// a tree with parameters: its input ports are the parameters, typed.
    fn subtree_model(&mut self, entry: Node<'_, '_>) {
        let Some(id) = entry.attribute("ID") else {
            return;
        };
        let mut ports = Vec::new();
        for port in elements(entry).filter(|p| p.tag_name().name() == "input_port") {
            let Some(name) = port.attribute("name") else {
                continue;
            };
            let ty = match port.attribute("type") {
                Some(ty) => match rust_type(ty) {
                    Some(ty) => ty,
                    None => {
                        self.error(
                            Code::XmlBadValue,
                            format!("the type `{ty}` of port `{name}` is not a Rust type"),
                            tag_span(port),
                            "imported as `&str`",
                        );
                        "&str".to_owned()
                    }
                },
                // Typed by the leaves that read it, as without a model.
                None => String::new(),
            };
            ports.push((name.to_owned(), ty, tag_span(port)));
        }
        self.subtree_models.insert(id.to_owned(), ports);
    }

    fn port(&mut self, port: Node<'_, '_>, id: &str, others: &HashSet<String>) -> Option<Port> {
        let Some(xml_name) = port.attribute("name") else {
            self.error(
                Code::XmlStructure,
                format!("a port of `{id}` without a `name`"),
                tag_span(port),
                "needs `name=\"...\"`",
            );
            return None;
        };
        let name = self.param_name(xml_name, id, tag_span(port), others)?;
        let ty = match port.attribute("type") {
            Some(ty) => match rust_type(ty) {
                Some(ty) => ty,
                None => {
                    self.error(
                        Code::XmlBadValue,
                        format!("the type `{ty}` of port `{xml_name}` is not a Rust type"),
                        tag_span(port),
                        "imported as `&str`",
                    )
                    .help = Some("C++ types other than strings, numbers, `bool` and `char` have no Rust equivalent: write the Rust type in the model's `type`".into());
                    "&str".to_owned()
                }
            },
            None => {
                self.error(
                    Code::XmlUntypedPort,
                    format!("port `{xml_name}` of `{id}` has no type: imported as `&str`"),
                    tag_span(port),
                    "no `type`",
                );
                "&str".to_owned()
            }
        };
        Some(Port {
            xml_name: xml_name.to_owned(),
            name,
            ty,
            default: port.attribute("default").map(str::to_owned),
        })
    }

    /// The parameter name for the port `xml_name` of `id`, beside the ports named
    /// `others`: `None`, with E0307, when it cannot be one.
    fn param_name(
        &mut self,
        xml_name: &str,
        id: &str,
        span: Span,
        others: &HashSet<String>,
    ) -> Option<String> {
        let wanted = names::to_snake_case(xml_name);
        if !valid_name(&wanted) {
            self.error(
                Code::XmlBadName,
                format!("port `{xml_name}` of `{id}` cannot be a parameter name"),
                span,
                "not an identifier, or a keyword",
            );
            return None;
        }
        let mut name = wanted.clone();
        let mut n = 2;
        while others.contains(&name) {
            name = format!("{wanted}_{n}");
            n += 1;
        }
        if name != wanted {
            self.renamed(
                &format!("port `{xml_name}` of `{id}`"),
                &name,
                format!("`{id}` has another port named `{wanted}`"),
                span,
            );
        }
        Some(name)
    }

    /// W0210: what the XML calls `what` is imported as `name`, since `clash`.
    fn renamed(&mut self, what: &str, name: &str, clash: String, span: Span) {
        self.error(
            Code::XmlRenamed,
            format!("{what} is imported as `{name}`"),
            span,
            "renamed",
        )
        .help = Some(format!("the name it would get is taken: {clash}"));
    }

    fn add_leaf(&mut self, id: &str, kind: LeafKind, ports: Vec<Port>, span: Span) -> usize {
        let wanted = names::to_snake_case(id);
        let name = if valid_name(&wanted) {
            let what = format!("the leaf from ID `{id}`");
            let (name, clash) = self
                .names
                .claim(&wanted, "_", kind == LeafKind::Action, &what);
            if let Some(clash) = clash {
                self.renamed(&format!("`{id}`"), &name, clash, span.clone());
            }
            name
        } else {
            self.error(
                Code::XmlBadName,
                format!("`{id}` cannot be a leaf name"),
                span.clone(),
                "not an identifier, or a keyword",
            );
            wanted
        };
        self.leaves.push(Leaf {
            kind,
            name,
            ports,
            outputs: Vec::new(),
            span,
            state: None,
            ensures: None,
            doc: None,
        });
        self.leaf_index.insert(id.to_owned(), self.leaves.len() - 1);
        self.leaves.len() - 1
    }

    fn tree_name(&mut self, tree: Node<'_, '_>, taken: &mut [(String, Span)]) -> String {
        let Some(id) = tree.attribute("ID") else {
            self.error(
                Code::XmlStructure,
                "a `<BehaviorTree>` without an `ID`".into(),
                tag_span(tree),
                "needs `ID=\"...\"`",
            );
            let wanted = format!("Tree{}", taken.len() + 1);
            self.tree_extras.push((None, None));
            return self.names.claim(&wanted, "_", false, "a tree").0;
        };
        let wanted = names::to_upper_camel_case(id);
        let name = if valid_name(&wanted) {
            let what = format!("the tree from ID `{id}`");
            let (name, clash) = self.names.claim(&wanted, "", false, &what);
            if let Some(clash) = clash {
                self.renamed(&format!("`{id}`"), &name, clash, tag_span(tree));
            }
            name
        } else {
            self.error(
                Code::XmlBadName,
                format!("`{id}` cannot be a tree name"),
                tag_span(tree),
                "not an identifier, or a keyword",
            );
            wanted
        };
        self.trees.insert(id.to_owned(), name.clone());
        let mut extras = (None, None);
        for attribute in tree.attributes() {
            if attribute.name() == "visibility" {
                extras.0 = self.visibility(&attribute);
            } else if attribute.name() == "doc" {
                extras.1 = self.doc(&attribute);
            } else if attribute.name() != "ID" {
                self.error(
                    Code::XmlIgnoredAttribute,
                    format!(
                        "attribute `{}` of `<BehaviorTree>` is ignored",
                        attribute.name()
                    ),
                    attribute.range(),
                    "ignored",
                );
            }
        }
        self.tree_extras.push(extras);
        name
    }

    /// The ID of the tree `main_tree_to_execute` names when the language's rule would
    /// not choose it by itself ([`crate::select::main_tree`]): it is one of several trees
    /// without parameters that no other tree uses. Written `pub`, it is the one chosen, so
    /// `btc export` and `btc run` work on the tree the file runs first.
    /// One that names no tree is W0305.
    fn main_tree<'a>(&mut self, root: Node<'a, '_>, trees: &[Node<'a, '_>]) -> Option<&'a str> {
        let attribute = root
            .attributes()
            .find(|a| a.name() == "main_tree_to_execute")?;
        let main = attribute.value();
        let ids = trees.iter().filter_map(|tree| tree.attribute("ID"));
        if !ids.clone().any(|id| id == main) {
            let close = names::did_you_mean(main, ids);
            self.error(
                Code::XmlIgnoredAttribute,
                format!("`main_tree_to_execute` names no tree: there is no `<BehaviorTree ID=\"{main}\">`"),
                attribute.range(),
                "ignored",
            )
            .help = close.map(|close| format!("did you mean `{close}`?"));
            return None;
        }
        let used: HashSet<&str> = trees
            .iter()
            .flat_map(|tree| {
                let id = tree.attribute("ID");
                tree.descendants()
                    .filter(|n| n.is_element() && n.tag_name().name() == "SubTree")
                    .filter_map(|n| n.attribute("ID"))
                    .filter(move |used| Some(*used) != id)
            })
            .collect();
        let candidates: Vec<&str> = trees
            .iter()
            .filter_map(|tree| tree.attribute("ID"))
            .filter(|id| !used.contains(id))
            .filter(|id| self.params.get(*id).is_none_or(Vec::is_empty))
            .collect();
        (candidates.len() > 1 && candidates.contains(&main)).then_some(main)
    }

    /// The parameters of each tree of `trees`: the ports its `<SubTree>` uses set, in the
    /// order they are first met, each typed by the first leaf port in the tree that reads
    /// it as `{port}` (or the parameter of a tree it passes it on to), else `&str`.
    fn tree_params(&mut self, trees: &[Node<'_, '_>]) {
        let is_port = |name: &str| {
            !matches!(name, "ID" | "name" | "_autoremap") && !SCRIPT_ATTRIBUTES.contains(&name)
        };
        // The names taken in each tree's parameters, XML and ours, so that each port is
        // looked up once however many a use sets.
        let mut known: HashMap<String, (HashSet<String>, HashSet<String>)> = HashMap::new();
        // A `<SubTree>` model entry gives the parameters in its order, with their types.
        for tree in trees {
            let Some(id) = tree.attribute("ID") else {
                continue;
            };
            let Some(ports) = self.subtree_models.get(id).cloned() else {
                continue;
            };
            let (xml_names, names) = known.entry(id.to_owned()).or_default();
            for (xml_name, ty, span) in ports {
                if !xml_names.insert(xml_name.clone()) {
                    continue;
                }
                if let Some(name) = self.param_name(&xml_name, id, span, names) {
                    names.insert(name.clone());
                    self.params
                        .entry(id.to_owned())
                        .or_default()
                        .push(TreeParam { xml_name, name, ty });
                }
            }
        }
        for tree in trees {
            for use_ in tree
                .descendants()
                .filter(|n| n.is_element() && n.tag_name().name() == "SubTree")
            {
                let Some(id) = use_
                    .attribute("ID")
                    .filter(|id| self.trees.contains_key(*id))
                else {
                    continue;
                };
                let (xml_names, names) = known.entry(id.to_owned()).or_default();
                for attribute in use_.attributes().filter(|a| is_port(a.name())) {
                    if !xml_names.insert(attribute.name().to_owned()) {
                        continue;
                    }
                    if let Some(name) =
                        self.param_name(attribute.name(), id, attribute.range(), names)
                    {
                        names.insert(name.clone());
                        self.params
                            .entry(id.to_owned())
                            .or_default()
                            .push(TreeParam {
                                xml_name: attribute.name().to_owned(),
                                name,
                                ty: String::new(),
                            });
                    }
                }
            }
        }
        // Where each tree reads each `{key}`, in document order: the element and the
        // port, found in one pass over the tree.
        type Reads<'a, 'input> = HashMap<&'a str, Vec<(Node<'a, 'input>, &'a str)>>;
        let mut reads: Vec<Reads<'_, '_>> = Vec::new();
        for tree in trees {
            let mut first: Reads<'_, '_> = HashMap::new();
            for el in tree.descendants().filter(Node::is_element) {
                for attribute in el.attributes() {
                    let value = attribute.value().trim();
                    if let Some(key) = value.strip_prefix('{').and_then(|v| v.strip_suffix('}')) {
                        first.entry(key).or_default().push((el, attribute.name()));
                    }
                }
            }
            reads.push(first);
        }
        // Types, from the leaves that read a parameter, then passed on through uses until
        // nothing changes (a tree reads its parameter only through the tree it passes it to).
        for _ in 0..=trees.len() {
            let mut changed = false;
            for (tree, reads) in trees.iter().zip(&reads) {
                let Some(id) = tree.attribute("ID") else {
                    continue;
                };
                let Some(params) = self.params.get(id) else {
                    continue;
                };
                let untyped: Vec<(usize, String)> = params
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.ty.is_empty())
                    .map(|(i, p)| (i, p.xml_name.clone()))
                    .collect();
                for (i, port) in untyped {
                    let ty = reads.get(port.as_str()).and_then(|reads| {
                        reads
                            .iter()
                            .find_map(|(el, attribute)| self.port_type(*el, attribute))
                    });
                    if let Some(ty) = ty {
                        self.params.get_mut(id).expect("has parameters")[i].ty = ty;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        for param in self.params.values_mut().flatten() {
            if param.ty.is_empty() {
                param.ty = "&str".to_owned();
            }
        }
    }

    /// The Rust type of the port `port` of the node `el` when it is known: a leaf's
    /// from the model, a tree's parameter once typed; `&str` for a leaf without a model.
    fn port_type(&self, el: Node<'_, '_>, port: &str) -> Option<String> {
        let tag = el.tag_name().name();
        if tag == "SubTree" {
            let params = self.params.get(el.attribute("ID")?)?;
            let param = params.iter().find(|p| p.xml_name == port)?;
            return (!param.ty.is_empty()).then(|| param.ty.clone());
        }
        if elements(el).next().is_some() {
            return None;
        }
        let id = if matches!(tag, "Action" | "Condition") {
            el.attribute("ID")?
        } else {
            tag
        };
        match self.leaf_index.get(id) {
            Some(&index) => self.leaves[index]
                .ports
                .iter()
                .find(|p| p.xml_name == port)
                .map(|p| p.ty.clone()),
            None => Some("&str".to_owned()),
        }
    }

    /// The parameter of the tree being converted that the port value `value` reads
    /// (`{place}`), if it is one.
    fn param_read(&self, value: &str) -> Option<String> {
        let key = value.trim().strip_prefix('{')?.strip_suffix('}')?;
        let params = self.params.get(self.current.as_ref()?)?;
        params
            .iter()
            .find(|p| p.xml_name == key)
            .map(|p| p.name.clone())
    }

    fn tree_body(&mut self, tree: Node<'_, '_>) -> Out {
        let children: Vec<_> = elements(tree).collect();
        if children.len() != 1 {
            self.error(
                Code::XmlStructure,
                format!(
                    "a `<BehaviorTree>` needs exactly one root node, not {}",
                    children.len()
                ),
                tag_span(tree),
                "here",
            );
        }
        match children.first() {
            Some(root) => self.node(*root, 1),
            None => Out::Missing("empty tree".into()),
        }
    }

    /// Converts one node element and what it holds.
    fn node(&mut self, el: Node<'_, '_>, depth: usize) -> Out {
        let span = tag_span(el);
        let line = self.line_of(el);
        let tag = el.tag_name().name();
        if depth > MAX_DEPTH {
            self.error(
                Code::TooDeep,
                format!("nodes nested deeper than {MAX_DEPTH}"),
                span,
                "too deep",
            );
            return Out::Missing(format!("line {line}: nested too deep"));
        }
        // `<Action ID="x"/>` and `<x/>` are the same node, and so are `<Control ID="Sequence">`
        // and `<Sequence>`.
        let generic = matches!(tag, "Action" | "Condition" | "Control" | "Decorator");
        let kind = if generic {
            match el.attribute("ID") {
                Some(id) => id,
                None => {
                    self.error(
                        Code::XmlStructure,
                        format!("`<{tag}>` without an `ID`"),
                        span,
                        "needs `ID=\"...\"`",
                    );
                    return Out::Missing(format!("line {line}: <{tag}> without ID"));
                }
            }
        } else {
            tag
        };
        let mut handled: Vec<&str> = if generic { vec!["ID"] } else { Vec::new() };
        let out = match kind {
            "ReactiveSequence" => self.control(el, "sequence", depth),
            "Sequence" => self.control(el, "sequence*", depth),
            "SequenceWithMemory" => {
                self.error(
                    Code::XmlSemantics,
                    "`SequenceWithMemory` is imported as `sequence*`, which forgets on failure".into(),
                    span.clone(),
                    "imported as `sequence*`",
                )
                .help = Some(
                    "after a child fails, `SequenceWithMemory` resumes at that child on its next tick; `sequence*` starts again from the first".into(),
                );
                self.control(el, "sequence*", depth)
            }
            "ReactiveFallback" => self.control(el, "fallback", depth),
            "Fallback" => self.control(el, "fallback*", depth),
            "Parallel" => {
                handled.extend(["success_count", "failure_count", "_memory"]);
                self.parallel(el, depth)
            }
            "Inverter" => self.decorator(el, "invert".into(), depth),
            "ForceSuccess" => self.decorator(el, "force_success".into(), depth),
            "ForceFailure" => self.decorator(el, "force_failure".into(), depth),
            "RetryUntilSuccessful" => {
                handled.push("num_attempts");
                match self.count(el, "num_attempts") {
                    Some(n) => self.decorator(el, format!("retry({n})"), depth),
                    None => Out::Missing(format!("line {line}: <RetryUntilSuccessful>")),
                }
            }
            "Timeout" => {
                handled.push("msec");
                match self.millis(el, "msec") {
                    Some(ms) => self.decorator(el, format!("timeout({})", duration(ms)), depth),
                    None => Out::Missing(format!("line {line}: <Timeout>")),
                }
            }
            "Delay" => {
                handled.push("delay_msec");
                match self.millis(el, "delay_msec") {
                    Some(ms) => self.decorator(el, format!("delay({})", duration(ms)), depth),
                    None => Out::Missing(format!("line {line}: <Delay>")),
                }
            }
            "Repeat" => {
                handled.push("num_cycles");
                match self.count(el, "num_cycles") {
                    Some(n) => self.decorator(el, format!("repeat({n})"), depth),
                    None => Out::Missing(format!("line {line}: <Repeat>")),
                }
            }
            // It reads its own attributes.
            "SubTree" => return self.subtree(el),
            _ if UNSUPPORTED.contains(&kind) => {
                let help = unsupported_help(kind);
                self.error(
                    Code::XmlUnsupportedNode,
                    format!("`{kind}` has no equivalent in the language"),
                    span,
                    "not imported",
                )
                .help = Some(help.into());
                return Out::Missing(format!("line {line}: <{kind}> has no equivalent"));
            }
            _ if elements(el).next().is_some() || tag == "Control" || tag == "Decorator" => {
                self.error(
                    Code::XmlUnsupportedNode,
                    format!("`{kind}` is a custom control or decorator: it has no equivalent"),
                    span,
                    "not imported",
                )
                .help = Some(
                    "only leaves can be user-defined; express it with the built-in nodes".into(),
                );
                return Out::Missing(format!("line {line}: <{kind}> has no equivalent"));
            }
            _ => {
                let kind_hint = (tag == "Condition").then_some(LeafKind::Condition);
                return self.leaf(el, kind, kind_hint);
            }
        };
        self.common_attributes(el, &handled);
        out
    }

    /// Attributes every node may carry; `handled` are the ones the node itself read.
    fn common_attributes(&mut self, el: Node<'_, '_>, handled: &[&str]) {
        let handled: HashSet<&str> = handled.iter().copied().collect();
        for attribute in el.attributes() {
            let name = attribute.name();
            if handled.contains(name) || name == "name" {
                continue;
            }
            if SCRIPT_ATTRIBUTES.contains(&name) {
                self.error(
                    Code::XmlScriptAttribute,
                    format!("`{name}` has no equivalent"),
                    attribute.range(),
                    "not imported",
                )
                .help = Some(
                    "write the condition as a leaf and combine it with a sequence or fallback"
                        .into(),
                );
            } else if name == "_autoremap" {
                self.error(
                    Code::XmlBlackboard,
                    "`_autoremap` has no equivalent: there is no blackboard".into(),
                    attribute.range(),
                    "not imported",
                );
            } else {
                self.error(
                    Code::XmlIgnoredAttribute,
                    format!(
                        "attribute `{name}` of `<{}>` is ignored",
                        el.tag_name().name()
                    ),
                    attribute.range(),
                    "ignored",
                );
            }
        }
    }

    fn children(&mut self, el: Node<'_, '_>, depth: usize) -> Vec<Out> {
        let children: Vec<_> = elements(el).collect();
        if children.is_empty() {
            self.error(
                Code::XmlStructure,
                format!("`<{}>` has no children", el.tag_name().name()),
                tag_span(el),
                "needs at least one child",
            );
        }
        children
            .into_iter()
            .map(|child| self.node(child, depth + 1))
            .collect()
    }

    fn control(&mut self, el: Node<'_, '_>, keyword: &str, depth: usize) -> Out {
        Out::Control(keyword.to_owned(), self.children(el, depth))
    }

    fn parallel(&mut self, el: Node<'_, '_>, depth: usize) -> Out {
        let children = self.children(el, depth);
        let n = i64::try_from(children.len()).unwrap_or(i64::MAX);
        // Negative counts count from the number of children: -1 is all of them.
        let from_n = |v: i64| if v < 0 { n + v + 1 } else { v };
        let read = |this: &mut Self, name: &str, default: i64| -> Option<i64> {
            let Some(attribute) = el.attributes().find(|a| a.name() == name) else {
                return Some(from_n(default));
            };
            if is_blackboard(attribute.value()) {
                this.blackboard_value(&attribute);
                return None;
            }
            match attribute.value().trim().parse::<i64>() {
                Ok(v) => Some(from_n(v)),
                Err(_) => {
                    this.error(
                        Code::XmlBadValue,
                        format!("`{name}` must be an integer"),
                        attribute.range(),
                        "not an integer",
                    );
                    None
                }
            }
        };
        let success = read(self, "success_count", -1);
        let failure = read(self, "failure_count", 1);
        let (Some(success), Some(failure)) = (success, failure) else {
            return Out::Control("parallel*(1)".into(), children);
        };
        if failure != n - success + 1 {
            self.error(
                Code::XmlBadValue,
                format!(
                    "`Parallel` with {n} children, success_count {success} and failure_count {failure} has no equivalent"
                ),
                tag_span(el),
                "not imported as written",
            )
            .help = Some(format!(
                "`parallel(M)` fails when success can no longer be reached: failure_count = {n} - M + 1"
            ));
        }
        if !(1..=n).contains(&success) {
            self.error(
                Code::XmlBadValue,
                format!("success_count {success} is outside 1..={n}"),
                tag_span(el),
                "out of range",
            );
        }
        // BehaviorTree.CPP's `Parallel` does not tick a finished child again: `parallel*`,
        // unless export wrote down that the source's has no memory.
        let star = match el.attributes().find(|a| a.name() == "_memory") {
            Some(attribute) if is_false(attribute.value()) => "",
            Some(attribute) if matches!(attribute.value(), "true" | "1") => "*",
            Some(attribute) => {
                self.annotation_error(&attribute, "is neither `true` nor `false`");
                "*"
            }
            None => "*",
        };
        Out::Control(format!("parallel{star}({success})"), children)
    }

    fn decorator(&mut self, el: Node<'_, '_>, keyword: String, depth: usize) -> Out {
        let mut children = self.children(el, depth);
        if children.len() > 1 {
            self.error(
                Code::XmlStructure,
                format!(
                    "`<{}>` has {} children: a decorator takes one",
                    el.tag_name().name(),
                    children.len()
                ),
                tag_span(el),
                "only the first is imported",
            );
        }
        let child = if children.is_empty() {
            Out::Missing("no child".into())
        } else {
            children.swap_remove(0)
        };
        Out::Decorator(keyword, Box::new(child))
    }

    /// A count of at least 1, for `retry` and `repeat`.
    fn count(&mut self, el: Node<'_, '_>, name: &str) -> Option<u32> {
        let Some(attribute) = el.attributes().find(|a| a.name() == name) else {
            self.error(
                Code::XmlBadValue,
                format!("`<{}>` without `{name}`", el.tag_name().name()),
                tag_span(el),
                "needs a count",
            );
            return None;
        };
        if is_blackboard(attribute.value()) {
            self.blackboard_value(&attribute);
            return None;
        }
        match attribute.value().trim().parse::<i64>() {
            Ok(n) if n >= 1 => match u32::try_from(n) {
                Ok(n) => Some(n),
                Err(_) => {
                    self.error(
                        Code::XmlBadValue,
                        format!("`{name}` is too large"),
                        attribute.range(),
                        "too large",
                    );
                    None
                }
            },
            Ok(n) if n < 0 => {
                self.error(
                    Code::XmlBadValue,
                    format!("`{name}=\"{n}\"` (forever) has no equivalent"),
                    attribute.range(),
                    "counts are finite here",
                )
                .help = Some("give a finite count".into());
                None
            }
            _ => {
                self.error(
                    Code::XmlBadValue,
                    format!("`{name}` must be an integer of at least 1"),
                    attribute.range(),
                    "not a count",
                );
                None
            }
        }
    }

    /// A duration in whole milliseconds, for `timeout` and `delay`, which then need the
    /// clock.
    fn millis(&mut self, el: Node<'_, '_>, name: &str) -> Option<u64> {
        let Some(attribute) = el.attributes().find(|a| a.name() == name) else {
            self.error(
                Code::XmlBadValue,
                format!("`<{}>` without `{name}`", el.tag_name().name()),
                tag_span(el),
                "needs a duration in milliseconds",
            );
            return None;
        };
        if is_blackboard(attribute.value()) {
            self.blackboard_value(&attribute);
            return None;
        }
        match attribute.value().trim().parse::<u64>() {
            Ok(ms) => {
                self.clock = true;
                Some(ms)
            }
            Err(_) => {
                self.error(
                    Code::XmlBadValue,
                    format!("`{name}` must be a whole number of milliseconds"),
                    attribute.range(),
                    "not a duration",
                )
                .help = Some(format!(
                    "write `{name}=\"250\"`: a whole number from 0 to {}",
                    u64::MAX
                ));
                None
            }
        }
    }

    fn blackboard_value(&mut self, attribute: &roxmltree::Attribute<'_, '_>) {
        self.error(
            Code::XmlBlackboard,
            format!(
                "`{}=\"{}\"` reads the blackboard, which has no equivalent",
                attribute.name(),
                attribute.value()
            ),
            attribute.range(),
            "not imported",
        )
        .help = Some("arguments are constants here; a value that changes belongs to the type implementing the leaves".into());
    }

    /// A `<SubTree>`: a use of the tree, its ports (set at some use) the arguments.
    fn subtree(&mut self, el: Node<'_, '_>) -> Out {
        let line = self.line_of(el);
        // `_autoremap="false"` is BehaviorTree.CPP's default (Groot2 writes it on every
        // use): no remapping, the meaning of the plain use.
        let handled: Vec<&str> = el
            .attributes()
            .filter(|a| {
                !SCRIPT_ATTRIBUTES.contains(&a.name())
                    && (a.name() != "_autoremap" || is_false(a.value()))
            })
            .map(|a| a.name())
            .collect();
        self.common_attributes(el, &handled);
        let Some(id) = el.attribute("ID") else {
            self.error(
                Code::XmlStructure,
                "`<SubTree>` without an `ID`".into(),
                tag_span(el),
                "needs `ID=\"...\"`",
            );
            return Out::Missing(format!("line {line}: <SubTree> without ID"));
        };
        let Some(name) = self.trees.get(id).cloned() else {
            self.error(
                Code::XmlStructure,
                format!("no `<BehaviorTree ID=\"{id}\">` in this document"),
                tag_span(el),
                "unknown tree",
            );
            return Out::Missing(format!("line {line}: <SubTree ID=\"{id}\">"));
        };
        let params: Vec<(String, String)> = self
            .params
            .get(id)
            .map(|params| {
                params
                    .iter()
                    .map(|p| (p.xml_name.clone(), p.ty.clone()))
                    .collect()
            })
            .unwrap_or_default();
        let given: HashMap<&str, roxmltree::Attribute<'_, '_>> =
            el.attributes().map(|a| (a.name(), a)).collect();
        let mut args = Vec::new();
        let mut ok = true;
        for (port, ty) in &params {
            let Some(attribute) = given.get(port.as_str()).cloned() else {
                self.error(
                    Code::XmlPortMismatch,
                    format!("this use of `{id}` does not set its port `{port}`"),
                    tag_span(el),
                    "port missing",
                )
                .help = Some(format!(
                    "another `<SubTree ID=\"{id}\">` sets it, so `{name}` has a parameter for it"
                ));
                ok = false;
                continue;
            };
            let what = format!("port `{port}` of `<SubTree ID=\"{id}\">`");
            match self.value(
                attribute.value(),
                attribute.range(),
                Some(&attribute),
                ty,
                &what,
            ) {
                Some(arg) => args.push(arg),
                None => ok = false,
            }
        }
        if !ok {
            return Out::Missing(format!(
                "line {line}: <SubTree ID=\"{id}\"> with ports that do not convert"
            ));
        }
        Out::Use(name, args, tag_span(el))
    }

    /// The argument for the port value `value` of type `ty` (at `span`; `given` when the
    /// node sets it, not a default): the parameter it reads (`{place}` in a tree whose
    /// uses set `place`), or the literal converted; `None` after an error.
    fn value(
        &mut self,
        value: &str,
        span: Span,
        given: Option<&roxmltree::Attribute<'_, '_>>,
        ty: &str,
        what: &str,
    ) -> Option<String> {
        if let Some(param) = self.param_read(value) {
            return Some(param);
        }
        if is_blackboard(value) {
            match given {
                Some(attribute) => self.blackboard_value(attribute),
                // The model's default, for a port the node leaves out.
                None => {
                    self.error(
                        Code::XmlBlackboard,
                        format!("{what} is left out, and its default `{value}` reads the blackboard, which has no equivalent"),
                        span,
                        "not imported",
                    )
                    .help = Some("set the port here, or give it a constant default in the model".into());
                }
            }
            return None;
        }
        match argument(value, ty) {
            Ok(arg) => Some(arg),
            Err(reason) => {
                self.error(
                    Code::XmlBadValue,
                    format!("`{value}` cannot be an argument of type `{ty}` for {what}"),
                    span,
                    "cannot convert",
                )
                .help = Some(reason);
                None
            }
        }
    }

    fn leaf(&mut self, el: Node<'_, '_>, id: &str, hint: Option<LeafKind>) -> Out {
        let span = tag_span(el);
        let generic = matches!(el.tag_name().name(), "Action" | "Condition");
        let ports_given: Vec<roxmltree::Attribute<'_, '_>> = el
            .attributes()
            .filter(|a| {
                !(generic && a.name() == "ID") && a.name() != "name" && !a.name().starts_with('_')
            })
            .collect();
        let index = match self.leaf_index.get(id) {
            Some(&index) => index,
            None => {
                // Without a model entry, the first use decides the ports, all strings.
                let mut ports: Vec<Port> = Vec::new();
                let mut names = HashSet::new();
                for attribute in &ports_given {
                    if let Some(name) =
                        self.param_name(attribute.name(), id, attribute.range(), &names)
                    {
                        names.insert(name.clone());
                        ports.push(Port {
                            xml_name: attribute.name().to_owned(),
                            name,
                            ty: "&str".into(),
                            default: None,
                        });
                    }
                }
                let kind = hint.unwrap_or(LeafKind::Action);
                let where_ = if self.has_model {
                    "is not in the `<TreeNodesModel>`"
                } else {
                    "has no model (the document has no `<TreeNodesModel>`)"
                };
                self.error(
                    Code::XmlUndeclaredLeaf,
                    format!(
                        "`{id}` {where_}: declared as {} with `&str` parameters",
                        if kind == LeafKind::Condition {
                            "a condition"
                        } else {
                            "an action"
                        }
                    ),
                    span.clone(),
                    "first use",
                );
                self.add_leaf(id, kind, ports, span.clone())
            }
        };
        let handled: Vec<&str> = ports_given
            .iter()
            .map(|a| a.name())
            .chain(generic.then_some("ID"))
            .collect();
        self.common_attributes(el, &handled);
        let mut args = Vec::new();
        let mut ok = true;
        let ports: Vec<(String, String, Option<String>)> = self.leaves[index]
            .ports
            .iter()
            .map(|p| (p.xml_name.clone(), p.ty.clone(), p.default.clone()))
            .collect();
        let name = self.leaves[index].name.clone();
        let by_name: HashMap<&str, &roxmltree::Attribute<'_, '_>> =
            ports_given.iter().map(|a| (a.name(), a)).collect();
        let declared: HashSet<&str> = ports.iter().map(|(p, _, _)| p.as_str()).collect();
        for (xml_name, ty, default) in &ports {
            let given = by_name.get(xml_name.as_str()).copied();
            let (value, value_span) = match (given, default) {
                (Some(a), _) => (a.value().to_owned(), a.range()),
                (None, Some(default)) => (default.clone(), span.clone()),
                (None, None) => {
                    self.error(
                        Code::XmlPortMismatch,
                        format!("`{id}` needs a value for its port `{xml_name}`"),
                        span.clone(),
                        "port missing",
                    );
                    ok = false;
                    continue;
                }
            };
            let what = format!("port `{xml_name}`");
            match self.value(&value, value_span, given, ty, &what) {
                Some(arg) => args.push(arg),
                None => ok = false,
            }
        }
        for extra in ports_given.iter().filter(|a| !declared.contains(a.name())) {
            if self.leaves[index].outputs.iter().any(|o| o == extra.name()) {
                self.error(
                    Code::XmlBlackboard,
                    format!(
                        "`{}=\"{}\"` writes the blackboard through an output port of `{id}`, which has no equivalent",
                        extra.name(),
                        extra.value()
                    ),
                    extra.range(),
                    "not imported",
                );
                ok = false;
                continue;
            }
            self.error(
                Code::XmlPortMismatch,
                format!("`{id}` has no port `{}` in the model", extra.name()),
                extra.range(),
                "unknown port",
            );
            ok = false;
        }
        if !ok {
            let line = self.line_of(el);
            return Out::Missing(format!(
                "line {line}: <{}> with ports that do not convert",
                el.tag_name().name()
            ));
        }
        Out::Use(name, args, span)
    }

    /// Compiles `text`, the source imported without errors, and turns every error the
    /// compiler still finds into E0311 at the XML it came from (`fallback` when nothing
    /// in particular), so that no source `btc check` rejects is given without an error.
    fn check_output(&mut self, text: &str, fallback: Span) {
        let compilation = crate::compile(text);
        let lines = crate::report::LineIndex::new(text);
        for diagnostic in compilation.diagnostics.iter().filter(|d| d.is_error()) {
            let at = diagnostic.span().start;
            let i = self.origins.partition_point(|(out, _)| out.end <= at);
            let span = match self.origins.get(i) {
                Some((out, xml)) if out.start <= at => xml.clone(),
                _ => fallback.clone(),
            };
            let (line, column) = lines.line_col(at);
            self.error(
                Code::XmlOutputRejected,
                format!(
                    "the imported source does not compile: {} {}",
                    diagnostic.code, diagnostic.message
                ),
                span,
                "imported from here",
            )
            .help = Some(format!(
                "the printed source has the error at line {line}, column {column}; `btc check` shows it there"
            ));
        }
    }

    /// The source: the leaves block, then each tree as its header (`pub tree T(p: P)`)
    /// and its body, then the `assert` items; each item after its doc comments.
    fn print(
        &mut self,
        leaves_name: &str,
        trees: &[(String, Span, Out, Option<String>)],
    ) -> String {
        let mut out = String::new();
        // A method of the trait like the leaves: a name none of theirs has; or the
        // clock the document records, as the source named it.
        let clock = match self.recorded.clock.clone() {
            Some(clock) => Some(clock),
            None => self
                .clock
                .then(|| self.names.claim("now", "_", false, "the clock").0),
        };
        if !self.leaves.is_empty() || clock.is_some() {
            print_doc(&mut out, self.recorded.doc.as_deref(), "");
            if let Some(vis) = &self.recorded.vis {
                let _ = write!(out, "{vis} ");
            }
            let _ = writeln!(out, "leaves {leaves_name} {{");
            for leaf in &self.leaves {
                let kind = match leaf.kind {
                    LeafKind::Condition => "condition",
                    LeafKind::Action => "action",
                };
                print_doc(&mut out, leaf.doc.as_deref(), "    ");
                let start = out.len();
                let _ = write!(out, "    {kind} {}", leaf.name);
                if !leaf.ports.is_empty() {
                    let params: Vec<String> = leaf
                        .ports
                        .iter()
                        .map(|p| format!("{}: {}", p.name, p.ty))
                        .collect();
                    let _ = write!(out, "({})", params.join(", "));
                }
                if let Some(state) = &leaf.state {
                    let _ = write!(out, " state {state}");
                }
                if let Some(ensures) = &leaf.ensures {
                    let _ = write!(out, " ensures {ensures}");
                }
                self.origins.push((start..out.len(), leaf.span.clone()));
                out.push('\n');
            }
            if let Some(clock) = clock {
                print_doc(&mut out, self.recorded.clock_doc.as_deref(), "    ");
                let _ = writeln!(out, "    clock {clock}");
            }
            out.push_str("}\n");
        }
        for (header, span, body, doc) in trees {
            if !out.is_empty() {
                out.push('\n');
            }
            print_doc(&mut out, doc.as_deref(), "");
            let start = out.len();
            let _ = write!(out, "{header} {{");
            self.origins.push((start..out.len(), span.clone()));
            out.push_str("\n    ");
            print_node(&mut out, &mut self.origins, body, 1);
            out.push_str("\n}\n");
        }
        for assert in &self.asserts {
            if !out.is_empty() {
                out.push('\n');
            }
            let tree = self.trees.get(&assert.tree).unwrap_or(&assert.tree);
            let start = out.len();
            let _ = write!(out, "assert {tree} {{");
            self.origins.push((start..out.len(), assert.span.clone()));
            out.push('\n');
            for (property, span) in &assert.properties {
                out.push_str("    ");
                let start = out.len();
                out.push_str(property);
                self.origins.push((start..out.len(), span.clone()));
                out.push('\n');
            }
            out.push_str("}\n");
        }
        out
    }
}

/// Writes the doc comments `doc` (checked to be nothing else), each on a line of its
/// own after `indent`; a block comment's inner lines as written.
fn print_doc(out: &mut String, doc: Option<&str>, indent: &str) {
    let Some(doc) = doc else {
        return;
    };
    for comment in crate::parse::comments::comments(doc) {
        let _ = writeln!(out, "{indent}{}", &doc[comment.span]);
    }
}

/// Whether `text` stays inside the item it is printed in: one line of Rust tokens
/// without braces, so that no item can end or begin in it.
fn stays_inside(text: &str) -> bool {
    fn no_braces(tokens: proc_macro2::TokenStream) -> bool {
        tokens.into_iter().all(|token| match token {
            proc_macro2::TokenTree::Group(group) => {
                group.delimiter() != proc_macro2::Delimiter::Brace && no_braces(group.stream())
            }
            proc_macro2::TokenTree::Punct(punct) => punct.as_char() != ';',
            _ => true,
        })
    }
    !text.contains(['\n', '\r'])
        && !text.contains("//")
        && !text.contains("/*")
        && text
            .parse::<proc_macro2::TokenStream>()
            .is_ok_and(no_braces)
}

/// Prints `node` at `depth`, noting in `origins` where each use came from.
fn print_node(out: &mut String, origins: &mut Vec<(Span, Span)>, node: &Out, depth: usize) {
    match node {
        Out::Control(keyword, children) => {
            let _ = writeln!(out, "{keyword} {{");
            for child in children {
                out.push_str(&"    ".repeat(depth + 1));
                print_node(out, origins, child, depth + 1);
                out.push('\n');
            }
            out.push_str(&"    ".repeat(depth));
            out.push('}');
        }
        Out::Decorator(keyword, child) => {
            let _ = write!(out, "{keyword} ");
            print_node(out, origins, child, depth);
        }
        Out::Use(name, args, span) => {
            let start = out.len();
            out.push_str(name);
            if !args.is_empty() {
                let _ = write!(out, "({})", args.join(", "));
            }
            origins.push((start..out.len(), span.clone()));
        }
        Out::Missing(what) => {
            // Neither an end nor a nested start of a comment may come through.
            let what = what.replace("*/", "* /").replace("/*", "/ *");
            let _ = write!(out, "/* not imported: {what} */");
        }
    }
}

/// `ms` milliseconds as a duration literal: in whole seconds when it is some (`8s`, as
/// sources mostly write them), else in milliseconds (`250ms`, `0ms`).
fn duration(ms: u64) -> String {
    match ms {
        0 => "0ms".to_owned(),
        ms if ms % 1000 == 0 => format!("{}s", ms / 1000),
        ms => format!("{ms}ms"),
    }
}

fn is_blackboard(value: &str) -> bool {
    let value = value.trim();
    value.len() >= 2 && value.starts_with('{') && value.ends_with('}')
}

fn unsupported_help(kind: &str) -> &'static str {
    match kind {
        "Sleep" => "write an action that waits, or a `delay(D)` around the action that comes after",
        "Script" | "ScriptCondition" | "SetBlackboard" | "UnsetBlackboard" | "Precondition" => {
            "there is no blackboard or script: write a leaf"
        }
        "KeepRunningUntilFailure" => "`repeat(n)` repeats a bounded number of times",
        "IfThenElse" | "WhileDoElse" => "write it with `fallback { sequence { cond then } else }`",
        "AlwaysSuccess" | "AlwaysFailure" => "write a leaf that returns the status",
        _ => "express it with the built-in nodes and leaves",
    }
}

/// The Rust type for a port type of the model: C++ names of common types are mapped,
/// Rust types are kept; `None` when it is neither.
fn rust_type(ty: &str) -> Option<String> {
    let ty = ty.trim();
    let bare = ty.trim_start_matches("std::");
    let mapped = match bare {
        "string" | "string_view" => "&str",
        "int" | "int32_t" | "signed" | "signed int" => "i32",
        "unsigned" | "unsigned int" | "uint32_t" => "u32",
        "long" | "long int" | "long long" | "int64_t" => "i64",
        "unsigned long" | "unsigned long long" | "uint64_t" => "u64",
        "short" | "int16_t" => "i16",
        "unsigned short" | "uint16_t" => "u16",
        "int8_t" | "signed char" => "i8",
        "uint8_t" | "unsigned char" => "u8",
        "size_t" => "usize",
        "double" => "f64",
        "float" => "f32",
        _ if bare.starts_with("__cxx11::basic_string<char")
            || bare.starts_with("basic_string<char") =>
        {
            "&str"
        }
        _ => {
            return syn::parse_str::<syn::Type>(ty)
                .is_ok_and(|parsed| !is_cpp_std(&parsed))
                .then(|| ty.to_owned());
        }
    };
    Some(mapped.to_owned())
}

/// Whether `ty` is a path into C++'s `std` that Rust's has not (`std::vector<double>`,
/// `std::chrono::milliseconds`): a type of `std` that reads as Rust syntax but names no
/// Rust type, since every Rust one is in one of these modules.
fn is_cpp_std(ty: &syn::Type) -> bool {
    const RUST_STD_MODULES: &[&str] = &[
        "alloc",
        "any",
        "arch",
        "array",
        "ascii",
        "backtrace",
        "borrow",
        "boxed",
        "cell",
        "char",
        "clone",
        "cmp",
        "collections",
        "convert",
        "default",
        "env",
        "error",
        "f32",
        "f64",
        "ffi",
        "fmt",
        "fs",
        "future",
        "hash",
        "hint",
        "i8",
        "i16",
        "i32",
        "i64",
        "i128",
        "isize",
        "io",
        "iter",
        "marker",
        "mem",
        "net",
        "num",
        "ops",
        "option",
        "os",
        "panic",
        "path",
        "pin",
        "prelude",
        "primitive",
        "process",
        "ptr",
        "rc",
        "result",
        "slice",
        "str",
        "string",
        "sync",
        "task",
        "thread",
        "time",
        "u8",
        "u16",
        "u32",
        "u64",
        "u128",
        "usize",
        "vec",
    ];
    let syn::Type::Path(path) = ty else {
        return false;
    };
    let mut segments = path.path.segments.iter().map(|s| s.ident.to_string());
    segments.next().is_some_and(|first| first == "std")
        && segments
            .next()
            .is_none_or(|module| !RUST_STD_MODULES.contains(&module.as_str()))
}

fn primitive_kind(ty: &str) -> &'static str {
    match ty {
        "&str" | "&'static str" | "& str" | "& 'static str" => "str",
        "char" => "char",
        "bool" => "bool",
        "u8" | "u16" | "u32" | "u64" | "u128" | "usize" | "i8" | "i16" | "i32" | "i64" | "i128"
        | "isize" => "int",
        "f32" | "f64" => "float",
        _ => "other",
    }
}

/// The argument, as source text of the language, for the port value `value` of type `ty`.
fn argument(value: &str, ty: &str) -> Result<String, String> {
    match primitive_kind(ty) {
        "str" => Ok(format!("{value:?}")),
        "char" => {
            let mut chars = value.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) => Ok(format!("{c:?}")),
                _ => Err("a `char` is exactly one character".into()),
            }
        }
        "bool" => match value.trim() {
            v if v.eq_ignore_ascii_case("true") || v == "1" => Ok("true".into()),
            v if v.eq_ignore_ascii_case("false") || v == "0" => Ok("false".into()),
            _ => Err("a `bool` is `true` or `false`".into()),
        },
        "int" => {
            let v = value.trim();
            let digits = v.strip_prefix('-').unwrap_or(v);
            match syn::parse_str::<syn::LitInt>(digits) {
                Ok(lit) if lit.suffix().is_empty() || lit.suffix() == ty => Ok(v.to_owned()),
                _ => Err(format!("a `{ty}` is written as an integer")),
            }
        }
        "float" => {
            let v = value.trim();
            let digits = v.strip_prefix('-').unwrap_or(v);
            if let Ok(lit) = syn::parse_str::<syn::Lit>(digits) {
                match lit {
                    syn::Lit::Float(f) if f.suffix().is_empty() || f.suffix() == ty => {
                        return Ok(v.to_owned());
                    }
                    syn::Lit::Int(i) if i.suffix().is_empty() => return Ok(format!("{v}.0")),
                    _ => {}
                }
            }
            match v.parse::<f64>() {
                Ok(f) if f.is_finite() => Ok(format!("{f:?}")),
                _ => Err(format!("a `{ty}` is written as a finite number")),
            }
        }
        _ => {
            let v = value.trim();
            let digits = v.strip_prefix('-').unwrap_or(v);
            let literal = match syn::parse_str::<syn::Lit>(digits) {
                Ok(syn::Lit::Int(_) | syn::Lit::Float(_)) => true,
                Ok(syn::Lit::Str(_) | syn::Lit::Char(_) | syn::Lit::Bool(_)) => digits == v,
                _ => false,
            };
            // Not `self` or `Self`: arguments are evaluated inside the generated tree.
            let path = digits == v
                && syn::parse_str::<syn::Path>(v).is_ok_and(|path| {
                    path.segments
                        .iter()
                        .all(|s| matches!(s.arguments, syn::PathArguments::None))
                        && path
                            .segments
                            .first()
                            .is_some_and(|s| s.ident != "self" && s.ident != "Self")
                });
            if literal || path {
                Ok(v.to_owned())
            } else {
                Err(format!(
                    "for a `{ty}`, write a Rust literal or path such as `{ty}::Variant`; or give the port a string type"
                ))
            }
        }
    }
}

/// Whether `value` is `false` as BehaviorTree.CPP reads a `bool` attribute.
fn is_false(value: &str) -> bool {
    matches!(value, "false" | "False" | "FALSE" | "0")
}
