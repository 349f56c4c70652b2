//! Ground instances: each action of the plan (and φ0) as its template
//! chronicle with a value for every variable and a time for every timepoint.
//!
//! A JSON plan gives both (`instance`); the validator only reads them, by the
//! types of the template's variables. IPC text gives the name, the arguments,
//! the start and the duration; the rest is [inferred](crate::infer).

use chronicle::{
    ActionId, Chronicle, Delay, MethodId, Model, Term, Time, TimepointId, Value, ValueType, VarId,
};

use crate::findings::{Findings, Origin};
use crate::input::{InstanceData, PlanAction, PlanInput, PlanValue};
use crate::report::{Failure, FailureKind, Subject};

/// The chronicle an instance instantiates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Template {
    /// φ0.
    Problem,
    /// An action template's own chronicle.
    Action(ActionId),
    /// A method's chronicle (the action's body and one decomposition).
    Method(MethodId),
}

impl Template {
    /// The template's chronicle.
    pub(crate) fn chronicle(self, model: &Model) -> &Chronicle {
        match self {
            Template::Problem => model.problem(),
            Template::Action(a) => &model.action(a).chronicle,
            Template::Method(m) => &model.method(m).chronicle,
        }
    }
}

/// A template chronicle with values for some of its variables and times for
/// some of its timepoints (all of them once grounded).
#[derive(Clone, Debug)]
pub(crate) struct Partial<'m> {
    pub subject: Subject,
    pub template: Template,
    pub chronicle: &'m Chronicle,
    /// The action instantiated (`None` for φ0).
    pub action: Option<ActionId>,
    /// The template's parameters, variables of `chronicle`.
    pub params: &'m [VarId],
    pub values: Vec<Option<Value>>,
    pub times: Vec<Option<i64>>,
}

/// A ground instance.
#[derive(Clone, Debug)]
pub(crate) struct Instance<'m> {
    pub subject: Subject,
    pub template: Template,
    pub chronicle: &'m Chronicle,
    pub action: Option<ActionId>,
    pub params: &'m [VarId],
    pub values: Vec<Value>,
    pub times: Vec<i64>,
}

impl Instance<'_> {
    /// The value of a term.
    pub(crate) fn term(&self, t: Term) -> Value {
        match t {
            Term::Var(v) => self.values[v.index()],
            Term::Value(x) => x,
        }
    }

    /// The time of an instant.
    pub(crate) fn time(&self, t: Time) -> i64 {
        self.times[t.timepoint.index()].saturating_add(t.offset)
    }

    /// The time of a timepoint.
    pub(crate) fn at(&self, t: TimepointId) -> i64 {
        self.times[t.index()]
    }

    /// The value of a delay; `None` when its variable holds no integer.
    pub(crate) fn delay(&self, d: Delay) -> Option<i64> {
        match d {
            Delay::Const(k) => Some(k),
            Delay::Var { var, plus } => match self.values[var.index()] {
                Value::Int(i) => i.checked_add(plus),
                _ => None,
            },
        }
    }

    /// The values of the template's parameters.
    pub(crate) fn arguments(&self) -> Vec<Value> {
        self.params.iter().map(|p| self.values[p.index()]).collect()
    }

    pub(crate) fn start(&self) -> i64 {
        self.at(self.chronicle.start)
    }

    pub(crate) fn end(&self) -> i64 {
        self.at(self.chronicle.end)
    }
}

/// `r1`, `true`, `10`.
pub(crate) fn value_text(model: &Model, v: Value) -> String {
    match v {
        Value::Object(o) => model.object(o).name.clone(),
        Value::Bool(b) => b.to_string(),
        Value::Int(i) => i.to_string(),
    }
}

/// `name(a, b)` (`name` without arguments): a ground state variable, task or
/// constant application.
pub(crate) fn call_text(model: &Model, name: &str, args: &[Value]) -> String {
    if args.is_empty() {
        return name.to_string();
    }
    let args: Vec<String> = args.iter().map(|&v| value_text(model, v)).collect();
    format!("{name}({})", args.join(", "))
}

