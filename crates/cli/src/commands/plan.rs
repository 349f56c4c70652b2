//! `anml-plan plan`: TemPlan on the chronicle model of ANML files; writes the
//! plan as JSON (`docs/plan-format.md`), IPC text or a readable listing.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anml_plan::checks::{Lowered, load_and_lower};
use planner::{Controllability, Outcome, Plan, PlannerConfig, Progress, Ranking, Strategy};

use crate::exit;

#[derive(clap::Args)]
pub struct Args {
    /// ANML files, read in order as one model (`X.NAME.pb.anml` also reads
    /// `X.dom.anml` from its folder, first, unless a domain is named).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Json)]
    format: Format,
    /// Write the plan to this file instead of stdout.
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Give up after this many seconds (exit 3).
    #[arg(long)]
    timeout: Option<f64>,
    /// Give up after expanding this many search nodes (exit 3).
    #[arg(long)]
    max_nodes: Option<u64>,
    /// What the plan's contingent durations must satisfy.
    #[arg(long, value_enum, default_value_t = ControllabilityArg::Dynamic)]
    controllability: ControllabilityArg,
    /// Search strategy.
    #[arg(long, value_enum, default_value_t = StrategyArg::Portfolio)]
    strategy: StrategyArg,
    /// How partial plans are ranked.
    #[arg(long, value_enum, default_value_t = RankingArg::Portfolio)]
    ranking: RankingArg,
    /// Exit non-zero (1) when the outcome differs from this expectation (for CI).
    #[arg(long, value_enum)]
    expect: Option<Expectation>,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// The plan, its hierarchy, causal links and STNU (docs/plan-format.md).
    Json,
    /// `start: (name args) [duration]` lines, for flat problems.
    Ipc,
    /// One line per action with its dispatch window.
    Text,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ControllabilityArg {
    /// Contingent durations are treated as controllable.
    None,
    /// No contingent duration may be squeezed by the network.
    Pseudo,
    /// The plan's STNU must be dynamically controllable.
    Dynamic,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum StrategyArg {
    /// Best-first on the heuristic (weighted).
    BestFirst,
    /// Depth-first, backtracking on the trail.
    Dfs,
    /// FAPE's search of an entirely hierarchical problem: a dive that refines the flaw about the earliest time first and supports open goals by causal links or by committing them to open tasks, never by inserting a motivated action (the ranking is ignored).
    FrontToBack,
    /// A greedy forward search over the ground actions, one at a time, whose sequential plan is lifted into a partial-order plan (flat problems with an initial state and final goals only; when it finds no plan, the answer is exit 3, never a proof).
    Sequential,
    /// Both, in interleaved searches; the first answer wins (with both rankings: when the problem has tasks, the searches are h_add best-first in the usual flaw order, open-flaws best-first with open goals ranked with the tasks by time, h_add best-first with open goals before tasks and tasks at their ground cost, the h_add dive (when every action is motivated, the front-to-back search instead), a bounded dive that links open goals before refining tasks without waiting for the tasks that may support a goal, h_add best-first counting resolvers exactly by applying each candidate, and two h_add best-first searches whose goals wait only for the tasks that may change their ground state variable, the second with open goals first by abstraction level, and, when every action is motivated, the front-to-back search again as a bounded dive (plans of growing size) with goals before threats; when it has none, the searches are h_add best-first at weight 3, then, with open goals before threats by abstraction level, open flaws at weights 1 and 2, h_add at weight 1, the h_add dive, a dive that separates every threat at once and h_add best-first at weight 3, then h_add at weight 1 counting resolvers exactly, open flaws at weight 2 and the sequential search).
    Portfolio,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum RankingArg {
    /// h_add cost of the open goals (relaxed temporal reachability), plus the open tasks.
    HAdd,
    /// Number of open goals and tasks.
    OpenFlaws,
    /// Both, each in its own search, interleaved; the first answer wins.
    Portfolio,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Expectation {
    /// A plan must be found.
    Solved,
    /// The search must prove that no plan exists.
    Unsolvable,
}

pub fn run(args: Args) -> ExitCode {
    let model = match load_and_lower(&args.files) {
        Lowered::Model(model) => model,
        // An input error is not a verdict on the problem: 1 is kept for
        // "proved unsolvable".
        Lowered::Invalid | Lowered::Unreadable => return exit::code(exit::USAGE),
    };
    let timeout = match args.timeout {
        Some(s) if s.is_finite() && s >= 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => {
            eprintln!("error: --timeout takes a number of seconds ≥ 0, not {s}");
            return exit::code(exit::USAGE);
        }
        None => None,
    };
    let config = PlannerConfig {
        strategy: match args.strategy {
            StrategyArg::BestFirst => Strategy::BestFirst,
            StrategyArg::Dfs => Strategy::DepthFirst,
            StrategyArg::FrontToBack => Strategy::FrontToBack,
            StrategyArg::Sequential => Strategy::Sequential,
            StrategyArg::Portfolio => Strategy::Portfolio,
        },
        controllability: match args.controllability {
            ControllabilityArg::None => Controllability::None,
            ControllabilityArg::Pseudo => Controllability::Pseudo,
            ControllabilityArg::Dynamic => Controllability::Dynamic,
        },
        ranking: match args.ranking {
            RankingArg::HAdd => Ranking::HAdd,
            RankingArg::OpenFlaws => Ranking::OpenFlaws,
            RankingArg::Portfolio => Ranking::Portfolio,
        },
        timeout,
        max_nodes: args.max_nodes,
        ..PlannerConfig::default()
    };

    let outcome = {
        let mut progress = ProgressLine::new();
        let outcome = planner::plan(&model, &config, &mut |p| progress.show(p));
        progress.finish();
        outcome
    };
    let outcome = match outcome {
        Ok(outcome) => outcome,
        Err(e) => {
            eprintln!("error: {e}");
            return exit::code(exit::USAGE);
        }
    };

    let stats = outcome.stats();
    let (code, found) = match &outcome {
        Outcome::Solved(_) => (exit::OK, "solved"),
        Outcome::Unsolvable { .. } => (exit::FAILED, "unsolvable"),
        Outcome::LimitReached { .. } => (exit::LIMIT, "limit reached"),
    };
    eprintln!(
        "{found}: {} nodes expanded, {} generated, {:.3} s",
        stats.nodes_expanded, stats.nodes_generated, stats.elapsed_seconds
    );
    let text = match (&outcome, args.format) {
        (_, Format::Json) => match serde_json::to_string_pretty(&outcome) {
            Ok(json) => json + "\n",
            Err(e) => {
                eprintln!("error: cannot write the plan as JSON: {e}");
                return exit::code(exit::USAGE);
            }
        },
        (Outcome::Solved(plan), Format::Ipc) => ipc(plan),
        (Outcome::Solved(plan), Format::Text) => listing(plan),
        (_, Format::Ipc | Format::Text) => String::new(),
    };
    let written = match &args.output {
        Some(path) => std::fs::write(path, text.as_bytes()).map_err(|e| (path.clone(), e)),
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .map_err(|e| (PathBuf::from("<stdout>"), e)),
    };
    if let Err((path, e)) = written {
        eprintln!("error: cannot write `{}`: {e}", path.display());
        return exit::code(exit::USAGE);
    }
    match args.expect {
        Some(Expectation::Solved) if code != exit::OK => {
            eprintln!("error: expected a plan, but the outcome is: {found}");
            exit::code(exit::FAILED)
        }
        Some(Expectation::Unsolvable) if code != exit::FAILED => {
            eprintln!("error: expected the problem to be unsolvable, but the outcome is: {found}");
            exit::code(exit::FAILED)
        }
        Some(_) => exit::code(exit::OK),
        None => exit::code(code),
    }
}

/// The primitive actions as IPC lines: `start: (name args) [duration]`.
fn ipc(plan: &Plan) -> String {
    let mut out = String::new();
    for a in plan.actions.iter().filter(|a| a.primitive) {
        let args: Vec<String> = a.arguments.iter().map(value_text).collect();
        let head = std::iter::once(a.name.clone())
            .chain(args)
            .collect::<Vec<_>>();
        out += &format!("{}: ({}) [{}]\n", a.start, head.join(" "), a.end - a.start);
    }
    out
}

/// A readable listing: each action with its dispatch time and windows.
fn listing(plan: &Plan) -> String {
    let mut out = String::new();
    for a in &plan.actions {
        let args: Vec<String> = a.arguments.iter().map(value_text).collect();
        let window = |w: (i64, Option<i64>)| match w.1 {
            Some(hi) => format!("[{}, {}]", w.0, hi),
            None => format!("[{}, ∞)", w.0),
        };
        out += &format!(
            "{:>6} {:>6}  {}{}({})  start ∈ {}  end ∈ {}{}\n",
            a.start,
            a.end,
            if a.primitive { "" } else { "▸ " },
            a.name,
            args.join(", "),
            window(a.start_window),
            window(a.end_window),
            if a.duration.contingent {
                "  (contingent)"
            } else {
                ""
            },
        );
    }
    out += &format!("makespan {}\n", plan.makespan);
    out
}

fn value_text(v: &planner::PlanValue) -> String {
    match v {
        planner::PlanValue::Object(name) => name.clone(),
        planner::PlanValue::Bool(b) => b.to_string(),
        planner::PlanValue::Int(i) => i.to_string(),
    }
}

/// Search progress on stderr, redrawn in place, only when stderr is a terminal.
struct ProgressLine {
    bar: Option<indicatif::ProgressBar>,
}

impl ProgressLine {
    fn new() -> ProgressLine {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new_spinner();
            bar.enable_steady_tick(Duration::from_millis(120));
            bar
        });
        ProgressLine { bar }
    }

    fn show(&mut self, p: &Progress) {
        if let Some(bar) = &self.bar {
            bar.set_message(format!(
                "{} nodes, depth {}, {} open flaws, {:.1} s",
                p.nodes_expanded, p.depth, p.open_flaws, p.elapsed_seconds
            ));
        }
    }

    fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
