//! Small ANML models for resolvers and analyses that the Rust-built models
//! do not exercise: a `motivated` primitive inserted as a supporter and given
//! a new parent (or none possible), a subtask placed outside its action's
//! interval, conditions that wait for open tasks only while those may
//! support them in time, required concurrency (an effect that needs a
//! condition coming after it), tasks of φ0 with fixed intervals, which end
//! within the plan, and new supporters, which change the value they give
//! unless they also change something else.

mod common;

use anml_parser::Sources;
use chronicle::Model;
use common::{primitives, solve};
use planner::{Outcome, PlannerConfig, Refinement};

fn model(text: &str) -> Model {
    let mut sources = Sources::new();
    let id = sources.add("test.anml", text);
    let lowered = chronicle::parse_and_lower(&sources, &[id]);
    let errors: Vec<_> = lowered
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    lowered.model.expect("a model")
}

/// φ0's partial plan (controllability ignored) and its open goal.
fn open_goal(m: &Model) -> (planner::PartialPlan<'_>, planner::Flaw) {
    let mut pp = planner::PartialPlan::new(m, planner::Controllability::None)
        .unwrap()
        .unwrap();
    let goal = pp
        .flaws()
        .into_iter()
        .find(|f| matches!(f, planner::Flaw::UnsupportedAssertion(_)))
        .expect("the goal is open");
    (pp, goal)
}

fn config() -> PlannerConfig {
    PlannerConfig {
        max_nodes: Some(20_000),
        ..PlannerConfig::default()
    }
}

/// `put` is motivated and only `job` has it as a subtask: the goal is
/// supported by a new `put`, which gets a new `job` as its parent.
const MOTIVATED: &str = "
type Item;
predicate placed(Item i);
predicate ready(Item i);
action put(Item i) {
  motivated;
  duration := 2;
  [all] ready(i) == true;
  [end] placed(i) := true;
};
action job(Item i) {
  [all] contains p : put(i);
};
instance Item a, b;
[start] { ready(a) := true; ready(b) := false; placed(a) := false; placed(b) := false; };
[end] placed(a) == true;
";

#[test]
fn a_motivated_supporter_gets_a_new_parent() {
    let m = model(MOTIVATED);
    let plan = solve(&m, &config());
    assert_eq!(primitives(&plan), vec!["put(a)"]);
    let job = plan
        .actions
        .iter()
        .find(|a| a.name == "job")
        .expect("a job");
    let put = plan.actions.iter().find(|a| a.name == "put").unwrap();
    assert!(job.start <= put.start && put.end <= job.end, "{plan:#?}");
    // The inserted parent is in the hierarchy with the put as its child.
    let node = plan
        .hierarchy
        .iter()
        .find(|n| n.task == "job")
        .expect("the inserted job is a root of the hierarchy");
    assert!(node.inserted);
    let Refinement::Action { subtasks, .. } = &node.refinement else {
        panic!("job is refined into put: {node:?}");
    };
    assert!(matches!(
        subtasks[..],
        [ref s] if s.task == "put" && matches!(s.refinement, Refinement::Action { action, ref subtasks } if action == put.id && subtasks.is_empty())
    ));
}

#[test]
fn a_motivated_supporter_without_a_possible_parent_is_unsolvable() {
    // `job` can only take item b, which is not ready.
    let text = MOTIVATED.replace("action job(Item i) {", "action job(Item i) {\n  i == b;");
    let m = model(&text);
    let outcome = planner::plan(&m, &config(), &mut |_| {}).unwrap();
    assert!(matches!(outcome, Outcome::Unsolvable { .. }), "{outcome:?}");
}

