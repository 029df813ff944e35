//! `btc lsp` as an editor sees it: the process started, the protocol spoken over its
//! stdio, the answers checked.

mod client;
#[path = "../support/engine.rs"]
mod engine;
mod imports;
mod neovim;

use std::time::{Duration, Instant};

use client::{Client, at, position};
use serde_json::{Value, json};

const URI: &str = "file:///work/pick.bt";

/// Non-ASCII text before the names on their lines, so that a server counting bytes or
/// characters instead of UTF-16 units puts every range in the wrong place.
const SOURCE: &str = "leaves Robot {\n    // Whether the object is within reach.\n    condition object_close\n    action grasp(hand: Hand) // 🦀\n    action wave\n}\n\ntree Pick {\n    sequence { /* é🦀 */ object_close grasp(Hand::Left) nope }\n}\n\ntree   Main { fallback { Pick object_close } }\n";

/// The LSP position of the `nth` occurrence of `needle` in `text`, plus `extra` bytes.
fn find(text: &str, needle: &str, nth: usize, extra: usize) -> (u32, u32) {
    let offset = text.match_indices(needle).nth(nth).expect("needle").0 + extra;
    utf16(text, offset)
}

fn utf16(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset];
    let line = before.matches('\n').count();
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    let column: usize = before[start..].chars().map(char::len_utf16).sum();
    (line as u32, column as u32)
}

fn range_of(text: &str, needle: &str, nth: usize) -> Value {
    let (l, c) = find(text, needle, nth, 0);
    let (el, ec) = find(text, needle, nth, needle.len());
    json!({"start": position(l, c), "end": position(el, ec)})
}

fn at_word(text: &str, needle: &str, nth: usize) -> Value {
    let (line, character) = find(text, needle, nth, 1);
    at(URI, line, character)
}

fn open(client: &mut Client, uri: &str, text: &str) {
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "bt", "version": 1, "text": text}}),
    );
}

fn apply_edits(text: &str, edits: &[Value]) -> String {
    let mut edits: Vec<(usize, usize, String)> = edits
        .iter()
        .map(|e| {
            let offset = |p: &Value| {
                offset_of(
                    text,
                    p["line"].as_u64().unwrap(),
                    p["character"].as_u64().unwrap(),
                )
            };
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_owned();
    for (start, end, new) in edits {
        out.replace_range(start..end, &new);
    }
    out
}

fn offset_of(text: &str, line: u64, character: u64) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line as usize)
        .map(str::len)
        .sum();
    let mut units = 0;
    for (i, c) in text[start..].char_indices() {
        if units == character as usize {
            return start + i;
        }
        units += c.len_utf16() as u64 as usize;
    }
    text.len()
}

