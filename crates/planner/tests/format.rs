//! The plan JSON of `docs/plan-format.md`, on a two-move plan.

mod common;

use common::{domains, solve};
use planner::{FORMAT_VERSION, Outcome, PlannerConfig};

#[test]
fn a_plan_serializes_to_the_documented_json() {
    let m = domains::chain(2, 2, None, 3);
    let mut plan = solve(&m, &PlannerConfig::default());
    // Wall time varies from run to run.
    plan.stats.elapsed_seconds = 0.0;
    assert_eq!(plan.format_version, FORMAT_VERSION);
    insta::assert_json_snapshot!(Outcome::Solved(Box::new(plan)));
}

#[test]
fn other_outcomes_carry_their_status_and_statistics() {
    let m = domains::chain(3, 3, Some(2), 3);
    let outcome = planner::plan(&m, &PlannerConfig::default(), &mut |_| {}).unwrap();
    let json = serde_json::to_value(&outcome).unwrap();
    assert_eq!(json["status"], "unsolvable");
    assert!(json["stats"]["nodes_expanded"].as_u64().unwrap() >= 1);
}

/// The violations of `docs/plan.schema.json` by `json`.
fn schema_violations(json: &serde_json::Value) -> Vec<String> {
    let text = include_str!("../../../docs/plan.schema.json");
    let schema: serde_json::Value = serde_json::from_str(text).expect("the schema is JSON");
    let validator = jsonschema::validator_for(&schema).expect("the schema is valid");
    validator
        .iter_errors(json)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect()
}

#[test]
fn every_outcome_conforms_to_the_json_schema() {
    let flat = solve(&domains::chain(2, 2, None, 3), &PlannerConfig::default());
    // Hierarchical, with a contingent duration.
    let hierarchical = solve(&domains::signal(), &PlannerConfig::default());
    assert!(!hierarchical.hierarchy.is_empty());
    let unsolvable = planner::plan(
        &domains::chain(3, 3, Some(2), 3),
        &PlannerConfig::default(),
        &mut |_| {},
    )
    .unwrap();
    let limited = planner::plan(
        &domains::gripper(4),
        &PlannerConfig {
            max_nodes: Some(3),
            ..PlannerConfig::default()
        },
        &mut |_| {},
    )
    .unwrap();
    assert!(matches!(limited, Outcome::LimitReached { .. }));
    for outcome in [
        Outcome::Solved(Box::new(flat)),
        Outcome::Solved(Box::new(hierarchical)),
        unsolvable,
        limited,
    ] {
        let json = serde_json::to_value(&outcome).unwrap();
        let violations = schema_violations(&json);
        assert!(violations.is_empty(), "{violations:#?}\n{json:#}");
    }
}

#[test]
fn the_schema_rejects_what_the_format_forbids() {
    let plan = solve(&domains::chain(2, 2, None, 3), &PlannerConfig::default());
    let good = serde_json::to_value(Outcome::Solved(Box::new(plan))).unwrap();
    let mut negative_time = good.clone();
    negative_time["actions"][0]["start"] = serde_json::json!(-1);
    let mut unknown_field = good.clone();
    unknown_field["actions"][0]["colour"] = serde_json::json!("red");
    let mut missing_stnu = good.clone();
    missing_stnu.as_object_mut().unwrap().remove("stnu");
    let mut wrong_version = good;
    wrong_version["format_version"] = serde_json::json!(2);
    for bad in [negative_time, unknown_field, missing_stnu, wrong_version] {
        assert!(!schema_violations(&bad).is_empty(), "{bad:#}");
    }
}
