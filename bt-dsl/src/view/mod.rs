//! The trace viewer: one self-contained HTML page (`btc view`, `btc run --html`) that
//! shows a tree with every subtree instance drawn under its use (laid out by
//! [`graph::layout`](crate::graph::layout), in the shapes of `btc graph --format svg`),
//! and steps through a JSON-lines trace of it, colouring every node by what it did in
//! each tick.
//!
//! The page is [`TEMPLATE`] (HTML, CSS and JS, no network) with three things put in:
//! the title, the SVG, and one `<script type="application/json">` block holding the
//! drawn nodes (by drawn id, with kind, name, arguments, source position, trace id or
//! the use they are under) and the trace's records as they were read. Whether the trace belongs to the tree is decided here, by
//! [`mismatch`], and the page shows the answer.

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::codegen::LineIndex;
use crate::interpret::leaf_uses;
use crate::ir::{Decorator, Node, Program};
use crate::xml::escape;

/// The page, with `{{TITLE}}`, `{{SVG}}` and `{{DATA}}` to fill in.
pub const TEMPLATE: &str = include_str!("viewer.html");

/// A line of a trace that is not a record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TraceError {
    /// The 1-based line.
    pub line: usize,
    /// What is wrong with it.
    pub message: String,
}

impl std::fmt::Display for TraceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for TraceError {}

/// The records of a JSON-lines trace (`btc run --json`, `JsonLinesTrace`), one per
/// non-blank line, after a byte order mark if there is one. Each must be an object
/// with a numeric `tick`; the fields the page reads must have the types the writers
/// give them (see [`field_errors`]), and other fields are kept as they are, so records
/// of older and newer writers are all readable.
pub fn read_trace(text: &str) -> Result<Vec<Value>, Vec<TraceError>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut records = Vec::new();
    let mut errors = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let error = |message: String| TraceError {
            line: index + 1,
            message,
        };
        match serde_json::from_str::<Value>(line) {
            Ok(record) if record.get("tick").is_some_and(Value::is_u64) => {
                let wrong = field_errors(&record);
                if wrong.is_empty() {
                    records.push(record);
                }
                errors.extend(wrong.into_iter().map(error));
            }
            Ok(_) => errors.push(error(
                "not a trace record: an object with a \"tick\" number".to_owned(),
            )),
            Err(e) => errors.push(error(format!("not JSON: {e}"))),
        }
    }
    if errors.is_empty() {
        Ok(records)
    } else {
        Err(errors)
    }
}

/// What is wrong with the fields of `record` that the page reads, each in a sentence:
/// `status` is one of `S`, `F`, `R`; `ticked`, `halted` and `started` are lists of
/// strings; `statuses` is a list of `S`, `F`, `R`, one per ticked leaf when both are
/// there; `nodes` is a string of `S`, `F`, `R`, `H` and `-`; `time` is a string or a
/// number. A field that is not there is fine: older writers leave some out.
fn field_errors(record: &Value) -> Vec<String> {
    const STATUS: &str = "one of \"S\", \"F\", \"R\"";
    let is_status = |value: &Value| matches!(value.as_str(), Some("S" | "F" | "R"));
    let mut wrong = Vec::new();
    if let Some(status) = record.get("status")
        && !is_status(status)
    {
        wrong.push(format!("\"status\" is {status}, not {STATUS}"));
    }
    for field in ["ticked", "halted", "started"] {
        match record.get(field) {
            Some(Value::Array(items)) if items.iter().all(Value::is_string) => {}
            Some(value) => wrong.push(format!(
                "\"{field}\" is {}, not a list of leaf names (strings)",
                shown(value)
            )),
            None => {}
        }
    }
    match record.get("statuses") {
        Some(Value::Array(items)) => {
            if let Some(item) = items.iter().find(|item| !is_status(item)) {
                wrong.push(format!("\"statuses\" holds {}, not {STATUS}", shown(item)));
            }
            if let Some(Value::Array(ticked)) = record.get("ticked")
                && ticked.len() != items.len()
            {
                wrong.push(format!(
                    "\"statuses\" has {} letters for {} ticked leaves",
                    items.len(),
                    ticked.len()
                ));
            }
        }
        Some(value) => wrong.push(format!(
            "\"statuses\" is {}, not a list of {STATUS}",
            shown(value)
        )),
        None => {}
    }
    match record.get("nodes") {
        Some(Value::String(nodes)) => {
            if let Some(letter) = nodes.chars().find(|c| !"SFRH-".contains(*c)) {
                wrong.push(format!(
                    "\"nodes\" holds `{letter}`, not one of S, F, R, H, -"
                ));
            }
        }
        Some(value) => wrong.push(format!(
            "\"nodes\" is {}, not a string of S, F, R, H, -",
            shown(value)
        )),
        None => {}
    }
    if let Some(time) = record.get("time")
        && !(time.is_string() || time.is_number())
    {
        wrong.push(format!(
            "\"time\" is {}, not a string or a number",
            shown(time)
        ));
    }
    wrong
}