#[test]
fn a_whole_session() {
    let mut client = Client::start();
    let init = client.call(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": {
            "textDocument": {"completion": {"completionItem": {"snippetSupport": true}}}}}),
    );
    let caps = &init["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    assert_eq!(caps["textDocumentSync"], 2, "incremental");
    for provider in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "documentSymbolProvider",
        "documentFormattingProvider",
        "documentRangeFormattingProvider",
    ] {
        assert_eq!(caps[provider], true, "{provider}");
    }
    assert_eq!(caps["renameProvider"]["prepareProvider"], true);
    assert_eq!(init["serverInfo"]["name"], "btc");
    client.notify("initialized", json!({}));

    // Diagnostics on open: every code, warnings too, at UTF-16 ranges.
    open(&mut client, URI, SOURCE);
    let diagnostics = client.diagnostics(URI);
    let codes: Vec<&str> = diagnostics
        .iter()
        .map(|d| d["code"].as_str().unwrap())
        .collect();
    assert_eq!(codes, ["E0101"], "{diagnostics:#?}");
    let unknown = &diagnostics[0];
    assert_eq!(unknown["severity"], 1);
    assert_eq!(unknown["source"], "btc");
    assert_eq!(unknown["range"], range_of(SOURCE, "nope", 0));
    let message = unknown["message"].as_str().unwrap();
    assert!(message.contains("`nope`"), "{unknown}");

    // Hover on a leaf use: its kind, parameters and doc comment.
    let hover = client.call("textDocument/hover", at_word(SOURCE, "object_close", 1));
    let text = hover["contents"]["value"].as_str().unwrap();
    assert_eq!(hover["contents"]["kind"], "markdown");
    assert!(text.contains("condition object_close"), "{text}");
    assert!(
        text.contains("Whether the object is within reach."),
        "{text}"
    );
    assert_eq!(hover["range"], range_of(SOURCE, "object_close", 1));
    let hover = client.call("textDocument/hover", at_word(SOURCE, "grasp", 1));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("action grasp(hand: Hand)")
    );
    // On a tree use: its root. On a keyword: one line of the reference.
    let hover = client.call("textDocument/hover", at_word(SOURCE, "Pick", 1));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("Its root is `sequence` with 3 children."),
        "{hover}"
    );
    let hover = client.call("textDocument/hover", at_word(SOURCE, "fallback", 0));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("Reactive fallback")
    );
    let nothing = client.call("textDocument/hover", at_word(SOURCE, "{ /*", 0));
    assert_eq!(nothing, Value::Null);

    // Definition and references.
    let definition = client.call("textDocument/definition", at_word(SOURCE, "grasp", 1));
    assert_eq!(definition["uri"], URI);
    assert_eq!(definition["range"], range_of(SOURCE, "grasp", 0));
    let definition = client.call("textDocument/definition", at_word(SOURCE, "Pick", 1));
    assert_eq!(definition["range"], range_of(SOURCE, "Pick", 0));
    let mut params = at_word(SOURCE, "object_close", 0);
    params["context"] = json!({"includeDeclaration": true});
    let references = client.call("textDocument/references", params.clone());
    let ranges: Vec<&Value> = references
        .as_array()
        .unwrap()
        .iter()
        .map(|r| &r["range"])
        .collect();
    let expected: Vec<Value> = (0..3)
        .map(|i| range_of(SOURCE, "object_close", i))
        .collect();
    assert_eq!(ranges, expected.iter().collect::<Vec<_>>());
    params["context"] = json!({"includeDeclaration": false});
    let uses = client.call("textDocument/references", params);
    assert_eq!(uses.as_array().unwrap().len(), 2);

    // Rename: every occurrence, refused for a Rust keyword and a clash.
    let prepared = client.call("textDocument/prepareRename", at_word(SOURCE, "Pick", 1));
    assert_eq!(prepared, range_of(SOURCE, "Pick", 1));
    let mut params = at_word(SOURCE, "object_close", 2);
    params["newName"] = json!("within_reach");
    let edit = client.call("textDocument/rename", params.clone());
    let edits = edit["changes"][URI].as_array().unwrap();
    assert_eq!(edits.len(), 3);
    let renamed = apply_edits(SOURCE, edits);
    assert_eq!(renamed, SOURCE.replace("object_close", "within_reach"));
    for refused in ["move", "wave", "Main", "import", "assert", "r#type"] {
        params["newName"] = json!(refused);
        let response = client.request("textDocument/rename", params.clone());
        assert_eq!(response["error"]["code"], -32803, "{refused}: {response}");
        assert!(
            response["error"]["message"]
                .as_str()
                .unwrap()
                .contains(refused)
        );
    }
    // A line break in the name would split the file's line; it is shown escaped.
    for refused in ["within\nreach", "within_reach\n"] {
        params["newName"] = json!(refused);
        let response = client.request("textDocument/rename", params.clone());
        assert_eq!(response["error"]["code"], -32803, "{refused:?}: {response}");
        let message = response["error"]["message"].as_str().unwrap();
        assert!(
            message.contains(&refused.escape_debug().to_string()),
            "{message}"
        );
    }

    // Document symbols: the leaves block with its leaves, then the trees.
    let symbols = client.call(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": URI}}),
    );
    let outline: Vec<(&str, u64)> = symbols
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["name"].as_str().unwrap(), s["kind"].as_u64().unwrap()))
        .collect();
    assert_eq!(outline, [("Robot", 11), ("Pick", 23), ("Main", 23)]);
    let leaves: Vec<&str> = symbols[0]["children"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(leaves, ["object_close", "grasp", "wave"]);
    assert_eq!(symbols[1]["selectionRange"], range_of(SOURCE, "Pick", 0));

    // Formatting: btc fmt's layout.
    let edits = client.call(
        "textDocument/formatting",
        json!({"textDocument": {"uri": URI}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    let formatted = apply_edits(SOURCE, edits.as_array().unwrap());
    assert_eq!(formatted, bt_dsl::format::format(SOURCE).unwrap());
    assert!(
        formatted.contains("tree Main {\n    fallback {\n        Pick\n"),
        "{formatted}"
    );

    // Completion, valid for the position.
    let (line, character) = find(SOURCE, " nope", 0, 0);
    let completion = client.call("textDocument/completion", at(URI, line, character));
    let labels: Vec<&str> = completion
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect();
    for expected in ["object_close", "grasp", "wave", "Main", "sequence", "retry"] {
        assert!(labels.contains(&expected), "{expected} in {labels:?}");
    }
    assert!(
        !labels.contains(&"Pick") && !labels.contains(&"tree"),
        "{labels:?}"
    );
    let grasp = completion
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["label"] == "grasp")
        .unwrap();
    assert_eq!(grasp["insertText"], "grasp(${1:hand})");
    assert_eq!(grasp["insertTextFormat"], 2);

    // didChange: `nope` becomes `object_close`; the error goes, and now that the
    // source has no errors the unused leaf `wave` is reported, as a warning.
    let changes = json!([{"range": range_of(SOURCE, "nope", 0), "text": "object_close"}]);
    let fixed = SOURCE.replacen("nope", "object_close", 1);
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": changes}),
    );
    let diagnostics = client.diagnostics(URI);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:#?}");
    assert_eq!(diagnostics[0]["code"], "W0201");
    assert_eq!(diagnostics[0]["severity"], 2);
    assert_eq!(diagnostics[0]["range"], range_of(&fixed, "wave", 0));
    let definition = client.call(
        "textDocument/definition",
        at_word(&fixed, "object_close", 3),
    );
    assert_eq!(definition["range"], range_of(&fixed, "object_close", 0));

    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
    client.notify("exit", Value::Null);
    let status = client.finish();
    assert_eq!(status.code(), Some(0));
}

#[test]
fn broken_messages_are_answered_by_the_protocol_rules() {
    let mut client = Client::start();
    // Before initialize, a request is refused.
    let early = client.request("textDocument/hover", at(URI, 0, 0));
    assert_eq!(early["error"]["code"], -32002);
    drop(client);
    let mut client = Client::initialized();
    // Not JSON at all: a parse error with a null id.
    client.send_body("{\"jsonrpc\": \"2.0\", \"id\": 7, \"method\": ");
    let error = client.wait(|m| m.get("error").is_some());
    assert_eq!(error["error"]["code"], -32700);
    assert_eq!(error["id"], Value::Null);
    // JSON, but not a message: invalid request, with the id it had.
    client.send_body("{\"jsonrpc\": \"2.0\", \"id\": 8}");
    let error = client.response(&json!(8));
    assert_eq!(error["error"]["code"], -32600);
    client.send_body("[1, 2]");
    let error = client.wait(|m| m.get("error").is_some());
    assert_eq!(error["error"]["code"], -32600);
    // A request whose id is not a string or an integer: invalid, answered with id
    // `null` (not taken for a notification and left without an answer).
    for id in [
        "1.5",
        "{}",
        "[1]",
        "true",
        "null",
        "18446744073709551616",
        "-1e3",
    ] {
        client.send_body(&format!(
            "{{\"jsonrpc\": \"2.0\", \"id\": {id}, \"method\": \"shutdown\"}}"
        ));
        let error = client.wait(|m| m.get("error").is_some());
        assert_eq!(error["error"]["code"], -32600, "{id}: {error}");
        assert_eq!(error["id"], Value::Null, "{id}: {error}");
    }
    // Integers beyond LSP's `i32`, as far as they can be echoed exactly, and strings
    // are ids: answered with the same id.
    for id in [
        json!(3_000_000_000_u64),
        json!(u64::MAX),
        json!(i64::MIN),
        json!("7"),
    ] {
        let body = json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover",
            "params": at("file:///nowhere.bt", 0, 0)});
        client.send_body(&body.to_string());
        let answer = client.response(&id);
        assert_eq!(answer["error"]["code"], -32803, "{id}: {answer}");
    }
    // A frame without a length.
    client.send_raw(b"Content-Type: x\r\n\r\n");
    let error = client.wait(|m| m.get("error").is_some());
    assert_eq!(error["error"]["code"], -32700);
    // An unknown method; an unknown notification gets no answer at all.
    client.notify("$/unknownNotification", json!({}));
    let unknown = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": URI}}),
    );
    assert_eq!(unknown["error"]["code"], -32601);
    // Parameters of the wrong shape.
    let bad = client.request("textDocument/hover", json!({"textDocument": 3}));
    assert_eq!(bad["error"]["code"], -32602);
    // A document that is not open.
    let missing = client.request("textDocument/hover", at("file:///nowhere.bt", 0, 0));
    assert_eq!(missing["error"]["code"], -32803);
    let missing = client.request("textDocument/formatting", json!({"textDocument": {"uri": "file:///nowhere.bt"}, "options": {"tabSize": 4, "insertSpaces": true}}));
    assert_eq!(missing["error"]["code"], -32803);
    // Positions out of range are clamped to the line or the text.
    open(&mut client, URI, SOURCE);
    client.diagnostics(URI);
    for (line, character) in [(0, 9999), (9999, 0), (u32::MAX, u32::MAX)] {
        let response = client.request("textDocument/hover", at(URI, line, character));
        assert!(response.get("result").is_some(), "{response}");
        let response = client.request("textDocument/completion", at(URI, line, character));
        assert!(response["result"].is_array(), "{response}");
    }
    // A change with an out-of-range range still applies, clamped, and is analysed.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [
            {"range": {"start": position(9999, 0), "end": position(9999, 5)}, "text": "tree Extra { wave clamped_leaf }\n"}
        ]}),
    );
    let diagnostics = client.diagnostics(URI);
    assert!(
        diagnostics.iter().any(|d| d["message"]
            .as_str()
            .is_some_and(|m| m.contains("`clamped_leaf`"))),
        "the change was not applied: {diagnostics:#?}"
    );
    // Formatting a source that does not parse is refused, not mangled.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 3}, "contentChanges": [{"text": "tree {"}]}),
    );
    assert_eq!(client.diagnostics(URI)[0]["code"], "E0001");
    let refused = client.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": URI}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    assert_eq!(refused["error"]["code"], -32803);
    // After all that it still answers, and a second initialize is refused.
    let again = client.request("initialize", json!({"capabilities": {}}));
    assert_eq!(again["error"]["code"], -32600);
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
    let late = client.request("textDocument/hover", at(URI, 0, 0));
    assert_eq!(late["error"]["code"], -32600);
    client.notify("exit", Value::Null);
    assert_eq!(client.finish().code(), Some(0));
}