#[test]
fn a_motivated_supporter_no_task_can_bring_in_is_not_inserted() {
    // `job` is motivated too and nothing has it as a subtask: neither a new
    // `put` nor a new `job` could ever refine a task, so the goal has no
    // resolver and φ0 alone proves it.
    let text = MOTIVATED.replace("action job(Item i) {", "action job(Item i) {\n  motivated;");
    let m = model(&text);
    let (mut pp, goal) = open_goal(&m);
    assert_eq!(pp.resolvers(&goal), vec![]);
    let outcome = planner::plan(&m, &config(), &mut |_| {}).unwrap();
    assert!(matches!(outcome, Outcome::Unsolvable { .. }), "{outcome:?}");
}

/// A robot walks down a corridor of rooms by a recursive method: one move,
/// then the rest of the way. `[start] loc == here` names the room it leaves.
const CORRIDOR: &str = "
type Room;
variable Room loc;
constant boolean next(Room a, Room b);
action move(Room a, Room b) {
  motivated;
  duration := 3;
  next(a, b);
  [all] loc == a :-> b;
};
action walk(Room target) {
  motivated;
  :decomposition { [all] loc == target; };
  :decomposition {
    constant Room here;
    constant Room there;
    here != target;
    next(here, there);
    [start] loc == here;
    [all] ordered(m : move(here, there), w : walk(target));
  };
};
instance Room r0, r1, r2, r3, r4, r5;
next(r0, r1) := true; next(r1, r2) := true; next(r2, r3) := true;
next(r3, r4) := true; next(r4, r5) := true;
[start] loc := r0;
[all] contains walk(r5);
";

#[test]
fn a_condition_no_open_task_can_support_in_time_is_a_flaw_at_once() {
    use planner::{Controllability, Flaw, PartialPlan, Resolver};
    let m = model(CORRIDOR);
    let mut pp = PartialPlan::new(&m, Controllability::None)
        .unwrap()
        .unwrap();
    assert_eq!(pp.flaws(), vec![Flaw::UnrefinedTask(0)]);
    let recurse = pp.resolvers(&Flaw::UnrefinedTask(0))[1].clone();
    assert!(matches!(recurse, Resolver::Refine { .. }));
    assert!(pp.apply(&recurse));
    // `[start] loc == here` cannot be supported by the new subtasks: they
    // start no earlier, and a move's new location comes 3 units after its
    // start. So it is a flaw now, although open tasks change `loc`; its
    // link to φ0's `loc := r0` binds `here` before the recursion goes on.
    let flaws = pp.flaws();
    let open: Vec<&Flaw> = flaws
        .iter()
        .filter(|f| matches!(f, Flaw::UnsupportedAssertion(_)))
        .collect();
    assert_eq!(open.len(), 1, "{flaws:?}");
    assert!(flaws.contains(&Flaw::UnrefinedTask(1)));
    let plan = solve(&m, &config());
    let moves = |plan: &planner::Plan| -> Vec<String> {
        primitives(plan)
            .into_iter()
            .filter(|a| a.starts_with("move"))
            .collect()
    };
    assert_eq!(
        moves(&plan),
        ["r0", "r1", "r2", "r3", "r4"]
            .iter()
            .zip(["r1", "r2", "r3", "r4", "r5"])
            .map(|(a, b)| format!("move({a}, {b})"))
            .collect::<Vec<_>>()
    );
}

/// The corridor whose recursive method also asks that the robot be at the
/// target at its end, and the number of open goals listed once φ0's task is
/// refined by that method, with goals waiting for tasks or not.
fn corridor_with_end_condition(goals_wait: bool) -> (Model, usize) {
    use planner::{Controllability, Flaw, PartialPlan};
    let text = CORRIDOR.replace(
        "[start] loc == here;",
        "[start] loc == here;\n    [end] loc == target;",
    );
    let m = model(&text);
    let open = {
        let mut pp = PartialPlan::new(&m, Controllability::None)
            .unwrap()
            .unwrap();
        pp.set_goals_wait(goals_wait);
        let recurse = pp.resolvers(&Flaw::UnrefinedTask(0))[1].clone();
        assert!(pp.apply(&recurse));
        pp.flaws()
            .into_iter()
            .filter(|f| matches!(f, Flaw::UnsupportedAssertion(_)))
            .count()
    };
    (m, open)
}

