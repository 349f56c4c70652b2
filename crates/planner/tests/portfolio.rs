//! The portfolios on corpus problems that their members solve in very
//! different numbers of nodes: the ranking portfolio on blocks (h_add) and
//! rovers (open flaws), interleaved, solves both within about twice the
//! better ranking's nodes; the strategy portfolio solves a logistics
//! hierarchy that depth-first dives solve and best-first does not, its
//! goals-first members solve a hiking and a satellite hierarchy, and the
//! member that ranks goals with tasks by time a machine-shop one; of a flat
//! problem's members, the dive that does not defer threats solves a
//! satellite problem, open flaws at weight 1 a blocks problem, and the
//! search that ranks goals by time another satellite problem.

mod common;

use anml_parser::Sources;
use planner::{Outcome, PlannerConfig, Ranking, Strategy};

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
    nodes_with(model, Strategy::BestFirst, ranking, max_nodes)
}

fn nodes_with(
    model: &chronicle::Model,
    strategy: Strategy,
    ranking: Ranking,
    max_nodes: u64,
) -> Option<u64> {
    let config = PlannerConfig {
        strategy,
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

#[test]
fn the_strategy_portfolio_solves_what_the_dives_solve() {
    let logistics = corpus_model(
        "logistics_ipc2-hier",
        "logistics_ipc2-hier.dom.anml",
        "logistics_ipc2-hier.p04-0.pb.anml",
    );
    let dive = nodes_with(&logistics, Strategy::DepthFirst, Ranking::HAdd, 1_000);
    assert!(dive.is_some());
    assert!(nodes_with(&logistics, Strategy::BestFirst, Ranking::Portfolio, 12_000).is_none());
    // Of the eight searches, the h_add dive does a quarter of a best-first
    // search's work per round, and its deep nodes cost more than their
    // shallow ones: the portfolio needs about 48 times its nodes at most
    // (3 214 against 193 in session 26, 3 225 in session 25; 3 530 in session 24, with tasks lasting at least their
    // shortest refinement; 4 411 against 210 in session 21, 10 025 before;
    // measured in release).
    let portfolio = nodes_with(&logistics, Strategy::Portfolio, Ranking::Portfolio, 12_000);
    assert!(portfolio.is_some_and(|n| n <= 48 * dive.unwrap_or(0)));
}

/// Whether the default portfolio solves the corpus problem within `budget`
/// expanded nodes.
fn portfolio_solves(folder: &str, domain: &str, problem: &str, budget: u64) -> bool {
    let model = corpus_model(folder, domain, problem);
    nodes_with(&model, Strategy::Portfolio, Ranking::Portfolio, budget).is_some()
}

/// The nodes to solve the corpus problem within `budget`, by best-first
/// search under `ranking` in the usual flaw order, then by the default
/// portfolio.
fn best_first_and_portfolio(
    (folder, domain, problem): (&str, &str, &str),
    ranking: Ranking,
    budget: u64,
) -> (Option<u64>, Option<u64>) {
    let model = corpus_model(folder, domain, problem);
    (
        nodes_with(&model, Strategy::BestFirst, ranking, budget),
        nodes_with(&model, Strategy::Portfolio, Ranking::Portfolio, budget),
    )
}

#[test]
fn the_portfolio_of_a_task_network_links_goals_first_in_one_search() {
    // hiking_ipc8-hier p1-2-8: the portfolio, whose fourth search selects
    // open goals before tasks, solves it in 1 856 nodes (session 26, with
    // a ninth search; 1 704 in session 25, 1 738 in session
    // 24, 2 510 in session 23, 2 876 in session 22, 2 835 in session 21; 7 866 in session 20, before unification
    // tests and revisions counted as work; 23 594 in session
    // 19, 80 088 in session 18, when the third search was the usual-order dive and not the
    // front-to-back one of an entirely hierarchical problem); no search in
    // the usual flaw order (h_add or open-flaws best-first or dive) does
    // within 60 000 (measured in release).
    assert!(portfolio_solves(
        "hiking_ipc8-hier",
        "hiking_ipc8-hier.dom.anml",
        "hiking_ipc8-hier.p1-2-8.pb.anml",
        90_000
    ));
}

#[test]
fn the_portfolio_of_a_task_network_has_a_bounded_dive_whose_goals_do_not_wait() {
    // satellite_ipc8-hier p02: the portfolio, whose fifth search is a
    // bounded dive with goals first, not waiting for tasks, solves it in
    // 3 626 nodes (sessions 25 and 26; 3 794 in session 24, 3 804 in session 23, 3 785 in session 22, 11 514 in session 20, 17 025 in
    // session 19, 18 797 in session 18). With a best-first search in its
    // place the portfolio did not in 20 s (144 572 nodes). Alone, in 10
    // s, neither that search as an unbounded dive (117 847 nodes) nor an unbounded goals-first dive
    // whose goals wait (11 248 nodes, depth 1 590) solved it (measured in
    // release).
    assert!(portfolio_solves(
        "satellite_ipc8-hier",
        "satellite_ipc8-hier.dom.anml",
        "satellite_ipc8-hier.p02.pb.anml",
        25_000
    ));
}

#[test]
fn the_portfolio_of_a_task_network_gives_its_exact_counts_search_full_turns() {
    // docks-hier hier.2: the portfolio's search that counts resolvers
    // exactly solved it alone in 4 640 nodes (an older figure), the
    // front-to-back search in 133 332 in session 25 and in 535 since session
    // 26 (goals filtered by their supporters, reachability of what φ0's
    // tasks bring in), when the portfolio solves it in 1 606 nodes; until
    // session 25 no other search of the portfolio did in 60 s. It solved
    // it in 23 536 nodes with
    // the exact counts on full turns (session 25; 46 056 in session 24, 74 762 in session 23, 79 695 in session 22, 69 306 in session 21, the
    // front-to-back search on four slices; 58 853 in session 20 on two, 48 914 in session 19; 46 732 in
    // session 18), in 138 242 on quarter turns in session 18 (measured in
    // release).
    assert!(portfolio_solves(
        "docks-hier",
        "hier.dom.anml",
        "hier.2.pb.anml",
        100_000
    ));
}

#[test]
fn the_portfolio_of_a_task_network_ranks_goals_with_tasks_by_time_in_one_search() {
    // saphari brackets.2: the portfolio, whose second search ranks open
    // goals with the unrefined tasks by the earliest time each is needed,
    // solves it in 4 637 nodes (that search alone in 1 247); best-first in
    // the usual flaw order, h_add and open flaws interleaved, does not
    // within 20 000, nor either alone (session 28, measured in release).
    // Until session 28 this test planned tms-hier p05, which best-first
    // now solves in 1 678 nodes: the STN narrows the kilns a fire's
    // duration allows.
    let (best_first, portfolio) = best_first_and_portfolio(
        (
            "saphari-brackets",
            "brackets.dom.anml",
            "brackets.2.pb.anml",
        ),
        Ranking::Portfolio,
        20_000,
    );
    assert!(best_first.is_none());
    assert!(portfolio.is_some());
}

#[test]
fn the_portfolio_of_a_flat_problem_has_a_dive_that_does_not_defer_threats() {
    // satellite_ipc4_timewindows p04: the dive that separates threats on
    // unbound arguments at once solves it in about 200 nodes; the searches
    // that defer them do not within 50 000 (measured in release, 8 s each).
    // The portfolio, where the four best-first searches do most expansions,
    // solves it in 13 244 (13 552 before session 27 gave it a tenth
    // search, idle here; 14 263 in session 20; 10 835 in session 19,
    // before the STN's work counted its remembered queries).
    assert!(portfolio_solves(
        "satellite_ipc4_timewindows",
        "satellite_ipc4_timewindows.dom.anml",
        "satellite_ipc4_timewindows.p04_pfile4.pb.anml",
        18_000
    ));
}

#[test]
fn the_portfolio_of_a_flat_problem_has_a_best_first_search_of_weight_one() {
    // blocks_ipc2 p05-1: open flaws at weight 1 solves it alone in 4 025
    // nodes; best-first at the default weight 3 does not within 100 000
    // nodes with either ranking (measured in release), and the portfolio
    // solves it in 941 since session 27, where its sequential search solves
    // it at its first turn (2 699 before, 2 731 in session 20, 16 391 in
    // session 19).
    let (best_first, portfolio) = best_first_and_portfolio(
        (
            "blocks_ipc2",
            "blocks_ipc2.dom.anml",
            "blocks_ipc2.p05-1.pb.anml",
        ),
        Ranking::Portfolio,
        20_000,
    );
    assert!(best_first.is_none());
    assert!(portfolio.is_some());
}

#[test]
fn the_portfolio_of_a_flat_problem_has_a_search_that_ranks_goals_by_time() {
    // satellite_ipc4_timewindows p05: h_add best-first with open goals
    // ranked by the earliest time they are needed solves it alone in
    // 0.03 s, on quarter turns in the portfolio in 4 663 nodes (4 630
    // before session 27's tenth search, idle here; 4 694 in
    // session 20, 10 384 in session 19); no other
    // search of the portfolio does in 8 s, and the portfolio without it
    // did not within 138 000 nodes (measured in release).
    let (best_first, portfolio) = best_first_and_portfolio(
        (
            "satellite_ipc4_timewindows",
            "satellite_ipc4_timewindows.dom.anml",
            "satellite_ipc4_timewindows.p05_pfile5.pb.anml",
        ),
        Ranking::HAdd,
        12_000,
    );
    assert!(best_first.is_none());
    assert!(portfolio.is_some());
}

#[test]
fn no_bake_is_tried_in_a_kiln_whose_firing_is_too_short_for_it() {
    // flat tms p05: `k0_8`, fired for 8 units, stays ready for 6, so no
    // bake of 7 or 15 fits in it. Since the reachability analysis drops the
    // ground actions whose conditions must last longer than any supporter's
    // value may (session 30), the portfolio solves it in 7 664 nodes; before,
    // not within 20 000 (24–27 s at 60 s; measured in release).
    assert!(portfolio_solves(
        "tms",
        "tmsflat.dom.anml",
        "tmsflat.p05.pb.anml",
        20_000
    ));
}

#[test]
fn the_bounded_dive_of_a_task_network_not_all_motivated_takes_two_slices() {
    // satellite_ipc8-hier p04: the bounded goals-first dive solves it (alone
    // in 1 145 nodes); the portfolio, which gives it two slices when the
    // problem's actions are not all motivated, in 3 454 nodes, and in 5 608
    // with one slice (session 30, measured in release).
    assert!(portfolio_solves(
        "satellite_ipc8-hier",
        "satellite_ipc8-hier.dom.anml",
        "satellite_ipc8-hier.p04.pb.anml",
        4_500
    ));
}
