//! `anml-plan`: the command-line front end. It owns everything the core crates
//! must not do: reading files, rendering diagnostics, printing, exit codes.

mod commands;
mod exit;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// ANML models to executable temporal plans.
#[derive(Parser)]
#[command(name = "anml-plan", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse ANML files and report every diagnostic.
    Check(commands::check::Args),
    /// Print the chronicle model lowered from ANML files (templates, methods, φ0).
    Chronicle(commands::chronicle::Args),
    /// Print ANML files in canonical form.
    Fmt(commands::fmt::Args),
    /// Plan: refine the problem's initial chronicle into a plan (TemPlan).
    Plan(commands::plan::Args),
    /// Validate a plan (JSON or IPC text) against the model, independently of the planner.
    Validate(commands::validate::Args),
    /// Simple temporal networks with uncertainty: controllability checks.
    #[command(subcommand)]
    Stnu(commands::stnu::Command),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check(args) => commands::check::run(args),
        Command::Chronicle(args) => commands::chronicle::run(args),
        Command::Fmt(args) => commands::fmt::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Validate(args) => commands::validate::run(args),
        Command::Stnu(cmd) => commands::stnu::run(cmd),
    }
}
