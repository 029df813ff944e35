//! `btc lsp`: a language server over stdio.
//!
//! Everything the server knows comes from `bt_dsl::ide`, pure functions of a source
//! and a byte offset; this module only speaks the protocol: it reads JSON-RPC messages,
//! keeps the open documents, maps LSP positions (UTF-16 code units, as LSP requires) to
//! byte offsets and back ([`text`]), and answers. Each document's analysis is made once
//! per version, by the first request or publication that needs it, and again when a
//! file it read from the disk reads differently there (looked at before every request
//! and publication, since the editor does not say).
//!
//! A `file://` document is analysed with the files it imports, relative to its path,
//! as `btc` compiles it: an imported file that is open is read from the editor, the
//! others from the disk ([`files`]). Answers about a name declared in an imported file
//! point into that file; a diagnostic in an imported file is shown at the import that
//! reads it, with the place in that file as related information. A change to a
//! document makes the analyses of the documents importing it stale.
//!
//! Robustness: a message that is not JSON, or JSON that is not a request, a response or
//! a notification, is answered with the JSON-RPC error for it (id `null` when it has
//! none, or one that is not a string or an integer) and reading goes on. Every request gets a result or an error: unknown methods
//! `MethodNotFound`, bad parameters `InvalidParams`, documents that are not open
//! `RequestFailed`. Positions past the end of a line or of the document are clamped to
//! it, as LSP asks. Diagnostics are published once the queue of incoming messages is
//! empty, for the latest text only, so a change per keystroke does not queue one
//! analysis per keystroke.

// `lsp_types::Uri` keeps parsed parts in cells, which never change its hash or
// equality; lsp-types itself keys `WorkspaceEdit::changes` by it.
#![allow(clippy::mutable_key_type)]

mod files;
mod text;

