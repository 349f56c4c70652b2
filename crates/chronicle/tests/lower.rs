//! Lowering the seed's DWR example (examples/dwr/): templates, methods and φ0
//! as the seed writes them, in its notation.

use std::fs;
use std::path::Path;

use anml_parser::{Sources, parse};
use chronicle::{Model, ModelStats, Printer, lower};

fn lower_example(names: &[&str]) -> Model {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/dwr");
    let mut sources = Sources::new();
    let mut documents = Vec::new();
    for name in names {
        let text = fs::read_to_string(dir.join(name)).expect("example file");
        let id = sources.add(*name, text);
        let parsed = parse(id, sources.text(id));
        assert!(!parsed.has_errors(), "{:?}", parsed.diagnostics);
        documents.push(parsed.document);
    }
    let lowered = lower(&documents);
    assert!(lowered.diagnostics.is_empty(), "{:?}", lowered.diagnostics);
    lowered.model.expect("a model")
}

/// Lowers one ANML text that parses and lowers without diagnostics.
fn lower_text(name: &str, text: &str) -> Model {
    let mut sources = Sources::new();
    let id = sources.add(name, text);
    let parsed = parse(id, sources.text(id));
    assert!(!parsed.has_errors(), "{:?}", parsed.diagnostics);
    let lowered = lower(&[parsed.document]);
    assert!(lowered.diagnostics.is_empty(), "{:?}", lowered.diagnostics);
    lowered.model.expect("a model")
}

fn action(model: &Model, name: &str) -> String {
    let a = model.action(model.action_by_name(name).expect("action"));
    let p = Printer::new(model, &a.chronicle);
    format!(
        "{name}: duration {}\n{}",
        p.constraint(&a.duration_constraint()),
        p.chronicle()
    )
}

fn method(model: &Model, name: &str) -> String {
    let m = model
        .methods()
        .iter()
        .find(|m| m.name == name)
        .expect("method");
    format!("{name}:\n{}", Printer::new(model, &m.chronicle).chronicle())
}

#[test]
fn dwr_lowers_as_the_seed_writes_it() {
    let model = lower_example(&["dwr.dom.anml", "dwr.pb.anml"]);
    insta::assert_snapshot!(
        "dwr",
        [
            action(&model, "leave"),
            action(&model, "navigate"),
            action(&model, "uncover"),
            method(&model, "move.1"),
            method(&model, "bring.0"),
            format!("φ0:\n{}", Printer::new(&model, model.problem()).chronicle()),
        ]
        .join("\n")
    );
    assert_eq!(
        ModelStats::of(&model),
        ModelStats {
            // Location, Dock, Waypoint, Occupant, Holder, Robot, Crane, Pile,
            // Ship, Cargo, Container.
            types: 11,
            // 4 docks, 4 waypoints, 2 robots, 4 cranes, 4 piles, ship1, 2
            // containers, empty, nobody, at_sea.
            objects: 24,
            state_variables: 8,
            // 7 primitives and move, uncover, load, unload, bring.
            action_templates: 12,
            // move 2, uncover 2, load, unload, bring.
            methods: 7,
            // 28 initial values and events, 2 goals.
            problem_assertions: 30,
        }
    );
}

#[test]
fn dwr_contingent_has_contingent_navigation_and_departure() {
    let model = lower_example(&["dwr-contingent.dom.anml", "dwr-contingent.pb.anml"]);
    insta::assert_snapshot!(
        "dwr_contingent",
        [
            action(&model, "navigate"),
            format!("φ0:\n{}", Printer::new(&model, model.problem()).chronicle()),
        ]
        .join("\n")
    );
}

/// FAPE constructs beyond DWR: `forall`, `ordered`, named and contingent
/// timepoints, `in {..}` with variables, a negated rigid relation (closed
/// world), a derived duration, an unlabelled subtask, POSTNU annotations.
#[test]
fn fape_constructs_lower_as_documented() {
    let text = "\
type Room;
type Robot with { variable Room at; constant Room home; };
instance Room r1, r2, r3;
instance Robot bob;
constant boolean door(Room a, Room b);
constant integer length(Room a);
predicate lit(Room r);
door(r1, r2) := true;
length(r1) := 60; length(r2) := 90; length(r3) := 30;
bob.home := r1;
forall(Room r) { [start] lit(r) := false; };
action go(Robot x, Room a, Room b) {
  duration := length(a) / 30;
  not door(a, b);
  b in { x.home, a };
  [all] x.at == a :-> b;
};
action tour(Robot x) {
  :decomposition {
    [all] ordered(go(x, r1, r2), g : go(x, r2, r3));
    [end(g)] lit(r3) == true;
  };
};
[start] bob.at := r1;
[t] lit(r2) := true;
t :in start + [5, 10];
::(observation_conditions(t) { [t] lit(r1) == false; })
tour(bob);
";
    let model = lower_text("fape.anml", text);
    insta::assert_snapshot!(chronicle::model_listing(&model));
    assert_eq!(model.execution_annotations().len(), 1);
}

#[test]
fn unlabelled_subtasks_of_one_task_get_distinct_timepoint_names() {
    // tms-hier's makeStructure has two unlabelled bakeAndTreatPiece
    // subtasks: their timepoints once shared names, and a plan's network
    // (which names timepoints after them) could not be rebuilt.
    let text = "\
type Piece;
instance Piece p, q;
action bake(Piece x) { duration := 2; };
action both(Piece x, Piece y) {
  [all] contains bake(x);
  [all] contains bake(y);
};
both(p, q);
";
    let model = lower_text("two.anml", text);
    let both = model.action(model.action_by_name("both").expect("action"));
    let names: Vec<&str> = both
        .chronicle
        .timepoints
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "start",
            "end",
            "start(bake)",
            "end(bake)",
            "start(bake#2)",
            "end(bake#2)"
        ]
    );
}
