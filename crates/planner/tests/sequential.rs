//! The search seeded by a sequential plan (`Strategy::Sequential`): a
//! forward search over ground actions whose plan is lifted into a
//! partial-order plan, checked like any other, and which never claims a
//! problem unsolvable.

mod common;

use anml_parser::Sources;
use planner::{Outcome, PlannerConfig, Strategy};

fn model(paths: &[String], texts: &[String]) -> chronicle::Model {
    let mut sources = Sources::new();
    let ids: Vec<_> = paths
        .iter()
        .zip(texts)
        .map(|(p, t)| sources.add(p.clone(), t.clone()))
        .collect();
    let lowered = chronicle::parse_and_lower(&sources, &ids);
    assert!(
        lowered.diagnostics.iter().all(|d| !d.is_error()),
        "{:?}",
        lowered.diagnostics
    );
    lowered.model.expect("a model")
}

fn corpus_model(folder: &str, domain: &str, problem: &str) -> chronicle::Model {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/corpus/fape/");
    let paths: Vec<String> = [domain, problem]
        .iter()
        .map(|f| format!("{dir}{folder}/{f}"))
        .collect();
    let texts: Vec<String> = paths
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{p}: {e}")))
        .collect();
    model(&paths, &texts)
}

fn sequential() -> PlannerConfig {
    PlannerConfig {
        strategy: Strategy::Sequential,
        max_nodes: Some(100_000),
        ..PlannerConfig::default()
    }
}

/// driverlog_ipc8 p01 (15 goals, 5 drivers, 5 trucks), which the
/// plan-space searches solve only by ranking goals by abstraction: the
/// forward search's plan lifts into a valid plan whose actions overlap
/// (its makespan is far less than the sum of its durations).
#[test]
fn the_sequential_search_solves_driverlog_p01_with_a_partial_order_plan() {
    let m = corpus_model(
        "driverlog_ipc8",
        "driverlog_ipc8.dom.anml",
        "driverlog_ipc8.p01.pb.anml",
    );
    let plan = common::solve(&m, &sequential());
    let total: i64 = plan.actions.iter().map(|a| a.end - a.start).sum();
    assert!(plan.actions.len() > 50, "{}", plan.actions.len());
    assert!(
        2 * plan.makespan < total,
        "makespan {} of {total}",
        plan.makespan
    );
}

/// Required concurrency (the bomb is accessible only while it is lifted):
/// no sequence of whole actions reaches the goal, so the search gives up,
/// without claiming that no plan exists; the portfolio plans it.
#[test]
fn a_problem_that_needs_concurrency_is_not_called_unsolvable() {
    let m = model(&["defuse.anml".into()], &[common::DEFUSE.into()]);
    let outcome = planner::plan(&m, &sequential(), &mut |_| {}).unwrap();
    assert!(
        matches!(outcome, Outcome::LimitReached { .. }),
        "{outcome:?}"
    );
    let portfolio = PlannerConfig {
        max_nodes: Some(20_000),
        ..PlannerConfig::default()
    };
    common::solve(&m, &portfolio);
}