use std::cell::{OnceCell, RefCell};
use std::collections::{HashMap, HashSet};
use std::io::{self, BufRead, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;
use std::sync::mpsc;

use bt_dsl::ast::Span;
use bt_dsl::ide;
use bt_dsl::sources::{FileSystem, Reader as _, normalize};
use lsp_server::{ErrorCode, Message, Notification};
use lsp_types as lsp;
use serde_json::Value;

use files::{DiskRead, Workspace, path_of, uri_of};
use text::Text;

/// The arguments of `btc lsp`.
#[derive(Debug, clap::Args)]
pub struct LspArgs {
    /// Accepted for editors that pass it; stdio is the only transport.
    #[arg(long)]
    pub stdio: bool,
}

/// A message body larger than this is skipped and answered with an error: the largest
/// source the server reads is far smaller, and reading it would only exhaust memory.
const MAX_MESSAGE: usize = 256 << 20;

/// Runs the server on stdin and stdout until `exit` or the end of the input: 0 after a
/// `shutdown` request, 1 otherwise (as LSP specifies).
pub fn main(_args: LspArgs) -> ExitCode {
    let (sender, receiver) = mpsc::channel();
    std::thread::spawn(move || read_messages(io::stdin().lock(), &sender));
    let mut server = Server {
        out: io::stdout().lock(),
        state: State::Starting,
        snippets: false,
        documents: HashMap::new(),
        stale: HashSet::new(),
    };
    ExitCode::from(server.run(&receiver))
}

/// What the reader thread hands the server.
enum Incoming {
    /// A request, with its id as the client wrote it, to be answered with that id.
    Request {
        id: Value,
        method: String,
        params: Value,
    },
    Notification(Notification),
    /// A response: the server sends no requests, so none is waited for.
    Response,
    /// Something that is not a message: the error to answer it with.
    Malformed {
        id: Value,
        code: ErrorCode,
        message: String,
    },
}

/// Reads framed messages until the input ends or the server stops listening.
fn read_messages(mut input: impl BufRead, sender: &mpsc::Sender<Incoming>) {
    loop {
        let incoming = match read_frame(&mut input) {
            Ok(Some(Ok(body))) => decode(&body),
            Ok(Some(Err(message))) => Incoming::Malformed {
                id: Value::Null,
                code: ErrorCode::ParseError,
                message,
            },
            Ok(None) | Err(_) => return,
        };
        if sender.send(incoming).is_err() {
            return;
        }
    }
}

/// One `Content-Length` framed body; `Ok(None)` at the end of the input, the inner
/// error when the frame is broken but the stream can go on.
fn read_frame(input: &mut impl BufRead) -> io::Result<Option<Result<Vec<u8>, String>>> {
    let mut length: Option<Result<usize, String>> = None;
    let mut line = Vec::new();
    loop {
        line.clear();
        // A header line is short; one without an end is not a header.
        let read = input.by_ref().take(4096).read_until(b'\n', &mut line)?;
        if read == 0 {
            return Ok(None);
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            break;
        }
        if let Some((name, value)) = text.split_once(':')
            && name.trim().eq_ignore_ascii_case("content-length")
        {
            length = Some(
                value
                    .trim()
                    .parse()
                    .map_err(|_| format!("bad Content-Length `{}`", value.trim())),
            );
        }
    }
    let length = match length {
        Some(Ok(length)) => length,
        Some(Err(message)) => return Ok(Some(Err(message))),
        None => return Ok(Some(Err("a message without Content-Length".to_owned()))),
    };
    if length > MAX_MESSAGE {
        io::copy(&mut input.by_ref().take(length as u64), &mut io::sink())?;
        return Ok(Some(Err(format!(
            "a message of {length} bytes, more than the {MAX_MESSAGE} read"
        ))));
    }
    let mut body = vec![0; length];
    input.read_exact(&mut body)?;
    Ok(Some(Ok(body)))
}

/// A body as a message, or the JSON-RPC error it deserves.
///
/// Read here rather than by `lsp_server::Message`, which takes an object with a method
/// and an id it cannot hold (`1.5`, `{}`, `null`, or an integer beyond `i32`) for a
/// notification, so such a request would get no answer at all.
fn decode(body: &[u8]) -> Incoming {
    let value: Value = match serde_json::from_slice(body) {
        Ok(value) => value,
        Err(error) => {
            return Incoming::Malformed {
                id: Value::Null,
                code: ErrorCode::ParseError,
                message: format!("not JSON: {error}"),
            };
        }
    };
    let invalid = |id: Option<&Value>, message: String| Incoming::Malformed {
        id: id.filter(|id| valid_id(id)).cloned().unwrap_or(Value::Null),
        code: ErrorCode::InvalidRequest,
        message,
    };
    let Value::Object(mut object) = value else {
        return invalid(
            None,
            "not a JSON-RPC request, response or notification: not an object".to_owned(),
        );
    };
    let id = object.remove("id");
    match object.remove("method") {
        Some(Value::String(method)) => {
            let params = object.remove("params").unwrap_or(Value::Null);
            match id {
                None => Incoming::Notification(Notification { method, params }),
                Some(id) if valid_id(&id) => Incoming::Request { id, method, params },
                Some(id) => invalid(
                    None,
                    format!(
                        "`{id}` is not a request id: an id is a string or an integer \
                         (from -2^63 to 2^64 - 1)"
                    ),
                ),
            }
        }
        Some(method) => invalid(
            id.as_ref(),
            format!("the method `{method}` is not a string"),
        ),
        None if object.contains_key("result") || object.contains_key("error") => Incoming::Response,
        None => invalid(
            id.as_ref(),
            "not a JSON-RPC request, response or notification: it has no method".to_owned(),
        ),
    }
}

/// Whether `id` can identify a request: a string or an integer. JSON-RPC also allows
/// `null` and fractions but advises against both, and an answer with id `null` is how
/// it reports a request it could not read, so neither is taken; an integer is taken
/// as far as it can be echoed exactly, beyond LSP's `i32`, so a client that counts
/// past it still gets answers.
fn valid_id(id: &Value) -> bool {
    match id {
        Value::String(_) => true,
        Value::Number(number) => number.is_i64() || number.is_u64(),
        _ => false,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    /// Before `initialize`.
    Starting,
    Running,
    /// After `shutdown`: only `exit` is expected.
    ShutDown,
}

/// An open document: its text, its path when it is a file, and its analysis, made by
/// the first request after a change and kept for the next ones.
struct Document {
    text: Text,
    /// The path of a `file://` document, which its imports are relative to.
    path: Option<PathBuf>,
    analysis: OnceCell<Analyzed>,
}

/// An analysis and the files it read from the disk, with what each read gave.
struct Analyzed {
    analysis: ide::Analysis,
    disk: Vec<DiskRead>,
}

impl Document {
    fn new(uri: &lsp::Uri, text: Text) -> Document {
        Document {
            text,
            path: path_of(uri),
            analysis: OnceCell::new(),
        }
    }

    /// The byte offset of an LSP position, clamped to its line and to the text.
    fn offset(&self, position: lsp::Position) -> usize {
        self.text.offset(position)
    }

    fn range(&self, span: &Span) -> lsp::Range {
        self.text.range(span)
    }

    /// The analysis of this version, with the imports read from `documents` (the open
    /// ones) or the disk.
    fn analysis(&self, documents: &HashMap<lsp::Uri, Document>) -> &ide::Analysis {
        let analyzed = self.analysis.get_or_init(|| match &self.path {
            Some(path) => {
                let mut reader = Workspace {
                    open: documents
                        .values()
                        .filter_map(|d| Some((d.path.clone()?, d.text.text.as_str())))
                        .collect(),
                    disk: Vec::new(),
                };
                let name = path.display().to_string();
                let analysis = ide::Analysis::file(&name, path, &self.text.text, &mut reader);
                Analyzed {
                    analysis,
                    disk: reader.disk,
                }
            }
            None => Analyzed {
                analysis: ide::Analysis::new(&self.text.text),
                disk: Vec::new(),
            },
        });
        &analyzed.analysis
    }

    /// Whether the last analysis read the file at `path` (normalised).
    fn imports(&self, path: &PathBuf) -> bool {
        self.analysis.get().is_some_and(|analyzed| {
            analyzed.analysis.sources().files[1..]
                .iter()
                .any(|file| normalize(&file.path) == *path)
        })
    }

    /// Whether a file the last analysis read from the disk reads differently now;
    /// `now` keeps each path's read, for the other documents.
    fn disk_changed(&self, now: &mut HashMap<PathBuf, Result<String, String>>) -> bool {
        self.analysis.get().is_some_and(|analyzed| {
            analyzed.disk.iter().any(|(path, then)| {
                now.entry(path.clone())
                    .or_insert_with(|| FileSystem.read(path))
                    != then
            })
        })
    }
}

/// An imported file's URI and line starts.
type ImportedFile = (lsp::Uri, Rc<Text>);

/// The spans of a document's analysis as LSP locations: the file each is in (the
/// document, or a file it imports) and its range there.
struct Locator<'a> {
    uri: &'a lsp::Uri,
    doc: &'a Document,
    analysis: &'a ide::Analysis,
    documents: &'a HashMap<lsp::Uri, Document>,
    /// The imported files' URIs and line starts, made when first needed.
    files: RefCell<HashMap<usize, Option<ImportedFile>>>,
}

impl<'a> Locator<'a> {
    fn new(
        uri: &'a lsp::Uri,
        doc: &'a Document,
        documents: &'a HashMap<lsp::Uri, Document>,
    ) -> Locator<'a> {
        Locator {
            uri,
            doc,
            analysis: doc.analysis(documents),
            documents,
            files: RefCell::new(HashMap::new()),
        }
    }

    /// Where `span` (an offset into the analysis' `Sources::text`) is.
    fn location(&self, span: &Span) -> lsp::Location {
        let sources = self.analysis.sources();
        let file = sources.file_at(span.start);
        if file == 0 {
            return lsp::Location::new(self.uri.clone(), self.doc.range(span));
        }
        let range = sources.files[file].range.clone();
        let local = |offset: usize| offset.clamp(range.start, range.end) - range.start;
        let local = local(span.start)..local(span.end);
        match self.file(file) {
            Some((uri, text)) => lsp::Location::new(uri, text.range(&local)),
            // A file without a URI: the import in the document that reads it.
            None => lsp::Location::new(self.uri.clone(), self.doc.range(&sources.root_span(span))),
        }
    }

    /// The URI and text of imported file `file`: an open document's own URI when it
    /// is open, so that the editor knows it.
    fn file(&self, file: usize) -> Option<ImportedFile> {
        let mut files = self.files.borrow_mut();
        files
            .entry(file)
            .or_insert_with(|| {
                let sources = self.analysis.sources();
                let path = normalize(&sources.files[file].path);
                let uri = self
                    .documents
                    .iter()
                    .find(|(_, d)| d.path.as_ref() == Some(&path))
                    .map(|(uri, _)| uri.clone())
                    .or_else(|| uri_of(&path))?;
                let text = Text::new(sources.file_text(file).to_owned());
                Some((uri, Rc::new(text)))
            })
            .clone()
    }

    /// A diagnostic as LSP has it: secondary labels as related information, the help
    /// line after the message (every editor shows the message; not every one shows
    /// related information). One in an imported file is shown at the import that reads
    /// it, with its place in that file first among the related information.
    fn diagnostic(&self, d: &bt_dsl::Diagnostic) -> lsp::Diagnostic {
        let severity = match d.severity() {
            bt_dsl::Severity::Error => lsp::DiagnosticSeverity::ERROR,
            bt_dsl::Severity::Warning => lsp::DiagnosticSeverity::WARNING,
        };
        let sources = self.analysis.sources();
        let span = d.span();
        let file = sources.file_at(span.start);
        let mut message = d.message.clone();
        let primary = d.labels.first().filter(|l| !l.message.is_empty());
        if let Some(primary) = primary {
            message.push_str(&format!(" ({})", primary.message));
        }
        let mut related = Vec::new();
        let range = if file == 0 {
            self.doc.range(&span)
        } else {
            message = format!("in `{}`: {message}", sources.files[file].name);
            related.push(lsp::DiagnosticRelatedInformation {
                location: self.location(&span),
                message: primary.map_or(d.message.clone(), |l| l.message.clone()),
            });
            self.doc.range(&sources.root_span(&span))
        };
        if let Some(help) = &d.help {
            message.push_str(&format!("\nhelp: {help}"));
        }
        related.extend(
            d.labels
                .iter()
                .skip(1)
                .map(|label| lsp::DiagnosticRelatedInformation {
                    location: self.location(&label.span),
                    message: label.message.clone(),
                }),
        );
        lsp::Diagnostic {
            range,
            severity: Some(severity),
            code: Some(lsp::NumberOrString::String(d.code.as_str().to_owned())),
            source: Some("btc".to_owned()),
            message,
            related_information: (!related.is_empty()).then_some(related),
            ..lsp::Diagnostic::default()
        }
    }
}

