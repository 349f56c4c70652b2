//! anml-parser: reading ANML, the modelling language of the seed chapter, in
//! both of its dialects (FAPE's and unified-planning's).
//!
//! - [`parse`] turns one file's text into a [`Document`] (a typed AST whose
//!   every node has a [`Span`]) and the [`Diagnostic`]s found on the way. It
//!   never fails and never panics: a broken file gives the items that could
//!   be read and one diagnostic per independent error (the file is re-read
//!   statement by statement after the first error). The simple items that
//!   fill large problem files are read by a hand-written reader, the rest
//!   by the pest grammar (`anml.pest`); [`parse_with`] can have pest read
//!   everything, with the same result.
//! - [`print`] and [`format`] write a document back as canonical ANML; for
//!   every document [`parse`] produces, parsing the printed text gives the
//!   same document up to spans ([`Document::same_syntax`]).
//! - [`Sources`] holds the texts and maps spans to lines and columns;
//!   [`fileset::model_files`] decides which files form one model.
//!
//! Everything here works on values: no file or terminal I/O, no environment.
//! This crate depends on no other crate of the workspace; the chronicle
//! crate lowers its AST, the CLI renders its diagnostics.
//!
//! The AST is described in `docs/anml-ast.md` and in the docs of [`ast`].

pub mod ast;
mod build;
mod diagnostic;
mod errors;
mod fast;
pub mod fileset;
mod grammar;
mod prescan;
mod printer;
mod sources;
mod span;

use std::ops::Range;
use std::sync::Mutex;

use pest::Parser;

pub use ast::Document;
use ast::Item;
pub use build::MAX_EXPR_DEPTH;
pub use diagnostic::{Diagnostic, Label, Severity};
pub use errors::edit_distance;
pub use prescan::MAX_NESTING;
pub use printer::{format, print};
pub use sources::{LineCol, SourceFile, Sources};
pub use span::{FileId, Span};

use build::Builder;
use errors::SyntaxError;
use grammar::{AnmlParser, Rule};

/// Most diagnostics reported for one file; later errors are summarised.
pub const MAX_DIAGNOSTICS: usize = 100;

/// What [`parse`] read from one file.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// The items that could be read (all of them when there is no error).
    pub document: Document,
    /// Errors and warnings, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Parsed {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// How [`parse_with`] reads a file. Every choice gives the same [`Parsed`]
/// (the same nodes, spans and diagnostics); the choice exists for the tests
/// that check this and for measuring the readers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParseOptions {
    /// Read the simple items that fill large problem files (`f(a) := v;`,
    /// `[start] a.b := c;`, `instance T a, b;`, grounded actions) with a
    /// hand-written reader and the rest with pest (the default, several
    /// times faster on such files); `false` reads everything with pest.
    pub fast_path: bool,
}

impl Default for ParseOptions {
    fn default() -> Self {
        ParseOptions { fast_path: true }
    }
}

/// Parses the text of file `file`.
pub fn parse(file: FileId, text: &str) -> Parsed {
    parse_with(file, text, ParseOptions::default())
}

/// Parses the text of file `file` as `options` say.
pub fn parse_with(file: FileId, text: &str, options: ParseOptions) -> Parsed {
    let scan = prescan::scan(file, text);
    // Pest reads the text with comments blanked out (see `anml.pest`).
    let blanked = prescan::blank_comments(text, &scan.comments);
    let text: &str = &blanked;
    let mut diagnostics = Vec::new();
    let items = if scan.has_errors() {
        recover(file, text, &scan, &mut diagnostics)
    } else {
        let mixed = options
            .fast_path
            .then(|| mixed(file, text, &scan, &mut diagnostics))
            .flatten();
        match mixed {
            Some(items) => items,
            None => whole(file, text, &scan, &mut diagnostics),
        }
    };
    diagnostics.extend(scan.diagnostics);
    if items.is_empty() && diagnostics.is_empty() {
        let message = if scan.comments.is_empty() {
            "the file is empty"
        } else {
            "the file has only comments"
        };
        diagnostics.push(
            Diagnostic::warning(message)
                .with_code("empty-file")
                .with_primary(Span::point(file, 0), "nothing declared")
                .with_hint("a domain declares types, functions and actions; a problem, objects and statements"),
        );
    }
    diagnostics.sort_by_key(Diagnostic::sort_key);
    if diagnostics.len() > MAX_DIAGNOSTICS {
        let more = diagnostics.len() - MAX_DIAGNOSTICS;
        diagnostics.truncate(MAX_DIAGNOSTICS);
        diagnostics.push(Diagnostic::error(format!(
            "{more} more diagnostics in this file are not shown"
        )));
    }
    Parsed {
        document: Document {
            file,
            items,
            comments: scan.comments,
        },
        diagnostics,
    }
}

