//! Rendering diagnostics for people (miette's graphical reports, or [`render_plain`]'s
//! compact text) and for tools (JSON).
//!
//! The graphical and JSON renderers come with the `cli` feature; [`render_plain`] is
//! always there, for the macro, whose messages rustc shows inside its own report.

use std::fmt::Write as _;

#[cfg(feature = "cli")]
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic};

use crate::diagnostic::Diagnostic;
#[cfg(feature = "cli")]
use crate::diagnostic::Severity;

/// How to draw graphical reports.
#[cfg(feature = "cli")]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Unicode box drawing and ANSI colours, for a terminal.
    Color,
    /// Unicode box drawing without colours: piped output, `NO_COLOR`, snapshots.
    Plain,
}

/// A line longer than this many bytes is shown as a window around the labels on it:
/// miette pads to the column of a label, and cannot pad past 65,535 (it panics), and a
/// machine-written one-line file would otherwise be printed whole for every diagnostic.
#[cfg(feature = "cli")]
pub const LONG_LINE: usize = 400;

/// How many bytes of a long line are shown on each side of its labels.
#[cfg(feature = "cli")]
const WINDOW: usize = 80;

/// The diagnostics of one source, rendered with one index of its lines, so that each
/// costs about the size of its snippet rather than of the source: with one scan of the
/// source per diagnostic, 20,000 warnings on a 400 KB file took half a minute.
#[cfg(feature = "cli")]
#[derive(Debug)]
pub struct Reporter<'s> {
    name: &'s str,
    source: &'s str,
    /// Behind a lock only because miette wants its sources `Sync`; nothing contends.
    lines: std::sync::Mutex<LineIndex<'s>>,
}

#[cfg(feature = "cli")]
impl<'s> Reporter<'s> {
    /// The reporter of `source`, named `name` in the reports.
    pub fn new(name: &'s str, source: &'s str) -> Self {
        Reporter {
            name,
            source,
            lines: std::sync::Mutex::new(LineIndex::new(source)),
        }
    }

    fn lines(&self) -> std::sync::MutexGuard<'_, LineIndex<'s>> {
        self.lines
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The byte range of line `line` (0-based), without its line break.
    fn line_range(&self, starts: &[usize], line: usize) -> std::ops::Range<usize> {
        let start = starts[line];
        let end = starts
            .get(line + 1)
            .map_or(self.source.len(), |&next| next - 1);
        let end = if self.source[start..end].ends_with('\r') {
            end - 1
        } else {
            end
        };
        start..end
    }

    /// The 0-based line holding byte `offset`.
    fn line_of(starts: &[usize], offset: usize) -> usize {
        starts.partition_point(|&start| start <= offset) - 1
    }

    /// `span` as miette is given it: on a long line, at most [`LONG_LINE`] bytes and
    /// ending on the line it starts on, so that its snippet stays a window.
    fn clamped(&self, span: &std::ops::Range<usize>) -> std::ops::Range<usize> {
        let lines = self.lines();
        let start = span.start.min(self.source.len());
        let end = span.end.clamp(start, self.source.len());
        let first = Self::line_of(&lines.starts, start);
        let last = Self::line_of(&lines.starts, end.saturating_sub(1).max(start));
        let long =
            (first..=last).any(|line| self.line_range(&lines.starts, line).len() > LONG_LINE);
        if !long {
            return start..end;
        }
        let line_end = self.line_range(&lines.starts, first).end.max(start);
        start..ceil_boundary(self.source, end.min(line_end).min(start + LONG_LINE))
    }

    /// Renders one diagnostic as a graphical report with a snippet of the source.
    pub fn render(&self, diagnostic: &Diagnostic, style: Style) -> String {
        let theme = match style {
            Style::Color => GraphicalTheme::unicode(),
            Style::Plain => GraphicalTheme::unicode_nocolor(),
        };
        let handler = GraphicalReportHandler::new_themed(theme).with_width(100);
        let labels: Vec<std::ops::Range<usize>> = diagnostic
            .labels
            .iter()
            .map(|label| self.clamped(&label.span))
            .collect();
        let shown = Shown {
            diagnostic: to_miette(diagnostic, &labels),
            source: Window {
                reporter: self,
                labels,
            },
        };
        let mut out = String::new();
        if handler.render_report(&mut out, &shown).is_err() {
            out = format!(
                "{}[{}]: {}",
                severity_word(diagnostic),
                diagnostic.code,
                diagnostic.message
            );
        }
        out
    }

    /// Renders one diagnostic as one line of JSON, as [`render_json`] describes.
    pub fn render_json(&self, diagnostic: &Diagnostic) -> String {
        let lines = self.lines();
        let labels: Vec<serde_json::Value> = diagnostic
            .labels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let (line, column) = lines.line_col(label.span.start);
                let (end_line, end_column) = lines.line_col(label.span.end);
                serde_json::json!({
                    "message": label.message,
                    "primary": i == 0,
                    "start": label.span.start,
                    "end": label.span.end,
                    "line": line,
                    "column": column,
                    "end_line": end_line,
                    "end_column": end_column,
                })
            })
            .collect();
        serde_json::json!({
            "file": self.name,
            "code": diagnostic.code.as_str(),
            "severity": severity_word(diagnostic),
            "title": diagnostic.code.title(),
            "message": diagnostic.message,
            "labels": labels,
            "help": diagnostic.help,
        })
        .to_string()
    }
}

