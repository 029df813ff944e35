//! Imports through the server: two files on disk and one open document importing them,
//! then the imported file opened and edited in the editor.

use std::path::PathBuf;

use serde_json::{Value, json};

use super::client::{Client, at};
use super::{apply_edits, open, range_of};

const LEAVES: &str = "leaves Robot {\n    /// Whether it is there.\n    condition at(p: u8)\n    action go(p: u8) ensures at(p)\n    condition busy\n}\n";
const NAV: &str = "import \"leaves.bt\"\n\ntree GoTo(p: u8) {\n    fallback { at(p) go(p) }\n}\n";
const MAIN: &str = "import \"nav.bt\"\nimport \"leaves.bt\"\n\ntree Main {\n    sequence { busy GoTo(1) GoTo(2) }\n}\n";

/// A directory of its own under the temporary directory, removed when dropped.
struct Dir(PathBuf);

impl Dir {
    fn new(test: &str) -> Dir {
        let dir = std::env::temp_dir().join(format!("btc-lsp-{test}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Dir(dir)
    }

    fn write(&self, name: &str, text: &str) {
        std::fs::write(self.0.join(name), text).unwrap();
    }

    fn uri(&self, name: &str) -> String {
        format!("file://{}", self.0.join(name).display())
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn at_word(uri: &str, text: &str, needle: &str, nth: usize) -> Value {
    let (line, character) = super::find(text, needle, nth, 1);
    at(uri, line, character)
}

#[test]
fn imports_are_read_relative_to_the_document_and_open_documents_win() {
    let dir = Dir::new("imports");
    dir.write("leaves.bt", LEAVES);
    dir.write("nav.bt", NAV);
    let (main, nav, leaves) = (dir.uri("main.bt"), dir.uri("nav.bt"), dir.uri("leaves.bt"));
    let mut client = Client::initialized();
    open(&mut client, &main, MAIN);
    assert_eq!(client.diagnostics(&main), Vec::<Value>::new());

    // Definition of a tree and of a leaf declared in the imported files.
    let definition = client.call("textDocument/definition", at_word(&main, MAIN, "GoTo", 0));
    assert_eq!(definition["uri"], nav.as_str());
    assert_eq!(definition["range"], range_of(NAV, "GoTo", 0));
    let definition = client.call("textDocument/definition", at_word(&main, MAIN, "busy", 0));
    assert_eq!(definition["uri"], leaves.as_str());
    assert_eq!(definition["range"], range_of(LEAVES, "busy", 0));
    // Definition on an import's path: the file.
    let definition = client.call("textDocument/definition", at_word(&main, MAIN, "\"nav", 0));
    assert_eq!(definition["uri"], nav.as_str());
    assert_eq!(
        definition["range"],
        json!({"start": {"line": 0, "character": 0}, "end": {"line": 0, "character": 0}})
    );
    // References of `GoTo`: its uses here and its declaration in `nav.bt`.
    let mut params = at_word(&main, MAIN, "GoTo", 1);
    params["context"] = json!({"includeDeclaration": true});
    let references = client.call("textDocument/references", params);
    let places: Vec<(&str, &Value)> = references
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["uri"].as_str().unwrap(), &r["range"]))
        .collect();
    let expected = [
        (main.as_str(), range_of(MAIN, "GoTo", 0)),
        (main.as_str(), range_of(MAIN, "GoTo", 1)),
        (nav.as_str(), range_of(NAV, "GoTo", 0)),
    ];
    let expected: Vec<(&str, &Value)> = expected.iter().map(|(u, r)| (*u, r)).collect();
    assert_eq!(places, expected);
    // Hover on a leaf of the imported leaves block: its doc comment from that file.
    let hover = client.call("textDocument/hover", at_word(&main, MAIN, "busy", 0));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("condition busy"),
        "{hover}"
    );

    // Rename across the files: one edit per document, each applied to its text.
    let mut params = at_word(&main, MAIN, "GoTo", 0);
    params["newName"] = json!("Visit");
    let edit = client.call("textDocument/rename", params.clone());
    let changes = edit["changes"].as_object().unwrap();
    assert_eq!(changes.len(), 2, "{edit}");
    let renamed_main = apply_edits(MAIN, changes[&main].as_array().unwrap());
    let renamed_nav = apply_edits(NAV, changes[&nav].as_array().unwrap());
    assert_eq!(renamed_main, MAIN.replace("GoTo", "Visit"));
    assert_eq!(renamed_nav, NAV.replace("GoTo", "Visit"));
    // A name taken in an imported file, or a Rust keyword, is refused.
    for refused in ["at", "loop"] {
        params["newName"] = json!(refused);
        let response = client.request("textDocument/rename", params.clone());
        assert_eq!(response["error"]["code"], -32803, "{refused}: {response}");
    }

    // The imported file opened in the editor, with a text not saved: it wins over the
    // disk, and the document importing it is analysed again.
    let edited = NAV.replace("go(p)", "gone(p)");
    open(&mut client, &nav, &edited);
    let own = client.diagnostics(&nav);
    assert_eq!(own.len(), 1, "{own:#?}");
    assert_eq!(own[0]["code"], "E0101");
    assert_eq!(own[0]["range"], range_of(&edited, "gone", 0));
    let in_main = client.diagnostics(&main);
    assert_eq!(in_main.len(), 1, "{in_main:#?}");
    // Shown at the import that reads the file, with the place in it as related
    // information.
    assert_eq!(in_main[0]["code"], "E0101");
    assert_eq!(in_main[0]["range"], range_of(MAIN, "\"nav.bt\"", 0));
    let message = in_main[0]["message"].as_str().unwrap();
    assert!(
        message.starts_with("in `") && message.contains("`gone`"),
        "{message}"
    );
    let related = &in_main[0]["relatedInformation"][0]["location"];
    assert_eq!(related["uri"], nav.as_str());
    assert_eq!(related["range"], range_of(&edited, "gone", 0));
    // Definition now finds `GoTo` in the editor's text of `nav.bt`.
    let definition = client.call("textDocument/definition", at_word(&main, MAIN, "GoTo", 0));
    assert_eq!(definition["range"], range_of(&edited, "GoTo", 0));

    // A change to the imported document fixes both (alone, `nav.bt` leaves `busy`
    // unused, as `btc check nav.bt` says).
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": nav, "version": 2}, "contentChanges": [{"text": NAV}]}),
    );
    let mut fixed = [false, false];
    while fixed != [true, true] {
        let message = client.wait(|m| m["method"] == "textDocument/publishDiagnostics");
        let which = usize::from(message["params"]["uri"] == main.as_str());
        let diagnostics = message["params"]["diagnostics"].as_array().unwrap();
        fixed[which] = diagnostics.iter().all(|d| d["code"] == "W0201");
    }

