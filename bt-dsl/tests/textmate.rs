//! The TextMate grammar `bt-dsl/editors/bt.tmLanguage.json`, run by the engine VS Code
//! runs it with (npm's `vscode-textmate` on `vscode-oniguruma`), on every example tree,
//! every fixture and a sample of every form: what it calls a comment is exactly what the
//! language's own scanner calls one, every keyword the parser reads gets a keyword
//! scope, and literals, paths and names get theirs.
//!
//! `.ci/run` installs Node.js and the two packages under `target/textmate/`. Without
//! `node` on `PATH` or without the packages, the tests that run the engine are skipped
//! with a line saying so, or fail under `BT_REQUIRE_ENGINES` ([`engine`]).

#[path = "support/engine.rs"]
mod engine;

use std::path::{Path, PathBuf};
use std::process::Command;

use bt_dsl::ast::{Arg, ArgKind, Item, Literal, Node, NodeKind, PropertyKind, Span, Use};
use serde_json::Value;

const VERSIONS: &str = "vscode-textmate@9.4.0 vscode-oniguruma@2.0.1";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A file as the grammar tokenized it: each token's bytes and scopes, innermost last.
struct Tokens {
    name: String,
    source: String,
    tokens: Vec<(Span, Vec<String>)>,
}

impl Tokens {
    /// The scopes of the token holding byte `at`; none for a line break.
    fn scopes(&self, at: usize) -> &[String] {
        let i = self.tokens.partition_point(|(span, _)| span.end <= at);
        match self.tokens.get(i) {
            Some((span, scopes)) if span.start <= at => scopes,
            _ => &[],
        }
    }

    fn has(&self, at: usize, prefix: &str) -> bool {
        self.scopes(at).iter().any(|s| s.starts_with(prefix))
    }

    /// Where byte `at` is, for messages.
    fn place(&self, at: usize) -> String {
        let line = self.source[..at].matches('\n').count() + 1;
        let start = self.source[..at].rfind('\n').map_or(0, |i| i + 1);
        let end = self.source[at..]
            .find('\n')
            .map_or(self.source.len(), |i| at + i);
        format!(
            "{}:{line}:{}: {:?} has {:?}",
            self.name,
            at - start + 1,
            &self.source[start..end],
            self.scopes(at)
        )
    }

    /// That every byte of `span` (but line breaks, which no token holds) has a scope
    /// beginning with `prefix`.
    fn expect(&self, span: &Span, prefix: &str) {
        let bytes = self.source.as_bytes();
        for at in span
            .clone()
            .filter(|&at| self.source.is_char_boundary(at) && !matches!(bytes[at], b'\n' | b'\r'))
        {
            assert!(
                self.has(at, prefix),
                "{prefix} expected at {}",
                self.place(at)
            );
        }
    }
}

/// Tokenizes `files` in one run of the engine; `None` when the engine is missing
/// (the test is then skipped, see [`engine::missing`]).
fn tokenize(files: &[PathBuf]) -> Option<Vec<Tokens>> {
    let modules = std::env::var_os("BT_TEXTMATE_MODULES").map_or_else(
        || root().join("target/textmate/node_modules"),
        PathBuf::from,
    );
    let install = format!("npm install --prefix target/textmate {VERSIONS}");
    let Some(node) = engine::on_path(&["node"]) else {
        engine::missing(
            "`node` is not on PATH",
            &format!("apt install nodejs npm, then {install}; or run .ci/run"),
        );
        return None;
    };
    if !(modules.join("vscode-textmate").is_dir() && modules.join("vscode-oniguruma").is_dir()) {
        engine::missing(
            &format!("the TextMate engine is not in {}", modules.display()),
            &format!("{install}, or run .ci/run"),
        );
        return None;
    }
    let output = Command::new(&node)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/textmate/tokenize.js"))
        .arg(&modules)
        .arg(root().join("bt-dsl/editors/bt.tmLanguage.json"))
        .args(files)
        .output()
        .unwrap_or_else(|error| panic!("cannot run {} ({error})", node.display()));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let out: Value = serde_json::from_slice(&output.stdout).expect("JSON");
    let tokens = files
        .iter()
        .map(|file| {
            let source = std::fs::read_to_string(file).unwrap();
            let lines = out[file.to_str().unwrap()].as_array().unwrap();
            let mut tokens = Vec::new();
            let mut line_start = 0;
            assert_eq!(
                lines.len(),
                source.split('\n').count(),
                "a line of tokens per line of {}",
                file.display()
            );
            for (line, text) in lines.iter().zip(source.split('\n')) {
                for token in line.as_array().unwrap() {
                    let unit = |i: usize| {
                        line_start + utf16_to_byte(text, token[i].as_u64().unwrap() as usize)
                    };
                    let scopes = token[2]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|s| s.as_str().unwrap().to_owned())
                        .collect();
                    tokens.push((unit(0)..unit(1), scopes));
                }
                line_start += text.len() + 1;
            }
            let name = file
                .strip_prefix(root())
                .unwrap_or(file)
                .display()
                .to_string();
            Tokens {
                name,
                source,
                tokens,
            }
        })
        .collect();
    Some(tokens)
}

