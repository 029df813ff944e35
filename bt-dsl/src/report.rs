//! Rendering diagnostics for people (miette's graphical reports) and for tools (JSON).

use miette::{
    GraphicalReportHandler, GraphicalTheme, JSONReportHandler, LabeledSpan, MietteDiagnostic,
    NamedSource,
};

use crate::diagnostic::{Diagnostic, Severity};

/// How to draw graphical reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Unicode box drawing and ANSI colours, for a terminal.
    Color,
    /// Unicode box drawing without colours: piped output, `NO_COLOR`, snapshots.
    Plain,
}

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

fn report(diagnostic: &Diagnostic, name: &str, source: &str) -> miette::Report {
    miette::Report::new(to_miette(diagnostic))
        .with_source_code(NamedSource::new(name, source.to_owned()))
}

/// Renders one diagnostic as a graphical report with a snippet of `source`.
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

/// Renders one diagnostic as miette's JSON object (one line).
pub fn render_json(diagnostic: &Diagnostic, name: &str, source: &str) -> String {
    let mut out = String::new();
    let report = report(diagnostic, name, source);
    if JSONReportHandler::new()
        .render_report(&mut out, report.as_ref())
        .is_err()
    {
        out =
            serde_json::json!({ "message": diagnostic.message, "code": diagnostic.code.as_str() })
                .to_string();
    }
    out
}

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