/// A JSON value as an error message quotes it: in full when short, else its start.
fn shown(value: &Value) -> String {
    let text = value.to_string();
    match text.char_indices().nth(40) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text,
    }
}

/// At most this many nodes are drawn: subtree uses past it are drawn as one box, not
/// expanded, because a tree using a tree twice that uses a tree twice, and so on, has a
/// number of nodes exponential in its depth.
pub const MAX_DRAWN: usize = 20_000;

/// One node as the page draws it: every node of the tree and, under each subtree use,
/// the nodes of the instance it uses, depth-first pre-order.
struct Drawn {
    record: Value,
    label: String,
    shape: Shape,
    parent: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Control,
    Decorator,
    Action,
    Condition,
    Subtree,
}

/// The nodes of tree number `tree` and of the instances its subtree uses tick, expanded,
/// by drawn id (depth-first pre-order): what the page shows for each. A node of the tree
/// itself has `local`, its id in the tree's `TreeInfo` table and in a trace's `nodes`
/// field; a node inside an instance has `instance`, the drawn id of the subtree use it
/// is under (the innermost).
fn drawn(program: &Program, tree: usize, source: &str, limit: usize) -> (Vec<Drawn>, bool) {
    struct Walk<'p, 's> {
        program: &'p Program,
        lines: LineIndex<'s>,
        out: Vec<Drawn>,
        /// The trees being expanded, so that a cycle in a hand-built program ends.
        open: Vec<usize>,
        /// Ids in the root tree, counted while walking it (not inside instances).
        local: usize,
        limit: usize,
        cut: bool,
    }
    fn walk(w: &mut Walk<'_, '_>, node: &Node, parent: Option<usize>, instance: Option<usize>) {
        let program = w.program;
        let id = w.out.len();
        let local = instance.is_none().then(|| {
            w.local += 1;
            w.local - 1
        });
        let star = |memory: bool| if memory { "*" } else { "" };
        let (kind, args, label, shape, decorator): (&str, Vec<String>, String, Shape, &str) =
            match node {
                Node::Sequence { memory, .. } => (
                    if *memory { "sequence*" } else { "sequence" },
                    vec![],
                    format!("→{}", star(*memory)),
                    Shape::Control,
                    "",
                ),
                Node::Fallback { memory, .. } => (
                    if *memory { "fallback*" } else { "fallback" },
                    vec![],
                    format!("?{}", star(*memory)),
                    Shape::Control,
                    "",
                ),
                Node::Parallel {
                    memory, threshold, ..
                } => (
                    "parallel",
                    vec![threshold.to_string()],
                    format!("⇉{} {threshold}", star(*memory)),
                    Shape::Control,
                    "",
                ),
                Node::Decorator { kind, .. } => (
                    "decorator",
                    match kind {
                        Decorator::Retry(n) | Decorator::Repeat(n) => vec![n.to_string()],
                        _ => vec![],
                    },
                    kind.text(),
                    Shape::Decorator,
                    match kind {
                        Decorator::Invert => "invert",
                        Decorator::ForceSuccess => "force_success",
                        Decorator::ForceFailure => "force_failure",
                        Decorator::Retry(_) => "retry",
                        Decorator::Repeat(_) => "repeat",
                        Decorator::Timeout(_) => "timeout",
                        Decorator::Delay(_) => "delay",
                    },
                ),
                Node::Leaf { decl, args, .. } => {
                    let condition = program.leaf(*decl).kind == crate::ast::LeafKind::Condition;
                    (
                        if condition { "condition" } else { "action" },
                        args.iter().map(|arg| arg.text.clone()).collect(),
                        crate::interpret::node_label(program, node),
                        if condition {
                            Shape::Condition
                        } else {
                            Shape::Action
                        },
                        "",
                    )
                }
                Node::Subtree { .. } => (
                    "subtree",
                    vec![],
                    crate::interpret::node_label(program, node),
                    Shape::Subtree,
                    "",
                ),
            };
        let (line, column) = w.lines.line_col(node.span().start);
        let used = match node {
            Node::Subtree { tree, .. } => Some(*tree),
            _ => None,
        };
        let expand = used.filter(|used| !w.open.contains(used) && w.out.len() < w.limit);
        w.cut |= used.is_some() && expand.is_none() && w.out.len() >= w.limit;
        let mut record = json!({
            "id": id,
            "parent": parent,
            "kind": kind,
            "name": crate::interpret::node_label(program, node),
            "args": args,
            "line": line,
            "column": column,
            "local": local,
            "instance": instance,
        });
        if !decorator.is_empty() {
            record["decorator"] = json!(decorator);
        }
        if let Some(used) = used {
            record["tree"] = json!(program.trees[used].name.name);
            record["expanded"] = json!(expand.is_some());
        }
        w.out.push(Drawn {
            record,
            label,
            shape,
            parent,
        });
        for child in node.children() {
            walk(w, child, Some(id), instance);
        }
        if let Some(used) = expand {
            w.open.push(used);
            walk(w, &program.trees[used].root, Some(id), Some(id));
            w.open.pop();
        }
    }
    let mut w = Walk {
        program,
        lines: LineIndex::new(source),
        out: Vec::new(),
        open: vec![tree],
        local: 0,
        limit,
        cut: false,
    };
    walk(&mut w, &program.trees[tree].root, None, None);
    (w.out, w.cut)
}