#[cfg(feature = "cli")]
/// The largest char boundary of `text` at or before `offset`.
fn floor_boundary(text: &str, offset: usize) -> usize {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

#[cfg(feature = "cli")]
/// The smallest char boundary of `text` at or after `offset`.
fn ceil_boundary(text: &str, offset: usize) -> usize {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset += 1;
    }
    offset
}

/// A diagnostic with the source miette reads its snippets from.
#[cfg(feature = "cli")]
#[derive(Debug)]
struct Shown<'r, 's> {
    diagnostic: MietteDiagnostic,
    source: Window<'r, 's>,
}

#[cfg(feature = "cli")]
impl std::fmt::Display for Shown<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(&self.diagnostic, f)
    }
}

#[cfg(feature = "cli")]
impl std::error::Error for Shown<'_, '_> {}

#[cfg(feature = "cli")]
impl miette::Diagnostic for Shown<'_, '_> {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.diagnostic.code()
    }
    fn severity(&self) -> Option<miette::Severity> {
        self.diagnostic.severity()
    }
    fn help<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.diagnostic.help()
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        self.diagnostic.labels()
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }
}

/// The source as one diagnostic's snippets see it: whole lines with context where the
/// lines are short, and on a long line a window around the labels on it, with the line
/// and column numbers of the whole source.
#[cfg(feature = "cli")]
#[derive(Debug)]
struct Window<'r, 's> {
    reporter: &'r Reporter<'s>,
    /// The diagnostic's labels, clamped: a window that cuts into one grows to hold it.
    labels: Vec<std::ops::Range<usize>>,
}

#[cfg(feature = "cli")]
impl miette::SourceCode for Window<'_, '_> {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let reporter = self.reporter;
        let source = reporter.source;
        let lines = reporter.lines();
        let starts = &lines.starts;
        let start = span.offset().min(source.len());
        let end = (span.offset() + span.len()).clamp(start, source.len());
        let first = Reporter::line_of(starts, start);
        let last = Reporter::line_of(starts, end.saturating_sub(1).max(start));
        let context = first.saturating_sub(before)..(last + after + 1).min(starts.len());
        let long = context
            .clone()
            .any(|line| reporter.line_range(starts, line).len() > LONG_LINE);
        // Through the line break of the last line, as miette's own sources give it.
        let through_break = |line: usize| starts.get(line + 1).copied().unwrap_or(source.len());
        let (from, to, line) = if !long {
            let from = if before == 0 {
                start
            } else {
                starts[context.start]
            };
            let line = if before == 0 { first } else { context.start };
            (from, through_break(context.end - 1), line)
        } else {
            // Two labels far apart on one long line are two snippets, not one as wide
            // as the distance between them.
            if end - start > 2 * LONG_LINE {
                return Err(miette::MietteError::OutOfBounds);
            }
            let first_line = reporter.line_range(starts, first);
            let last_line = reporter.line_range(starts, last);
            let mut from = if before == 0 {
                start
            } else {
                start.saturating_sub(WINDOW).max(first_line.start)
            };
            let mut to = (end + WINDOW).min(last_line.end);
            if before != 0 {
                for label in &self.labels {
                    if label.start < to && label.end > from {
                        from = from.min(label.start.max(first_line.start));
                        to = to.max(label.end.min(last_line.end));
                    }
                }
            }
            let from = floor_boundary(source, from);
            let to = ceil_boundary(source, to);
            let to = if to == last_line.end {
                through_break(last)
            } else {
                to
            };
            (from, to, first)
        };
        let column = lines.line_col(from).1 - 1;
        let line_count = Reporter::line_of(starts, to.saturating_sub(1).max(from))
            + usize::from(source[from..to].ends_with('\n'));
        Ok(Box::new(miette::MietteSpanContents::new_named(
            reporter.name.to_owned(),
            &source.as_bytes()[from..to],
            (from, to - from).into(),
            line,
            column,
            line_count,
        )))
    }
}