struct Server<W: Write> {
    out: W,
    state: State,
    /// Whether the client takes snippets in completions.
    snippets: bool,
    documents: HashMap<lsp::Uri, Document>,
    /// Documents whose diagnostics are out of date.
    stale: HashSet<lsp::Uri>,
}

/// What a request handler says went wrong.
type Failure = (ErrorCode, String);

impl<W: Write> Server<W> {
    /// Serves until `exit`; the exit code.
    fn run(&mut self, receiver: &mpsc::Receiver<Incoming>) -> u8 {
        while let Ok(first) = receiver.recv() {
            let mut next = Some(first);
            while let Some(incoming) = next {
                if let Some(code) = self.handle(incoming) {
                    return code;
                }
                next = receiver.try_recv().ok();
            }
            self.refresh();
            self.publish_stale();
        }
        // The input ended without `exit`.
        u8::from(self.state != State::ShutDown)
    }

    /// Handles one message; the exit code when it is `exit`.
    fn handle(&mut self, incoming: Incoming) -> Option<u8> {
        match incoming {
            Incoming::Malformed { id, code, message } => self.send_value(serde_json::json!({
                "jsonrpc": "2.0",
                "id": id,
                "error": { "code": code as i32, "message": message },
            })),
            Incoming::Request { id, method, params } => {
                self.refresh();
                let response = match self.request(&method, params) {
                    Ok(result) => {
                        serde_json::json!({ "jsonrpc": "2.0", "id": id, "result": result })
                    }
                    Err((code, message)) => serde_json::json!({
                        "jsonrpc": "2.0",
                        "id": id,
                        "error": { "code": code as i32, "message": message },
                    }),
                };
                self.send_value(response);
            }
            Incoming::Notification(notification) => {
                if notification.method == "exit" {
                    return Some(u8::from(self.state != State::ShutDown));
                }
                if self.state == State::Running {
                    self.notification(notification);
                }
            }
            Incoming::Response => {}
        }
        None
    }