/// The width a label takes at `font_size`, estimated as `btc graph --format svg` does:
/// an average Helvetica glyph is about 0.6 em wide.
fn text_width(text: &str, font_size: f64) -> f64 {
    text.chars().count() as f64 * font_size * 0.6
}

fn num(value: f64) -> String {
    let rounded = (value * 10.0).round() / 10.0;
    if rounded == rounded.trunc() {
        format!("{}", rounded as i64)
    } else {
        format!("{rounded:.1}")
    }
}

/// The drawing of `nodes`, in the shapes and classes of `btc graph --format svg`: every
/// node a `<g class="bt-node bt-KIND" data-node="ID">`, every edge a `<path
/// class="bt-edge" data-to="ID">`, ids being drawn ids; a subtree use that is expanded
/// is a `bt-use` the page can fold.
fn drawing(name: &str, nodes: &[Drawn]) -> String {
    use crate::graph::layout::{Item, layout};
    const MARGIN: f64 = 8.0;
    let mut items: Vec<Item> = nodes
        .iter()
        .map(|node| {
            let text = text_width(&node.label, 12.0);
            let size = match node.shape {
                Shape::Control => (36.0_f64.max(text_width(&node.label, 16.0) + 12.0), 36.0),
                Shape::Decorator => (text + 40.0, 40.0),
                Shape::Action => (text + 20.0, 30.0),
                Shape::Condition => (text + 30.0, 32.0),
                Shape::Subtree => (text + 36.0, 30.0),
            };
            Item {
                size,
                children: Vec::new(),
            }
        })
        .collect();
    for (id, node) in nodes.iter().enumerate() {
        if let Some(parent) = node.parent {
            items[parent].children.push(id);
        }
    }
    let placed = layout(&items, 0);
    let (width, height) = (placed.width + 2.0 * MARGIN, placed.height + 2.0 * MARGIN);
    let mut out = String::with_capacity(nodes.len() * 400);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="bt-graph" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#,
        w = num(width),
        h = num(height),
    );
    let _ = writeln!(out, "<title>{}</title>", escape(name));
    for (id, node) in nodes.iter().enumerate() {
        if let Some(parent) = node.parent {
            let (a, b) = (placed.boxes[parent], placed.boxes[id]);
            let _ = writeln!(
                out,
                r##"<path class="bt-edge" data-to="{id}" d="M{} {}L{} {}" stroke="#444" fill="none"/>"##,
                num(MARGIN + a.x),
                num(MARGIN + a.y + a.height),
                num(MARGIN + b.x),
                num(MARGIN + b.y),
            );
        }
    }
    for (id, node) in nodes.iter().enumerate() {
        let b = placed.boxes[id];
        let (cx, top, w, h) = (MARGIN + b.x, MARGIN + b.y, b.width, b.height);
        let (left, cy) = (cx - w / 2.0, top + h / 2.0);
        let kind = match node.shape {
            Shape::Control => "control",
            Shape::Decorator => "decorator",
            Shape::Action => "action",
            Shape::Condition => "condition",
            Shape::Subtree => "subtree",
        };
        let expanded = node.record["expanded"] == json!(true);
        let label = escape(&node.label);
        let _ = write!(
            out,
            r#"<g class="bt-node bt-{kind}{}" data-node="{id}"><title>{label}</title>"#,
            if expanded { " bt-use" } else { "" }
        );
        let paint = r##"fill="#fff" stroke="#222" stroke-width="1.2""##;
        let _ = match node.shape {
            Shape::Control | Shape::Action => write!(
                out,
                r#"<rect class="bt-shape" x="{}" y="{}" width="{}" height="{}" {paint}/>"#,
                num(left),
                num(top),
                num(w),
                num(h)
            ),
            Shape::Subtree => write!(
                out,
                r#"<rect class="bt-shape" x="{}" y="{}" width="{}" height="{}" rx="8" stroke-dasharray="5 3" {paint}/>"#,
                num(left),
                num(top),
                num(w),
                num(h)
            ),
            Shape::Condition => write!(
                out,
                r#"<ellipse class="bt-shape" cx="{}" cy="{}" rx="{}" ry="{}" {paint}/>"#,
                num(cx),
                num(cy),
                num(w / 2.0),
                num(h / 2.0)
            ),
            Shape::Decorator => write!(
                out,
                r#"<polygon class="bt-shape" points="{},{} {},{} {},{} {},{}" {paint}/>"#,
                num(cx),
                num(top),
                num(left + w),
                num(cy),
                num(cx),
                num(top + h),
                num(left),
                num(cy)
            ),
        };
        let font = if node.shape == Shape::Control {
            r#" font-size="16" font-weight="bold""#
        } else {
            ""
        };
        // An expanded use carries its fold marker, which the page turns.
        let (text_x, fold) = if expanded {
            (
                cx + 6.0,
                format!(
                    r#"<text class="bt-fold" x="{}" y="{}" dominant-baseline="central">▾</text>"#,
                    num(left + 6.0),
                    num(cy)
                ),
            )
        } else {
            (cx, String::new())
        };
        let _ = writeln!(
            out,
            r#"{fold}<text x="{}" y="{}" text-anchor="middle" dominant-baseline="central"{font}>{label}</text></g>"#,
            num(text_x),
            num(cy)
        );
    }
    out.push_str("</svg>\n");
    out
}

