//! Any text: the parser neither panics nor overflows its stack, its fast
//! path reads exactly what pest alone reads (document, spans, diagnostics),
//! and what it reads without error prints back to text that reads the same
//! (with and without comments), with `fmt` a fixpoint.
#![no_main]

use anml_parser::ast::SpanMut;
use anml_parser::{FileId, ParseOptions, format, parse, parse_with, print};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let parsed = parse(FileId(0), text);
    let pest_only = parse_with(FileId(0), text, ParseOptions { fast_path: false });
    assert!(
        parsed.document == pest_only.document,
        "the fast path reads another document"
    );
    assert!(
        parsed.diagnostics == pest_only.diagnostics,
        "the fast path gives other diagnostics"
    );
    if parsed.has_errors() {
        return;
    }
    let printed = print(&parsed.document);
    let again = parse(FileId(0), &printed);
    assert!(
        !again.has_errors(),
        "printed text does not parse:\n{printed}"
    );
    assert_eq!(
        again.document.items.without_spans(),
        parsed.document.items.without_spans(),
        "print changed the document:\n{printed}"
    );
    let formatted = format(&parsed.document, text);
    let reread = parse(FileId(0), &formatted);
    assert!(
        !reread.has_errors(),
        "formatted text does not parse:\n{formatted}"
    );
    assert!(
        reread.document.same_syntax(&parsed.document),
        "format changed the document:\n{formatted}"
    );
    assert_eq!(
        format(&reread.document, &formatted),
        formatted,
        "fmt is not idempotent"
    );
});
