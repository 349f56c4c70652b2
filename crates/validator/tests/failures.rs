//! What the validator reports on small models: the subject, time, expected
//! and found values and the source span of each kind of failure, the
//! controllability verdict, and the input errors.

use anml_parser::{Document, Sources, Span};
use chronicle::Model;
use planner::{Outcome, PlannerConfig};
use validator::{Controllability, FailureKind, Options, PlanInput, Report, SourceMap, Subject};

/// A model read from one text, with its syntax tree.
struct Written {
    sources: Sources,
    documents: Vec<Document>,
    model: Model,
}

fn written(text: &str) -> Written {
    let mut sources = Sources::new();
    let file = sources.add("model.anml", text);
    let parsed = anml_parser::parse(file, sources.text(file));
    assert!(!parsed.has_errors(), "{:?}", parsed.diagnostics);
    let lowered = chronicle::lower(std::slice::from_ref(&parsed.document));
    let model = lowered
        .model
        .unwrap_or_else(|| panic!("no model: {:?}", lowered.diagnostics));
    Written {
        sources,
        documents: vec![parsed.document],
        model,
    }
}

impl Written {
    fn validate(&self, plan: &str, controllability: Controllability) -> Report {
        let map = SourceMap::new(&self.documents);
        let plan = PlanInput::parse(plan).expect("a readable plan");
        validator::validate(
            &self.model,
            &plan,
            &Options {
                controllability,
                sources: Some(&map),
            },
        )
        .expect("a plan that suits the problem")
    }

    fn text(&self, span: Span) -> &str {
        &self.sources.text(span.file)[span.range()]
    }

    /// The planner's plan as JSON.
    fn plan(&self, controllability: planner::Controllability) -> String {
        let config = PlannerConfig {
            controllability,
            max_nodes: Some(1000),
            ..PlannerConfig::default()
        };
        let outcome = planner::plan(&self.model, &config, &mut |_| {}).expect("plannable");
        assert!(matches!(outcome, Outcome::Solved(_)), "{outcome:?}");
        serde_json::to_string(&outcome).expect("JSON")
    }
}

const GO: &str = "type Place;\ninstance Place a, b, c;\nfluent Place at;\n\
    constant boolean road(Place x, Place y);\nroad(a, b) := true;\nroad(b, c) := true;\n\
    action go(Place x, Place y) {\n  duration := 2;\n  road(x, y);\n  [all] at == x :-> y;\n};\n\
    [start] at := a;\n[end] at == c;\n";

#[test]
fn an_unmet_goal_names_the_goal_its_value_and_the_action_that_set_another() {
    let m = written(GO);
    let report = m.validate("0: (go a b) [2]\n", Controllability::Dynamic);
    let [f] = report.failures.as_slice() else {
        panic!("{:#?}", report.failures);
    };
    assert_eq!(f.kind, FailureKind::Unsupported);
    assert_eq!(f.subject, Subject::Problem);
    assert_eq!(f.time, Some(2));
    assert_eq!(f.ground.as_deref(), Some("[2] at = c"));
    assert_eq!(f.expected.as_deref(), Some("at = c"));
    assert_eq!(
        f.found.as_deref(),
        Some("at = b, set at 2 by action 0 `go`")
    );
    assert_eq!(m.text(f.span.expect("a span")), "[end] at == c;");
}

#[test]
fn a_missing_table_row_and_a_wrong_duration_point_at_their_statements() {
    let m = written(GO);
    let report = m.validate("0: (go a c) [3]\n", Controllability::Dynamic);
    let kinds: Vec<FailureKind> = report.failures.iter().map(|f| f.kind).collect();
    assert_eq!(kinds, [FailureKind::Constraint, FailureKind::Duration]);
    let (road, duration) = (&report.failures[0], &report.failures[1]);
    assert_eq!(m.text(road.span.expect("span")), "road(x, y);");
    assert_eq!(road.found.as_deref(), Some("no value for road(a, c)"));
    assert_eq!(m.text(duration.span.expect("span")), "duration := 2;");
    assert_eq!(
        (duration.expected.as_deref(), duration.found.as_deref()),
        (Some("[2, 2]"), Some("3"))
    );
}

#[test]
fn unknown_names_are_failures_of_their_action() {
    let m = written(GO);
    let report = m.validate(
        "0: (fly a c) [2]\n2: (go a z) [2]\n",
        Controllability::Dynamic,
    );
    let kinds: Vec<(FailureKind, &Subject)> = report
        .failures
        .iter()
        .map(|f| (f.kind, &f.subject))
        .collect();
    let fly = Subject::Action {
        id: 0,
        name: Some("fly".into()),
    };
    let go = Subject::Action {
        id: 1,
        name: Some("go".into()),
    };
    assert!(
        kinds.contains(&(FailureKind::UnknownAction, &fly)),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&(FailureKind::UnknownValue, &go)),
        "{kinds:?}"
    );
}