/// Why `records` cannot be a trace of tree number `tree`, or `None` when they can: a
/// leaf ticked, halted or started that the tree (through its subtrees) does not use, or
/// a `"nodes"` field of another length than the tree's node count.
pub fn mismatch(program: &Program, tree: usize, records: &[Value]) -> Option<String> {
    let name = &program.trees[tree].name.name;
    if records.is_empty() {
        return Some("the trace has no records".to_owned());
    }
    // A set: looking each ticked name up in the list made a 5,000-leaf trace quadratic.
    let uses: std::collections::HashSet<String> = leaf_uses(program, tree)
        .into_iter()
        .map(|(_, text)| text)
        .collect();
    let count = nodes_count(&program.trees[tree].root);
    for record in records {
        let tick = record.get("tick").and_then(Value::as_u64).unwrap_or(0);
        for field in ["ticked", "halted", "started"] {
            let names = record.get(field).and_then(Value::as_array);
            for leaf in names.into_iter().flatten() {
                let leaf = leaf.as_str().unwrap_or("?");
                if !uses.contains(leaf) {
                    return Some(format!(
                        "this trace is not of tree `{name}`: in tick {tick}, `{leaf}` is {field}, and `{name}` has no such leaf"
                    ));
                }
            }
        }
        if let Some(nodes) = record.get("nodes").and_then(Value::as_str)
            && nodes.len() != count
        {
            return Some(format!(
                "this trace is not of tree `{name}`: tick {tick} has the statuses of {} nodes, and `{name}` has {count}",
                nodes.chars().count()
            ));
        }
    }
    None
}