#[test]
fn a_condition_an_open_task_may_still_support_waits() {
    // The open `walk` subtask may still move the robot to the target, so
    // the condition at the method's end waits while the one at its start
    // is a flaw.
    let (m, open) = corridor_with_end_condition(true);
    assert_eq!(open, 1);
    let plan = solve(&m, &config());
    let moves = primitives(&plan)
        .into_iter()
        .filter(|a| a.starts_with("move"))
        .count();
    assert_eq!(moves, 5);
}

#[test]
fn with_goals_not_waiting_a_condition_an_open_task_may_support_is_a_flaw() {
    // In the flaw order of the portfolio's member whose goals do not wait,
    // both conditions are flaws at once.
    assert_eq!(corridor_with_end_condition(false).1, 2);
}

/// A visa obtained before the trip: `getVisa` has no annotation, so only
/// `end(getVisa) < start` places it, before the action.
const BEFORE: &str = "
type Country;
variable Country in;
predicate visa(Country c);
action ask(Country c) { duration := 5; motivated; [end] visa(c) := true; };
action travel(Country a, Country b) {
  duration := 10;
  [all] in == a :-> b;
  [start] visa(b) == true;
  getVisa : ask(b);
  end(getVisa) < start;
};
instance Country fr, us;
[start] { in := fr; visa(fr) := true; visa(us) := false; };
[end] in == us;
";

#[test]
fn an_unannotated_subtask_may_lie_before_its_action() {
    let m = model(BEFORE);
    let plan = solve(&m, &config());
    let ask = plan.actions.iter().find(|a| a.name == "ask").unwrap();
    let travel = plan.actions.iter().find(|a| a.name == "travel").unwrap();
    assert!(ask.end < travel.start, "{plan:#?}");
}

/// Required concurrency ([`common::DEFUSE`]): a non-temporal relaxation
/// finds `defused` unreachable (lift needs defusing, which needs the lift).
#[test]
fn required_concurrency_is_planned() {
    let m = model(common::DEFUSE);
    let plan = solve(&m, &config());
    let lift = plan.actions.iter().find(|a| a.name == "lift").unwrap();
    let defuse = plan.actions.iter().find(|a| a.name == "defuse").unwrap();
    assert!(
        lift.start < defuse.start && defuse.end < lift.end,
        "{plan:#?}"
    );
}

/// Two docks open at fixed times, as `dockpile` in FAPE's docks-full-hier
/// p5b: the later one ends after everything else the plan needs. φ0's end
/// must still come after it (the validator's horizon): the planner used to
/// leave φ0's own tasks unbounded by φ0's end and scheduled that end at 20.
const FIXED_TASKS: &str = "
type Pile;
predicate available(Pile p);
predicate used(Pile p);
action dock(Pile p) {
  motivated;
  [start] available(p) := true;
  [end] available(p) := false;
};
action use(Pile p) {
  duration := 2;
  [all] available(p) == true;
  [end] used(p) := true;
};
instance Pile p1, p2;
[start] { used(p1) := false; used(p2) := false; };
[5, 20] dock(p1);
[10, 25] dock(p2);
[end] used(p1) == true;
";

#[test]
fn fixed_tasks_of_the_problem_end_within_the_plan() {
    let m = model(FIXED_TASKS);
    let plan = solve(&m, &config());
    // φ0's end comes after the later dock's end.
    assert!(
        plan.problem.timepoints[m.problem().end.index()] >= 25,
        "{plan:#?}"
    );
}

