//! Models built in Rust through the chronicle API (no ANML lowering yet), and
//! the planner-independent plan checker. Each test file uses part of it.
#![allow(dead_code)]

pub mod check;
pub mod domains;

use chronicle::{
    ActionId, Chronicle, ConstantId, Constraint, Duration, Method, Model, Parameter, QualifiedTask,
    StateVarId, StateVarTerm, TaskId, TemporalAssertion, Term, Time, TimepointId, TimepointKind,
    ValueType, VarId, VariableKind,
};
use planner::{Outcome, Plan, PlannerConfig};

/// The term naming object `name`.
pub fn o(m: &Model, name: &str) -> Term {
    Term::object(m.object_by_name(name).expect("declared object"))
}

/// A chronicle under construction.
pub struct Body {
    pub ch: Chronicle,
}

impl Default for Body {
    fn default() -> Self {
        Body::new()
    }
}

impl Body {
    pub fn new() -> Body {
        Body {
            ch: Chronicle::new(),
        }
    }

    pub fn start(&self) -> Time {
        Time::at(self.ch.start)
    }

    pub fn end(&self) -> Time {
        Time::at(self.ch.end)
    }

    pub fn param(&mut self, name: &str, ty: ValueType) -> VarId {
        self.ch.add_variable(name, ty, VariableKind::Parameter)
    }

    pub fn local(&mut self, name: &str, ty: ValueType) -> Term {
        Term::Var(self.ch.add_variable(name, ty, VariableKind::Local))
    }

    pub fn tp(&mut self, name: &str) -> TimepointId {
        self.ch.add_timepoint(name, TimepointKind::Controllable)
    }

    /// `[s, e] sv(args) = v`, to be supported.
    pub fn cond(&mut self, s: Time, e: Time, sv: StateVarId, args: &[Term], v: Term) {
        self.ch.assertions.push(TemporalAssertion::persistence(
            s,
            e,
            StateVarTerm::new(sv, args.to_vec()),
            v,
        ));
    }

    /// `[s, e] sv(args):(from, to)`, to be supported.
    pub fn change(
        &mut self,
        s: Time,
        e: Time,
        sv: StateVarId,
        args: &[Term],
        from: Term,
        to: Term,
    ) {
        self.ch.assertions.push(TemporalAssertion::change(
            s,
            e,
            StateVarTerm::new(sv, args.to_vec()),
            from,
            to,
        ));
    }

    /// `[s, e] sv(args) := to`, supported a priori.
    pub fn assign(&mut self, s: Time, e: Time, sv: StateVarId, args: &[Term], to: Term) {
        self.ch.supported.push(TemporalAssertion::assignment(
            s,
            e,
            StateVarTerm::new(sv, args.to_vec()),
            to,
        ));
    }

    /// `[s, e] sv(args) = v`, supported a priori (initial state, exogenous event).
    pub fn fact(&mut self, s: Time, e: Time, sv: StateVarId, args: &[Term], v: Term) {
        self.ch.supported.push(TemporalAssertion::persistence(
            s,
            e,
            StateVarTerm::new(sv, args.to_vec()),
            v,
        ));
    }

    /// The rigid relation `c(args)` holds.
    pub fn table(&mut self, c: ConstantId, args: &[Term]) {
        self.ch.constraints.push(Constraint::Table {
            constant: c,
            args: args.to_vec(),
            value: Term::bool(true),
        });
    }

    pub fn constraint(&mut self, c: Constraint) {
        self.ch.constraints.push(c);
    }

    pub fn task(&mut self, task: TaskId, args: &[Term], s: TimepointId, e: TimepointId) {
        self.ch.tasks.push(QualifiedTask {
            label: None,
            task,
            args: args.to_vec(),
            start: s,
            end: e,
        });
    }
}

/// The body of an action or method: the chronicle and its parameters.
pub type Build<'a> = Box<dyn FnOnce(&Model, &mut Body, &[Term]) + 'a>;

fn declare(m: &mut Model, name: &str, params: &[(&str, ValueType)]) -> (TaskId, Body, Vec<VarId>) {
    let task = m
        .add_task(
            name,
            params
                .iter()
                .map(|(n, t)| Parameter::new(*n, t.clone()))
                .collect(),
        )
        .expect("fresh task");
    let mut body = Body::new();
    let vars = params
        .iter()
        .map(|(n, t)| body.param(n, t.clone()))
        .collect();
    (task, body, vars)
}

/// Declares the task `name` and a primitive action of it.
pub fn primitive(
    m: &mut Model,
    name: &str,
    params: &[(&str, ValueType)],
    duration: Duration,
    motivated: bool,
    build: impl FnOnce(&Model, &mut Body, &[Term]),
) -> ActionId {
    let (task, mut body, vars) = declare(m, name, params);
    let terms: Vec<Term> = vars.iter().map(|&v| Term::Var(v)).collect();
    build(m, &mut body, &terms);
    m.add_action(chronicle::ActionTemplate {
        name: name.into(),
        task,
        parameters: vars,
        chronicle: body.ch,
        duration,
        motivated,
    })
    .expect("fresh action")
}