fn utf16_to_byte(line: &str, units: usize) -> usize {
    let mut count = 0;
    for (i, c) in line.char_indices() {
        if count >= units {
            return i;
        }
        count += c.len_utf16();
    }
    line.len()
}

/// Every `.bt` file of the examples and the fixtures.
fn sample_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [
        "examples/trees",
        "tests/trees",
        "tests/benches/trees",
        "bt-dsl/tests/fixtures",
        "bt-dsl/tests/format",
        "bt-dsl/tests/textmate",
    ] {
        collect(&root().join(dir), &mut files);
    }
    files.sort();
    assert!(files.len() > 80, "{files:?}");
    files
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            collect(&path, files);
        } else if path.extension().is_some_and(|e| e == "bt") {
            files.push(path);
        }
    }
}

/// What is a comment for the grammar is a comment for the language's scanner, and the
/// other way round: no comment leaks into code, no code into a comment.
fn comments_match(file: &Tokens) {
    let mut real = vec![false; file.source.len()];
    for comment in bt_dsl::format::comments::comments(&file.source) {
        real[comment.span].fill(true);
    }
    for (at, byte) in file.source.bytes().enumerate() {
        if matches!(byte, b'\n' | b'\r') || !file.source.is_char_boundary(at) {
            continue;
        }
        assert_eq!(
            file.has(at, "comment"),
            real[at],
            "comment or not, at {}",
            file.place(at)
        );
    }
}

/// The keywords, literals and names of the items that parse, with the scope each must
/// have.
fn parsed_tokens_match(file: &Tokens) {
    let (parsed, _) = bt_dsl::parse::parse(&file.source, bt_dsl::MAX_DEPTH);
    for item in &parsed.items {
        match item {
            Item::Import(import) => {
                file.expect(&import.keyword, "keyword.");
                file.expect(&import.path_span, "string.quoted.double.path");
            }
            Item::Leaves(block) => {
                if let Some(vis) = &block.vis {
                    file.expect(&(vis.span.start..vis.span.start + 3), "keyword.");
                }
                file.expect(&block.keyword, "keyword.");
                file.expect(&block.name.span, "entity.name.type");
                for decl in &block.decls {
                    let word = match decl.kind {
                        bt_dsl::ast::LeafKind::Condition => "condition",
                        bt_dsl::ast::LeafKind::Action => "action",
                    };
                    file.expect(&(decl.span.start..decl.span.start + word.len()), "keyword.");
                    file.expect(&decl.name.span, "entity.name.function");
                    for param in &decl.params {
                        file.expect(&param.name.span, "variable.parameter");
                    }
                    literals(file, &decl.ensures);
                }
                for clock in &block.clocks {
                    file.expect(&(clock.span.start..clock.span.start + 5), "keyword.");
                }
            }
            Item::Tree(tree) => {
                if let Some(vis) = &tree.vis {
                    file.expect(&(vis.span.start..vis.span.start + 3), "keyword.");
                }
                file.expect(&tree.keyword, "keyword.");
                file.expect(&tree.name.span, "entity.name.type");
                for param in &tree.params {
                    file.expect(&param.name.span, "variable.parameter");
                }
                for node in &tree.body {
                    nodes(file, node);
                }
            }
            Item::Assert(assert) => {
                file.expect(&assert.keyword, "keyword.");
                for property in &assert.properties {
                    match &property.kind {
                        PropertyKind::Requires { leaf, conditions } => {
                            use_(file, leaf);
                            literals(file, conditions);
                        }
                        PropertyKind::Exclusive { uses } => {
                            uses.iter().for_each(|u| use_(file, u));
                        }
                        PropertyKind::Converges => file.expect(&property.span, "keyword."),
                    }
                }
            }
        }
    }
}

