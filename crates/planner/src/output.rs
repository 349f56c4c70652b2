//! The plan as plain data (`serde::Serialize`; the JSON is documented in
//! `docs/plan-format.md`): actions with their dispatch times and windows, the
//! hierarchy of φ0's tasks, causal links and the plan's STNU.

use chronicle::{Chronicle, Delay, Term, Value};
use serde::Serialize;
use stnu::{ContingentLink, Interval, Stnu};

use crate::config::SearchStats;
use crate::state::{PartialPlan, Template};

/// Version of the plan format; bumped on any incompatible change.
pub const FORMAT_VERSION: u32 = 1;

/// A value in a plan: an object's name, a boolean or an integer.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum PlanValue {
    /// An instance, by name.
    Object(String),
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
}

/// The duration bounds of an action, `end − start`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlanDuration {
    /// Least duration.
    pub min: i64,
    /// Greatest duration (`None`: unbounded).
    pub max: Option<i64>,
    /// Whether nature chooses it (a contingent link) rather than the executive.
    pub contingent: bool,
}

/// The values a template instance gives its template's variables and
/// timepoints, in the template chronicle's order (what a validator needs to
/// ground the instance without the planner).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanInstance {
    /// The method instantiated, if the action was refined by one (its
    /// chronicle holds the action's body); `None`: the action's own template.
    pub method: Option<String>,
    /// The value of each variable of the template chronicle.
    pub variables: Vec<PlanValue>,
    /// The dispatch time of each timepoint of the template chronicle.
    pub timepoints: Vec<i64>,
}

/// An action of the plan.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlannedAction {
    /// Position in [`Plan::actions`] (sorted by dispatch start).
    pub id: usize,
    /// The action template's name.
    pub name: String,
    /// Its arguments, one per template parameter.
    pub arguments: Vec<PlanValue>,
    /// Whether it is a primitive (dispatched) rather than refined by a method.
    pub primitive: bool,
    /// Dispatch start: the earliest consistent schedule.
    pub start: i64,
    /// Dispatch end in that schedule.
    pub end: i64,
    /// `[earliest, latest]` of the start (`latest` `None`: unbounded).
    pub start_window: (i64, Option<i64>),
    /// `[earliest, latest]` of the end.
    pub end_window: (i64, Option<i64>),
    /// Duration bounds.
    pub duration: PlanDuration,
    /// Bindings of the instantiated template.
    pub instance: PlanInstance,
}

/// How a task of the hierarchy was refined.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Refinement {
    /// By an action template's own chronicle: a primitive action, or an
    /// action without methods whose body has subtasks.
    Action {
        /// The action's id in [`Plan::actions`].
        action: usize,
        /// The subtasks of the action's body, refined in turn (empty for a
        /// primitive).
        subtasks: Vec<PlanTaskNode>,
    },
    /// By a method of the action `action`, into subtasks.
    Method {
        /// The method's name.
        method: String,
        /// The (non-primitive) action's id in [`Plan::actions`].
        action: usize,
        /// The method's subtasks, refined in turn.
        subtasks: Vec<PlanTaskNode>,
    },
}

/// A task and its refinement.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanTaskNode {
    /// The task's name.
    pub task: String,
    /// Its label, if any.
    pub label: Option<String>,
    /// Its arguments.
    pub arguments: Vec<PlanValue>,
    /// Dispatch start.
    pub start: i64,
    /// Dispatch end.
    pub end: i64,
    /// How it is refined.
    pub refinement: Refinement,
    /// `true` for a root that is no task of φ0 but an action the planner
    /// inserted (to support an assertion, or as the parent of a motivated
    /// action), shown as the task of that action.
    pub inserted: bool,
}

/// A causal link of the plan.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanCausalLink {
    /// The ground state variable, e.g. `loc(r1)`.
    pub state_variable: String,
    /// The value carried.
    pub value: PlanValue,
    /// The action whose assertion supports (`None`: φ0, the problem).
    pub supporter: Option<usize>,
    /// The action whose assertion is supported (`None`: φ0).
    pub supported: Option<usize>,
    /// When the value is available (dispatch schedule).
    pub from: i64,
    /// When it is needed.
    pub to: i64,
}

/// A timepoint of the plan's STNU.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanTimepoint {
    /// A name (`origin`, `a3.start`, `a3.end`, `problem.end`, ...).
    pub name: String,
    /// Whether nature sets it (the end of a contingent link).
    pub contingent: bool,
    /// Its time in the dispatch schedule.
    pub dispatch: i64,
}