/// Declares the task `name`, a motivated action of it with no body of its
/// own, and one method per decomposition.
pub fn compound(
    m: &mut Model,
    name: &str,
    params: &[(&str, ValueType)],
    methods: Vec<(&str, Build<'_>)>,
) -> ActionId {
    let (task, body, vars) = declare(m, name, params);
    let terms: Vec<Term> = vars.iter().map(|&v| Term::Var(v)).collect();
    let action = m
        .add_action(chronicle::ActionTemplate {
            name: name.into(),
            task,
            parameters: vars.clone(),
            chronicle: body.ch.clone(),
            duration: Duration::Requirement {
                min: chronicle::Delay::Const(1),
                max: None,
            },
            motivated: true,
        })
        .expect("fresh action");
    for (method_name, build) in methods {
        let mut b = Body {
            ch: body.ch.clone(),
        };
        build(m, &mut b, &terms);
        m.add_method(Method {
            name: method_name.into(),
            task,
            action,
            parameters: vars.clone(),
            chronicle: b.ch,
        });
    }
    action
}

/// A rigid relation over `params` with the given true rows.
pub fn relation(m: &mut Model, name: &str, params: &[ValueType], rows: &[&[&str]]) -> ConstantId {
    let c = m
        .add_constant(
            name,
            None,
            params
                .iter()
                .enumerate()
                .map(|(i, t)| Parameter::new(format!("x{i}"), t.clone()))
                .collect(),
            ValueType::Boolean,
        )
        .expect("fresh constant");
    for row in rows {
        let args = row
            .iter()
            .map(|n| chronicle::Value::Object(m.object_by_name(n).expect("declared object")))
            .collect();
        m.define_constant(c, args, chronicle::Value::Bool(true))
            .expect("well-typed row");
    }
    c
}

/// Plans and returns the plan, checked by [`check_solution`].
pub fn solve(model: &Model, config: &PlannerConfig) -> Plan {
    let outcome = planner::plan(model, config, &mut |_| {}).expect("a model the planner handles");
    let Outcome::Solved(plan) = outcome else {
        panic!("expected a plan, got {outcome:?}");
    };
    check_solution(model, &plan, config);
    *plan
}

/// Checks a plan by [`check::validate`] and by the independent validator
/// (crate `validator`) on the plan's JSON, under the controllability the
/// planner was asked for.
pub fn check_solution(model: &Model, plan: &Plan, config: &PlannerConfig) {
    let dynamic = config.controllability == planner::Controllability::Dynamic;
    if let Err(e) = check::validate(model, plan, dynamic) {
        panic!("invalid plan: {e}\n{plan:#?}");
    }
    let json = serde_json::to_string(&Outcome::Solved(Box::new(plan.clone())))
        .expect("the outcome serializes");
    let input = validator::PlanInput::from_json(&json).expect("the validator reads the plan");
    let options = validator::Options {
        controllability: match config.controllability {
            planner::Controllability::None => validator::Controllability::None,
            planner::Controllability::Pseudo => validator::Controllability::Pseudo,
            planner::Controllability::Dynamic => validator::Controllability::Dynamic,
        },
        sources: None,
    };
    let report = validator::validate(model, &input, &options).expect("a readable plan");
    assert!(
        report.is_valid(),
        "the validator rejects the plan: {:#?}\n{json}",
        report.failures
    );
}

/// The names of the primitive actions of a plan, by dispatch start.
pub fn primitives(plan: &Plan) -> Vec<String> {
    plan.actions
        .iter()
        .filter(|a| a.primitive)
        .map(|a| {
            let args: Vec<String> = a
                .arguments
                .iter()
                .map(|v| match v {
                    planner::PlanValue::Object(s) => s.clone(),
                    planner::PlanValue::Bool(b) => b.to_string(),
                    planner::PlanValue::Int(i) => i.to_string(),
                })
                .collect();
            format!("{}({})", a.name, args.join(", "))
        })
        .collect()
}

/// Required concurrency: the bomb is accessible only while it is lifted,
/// the lift needs the defusing to have begun one unit after its start and
/// to be over one unit before its end.
pub const DEFUSE: &str = "
type Agent;
predicate accessible();
predicate defusing();
predicate defused();
action lift(Agent a) {
  duration := 20;
  [start, start+1] accessible == false :-> true;
  [start+1] defusing == true;
  [end-1, end] accessible == true :-> false;
  [end-1] defused == true;
};
action defuse(Agent a) {
  duration := 10;
  [start] defusing := true;
  [all] accessible == true;
  [end] defused := true;
  [end] defusing := false;
};
instance Agent a1, a2;
[start] { accessible := false; defusing := false; defused := false; };
[40] defused == true;
";
