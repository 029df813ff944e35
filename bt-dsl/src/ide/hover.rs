//! Hover: what a name or keyword at a position is, as Markdown.

use super::index::{Index, Occurrence, SymbolKind, leaf_word};
use super::keywords;
use crate::ast::{LeafDecl, LeafKind, NodeKind, Param, Span, TreeDef, Use};
use crate::sources::ImportLink;

/// What to show for a position.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hover {
    /// Markdown: a code block with the declaration, then what it means.
    pub markdown: String,
    /// The word the text is about.
    pub span: Span,
}

/// The hover text for byte `offset`: see [`super::Analysis::hover`].
pub(crate) fn hover(index: &Index, offset: usize) -> Option<Hover> {
    if let Some(link) = index.import_at(offset) {
        return Some(Hover {
            markdown: import_text(index, link),
            span: link.import.path_span.clone(),
        });
    }
    if let Some(occurrence) = index.occurrence_at(offset) {
        let markdown = match occurrence.kind {
            SymbolKind::Leaf => {
                let decl = index
                    .leaf_decls()
                    .find(|d| d.name.name == occurrence.name)?;
                leaf_text(decl, index, occurrence)
            }
            SymbolKind::Tree => {
                let tree = index.trees().find(|t| t.name.name == occurrence.name)?;
                tree_text(tree, index, occurrence)
            }
            SymbolKind::Leaves => leaves_text(index, &occurrence.name),
            SymbolKind::Param => param_text(index, occurrence)?,
        };
        return Some(Hover {
            markdown,
            span: occurrence.span.clone(),
        });
    }
    let keyword = index.keyword_at(offset)?;
    let summary = match keywords::keyword(&keyword.word) {
        Some(known) => known.summary.to_owned(),
        None => match crate::names::foreign_keyword(&keyword.word) {
            Some(ours) => format!("Not a keyword of the language: did you mean `{ours}`?"),
            None => "Not a keyword of the language.".to_owned(),
        },
    };
    Some(Hover {
        markdown: format!("```bt\n{}\n```\n{summary}", keyword.word),
        span: keyword.span.clone(),
    })
}

/// The declaration as written in the canonical layout: `action grasp(hand: Hand)`.
pub(crate) fn signature(decl: &LeafDecl) -> String {
    format!(
        "{} {}{}",
        leaf_word(decl.kind),
        decl.name.name,
        param_list(&decl.params)
    )
}

/// A tree's head as written in the canonical layout: `tree GoTo(place: Place)`.
pub(crate) fn tree_signature(tree: &TreeDef) -> String {
    format!("tree {}{}", tree.name.name, param_list(&tree.params))
}

/// `(a: A, b: B)`, or nothing without parameters.
fn param_list(params: &[Param]) -> String {
    if params.is_empty() {
        return String::new();
    }
    let params: Vec<String> = params
        .iter()
        .map(|p| format!("{}: {}", p.name.name, p.ty.text))
        .collect();
    format!("({})", params.join(", "))
}

/// How often the symbol of `occurrence` is used.
fn uses(index: &Index, occurrence: &Occurrence) -> usize {
    index
        .occurrences_of(occurrence)
        .iter()
        .filter(|o| !o.declaration)
        .count()
}

fn param_text(index: &Index, occurrence: &Occurrence) -> Option<String> {
    let tree = index.trees().nth(occurrence.owner?)?;
    let param = tree
        .params
        .iter()
        .find(|p| p.name.name == occurrence.name)?;
    Some(format!(
        "```bt\n{}: {}\n```\nA parameter of `{}`: each use of the tree gives it a value, which stands wherever `{}` is an argument inside. {}",
        param.name.name,
        param.ty.text,
        tree_signature(tree),
        param.name.name,
        used(index, uses(index, occurrence))
    ))
}