    fn request(&mut self, method: &str, raw: Value) -> Result<Value, Failure> {
        match (self.state, method) {
            (State::Starting, "initialize") => {
                let params: lsp::InitializeParams = params(raw)?;
                self.snippets = params
                    .capabilities
                    .text_document
                    .and_then(|t| t.completion)
                    .and_then(|c| c.completion_item)
                    .and_then(|i| i.snippet_support)
                    .unwrap_or(false);
                self.state = State::Running;
                Ok(to_value(initialize_result()))
            }
            (State::Starting, _) => Err((
                ErrorCode::ServerNotInitialized,
                "the first request must be `initialize`".to_owned(),
            )),
            (State::ShutDown, _) => Err((
                ErrorCode::InvalidRequest,
                "the server is shut down: only `exit` is expected".to_owned(),
            )),
            (State::Running, "initialize") => Err((
                ErrorCode::InvalidRequest,
                "the server is already initialized".to_owned(),
            )),
            (State::Running, "shutdown") => {
                self.state = State::ShutDown;
                Ok(Value::Null)
            }
            (State::Running, method) => self.query(method, raw),
        }
    }

    /// The requests about a document.
    fn query(&self, method: &str, raw: Value) -> Result<Value, Failure> {
        match method {
            "textDocument/hover" => {
                let p: lsp::HoverParams = params(raw)?;
                let (at, offset) = self.at(&p.text_document_position_params)?;
                Ok(to_value(at.analysis.hover(offset).map(|hover| {
                    lsp::Hover {
                        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                            kind: lsp::MarkupKind::Markdown,
                            value: hover.markdown,
                        }),
                        range: Some(at.location(&hover.span).range),
                    }
                })))
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams = params(raw)?;
                let (at, offset) = self.at(&p.text_document_position_params)?;
                Ok(to_value(at.analysis.definition(offset).map(|span| {
                    lsp::GotoDefinitionResponse::Scalar(at.location(&span))
                })))
            }
            "textDocument/references" => {
                let p: lsp::ReferenceParams = params(raw)?;
                let (at, offset) = self.at(&p.text_document_position)?;
                let mut locations = Vec::new();
                let mut seen = HashSet::new();
                for (view, offset) in self.views(at, offset) {
                    let spans = view
                        .analysis
                        .references(offset, p.context.include_declaration);
                    for location in spans.iter().map(|s| view.location(s)) {
                        if seen.insert(key(&location.uri, &location.range)) {
                            locations.push(location);
                        }
                    }
                }
                Ok(to_value(locations))
            }
            "textDocument/prepareRename" => {
                let p: lsp::TextDocumentPositionParams = params(raw)?;
                let (at, offset) = self.at(&p)?;
                Ok(to_value(at.analysis.rename_target(offset).map(|span| {
                    lsp::PrepareRenameResponse::Range(at.location(&span).range)
                })))
            }
            "textDocument/rename" => {
                let p: lsp::RenameParams = params(raw)?;
                let (at, offset) = self.at(&p.text_document_position)?;
                let mut changes: HashMap<lsp::Uri, Vec<lsp::TextEdit>> = HashMap::new();
                let mut seen = HashSet::new();
                // Refused when the new name breaks any of the documents.
                for (view, offset) in self.views(at, offset) {
                    let edits = view
                        .analysis
                        .rename(offset, &p.new_name)
                        .map_err(|error| (ErrorCode::RequestFailed, error.to_string()))?;
                    for edit in &edits {
                        let location = view.location(&edit.span);
                        if seen.insert(key(&location.uri, &location.range)) {
                            changes
                                .entry(location.uri)
                                .or_default()
                                .push(lsp::TextEdit::new(location.range, edit.text.clone()));
                        }
                    }
                }
                Ok(to_value(lsp::WorkspaceEdit::new(changes)))
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams = params(raw)?;
                let at = self.locator(&p.text_document.uri)?;
                let symbols: Vec<lsp::DocumentSymbol> = at
                    .analysis
                    .symbols()
                    .iter()
                    .map(|s| document_symbol(at.doc, s))
                    .collect();
                Ok(to_value(lsp::DocumentSymbolResponse::Nested(symbols)))
            }
            "textDocument/formatting" => {
                let p: lsp::DocumentFormattingParams = params(raw)?;
                let doc = self.document(&p.text_document.uri)?;
                match ide::formatting(&doc.text.text) {
                    Ok(edit) => Ok(to_value(
                        edit.iter().map(|e| text_edit(doc, e)).collect::<Vec<_>>(),
                    )),
                    Err(errors) => Err(unformattable(&errors)),
                }
            }
            "textDocument/rangeFormatting" => {
                let p: lsp::DocumentRangeFormattingParams = params(raw)?;
                let doc = self.document(&p.text_document.uri)?;
                let range = doc.offset(p.range.start)..doc.offset(p.range.end);
                // A range given end first is the same range.
                let range = range.start.min(range.end)..range.start.max(range.end);
                match ide::range_formatting(&doc.text.text, range) {
                    Ok(edit) => Ok(to_value(
                        edit.iter().map(|e| text_edit(doc, e)).collect::<Vec<_>>(),
                    )),
                    Err(errors) => Err(unformattable(&errors)),
                }
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = params(raw)?;
                let (at, offset) = self.at(&p.text_document_position)?;
                let items: Vec<lsp::CompletionItem> = at
                    .analysis
                    .completions(offset)
                    .into_iter()
                    .map(|c| self.completion_item(c))
                    .collect();
                Ok(to_value(lsp::CompletionResponse::Array(items)))
            }
            _ => Err((
                ErrorCode::MethodNotFound,
                format!("`{method}` is not a method of this server"),
            )),
        }
    }

    fn notification(&mut self, notification: Notification) {
        // A notification cannot be answered, so one with bad parameters is dropped.
        match notification.method.as_str() {
            "textDocument/didOpen" => {
                if let Ok(p) = params::<lsp::DidOpenTextDocumentParams>(notification.params) {
                    let uri = p.text_document.uri;
                    let doc = Document::new(&uri, Text::new(p.text_document.text));
                    self.documents.insert(uri.clone(), doc);
                    self.stale.insert(uri.clone());
                    self.invalidate(&uri, true);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = params::<lsp::DidChangeTextDocumentParams>(notification.params) {
                    let uri = p.text_document.uri;
                    if let Some(doc) = self.documents.get_mut(&uri) {
                        let mut text = std::mem::replace(&mut doc.text, Text::new(String::new()));
                        for change in p.content_changes {
                            text = text.apply(change);
                        }
                        *doc = Document::new(&uri, text);
                        self.stale.insert(uri.clone());
                        self.invalidate(&uri, false);
                    }
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = params::<lsp::DidCloseTextDocumentParams>(notification.params) {
                    let uri = p.text_document.uri;
                    // The documents importing it read it from the disk from now on.
                    self.invalidate(&uri, true);
                    self.documents.remove(&uri);
                    self.stale.remove(&uri);
                    // Clear what the editor still shows for it.
                    self.publish(uri, Vec::new());
                }
            }
            _ => {}
        }
    }

    /// Makes stale the analyses of the other documents that read the document at
    /// `uri`; when it is opened or closed (`appeared`), of every document that imports
    /// anything, since one whose import could not be read may read it now.
    fn invalidate(&mut self, uri: &lsp::Uri, appeared: bool) {
        let path = self.documents.get(uri).and_then(|d| d.path.clone());
        for (other, doc) in &mut self.documents {
            if other == uri {
                continue;
            }
            let reads = path.as_ref().is_some_and(|path| doc.imports(path));
            if reads || (appeared && doc.text.text.contains("import")) {
                doc.analysis.take();
                self.stale.insert(other.clone());
            }
        }
    }

    /// Drops the analyses that read a file from the disk that reads differently now,
    /// and makes their diagnostics stale. The editor tells of changes to open
    /// documents only, so before every request and every publication the files read
    /// from the disk are read again: an answer never mixes a file's new text with
    /// offsets into its old copy (a rename across documents would edit the wrong
    /// names), and the documents importing a file saved by another program show its
    /// new diagnostics.
    fn refresh(&mut self) {
        let mut now = HashMap::new();
        for (uri, doc) in &mut self.documents {
            if doc.disk_changed(&mut now) {
                doc.analysis.take();
                self.stale.insert(uri.clone());
            }
        }
    }

    fn publish_stale(&mut self) {
        let mut stale: Vec<lsp::Uri> = self.stale.drain().collect();
        stale.sort();
        for uri in stale {
            let Ok(at) = self.locator(&uri) else {
                continue;
            };
            let diagnostics = at
                .analysis
                .diagnostics()
                .iter()
                .map(|d| at.diagnostic(d))
                .collect();
            self.publish(uri, diagnostics);
        }
    }

    fn publish(&mut self, uri: lsp::Uri, diagnostics: Vec<lsp::Diagnostic>) {
        let params = lsp::PublishDiagnosticsParams::new(uri, diagnostics, None);
        self.send(Notification::new("textDocument/publishDiagnostics".to_owned(), params).into());
    }

    fn document(&self, uri: &lsp::Uri) -> Result<&Document, Failure> {
        self.documents.get(uri).ok_or_else(|| {
            (
                ErrorCode::RequestFailed,
                format!("`{}` is not open", uri.as_str()),
            )
        })
    }

    /// The analysis of the document at `uri`, to answer with.
    fn locator<'a>(&'a self, uri: &'a lsp::Uri) -> Result<Locator<'a>, Failure> {
        let doc = self.document(uri)?;
        Ok(Locator::new(uri, doc, &self.documents))
    }

    /// The analyses that see the symbol at `offset` of `at`: `at`'s own, then those of
    /// the other open documents that read the file declaring it (a document importing
    /// the one being edited), each with the offset of that declaration in it. So that
    /// references and rename reach the documents that use a name, not only the ones it
    /// uses.
    fn views<'a>(&'a self, at: Locator<'a>, offset: usize) -> Vec<(Locator<'a>, usize)> {
        let declaration = at
            .analysis
            .rename_target(offset)
            .and_then(|_| at.analysis.definition(offset));
        let mut views = Vec::new();
        if let Some(declaration) = declaration {
            let sources = at.analysis.sources();
            let file = &sources.files[sources.file_at(declaration.start)];
            let path = normalize(&file.path);
            let local = declaration.start - file.range.start;
            let text = &sources.text[file.range.clone()];
            // A document that is not a file has no path another could import.
            if path.is_absolute() {
                let mut others: Vec<_> = self
                    .documents
                    .iter()
                    .filter(|(u, _)| *u != at.uri)
                    .collect();
                others.sort_by(|a, b| a.0.cmp(b.0));
                for (uri, doc) in others {
                    let view = Locator::new(uri, doc, &self.documents);
                    let files = &view.analysis.sources().files;
                    let Some(file) = files.iter().find(|f| normalize(&f.path) == path) else {
                        continue;
                    };
                    // Offsets into one copy of the file mean nothing in another: a view
                    // that read it differently is left out rather than edited blindly.
                    if view.analysis.sources().text[file.range.clone()] == *text {
                        let offset = file.range.start + local;
                        views.push((view, offset));
                    }
                }
            }
        }
        views.insert(0, (at, offset));
        views
    }

    fn at<'a>(
        &'a self,
        position: &'a lsp::TextDocumentPositionParams,
    ) -> Result<(Locator<'a>, usize), Failure> {
        let at = self.locator(&position.text_document.uri)?;
        let offset = at.doc.offset(position.position);
        Ok((at, offset))
    }

    fn completion_item(&self, completion: ide::Completion) -> lsp::CompletionItem {
        let kind = match completion.kind {
            ide::CompletionKind::Leaf(bt_dsl::ast::LeafKind::Condition) => {
                lsp::CompletionItemKind::FUNCTION
            }
            ide::CompletionKind::Leaf(bt_dsl::ast::LeafKind::Action) => {
                lsp::CompletionItemKind::METHOD
            }
            ide::CompletionKind::Tree => lsp::CompletionItemKind::STRUCT,
            ide::CompletionKind::Param => lsp::CompletionItemKind::VARIABLE,
            ide::CompletionKind::Keyword => lsp::CompletionItemKind::KEYWORD,
        };
        let (insert_text, format) = if self.snippets {
            (completion.snippet, lsp::InsertTextFormat::SNIPPET)
        } else {
            (completion.label.clone(), lsp::InsertTextFormat::PLAIN_TEXT)
        };
        lsp::CompletionItem {
            label: completion.label,
            kind: Some(kind),
            detail: Some(completion.detail),
            insert_text: Some(insert_text),
            insert_text_format: Some(format),
            ..lsp::CompletionItem::default()
        }
    }

    fn send(&mut self, message: Message) {
        // The client is gone when stdout fails; the input will end too.
        let _ = message.write(&mut self.out);
    }

    fn send_value(&mut self, value: Value) {
        let body = value.to_string();
        let _ = write!(self.out, "Content-Length: {}\r\n\r\n{body}", body.len());
        let _ = self.out.flush();
    }
}

