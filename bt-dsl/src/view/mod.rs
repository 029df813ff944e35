//! The trace viewer: one self-contained HTML page (`btc view`, `btc run --html`) that
//! shows a tree, drawn by [`graph::svg`](crate::graph::svg), and steps through a
//! JSON-lines trace of it, colouring every node by what it did in each tick.
//!
//! The page is [`TEMPLATE`] (HTML, CSS and JS, no network) with three things put in:
//! the SVG, and one `<script type="application/json">` block holding the tree's nodes
//! (by id, with kind, name, arguments and source position) and the trace's records as
//! they were read. Whether the trace belongs to the tree is decided here, by
//! [`mismatch`], and the page shows the answer.

use serde_json::{Value, json};

use crate::codegen::LineIndex;
use crate::interpret::leaf_uses;
use crate::ir::{Decorator, Node, Program};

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

/// The nodes of tree number `tree`, by id (depth-first pre-order, a subtree use being
/// one node): what the page shows for each.
fn nodes(program: &Program, tree: usize, source: &str) -> Vec<Value> {
    fn walk(
        program: &Program,
        node: &Node,
        parent: Option<usize>,
        lines: &LineIndex<'_>,
        out: &mut Vec<Value>,
    ) {
        let id = out.len();
        let (kind, args): (&str, Vec<String>) = match node {
            Node::Sequence { memory: false, .. } => ("sequence", vec![]),
            Node::Sequence { memory: true, .. } => ("sequence*", vec![]),
            Node::Fallback { memory: false, .. } => ("fallback", vec![]),
            Node::Fallback { memory: true, .. } => ("fallback*", vec![]),
            Node::Parallel { threshold, .. } => ("parallel", vec![threshold.to_string()]),
            Node::Decorator { kind, .. } => match kind {
                Decorator::Retry(n) | Decorator::Repeat(n) => ("decorator", vec![n.to_string()]),
                _ => ("decorator", vec![]),
            },
            Node::Leaf { decl, args, .. } => (
                match program.leaf(*decl).kind {
                    crate::ast::LeafKind::Action => "action",
                    crate::ast::LeafKind::Condition => "condition",
                },
                args.iter().map(|arg| arg.text.clone()).collect(),
            ),
            Node::Subtree { .. } => ("subtree", vec![]),
        };
        let (line, column) = lines.line_col(node.span().start);
        out.push(json!({
            "id": id,
            "parent": parent,
            "kind": kind,
            "name": crate::interpret::node_label(program, node),
            "args": args,
            "line": line,
            "column": column,
        }));
        for child in node.children() {
            walk(program, child, Some(id), lines, out);
        }
    }
    let mut out = Vec::new();
    walk(
        program,
        &program.trees[tree].root,
        None,
        &LineIndex::new(source),
        &mut out,
    );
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
    let uses: Vec<String> = leaf_uses(program, tree)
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
                if !uses.iter().any(|used| used == leaf) {
                    return Some(format!(
                        "this trace is not of tree `{name}`: in tick {tick}, `{leaf}` is {field}, and `{name}` has no such leaf"
                    ));
                }
            }
        }
        if let Some(nodes) = record.get("nodes").and_then(Value::as_str)
            && nodes.chars().count() != count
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
    let name = &program.trees[tree].name.name;
    let svg = crate::graph::svg(program, Some(name)).expect("the tree exists");
    let leaves: Vec<String> = leaf_uses(program, tree)
        .into_iter()
        .map(|(_, text)| text)
        .collect();
    let data = json!({
        "tree": name,
        "file": file,
        "nodes": nodes(program, tree, source),
        "leaves": leaves,
        "records": records,
        "mismatch": mismatch(program, tree, records),
    });
    // Inside <script>, `</script>` or `<!--` in a string would end the block: `<` is
    // written as its JSON escape, which is the same string.
    let data = data.to_string().replace('<', "\\u003c");
    let title = crate::xml::escape(&format!("{name} — {file}"));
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
        assert_eq!(data["nodes"].as_array().unwrap().len(), 6);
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
}