fn leaf_text(decl: &LeafDecl, index: &Index, occurrence: &Occurrence) -> String {
    let trait_name = index
        .occurrences
        .iter()
        .find(|o| o.declaration && o.kind == SymbolKind::Leaves)
        .map_or("", |o| o.name.as_str());
    let name = &decl.name.name;
    let mut meaning = match decl.kind {
        LeafKind::Condition => format!(
            "A condition of `{trait_name}`: the method `{name}` returns `bool`, Success or Failure."
        ),
        LeafKind::Action => format!(
            "An action of `{trait_name}`: the method `{name}` returns a `Status` at every tick of a use; `start_{name}` is called first at each start of a use, `halt_{name}` when the use is halted while Running."
        ),
    };
    if decl.kind == LeafKind::Condition {
        meaning.push_str(&effects_on(index, name));
    }
    if let Some(state) = &decl.state {
        meaning.push_str(&format!(
            " Each use keeps a `{0}`, set to `{0}::default()` at each start and passed to the three methods.",
            state.text
        ));
    }
    if !decl.ensures.is_empty() {
        let effects = |negated: bool| {
            let names: Vec<String> = decl
                .ensures
                .iter()
                .filter(|l| l.negated == negated)
                .map(|l| format!("`{}`", use_text(&l.use_)))
                .collect();
            names.join(", ")
        };
        let (made_true, made_false) = (effects(false), effects(true));
        let said = match (made_true.is_empty(), made_false.is_empty()) {
            (false, true) => format!("{made_true} true"),
            (true, false) => format!("{made_false} false"),
            _ => format!("{made_true} true and {made_false} false"),
        };
        meaning.push_str(&format!(
            " Its success makes {said}: the effects `converges` reasons with."
        ));
    }
    let mut head = signature(decl);
    if let Some(state) = &decl.state {
        head.push_str(&format!(" state {}", state.text));
    }
    if !decl.ensures.is_empty() {
        let literals: Vec<String> = decl
            .ensures
            .iter()
            .map(|l| format!("{}{}", if l.negated { "!" } else { "" }, use_text(&l.use_)))
            .collect();
        head.push_str(&format!(" ensures {}", literals.join(", ")));
    }
    with_doc(
        format!(
            "```bt\n{head}\n```\n{meaning} {}",
            used(index, uses(index, occurrence))
        ),
        index_doc(index, decl.span.start),
    )
}

/// Which actions' success makes the condition `name` true or false, as a sentence
/// (nothing when none does).
fn effects_on(index: &Index, name: &str) -> String {
    let by = |negated: bool| {
        let actions: Vec<String> = index
            .leaf_decls()
            .filter(|d| {
                d.ensures
                    .iter()
                    .any(|l| l.negated == negated && l.use_.name.name == name)
            })
            .map(|d| format!("`{}`", d.name.name))
            .collect();
        actions.join(", ")
    };
    let mut said = String::new();
    for (actions, value) in [(by(false), "true"), (by(true), "false")] {
        if !actions.is_empty() {
            said.push_str(&format!(" The success of {actions} makes it {value}."));
        }
    }
    said
}

/// A use as the canonical layout writes it: `at(goal)`, `close`.
fn use_text(use_: &Use) -> String {
    match &use_.args {
        Some(args) => {
            let args: Vec<&str> = args.items.iter().map(|a| a.text.as_str()).collect();
            format!("{}({})", use_.name.name, args.join(", "))
        }
        None => use_.name.name.clone(),
    }
}

/// What an import reads: the file, and what it declares.
fn import_text(index: &Index, link: &ImportLink) -> String {
    let written = index.text()[link.import.path_span.clone()].to_owned();
    let Some(file) = link.file else {
        return format!("```bt\nimport {written}\n```\nThe file cannot be read.");
    };
    let sources = index.sources();
    let range = &sources.files[file].range;
    let inside = |span: &Span| range.start <= span.start && span.start <= range.end;
    let trees: Vec<String> = index
        .trees()
        .filter(|t| inside(&t.span))
        .map(|t| format!("`{}`", t.name.name))
        .collect();
    let leaves = index.file().items.iter().find_map(|item| match item {
        crate::ast::Item::Leaves(block) if inside(&block.span) => Some(block.name.name.clone()),
        _ => None,
    });
    let mut declares = Vec::new();
    if !trees.is_empty() {
        declares.push(format!(
            "{} {}",
            plural(trees.len(), "tree"),
            trees.join(", ")
        ));
    }
    if let Some(leaves) = leaves {
        declares.push(format!("the leaves block `{leaves}`"));
    }
    let declares = if declares.is_empty() {
        "nothing".to_owned()
    } else {
        declares.join(" and ")
    };
    format!(
        "```bt\nimport {written}\n```\nReads `{}`, which declares {declares}.",
        sources.files[file].name
    )
}