#[test]
fn diagnostics_carry_related_information_and_help() {
    let mut client = Client::initialized();
    let source = "leaves L { condition a condition a }\ntree T { a }\n";
    open(&mut client, URI, source);
    let diagnostics = client.diagnostics(URI);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:#?}");
    let duplicate = &diagnostics[0];
    assert_eq!(duplicate["code"], "E0103");
    assert_eq!(duplicate["range"], range_of(source, "a", 2));
    let related = duplicate["relatedInformation"].as_array().unwrap();
    assert_eq!(related.len(), 1);
    assert_eq!(related[0]["location"]["uri"], URI);
    assert_eq!(related[0]["location"]["range"], range_of(source, "a", 1));
    assert_eq!(related[0]["message"], "first declared here");
    let message = duplicate["message"].as_str().unwrap();
    assert!(
        message.contains("\nhelp: remove one of the declarations"),
        "{message}"
    );
    // Closing the document clears what the editor shows for it.
    client.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": URI}}),
    );
    assert_eq!(client.diagnostics(URI), Vec::<Value>::new());
    let closed = client.request("textDocument/hover", at(URI, 0, 0));
    assert_eq!(closed["error"]["code"], -32803);
}

#[test]
fn tree_parameters_hover_definition_references_rename() {
    let source = "leaves L { action go(p: Place) }\n// 🦀\ntree GoTo(place: Place) { retry(2) go(place) }\ntree Main { sequence { GoTo(Place::Home) GoTo(Place::Dock) } }\n";
    let mut client = Client::initialized();
    open(&mut client, URI, source);
    assert_eq!(client.diagnostics(URI), Vec::<Value>::new());
    let hover = client.call("textDocument/hover", at_word(source, "place", 1));
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(
        text.contains("place: Place") && text.contains("tree GoTo(place: Place)"),
        "{text}"
    );
    let hover = client.call("textDocument/hover", at_word(source, "GoTo", 1));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("Used 2 times"),
        "{hover}"
    );
    let definition = client.call("textDocument/definition", at_word(source, "place", 1));
    assert_eq!(definition["range"], range_of(source, "place", 0));
    let mut params = at_word(source, "place", 0);
    params["context"] = json!({"includeDeclaration": false});
    let uses = client.call("textDocument/references", params);
    assert_eq!(uses[0]["range"], range_of(source, "place", 1));
    assert_eq!(uses.as_array().unwrap().len(), 1);
    let mut params = at_word(source, "place", 1);
    params["newName"] = json!("target");
    let edit = client.call("textDocument/rename", params);
    let renamed = apply_edits(source, edit["changes"][URI].as_array().unwrap());
    assert!(
        renamed.contains("tree GoTo(target: Place) { retry(2) go(target) }"),
        "{renamed}"
    );
    assert_eq!(renamed.matches("Place::Home").count(), 1);
    let mut params = at_word(source, "GoTo", 0);
    params["newName"] = json!("Visit");
    let edit = client.call("textDocument/rename", params);
    let renamed = apply_edits(source, edit["changes"][URI].as_array().unwrap());
    assert_eq!(renamed, source.replace("GoTo", "Visit"));
}