fn nodes_count(node: &Node) -> usize {
    1 + node.children().iter().map(nodes_count).sum::<usize>()
}

/// The page for tree number `tree` of `program` (from `source`, read from `file`) and
/// the trace `records`.
///
/// # Panics
/// When `tree` is not an index into `program.trees`.
pub fn page(program: &Program, tree: usize, source: &str, file: &str, records: &[Value]) -> String {
    page_drawing(program, tree, source, file, records, MAX_DRAWN)
}

/// The page, drawing at most about `limit` nodes.
fn page_drawing(
    program: &Program,
    tree: usize,
    source: &str,
    file: &str,
    records: &[Value],
    limit: usize,
) -> String {
    let name = &program.trees[tree].name.name;
    let (drawn, cut) = drawn(program, tree, source, limit);
    let svg = drawing(name, &drawn);
    let nodes: Vec<Value> = drawn.into_iter().map(|node| node.record).collect();
    let leaves: Vec<String> = leaf_uses(program, tree)
        .into_iter()
        .map(|(_, text)| text)
        .collect();
    let data = json!({
        "tree": name,
        "file": file,
        "nodes": nodes,
        "cut": cut.then_some(limit),
        "leaves": leaves,
        "records": records,
        "mismatch": mismatch(program, tree, records),
    });
    // Inside <script>, `</script>` or `<!--` in a string would end the block: `<` is
    // written as its JSON escape, which is the same string.
    let data = data.to_string().replace('<', "\\u003c");
    let title = escape(&format!("{name} — {file}"));
    fill(
        TEMPLATE,
        &[("TITLE", &title), ("SVG", &svg), ("DATA", &data)],
    )
}