    // A missing import is an error at the import.
    let broken = MAIN.replace("nav.bt", "gone.bt");
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": main, "version": 2}, "contentChanges": [{"text": broken}]}),
    );
    let diagnostics = client.diagnostics(&main);
    let codes: Vec<&str> = diagnostics
        .iter()
        .map(|d| d["code"].as_str().unwrap())
        .collect();
    assert!(codes.contains(&"E0151"), "{diagnostics:#?}");
    assert_eq!(diagnostics[0]["range"], range_of(&broken, "\"gone.bt\"", 0));
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
}

/// An import of the server's own input, of a device or of a directory is an error, not
/// a read that hangs the server or takes its messages.
#[test]
fn imports_of_what_is_not_a_file_are_errors() {
    let dir = Dir::new("devices");
    let main = dir.uri("devices.bt");
    let source =
        "import \"/dev/stdin\"\nimport \"/dev/zero\"\nimport \".\"\ntree A { sequence { } }\n";
    let mut client = Client::initialized();
    open(&mut client, &main, source);
    let diagnostics = client.diagnostics(&main);
    let missing: Vec<&Value> = diagnostics
        .iter()
        .filter(|d| d["code"] == "E0151")
        .collect();
    assert_eq!(missing.len(), 3, "{diagnostics:#?}");
    assert_eq!(missing[0]["range"], range_of(source, "\"/dev/stdin\"", 0));
    let hover = client.call("textDocument/hover", at_word(&main, source, "sequence", 0));
    assert!(
        hover["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("sequence")
    );
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
}

/// References and rename from the file that declares a name reach the open documents
/// that import it, directly or not, and the files they read.
#[test]
fn references_and_rename_reach_the_open_documents_importing_the_file() {
    let dir = Dir::new("importers");
    dir.write("leaves.bt", LEAVES);
    dir.write("nav.bt", NAV);
    let (main, nav, leaves) = (dir.uri("main.bt"), dir.uri("nav.bt"), dir.uri("leaves.bt"));
    let mut client = Client::initialized();
    open(&mut client, &main, MAIN);
    open(&mut client, &leaves, LEAVES);
    client.diagnostics(&main);
    client.diagnostics(&leaves);
    // From the declaration of `at` in `leaves.bt`: its use in `nav.bt`, read by the
    // open `main.bt` only, and in the effects of `go`.
    let mut params = at_word(&leaves, LEAVES, "at(", 0);
    params["context"] = json!({"includeDeclaration": false});
    let references = client.call("textDocument/references", params);
    let mut places: Vec<(String, Value)> = references
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["uri"].as_str().unwrap().to_owned(), r["range"].clone()))
        .collect();
    places.sort_by_key(|(uri, range)| (uri.clone(), range.to_string()));
    assert_eq!(
        places,
        [
            (leaves.clone(), range_of(LEAVES, "at", 1)),
            (nav.clone(), range_of(NAV, "at", 0)),
        ]
    );
    // Renaming `busy` in `leaves.bt` renames its use in `main.bt` too, once.
    let mut params = at_word(&leaves, LEAVES, "busy", 0);
    params["newName"] = json!("occupied");
    let edit = client.call("textDocument/rename", params.clone());
    let changes = edit["changes"].as_object().unwrap();
    assert_eq!(
        apply_edits(LEAVES, changes[&leaves].as_array().unwrap()),
        LEAVES.replace("busy", "occupied")
    );
    assert_eq!(
        apply_edits(MAIN, changes[&main].as_array().unwrap()),
        MAIN.replace("busy", "occupied")
    );
    // A name only `main.bt` declares clashes there, so the rename is refused.
    params["newName"] = json!("Main");
    let refused = client.request("textDocument/rename", params);
    assert_eq!(refused["error"]["code"], -32803, "{refused}");
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
}

