//! Each flaw and resolver of TemPlan on small hand-made chronicles.

mod common;

use chronicle::{Constraint, Term};
use common::{domains, o};
use planner::{Controllability, Flaw, PartialPlan, PlannerConfig, Resolver, Strategy, Template};

#[test]
fn a_goal_is_an_unsupported_assertion_supported_by_a_link_or_a_new_action() {
    let m = domains::chain(2, 0, None, 2);
    let mut pp = PartialPlan::new(&m, Controllability::Dynamic)
        .unwrap()
        .unwrap();
    let flaws = pp.flaws();
    // The goal loc(r1) = l0 at the end (assertion 1, after the initial fact).
    assert_eq!(flaws, vec![Flaw::UnsupportedAssertion(1)]);
    let resolvers = pp.resolvers(&flaws[0]);
    assert_eq!(
        resolvers[0],
        Resolver::Link {
            supporter: 0,
            supported: 1
        }
    );
    assert!(matches!(
        resolvers[1],
        Resolver::InsertAction { supported: 1, .. }
    ));
    assert!(pp.apply(&resolvers[0]));
    assert_eq!(pp.links().len(), 1);
    // The link carries the value with a persistence in S_T.
    let carried = pp.links()[0].persistence.unwrap();
    assert!(pp.assertions()[carried].from_link);
    assert!(pp.flaws().is_empty());
    assert!(pp.undo());
    assert_eq!(pp.flaws(), vec![Flaw::UnsupportedAssertion(1)]);
}

#[test]
fn inserting_an_action_binds_its_change_to_the_goal_and_opens_its_condition() {
    let m = domains::chain(2, 1, None, 2);
    let mut pp = PartialPlan::new(&m, Controllability::Dynamic)
        .unwrap()
        .unwrap();
    let insert = pp
        .resolvers(&Flaw::UnsupportedAssertion(1))
        .into_iter()
        .find(|r| matches!(r, Resolver::InsertAction { .. }))
        .unwrap();
    assert!(pp.apply(&insert));
    assert_eq!(pp.instances().len(), 1);
    // The move's condition loc(r):(a, ·) needs support; the table
    // connected(a, l1) left a = l0 only.
    let cond = 2;
    // The move starts no earlier than the initial fact and ends no later
    // than the goal, with the values they share: no threat.
    assert_eq!(pp.flaws(), vec![Flaw::UnsupportedAssertion(cond)]);
    let a = pp.instances()[0].renaming.variables[1];
    assert_eq!(
        pp.domain(a),
        vec![chronicle::Value::Object(m.object_by_name("l0").unwrap())]
    );
    // A link from the goal itself is not offered (it is no supporter); a
    // link from the initial fact is.
    let rs = pp.resolvers(&Flaw::UnsupportedAssertion(cond));
    assert!(rs.contains(&Resolver::Link {
        supporter: 0,
        supported: cond
    }));
    assert!(pp.apply(&Resolver::Link {
        supporter: 0,
        supported: cond
    }));
    let flaws = pp.flaws();
    assert!(
        flaws
            .iter()
            .all(|f| matches!(f, Flaw::ConflictingAssertions(..))
                || matches!(f, Flaw::UnboundVariable(_))),
        "{flaws:?}"
    );
}

#[test]
fn a_link_that_contradicts_the_bindings_is_rejected() {
    let m = domains::chain(3, 2, None, 2);
    let mut pp = PartialPlan::new(&m, Controllability::Dynamic)
        .unwrap()
        .unwrap();
    // Linking the goal loc(r1) = l2 to the initial loc(r1) = l0 fails.
    assert!(!pp.apply(&Resolver::Link {
        supporter: 0,
        supported: 1
    }));
    assert_eq!(pp.depth(), 0);
}

