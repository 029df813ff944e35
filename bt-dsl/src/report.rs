//! Rendering diagnostics for people (miette's graphical reports, or [`render_plain`]'s
//! compact text) and for tools (JSON).
//!
//! The graphical and JSON renderers come with the `cli` feature; [`render_plain`] is
//! always there, for the macro, whose messages rustc shows inside its own report.

use std::fmt::Write as _;

#[cfg(feature = "cli")]
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource};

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

#[cfg(feature = "cli")]
fn to_miette(diagnostic: &Diagnostic) -> MietteDiagnostic {
    let labels = diagnostic.labels.iter().enumerate().map(|(i, label)| {
        let span = (
            label.span.start,
            label.span.end.saturating_sub(label.span.start),
        );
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

#[cfg(feature = "cli")]
fn report(diagnostic: &Diagnostic, name: &str, source: &str) -> miette::Report {
    miette::Report::new(to_miette(diagnostic))
        .with_source_code(NamedSource::new(name, source.to_owned()))
}

/// Renders one diagnostic as a graphical report with a snippet of `source`.
#[cfg(feature = "cli")]
pub fn render(diagnostic: &Diagnostic, name: &str, source: &str, style: Style) -> String {
    let theme = match style {
        Style::Color => GraphicalTheme::unicode(),
        Style::Plain => GraphicalTheme::unicode_nocolor(),
    };
    let handler = GraphicalReportHandler::new_themed(theme).with_width(100);
    let mut out = String::new();
    let report = report(diagnostic, name, source);
    if handler.render_report(&mut out, report.as_ref()).is_err() {
        out = format!(
            "{}[{}]: {}",
            severity_word(diagnostic),
            diagnostic.code,
            diagnostic.message
        );
    }
    out
}

/// Renders one diagnostic as one line of JSON, for editors and CI.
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
    let labels: Vec<serde_json::Value> = diagnostic
        .labels
        .iter()
        .enumerate()
        .map(|(i, label)| {
            let (line, column) = line_col(source, label.span.start);
            let (end_line, end_column) = line_col(source, label.span.end);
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
        "file": name,
        "code": diagnostic.code.as_str(),
        "severity": severity_word(diagnostic),
        "title": diagnostic.code.title(),
        "message": diagnostic.message,
        "labels": labels,
        "help": diagnostic.help,
    })
    .to_string()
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