#[test]
fn range_formatting_lays_out_the_items_the_range_touches() {
    let source =
        "// é🦀\ntree   A { sequence { a b } }\ntree B {fallback{a /* é🦀 */ b}}\ntree   C { a }\n";
    let mut client = Client::initialized();
    open(&mut client, URI, source);
    client.diagnostics(URI);
    let format = |client: &mut Client, start: (u32, u32), end: (u32, u32)| {
        client.request(
            "textDocument/rangeFormatting",
            json!({"textDocument": {"uri": URI},
                   "range": {"start": position(start.0, start.1), "end": position(end.0, end.1)},
                   "options": {"tabSize": 4, "insertSpaces": true}}),
        )
    };
    // The line of `B`, selected whole as editors do: `B` alone changes.
    let line = find(source, "tree B", 0, 0);
    let response = format(&mut client, line, (line.0 + 1, 0));
    let formatted = apply_edits(source, response["result"].as_array().unwrap());
    assert_eq!(
        formatted,
        source.replace(
            "tree B {fallback{a /* é🦀 */ b}}",
            "tree B {\n    fallback {\n        a /* é🦀 */\n        b\n    }\n}"
        ),
        "{response}"
    );
    // A cursor in `A`, with the range given end first: `A` alone.
    let cursor = find(source, "sequence", 0, 2);
    let response = format(&mut client, (cursor.0, cursor.1 + 3), cursor);
    let formatted = apply_edits(source, response["result"].as_array().unwrap());
    assert!(
        formatted.starts_with("// é🦀\ntree A {\n    sequence {\n"),
        "{formatted}"
    );
    assert!(formatted.ends_with("tree B {fallback{a /* é🦀 */ b}}\ntree   C { a }\n"));
    // A broken item in the range is refused; the others can still be formatted.
    let broken = source.replace("a /*", "a ( /*");
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"text": broken}]}),
    );
    client.diagnostics(URI);
    let response = format(&mut client, line, (line.0 + 1, 0));
    assert_eq!(response["error"]["code"], -32803, "{response}");
    let response = format(
        &mut client,
        find(&broken, "C {", 0, 0),
        find(&broken, "C {", 0, 0),
    );
    let formatted = apply_edits(&broken, response["result"].as_array().unwrap());
    assert!(formatted.ends_with("tree C {\n    a\n}\n"), "{formatted}");
}