/// The value a plan writes, read as a value of `ty`: a name is an object (or,
/// as IPC text writes every argument, a boolean or an integer when the type
/// says so). `None` when it is none of these.
pub(crate) fn read_value(model: &Model, v: &PlanValue, ty: &ValueType) -> Option<Value> {
    match v {
        PlanValue::Bool(b) => Some(Value::Bool(*b)),
        PlanValue::Int(i) => Some(Value::Int(*i)),
        PlanValue::Object(name) => match ty {
            ValueType::Boolean if name == "true" || name == "false" => {
                Some(Value::Bool(name == "true"))
            }
            ValueType::Integer { .. } | ValueType::Real { .. } if name.parse::<i64>().is_ok() => {
                name.parse().ok().map(Value::Int)
            }
            _ => model.object_by_name(name).map(Value::Object),
        },
    }
}

/// The action template named `name` (exactly, else ignoring case when that
/// names one template: IPC planners often lower-case names).
fn action_named(model: &Model, name: &str) -> Option<ActionId> {
    model.action_by_name(name).or_else(|| {
        let mut found = model
            .actions()
            .iter()
            .filter(|a| a.name.eq_ignore_ascii_case(name));
        match (found.next(), found.next()) {
            (Some(a), None) => model.action_by_name(&a.name),
            _ => None,
        }
    })
}

fn subject_of(a: &PlanAction) -> Subject {
    Subject::Action {
        id: a.id,
        name: Some(a.name.clone()),
    }
}

/// The partial instances of φ0 and of every action of the plan that names a
/// template; what cannot be read is a failure and the action is left out.
pub(crate) fn partials<'m>(
    model: &'m Model,
    plan: &PlanInput,
    findings: &mut Findings,
) -> Vec<Partial<'m>> {
    let mut out = Vec::with_capacity(plan.actions.len() + 1);
    let problem = model.problem();
    let mut root = Partial {
        subject: Subject::Problem,
        template: Template::Problem,
        chronicle: problem,
        action: None,
        params: &[],
        values: vec![None; problem.variables.len()],
        times: vec![None; problem.timepoints.len()],
    };
    root.times[problem.start.index()] = Some(0);
    match &plan.problem {
        Some(data) => {
            if fill(model, &mut root, data, findings) {
                let start = root.times[problem.start.index()];
                if start != Some(0) {
                    findings.push(
                        Failure::new(
                            FailureKind::Horizon,
                            Subject::Problem,
                            "φ0 does not start at time 0",
                        )
                        .expected("0")
                        .found(start.map_or("none".into(), |s| s.to_string())),
                        None,
                    );
                }
                out.push(root);
            }
        }
        None => out.push(root),
    }
    for a in &plan.actions {
        if let Some(p) = action_partial(model, a, findings) {
            out.push(p);
        }
    }
    out
}