/// A requirement constraint `min ≤ to − from ≤ max` of the STNU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlanConstraint {
    /// Index into [`PlanStnu::timepoints`].
    pub from: usize,
    /// Index into [`PlanStnu::timepoints`].
    pub to: usize,
    /// Least difference, if bounded.
    pub min: Option<i64>,
    /// Greatest difference, if bounded.
    pub max: Option<i64>,
}

/// A contingent link `to ∈ from + [min, max]` of the STNU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlanContingentLink {
    /// The activation timepoint.
    pub from: usize,
    /// The contingent timepoint.
    pub to: usize,
    /// Least duration.
    pub min: i64,
    /// Greatest duration.
    pub max: i64,
}

/// The plan's STNU, for an executive to dispatch. Timepoint 0 is the origin
/// (φ0's start, time 0); every timepoint is at or after it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct PlanStnu {
    /// The timepoints.
    pub timepoints: Vec<PlanTimepoint>,
    /// The requirement constraints.
    pub requirements: Vec<PlanConstraint>,
    /// The contingent links.
    pub contingent_links: Vec<PlanContingentLink>,
}

/// A solution plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Every action instance, primitive or refined, by dispatch start.
    pub actions: Vec<PlannedAction>,
    /// φ0's tasks and their refinements.
    pub hierarchy: Vec<PlanTaskNode>,
    /// The causal links.
    pub causal_links: Vec<PlanCausalLink>,
    /// The values of φ0's own variables and timepoints.
    pub problem: PlanInstance,
    /// The STNU.
    pub stnu: PlanStnu,
    /// Latest dispatch end of a primitive action (0 for an empty plan).
    pub makespan: i64,
    /// Figures of the search.
    pub stats: SearchStats,
}