/// The whole file read by pest; on a syntax error, [`recover`].
fn whole(
    file: FileId,
    text: &str,
    scan: &prescan::Prescan,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Item> {
    match AnmlParser::parse(Rule::file, text) {
        Ok(mut pairs) => {
            let mut builder = Builder::new(file, text, 0);
            let items = builder.items(pairs.next().expect("file pair"));
            diagnostics.extend(builder.diagnostics);
            items
        }
        Err(_) => recover(file, text, scan, diagnostics),
    }
}

/// The file read chunk by chunk (see [`prescan::Prescan::chunks`]): each
/// chunk the fast reader takes is one item, each run of the other chunks is
/// read by pest as a file of its own. `None` (nothing added to
/// `diagnostics`) when pest fails on such a run: the file is then read
/// [`whole`], which alone knows how to report.
///
/// Why this gives what [`whole`] gives: every chunk ends after a `;`, `}` or
/// `)` at bracket depth 0, and the items of a run that reads on its own end
/// at such a byte, where no rule of the grammar reads on; the fast reader
/// takes a chunk only if pest would read it as one item, the same one.
fn mixed(
    file: FileId,
    text: &str,
    scan: &prescan::Prescan,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Vec<Item>> {
    let mut items = Vec::with_capacity(scan.chunks.len());
    let mut reported = Vec::new();
    let mut run: Option<Range<usize>> = None;
    for chunk in &scan.chunks {
        if fast::is_blank(text, chunk.clone()) {
            continue;
        }
        if fast::read_item(file, text, chunk.clone(), &mut items) {
            if let Some(r) = run.take() {
                // The run comes before the item just read.
                let item = items.pop().expect("the item just read");
                pest_run(file, text, r, &mut items, &mut reported)?;
                items.push(item);
            }
        } else {
            run = Some(run.map_or(chunk.clone(), |r| r.start..chunk.end));
        }
    }
    if let Some(run) = run {
        pest_run(file, text, run, &mut items, &mut reported)?;
    }
    diagnostics.append(&mut reported);
    Some(items)
}

/// Chunks `run` read by pest as a file; `None` on a syntax error.
fn pest_run(
    file: FileId,
    text: &str,
    run: Range<usize>,
    items: &mut Vec<Item>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<()> {
    let mut pairs = AnmlParser::parse(Rule::file, &text[run.clone()]).ok()?;
    let mut builder = Builder::new(file, text, run.start);
    items.extend(builder.items(pairs.next().expect("file pair")));
    diagnostics.append(&mut builder.diagnostics);
    Some(())
}

/// The error path: every top-level statement parsed on its own, so that one
/// error does not hide the next.
fn recover(
    file: FileId,
    text: &str,
    scan: &prescan::Prescan,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<Item> {
    let mut items = Vec::new();
    for chunk in &scan.chunks {
        if scan.bad_offsets.iter().any(|o| chunk.contains(o)) || is_trivia(text, chunk.clone()) {
            continue;
        }
        match AnmlParser::parse(Rule::file, &text[chunk.clone()]) {
            Ok(mut pairs) => {
                let mut builder = Builder::new(file, text, chunk.start);
                items.extend(builder.items(pairs.next().expect("file pair")));
                diagnostics.extend(builder.diagnostics);
            }
            Err(_) => diagnostics.extend(errors_in(file, text, chunk.clone(), Rule::file, 0)),
        }
        if diagnostics.len() > MAX_DIAGNOSTICS {
            break;
        }
    }
    items
}

/// The syntax errors of `range` read as `rule`: the first error of the
/// range, and, if the range has a `{ ... }` body, the errors of each of its
/// statements read on their own (so two slips in one action are both
/// reported).
fn errors_in(
    file: FileId,
    text: &str,
    range: Range<usize>,
    rule: Rule,
    depth: usize,
) -> Vec<Diagnostic> {
    let slice = &text[range.clone()];
    let Err(error) = parse_with_detail(rule, slice) else {
        return Vec::new();
    };
    let error = SyntaxError::from_pest(&error);
    let at = range.start + error.at;
    let mut inner = Vec::new();
    let mut body_range = None;
    if depth < 8
        && let Some(first) = prescan::first_significant(text, range.clone())
        && let Some(body_rule) = body_rule(&text[first..range.end])
        && let Some((open, close)) = prescan::find_body(text, range.clone())
    {
        body_range = Some(open..close + 1);
        for part in prescan::split_statements(text, open + 1..close) {
            if !is_trivia(text, part.clone()) {
                inner.extend(errors_in(file, text, part, body_rule, depth + 1));
            }
        }
    }
    let in_body = body_range.is_some_and(|b| b.contains(&at));
    if inner.is_empty() || !in_body {
        inner.insert(0, errors::diagnose(file, text, range.start, &error));
    }
    inner
}

/// Which rule reads the statements inside the first `{ ... }` of a piece
/// that starts like `start`.
fn body_rule(start: &str) -> Option<Rule> {
    let word: String = start
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
        .collect();
    match word.as_str() {
        w if w == "action" || errors::closest(w, &["action"]).is_some() => Some(Rule::action_body),
        ":decomposition" => Some(Rule::method_body),
        "type" => Some(Rule::type_body),
        "forall" | "when" | "goal" => Some(Rule::block_body),
        "" if start.starts_with(['[', '(', '{']) => Some(Rule::block_body),
        _ => None,
    }
}

fn is_trivia(text: &str, range: Range<usize>) -> bool {
    !prescan::has_content(text, range)
}

/// Error detail is a process-wide switch of pest; parses that need it take
/// turns so that one does not switch it off under another.
static ERROR_DETAIL: Mutex<()> = Mutex::new(());

fn parse_with_detail(rule: Rule, text: &str) -> Result<(), pest::error::Error<Rule>> {
    let _turn = ERROR_DETAIL
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    errors::with_error_detail(|| AnmlParser::parse(rule, text).map(|_| ()))
}

#[cfg(test)]
#[path = "../../../tests/support/corpus.rs"]
mod corpus;

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes of `text` in chunks the fast reader takes.
    fn fast_bytes(text: &str) -> usize {
        let scan = prescan::scan(FileId(0), text);
        let blanked = prescan::blank_comments(text, &scan.comments);
        scan.chunks
            .iter()
            .filter(|c| fast::read_item(FileId(0), &blanked, (*c).clone(), &mut Vec::new()))
            .map(|c| c.len())
            .sum()
    }

    /// The fast path reads nearly all of the corpus (99.5 % of its bytes
    /// when this was written), so that `tests/corpus.rs`, comparing the
    /// default reader with pest alone, compares two readers.
    #[test]
    fn fast_path_reads_nearly_all_of_the_corpus() {
        let (mut fast, mut total) = (0, 0);
        for path in corpus::anml_files(&corpus::corpus_dir()) {
            let text = std::fs::read_to_string(&path).expect("corpus file");
            fast += fast_bytes(&text);
            total += text.len();
        }
        assert!(fast * 100 >= total * 99, "{fast} of {total} bytes");
    }
}
