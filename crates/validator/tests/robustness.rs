//! The validator never panics: on any text read as a plan, and on plans of
//! the planner with any of their values replaced (numbers by any integer,
//! names by unknown ones, lists emptied), it answers a report or an input
//! error.

use std::sync::OnceLock;

use anml_parser::Sources;
use chronicle::Model;
use planner::PlannerConfig;
use proptest::prelude::*;
use serde_json::Value;
use validator::{Controllability, Options, PlanInput};

/// A hierarchical model with a contingent duration, and a flat one.
const MODELS: [&str; 2] = [
    "type Place;\ninstance Place a, b, c;\nfluent Place at;\n\
     action step(Place x, Place y) {\n  motivated;\n  duration :in [1, 4];\n  [all] at == x :-> y;\n};\n\
     action trip(Place x, Place y, Place z) {\n  :decomposition {\n    [all] ordered(s1 : step(x, y), s2 : step(y, z));\n  };\n};\n\
     [start] at := a;\n[all] trip(a, b, c);\n",
    "type Place;\ninstance Place a, b, c;\nfluent Place at;\n\
     constant boolean road(Place x, Place y);\nroad(a, b) := true;\nroad(b, c) := true;\n\
     action go(Place x, Place y) {\n  duration := 2;\n  road(x, y);\n  [all] at == x :-> y;\n};\n\
     [start] at := a;\n[end] at == c;\n",
];

struct Solved {
    model: Model,
    plan: Value,
}

fn solved() -> &'static [Solved] {
    static SOLVED: OnceLock<Vec<Solved>> = OnceLock::new();
    SOLVED.get_or_init(|| {
        MODELS
            .iter()
            .map(|text| {
                let mut sources = Sources::new();
                let file = sources.add("m.anml", *text);
                let model = chronicle::parse_and_lower(&sources, &[file])
                    .model
                    .expect("a model");
                let outcome = planner::plan(&model, &PlannerConfig::default(), &mut |_| {})
                    .expect("plannable");
                let plan = serde_json::to_value(&outcome).expect("JSON");
                let input = PlanInput::from_json(&plan.to_string()).expect("a plan");
                let report =
                    validator::validate(&model, &input, &options(Controllability::Dynamic))
                        .expect("readable");
                assert!(report.is_valid(), "{:#?}", report.failures);
                Solved { model, plan }
            })
            .collect()
    })
}

/// Every leaf (and list) of a JSON value, as paths of keys and indices.
fn paths(v: &Value, at: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                at.push(k.clone());
                paths(x, at, out);
                at.pop();
            }
        }
        Value::Array(a) => {
            out.push(at.clone());
            for (i, x) in a.iter().enumerate() {
                at.push(i.to_string());
                paths(x, at, out);
                at.pop();
            }
        }
        _ => out.push(at.clone()),
    }
}

fn at_path<'v>(v: &'v mut Value, path: &[String]) -> Option<&'v mut Value> {
    path.iter().try_fold(v, |v, key| match v {
        Value::Object(m) => m.get_mut(key),
        Value::Array(a) => key.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
        _ => None,
    })
}

/// What replaces a value: mostly one of the same JSON type (so that the
/// plan still reads and the checks, not the reader, meet the corruption).
#[derive(Clone, Debug)]
struct Replacement {
    int: i64,
    name: &'static str,
    /// 0: `null`, whatever the value was.
    choice: u8,
}

fn replacement() -> impl Strategy<Value = Replacement> {
    (
        prop_oneof![any::<i64>(), -3i64..40],
        prop::sample::select(vec!["a", "b", "c", "zz", "go", "step", "trip.0", "a0.end"]),
        0u8..10,
    )
        .prop_map(|(int, name, choice)| Replacement { int, name, choice })
}

fn replace(v: &Value, r: &Replacement) -> Value {
    if r.choice == 0 {
        return Value::Null;
    }
    match v {
        Value::Number(_) | Value::Null => Value::from(r.int),
        Value::String(_) => Value::from(r.name),
        Value::Bool(b) => Value::Bool(!b),
        Value::Array(_) => Value::Array(Vec::new()),
        Value::Object(_) => v.clone(),
    }
}

fn options(controllability: Controllability) -> Options<'static> {
    Options {
        controllability,
        sources: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn any_text_is_a_plan_or_an_input_error(text in "(\\PC{0,40}\n){0,4}|[0-9: ()\\[\\]a-z.\n-]{0,60}") {
        for s in solved() {
            if let Ok(plan) = PlanInput::parse(&text) {
                let _ = validator::validate(&s.model, &plan, &options(Controllability::Dynamic));
            }
        }
    }

    #[test]
    fn any_corruption_of_a_plan_is_judged_without_panic(
        which in 0..MODELS.len(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), replacement()), 1..6),
    ) {
        let s = &solved()[which];
        let mut plan = s.plan.clone();
        for (index, r) in edits {
            let mut all = Vec::new();
            paths(&plan, &mut Vec::new(), &mut all);
            let path = index.get(&all).clone();
            if let Some(v) = at_path(&mut plan, &path) {
                *v = replace(v, &r);
            }
        }
        // Most corruptions still read (a wrong number, an unknown name, an
        // empty list); the others are input errors of the reader.
        if let Ok(input) = PlanInput::from_json(&plan.to_string()) {
            for c in [Controllability::None, Controllability::Dynamic] {
                let _ = validator::validate(&s.model, &input, &options(c));
            }
        }
    }
}