fn nodes(file: &Tokens, node: &Node) {
    match &node.kind {
        NodeKind::Control(control) => {
            // Any word before a block is read as a control node, to report it.
            if bt_dsl::names::RESERVED.contains(&control.keyword.name.as_str()) {
                file.expect(&control.keyword.span, "keyword.control");
                if let Some(star) = &control.star {
                    file.expect(star, "keyword.control");
                }
            }
            control
                .args
                .iter()
                .flat_map(|a| &a.items)
                .for_each(|a| arg(file, a));
            control.children.iter().for_each(|c| nodes(file, c));
        }
        NodeKind::Decorator(decorator) => {
            file.expect(&decorator.keyword, "keyword.control");
            for a in decorator.args.iter().flat_map(|a| &a.items) {
                arg(file, a);
            }
            if let Some(child) = &decorator.child {
                nodes(file, child);
            }
        }
        NodeKind::Use(u) => use_(file, u),
    }
}

fn literals(file: &Tokens, literals: &[Literal]) {
    literals.iter().for_each(|l| use_(file, &l.use_));
}

fn use_(file: &Tokens, u: &Use) {
    file.expect(&u.name.span, "entity.name.function");
    u.args
        .iter()
        .flat_map(|a| &a.items)
        .for_each(|a| arg(file, a));
}

/// The units of a duration literal (`250ms`), which the grammar reads as one.
const UNITS: [&str; 6] = ["ns", "us", "ms", "s", "min", "h"];

fn arg(file: &Tokens, arg: &Arg) {
    // A negative number's digits: the sign is an operator.
    let digits = arg.span.end - arg.text.trim_start_matches(['-', ' ']).len()..arg.span.end;
    match &arg.kind {
        ArgKind::Int { suffix, .. } | ArgKind::Float { suffix } => {
            let unit = suffix.as_deref().is_some_and(|s| UNITS.contains(&s));
            let scope = if unit {
                "constant.numeric.duration"
            } else {
                "constant.numeric"
            };
            file.expect(&digits, scope);
        }
        ArgKind::Str => file.expect(&arg.span, "string.quoted.double"),
        ArgKind::Char => file.expect(&arg.span, "string.quoted.single"),
        ArgKind::Bool(_) => file.expect(&arg.span, "constant.language.boolean"),
        ArgKind::Path => {
            if let Some(at) = arg.text.find("::").filter(|&at| at > 0) {
                let start = arg.span.start;
                file.expect(&(start..start + at), "entity.name.namespace");
            }
        }
    }
}

#[test]
fn every_example_and_fixture_is_tokenized_as_the_language_reads_it() {
    let files = sample_files();
    let Some(tokenized) = tokenize(&files) else {
        return;
    };
    for file in tokenized {
        comments_match(&file);
        parsed_tokens_match(&file);
    }
}

/// The words of the parser's keyword rules (`kw_x = @{ "x" ... }` and the decorators).
fn grammar_keywords() -> Vec<String> {
    let grammar = include_str!("../src/parse/grammar.pest");
    let mut words = Vec::new();
    for line in grammar.lines() {
        if line.starts_with("kw_")
            || line.starts_with("decorator_kw")
            || line.starts_with("bool_lit")
        {
            words.extend(line.split('"').skip(1).step_by(2).map(str::to_owned));
        }
    }
    words
}

