//! What `anml-plan check` checks, over the files of one model.

use anml_parser::{Diagnostic, Document, FileId, Sources, parse};

/// What `anml-plan check` found in one model.
pub struct CheckReport {
    /// Every diagnostic, stage by stage.
    pub diagnostics: Vec<Diagnostic>,
    /// The lowered model, when the input has no error and is fully supported.
    pub model: Option<chronicle::Model>,
}

/// Every check of `anml-plan check`, stage by stage, over the files of one
/// model in reading order. A stage runs only if the stages before it found
/// no error, so that its diagnostics are not consequences of earlier ones.
///
/// Stages: (1) parsing each file; (2) the chronicle crate's lowering of the
/// parsed documents, with its semantic checks (undeclared and redeclared
/// names, arity, types through inheritance and `with` fields, misplaced
/// assignments and `contains`, tasks nobody provides, unsupported constructs).
pub fn check_model(sources: &Sources, files: &[FileId]) -> CheckReport {
    let (documents, mut diagnostics) = parse_files(sources, files);
    if diagnostics.iter().any(|d| d.is_error()) {
        return CheckReport {
            diagnostics,
            model: None,
        };
    }
    let lowered = chronicle::lower(&documents);
    diagnostics.extend(lowered.diagnostics);
    CheckReport {
        diagnostics,
        model: lowered.model,
    }
}

/// Stage 1: the document and the diagnostics of each file.
pub fn parse_files(sources: &Sources, files: &[FileId]) -> (Vec<Document>, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let mut documents = Vec::with_capacity(files.len());
    for &file in files {
        let parsed = parse(file, sources.text(file));
        diagnostics.extend(parsed.diagnostics);
        documents.push(parsed.document);
    }
    (documents, diagnostics)
}

/// A model read from files and lowered, for the subcommands that work on the
/// chronicle model (`chronicle`, `plan`): its diagnostics are already printed
/// on stderr, rustc style.
pub enum Lowered {
    /// The model, with no error (warnings were printed).
    Model(Box<chronicle::Model>),
    /// The input has errors or constructs not supported yet (`chronicle`
    /// exits 1, `plan` 2).
    Invalid,
    /// A file could not be read (exit 2).
    Unreadable,
}

/// Reads the files of one model (with the domain convention), parses and
/// lowers them, and prints every diagnostic on stderr.
pub fn load_and_lower(paths: &[std::path::PathBuf]) -> Lowered {
    use std::io::{IsTerminal, Write};
    let loaded = match crate::sources::load_model(paths) {
        Ok(loaded) => loaded,
        Err(e) => {
            eprintln!("error: {e}");
            return Lowered::Unreadable;
        }
    };
    let mut diagnostics = loaded.diagnostics;
    let model = if diagnostics.iter().any(|d| d.is_error()) {
        None
    } else {
        let lowered = chronicle::parse_and_lower(&loaded.sources, &loaded.files);
        diagnostics.extend(lowered.diagnostics);
        lowered.model
    };
    let mut err = std::io::stderr().lock();
    let color = err.is_terminal();
    let _ = write!(
        err,
        "{}",
        crate::render::render_text(&loaded.sources, &diagnostics, color)
    );
    if let Some(summary) = crate::render::summary(&diagnostics) {
        let _ = writeln!(err, "{summary}");
    }
    match model {
        Some(model) => Lowered::Model(Box::new(model)),
        None => {
            if !diagnostics.iter().any(|d| d.is_error()) {
                let _ = writeln!(err, "no model: the input uses constructs not supported yet");
            }
            Lowered::Invalid
        }
    }
}