#[test]
fn a_pick_and_a_move_of_robby_conflict_and_are_separated() {
    let m = domains::gripper(1);
    let mut pp = PartialPlan::new(&m, Controllability::Dynamic)
        .unwrap()
        .unwrap();
    let move_ = Template::Action(m.action_by_name("move").unwrap());
    let pick = Template::Action(m.action_by_name("pick").unwrap());
    let open = |pp: &PartialPlan<'_>, sv: &str| {
        let sv = match m.function_by_name(sv) {
            Some(chronicle::Symbol::StateVariable(s)) => s,
            _ => unreachable!(),
        };
        pp.assertions()
            .iter()
            .position(|a| {
                a.needs_support
                    && a.link.is_none()
                    && a.assertion.state_variable.state_variable == sv
            })
            .unwrap()
    };
    let insert = |pp: &mut PartialPlan<'_>, a: usize, t: Template| {
        let r = pp
            .resolvers(&Flaw::UnsupportedAssertion(a))
            .into_iter()
            .find(|r| matches!(r, Resolver::InsertAction { template, .. } if *template == t))
            .unwrap();
        assert!(pp.apply(&r));
    };
    // The goal pos(b1) = roomb by a drop, its pos(b1) = g by a pick, its
    // at_robby = roomb by a move.
    let goal = open(&pp, "pos");
    let drop_ = Template::Action(m.action_by_name("drop").unwrap());
    insert(&mut pp, goal, drop_);
    let held = open(&pp, "pos");
    insert(&mut pp, held, pick);
    let at = pp
        .assertions()
        .iter()
        .rposition(|a| {
            a.needs_support
                && a.link.is_none()
                && a.owner == Some(0)
                && a.assertion.state_variable.args.is_empty()
        })
        .unwrap();
    insert(&mut pp, at, move_);
    // The pick's at_robby = rooma may overlap the move's change: a threat.
    let threats: Vec<Flaw> = pp
        .flaws()
        .into_iter()
        .filter(|f| matches!(f, Flaw::ConflictingAssertions(..)))
        .collect();
    assert!(!threats.is_empty());
    for t in &threats {
        let rs = pp.resolvers(t);
        assert!(!rs.is_empty());
        assert!(rs.iter().all(|r| matches!(r, Resolver::Separate { .. })));
    }
    let rs = pp.resolvers(&threats[0]);
    assert!(pp.apply(&rs[0]));
    assert!(!pp.flaws().contains(&threats[0]));
}