#[cfg(feature = "cli")]
fn to_miette(diagnostic: &Diagnostic, spans: &[std::ops::Range<usize>]) -> MietteDiagnostic {
    let labels = diagnostic
        .labels
        .iter()
        .zip(spans)
        .enumerate()
        .map(|(i, (label, span))| {
            let span = (span.start, span.end - span.start);
            if i == 0 {
                LabeledSpan::new_primary_with_span(Some(label.message.clone()), span)
            } else {
                LabeledSpan::new_with_span(Some(label.message.clone()), span)
            }
        });
    let severity = match diagnostic.severity() {
        Severity::Error => miette::Severity::Error,
        Severity::Warning => miette::Severity::Warning,
    };
    let mut out = MietteDiagnostic::new(diagnostic.message.clone())
        .with_code(diagnostic.code.as_str())
        .with_severity(severity)
        .with_labels(labels);
    if let Some(help) = &diagnostic.help {
        out = out.with_help(help.clone());
    }
    out
}

/// Renders one diagnostic as a graphical report with a snippet of `source`. For many
/// diagnostics of one source, [`Reporter::render`] indexes the source once.
#[cfg(feature = "cli")]
pub fn render(diagnostic: &Diagnostic, name: &str, source: &str, style: Style) -> String {
    Reporter::new(name, source).render(diagnostic, style)
}

/// Renders one diagnostic as one line of JSON, for editors and CI. For many
/// diagnostics of one source, [`Reporter::render_json`] indexes the source once.
///
/// The object has these fields (offsets are bytes into `source`; lines and columns
/// are 1-based, columns counted in characters; `end_line`/`end_column` is the position
/// just past the label):
///
/// ```json
/// {"file": "a.bt", "code": "E0001", "severity": "error", "title": "syntax error",
///  "message": "expected `}`, found `)`",
///  "labels": [{"message": "expected `}` here", "primary": true, "start": 20, "end": 21,
///              "line": 2, "column": 5, "end_line": 2, "end_column": 6}],
///  "help": null}
/// ```
///
/// It is built with `serde_json` rather than miette's JSON handler, which does not
/// escape control characters, and a syntax error can quote any character of the source.
#[cfg(feature = "cli")]
pub fn render_json(diagnostic: &Diagnostic, name: &str, source: &str) -> String {
    Reporter::new(name, source).render_json(diagnostic)
}

