//! The FAPE corpus (`../shared/corpus/fape/`, 692 files): every file reads
//! without error in the model its name implies, every file survives
//! parse → print → parse and `fmt` twice, and every file reads the same
//! with the fast path as with pest alone.

use std::path::Path;

use anml_parser::ast::SpanMut;
use anml_parser::fileset::{MissingDomain, model_files};
use anml_parser::{FileId, ParseOptions, Parsed, format, parse, parse_with, print};

#[path = "../../../tests/support/corpus.rs"]
mod corpus;

use corpus::{anml_files, corpus_dir};

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn parse_file(path: &Path) -> Parsed {
    parse(FileId(0), &read(path))
}

fn errors(parsed: &Parsed) -> Vec<String> {
    parsed
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect()
}

/// The one corpus file with real syntax errors: FAPE, which exits 0 on
/// parse errors, never complained. Its four slips are reported, each.
const BROKEN: &str = "dwr/old/dwr-ord.anml";

#[test]
fn every_corpus_file_reads_in_its_model() {
    let root = corpus_dir();
    let files = anml_files(&root);
    assert_eq!(files.len(), 692, "the corpus has 692 ANML files");
    let mut read_ok = 0;
    let mut failures = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&root).expect("under the corpus");
        let model = match model_files(std::slice::from_ref(file), |p| p.is_file()) {
            Ok(model) => model,
            Err(missing) => {
                // hiking/additional/: the domain is one folder up. Alone, the
                // problem is refused with the path it expected; with the
                // domain named, it reads.
                assert!(
                    rel.starts_with("hiking/additional"),
                    "{}: {missing:?}",
                    rel.display()
                );
                assert_eq!(
                    missing,
                    vec![MissingDomain {
                        problem: file.clone(),
                        expected: file.with_file_name("hikinghier.dom.anml"),
                    }]
                );
                let domain = root.join("hiking/hikinghier.dom.anml");
                model_files(&[domain, file.clone()], |p| p.is_file()).expect("explicit domain")
            }
        };
        assert_eq!(model.last(), Some(file), "the file itself is read last");
        let mut file_errors = Vec::new();
        for part in &model {
            file_errors.extend(errors(&parse_file(part)));
        }
        if rel == Path::new(BROKEN) {
            assert_eq!(
                file_errors,
                [
                    "unknown keyword `ation`",
                    "unknown keyword `:decominition`",
                    "expected `;` at the end of the statement",
                    "expected `;` at the end of the statement",
                ],
                "{BROKEN}"
            );
        } else if file_errors.is_empty() {
            read_ok += 1;
        } else {
            failures.push(format!("{}: {file_errors:?}", rel.display()));
        }
    }
    assert!(
        failures.is_empty(),
        "files with errors:\n{}",
        failures.join("\n")
    );
    assert_eq!(read_ok, 691, "every file but {BROKEN} reads without error");
}

/// parse → print → parse gives the same items; parse → format → parse the
/// same document (comments too), and formatting that again changes nothing.
/// Over every other file, from `first` (two tests share the corpus, so that
/// they run in parallel).
fn round_trip(first: usize) {
    let mut failures = Vec::new();
    for file in anml_files(&corpus_dir()).into_iter().skip(first).step_by(2) {
        let text = read(&file);
        let parsed = parse(FileId(0), &text);
        if parsed.has_errors() {
            continue;
        }
        let printed = print(&parsed.document);
        let again = parse(FileId(0), &printed);
        if again.has_errors()
            || again.document.items.without_spans() != parsed.document.items.without_spans()
        {
            failures.push(format!("print: {}", file.display()));
        }
        let formatted = format(&parsed.document, &text);
        let reread = parse(FileId(0), &formatted);
        if reread.has_errors() || !reread.document.same_syntax(&parsed.document) {
            failures.push(format!("format: {}", file.display()));
        } else if format(&reread.document, &formatted) != formatted {
            failures.push(format!("fmt is not idempotent: {}", file.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn round_trip_even_files() {
    round_trip(0);
}

#[test]
fn round_trip_odd_files() {
    round_trip(1);
}

/// The default reader (fast path and pest) gives what pest alone gives:
/// the same nodes with the same spans, the same diagnostics. Over every
/// other file, from `first`. (That the fast path reads most of the corpus,
/// so that this compares two readers, is a unit test of the crate.)
fn fast_path_agrees(first: usize) {
    let pest_only = ParseOptions { fast_path: false };
    let mut failures = Vec::new();
    for file in anml_files(&corpus_dir()).into_iter().skip(first).step_by(2) {
        let text = read(&file);
        let fast = parse(FileId(0), &text);
        let pest = parse_with(FileId(0), &text, pest_only);
        if fast.document != pest.document || fast.diagnostics != pest.diagnostics {
            failures.push(file.display().to_string());
        }
    }
    assert!(
        failures.is_empty(),
        "fast path differs:\n{}",
        failures.join("\n")
    );
}

#[test]
fn fast_path_agrees_even_files() {
    fast_path_agrees(0);
}

#[test]
fn fast_path_agrees_odd_files() {
    fast_path_agrees(1);
}