fn initialize_result() -> lsp::InitializeResult {
    lsp::InitializeResult {
        capabilities: lsp::ServerCapabilities {
            position_encoding: Some(lsp::PositionEncodingKind::UTF16),
            text_document_sync: Some(lsp::TextDocumentSyncCapability::Kind(
                lsp::TextDocumentSyncKind::INCREMENTAL,
            )),
            hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
            definition_provider: Some(lsp::OneOf::Left(true)),
            references_provider: Some(lsp::OneOf::Left(true)),
            rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
                prepare_provider: Some(true),
                work_done_progress_options: lsp::WorkDoneProgressOptions::default(),
            })),
            document_symbol_provider: Some(lsp::OneOf::Left(true)),
            document_formatting_provider: Some(lsp::OneOf::Left(true)),
            document_range_formatting_provider: Some(lsp::OneOf::Left(true)),
            completion_provider: Some(lsp::CompletionOptions::default()),
            ..lsp::ServerCapabilities::default()
        },
        server_info: Some(lsp::ServerInfo {
            name: "btc".to_owned(),
            version: Some(env!("CARGO_PKG_VERSION").to_owned()),
        }),
    }
}

fn params<T: serde::de::DeserializeOwned>(raw: Value) -> Result<T, Failure> {
    serde_json::from_value(raw).map_err(|error| (ErrorCode::InvalidParams, error.to_string()))
}