fn tree_text(tree: &TreeDef, index: &Index, occurrence: &Occurrence) -> String {
    let vis = tree
        .vis
        .as_ref()
        .map_or(String::new(), |v| format!("{} ", v.text));
    let root = match tree.body.as_slice() {
        [root] => format!("Its root is {}.", describe_root(&root.kind)),
        [] => "It has no root node yet.".to_owned(),
        more => format!("It has {} root nodes, where one is needed.", more.len()),
    };
    with_doc(
        format!(
            "```bt\n{vis}{}\n```\nA tree: the struct `{}`. {root} {}",
            tree_signature(tree),
            tree.name.name,
            used(index, uses(index, occurrence))
        ),
        index_doc(
            index,
            tree.vis.as_ref().map_or(tree.span.start, |v| v.span.start),
        ),
    )
}

fn leaves_text(index: &Index, name: &str) -> String {
    let (conditions, actions) = index.leaf_decls().fold((0, 0), |(c, a), d| match d.kind {
        LeafKind::Condition => (c + 1, a),
        LeafKind::Action => (c, a + 1),
    });
    let start = index
        .file()
        .items
        .iter()
        .find_map(|item| match item {
            crate::ast::Item::Leaves(block) if block.name.name == name => Some(
                block
                    .vis
                    .as_ref()
                    .map_or(block.span.start, |v| v.span.start),
            ),
            _ => None,
        })
        .unwrap_or(0);
    with_doc(
        format!(
            "```bt\nleaves {name}\n```\nThe trait `{name}` that the trees are generic over: {conditions} {}, {actions} {}.",
            plural(conditions, "condition"),
            plural(actions, "action"),
        ),
        index_doc(index, start),
    )
}

fn describe_root(kind: &NodeKind) -> String {
    match kind {
        NodeKind::Control(control) => {
            let star = if control.star.is_some() { "*" } else { "" };
            let n = control.children.len();
            format!(
                "`{}{star}` with {n} {}",
                control.keyword.name,
                plural(n, "child")
            )
        }
        NodeKind::Decorator(decorator) => format!("`{}`", decorator.kind.keyword()),
        NodeKind::Use(use_) => format!("`{}`", use_.name.name),
    }
}

/// How often a symbol is used, and where that was counted.
fn used(index: &Index, uses: usize) -> String {
    let place = if index.sources().files.len() == 1 {
        "in this file"
    } else {
        "in this file and its imports"
    };
    match uses {
        0 => format!("Not used {place}."),
        1 => format!("Used once {place}."),
        n => format!("Used {n} times {place}."),
    }
}

fn plural(n: usize, word: &str) -> String {
    match (n, word) {
        (1, _) => word.to_owned(),
        (_, "child") => "children".to_owned(),
        _ => format!("{word}s"),
    }
}

fn with_doc(text: String, doc: Option<String>) -> String {
    match doc {
        Some(doc) => format!("{text}\n\n{doc}"),
        None => text,
    }
}

/// [`doc_comment`] of the item at `start` in [`Index::text`], within its own file.
fn index_doc(index: &Index, start: usize) -> Option<String> {
    let sources = index.sources();
    let range = &sources.files[sources.file_at(start)].range;
    doc_comment(&index.text()[range.clone()], start - range.start)
}

