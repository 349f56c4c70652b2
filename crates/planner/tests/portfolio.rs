//! The portfolio ranking on two corpus problems that the two rankings find
//! in very different numbers of nodes (blocks: h_add; rovers: open flaws):
//! interleaved, both are solved within about twice the better one's nodes.

mod common;

use anml_parser::Sources;
use planner::{Outcome, PlannerConfig, Ranking};

fn corpus_model(folder: &str, domain: &str, problem: &str) -> chronicle::Model {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/corpus/fape/");
    let mut sources = Sources::new();
    let ids: Vec<_> = [domain, problem]
        .iter()
        .map(|f| {
            let path = format!("{dir}{folder}/{f}");
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
            sources.add(path, text)
        })
        .collect();
    chronicle::parse_and_lower(&sources, &ids)
        .model
        .expect("a corpus model")
}

fn nodes_to_solve(model: &chronicle::Model, ranking: Ranking, max_nodes: u64) -> Option<u64> {
    let config = PlannerConfig {
        ranking,
        max_nodes: Some(max_nodes),
        ..PlannerConfig::default()
    };
    match planner::plan(model, &config, &mut |_| {}).unwrap() {
        Outcome::Solved(plan) => {
            common::check_solution(model, &plan, &config);
            Some(plan.stats.nodes_expanded)
        }
        _ => None,
    }
}

#[test]
fn the_portfolio_solves_what_either_ranking_solves() {
    let blocks = corpus_model(
        "blocks_ipc2",
        "blocks_ipc2.dom.anml",
        "blocks_ipc2.p04-0.pb.anml",
    );
    let rovers = corpus_model(
        "rovers_ipc5",
        "rovers_ipc5.dom.anml",
        "rovers_ipc5.p01.pb.anml",
    );
    let budget = 2_000;
    assert!(nodes_to_solve(&blocks, Ranking::HAdd, budget).is_some());
    assert!(nodes_to_solve(&blocks, Ranking::OpenFlaws, budget).is_none());
    assert!(nodes_to_solve(&rovers, Ranking::OpenFlaws, budget).is_some());
    assert!(nodes_to_solve(&rovers, Ranking::HAdd, budget).is_none());
    for model in [&blocks, &rovers] {
        assert!(nodes_to_solve(model, Ranking::Portfolio, 2 * budget).is_some());
    }
}