#[test]
fn exit_without_shutdown_and_end_of_input_exit_1() {
    let mut client = Client::initialized();
    client.notify("exit", Value::Null);
    assert_eq!(client.finish().code(), Some(1));
    let client = Client::initialized();
    assert_eq!(client.finish().code(), Some(1));
}

/// A source of about `bytes` bytes: one leaves block and many small trees.
fn big_source(bytes: usize) -> String {
    let mut source = String::from("leaves Big {\n");
    for i in 0..50 {
        source.push_str(&format!("    condition c{i}\n    action a{i}(x: u32)\n"));
    }
    source.push_str("}\n");
    let mut n = 0;
    while source.len() < bytes {
        source.push_str(&format!(
            "\n// Tree {n}: é🦀\ntree T{n} {{\n    sequence {{\n"
        ));
        for i in 0..10 {
            let j = (n + i) % 50;
            source.push_str(&format!("        fallback {{ c{j} a{j}({i}) }}\n"));
        }
        source.push_str("    }\n}\n");
        n += 1;
    }
    source
}

/// A change per keystroke on a 1 MB document: every change applied, the diagnostics
/// published for the final text, and no message left unanswered.
#[test]
fn a_change_per_keystroke_on_a_megabyte() {
    let source = big_source(1 << 20);
    let mut client = Client::initialized();
    open(&mut client, URI, &source);
    assert_eq!(client.diagnostics(URI), Vec::<Value>::new());
    // Type `nope ` into the first tree, one character per change, as fast as the
    // pipe takes them, then ask for a hover.
    let (line, character) = find(&source, "fallback { c", 0, 11);
    let typed = "nope ";
    for (i, c) in typed.chars().enumerate() {
        let at_char = position(line, character + i as u32);
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": 2 + i}, "contentChanges": [
                {"range": {"start": at_char, "end": at_char}, "text": c.to_string()}
            ]}),
        );
    }
    // `c0` now stands after the typed text: the hover must see every change.
    let hover = client.call("textDocument/hover", at(URI, line, character + 6));
    assert_eq!(
        hover["range"]["start"],
        position(line, character + 5),
        "{hover}"
    );
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("condition c0"),
        "{hover}"
    );
    let mut text = source.clone();
    let offset = source.find("fallback { c").unwrap() + 11;
    text.insert_str(offset, typed);
    // Diagnostics come for some of the texts in between (`n`, `no`, ... are unknown
    // names too), and at last for the whole word.
    let (l, c) = utf16(&text, offset);
    let whole_word = json!({"start": position(l, c), "end": position(l, c + 4)});
    let last = loop {
        let diagnostics = client.diagnostics(URI);
        if diagnostics.len() == 1 && diagnostics[0]["range"] == whole_word {
            break diagnostics;
        }
    };
    assert_eq!(last[0]["code"], "E0101");
    let references = client.call(
        "textDocument/references",
        json!({"textDocument": {"uri": URI}, "position": position(l, c + 1), "context": {"includeDeclaration": true}}),
    );
    assert_eq!(references.as_array().unwrap().len(), 1);
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
}