/// Two open documents import a file that another program then changes on disk (its
/// declarations swapped). A rename from one of them after an edit there must rename
/// the same name in the other, and edit the file as it now is: each document's copy is
/// read again, not the new offsets applied to an old copy.
#[test]
fn a_file_changed_on_disk_is_read_again_before_a_rename_across_documents() {
    const BEFORE: &str = "leaves Robot {\n    condition go\n    condition ok\n}\n";
    const AFTER: &str = "leaves Robot {\n    condition ok\n    condition go\n}\n";
    const A: &str = "import \"leaves.bt\"\n\ntree A {\n    sequence { ok go }\n}\n";
    const B: &str = "import \"leaves.bt\"\n\ntree B {\n    fallback { go ok }\n}\n";
    let dir = Dir::new("changed");
    dir.write("leaves.bt", BEFORE);
    let (a, b, leaves) = (dir.uri("a.bt"), dir.uri("b.bt"), dir.uri("leaves.bt"));
    let mut client = Client::initialized();
    open(&mut client, &a, A);
    open(&mut client, &b, B);
    assert_eq!(client.diagnostics(&a), Vec::<Value>::new());
    assert_eq!(client.diagnostics(&b), Vec::<Value>::new());

    dir.write("leaves.bt", AFTER);
    let edited = A.replace("{ ok go }", "{ ok go } ");
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": a, "version": 2}, "contentChanges": [{"text": edited}]}),
    );
    client.diagnostics(&a);
    let rename = |client: &mut Client, name: &str| {
        let mut params = at_word(&a, &edited, "ok", 0);
        params["newName"] = json!(name);
        client.call("textDocument/rename", params)
    };
    let edit = rename(&mut client, "fine");
    let changes = edit["changes"].as_object().unwrap();
    assert_eq!(
        apply_edits(B, changes[&b].as_array().unwrap()),
        B.replace("ok", "fine"),
        "{edit}"
    );
    assert_eq!(
        apply_edits(&edited, changes[&a].as_array().unwrap()),
        edited.replace("ok", "fine")
    );
    assert_eq!(
        apply_edits(AFTER, changes[&leaves].as_array().unwrap()),
        AFTER.replace("ok", "fine")
    );

    // Changed again, with no edit in either document since: the rename still edits
    // the file as it is on disk now.
    let again = format!("// moved down a line\n{AFTER}");
    dir.write("leaves.bt", &again);
    let edit = rename(&mut client, "fine");
    let changes = edit["changes"].as_object().unwrap();
    assert_eq!(
        apply_edits(&again, changes[&leaves].as_array().unwrap()),
        again.replace("ok", "fine"),
        "{edit}"
    );
    assert_eq!(
        apply_edits(B, changes[&b].as_array().unwrap()),
        B.replace("ok", "fine")
    );
    assert_eq!(client.call("shutdown", Value::Null), Value::Null);
}
