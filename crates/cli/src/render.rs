//! Diagnostics for people (rustc's layout, via annotate-snippets) and for
//! programs (JSON). Both are pure: they return strings.

use anml_parser::{Diagnostic, FileId, Label, Severity, Sources, Span};
use annotate_snippets::renderer::DecorStyle;
use annotate_snippets::{AnnotationKind, Group, Level, Renderer, Snippet};
use serde_json::{Value, json};

/// Lines between two labels beyond which they get separate excerpts.
const MERGE_LINES: usize = 6;

/// All diagnostics, rustc style, each followed by a blank line.
pub fn render_text(sources: &Sources, diagnostics: &[Diagnostic], color: bool) -> String {
    let renderer = if color {
        Renderer::styled()
    } else {
        Renderer::plain()
    }
    .decor_style(DecorStyle::Ascii);
    let mut out = String::new();
    for d in diagnostics {
        out.push_str(&renderer.render(&report(sources, d)));
        out.push_str("\n\n");
    }
    out
}

/// One line of summary: "2 errors, 1 warning".
pub fn summary(diagnostics: &[Diagnostic]) -> Option<String> {
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = diagnostics.len() - errors;
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    match (errors, warnings) {
        (0, 0) => None,
        (0, w) => Some(count(w, "warning")),
        (e, 0) => Some(count(e, "error")),
        (e, w) => Some(format!("{}, {}", count(e, "error"), count(w, "warning"))),
    }
}

fn level(severity: Severity) -> Level<'static> {
    match severity {
        Severity::Error => Level::ERROR,
        Severity::Warning => Level::WARNING,
    }
}

fn report<'a>(sources: &'a Sources, d: &'a Diagnostic) -> Vec<Group<'a>> {
    let mut title = level(d.severity).primary_title(d.message.as_str());
    if let Some(code) = d.code {
        title = title.id(code);
    }
    let mut group = Group::with_title(title);
    // Labels of the primary's file, primary first; others get their own
    // excerpts.
    let labels: Vec<(&Label, bool)> = d
        .primary
        .iter()
        .map(|l| (l, true))
        .chain(d.secondary.iter().map(|l| (l, false)))
        .filter(|(l, _)| sources.get(l.span.file).is_some())
        .collect();
    for excerpt in excerpts(sources, &labels) {
        group = group.element(excerpt);
    }
    if let Some(hint) = &d.hint {
        group = group.element(Level::HELP.message(hint.as_str()));
    }
    vec![group]
}

/// Lines `first..=last` of one file and the labels shown on them.
struct Window<'a> {
    file: FileId,
    first: usize,
    last: usize,
    labels: Vec<(&'a Label, bool)>,
}

/// Snippets holding the lines of the labels (`true`: primary): labels of one
/// file a few lines apart share one.
fn excerpts<'a>(
    sources: &'a Sources,
    labels: &[(&'a Label, bool)],
) -> Vec<Snippet<'a, annotate_snippets::Annotation<'a>>> {
    let mut windows: Vec<Window<'a>> = Vec::new();
    for &(label, primary) in labels {
        let file = sources.file(label.span.file);
        let first = file.line_col(label.span.start as usize).line;
        let last = file.line_col(label.span.end as usize).line;
        match windows.iter_mut().find(|w| {
            w.file == label.span.file
                && first + MERGE_LINES >= w.first
                && first <= w.last + MERGE_LINES
        }) {
            Some(w) => {
                w.first = w.first.min(first);
                w.last = w.last.max(last);
                w.labels.push((label, primary));
            }
            None => windows.push(Window {
                file: label.span.file,
                first,
                last,
                labels: vec![(label, primary)],
            }),
        }
    }
    windows
        .into_iter()
        .map(|w| {
            let file = sources.file(w.file);
            let text = file.text();
            let start = file.line_offset(w.first);
            let end = file.line_offset(w.last + 1);
            let mut snippet = Snippet::source(&text[start..end])
                .line_start(w.first)
                .path(file.name());
            for (label, primary) in w.labels {
                let kind = if primary {
                    AnnotationKind::Primary
                } else {
                    AnnotationKind::Context
                };
                let from = (label.span.start as usize).clamp(start, end) - start;
                let to = (label.span.end as usize).clamp(start, end) - start;
                snippet = snippet.annotation(kind.span(from..to).label(label.message.as_str()));
            }
            snippet
        })
        .collect()
}

/// All diagnostics as one JSON array of objects: `severity`, `code`,
/// `message`, `file`, `line`, `column`, `end` (`{line, column}`), `label`,
/// `hint`, and `notes` (the secondary labels). Lines and columns are 1-based,
/// columns count characters; a diagnostic without place has them `null`.
pub fn render_json(sources: &Sources, diagnostics: &[Diagnostic]) -> String {
    let items: Vec<Value> = diagnostics
        .iter()
        .map(|d| {
            let mut obj = json!({
                "severity": d.severity.as_str(),
                "code": d.code,
                "message": d.message,
                "file": null,
                "line": null,
                "column": null,
                "end": null,
                "label": null,
                "hint": d.hint,
            });
            if let Some(primary) = d
                .primary
                .as_ref()
                .filter(|l| sources.get(l.span.file).is_some())
            {
                let place = place(sources, primary);
                for key in ["file", "line", "column", "end", "label"] {
                    obj[key] = place[key].clone();
                }
            }
            obj["notes"] = Value::Array(
                d.secondary
                    .iter()
                    .filter(|l| sources.get(l.span.file).is_some())
                    .map(|l| place(sources, l))
                    .collect(),
            );
            obj
        })
        .collect();
    serde_json::to_string_pretty(&Value::Array(items)).unwrap_or_else(|_| "[]".to_string())
}

fn place(sources: &Sources, label: &Label) -> Value {
    let mut place = span_json(sources, label.span);
    place["label"] = json!(label.message);
    place
}

/// Where `span` is: `{"file", "line", "column", "end": {"line", "column"}}`
/// (1-based lines, columns in characters); `null` for a span of no file.
pub fn span_json(sources: &Sources, span: Span) -> Value {
    if sources.get(span.file).is_none() {
        return Value::Null;
    }
    let start = sources.start(span);
    let end = sources.end(span);
    json!({
        "file": sources.name(span.file),
        "line": start.line,
        "column": start.column,
        "end": { "line": end.line, "column": end.column },
    })
}