fn action_partial<'m>(
    model: &'m Model,
    a: &PlanAction,
    findings: &mut Findings,
) -> Option<Partial<'m>> {
    let subject = subject_of(a);
    let Some(action) = action_named(model, &a.name) else {
        findings.push(
            Failure::new(
                FailureKind::UnknownAction,
                subject,
                format!("{}: the model has no action `{}`", subject_of(a), a.name),
            ),
            None,
        );
        return None;
    };
    let template = model.action(action);
    let method = match a.instance.as_ref().and_then(|i| i.method.as_deref()) {
        None => None,
        Some(name) => {
            let found = model
                .methods_of(template.task)
                .find(|&m| model.method(m).name == name && model.method(m).action == action);
            match found {
                Some(m) => Some(m),
                None => {
                    findings.push(
                        Failure::new(
                            FailureKind::UnknownMethod,
                            subject.clone(),
                            format!("{subject}: `{name}` is no method of `{}`", template.name),
                        ),
                        Some(Origin::Template(Template::Action(action))),
                    );
                    return None;
                }
            }
        }
    };
    let (template_ref, chronicle, params): (Template, &Chronicle, &[VarId]) = match method {
        Some(m) => (
            Template::Method(m),
            &model.method(m).chronicle,
            &model.method(m).parameters,
        ),
        None => (
            Template::Action(action),
            &template.chronicle,
            &template.parameters,
        ),
    };
    let mut p = Partial {
        subject: subject.clone(),
        template: template_ref,
        chronicle,
        action: Some(action),
        params,
        values: vec![None; chronicle.variables.len()],
        times: vec![None; chronicle.timepoints.len()],
    };
    if a.arguments.len() != params.len() {
        findings.push(
            Failure::new(
                FailureKind::MalformedInstance,
                subject,
                format!(
                    "{}: `{}` takes {} arguments, the plan gives {}",
                    subject_of(a),
                    template.name,
                    params.len(),
                    a.arguments.len()
                ),
            )
            .expected(params.len().to_string())
            .found(a.arguments.len().to_string()),
            Some(Origin::Template(template_ref)),
        );
        return None;
    }
    match &a.instance {
        Some(data) => {
            if !fill(model, &mut p, data, findings) {
                return None;
            }
            for (k, (param, given)) in params.iter().zip(&a.arguments).enumerate() {
                let ty = &chronicle.variable(*param).value_type;
                let reported = read_value(model, given, ty);
                if reported != p.values[param.index()] {
                    findings.push(
                        Failure::new(
                            FailureKind::InconsistentPlan,
                            subject.clone(),
                            format!(
                                "{subject}: argument {} is `{given}` but its instance binds `{}` to {}",
                                k + 1,
                                chronicle.variable(*param).name,
                                p.values[param.index()].map_or("nothing".into(), |v| value_text(model, v))
                            ),
                        )
                        .expected(p.values[param.index()].map_or("a value".into(), |v| value_text(model, v)))
                        .found(given.to_string()),
                        Some(Origin::Template(template_ref)),
                    );
                }
            }
            for (what, tp, reported) in [
                ("start", chronicle.start, a.start),
                ("end", chronicle.end, a.end),
            ] {
                let own = p.times[tp.index()];
                if own != Some(reported) {
                    findings.push(
                        Failure::new(
                            FailureKind::InconsistentPlan,
                            subject.clone(),
                            format!("{subject}: its {what} is {reported} but its instance says otherwise"),
                        )
                        .time(reported)
                        .expected(own.map_or("a time".into(), |t| t.to_string()))
                        .found(reported.to_string()),
                        None,
                    );
                }
            }
        }
        None => {
            for (k, (param, given)) in params.iter().zip(&a.arguments).enumerate() {
                let var = chronicle.variable(*param);
                match read_value(model, given, &var.value_type) {
                    Some(v) => p.values[param.index()] = Some(v),
                    None => {
                        findings.push(
                            Failure::new(
                                FailureKind::UnknownValue,
                                subject.clone(),
                                format!(
                                    "{subject}: argument {} `{given}` is no value of `{}`",
                                    k + 1,
                                    var.name
                                ),
                            )
                            .found(given.to_string()),
                            Some(Origin::Template(template_ref)),
                        );
                        return None;
                    }
                }
            }
            p.times[chronicle.start.index()] = Some(a.start);
            p.times[chronicle.end.index()] = Some(a.end);
        }
    }
    if let Some(said) = a.primitive
        && said != chronicle.tasks.is_empty()
    {
        findings.push(
            Failure::new(
                FailureKind::InconsistentPlan,
                subject.clone(),
                format!(
                    "{subject}: the plan calls it {}, but its instance has {} subtasks",
                    if said { "primitive" } else { "not primitive" },
                    chronicle.tasks.len()
                ),
            ),
            Some(Origin::Template(template_ref)),
        );
    }
    if let Some(d) = a.duration {
        let contingent = matches!(template.duration, chronicle::Duration::Contingent { .. });
        if d.contingent != contingent {
            findings.push(
                Failure::new(
                    FailureKind::InconsistentPlan,
                    subject.clone(),
                    format!(
                        "{subject}: the plan says its duration is {}, the model says {}",
                        if d.contingent {
                            "contingent"
                        } else {
                            "controllable"
                        },
                        if contingent {
                            "contingent"
                        } else {
                            "controllable"
                        }
                    ),
                ),
                Some(Origin::Duration(template_ref)),
            );
        }
    }
    Some(p)
}