impl PartialPlan<'_> {
    fn value_of(&self, t: Term) -> Value {
        match self.arg(t) {
            crate::bindings::Arg::Val(x) => self.prep.values.value(x),
            crate::bindings::Arg::Var(v) => {
                let d = self.bindings.domain(v);
                self.prep.values.value(d.iter().next().unwrap_or(0))
            }
        }
    }

    fn plan_value(&self, v: Value) -> PlanValue {
        match v {
            Value::Object(o) => PlanValue::Object(self.prep.model.object(o).name.clone()),
            Value::Bool(b) => PlanValue::Bool(b),
            Value::Int(i) => PlanValue::Int(i),
        }
    }

    pub(crate) fn time_of(&self, tp: chronicle::TimepointId) -> i64 {
        self.stn.earliest(self.stn_of[tp.index()]).unwrap_or(0)
    }

    fn delay_value(&self, d: Delay) -> i64 {
        match d {
            Delay::Const(k) => k,
            Delay::Var { var, plus } => match self.value_of(Term::Var(var)) {
                Value::Int(i) => i + plus,
                _ => plus,
            },
        }
    }

    fn instance_data(&self, i: usize) -> PlanInstance {
        let inst = &self.instances[i];
        let ch: &Chronicle = self.prep.chronicle(inst.template);
        PlanInstance {
            method: match inst.template {
                Template::Method(m) => Some(self.prep.model.method(m).name.clone()),
                Template::Action(_) => None,
            },
            variables: inst
                .renaming
                .variables
                .iter()
                .map(|&v| self.plan_value(self.value_of(Term::Var(v))))
                .collect(),
            timepoints: (0..ch.timepoints.len())
                .map(|j| self.time_of(inst.renaming.timepoints[j]))
                .collect(),
        }
    }

    /// The STNU of the plan: STN timepoints, requirements, contingent links
    /// (bounds of bound delay variables filled in).
    pub(crate) fn network(&self) -> Result<Stnu, stnu::Error> {
        let mut net = Stnu::new();
        for k in 0..self.stn.num_timepoints() {
            net.add_timepoint(format!("t{k}"))?;
        }
        net.set_origin(self.stn.origin())?;
        for c in &self.stn_constraints {
            if !c.contingent {
                net.add_requirement(c.from, c.to, c.interval)?;
            }
        }
        for c in &self.contingents {
            net.add_contingent(ContingentLink {
                activation: self.stn_of[c.from.index()],
                lower: self.delay_value(c.min),
                upper: self.delay_value(c.max),
                contingent: self.stn_of[c.to.index()],
            })?;
        }
        Ok(net)
    }

    /// How instance `inst` refines its task, with its subtasks.
    fn refinement(&self, inst: usize, action_id: &[usize]) -> Refinement {
        let subtasks = (0..self.tasks.len())
            .filter(|&s| self.tasks[s].owner == Some(inst))
            .filter_map(|s| self.task_node(s, action_id))
            .collect();
        match self.instances[inst].template {
            Template::Action(_) => Refinement::Action {
                action: action_id[inst],
                subtasks,
            },
            Template::Method(m) => Refinement::Method {
                method: self.prep.model.method(m).name.clone(),
                action: action_id[inst],
                subtasks,
            },
        }
    }

    fn task_node(&self, t: usize, action_id: &[usize]) -> Option<PlanTaskNode> {
        let task = &self.tasks[t];
        let inst = task.refined_by?;
        Some(PlanTaskNode {
            task: self.prep.model.task(task.task.task).name.clone(),
            label: task.task.label.clone(),
            arguments: task
                .task
                .args
                .iter()
                .map(|&a| self.plan_value(self.value_of(a)))
                .collect(),
            start: self.time_of(task.task.start),
            end: self.time_of(task.task.end),
            refinement: self.refinement(inst, action_id),
            inserted: false,
        })
    }

    /// The hierarchy root of an inserted instance that has subtasks.
    fn inserted_node(&self, inst: usize, action_id: &[usize]) -> PlanTaskNode {
        let i = &self.instances[inst];
        let action = self.prep.model.action(i.action);
        PlanTaskNode {
            task: self.prep.model.task(action.task).name.clone(),
            label: None,
            arguments: action
                .parameters
                .iter()
                .map(|&p| self.plan_value(self.value_of(Term::Var(i.renaming.var(p)))))
                .collect(),
            start: self.time_of(i.start),
            end: self.time_of(i.end),
            refinement: self.refinement(inst, action_id),
            inserted: true,
        }
    }

    /// Whether instance `i` has subtasks (a method, or an action whose body
    /// has tasks): it is refined, not dispatched.
    fn has_subtasks(&self, i: usize) -> bool {
        !self
            .prep
            .chronicle(self.instances[i].template)
            .tasks
            .is_empty()
    }

    fn window_of(&self, tp: chronicle::TimepointId) -> (i64, Option<i64>) {
        let t = self.stn_of[tp.index()];
        (self.stn.earliest(t).unwrap_or(0), self.stn.latest(t))
    }

    /// The plan of a solution node.
    pub(crate) fn to_plan(&self, stats: SearchStats) -> Plan {
        let model = self.prep.model;
        let mut order: Vec<usize> = (0..self.instances.len()).collect();
        order.sort_by_key(|&i| (self.time_of(self.instances[i].start), i));
        let mut action_id = vec![0; self.instances.len()];
        for (id, &i) in order.iter().enumerate() {
            action_id[i] = id;
        }
        let actions: Vec<PlannedAction> = order
            .iter()
            .enumerate()
            .map(|(id, &i)| {
                let inst = &self.instances[i];
                let template = model.action(inst.action);
                let (min, max, contingent) = match template.duration {
                    chronicle::Duration::Requirement { min, max } => (
                        self.delay_value_in(i, min),
                        max.map(|m| self.delay_value_in(i, m)),
                        false,
                    ),
                    chronicle::Duration::Contingent { min, max } => (
                        self.delay_value_in(i, min),
                        Some(self.delay_value_in(i, max)),
                        true,
                    ),
                };
                let data = self.instance_data(i);
                PlannedAction {
                    id,
                    name: template.name.clone(),
                    arguments: template
                        .parameters
                        .iter()
                        .map(|&p| self.plan_value(self.value_of(Term::Var(inst.renaming.var(p)))))
                        .collect(),
                    primitive: !self.has_subtasks(i),
                    start: self.time_of(inst.start),
                    end: self.time_of(inst.end),
                    start_window: self.window_of(inst.start),
                    end_window: self.window_of(inst.end),
                    duration: PlanDuration {
                        min,
                        max,
                        contingent,
                    },
                    instance: data,
                }
            })
            .collect();
        let hierarchy = (0..self.tasks.len())
            .filter(|&t| self.tasks[t].owner.is_none())
            .filter_map(|t| self.task_node(t, &action_id))
            .chain(
                order
                    .iter()
                    .filter(|&&i| self.instances[i].refines.is_none() && self.has_subtasks(i))
                    .map(|&i| self.inserted_node(i, &action_id)),
            )
            .collect();
        let owner_action = |a: usize| self.assertions[a].owner.map(|i| action_id[i]);
        let causal_links = self
            .links
            .iter()
            .map(|l| {
                let beta = &self.assertions[l.supporter].assertion;
                let alpha = &self.assertions[l.supported].assertion;
                let args: Vec<String> = alpha
                    .state_variable
                    .args
                    .iter()
                    .map(|&a| match self.plan_value(self.value_of(a)) {
                        PlanValue::Object(s) => s,
                        PlanValue::Bool(b) => b.to_string(),
                        PlanValue::Int(i) => i.to_string(),
                    })
                    .collect();
                let from = self.available_from(l.supporter);
                PlanCausalLink {
                    state_variable: format!(
                        "{}({})",
                        model
                            .state_variable(alpha.state_variable.state_variable)
                            .name,
                        args.join(", ")
                    ),
                    value: self.plan_value(self.value_of(beta.end_value())),
                    supporter: owner_action(l.supporter),
                    supported: owner_action(l.supported),
                    from: self.time_of(from.timepoint) + from.offset,
                    to: self.time_of(alpha.start.timepoint) + alpha.start.offset,
                }
            })
            .collect();
        let problem = model.problem();
        let problem_data = PlanInstance {
            method: None,
            variables: (0..problem.variables.len())
                .map(|v| self.plan_value(self.value_of(Term::Var(self.problem_var(v)))))
                .collect(),
            timepoints: (0..problem.timepoints.len())
                .map(|t| self.time_of(self.problem_timepoint(t)))
                .collect(),
        };
        let makespan = actions
            .iter()
            .filter(|a| a.primitive)
            .map(|a| a.end)
            .max()
            .unwrap_or(0);
        Plan {
            format_version: FORMAT_VERSION,
            actions,
            hierarchy,
            causal_links,
            problem: problem_data,
            stnu: self.stnu_data(&order, &action_id),
            makespan,
            stats,
        }
    }

    fn delay_value_in(&self, instance: usize, d: Delay) -> i64 {
        match d {
            Delay::Const(k) => k,
            Delay::Var { var, plus } => {
                let v = self.instances[instance].renaming.var(var);
                self.delay_value(Delay::Var { var: v, plus })
            }
        }
    }

    fn stnu_data(&self, order: &[usize], action_id: &[usize]) -> PlanStnu {
        let n = self.stn.num_timepoints();
        let mut names: Vec<String> = (0..n).map(|k| format!("t{k}")).collect();
        let problem = self.prep.model.problem();
        for (j, tp) in problem.timepoints.iter().enumerate() {
            names[self.stn_of[j].index()] = format!("problem.{}", tp.name);
        }
        for &i in order.iter().rev() {
            let inst = &self.instances[i];
            let ch = self.prep.chronicle(inst.template);
            for (j, tp) in ch.timepoints.iter().enumerate() {
                let t = self.stn_of[inst.renaming.timepoints[j].index()];
                if t != self.stn.origin() {
                    names[t.index()] = format!("a{}.{}", action_id[i], tp.name);
                }
            }
        }
        names[self.stn.origin().index()] = "origin".into();
        let mut contingent = vec![false; n];
        for c in &self.contingents {
            contingent[self.stn_of[c.to.index()].index()] = true;
        }
        PlanStnu {
            timepoints: names
                .into_iter()
                .enumerate()
                .map(|(k, name)| PlanTimepoint {
                    name,
                    contingent: contingent[k],
                    dispatch: self.stn.earliest(stnu::Timepoint::new(k)).unwrap_or(0),
                })
                .collect(),
            requirements: self
                .stn_constraints
                .iter()
                .filter(|c| !c.contingent)
                .map(|c| {
                    let Interval { lo, hi } = c.interval;
                    PlanConstraint {
                        from: c.from.index(),
                        to: c.to.index(),
                        min: lo,
                        max: hi,
                    }
                })
                .collect(),
            contingent_links: self
                .contingents
                .iter()
                .map(|c| PlanContingentLink {
                    from: self.stn_of[c.from.index()].index(),
                    to: self.stn_of[c.to.index()].index(),
                    min: self.delay_value(c.min),
                    max: self.delay_value(c.max),
                })
                .collect(),
        }
    }
}