/// The time from a `didChange` to its diagnostics on a 1 MB document, next to the
/// time `bt_dsl::compile` takes for the same text in this process. Run with
/// `cargo test --release -p bt-dsl --test lsp -- --ignored --nocapture`; the numbers
/// are in tests/BENCHMARKS.md.
#[test]
#[ignore = "a measurement: run it in release mode"]
fn diagnostics_latency_on_a_megabyte() {
    let source = big_source(1 << 20);
    let mut client = Client::initialized();
    open(&mut client, URI, &source);
    client.diagnostics(URI);
    let (line, character) = find(&source, "fallback { c", 0, 11);
    let mut latencies = Vec::new();
    let mut compiles = Vec::new();
    let mut text = source.clone();
    let offset = source.find("fallback { c").unwrap() + 11;
    for round in 0..31 {
        // Alternately type and delete one character, so the text stays the same size.
        let (edit, range_end) = if round % 2 == 0 {
            ("x", position(line, character))
        } else {
            ("", position(line, character + 1))
        };
        let started = Instant::now();
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": 2 + round}, "contentChanges": [
                {"range": {"start": position(line, character), "end": range_end}, "text": edit}
            ]}),
        );
        client.diagnostics(URI);
        latencies.push(started.elapsed());
        if round % 2 == 0 {
            text.insert(offset, 'x');
        } else {
            text.remove(offset);
        }
        let started = Instant::now();
        let compiled = bt_dsl::compile(&text);
        compiles.push(started.elapsed());
        assert_eq!(compiled.diagnostics.len(), usize::from(round % 2 == 0));
    }
    // Requests on the same megabyte: the first after a change analyses the text, the
    // next ones reuse that.
    let mut requests = Vec::new();
    for (method, params) in [
        ("textDocument/hover", at(URI, line, character + 1)),
        ("textDocument/definition", at(URI, line, character + 1)),
        ("textDocument/completion", at(URI, line, character)),
    ] {
        // A change first: the diagnostics of the new version are published from its
        // analysis, which the first request then finds made.
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": 100}, "contentChanges": [
                {"range": {"start": position(0, 0), "end": position(0, 0)}, "text": ""}
            ]}),
        );
        client.diagnostics(URI);
        let mut times = Vec::new();
        for _ in 0..5 {
            let started = Instant::now();
            client.call(method, params.clone());
            times.push(started.elapsed());
        }
        let first = times.remove(0);
        times.sort();
        requests.push((method, first, times[2]));
    }
    latencies.sort();
    compiles.sort();
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    let median = |v: &[Duration]| v[v.len() / 2];
    println!(
        "1 MB ({} bytes, {} lines): diagnostics after a change: median {:.1} ms (min {:.1}, max {:.1}); compile in process: median {:.1} ms; ratio {:.2}",
        source.len(),
        source.lines().count(),
        ms(median(&latencies)),
        ms(latencies[0]),
        ms(latencies[latencies.len() - 1]),
        ms(median(&compiles)),
        ms(median(&latencies)) / ms(median(&compiles)),
    );
    for (method, first, again) in requests {
        println!(
            "1 MB: {method}: first after a change {:.1} ms, again (median of 4) {:.2} ms",
            ms(first),
            ms(again)
        );
    }
}

