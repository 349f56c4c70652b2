//! `anml-plan validate`: re-checks a plan (JSON from `anml-plan plan`, or IPC
//! text) against the chronicle model of ANML files with the independent
//! validator (`crates/validator`, `docs/validator.md`). Exit 0 valid, 1
//! invalid, 2 input error (a file that cannot be read, a model with errors,
//! a plan that cannot be parsed, an IPC plan for a hierarchical problem).

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anml_parser::{Diagnostic, Sources};
use anml_plan::checks::parse_files;
use anml_plan::render::{render_json, render_text, span_json, summary};
use anml_plan::sources::load_model;
use serde_json::{Value, json};
use validator::{Controllability, InputError, Options, PlanInput, Report, SourceMap};

use crate::exit;

#[derive(clap::Args)]
pub struct Args {
    /// The plan: anml-plan's JSON plan (docs/plan-format.md) or IPC text
    /// (`start: (name args) [duration]` lines, for flat problems), told apart
    /// by its first character.
    #[arg(long, value_name = "PLAN")]
    plan: PathBuf,
    /// ANML files of the model, read in order (`X.NAME.pb.anml` also reads
    /// `X.dom.anml` from its folder, first, unless a domain is named).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output: `text` (failures as diagnostics on stderr, the verdict on
    /// stdout) or `json` (one object on stdout).
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
    /// What the plan's contingent durations must satisfy (a plan found with
    /// `plan --controllability X` is valid under `X`).
    #[arg(long, value_enum, default_value_t = ControllabilityArg::Dynamic)]
    controllability: ControllabilityArg,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ControllabilityArg {
    /// Report controllability, require nothing.
    None,
    /// No contingent duration may be squeezed by the plan's STNU.
    Pseudo,
    /// The plan's STNU must be dynamically controllable.
    Dynamic,
}

/// Why no verdict could be given (exit 2).
enum Unusable {
    /// Already printed (an unreadable file).
    Reported,
    /// The model has errors (its diagnostics are in `diagnostics`).
    Model,
    /// The plan cannot be read or does not suit the problem.
    Plan(InputError),
}

pub fn run(args: Args) -> ExitCode {
    let loaded = match load_model(&args.files) {
        Ok(loaded) => loaded,
        Err(e) => return usage(&args, &format!("{e}")),
    };
    let mut diagnostics = loaded.diagnostics;
    let (documents, parse_diagnostics) = if diagnostics.iter().any(Diagnostic::is_error) {
        (Vec::new(), Vec::new())
    } else {
        parse_files(&loaded.sources, &loaded.files)
    };
    diagnostics.extend(parse_diagnostics);
    let model = if diagnostics.iter().any(Diagnostic::is_error) {
        None
    } else {
        let lowered = chronicle::lower(&documents);
        diagnostics.extend(lowered.diagnostics);
        lowered.model
    };
    let outcome = match &model {
        None => Err(Unusable::Model),
        Some(model) => judge(&args, model, &documents),
    };
    match args.format {
        Format::Text => text(&args, &loaded.sources, &diagnostics, &outcome),
        Format::Json => json_out(&args, &loaded.sources, &diagnostics, &outcome),
    }
    exit::code(match outcome {
        Ok(report) if report.is_valid() => exit::OK,
        Ok(_) => exit::FAILED,
        Err(_) => exit::USAGE,
    })
}

fn judge(
    args: &Args,
    model: &chronicle::Model,
    documents: &[anml_parser::Document],
) -> Result<Report, Unusable> {
    let text = match std::fs::read_to_string(&args.plan) {
        Ok(text) => text,
        Err(e) => {
            let _ = usage(args, &format!("cannot read `{}`: {e}", args.plan.display()));
            return Err(Unusable::Reported);
        }
    };
    let plan = PlanInput::parse(&text).map_err(Unusable::Plan)?;
    let sources = SourceMap::new(documents);
    let options = Options {
        controllability: match args.controllability {
            ControllabilityArg::None => Controllability::None,
            ControllabilityArg::Pseudo => Controllability::Pseudo,
            ControllabilityArg::Dynamic => Controllability::Dynamic,
        },
        sources: Some(&sources),
    };
    validator::validate(model, &plan, &options).map_err(Unusable::Plan)
}

/// Reports an I/O problem and returns exit code 2.
fn usage(args: &Args, message: &str) -> ExitCode {
    match args.format {
        Format::Text => eprintln!("error: {message}"),
        Format::Json => println!(
            "{}",
            json!({"plan": args.plan.display().to_string(), "valid": null, "error": {"message": message}})
        ),
    }
    exit::code(exit::USAGE)
}

fn plan_error_text(plan: &Path, e: &InputError) -> String {
    match (e.line, e.column) {
        (Some(l), Some(c)) => format!("{}:{l}:{c}: {}", plan.display(), e.message),
        (Some(l), None) => format!("{}:{l}: {}", plan.display(), e.message),
        _ => format!("{}: {}", plan.display(), e.message),
    }
}

fn verdict_line(plan: &Path, report: &Report) -> String {
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let mut line = format!("{}: ", plan.display());
    if report.is_valid() {
        line += &format!("valid plan ({}", plural(report.actions, "action"));
    } else {
        line += &format!(
            "INVALID plan: {} ({}",
            plural(report.failures.len(), "failure"),
            plural(report.actions, "action")
        );
    }
    if let Some(c) = &report.controllability {
        line += &format!(
            ", {}, STNU {}dynamically controllable",
            plural(c.contingent_links, "contingent link"),
            if c.dynamically_controllable {
                ""
            } else {
                "NOT "
            }
        );
    }
    line + ")"
}

fn text(
    args: &Args,
    sources: &Sources,
    diagnostics: &[Diagnostic],
    outcome: &Result<Report, Unusable>,
) {
    let mut err = std::io::stderr().lock();
    let color = err.is_terminal();
    let _ = write!(err, "{}", render_text(sources, diagnostics, color));
    match outcome {
        Err(Unusable::Reported) => {}
        Err(Unusable::Model) => {
            if let Some(s) = summary(diagnostics) {
                let _ = writeln!(err, "{s}");
            }
            let _ = writeln!(
                err,
                "error: no model to validate against (see the diagnostics)"
            );
        }
        Err(Unusable::Plan(e)) => {
            let _ = writeln!(err, "error: {}", plan_error_text(&args.plan, e));
        }
        Ok(report) => {
            let failures: Vec<Diagnostic> =
                report.failures.iter().map(|f| f.diagnostic()).collect();
            let _ = write!(err, "{}", render_text(sources, &failures, color));
            for note in &report.notes {
                let _ = writeln!(err, "note: {note}");
            }
            let _ = writeln!(
                std::io::stdout().lock(),
                "{}",
                verdict_line(&args.plan, report)
            );
        }
    }
}

fn json_out(
    args: &Args,
    sources: &Sources,
    diagnostics: &[Diagnostic],
    outcome: &Result<Report, Unusable>,
) {
    let model_diagnostics: Value =
        serde_json::from_str(&render_json(sources, diagnostics)).unwrap_or(Value::Null);
    let mut out = json!({
        "plan": args.plan.display().to_string(),
        "files": args.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "diagnostics": model_diagnostics,
    });
    match outcome {
        Err(Unusable::Reported) => return,
        Err(Unusable::Model) => {
            out["valid"] = Value::Null;
            out["error"] = json!({"message": "the model has errors (see `diagnostics`)"});
        }
        Err(Unusable::Plan(e)) => {
            out["valid"] = Value::Null;
            out["error"] = json!({"message": e.message, "line": e.line, "column": e.column});
        }
        Ok(report) => {
            out["valid"] = Value::Bool(report.is_valid());
            out["format"] = serde_json::to_value(report.format).unwrap_or(Value::Null);
            out["actions"] = json!(report.actions);
            out["controllability"] =
                serde_json::to_value(report.controllability).unwrap_or(Value::Null);
            out["failures"] = Value::Array(
                report
                    .failures
                    .iter()
                    .map(|f| {
                        let mut v = serde_json::to_value(f).unwrap_or(Value::Null);
                        v["place"] = f.span.map_or(Value::Null, |s| span_json(sources, s));
                        v
                    })
                    .collect(),
            );
            out["notes"] = json!(report.notes);
        }
    }
    let text = serde_json::to_string_pretty(&out).unwrap_or_else(|_| "{}".into());
    let _ = writeln!(std::io::stdout().lock(), "{text}");
}