#[test]
fn an_unrefined_task_is_refined_by_each_method_of_it() {
    let m = domains::signal();
    let mut pp = PartialPlan::new(&m, Controllability::Pseudo)
        .unwrap()
        .unwrap();
    assert_eq!(pp.flaws(), vec![Flaw::UnrefinedTask(0)]);
    let rs = pp.resolvers(&Flaw::UnrefinedTask(0));
    let methods: Vec<Template> = m
        .methods()
        .iter()
        .enumerate()
        .map(|(i, _)| match &rs[i] {
            Resolver::Refine { template, .. } => *template,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(methods.len(), 2);
    assert!(pp.apply(&rs[0]));
    // The method's two subtasks are now unrefined, refined by their primitives.
    assert_eq!(
        pp.flaws(),
        vec![Flaw::UnrefinedTask(1), Flaw::UnrefinedTask(2)]
    );
    let drive = pp.resolvers(&Flaw::UnrefinedTask(1));
    assert_eq!(
        drive,
        vec![Resolver::Refine {
            task: 1,
            template: Template::Action(m.action_by_name("drive").unwrap())
        }]
    );
    assert!(pp.apply(&drive[0]));
    // FAPE's semantics: the task's interval is the action's.
    let inst = &pp.instances()[1];
    assert_eq!(
        pp.window(inst.start.into()),
        pp.window(pp.tasks()[1].task.start.into())
    );
}

/// The resolvers of the unmotivated instance are all insertions of a parent
/// (a method with a subtask of its task), and there is one at least.
fn assert_only_parent_insertions(pp: &mut PartialPlan<'_>, instance: usize) {
    let parents = pp.resolvers(&Flaw::UnmotivatedAction(instance));
    assert!(!parents.is_empty());
    for r in &parents {
        let Resolver::InsertParent {
            template,
            instance: i,
            ..
        } = r
        else {
            panic!("{r:?} is not a parent insertion");
        };
        assert_eq!(*i, instance);
        assert!(matches!(template, Template::Method(_)));
    }
}

#[test]
fn a_motivated_action_given_in_the_problem_must_refine_a_task() {
    let mut m = domains::signal();
    let drive = m.action_by_name("drive").unwrap();
    let rover = o(&m, "rover1");
    let pb = m.problem_mut();
    let (s, e) = (
        pb.add_timepoint("s", chronicle::TimepointKind::Controllable),
        pb.add_timepoint("e", chronicle::TimepointKind::Contingent),
    );
    pb.actions.push(chronicle::QualifiedAction {
        label: None,
        action: drive,
        args: vec![rover],
        start: s,
        end: e,
    });
    let mut pp = PartialPlan::new(&m, Controllability::None)
        .unwrap()
        .unwrap();
    // While the deliver task is open, the flaw waits.
    assert_eq!(pp.flaws(), vec![Flaw::UnrefinedTask(0)]);
    // No `drive` task is open yet: its resolvers insert a parent.
    assert_only_parent_insertions(&mut pp, 0);
    let refine = pp.resolvers(&Flaw::UnrefinedTask(0))[1].clone();
    assert!(pp.apply(&refine));
    // The drive task may be refined by a new drive or by the given one.
    let rs = pp.resolvers(&Flaw::UnrefinedTask(1));
    assert_eq!(rs.len(), 2);
    assert_eq!(
        rs[1],
        Resolver::Motivate {
            instance: 0,
            task: 1
        }
    );
    assert!(pp.apply(&rs[1]));
    assert_eq!(pp.tasks()[1].refined_by, Some(0));
    let signal = pp.resolvers(&Flaw::UnrefinedTask(2))[0].clone();
    assert!(pp.apply(&signal));
    assert!(!pp.flaws().contains(&Flaw::UnmotivatedAction(0)));
    // Had the drive task been refined by a new drive, the given one is left
    // unmotivated with no open task to refine. Its only parent, a new
    // deliver, would be motivated too with no task to take it: a dead end.
    assert!(pp.undo() && pp.undo());
    assert!(pp.apply(&rs[0]));
    assert!(pp.apply(&signal));
    assert!(pp.flaws().contains(&Flaw::UnmotivatedAction(0)));
    assert_eq!(pp.resolvers(&Flaw::UnmotivatedAction(0)), vec![]);
    // And the planner finds the whole plan with it.
    let config = PlannerConfig {
        controllability: Controllability::None,
        ..PlannerConfig::default()
    };
    let plan = common::solve(&m, &config);
    assert_eq!(plan.actions.iter().filter(|a| a.name == "drive").count(), 1);
}

#[test]
fn unbound_variables_are_flaws_only_at_the_end_and_are_bound_by_forward_checking() {
    let mut m = domains::chain(2, 0, None, 2);
    // φ0 mentions a local variable with no constraint.
    let loc_t = m.type_by_name("Loc").unwrap();
    let l0 = o(&m, "l0");
    let pb = m.problem_mut();
    let x = pb.add_variable(
        "x",
        chronicle::ValueType::Object(loc_t),
        chronicle::VariableKind::Local,
    );
    pb.constraints.push(Constraint::neq(Term::Var(x), l0));
    let mut pp = PartialPlan::new(&m, Controllability::Dynamic)
        .unwrap()
        .unwrap();
    assert_eq!(pp.flaws(), vec![Flaw::UnsupportedAssertion(1)]);
    assert!(pp.apply(&Resolver::Link {
        supporter: 0,
        supported: 1
    }));
    assert_eq!(pp.flaws(), vec![Flaw::UnboundVariable(x.index())]);
    let rs = pp.resolvers(&Flaw::UnboundVariable(x.index()));
    // Arc consistency removed l0 already.
    assert_eq!(rs.len(), 2);
    assert!(pp.apply(&rs[0]));
    assert!(pp.flaws().is_empty());
    let plan = common::solve(
        &m,
        &PlannerConfig {
            strategy: Strategy::DepthFirst,
            ..PlannerConfig::default()
        },
    );
    assert!(plan.actions.is_empty());
    assert_eq!(plan.problem.variables.len(), 1);
}
