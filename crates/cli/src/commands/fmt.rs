//! `anml-plan fmt`: prints ANML files in canonical form, or (`--check`) tells
//! which are not; with `--format json`, one object describing each file.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anml_parser::{format, parse};
use anml_plan::render::{render_json, render_text, summary};
use anml_plan::sources::load_files;
use serde_json::{Value, json};

use crate::exit;

#[derive(clap::Args)]
pub struct Args {
    /// ANML files, each formatted on its own, in order.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Print nothing; exit 1 (naming the files) if a file is not already in
    /// canonical form.
    #[arg(long)]
    check: bool,
    /// Output: `text` (the canonical text on stdout, problems on stderr) or
    /// `json` (one object on stdout: each file, whether it is canonical, its
    /// canonical text unless `--check`, and the diagnostics).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

pub fn run(args: Args) -> ExitCode {
    let model = match load_files(&args.files) {
        Ok(model) => model,
        Err(e) => {
            match args.format {
                Format::Text => eprintln!("error: {e}"),
                Format::Json => println!("{}", json!({"files": [], "error": e.to_string()})),
            }
            return exit::code(exit::USAGE);
        }
    };
    let mut diagnostics = model.diagnostics;
    let mut formatted = Vec::new();
    for &file in &model.files {
        let text = model.sources.text(file);
        let parsed = parse(file, text);
        let broken = parsed.has_errors();
        diagnostics.extend(parsed.diagnostics.into_iter().filter(|d| d.is_error()));
        if !broken {
            formatted.push((file, format(&parsed.document, text)));
        }
    }
    let broken = diagnostics.iter().any(|d| d.is_error());
    let unformatted: Vec<&str> = formatted
        .iter()
        .filter(|(file, text)| model.sources.text(*file) != text)
        .map(|(file, _)| model.sources.name(*file))
        .collect();
    if args.format == Format::Json {
        let files: Vec<Value> = formatted
            .iter()
            .map(|(file, text)| {
                let mut entry = json!({
                    "file": model.sources.name(*file),
                    "canonical": model.sources.text(*file) == text,
                });
                if !args.check && !broken {
                    entry["formatted"] = json!(text);
                }
                entry
            })
            .collect();
        let diagnostics: Value =
            serde_json::from_str(&render_json(&model.sources, &diagnostics)).unwrap_or(Value::Null);
        let out = json!({"files": files, "diagnostics": diagnostics});
        let text = serde_json::to_string_pretty(&out).unwrap_or_else(|_| "{}".into());
        if writeln!(std::io::stdout().lock(), "{text}").is_err() {
            return exit::code(exit::USAGE);
        }
        let failed = broken || (args.check && !unformatted.is_empty());
        return exit::code(if failed { exit::FAILED } else { exit::OK });
    }
    if broken {
        let mut err = std::io::stderr().lock();
        let color = err.is_terminal();
        let _ = write!(err, "{}", render_text(&model.sources, &diagnostics, color));
        if let Some(summary) = summary(&diagnostics) {
            let _ = writeln!(err, "{summary}; not formatted");
        }
        return exit::code(exit::FAILED);
    }
    if args.check {
        for name in &unformatted {
            eprintln!("not formatted: {name}");
        }
        return exit::code(if unformatted.is_empty() {
            exit::OK
        } else {
            exit::FAILED
        });
    }
    let mut out = std::io::stdout().lock();
    for (_, text) in &formatted {
        if out.write_all(text.as_bytes()).is_err() {
            return exit::code(exit::USAGE);
        }
    }
    exit::code(exit::OK)
}