/// The comment lines (`//` or `///`) right above the line that `start` begins, when
/// nothing but whitespace stands before `start` on its line: the item's documentation.
pub(crate) fn doc_comment(source: &str, start: usize) -> Option<String> {
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    if !source[line_start..start].trim().is_empty() {
        return None;
    }
    let mut lines = Vec::new();
    for line in source[..line_start].lines().rev() {
        let trimmed = line.trim_start();
        let Some(text) = trimmed.strip_prefix("//") else {
            break;
        };
        let text = text.strip_prefix('/').unwrap_or(text);
        lines.push(text.strip_prefix(' ').unwrap_or(text).trim_end());
    }
    if lines.is_empty() {
        return None;
    }
    lines.reverse();
    Some(lines.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::Hover;

    fn hover(source: &str, offset: usize) -> Option<Hover> {
        crate::ide::hover(source, offset)
    }

    const SOURCE: &str = "leaves Robot {\n    // Whether the object is within reach.\n    condition object_close\n    action grasp(hand: Hand, speed: f32)\n}\n\n/// Picks it up.\ntree Pick {\n    sequence { object_close grasp(Hand::Left, 1.0) }\n}\ntree Main { fallback { Pick Pick } }\n";

    fn at(word: &str, nth: usize) -> usize {
        SOURCE.match_indices(word).nth(nth).unwrap().0 + 1
    }

    #[test]
    fn a_leaf_use_shows_its_declaration_and_doc_comment() {
        let hover = hover(SOURCE, at("object_close", 1)).unwrap();
        assert!(
            hover
                .markdown
                .starts_with("```bt\ncondition object_close\n```\nA condition of `Robot`"),
            "{}",
            hover.markdown
        );
        assert!(
            hover
                .markdown
                .ends_with("\n\nWhether the object is within reach.")
        );
        assert_eq!(&SOURCE[hover.span], "object_close");
    }

    #[test]
    fn a_leaf_declaration_shows_its_parameters() {
        let hover = hover(SOURCE, at("grasp", 0)).unwrap();
        assert!(
            hover
                .markdown
                .contains("action grasp(hand: Hand, speed: f32)"),
            "{}",
            hover.markdown
        );
        assert!(hover.markdown.contains("`halt_grasp`"));
        assert!(hover.markdown.contains("Used once"));
    }

    #[test]
    fn a_tree_use_shows_its_root() {
        let hover = hover(SOURCE, at("Pick", 1)).unwrap();
        assert!(
            hover
                .markdown
                .contains("Its root is `sequence` with 2 children."),
            "{}",
            hover.markdown
        );
        assert!(hover.markdown.contains("Used 2 times"));
        assert!(hover.markdown.ends_with("\n\nPicks it up."));
    }

    #[test]
    fn a_keyword_shows_one_line_of_the_reference() {
        let hover = hover(SOURCE, at("fallback", 0)).unwrap();
        assert!(
            hover.markdown.contains("Reactive fallback"),
            "{}",
            hover.markdown
        );
        let hover = crate::ide::hover("tree A { selector { a } }", 10).unwrap();
        assert!(
            hover.markdown.contains("did you mean `fallback`?"),
            "{}",
            hover.markdown
        );
    }

    #[test]
    fn a_tree_parameter_and_a_tree_with_parameters() {
        let source = "leaves L { action go(p: Place) }\ntree GoTo(place: Place) { go(place) }\ntree Main { GoTo(Place::Home) }\n";
        let param = hover(source, source.find("(place)").unwrap() + 2).unwrap();
        assert!(
            param
                .markdown
                .starts_with("```bt\nplace: Place\n```\nA parameter of `tree GoTo(place: Place)`"),
            "{}",
            param.markdown
        );
        assert!(param.markdown.ends_with("Used once in this file."));
        let tree = hover(source, source.rfind("GoTo").unwrap()).unwrap();
        assert!(
            tree.markdown.contains("tree GoTo(place: Place)"),
            "{}",
            tree.markdown
        );
    }

    #[test]
    fn nothing_between_words() {
        assert_eq!(hover(SOURCE, SOURCE.find("{ object_close").unwrap()), None);
        assert_eq!(hover(SOURCE, SOURCE.len() + 10), None);
    }
}