/// `navigate` may name the same road twice: such an instance only holds
/// `loc(r)` where it is.
const SELF_CHANGE: &str = "
type Road;
type Robot with { fluent Road loc; };
instance Road w, v;
instance Robot r;
action navigate(Robot r, Road a, Road b) {
  duration := 1;
  [all] r.loc == a :-> b;
};
[start] r.loc := w;
[end] r.loc == w;
";

/// The goal's candidate new supporter, applied: `None` when it fails.
fn insert_supporter(m: &Model) -> Option<planner::PartialPlan<'_>> {
    let (mut pp, goal) = open_goal(m);
    let insert = pp
        .resolvers(&goal)
        .into_iter()
        .find(|r| matches!(r, planner::Resolver::InsertAction { .. }))
        .expect("a new navigate is a candidate");
    pp.apply(&insert).then_some(pp)
}

#[test]
fn a_new_supporter_changes_the_value_it_gives() {
    // With two roads the new navigate comes from the other one.
    let m = model(SELF_CHANGE);
    let pp = insert_supporter(&m).expect("navigate(r, v, w) supports the goal");
    let from = pp.instances()[0].renaming.variables[1];
    assert_eq!(
        pp.domain(from),
        vec![chronicle::Value::Object(m.object_by_name("v").unwrap())]
    );
    // With one road, navigate(r, w, w) would change nothing: not inserted.
    let one_road = SELF_CHANGE.replace("instance Road w, v;", "instance Road w;");
    let m = model(&one_road);
    assert!(insert_supporter(&m).is_none());
    // A navigate that also changes something else may be needed for that.
    let m = model(
        &one_road
            .replace("fluent Road loc;", "fluent Road loc; fluent boolean moved;")
            .replace(
                "[all] r.loc == a :-> b;",
                "[all] r.loc == a :-> b; [end] r.moved := true;",
            ),
    );
    assert!(insert_supporter(&m).is_some());
}

/// `light` keeps `loc` where it is and lights the lamp: the goal on `loc`
/// at the end must be supported by it, since φ0's value cannot persist
/// across its change.
const LIGHT: &str = "
type Room;
instance Room a;
fluent Room loc;
fluent boolean lit;
action light(Room x) { duration := 2; [all] loc == x :-> x; [end] lit := true; };
[start] { loc := a; lit := false; };
[end] loc == a;
[end] lit == true;
";

#[test]
fn a_supporter_that_keeps_the_value_is_inserted_when_its_other_change_is_needed() {
    // With every new supporter made to change its value, the search that
    // counts resolvers exactly linked the `loc` goal to φ0 (its only
    // resolver left), found the lamp's threat unsolvable and reported the
    // problem unsolvable.
    let m = model(LIGHT);
    let plan = solve(&m, &config());
    assert_eq!(primitives(&plan), vec!["light(a)"]);
}

/// A chain of 70 nodes that two state variables walk together, one step at
/// a time: each step needs both at its start, so the h_add cost of the last
/// node doubles at every step (more than 2^64 at the end).
fn two_walkers(nodes: usize) -> String {
    let names: Vec<String> = (0..nodes).map(|i| format!("n{i}")).collect();
    let mut text = format!(
        "type Node;
instance Node {};
constant boolean next(Node x, Node y);
fluent Node p;
fluent Node q;
action step(Node x, Node y) {{
  duration := 1;
  next(x, y);
  [all] p == x :-> y;
  [all] q == x :-> y;
}};
[start] {{ p := n0; q := n0; }};
[end] p == n{};
",
        names.join(", "),
        nodes - 1
    );
    for i in 1..nodes {
        text.push_str(&format!("next(n{}, n{i}) := true;\n", i - 1));
    }
    text
}

#[test]
fn a_goal_at_the_end_of_a_long_chain_is_reachable() {
    // Its h_add cost once overflowed and was taken as unreachable: the
    // problem was reported unsolvable at φ0.
    let m = model(&two_walkers(70));
    let plan = solve(&m, &config());
    assert_eq!(primitives(&plan).len(), 69);
}