/// Renders one diagnostic as plain text in the shape rustc uses, for a compiler to show
/// after its own `error: `: the message and code, the place, each labelled line of
/// `source` with its span underlined (`^` for the primary label, `-` for the others),
/// and the help line.
///
/// ```text
/// `selector` is not a control node [E0102]
///  --> trees/t.bt:4:5
///   |
/// 4 |     selector { a b }
///   |     ^^^^^^^^ unknown keyword
///   |
///   = help: did you mean `fallback`?
/// ```
pub fn render_plain(diagnostic: &Diagnostic, name: &str, source: &str) -> String {
    let rows: Vec<(usize, usize, usize, &str)> = diagnostic
        .labels
        .iter()
        .map(|label| {
            let (line, column) = line_col(source, label.span.start);
            let (end_line, end_column) = line_col(source, label.span.end);
            let width = if end_line == line {
                end_column.saturating_sub(column).max(1)
            } else {
                1
            };
            (line, column, width, label.message.as_str())
        })
        .collect();
    let gutter = rows
        .iter()
        .map(|&(line, ..)| line.to_string().len())
        .max()
        .unwrap_or(1);
    let pad = " ".repeat(gutter);
    let mut out = format!("{} [{}]", diagnostic.message, diagnostic.code);
    if let Some(&(line, column, ..)) = rows.first() {
        let _ = write!(out, "\n{pad}--> {name}:{line}:{column}\n{pad} |");
    }
    for (i, &(line, column, width, message)) in rows.iter().enumerate() {
        let text = source.lines().nth(line - 1).unwrap_or("");
        let mark = if i == 0 { "^" } else { "-" };
        // Tabs stay tabs, so the marks line up under the text however tabs are shown.
        let indent: String = text
            .chars()
            .take(column - 1)
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let _ = write!(
            out,
            "\n{line:>gutter$} | {text}\n{pad} | {indent}{}{}{message}",
            mark.repeat(width),
            if message.is_empty() { "" } else { " " },
        );
    }
    if let Some(help) = &diagnostic.help {
        let _ = write!(out, "\n{pad} |\n{pad} = help: {help}");
    }
    out
}

#[cfg(feature = "cli")]
fn severity_word(diagnostic: &Diagnostic) -> &'static str {
    match diagnostic.severity() {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// The 1-based line and column (in characters) of byte `offset` in `source`.
pub fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = source.get(..offset).unwrap_or(source);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// Where the lines of a source start, so that the line and column of an offset cost a
/// binary search instead of a scan from the start: with one scan per node, a tree of
/// 10,000 leaves took seconds to generate, and a long script or XML document seconds to
/// read. The column of an ASCII text costs nothing more; in other text it is counted
/// from the offset asked about last when that is earlier on the same line, so that
/// asking in source order costs one pass over each line even when the whole text is one
/// line (a minified document).
#[derive(Debug, Clone)]
pub struct LineIndex<'s> {
    source: &'s str,
    starts: Vec<usize>,
    ascii: bool,
    /// The offset asked about last and its column, 0-based.
    last: std::cell::Cell<(usize, usize)>,
}