/// Reads an instance's values and times into `p`; `false` (with a
/// failure) when they do not fit the template chronicle.
fn fill(model: &Model, p: &mut Partial<'_>, data: &InstanceData, findings: &mut Findings) -> bool {
    let ch = p.chronicle;
    if data.variables.len() != ch.variables.len() || data.timepoints.len() != ch.timepoints.len() {
        findings.push(
            Failure::new(
                FailureKind::MalformedInstance,
                p.subject.clone(),
                format!(
                    "{}: its instance gives {} values and {} times, its template has {} variables and {} timepoints",
                    p.subject,
                    data.variables.len(),
                    data.timepoints.len(),
                    ch.variables.len(),
                    ch.timepoints.len()
                ),
            ),
            Some(Origin::Template(p.template)),
        );
        return false;
    }
    for (k, v) in data.variables.iter().enumerate() {
        let var = &ch.variables[k];
        match read_value(model, v, &var.value_type) {
            Some(x) => p.values[k] = Some(x),
            None => {
                findings.push(
                    Failure::new(
                        FailureKind::UnknownValue,
                        p.subject.clone(),
                        format!(
                            "{}: `{v}` (for `{}`) is no object of the model",
                            p.subject, var.name
                        ),
                    )
                    .found(v.to_string()),
                    Some(Origin::Template(p.template)),
                );
                return false;
            }
        }
    }
    for (k, &t) in data.timepoints.iter().enumerate() {
        p.times[k] = Some(t);
    }
    true
}

impl<'m> Partial<'m> {
    /// The ground instance, if every variable has a value and every timepoint a time.
    pub(crate) fn ground(self) -> Option<Instance<'m>> {
        Some(Instance {
            values: self.values.iter().copied().collect::<Option<Vec<_>>>()?,
            times: self.times.iter().copied().collect::<Option<Vec<_>>>()?,
            subject: self.subject,
            template: self.template,
            chronicle: self.chronicle,
            action: self.action,
            params: self.params,
        })
    }
}

/// What an action id of the plan names.
pub(crate) enum Lookup {
    /// The ground instance at this index.
    Instance(usize),
    /// An action of the plan that could not be grounded (already reported).
    Ungrounded,
    /// No action of the plan has the id.
    Missing(Subject),
}

/// The plan's action ids and the instances they name.
pub(crate) struct Ids {
    instances: std::collections::HashMap<usize, usize>,
    listed: std::collections::HashSet<usize>,
}

impl Ids {
    /// The ids of `plan`'s actions and of their ground `instances`.
    pub(crate) fn new(plan: &PlanInput, instances: &[Instance<'_>]) -> Ids {
        let mut by_id = std::collections::HashMap::new();
        for (i, inst) in instances.iter().enumerate() {
            if let Subject::Action { id, .. } = inst.subject {
                by_id.entry(id).or_insert(i);
            }
        }
        Ids {
            instances: by_id,
            listed: plan.actions.iter().map(|a| a.id).collect(),
        }
    }

    /// What `id` names.
    pub(crate) fn lookup(&self, id: usize) -> Lookup {
        match self.instances.get(&id) {
            Some(&i) => Lookup::Instance(i),
            None if self.listed.contains(&id) => Lookup::Ungrounded,
            None => Lookup::Missing(Subject::Action { id, name: None }),
        }
    }
}