/// A malformed input: what it is, its bytes, and the error code and id of its answer,
/// or `None` when it must get none.
type Case = (&'static str, Vec<u8>, Option<(i64, Value)>);

/// The frame of one body, with its `Content-Length`.
fn framed(body: &[u8]) -> Vec<u8> {
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    frame.extend_from_slice(body);
    frame
}

/// Sends `input`, then a hover on a file never opened with the id `probe`, and returns
/// what the server answered before the probe. The server reads one message at a time,
/// so an answer to `input` comes before the probe's; the probe's own answer, which
/// `probe_code` must be, shows the server alive and still reading its input in step.
fn answers_to(client: &mut Client, input: &[u8], probe: i64, probe_code: i64) -> Vec<Value> {
    client.send_raw(input);
    let body = json!({"jsonrpc": "2.0", "id": probe, "method": "textDocument/hover",
        "params": at("file:///never/opened.bt", 0, 0)});
    client.send_body(&body.to_string());
    let answer = client.response(&json!(probe));
    assert_eq!(answer["error"]["code"], probe_code, "{answer}");
    client
        .take_unread()
        .into_iter()
        .filter(|m| m.get("method").is_none())
        .collect()
}

/// Asserts the one answer `input` gets: an error with `code` and `id`, or nothing.
fn assert_answer(
    client: &mut Client,
    what: &str,
    input: &[u8],
    expected: Option<(i64, Value)>,
    probe: i64,
    probe_code: i64,
) {
    let answers = answers_to(client, input, probe, probe_code);
    match expected {
        Some((code, id)) => {
            assert_eq!(answers.len(), 1, "{what}: {answers:#?}");
            assert_eq!(answers[0]["error"]["code"], code, "{what}: {}", answers[0]);
            assert_eq!(answers[0]["id"], id, "{what}: {}", answers[0]);
            assert!(
                answers[0]["error"]["message"]
                    .as_str()
                    .is_some_and(|m| !m.is_empty()),
                "{what}: an error says what is wrong: {}",
                answers[0]
            );
        }
        None => assert!(answers.is_empty(), "{what}: answered {answers:#?}"),
    }
}

#[test]
fn every_kind_of_malformed_message_gets_its_answer_and_the_server_lives_on() {
    const NOT_OPEN: i64 = -32803;
    let mut probe = 1000;
    let mut next = || {
        probe += 1;
        probe
    };

    // Before initialize: requests are refused with -32002, notifications dropped, and
    // broken input is still a parse error.
    let mut client = Client::start();
    let before: [Case; 4] = [
        (
            "a notification before initialize",
            framed(br#"{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": "file:///early.bt", "languageId": "bt", "version": 1, "text": "tree {"}}}"#),
            None,
        ),
        (
            "shutdown before initialize",
            framed(br#"{"jsonrpc": "2.0", "id": 1, "method": "shutdown"}"#),
            Some((-32002, json!(1))),
        ),
        (
            "an unknown method before initialize",
            framed(br#"{"jsonrpc": "2.0", "id": "x", "method": "no/such/method"}"#),
            Some((-32002, json!("x"))),
        ),
        (
            "broken JSON before initialize",
            framed(b"{\"jsonrpc\""),
            Some((-32700, Value::Null)),
        ),
    ];
    for (what, input, expected) in before {
        assert_answer(&mut client, what, &input, expected, next(), -32002);
    }
    let init = client.request("initialize", json!({"capabilities": {}}));
    assert!(init.get("result").is_some(), "{init}");
    client.notify("initialized", json!({}));
    // The early didOpen was dropped: the file is not open.
    let early = client.request("textDocument/hover", at("file:///early.bt", 0, 0));
    assert_eq!(early["error"]["code"], NOT_OPEN, "{early}");

    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    let running: Vec<Case> = vec![
        // Framing.
        (
            "a body that is not UTF-8",
            framed(b"\xff\xfe\x00\x01"),
            Some((-32700, Value::Null)),
        ),
        ("a zero length", framed(b""), Some((-32700, Value::Null))),
        (
            "a length that is not a number",
            b"Content-Length: abc\r\n\r\n".to_vec(),
            Some((-32700, Value::Null)),
        ),
        (
            "a negative length",
            b"Content-Length: -5\r\n\r\n".to_vec(),
            Some((-32700, Value::Null)),
        ),
        (
            "a length past u64",
            b"Content-Length: 99999999999999999999\r\n\r\n".to_vec(),
            Some((-32700, Value::Null)),
        ),
        (
            "a header without a colon",
            b"Content-Length 5\r\n\r\n".to_vec(),
            Some((-32700, Value::Null)),
        ),
        // JSON that does not parse.
        (
            "trailing characters",
            framed(br#"{"jsonrpc": "2.0", "id": 40, "method": "shutdown"} xx"#),
            Some((-32700, Value::Null)),
        ),
        (
            "nesting past serde_json's limit",
            framed(deep.as_bytes()),
            Some((-32700, Value::Null)),
        ),
        (
            "an id past f64",
            framed(br#"{"jsonrpc": "2.0", "id": 1e400, "method": "shutdown"}"#),
            Some((-32700, Value::Null)),
        ),
        // JSON that is not a message.
        ("a string", framed(br#""hello""#), Some((-32600, Value::Null))),
        ("a number", framed(b"42"), Some((-32600, Value::Null))),
        ("null", framed(b"null"), Some((-32600, Value::Null))),
        ("an empty object", framed(b"{}"), Some((-32600, Value::Null))),
        // LSP has no batches: a batch is refused whole and nothing in it runs (the
        // shutdown and the exit here would end the session).
        ("an empty batch", framed(b"[]"), Some((-32600, Value::Null))),
        (
            "a batch holding shutdown",
            framed(br#"[{"jsonrpc": "2.0", "id": 41, "method": "shutdown"}]"#),
            Some((-32600, Value::Null)),
        ),
        (
            "a batch holding exit",
            framed(br#"[{"jsonrpc": "2.0", "method": "exit"}]"#),
            Some((-32600, Value::Null)),
        ),
        (
            "a method that is not a string",
            framed(br#"{"jsonrpc": "2.0", "id": 42, "method": 5}"#),
            Some((-32600, json!(42))),
        ),
        // Unknown methods.
        (
            "an unknown $/ request",
            framed(br#"{"jsonrpc": "2.0", "id": 43, "method": "$/no/such/request"}"#),
            Some((-32601, json!(43))),
        ),
        (
            "a $/cancelRequest of an id never sent",
            framed(br#"{"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": 999}}"#),
            None,
        ),
        // Parameters of the wrong shape: answered for a request, dropped for a
        // notification (which has nobody to answer).
        (
            "hover with a number for params",
            framed(br#"{"jsonrpc": "2.0", "id": 44, "method": "textDocument/hover", "params": 5}"#),
            Some((-32602, json!(44))),
        ),
        (
            "hover without params",
            framed(br#"{"jsonrpc": "2.0", "id": 45, "method": "textDocument/hover"}"#),
            Some((-32602, json!(45))),
        ),
        (
            "hover with an array for params",
            framed(br#"{"jsonrpc": "2.0", "id": 46, "method": "textDocument/hover", "params": [1, 2]}"#),
            Some((-32602, json!(46))),
        ),
        (
            "hover at a line that is a string",
            framed(br#"{"jsonrpc": "2.0", "id": 47, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///a.bt"}, "position": {"line": "x", "character": 0}}}"#),
            Some((-32602, json!(47))),
        ),
        (
            "hover at a negative line",
            framed(br#"{"jsonrpc": "2.0", "id": 48, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///a.bt"}, "position": {"line": -1, "character": 0}}}"#),
            Some((-32602, json!(48))),
        ),
        (
            "hover in a document whose uri is a number",
            framed(br#"{"jsonrpc": "2.0", "id": 49, "method": "textDocument/hover", "params": {"textDocument": {"uri": 5}, "position": {"line": 0, "character": 0}}}"#),
            Some((-32602, json!(49))),
        ),
        (
            "didOpen without a document",
            framed(br#"{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"x": 1}}"#),
            None,
        ),
        (
            "didChange with a number for params",
            framed(br#"{"jsonrpc": "2.0", "method": "textDocument/didChange", "params": 5}"#),
            None,
        ),
        // Responses the server never asked for are dropped.
        (
            "a result for no request",
            framed(br#"{"jsonrpc": "2.0", "id": 99, "result": null}"#),
            None,
        ),
        (
            "an error for no request",
            framed(br#"{"jsonrpc": "2.0", "id": 98, "error": {"code": 1, "message": "x"}}"#),
            None,
        ),
    ];
    for (what, input, expected) in running {
        assert_answer(&mut client, what, &input, expected, next(), NOT_OPEN);
    }

    // After shutdown only exit is expected: requests are invalid, notifications are
    // dropped, broken input is still a parse error.
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
    let after: [Case; 4] = [
        (
            "a second shutdown",
            framed(br#"{"jsonrpc": "2.0", "id": 60, "method": "shutdown"}"#),
            Some((-32600, json!(60))),
        ),
        (
            "initialize after shutdown",
            framed(br#"{"jsonrpc": "2.0", "id": 61, "method": "initialize", "params": {"capabilities": {}}}"#),
            Some((-32600, json!(61))),
        ),
        (
            "a notification after shutdown",
            framed(br#"{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": "file:///late.bt", "languageId": "bt", "version": 1, "text": "tree {"}}}"#),
            None,
        ),
        (
            "broken JSON after shutdown",
            framed(b"{"),
            Some((-32700, Value::Null)),
        ),
    ];
    for (what, input, expected) in after {
        assert_answer(&mut client, what, &input, expected, next(), -32600);
    }
    client.notify("exit", Value::Null);
    assert_eq!(client.finish().code(), Some(0));
}

#[test]
fn input_cut_short_at_end_of_input_ends_the_server_with_exit_1() {
    // A length larger than the body, a header without its blank line, and bytes
    // without any header, each followed by the end of input: nothing more can come,
    // so the server ends as at an end of input without exit, neither waiting for the
    // rest nor answering the piece.
    for (what, tail) in [
        (
            "a length larger than the body",
            &b"Content-Length: 100\r\n\r\n{\"jsonrpc\": "[..],
        ),
        ("a header without its blank line", b"Content-Length: 10\r\n"),
        ("bytes without a header", b"garbage"),
    ] {
        let mut client = Client::initialized();
        client.send_raw(tail);
        assert_eq!(client.finish().code(), Some(1), "{what}");
    }
}