impl<'s> LineIndex<'s> {
    /// The index of `source`.
    pub fn new(source: &'s str) -> Self {
        let starts = std::iter::once(0)
            .chain(source.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex {
            source,
            starts,
            ascii: source.is_ascii(),
            last: std::cell::Cell::new((0, 0)),
        }
    }

    /// The 1-based line and column (in characters) of byte `offset`, as [`line_col`]
    /// gives them.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.source.len());
        let line = self.starts.partition_point(|&start| start <= offset);
        let start = self.starts[line - 1];
        if self.ascii {
            return (line, offset - start + 1);
        }
        let (last, last_column) = self.last.get();
        let column = match self.source.get(last..offset) {
            Some(text) if start <= last => last_column + text.chars().count(),
            _ => self
                .source
                .get(start..offset)
                .map_or(0, |text| text.chars().count()),
        };
        if self.source.is_char_boundary(offset) {
            self.last.set((offset, column));
        }
        (line, column + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_index_agrees_with_line_col() {
        for source in ["ab\n\n  é c\nlast", "plain\nascii", "é\u{1F642}x\né"] {
            let lines = LineIndex::new(source);
            let offsets: Vec<usize> = (0..=source.len() + 2)
                .filter(|&o| o >= source.len() || source.is_char_boundary(o))
                .collect();
            // In order, backwards, and in an order that jumps about.
            let mut jumbled = offsets.clone();
            jumbled.sort_by_key(|&o| (o * 7) % 5);
            for &offset in offsets.iter().chain(offsets.iter().rev()).chain(&jumbled) {
                assert_eq!(
                    lines.line_col(offset),
                    line_col(source, offset),
                    "{source:?} offset {offset}"
                );
            }
        }
    }
    use crate::Code;

    /// Diagnostics on a line of more than 65,535 columns: each snippet is a window of
    /// the line around its labels, with the line and column of the whole source, and
    /// no row of the report is anywhere near the line's length.
    #[cfg(feature = "cli")]
    #[test]
    fn a_long_line_is_shown_as_a_window_around_the_labels() {
        let line = format!("tree T {{ sequence {{ {} b a }} }}", "é ".repeat(40_000));
        let source = format!("leaves L {{ action a }}\n{line}\nlast line\n");
        let b = source.find(" b ").unwrap() + 1;
        let far = source.find("é").unwrap();
        let cases = [
            Diagnostic::new(Code::UnknownName, "no `b`", b..b + 1, "not declared"),
            // A label of 80,000 bytes, and a second label 80,000 bytes before the first.
            Diagnostic::new(Code::UnknownName, "wide", far..b, "all of it"),
            Diagnostic::new(Code::UnknownName, "two", b..b + 1, "here")
                .with_label(far..far + 2, "and here"),
            // A label running from the long line onto the next.
            Diagnostic::new(Code::UnknownName, "across", b..source.len() - 3, "across"),
        ];
        let reporter = Reporter::new("t.bt", &source);
        for diagnostic in &cases {
            let shown = reporter.render(diagnostic, Style::Plain);
            assert!(
                !shown.starts_with("error["),
                "rendered with a snippet: {shown}"
            );
            for row in shown.lines() {
                assert!(row.chars().count() < 2 * LONG_LINE, "{} chars", row.len());
            }
            let (line, column) = line_col(&source, diagnostic.labels[0].span.start);
            assert!(
                shown.contains(&format!("[t.bt:{line}:{column}]")),
                "{shown}"
            );
            for label in &diagnostic.labels {
                assert!(shown.contains(&label.message), "{shown}");
            }
        }
        let shown = reporter.render(&cases[0], Style::Plain);
        assert!(shown.contains("é é  b a } }"), "{shown}");
        assert_eq!(line_col(&source, b), (2, 80_022));
    }

    /// Many diagnostics of one source share its index: the JSON lines and columns are
    /// those of [`line_col`] in any order of asking.
    #[cfg(feature = "cli")]
    #[test]
    fn json_positions_come_from_the_shared_index() {
        let source = "leaves L { action a }\ntree T { sequence { é b c } }\n";
        let reporter = Reporter::new("t.bt", source);
        let b = source.find('b').unwrap();
        let c = source.find('c').unwrap();
        for span in [c..c + 1, b..b + 1, 0..6] {
            let diagnostic = Diagnostic::new(Code::UnknownName, "x", span.clone(), "here");
            let json: serde_json::Value =
                serde_json::from_str(&reporter.render_json(&diagnostic)).unwrap();
            let (line, column) = line_col(source, span.start);
            let (end_line, end_column) = line_col(source, span.end);
            let label = &json["labels"][0];
            assert_eq!(
                (
                    &label["line"],
                    &label["column"],
                    &label["end_line"],
                    &label["end_column"]
                ),
                (
                    &serde_json::json!(line),
                    &serde_json::json!(column),
                    &serde_json::json!(end_line),
                    &serde_json::json!(end_column)
                )
            );
            assert_eq!(
                reporter.render_json(&diagnostic),
                render_json(&diagnostic, "t.bt", source)
            );
        }
    }

    #[test]
    fn plain_rendering_underlines_each_label_and_keeps_tabs() {
        let source = "tree T {\n\tselector { a b }\n}\n";
        let start = source.find("selector").unwrap();
        let other = source.find('a').unwrap();
        let diagnostic = Diagnostic::new(
            Code::UnknownKeyword,
            "`selector` is not a control node",
            start..start + 8,
            "unknown keyword",
        )
        .with_label(other..other + 1, "a leaf")
        .with_help("did you mean `fallback`?");
        assert_eq!(
            render_plain(&diagnostic, "t.bt", source),
            "`selector` is not a control node [E0102]\n \
             --> t.bt:2:2\n  \
             |\n\
             2 | \tselector { a b }\n  \
             | \t^^^^^^^^ unknown keyword\n\
             2 | \tselector { a b }\n  \
             | \t           - a leaf\n  \
             |\n  \
             = help: did you mean `fallback`?"
        );
    }
}