fn to_value(value: impl serde::Serialize) -> Value {
    serde_json::to_value(value).expect("LSP types serialize")
}

/// A location as a key, to answer each place once.
fn key(uri: &lsp::Uri, range: &lsp::Range) -> (String, [u32; 4]) {
    let (start, end) = (range.start, range.end);
    (
        uri.as_str().to_owned(),
        [start.line, start.character, end.line, end.character],
    )
}

/// The refusal to format a source with syntax errors.
fn unformattable(errors: &[bt_dsl::Diagnostic]) -> Failure {
    (
        ErrorCode::RequestFailed,
        format!(
            "the text to format has syntax errors, so it is left as it is: {}",
            errors[0].message
        ),
    )
}

fn text_edit(doc: &Document, edit: &ide::Edit) -> lsp::TextEdit {
    lsp::TextEdit::new(doc.range(&edit.span), edit.text.clone())
}

#[allow(deprecated)] // `DocumentSymbol::deprecated` must be written, as `None`.
fn document_symbol(doc: &Document, symbol: &ide::Symbol) -> lsp::DocumentSymbol {
    let kind = match symbol.kind {
        ide::OutlineKind::Leaves => lsp::SymbolKind::INTERFACE,
        ide::OutlineKind::Condition => lsp::SymbolKind::FUNCTION,
        ide::OutlineKind::Action => lsp::SymbolKind::METHOD,
        ide::OutlineKind::Tree => lsp::SymbolKind::STRUCT,
    };
    lsp::DocumentSymbol {
        name: symbol.name.clone(),
        detail: Some(symbol.detail.clone()),
        kind,
        tags: None,
        deprecated: None,
        range: doc.range(&symbol.span),
        selection_range: doc.range(&symbol.selection),
        children: (!symbol.children.is_empty()).then(|| {
            symbol
                .children
                .iter()
                .map(|c| document_symbol(doc, c))
                .collect()
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_that_are_broken_do_not_stop_reading() {
        let input =
            "Content-Length: 2\r\n\r\n{}Content-Length: x\r\n\r\nContent-Length: 4\r\n\r\nnull";
        let mut reader = io::BufReader::new(input.as_bytes());
        assert_eq!(read_frame(&mut reader).unwrap(), Some(Ok(b"{}".to_vec())));
        assert!(matches!(read_frame(&mut reader).unwrap(), Some(Err(_))));
        assert_eq!(read_frame(&mut reader).unwrap(), Some(Ok(b"null".to_vec())));
        assert_eq!(read_frame(&mut reader).unwrap(), None);
    }
}