#[test]
fn json_and_ipc_of_one_plan_get_the_same_verdict() {
    let m = written(GO);
    let json = m.plan(planner::Controllability::Dynamic);
    assert!(m.validate(&json, Controllability::Dynamic).is_valid());
    assert!(
        m.validate(
            "0: (go a b) [2]\n2: (go b c) [2]\n",
            Controllability::Dynamic
        )
        .is_valid()
    );
}

const WORK: &str = "fluent boolean done;\n\
    action work() {\n  duration :in [1, 10];\n  [end] done := true;\n};\n\
    [start] done := false;\n[end] done == true;\n";

#[test]
fn a_contingent_duration_squeezed_by_a_deadline_is_not_controllable() {
    let m = written(&format!("{WORK}end <= start + 5;\n"));
    let json = m.plan(planner::Controllability::None);
    let relaxed = m.validate(&json, Controllability::None);
    assert!(relaxed.is_valid(), "{:#?}", relaxed.failures);
    let c = relaxed
        .controllability
        .expect("a plan with a contingent link");
    assert_eq!(c.contingent_links, 1);
    assert!(!c.pseudo_controllable && !c.dynamically_controllable);
    let strict = m.validate(&json, Controllability::Dynamic);
    let kinds: Vec<FailureKind> = strict.failures.iter().map(|f| f.kind).collect();
    assert_eq!(
        kinds,
        [
            FailureKind::NotControllable,
            FailureKind::NotPseudoControllable
        ]
    );
    assert!(
        strict.failures[0].names(&Subject::Action { id: 0, name: None }),
        "{:#?}",
        strict.failures
    );
}

#[test]
fn a_contingent_duration_with_room_is_controllable() {
    let m = written(WORK);
    let json = m.plan(planner::Controllability::Dynamic);
    let report = m.validate(&json, Controllability::Dynamic);
    assert!(report.is_valid(), "{:#?}", report.failures);
    let c = report
        .controllability
        .expect("a plan with a contingent link");
    assert!(c.pseudo_controllable && c.dynamically_controllable);
    // IPC text has no STNU: the verdict is on the dispatch only, and said so.
    let ipc = m.validate("0: (work) [1]\n", Controllability::Dynamic);
    assert!(ipc.is_valid(), "{:#?}", ipc.failures);
    assert!(ipc.controllability.is_none());
    assert!(
        ipc.notes.iter().any(|n| n.contains("controllability")),
        "{:?}",
        ipc.notes
    );
}

const TASKS: &str = "type Place;\ninstance Place a, b;\nfluent Place at;\n\
    action step(Place x, Place y) {\n  motivated;\n  [all] at == x :-> y;\n};\n\
    action trip(Place x, Place y) {\n  :decomposition {\n    [all] s : step(x, y);\n  };\n};\n\
    [start] at := a;\n[all] trip(a, b);\n";

#[test]
fn tasks_refined_by_nothing_and_unmotivated_actions_are_named() {
    let m = written(TASKS);
    let json = m.plan(planner::Controllability::Dynamic);
    assert!(m.validate(&json, Controllability::Dynamic).is_valid());
    let mut plan: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let actions = plan["actions"].as_array_mut().expect("actions");
    let step = actions
        .iter()
        .position(|a| a["name"] == "step")
        .expect("a step");
    // A second, unmotivated step, and the first one's task left unrefined.
    let mut extra = actions[step].clone();
    extra["id"] = 7.into();
    actions.push(extra);
    let id = actions[step]["id"].clone();
    actions.remove(step);
    let text = plan.to_string();
    let report = m.validate(&text, Controllability::Dynamic);
    let step_task = report
        .failures
        .iter()
        .find(|f| f.kind == FailureKind::UnrefinedTask)
        .expect("the step task is unrefined");
    assert_eq!(
        step_task.subject,
        Subject::Action {
            id: id.as_u64().expect("id") as usize,
            name: None
        }
    );
    assert_eq!(m.text(step_task.span.expect("span")), "s : step(x, y)");
    assert!(
        report
            .failures
            .iter()
            .any(|f| f.kind == FailureKind::Unmotivated
                && f.subject
                    == Subject::Action {
                        id: 7,
                        name: Some("step".into())
                    }),
        "{:#?}",
        report.failures
    );
    let e = validator::validate(
        &m.model,
        &PlanInput::from_ipc("0: (step a b) [1]\n").expect("IPC"),
        &Options::default(),
    )
    .expect_err("IPC text for a hierarchical problem");
    assert!(e.message.contains("hierarchical"), "{e}");
}
