//! `btc lsp`: a language server over stdio.
//!
//! Everything the server knows comes from `bt_dsl::ide`, pure functions of a source
//! and a byte offset; this module only speaks the protocol: it reads JSON-RPC messages,
//! keeps the open documents, maps LSP positions (UTF-16 code units, as LSP requires) to
//! byte offsets and back, and answers. Each document's analysis is made once per
//! version, by the first request that needs it.
//!
//! Robustness: a message that is not JSON, or JSON that is not a request, a response or
//! a notification, is answered with the JSON-RPC error for it (id `null` when it has
//! none) and reading goes on. Every request gets a result or an error: unknown methods
//! `MethodNotFound`, bad parameters `InvalidParams`, documents that are not open
//! `RequestFailed`. Positions past the end of a line or of the document are clamped to
//! it, as LSP asks. Diagnostics are published once the queue of incoming messages is
//! empty, for the latest text only, so a change per keystroke does not queue one
//! analysis per keystroke.

use std::cell::OnceCell;
use std::collections::{HashMap, HashSet};
use std::io::{self, BufRead, Read, Write};
use std::process::ExitCode;
use std::sync::mpsc;

use bt_dsl::ast::Span;
use bt_dsl::ide;
use lsp_server::{ErrorCode, Message, Notification, Request, Response};
use lsp_types as lsp;
use serde_json::Value;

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
    Message(Message),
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
    match serde_json::from_value::<Message>(value.clone()) {
        Ok(message) => Incoming::Message(message),
        Err(error) => Incoming::Malformed {
            id: match value.get("id") {
                Some(id @ (Value::Number(_) | Value::String(_))) => id.clone(),
                _ => Value::Null,
            },
            code: ErrorCode::InvalidRequest,
            message: format!("not a JSON-RPC request, response or notification: {error}"),
        },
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

/// An open document: its text, where its lines begin, and its analysis, made by the
/// first request after a change and kept for the next ones.
struct Document {
    text: String,
    lines: Vec<usize>,
    analysis: OnceCell<ide::Analysis>,
}

impl Document {
    fn new(text: String) -> Document {
        let lines = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Document {
            text,
            lines,
            analysis: OnceCell::new(),
        }
    }

    fn analysis(&self) -> &ide::Analysis {
        self.analysis.get_or_init(|| ide::Analysis::new(&self.text))
    }

    /// The byte offset of an LSP position, clamped to its line and to the text.
    fn offset(&self, position: lsp::Position) -> usize {
        let Some(&start) = self.lines.get(position.line as usize) else {
            return self.text.len();
        };
        let end = self
            .lines
            .get(position.line as usize + 1)
            .map_or(self.text.len(), |&next| next - 1);
        let mut units = 0;
        for (i, c) in self.text[start..end].char_indices() {
            if units >= position.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        end
    }

    /// The LSP position of a byte offset (which the `ide` functions always put on a
    /// character boundary).
    fn position(&self, offset: usize) -> lsp::Position {
        let offset = offset.min(self.text.len());
        let line = self.lines.partition_point(|&start| start <= offset) - 1;
        let start = self.lines[line];
        let character: usize = self.text[start..offset].chars().map(char::len_utf16).sum();
        lsp::Position::new(line as u32, character as u32)
    }

    fn range(&self, span: &Span) -> lsp::Range {
        lsp::Range::new(self.position(span.start), self.position(span.end))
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
            Incoming::Message(Message::Request(request)) => {
                let id = request.id.clone();
                let response = match self.request(request) {
                    Ok(result) => Response::new_ok(id, result),
                    Err((code, message)) => Response::new_err(id, code as i32, message),
                };
                self.send(response.into());
            }
            Incoming::Message(Message::Notification(notification)) => {
                if notification.method == "exit" {
                    return Some(u8::from(self.state != State::ShutDown));
                }
                if self.state == State::Running {
                    self.notification(notification);
                }
            }
            // The server sends no requests, so there are no responses to wait for.
            Incoming::Message(Message::Response(_)) => {}
        }
        None
    }

    fn request(&mut self, request: Request) -> Result<Value, Failure> {
        match (self.state, request.method.as_str()) {
            (State::Starting, "initialize") => {
                let params: lsp::InitializeParams = params(request.params)?;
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
            (State::Running, method) => self.query(method, request.params),
        }
    }

    /// The requests about a document.
    fn query(&self, method: &str, raw: Value) -> Result<Value, Failure> {
        match method {
            "textDocument/hover" => {
                let p: lsp::HoverParams = params(raw)?;
                let (doc, offset) = self.at(&p.text_document_position_params)?;
                Ok(to_value(doc.analysis().hover(offset).map(|hover| {
                    lsp::Hover {
                        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                            kind: lsp::MarkupKind::Markdown,
                            value: hover.markdown,
                        }),
                        range: Some(doc.range(&hover.span)),
                    }
                })))
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams = params(raw)?;
                let position = &p.text_document_position_params;
                let (doc, offset) = self.at(position)?;
                let uri = &position.text_document.uri;
                Ok(to_value(doc.analysis().definition(offset).map(|span| {
                    lsp::GotoDefinitionResponse::Scalar(location(uri, doc, &span))
                })))
            }
            "textDocument/references" => {
                let p: lsp::ReferenceParams = params(raw)?;
                let (doc, offset) = self.at(&p.text_document_position)?;
                let uri = &p.text_document_position.text_document.uri;
                let spans = doc
                    .analysis()
                    .references(offset, p.context.include_declaration);
                let locations: Vec<lsp::Location> =
                    spans.iter().map(|s| location(uri, doc, s)).collect();
                Ok(to_value(locations))
            }
            "textDocument/prepareRename" => {
                let p: lsp::TextDocumentPositionParams = params(raw)?;
                let (doc, offset) = self.at(&p)?;
                Ok(to_value(doc.analysis().rename_target(offset).map(|span| {
                    lsp::PrepareRenameResponse::Range(doc.range(&span))
                })))
            }
            "textDocument/rename" => {
                let p: lsp::RenameParams = params(raw)?;
                let (doc, offset) = self.at(&p.text_document_position)?;
                let edits = doc
                    .analysis()
                    .rename(offset, &p.new_name)
                    .map_err(|error| (ErrorCode::RequestFailed, error.to_string()))?;
                let edits = edits.iter().map(|e| text_edit(doc, e)).collect();
                let uri = p.text_document_position.text_document.uri;
                Ok(to_value(lsp::WorkspaceEdit::new(HashMap::from([(
                    uri, edits,
                )]))))
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams = params(raw)?;
                let doc = self.document(&p.text_document.uri)?;
                let symbols: Vec<lsp::DocumentSymbol> = doc
                    .analysis()
                    .symbols()
                    .iter()
                    .map(|s| document_symbol(doc, s))
                    .collect();
                Ok(to_value(lsp::DocumentSymbolResponse::Nested(symbols)))
            }
            "textDocument/formatting" => {
                let p: lsp::DocumentFormattingParams = params(raw)?;
                let doc = self.document(&p.text_document.uri)?;
                match ide::formatting(&doc.text) {
                    Ok(edit) => Ok(to_value(
                        edit.iter().map(|e| text_edit(doc, e)).collect::<Vec<_>>(),
                    )),
                    Err(errors) => Err((
                        ErrorCode::RequestFailed,
                        format!(
                            "the document has syntax errors, so it is left as it is: {}",
                            errors[0].message
                        ),
                    )),
                }
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = params(raw)?;
                let (doc, offset) = self.at(&p.text_document_position)?;
                let items: Vec<lsp::CompletionItem> = doc
                    .analysis()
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
                    self.documents
                        .insert(uri.clone(), Document::new(p.text_document.text));
                    self.stale.insert(uri);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = params::<lsp::DidChangeTextDocumentParams>(notification.params) {
                    let uri = p.text_document.uri;
                    if let Some(doc) = self.documents.get_mut(&uri) {
                        for change in p.content_changes {
                            *doc = apply(doc, change);
                        }
                        self.stale.insert(uri);
                    }
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = params::<lsp::DidCloseTextDocumentParams>(notification.params) {
                    let uri = p.text_document.uri;
                    self.documents.remove(&uri);
                    self.stale.remove(&uri);
                    // Clear what the editor still shows for it.
                    self.publish(uri, Vec::new());
                }
            }
            _ => {}
        }
    }

    fn publish_stale(&mut self) {
        let mut stale: Vec<lsp::Uri> = self.stale.drain().collect();
        stale.sort();
        for uri in stale {
            let Some(doc) = self.documents.get(&uri) else {
                continue;
            };
            let diagnostics = ide::diagnostics(&doc.text)
                .iter()
                .map(|d| diagnostic(&uri, doc, d))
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

    fn at(
        &self,
        position: &lsp::TextDocumentPositionParams,
    ) -> Result<(&Document, usize), Failure> {
        let doc = self.document(&position.text_document.uri)?;
        Ok((doc, doc.offset(position.position)))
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

/// The document after one change: a replaced range, or the whole new text.
fn apply(doc: &Document, change: lsp::TextDocumentContentChangeEvent) -> Document {
    let Some(range) = change.range else {
        return Document::new(change.text);
    };
    let start = doc.offset(range.start);
    let end = doc.offset(range.end).max(start);
    let mut text = String::with_capacity(doc.text.len() + change.text.len());
    text.push_str(&doc.text[..start]);
    text.push_str(&change.text);
    text.push_str(&doc.text[end..]);
    Document::new(text)
}

fn location(uri: &lsp::Uri, doc: &Document, span: &Span) -> lsp::Location {
    lsp::Location::new(uri.clone(), doc.range(span))
}

fn text_edit(doc: &Document, edit: &ide::Edit) -> lsp::TextEdit {
    lsp::TextEdit::new(doc.range(&edit.span), edit.text.clone())
}

/// A diagnostic as LSP has it: secondary labels as related information, the help line
/// after the message (every editor shows the message; not every one shows related
/// information).
fn diagnostic(uri: &lsp::Uri, doc: &Document, d: &bt_dsl::Diagnostic) -> lsp::Diagnostic {
    let severity = match d.severity() {
        bt_dsl::Severity::Error => lsp::DiagnosticSeverity::ERROR,
        bt_dsl::Severity::Warning => lsp::DiagnosticSeverity::WARNING,
    };
    let mut message = d.message.clone();
    if let Some(primary) = d.labels.first().filter(|l| !l.message.is_empty()) {
        message.push_str(&format!(" ({})", primary.message));
    }
    if let Some(help) = &d.help {
        message.push_str(&format!("\nhelp: {help}"));
    }
    let related: Vec<lsp::DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .skip(1)
        .map(|label| lsp::DiagnosticRelatedInformation {
            location: location(uri, doc, &label.span),
            message: label.message.clone(),
        })
        .collect();
    lsp::Diagnostic {
        range: doc.range(&d.span()),
        severity: Some(severity),
        code: Some(lsp::NumberOrString::String(d.code.as_str().to_owned())),
        source: Some("btc".to_owned()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp::Diagnostic::default()
    }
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

    fn pos(line: u32, character: u32) -> lsp::Position {
        lsp::Position::new(line, character)
    }

    #[test]
    fn positions_count_utf16_units() {
        // `é` is one UTF-16 unit and two bytes; `🦀` two units and four bytes.
        let doc = Document::new("é🦀x\r\nab\n".to_owned());
        assert_eq!(doc.offset(pos(0, 0)), 0);
        assert_eq!(doc.offset(pos(0, 1)), 2);
        assert_eq!(doc.offset(pos(0, 3)), 6);
        assert_eq!(doc.offset(pos(0, 4)), 7);
        assert_eq!(doc.offset(pos(1, 1)), 10);
        for offset in [0, 2, 6, 7, 9, 10, 12] {
            assert_eq!(doc.offset(doc.position(offset)), offset, "{offset}");
        }
        assert_eq!(doc.position(12), pos(2, 0));
    }

    #[test]
    fn positions_out_of_range_are_clamped() {
        let doc = Document::new("ab\ncd".to_owned());
        assert_eq!(doc.offset(pos(0, 99)), 2, "the end of its line");
        assert_eq!(doc.offset(pos(9, 0)), 5, "the end of the text");
        // Inside a surrogate pair: the character it belongs to.
        let doc = Document::new("🦀a".to_owned());
        assert_eq!(doc.offset(pos(0, 1)), 4);
    }

    #[test]
    fn changes_apply_to_ranges() {
        let doc = Document::new("tree A {\n    é\n}\n".to_owned());
        let change = lsp::TextDocumentContentChangeEvent {
            range: Some(lsp::Range::new(pos(1, 4), pos(1, 5))),
            range_length: None,
            text: "b c".to_owned(),
        };
        assert_eq!(apply(&doc, change).text, "tree A {\n    b c\n}\n");
        let reversed = lsp::TextDocumentContentChangeEvent {
            range: Some(lsp::Range::new(pos(2, 0), pos(0, 0))),
            range_length: None,
            text: String::new(),
        };
        assert_eq!(apply(&doc, reversed).text, doc.text);
    }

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