/// `template` with each `{{NAME}}` of `slots` replaced by its text, in one pass over the
/// template: a slot's text is never searched for slots, so a leaf argument or a file
/// name that reads `{{DATA}}` stays as written instead of pulling in another slot.
fn fill(template: &str, slots: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + slots.iter().map(|s| s.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let filled = after.find("}}").and_then(|close| {
            let name = &after[..close];
            let (_, text) = slots.iter().find(|(slot, _)| *slot == name)?;
            Some((*text, close + 2))
        });
        match filled {
            Some((text, used)) => {
                out.push_str(text);
                rest = &after[used..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn program(source: &str) -> Program {
        crate::compile(source).program.expect("compiles")
    }

    const PAPER: &str = "leaves M { condition close action approach action pick(speed: f32) }
tree T { sequence { fallback { close approach } pick(0.5) Sub } }
tree Sub { approach }";

    #[test]
    fn records_are_read_line_by_line_with_errors_located() {
        let records =
            read_trace("{\"tick\":1,\"status\":\"R\",\"ticked\":[]}\n\n{\"tick\":2}\n").unwrap();
        assert_eq!(records.len(), 2);
        let errors = read_trace("{\"tick\":1}\nnope\n[1]\n").unwrap_err();
        assert_eq!(errors.len(), 2);
        assert_eq!(errors[0].line, 2);
        assert!(
            errors[0].to_string().starts_with("line 2: not JSON"),
            "{}",
            errors[0]
        );
        assert_eq!(
            errors[1].to_string(),
            "line 3: not a trace record: an object with a \"tick\" number"
        );
    }

    /// Fields of the wrong type are errors when the trace is read, each at its line,
    /// instead of records the page cannot show; a byte order mark is not a field.
    #[test]
    fn fields_of_the_wrong_type_are_errors() {
        let messages = |text: &str| -> Vec<String> {
            read_trace(text)
                .unwrap_err()
                .iter()
                .map(ToString::to_string)
                .collect()
        };
        assert_eq!(
            messages(r#"{"tick":1,"ticked":"x"}"#),
            ["line 1: \"ticked\" is \"x\", not a list of leaf names (strings)"]
        );
        assert_eq!(
            messages("{\"tick\":1}\n{\"tick\":2,\"ticked\":[\"a\"],\"statuses\":[\"SF\"]}"),
            ["line 2: \"statuses\" holds \"SF\", not one of \"S\", \"F\", \"R\""]
        );
        assert_eq!(
            messages(r#"{"tick":1,"status":"constructor"}"#),
            ["line 1: \"status\" is \"constructor\", not one of \"S\", \"F\", \"R\""]
        );
        assert_eq!(
            messages(r#"{"tick":1,"status":"S","nodes":"S?","halted":[1],"time":{}}"#),
            [
                "line 1: \"halted\" is [1], not a list of leaf names (strings)",
                "line 1: \"nodes\" holds `?`, not one of S, F, R, H, -",
                "line 1: \"time\" is {}, not a string or a number",
            ]
        );
        assert_eq!(
            messages(r#"{"tick":1,"ticked":["a","b"],"statuses":["S"],"nodes":7}"#),
            [
                "line 1: \"statuses\" has 1 letters for 2 ticked leaves",
                "line 1: \"nodes\" is 7, not a string of S, F, R, H, -",
            ]
        );
        let records =
            read_trace("\u{feff}{\"tick\":1,\"status\":\"R\",\"time\":\"2s\"}\n").unwrap();
        assert_eq!(records.len(), 1);
    }

    #[test]
    fn a_trace_of_another_tree_is_told_apart() {
        let program = program(PAPER);
        let ok = read_trace(
            r#"{"tick":1,"status":"R","ticked":["close","approach"],"halted":[],"nodes":"RRFR--"}
{"tick":2,"status":"R","ticked":["close","pick(0.5)","approach"],"halted":["approach"],"nodes":"RSSHR-"}"#,
        )
        .unwrap();
        assert_eq!(mismatch(&program, 0, &ok), None);
        let other =
            read_trace(r#"{"tick":1,"status":"R","ticked":["object_close"],"halted":[]}"#).unwrap();
        assert_eq!(
            mismatch(&program, 0, &other).unwrap(),
            "this trace is not of tree `T`: in tick 1, `object_close` is ticked, and `T` has no such leaf"
        );
        let short =
            read_trace(r#"{"tick":3,"status":"R","ticked":[],"halted":[],"nodes":"RR"}"#).unwrap();
        assert_eq!(
            mismatch(&program, 0, &short).unwrap(),
            "this trace is not of tree `T`: tick 3 has the statuses of 2 nodes, and `T` has 6"
        );
        assert_eq!(
            mismatch(&program, 0, &[]).unwrap(),
            "the trace has no records"
        );
    }

    /// The instance a subtree use ticks is drawn under the use, which can fold it; its
    /// nodes say which use they are under, the tree's own nodes their trace ids.
    #[test]
    fn subtrees_are_drawn_expanded_under_their_uses() {
        let program = program(PAPER);
        let records = read_trace(r#"{"tick":1,"status":"R","nodes":"RRFR--"}"#).unwrap();
        let page = page(&program, 0, PAPER, "paper.bt", &records);
        let start = page.find("id=\"bt-data\">").unwrap() + "id=\"bt-data\">".len();
        let data: Value =
            serde_json::from_str(&page[start..start + page[start..].find("</script>").unwrap()])
                .unwrap();
        let nodes = data["nodes"].as_array().unwrap();
        let row = |n: &Value| {
            (
                n["name"].as_str().unwrap().to_owned(),
                n["parent"].clone(),
                n["local"].clone(),
                n["instance"].clone(),
            )
        };
        let rows: Vec<_> = nodes.iter().map(row).collect();
        assert_eq!(
            rows[5..],
            [
                ("Sub".to_owned(), json!(0), json!(5), Value::Null),
                ("approach".to_owned(), json!(5), Value::Null, json!(5)),
            ]
        );
        assert_eq!(nodes[5]["expanded"], true);
        assert_eq!(nodes[5]["tree"], "Sub");
        assert_eq!(page.matches("<g class=\"bt-node ").count(), 7);
        assert!(page.contains("<g class=\"bt-node bt-subtree bt-use\" data-node=\"5\">"));
        assert!(page.contains("<path class=\"bt-edge\" data-to=\"6\""));
        assert_eq!(data["cut"], Value::Null);
    }

    /// A tree whose expansion doubles at each level is drawn up to the limit (here 100
    /// nodes, [`MAX_DRAWN`] in `btc view`), the uses past it as single boxes, and the
    /// page says so.
    #[test]
    fn an_exponential_expansion_is_cut() {
        let mut source = String::from("leaves L { action a }\n");
        for level in 0..16 {
            source.push_str(&format!(
                "tree T{level} {{ sequence {{ T{0} T{0} }} }}\n",
                level + 1
            ));
        }
        source.push_str("tree T16 { a }\n");
        let program = program(&source);
        let (drawn, cut) = drawn(&program, 0, &source, 100);
        assert!(cut);
        assert!(drawn.len() <= 100 + 32, "{}", drawn.len());
        assert!(drawn.iter().any(|n| n.record["expanded"] == false));
        let records = read_trace(r#"{"tick":1,"status":"R"}"#).unwrap();
        let page = page_drawing(&program, 0, &source, "deep.bt", &records, 100);
        assert!(page.contains("\"cut\":100"));
    }

    /// The slots are filled in one pass: text that reads like a slot, in a leaf's
    /// argument or in the file name, is kept as written and pulls in nothing.
    #[test]
    fn slot_names_in_the_inputs_are_text() {
        let source = "leaves L { action say(text: &str) }
tree T { sequence { say(\"{{DATA}}\") say(\"{{SVG}}\") say(\"{{TITLE}}\") } }";
        let program = program(source);
        let records =
            read_trace(r#"{"tick":1,"status":"S","ticked":["say(\"{{DATA}}\")"]}"#).unwrap();
        let page = page(&program, 0, source, "{{SVG}}.bt", &records);
        assert_eq!(page.matches("<svg xmlns").count(), 1, "one drawing");
        assert_eq!(page.matches("id=\"bt-data\"").count(), 1, "one data block");
        let title = &page[page.find("<title>").unwrap()..page.find("</title>").unwrap()];
        assert_eq!(title, "<title>T — {{SVG}}.bt");
        // Each use's argument once in the data (nodes) and in the drawing, no more.
        assert!(page.len() < TEMPLATE.len() + 20_000, "{} bytes", page.len());
        assert_eq!(fill("a{{X}}b{{Y}}{{", &[("X", "{{Y}}")]), "a{{Y}}b{{Y}}{{");
    }

    #[test]
    fn the_page_holds_the_svg_and_the_data_and_nothing_from_the_network() {
        let program = program(PAPER);
        let records =
            read_trace(r#"{"tick":1,"status":"R","ticked":["close</script>"],"halted":[]}"#)
                .unwrap();
        let page = page(&program, 0, PAPER, "paper.bt", &records);
        assert!(page.contains("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(!page.contains("{{"), "every slot is filled");
        assert!(
            !page.contains("close</script>"),
            "the data cannot end its block"
        );
        assert!(!page.contains("src=\"http") && !page.contains("href=\"http"));
        let start = page
            .find("<script type=\"application/json\" id=\"bt-data\">")
            .unwrap();
        let json = &page[start..];
        let json = &json[json.find('>').unwrap() + 1..json.find("</script>").unwrap()];
        let data: Value = serde_json::from_str(json).unwrap();
        assert_eq!(data["tree"], "T");
        // The five nodes of T, the use of Sub, and Sub's node under it.
        assert_eq!(data["nodes"].as_array().unwrap().len(), 7);
        assert_eq!(data["nodes"][4]["name"], "pick(0.5)");
        assert_eq!(data["nodes"][4]["args"], json!(["0.5"]));
        assert_eq!(data["nodes"][4]["parent"], 0);
        assert_eq!(
            (
                data["nodes"][4]["line"].clone(),
                data["nodes"][4]["column"].clone()
            ),
            (json!(2), json!(49))
        );
        assert_eq!(data["records"][0]["ticked"][0], "close</script>");
        assert!(
            data["mismatch"]
                .as_str()
                .unwrap()
                .contains("`close</script>` is ticked")
        );
        assert_eq!(data["leaves"], json!(["close", "approach", "pick(0.5)"]));
    }

    /// Hostile texts (those of `tests/view_browser.rs`) in every input the page holds:
    /// string arguments, doc comments, the file name, a trace's `time`, its unknown
    /// fields and names. The page keeps exactly the template's `<script>` blocks, each
    /// closed where the template closes it, and its data reads back as given.
    #[test]
    fn hostile_text_does_not_break_out_of_the_script_blocks() {
        const PAYLOADS: [&str; 14] = [
            "</script><script>document.title='owned'</script>",
            "</SCRIPT ><script>x</script>",
            "<script>x</script>",
            "<img src=x onerror=x>",
            "--><script>x</script>",
            "<!--",
            "<!--<script>",
            "]]>",
            "\u{2028}\u{2029}",
            "${x}",
            "{{DATA}}",
            "{{SVG}}{{TITLE}}",
            "</title><script>x</script>",
            "<style>body{display:none}</style>",
        ];
        let mut source = String::from("leaves L {\n");
        for payload in PAYLOADS {
            source.push_str(&format!(
                "    /// {}\n",
                payload.replace(['\u{2028}', '\u{2029}'], " ")
            ));
        }
        source.push_str("    action say(text: &str)\n}\ntree T { sequence {\n");
        for payload in PAYLOADS {
            source.push_str(&format!("    say(\"{payload}\")\n"));
        }
        source.push_str("} }\n");
        let program = program(&source);
        let file = PAYLOADS.concat();
        let records: Vec<Value> = PAYLOADS
            .iter()
            .enumerate()
            .map(|(tick, payload)| {
                json!({"tick": tick + 1, "status": "S", "time": payload,
                    "ticked": [payload], "extra": {"html": payload}, *payload: 1})
            })
            .collect();
        let page = page(&program, 0, &source, &file, &records);

        let lower = page.to_ascii_lowercase();
        let template = TEMPLATE.to_ascii_lowercase();
        // `-->` alone is text, in a script as in the SVG: only these open or close.
        for marker in ["<script", "</script", "<!--"] {
            assert_eq!(
                lower.matches(marker).count(),
                template.matches(marker).count(),
                "`{marker}` in the page"
            );
        }
        // Each block runs from its opening tag to the template's closing one.
        let mut blocks = 0;
        let mut rest = lower.as_str();
        while let Some(open) = rest.find("<script") {
            let body = &rest[open + 1..];
            let close = body.find("</script").expect("every block is closed");
            assert!(
                !body[..close].contains("<!--"),
                "a comment opened in a script"
            );
            rest = &body[close..];
            blocks += 1;
        }
        assert_eq!(blocks, template.matches("<script").count());

        let start = page.find("id=\"bt-data\">").expect("the data block") + "id=\"bt-data\">".len();
        let end = start + page[start..].find("</script>").unwrap();
        let data: Value = serde_json::from_str(&page[start..end]).expect("the data is JSON");
        assert_eq!(data["file"], file.as_str());
        assert_eq!(data["records"], Value::Array(records));
        let args: Vec<&str> = data["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|node| node["args"].get(0)?.as_str())
            .collect();
        let written: Vec<String> = PAYLOADS.iter().map(|p| format!("\"{p}\"")).collect();
        assert_eq!(args, written);
    }
}