#[test]
fn every_keyword_and_form_has_its_scope_in_the_sample() {
    let sample = root().join("bt-dsl/tests/textmate/sample.bt");
    let Some(mut tokenized) = tokenize(std::slice::from_ref(&sample)) else {
        return;
    };
    let file = tokenized.remove(0);
    let source = file.source.as_str();
    let mut words: Vec<String> = bt_dsl::names::RESERVED
        .iter()
        .map(|w| (*w).to_owned())
        .collect();
    words.extend(grammar_keywords());
    words.sort();
    words.dedup();
    assert!(words.len() > 25, "{words:?}");
    for word in &words {
        let scope = match word.as_str() {
            "true" | "false" => "constant.language.boolean",
            _ => "keyword.",
        };
        let whole = |at: usize| {
            let before = source[..at].chars().next_back();
            let after = source[at + word.len()..].chars().next();
            !before.is_some_and(|c| c == '_' || c.is_alphanumeric())
                && !after.is_some_and(|c| c == '_' || c.is_alphanumeric())
        };
        assert!(
            source
                .match_indices(word.as_str())
                .any(|(at, _)| whole(at) && file.has(at, scope)),
            "`{word}` never gets a {scope} scope in the sample (write it there, and give it one)"
        );
    }
    // Chosen tokens: (text, which occurrence, the part of it checked, the scope that
    // part must have).
    let expected = [
        (
            "//! A sample",
            0,
            "//! A sample",
            "comment.line.documentation",
        ),
        (
            "/// The robot",
            0,
            "/// The robot",
            "comment.line.documentation",
        ),
        ("still a comment", 0, "still a comment", "comment.block"),
        ("/** A doc", 0, "/** A doc", "comment.block.documentation"),
        (
            "\"nav/go.bt\"",
            0,
            "\"nav/go.bt\"",
            "string.quoted.double.path",
        ),
        ("crate", 0, "crate", "variable.language"),
        ("::robots", 0, "::", "punctuation.separator.namespace"),
        ("Robot", 0, "Robot", "entity.name.type.trait"),
        ("place:", 0, "place", "variable.parameter"),
        ("Place)", 0, "Place", "entity.name.type"),
        ("'static", 0, "'static", "storage.modifier.lifetime"),
        ("&mut", 0, "&", "keyword.operator.reference"),
        ("Vec<u8>", 0, "Vec", "entity.name.type"),
        ("4]", 0, "4", "constant.numeric.integer"),
        ("Nav", 0, "Nav", "entity.name.type"),
        ("!busy", 0, "!", "keyword.operator.logical"),
        // A leaf may be called `state`: only after parameters is it the keyword.
        ("state", 1, "state", "entity.name.function"),
        ("state", 2, "state", "keyword.other.state"),
        ("state T", 0, "state", "entity.name.function.call"),
        ("now", 0, "now", "entity.name.function"),
        ("Main", 0, "Main", "entity.name.type.struct"),
        ("* {", 0, "*", "keyword.control.memory"),
        ("2) {", 0, "2", "constant.numeric.integer"),
        ("Place::Dock", 0, "Place", "entity.name.namespace"),
        ("::Dock", 0, "::", "punctuation.separator.namespace"),
        ("-1.5e3", 0, "-", "keyword.operator.arithmetic"),
        ("1.5e3", 0, "1.5e3", "constant.numeric.float"),
        ("2min", 0, "2min", "constant.numeric.duration"),
        ("250ms", 0, "250ms", "constant.numeric.duration"),
        ("0x1F", 0, "0x1F", "constant.numeric.integer"),
        ("42u8", 0, "42u8", "constant.numeric.integer"),
        ("1_000", 0, "1_000", "constant.numeric.integer"),
        (
            "// not a comment /* nor this",
            0,
            "// not a comment /* nor this",
            "string.quoted.double",
        ),
        ("'\"'", 0, "'\"'", "string.quoted.single"),
        ("\\\"", 0, "\\\"", "constant.character.escape"),
        (
            "and a second line",
            0,
            "and a second line",
            "string.quoted.double",
        ),
        ("'\\''", 0, "'\\''", "string.quoted.single"),
        ("T(flag", 0, "T", "entity.name.type.struct"),
        ("go requires", 0, "go", "entity.name.function.call"),
    ];
    for (text, nth, checked, scope) in expected {
        assert!(text.starts_with(checked), "{text}");
        let (at, _) = source
            .match_indices(text)
            .nth(nth)
            .unwrap_or_else(|| panic!("`{text}` #{nth} in the sample"));
        file.expect(&(at..at + checked.len()), scope);
    }
}

/// `bt-dsl/editors/` is a VS Code extension as it stands: its manifest names the
/// grammar by its file and scope, and the comment tokens are the language's.
#[test]
fn the_editors_folder_is_an_extension_for_the_grammar() {
    let editors = root().join("bt-dsl/editors");
    let read = |name: &str| -> Value {
        serde_json::from_str(&std::fs::read_to_string(editors.join(name)).unwrap()).unwrap()
    };
    let manifest = read("package.json");
    let grammar = read("bt.tmLanguage.json");
    let contributed = &manifest["contributes"]["grammars"][0];
    assert_eq!(contributed["scopeName"], grammar["scopeName"]);
    assert_eq!(contributed["language"], "bt");
    let path = contributed["path"].as_str().unwrap();
    assert_eq!(read(path)["scopeName"], "source.bt");
    let language = &manifest["contributes"]["languages"][0];
    assert_eq!(language["id"], "bt");
    assert_eq!(language["extensions"], serde_json::json!([".bt"]));
    let configuration = read(language["configuration"].as_str().unwrap());
    assert_eq!(configuration["comments"]["lineComment"], "//");
    assert_eq!(
        configuration["comments"]["blockComment"],
        serde_json::json!(["/*", "*/"])
    );
}
