//! A search node of TemPlan: a partial plan φ = (A, S_T, T, C) with its
//! action and task instances, causal links, an incremental STN and a binding
//! network, all undone by decision levels (a trail, never copied).

use chronicle::{
    ActionId, Chronicle, Constraint, Delay, MethodId, Model, QualifiedTask, Renaming, StateVarId,
    TaskId, TemporalAssertion, Term, Time, TimepointId, VarId, separation_constraints,
};
use std::rc::Rc;

use rustc_hash::{FxHashMap, FxHashSet};
use serde::Serialize;
use stnu::{Interval, Stn};

use crate::bindings::{Arg, Bindings, Domain, Values};
use crate::{Controllability, PlanError};

/// A chronicle template the planner instantiates: an action template (a
/// primitive, or any action inserted or given without decomposition) or a
/// method (the action's body plus one decomposition).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Template {
    /// The body of an action template.
    Action(ActionId),
    /// A method's self-contained chronicle.
    Method(MethodId),
}

/// The model, preprocessed once per planning problem: value universe, tables,
/// template variable domains, and which templates change which state variable.
#[derive(Debug)]
pub(crate) struct Prepared<'m> {
    pub(crate) model: &'m Model,
    pub(crate) values: Values,
    tables: Vec<Vec<Vec<u32>>>,
    action_domains: Vec<Vec<Domain>>,
    method_domains: Vec<Vec<Domain>>,
    problem_domains: Vec<Domain>,
    /// Per state variable: the templates that may be inserted to support an
    /// assertion on it, with the index of their change in `all_assertions()`.
    /// A `motivated` action is one of them: inserted, it is an unmotivated
    /// action until a task (existing, or of a new parent) takes it.
    pub(crate) producers: Vec<Vec<(Template, usize)>>,
    /// Per task: the methods and actions (without methods) with a subtask of
    /// it, with the subtask's index in their chronicle (the parents a
    /// motivated action may get).
    pub(crate) parents: Vec<Vec<(Template, usize)>>,
    /// Per task and state variable: see [`task_change_delays`].
    pub(crate) task_change_delays: Vec<Vec<Option<i64>>>,
    /// Per task: a lower bound on its duration ([`task_min_durations`]),
    /// posted on each of its instances in the plan.
    pub(crate) task_min_durations: Vec<i64>,
    /// Per task: the tasks its refinements may (transitively) bring in,
    /// itself included.
    pub(crate) task_descendants: Vec<Vec<bool>>,
    /// Per task: whether an action that is not `motivated` may (transitively)
    /// bring it in, so that an instance of it can always get a parent.
    pub(crate) freely_motivated: Vec<bool>,
    /// The reachability analysis (`None`: grounding was capped).
    pub(crate) reach: Option<crate::heuristic::Reachability>,
    /// Per action template: the table of its reachable parameter groundings.
    reachable_table: Vec<Option<u32>>,
    /// Per state variable: its level in the abstraction hierarchy (see
    /// [`abstraction_levels`]).
    pub(crate) abstraction_level: Vec<u32>,
    /// Every action is `motivated`: when goals commit to tasks, nothing but
    /// the refinement of tasks adds to the plan.
    pub(crate) downward_only: bool,
}

/// The templates that may refine `task` (its methods and its primitive
/// actions), with their chronicles.
fn refinements_of(model: &Model, task: TaskId) -> impl Iterator<Item = (Template, &Chronicle)> {
    let methods = model
        .methods_of(task)
        .map(move |m| (Template::Method(m), &model.method(m).chronicle));
    let actions = model
        .actions_of(task)
        .filter(move |&a| model.is_primitive(a))
        .map(move |a| (Template::Action(a), &model.action(a).chronicle));
    methods.chain(actions)
}

/// The action a template instantiates (for a method, the method's action).
fn template_action(model: &Model, t: Template) -> ActionId {
    match t {
        Template::Action(a) => a,
        Template::Method(m) => model.method(m).action,
    }
}

/// Every task of the model, by id.
fn task_ids(model: &Model) -> impl Iterator<Item = TaskId> + '_ {
    model.tasks().iter().map(|t| {
        model
            .task_by_name(&t.name)
            .expect("the task is in the model")
    })
}

/// A delay too negative to matter: "no lower bound".
pub(crate) const UNBOUNDED_DELAY: i64 = i64::MIN / 4;

/// `lead + delay`, unbounded when either is (an unbounded delay plus a
/// finite one is no bound either).
fn delay_after(lead: i64, delay: i64) -> i64 {
    if lead <= UNBOUNDED_DELAY || delay <= UNBOUNDED_DELAY {
        UNBOUNDED_DELAY
    } else {
        lead.saturating_add(delay).max(UNBOUNDED_DELAY)
    }
}

/// Per task and state variable: a lower bound on the delay from the task's
/// start to the earliest instant at which a change on the state variable
/// brought in by its refinements (methods, primitive actions, their
/// subtasks, recursively) makes its new value available; `None` when no
/// refinement changes it. The bounds come from each template's constant
/// temporal constraints, each subtask lasting at least its least duration
/// ([`refinement_graph`], [`task_min_durations`]); a template whose
/// constraints are inconsistent is never applicable and counts for nothing.
fn task_change_delays(model: &Model, min_durations: &[i64]) -> Vec<Vec<Option<i64>>> {
    let nsv = model.state_variables().len();
    let ntasks = model.tasks().len();
    // Per task, per refinement: the least delay of each state variable's
    // own changes, and the subtasks with the least delay to their start.
    type Refinement = (Vec<Option<i64>>, Vec<(usize, i64)>);
    let refinements: Vec<Vec<Refinement>> = task_ids(model)
        .map(|task| {
            refinements_of(model, task)
                .filter_map(|(t, ch)| {
                    let net = refinement_graph(model, t, ch, min_durations)
                        .floyd_warshall()
                        .ok()?;
                    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
                    // The least `x − start`: minus the greatest `start − x`.
                    let least = |x: chronicle::TimepointId| {
                        net.upper(tp(x), tp(ch.start))
                            .map_or(UNBOUNDED_DELAY, |d| -d)
                    };
                    let mut own = vec![None; nsv];
                    for a in ch.all_assertions().filter(|a| a.is_change()) {
                        let sv = a.state_variable.state_variable.index();
                        let d = delay_after(least(a.end.timepoint), a.end.offset);
                        own[sv] = Some(own[sv].map_or(d, |o: i64| o.min(d)));
                    }
                    let subs = ch
                        .tasks
                        .iter()
                        .map(|sub| (sub.task.index(), least(sub.start)))
                        .collect();
                    Some((own, subs))
                })
                .collect()
        })
        .collect();
    let mut delays: Vec<Vec<Option<i64>>> = vec![vec![None; nsv]; ntasks];
    // Bellman–Ford style: the bounds only decrease; a bound still
    // decreasing after as many rounds as there are tasks comes from a cycle
    // of decreasing delays and has no lower bound (each is set so once, so
    // the rounds end).
    for round in 0.. {
        let mut changed = false;
        for t in 0..ntasks {
            for (own, subs) in &refinements[t] {
                for sv in 0..nsv {
                    let mut best = own[sv];
                    for &(sub, lead) in subs {
                        if let Some(d) = delays[sub][sv] {
                            let d = delay_after(lead, d);
                            best = Some(best.map_or(d, |b| b.min(d)));
                        }
                    }
                    if let Some(b) = best
                        && delays[t][sv].is_none_or(|d| b < d)
                    {
                        delays[t][sv] = Some(if round > ntasks { UNBOUNDED_DELAY } else { b });
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    delays
}

/// Per task: a lower bound on its duration, the least over its refinements
/// (methods and primitive actions) of the least `end − start` that the
/// template's constant temporal constraints allow ([`crate::heuristic::template_graph`])
/// when each of its subtasks lasts at least its own bound. Computed as a
/// fixpoint from 0 up: each round's bounds are lower bounds, since a round
/// only uses subtask bounds already proved, so the rounds may stop at
/// [`MIN_DURATION_ROUNDS`] (a recursion without a base case raises its
/// bound every round; one whose base case is long, a step at a time) with
/// bounds that still hold. FAPE's ANML reader also gives each subtask a
/// least duration (computed in the order actions are declared, 1 for a
/// task not yet declared).
///
/// With them the earliest times order the front-to-back search's flaws as
/// the plan will run: on blocks_ipc2-full-hier it refines the `DoStack`
/// tasks, which may start at 0, before the conditions of a `pickup` that
/// two `uncover`s put at 2 at the earliest, and so no longer links the
/// first `pickup` to the initial `handempty` before the other tasks are
/// in. Alone (release, `--strategy front-to-back`): p05-0 in 2 582 nodes
/// (not in 20 s before, 183 802 nodes), p04-1 in 293 (14 927), hiking p07
/// in 2 282 (not in 20 s). Its nodes cost more (turnandopen_ipc8-hier p04:
/// 2 172 nodes in 23.8 s against 2 469 in 17.1 s), and on docks-full-hier
/// p0 it recursed down `navigate` without end (1 287 nodes in 20 s; 410 to
/// the plan before) until a goal whose robot is unbound was committed only
/// to tasks that may give it its value ([`PartialPlan::changed_keys`]:
/// 226 nodes).
fn task_min_durations(model: &Model) -> Vec<i64> {
    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
    let mut bounds = vec![0i64; model.tasks().len()];
    for _ in 0..MIN_DURATION_ROUNDS {
        let mut changed = false;
        for task in task_ids(model) {
            let least = refinements_of(model, task)
                .filter_map(|(t, ch)| {
                    // An inconsistent template is never applicable.
                    let net = refinement_graph(model, t, ch, &bounds)
                        .floyd_warshall()
                        .ok()?;
                    Some(
                        net.upper(tp(ch.end), tp(ch.start))
                            .map_or(0, |d| (-d).max(0)),
                    )
                })
                .min()
                .unwrap_or(0);
            if least > bounds[task.index()] {
                bounds[task.index()] = least;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    bounds
}

/// The distance graph of a refinement's constant temporal constraints
/// ([`crate::heuristic::template_graph`]) with each of its subtasks lasting
/// at least its bound in `min_durations`, at least 0: whatever refines a
/// task is an action or a method of one, and the lowering gives every
/// action a duration of at least 1.
fn refinement_graph(
    model: &Model,
    template: Template,
    ch: &Chronicle,
    min_durations: &[i64],
) -> stnu::DistanceGraph {
    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
    let duration = model
        .action(template_action(model, template))
        .duration_constraint();
    let mut graph = crate::heuristic::template_graph(ch, &duration);
    for sub in &ch.tasks {
        graph.add_edge(tp(sub.end), tp(sub.start), -min_durations[sub.task.index()]);
    }
    graph
}

/// The most rounds of [`task_min_durations`]' fixpoint.
const MIN_DURATION_ROUNDS: usize = 32;

/// Per state variable, its level in the model's abstraction hierarchy, 0
/// the most abstract: Knoblock's ordered-monotonicity hierarchy ("Automatically
/// generating abstractions for planning", 1994), lifted to state-variable
/// symbols as FAPE lifts it. A template that changes `x` puts `x` at a level
/// no lower than every other state variable it changes or requires, so the
/// strongly connected components of that relation, in topological order,
/// are the levels (one per component; components the relation does not
/// order keep the order Tarjan's algorithm finds): achieving a goal of
/// level k brings in goals of level k and greater only, never of a more
/// abstract one.
fn abstraction_levels(model: &Model) -> Vec<u32> {
    let mut graph = petgraph::graph::DiGraph::<(), ()>::new();
    let nodes: Vec<_> = model
        .state_variables()
        .iter()
        .map(|_| graph.add_node(()))
        .collect();
    let chronicles = model
        .actions()
        .iter()
        .map(|a| &a.chronicle)
        .chain(model.methods().iter().map(|m| &m.chronicle));
    for ch in chronicles {
        let changed: Vec<usize> = ch
            .all_assertions()
            .filter(|a| a.is_change())
            .map(|a| a.state_variable.state_variable.index())
            .collect();
        let required: Vec<usize> = ch
            .all_assertions()
            .filter(|a| a.needs_support())
            .map(|a| a.state_variable.state_variable.index())
            .collect();
        for &x in &changed {
            for &y in changed.iter().chain(&required) {
                if x != y {
                    graph.update_edge(nodes[x], nodes[y], ());
                }
            }
        }
    }
    // Tarjan lists the components sinks first (reverse topological order).
    let components = petgraph::algo::tarjan_scc(&graph);
    let top = components.len().saturating_sub(1);
    let mut level = vec![0; nodes.len()];
    for (k, component) in components.iter().enumerate() {
        for x in component {
            level[x.index()] = (top - k) as u32;
        }
    }
    level
}

/// Per task: the tasks its refinements may bring in, transitively, itself
/// included.
fn task_descendants(model: &Model) -> Vec<Vec<bool>> {
    let n = model.tasks().len();
    let children: Vec<Vec<usize>> = task_ids(model)
        .map(|task| {
            refinements_of(model, task)
                .flat_map(|(_, ch)| ch.tasks.iter().map(|t| t.task.index()))
                .collect()
        })
        .collect();
    (0..n)
        .map(|root| {
            let mut seen = vec![false; n];
            let mut todo = vec![root];
            seen[root] = true;
            while let Some(t) = todo.pop() {
                for &c in &children[t] {
                    if !seen[c] {
                        seen[c] = true;
                        todo.push(c);
                    }
                }
            }
            seen
        })
        .collect()
}

fn chronicle_ints(ch: &Chronicle, ints: &mut Vec<i64>) {
    let mut found = Vec::new();
    let mut term = |t: &Term| {
        if let Term::Value(chronicle::Value::Int(i)) = t {
            found.push(*i);
        }
    };
    for a in ch.all_assertions() {
        a.terms().for_each(|t| term(&t));
    }
    for t in &ch.tasks {
        t.args.iter().for_each(&mut term);
    }
    for a in &ch.actions {
        a.args.iter().for_each(&mut term);
    }
    for c in &ch.constraints {
        match c {
            Constraint::Eq(a, b) | Constraint::Neq(a, b) => {
                term(a);
                term(b);
            }
            Constraint::InSet { values, .. } => {
                for v in values {
                    term(&Term::Value(*v));
                }
            }
            Constraint::Table { args, value, .. } => {
                args.iter().for_each(&mut term);
                term(value);
            }
            _ => {}
        }
    }
    ints.extend(found);
    for v in &ch.variables {
        ints.extend(small_range(&v.value_type).into_iter().flatten());
    }
}

/// A bounded integer type of at most this many values brings all of them
/// into the value universe.
const SMALL_INTEGER_RANGE: i64 = 4096;

/// The values of `t` when it is a bounded integer type of at most
/// [`SMALL_INTEGER_RANGE`] values.
fn small_range(t: &chronicle::ValueType) -> Option<std::ops::RangeInclusive<i64>> {
    match *t {
        chronicle::ValueType::Integer {
            min: Some(lo),
            max: Some(hi),
        } if hi.saturating_sub(lo) < SMALL_INTEGER_RANGE => Some(lo..=hi),
        _ => None,
    }
}

fn check_template(ch: &Chronicle, what: &str) -> Result<(), PlanError> {
    if !ch.actions.is_empty() {
        return Err(PlanError::Unsupported(format!(
            "{what} contains action instances (only tasks are instantiated)"
        )));
    }
    Ok(())
}

impl<'m> Prepared<'m> {
    pub(crate) fn new(model: &'m Model) -> Result<Prepared<'m>, PlanError> {
        let mut ints = Vec::new();
        for c in model.constants() {
            for row in c.rows() {
                for v in row.args.iter().chain(std::iter::once(&row.value)) {
                    if let chronicle::Value::Int(i) = v {
                        ints.push(*i);
                    }
                }
            }
        }
        for a in model.actions() {
            chronicle_ints(&a.chronicle, &mut ints);
            check_template(&a.chronicle, &format!("action `{}`", a.name))?;
        }
        for m in model.methods() {
            chronicle_ints(&m.chronicle, &mut ints);
            check_template(&m.chronicle, &format!("method `{}`", m.name))?;
        }
        chronicle_ints(model.problem(), &mut ints);
        for sv in model.state_variables() {
            ints.extend(small_range(&sv.value_type).into_iter().flatten());
        }
        let values = Values::new(model, ints)?;
        let mut tables = Vec::new();
        for c in model.constants() {
            let mut rows = Vec::with_capacity(c.rows().len());
            for row in c.rows() {
                let mut r = Vec::with_capacity(row.args.len() + 1);
                for v in row.args.iter().chain(std::iter::once(&row.value)) {
                    r.push(values.index(*v)?);
                }
                rows.push(r);
            }
            tables.push(rows);
        }
        let domains = |ch: &Chronicle| -> Result<Vec<Domain>, PlanError> {
            ch.variables
                .iter()
                .map(|v| values.domain_of(model, &v.value_type))
                .collect()
        };
        let action_domains: Vec<Vec<Domain>> = model
            .actions()
            .iter()
            .map(|a| domains(&a.chronicle))
            .collect::<Result<_, _>>()?;
        let method_domains: Vec<Vec<Domain>> = model
            .methods()
            .iter()
            .map(|m| domains(&m.chronicle))
            .collect::<Result<_, _>>()?;
        let problem_domains = domains(model.problem())?;
        let downward_only = model.actions().iter().all(|a| a.motivated);
        let reach = crate::heuristic::Reachability::new(
            model,
            &values,
            &action_domains,
            &method_domains,
            &problem_domains,
            downward_only,
        );
        let mut reachable_table = vec![None; model.actions().len()];
        if let Some(r) = &reach {
            for (i, rows) in r.groundings.iter().enumerate() {
                if let Some(rows) = rows {
                    reachable_table[i] = Some(tables.len() as u32);
                    tables.push(rows.clone());
                }
            }
        }
        let mut producers = vec![Vec::new(); model.state_variables().len()];
        for (i, a) in model.actions().iter().enumerate() {
            let id = model
                .action_by_name(&a.name)
                .expect("the action is in the model");
            debug_assert_eq!(id.index(), i);
            let templates: Vec<(Template, &Chronicle)> = if model.is_primitive(id) {
                vec![(Template::Action(id), &a.chronicle)]
            } else {
                model
                    .methods_of(a.task)
                    .filter(|&m| model.method(m).action == id)
                    .map(|m| (Template::Method(m), &model.method(m).chronicle))
                    .collect()
            };
            for (t, ch) in templates {
                for (k, assertion) in ch.all_assertions().enumerate() {
                    if assertion.is_change() {
                        producers[assertion.state_variable.state_variable.index()].push((t, k));
                    }
                }
            }
        }
        let task_min_durations = task_min_durations(model);
        let task_change_delays = task_change_delays(model, &task_min_durations);
        let mut parents = vec![Vec::new(); model.tasks().len()];
        for task in task_ids(model) {
            for (t, ch) in refinements_of(model, task) {
                for (k, sub) in ch.tasks.iter().enumerate() {
                    parents[sub.task.index()].push((t, k));
                }
            }
        }
        let task_descendants = task_descendants(model);
        let mut freely_motivated = vec![false; model.tasks().len()];
        for task in task_ids(model) {
            for (t, ch) in refinements_of(model, task) {
                if !model.action(template_action(model, t)).motivated {
                    for sub in &ch.tasks {
                        for (d, &under) in task_descendants[sub.task.index()].iter().enumerate() {
                            freely_motivated[d] |= under;
                        }
                    }
                }
            }
        }
        Ok(Prepared {
            model,
            values,
            tables,
            action_domains,
            method_domains,
            problem_domains,
            producers,
            parents,
            task_change_delays,
            task_min_durations,
            task_descendants,
            freely_motivated,
            reach,
            reachable_table,
            abstraction_level: abstraction_levels(model),
            downward_only,
        })
    }

    pub(crate) fn chronicle(&self, t: Template) -> &'m Chronicle {
        match t {
            Template::Action(a) => &self.model.action(a).chronicle,
            Template::Method(m) => &self.model.method(m).chronicle,
        }
    }

    /// Per action template, the domains of its chronicle's variables.
    pub(crate) fn action_domains(&self) -> &[Vec<Domain>] {
        &self.action_domains
    }

    pub(crate) fn template_domains(&self, t: Template) -> &[Domain] {
        match t {
            Template::Action(a) => &self.action_domains[a.index()],
            Template::Method(m) => &self.method_domains[m.index()],
        }
    }

    /// The action a template instantiates.
    pub(crate) fn action_of(&self, t: Template) -> ActionId {
        template_action(self.model, t)
    }
}

/// An assertion of the partial plan, in S_T or T.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanAssertion {
    /// The assertion, on the plan's variables and timepoints.
    pub assertion: TemporalAssertion,
    /// Whether it is in T: it needs a causal support.
    pub needs_support: bool,
    /// In S_T a priori (initial state, exogenous events, assignments): it may
    /// support others even if it is a persistence.
    pub a_priori: bool,
    /// The persistence a causal link adds between supporter and supported.
    pub from_link: bool,
    /// The instance it comes from (`None`: φ0 or a causal link).
    pub owner: Option<usize>,
    /// The causal link that supports it, once supported.
    pub link: Option<usize>,
    /// The task whose refinements must bring its supporter, once committed
    /// to one ([`Resolver::CommitToTask`](crate::Resolver::CommitToTask)).
    pub committed_to: Option<usize>,
}

/// A task of the partial plan, refined or not.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanTask {
    /// The temporally qualified task, on the plan's ids.
    pub task: QualifiedTask,
    /// The instance whose chronicle holds it (`None`: φ0).
    pub owner: Option<usize>,
    /// The instance that refines it, once refined.
    pub refined_by: Option<usize>,
}

/// An instance of a template in the partial plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Instance {
    /// What was instantiated.
    pub template: Template,
    /// The action it is an instance of (for a method, the method's action).
    pub action: ActionId,
    /// Where the template's variables and timepoints went.
    pub renaming: Renaming,
    /// The action's start and end.
    pub start: TimepointId,
    /// The action's end.
    pub end: TimepointId,
    /// The task it refines, if any.
    pub refines: Option<usize>,
}

/// A causal link: assertion `supporter` gives assertion `supported` the value
/// it needs at its start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct CausalLink {
    /// Index of the supporting assertion.
    pub supporter: usize,
    /// Index of the supported assertion.
    pub supported: usize,
    /// The persistence added between them, if they do not meet.
    pub persistence: Option<usize>,
}

/// A contingent link of the plan, on its timepoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Contingent {
    pub(crate) from: TimepointId,
    pub(crate) to: TimepointId,
    pub(crate) min: Delay,
    pub(crate) max: Delay,
}

/// A temporal constraint whose bound depends on an integer variable: posted
/// relaxed (by the extreme values of the domain), again as the domain
/// narrows, then exactly once bound.
#[derive(Clone, Copy, Debug)]
struct VariableDelay {
    from: TimepointId,
    to: TimepointId,
    min: Option<Delay>,
    max: Option<Delay>,
    contingent: bool,
}

/// A constraint of the STN, as added.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct StnConstraint {
    pub(crate) from: stnu::Timepoint,
    pub(crate) to: stnu::Timepoint,
    pub(crate) interval: Interval,
    /// The image of a contingent link (not a requirement of the STNU).
    pub(crate) contingent: bool,
}

/// The partial plan is inconsistent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Dead;

impl From<crate::bindings::Wipeout> for Dead {
    fn from(_: crate::bindings::Wipeout) -> Dead {
        Dead
    }
}

/// The separation disjuncts of a pair of assertions, shared by the cache.
pub(crate) type Disjuncts = Rc<[Vec<Constraint>]>;

/// A pair's separation disjuncts and, when some meet and strict orderings
/// merge, the merged list.
pub(crate) type Separations = (Disjuncts, Option<Vec<Vec<Constraint>>>);

#[derive(Clone, Copy, Debug)]
enum Undo {
    /// A pair of assertions was found unable to conflict.
    Safe(usize, usize),
    Supported(usize),
    Refined(usize),
    Motivated(usize),
    DelayExact(usize),
    /// An assertion's commitment, and the one it had before.
    Committed(usize, Option<usize>),
}

#[derive(Clone, Copy, Debug)]
struct Level {
    variables: usize,
    timepoints: usize,
    stn_constraints: usize,
    contingents: usize,
    delays: usize,
    assertions: usize,
    tasks: usize,
    instances: usize,
    links: usize,
    trail: usize,
}

/// A partial plan: the search node of TemPlan. Built from φ0 by
/// [`PartialPlan::new`], refined by [`PartialPlan::apply`] (one decision level
/// per resolver) and restored by [`PartialPlan::undo`].
#[derive(Debug)]
pub struct PartialPlan<'m> {
    /// The preprocessed model, shared by the searches of a portfolio.
    pub(crate) prep: Rc<Prepared<'m>>,
    pub(crate) controllability: Controllability,
    pub(crate) ranking: crate::Ranking,
    /// Whether an open goal waits while an unrefined task may still change
    /// its state variable in time (see [`Flaw::UnsupportedAssertion`]).
    ///
    /// [`Flaw::UnsupportedAssertion`]: crate::Flaw::UnsupportedAssertion
    pub(crate) goals_wait: bool,
    /// Whether a goal waits only for the tasks whose ground refinements
    /// may change its ground state variable (see
    /// [`PartialPlan::set_goals_wait_by_arguments`]).
    pub(crate) goals_wait_by_arguments: bool,
    /// Whether an open goal may be committed to an open task that may
    /// change its state variable in time (see
    /// [`PartialPlan::set_goals_commit`]).
    pub(crate) goals_commit: bool,
    /// Owns the plan's variables and timepoints (the elements live below).
    pub(crate) chronicle: Chronicle,
    pub(crate) bindings: Bindings,
    pub(crate) stn: Stn,
    /// The STN timepoint of each plan timepoint (a task and the action that
    /// refines it share their start and end).
    pub(crate) stn_of: Vec<stnu::Timepoint>,
    pub(crate) stn_constraints: Vec<StnConstraint>,
    pub(crate) contingents: Vec<Contingent>,
    delays: Vec<VariableDelay>,
    delay_exact: Vec<bool>,
    pub(crate) assertions: Vec<PlanAssertion>,
    pub(crate) tasks: Vec<PlanTask>,
    pub(crate) instances: Vec<Instance>,
    pub(crate) links: Vec<CausalLink>,
    /// The STN timepoint of φ0's end: every action ends before it.
    pub(crate) plan_end: stnu::Timepoint,
    /// Where φ0's variables and timepoints went.
    problem_renaming: Renaming,
    trail: Vec<Undo>,
    levels: Vec<Level>,
    /// Pairs of assertions `(i, j)`, `i < j`, found unable to conflict (some
    /// separation entailed, or arguments that cannot unify). Constraints
    /// only grow below a node, so a pair stays safe until the level that
    /// found it is undone (it is on the trail).
    pub(crate) safe_pairs: FxHashSet<(usize, usize)>,
    /// The separation disjuncts (`chronicle::separation_constraints`) of
    /// pairs of assertions `(i, j)`, `i < j`, in row `j`. They depend on
    /// the two assertions only, so a row outlives the undoing of its
    /// assertion: the search re-applies the resolvers it probed or left, and
    /// the assertion it re-creates at that index is most often the same
    /// (docks-hier hier.2c, exact-counts search alone: 2.7 s instead of 3.3
    /// s when rows went with their assertion). Recomputing them at every
    /// node for every possibly conflicting pair was a fifth of the time per
    /// node on the dock-worker-robots example.
    separation_cache: Vec<SeparationRow>,
    /// The stamp the next assertion unlike the last at its index gets.
    next_stamp: u64,
    /// The pairs [`conflicts`](Self::conflicts) found possibly conflicting,
    /// with their unentailed separations, for the state it saw: emptied by
    /// every `push` and `undo`, so that flaw selection and the threat's
    /// resolvers reuse them instead of asking the STN again.
    pub(crate) current_separations: FxHashMap<(usize, usize), Separations>,
    /// Per decision level (index: the number of levels open, 0 for φ0's
    /// plan), the pairs [`conflicts`](Self::conflicts) found possibly
    /// conflicting there, once it has looked: below it only these pairs and
    /// those of assertions added since can conflict, since a safe pair stays
    /// safe. Entries of undone levels are dropped.
    pub(crate) open_pairs: Vec<Option<OpenPairs>>,
    /// Pairs of assertions checked for a possible conflict so far (see
    /// [`PartialPlan::work`]).
    pub(crate) pair_checks: u64,
}

/// The work of checking one pair of assertions for a conflict, in the
/// units of [`stnu::Stn::work`] (see [`PartialPlan::work`]).
const PAIR_CHECK_WORK: u64 = 3;

/// The pairs of assertions `(i, j)`, `i < j < assertions`, that may conflict
/// in the state of one decision level (see [`PartialPlan::open_pairs`]).
#[derive(Clone, Debug)]
pub(crate) struct OpenPairs {
    /// How many assertions the plan had.
    pub(crate) assertions: usize,
    /// The pairs, by state variable symbol, then in index order.
    pub(crate) pairs: Vec<(usize, usize)>,
}

impl<'m> PartialPlan<'m> {
    /// The partial plan of φ0: its variables, timepoints, assertions, tasks
    /// and constraints, and an instance of each action φ0 lists (their
    /// chronicles are instantiated here). `Ok(None)` when φ0's constraints are
    /// inconsistent.
    pub fn new(
        model: &'m Model,
        controllability: Controllability,
    ) -> Result<Option<PartialPlan<'m>>, PlanError> {
        PartialPlan::from_prepared(Rc::new(Prepared::new(model)?), controllability)
    }

    /// [`new`](Self::new) on a model already preprocessed.
    pub(crate) fn from_prepared(
        prep: Rc<Prepared<'m>>,
        controllability: Controllability,
    ) -> Result<Option<PartialPlan<'m>>, PlanError> {
        let model = prep.model;
        let tables = prep.tables.clone();
        let problem = model.problem();
        let stn = Stn::new();
        let origin = stn.origin();
        let mut plan = PartialPlan {
            prep,
            controllability,
            ranking: crate::Ranking::OpenFlaws,
            goals_wait: true,
            goals_wait_by_arguments: false,
            goals_commit: false,
            chronicle: Chronicle::new(),
            bindings: Bindings::new(tables),
            stn_of: Vec::new(),
            stn_constraints: Vec::new(),
            contingents: Vec::new(),
            delays: Vec::new(),
            delay_exact: Vec::new(),
            assertions: Vec::new(),
            tasks: Vec::new(),
            instances: Vec::new(),
            links: Vec::new(),
            plan_end: origin,
            problem_renaming: Renaming {
                variables: Vec::new(),
                timepoints: Vec::new(),
            },
            trail: Vec::new(),
            levels: Vec::new(),
            safe_pairs: FxHashSet::default(),
            separation_cache: Vec::new(),
            next_stamp: 0,
            current_separations: FxHashMap::default(),
            open_pairs: vec![None],
            pair_checks: 0,
            stn,
        };
        plan.chronicle.variables.clear();
        plan.chronicle.timepoints.clear();
        let renaming = plan.chronicle.import(problem);
        plan.chronicle.start = renaming.timepoint(problem.start);
        plan.chronicle.end = renaming.timepoint(problem.end);
        plan.problem_renaming = renaming.clone();
        let imported = plan.take_elements();
        for d in &plan.prep.problem_domains {
            plan.bindings.add_var(d.clone());
        }
        for (i, _) in problem.timepoints.iter().enumerate() {
            let t = if i == problem.start.index() {
                origin
            } else {
                plan.stn.add_timepoint()
            };
            plan.stn_of.push(t);
        }
        plan.plan_end = plan.stn_of[plan.chronicle.end.index()];
        let ok = plan.build_root(imported).is_ok();
        if !ok {
            return Ok(None);
        }
        for a in &problem.actions {
            let template = Template::Action(a.action);
            let args: Vec<Term> = a.args.iter().map(|&t| renaming.term(t)).collect();
            let (s, e) = (renaming.timepoint(a.start), renaming.timepoint(a.end));
            let within = [s, e]
                .into_iter()
                .all(|t| plan.ends_within_plan(plan.stn_of[t.index()]).is_ok());
            if !within
                || plan
                    .instantiate(template, Some((s, e)), Some(&args), None)
                    .is_err()
                || plan.close().is_err()
            {
                return Ok(None);
            }
        }
        Ok(Some(plan))
    }

    fn build_root(&mut self, imported: Imported) -> Result<(), Dead> {
        let origin = self.stn.origin();
        for i in 0..self.stn_of.len() {
            if self.stn_of[i] != origin {
                let t = self.stn_of[i];
                self.add_stn(origin, t, Some(0), None, false)?;
            }
        }
        self.register(imported, None)?;
        // φ0's tasks happen within φ0, like every action (the plan's
        // horizon; an exogenous event of φ0 may come later).
        for k in 0..self.tasks.len() {
            let (s, e) = (self.tasks[k].task.start, self.tasks[k].task.end);
            for t in [s, e] {
                self.ends_within_plan(self.stn_of[t.index()])?;
            }
        }
        self.close()
    }

    /// Adds `t ≤ end of φ0` (nothing for φ0's end itself).
    fn ends_within_plan(&mut self, t: stnu::Timepoint) -> Result<(), Dead> {
        if t == self.plan_end {
            return Ok(());
        }
        self.add_stn(t, self.plan_end, Some(0), None, false)
    }

    /// Removes the elements `import` appended, keeping variables and timepoints.
    fn take_elements(&mut self) -> Imported {
        Imported {
            tasks: std::mem::take(&mut self.chronicle.tasks),
            supported: std::mem::take(&mut self.chronicle.supported),
            assertions: std::mem::take(&mut self.chronicle.assertions),
            constraints: std::mem::take(&mut self.chronicle.constraints),
        }
    }

    /// The plan variable of φ0's variable number `i`.
    pub(crate) fn problem_var(&self, i: usize) -> VarId {
        self.problem_renaming.variables[i]
    }

    /// The plan timepoint of φ0's timepoint number `i`.
    pub(crate) fn problem_timepoint(&self, i: usize) -> TimepointId {
        self.problem_renaming.timepoints[i]
    }

    /// The model planned for.
    pub fn model(&self) -> &'m Model {
        self.prep.model
    }

    /// The plan's variables and timepoints (its other elements are in
    /// [`assertions`](Self::assertions), [`tasks`](Self::tasks), ...).
    pub fn chronicle(&self) -> &Chronicle {
        &self.chronicle
    }

    /// S_T and T.
    pub fn assertions(&self) -> &[PlanAssertion] {
        &self.assertions
    }

    /// Every task, refined or not.
    pub fn tasks(&self) -> &[PlanTask] {
        &self.tasks
    }

    /// The instances of templates.
    pub fn instances(&self) -> &[Instance] {
        &self.instances
    }

    /// The causal links.
    pub fn links(&self) -> &[CausalLink] {
        &self.links
    }

    /// Sets the heuristic [`heuristic`](Self::heuristic) computes.
    pub fn set_ranking(&mut self, ranking: crate::Ranking) {
        self.ranking = ranking;
    }

    /// Whether open goals wait for the unrefined tasks that may support them
    /// (the default) or are listed as soon as they are open.
    pub fn set_goals_wait(&mut self, wait: bool) {
        self.goals_wait = wait;
    }

    /// Whether a waiting goal waits only for the unrefined tasks some of
    /// whose ground refinements (for the values their arguments may still
    /// take) change its ground state variable, instead of every task that
    /// may change its state variable's symbol. Needs the goal's arguments
    /// bound and the methods grounded; otherwise the goal waits as before.
    /// When goals commit to tasks ([`set_goals_commit`](Self::set_goals_commit)),
    /// a goal is committed only to such a task, and, if the value it needs
    /// is bound, only to one that may give its ground state variable that
    /// value.
    pub fn set_goals_wait_by_arguments(&mut self, by_arguments: bool) {
        self.goals_wait_by_arguments = by_arguments;
    }

    /// Whether an open goal also has a resolver per open task that may
    /// change its state variable in time: commit it to that task, whose
    /// refinements must then bring its supporter
    /// ([`Resolver::CommitToTask`](crate::Resolver::CommitToTask), FAPE's
    /// support by a future task); no `motivated` action is then inserted to
    /// support a goal. Meant for goals that do not wait
    /// ([`PartialPlan::set_goals_wait`]).
    pub fn set_goals_commit(&mut self, commit: bool) {
        self.goals_commit = commit;
    }

    /// The work done on this plan so far, never undone: its network's
    /// ([`Stn::work`]) plus its bindings' (one per unification test, twelve per
    /// propagator revision) plus three per pair of assertions checked for a
    /// conflict. The weights are a least-squares fit of the time the searches
    /// of a portfolio spent, with 160 per expansion (the portfolio's
    /// `EXPANSION_WORK`); one unit is 68 to 87 ns (two fits). Measured with
    /// `bench/work-fit` (46 problems, 15 s each): within a portfolio, a
    /// search's share of the time is within a factor 1.25 of its share of
    /// this work for 79 % of the searches, 1.87 at worst; with the network's
    /// work and 64 per expansion, the measure before, for 46 %, 5.5 at worst.
    pub fn work(&self) -> u64 {
        self.stn.work() + self.bindings.work() + PAIR_CHECK_WORK * self.pair_checks
    }

    /// Number of open decision levels (the node's depth).
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// The values variable `v` may still take.
    pub fn domain(&self, v: VarId) -> Vec<chronicle::Value> {
        self.bindings
            .domain(v.index() as u32)
            .iter()
            .map(|i| self.prep.values.value(i))
            .collect()
    }

    /// Earliest and latest time of an instant (relative to φ0's start).
    pub fn window(&self, time: Time) -> (Option<i64>, Option<i64>) {
        let t = self.stn_of[time.timepoint.index()];
        (
            self.stn.earliest(t).map(|x| x + time.offset),
            self.stn.latest(t).map(|x| x + time.offset),
        )
    }

    /// The earliest time at which task `t` may start (`i64::MIN` when
    /// nothing bounds it from below).
    pub(crate) fn earliest_start(&self, t: usize) -> i64 {
        self.earliest(Time::at(self.tasks[t].task.start))
    }

    /// The abstraction level of assertion `a`'s state variable (0 the most
    /// abstract, see [`abstraction_levels`]).
    pub(crate) fn abstraction_level(&self, a: usize) -> u32 {
        self.prep.abstraction_level[self.symbol(a).index()]
    }

    /// The earliest time at which assertion `a` may start (`i64::MIN` when
    /// nothing bounds it from below).
    pub(crate) fn earliest_need(&self, a: usize) -> i64 {
        self.earliest(self.assertions[a].assertion.start)
    }

    /// The earliest value of `time` (`i64::MIN` when unbounded below).
    fn earliest(&self, time: Time) -> i64 {
        self.window(time).0.unwrap_or(i64::MIN)
    }

    /// Opens a decision level.
    pub(crate) fn push(&mut self) {
        self.levels.push(Level {
            variables: self.chronicle.variables.len(),
            timepoints: self.chronicle.timepoints.len(),
            stn_constraints: self.stn_constraints.len(),
            contingents: self.contingents.len(),
            delays: self.delays.len(),
            assertions: self.assertions.len(),
            tasks: self.tasks.len(),
            instances: self.instances.len(),
            links: self.links.len(),
            trail: self.trail.len(),
        });
        self.bindings.push();
        self.stn.push();
        self.current_separations.clear();
        self.open_pairs.push(None);
    }

    /// Closes the innermost decision level, restoring the plan it was opened
    /// on. Returns `false` when no level is open (the plan is φ0's).
    pub fn undo(&mut self) -> bool {
        let Some(l) = self.levels.pop() else {
            return false;
        };
        while self.trail.len() > l.trail {
            match self.trail.pop() {
                Some(Undo::Safe(i, j)) => {
                    self.safe_pairs.remove(&(i, j));
                }
                Some(Undo::Supported(a)) => self.assertions[a].link = None,
                Some(Undo::Refined(t)) => self.tasks[t].refined_by = None,
                Some(Undo::Motivated(i)) => self.instances[i].refines = None,
                Some(Undo::DelayExact(d)) => self.delay_exact[d] = false,
                Some(Undo::Committed(a, before)) => self.assertions[a].committed_to = before,
                None => {}
            }
        }
        self.chronicle.variables.truncate(l.variables);
        self.chronicle.timepoints.truncate(l.timepoints);
        self.stn_of.truncate(l.timepoints);
        self.stn_constraints.truncate(l.stn_constraints);
        self.contingents.truncate(l.contingents);
        self.delays.truncate(l.delays);
        self.delay_exact.truncate(l.delays);
        self.assertions.truncate(l.assertions);
        self.tasks.truncate(l.tasks);
        self.instances.truncate(l.instances);
        self.links.truncate(l.links);
        self.bindings.pop();
        self.stn.pop();
        self.current_separations.clear();
        self.open_pairs.truncate(self.levels.len() + 1);
        true
    }

    pub(crate) fn arg(&self, t: Term) -> Arg {
        match t {
            Term::Var(v) => Arg::Var(v.index() as u32),
            // Every value of the model is in the universe (checked by `Prepared`).
            Term::Value(x) => Arg::Val(self.prep.values.universe.index(x).unwrap_or(u32::MAX)),
        }
    }

    fn add_stn(
        &mut self,
        from: stnu::Timepoint,
        to: stnu::Timepoint,
        lo: Option<i64>,
        hi: Option<i64>,
        contingent: bool,
    ) -> Result<(), Dead> {
        if lo.is_none() && hi.is_none() {
            return Ok(());
        }
        let interval = Interval { lo, hi };
        self.stn
            .add_constraint(from, to, interval)
            .map_err(|_| Dead)?;
        self.stn_constraints.push(StnConstraint {
            from,
            to,
            interval,
            contingent,
        });
        Ok(())
    }

    /// The least and greatest values of delay `d` (a variable's, plus its
    /// offset, over its domain's integers).
    pub(crate) fn delay_bounds(&self, d: Delay) -> (Option<i64>, Option<i64>) {
        match d {
            Delay::Const(k) => (Some(k), Some(k)),
            Delay::Var { var, plus } => {
                let ints = self
                    .bindings
                    .domain(var.index() as u32)
                    .iter()
                    .filter_map(|i| self.prep.values.universe.int(i));
                let (mut lo, mut hi) = (None::<i64>, None::<i64>);
                for x in ints {
                    lo = Some(lo.map_or(x, |l| l.min(x)));
                    hi = Some(hi.map_or(x, |h| h.max(x)));
                }
                (lo.map(|l| l + plus), hi.map(|h| h + plus))
            }
        }
    }

    /// Adds `min ≤ to − from ≤ max` (bounds may be variable delays).
    fn add_temporal(
        &mut self,
        from: TimepointId,
        to: TimepointId,
        min: Option<Delay>,
        max: Option<Delay>,
        contingent: bool,
    ) -> Result<(), Dead> {
        let lo = min.and_then(|d| self.delay_bounds(d).0);
        let hi = max.and_then(|d| self.delay_bounds(d).1);
        if min.is_some_and(|d| d.var().is_some()) || max.is_some_and(|d| d.var().is_some()) {
            if min.is_some_and(|d| d.var().is_some() && self.delay_bounds(d).0.is_none())
                || max.is_some_and(|d| d.var().is_some() && self.delay_bounds(d).1.is_none())
            {
                // A delay variable with no integer value left.
                return Err(Dead);
            }
            self.delays.push(VariableDelay {
                from,
                to,
                min,
                max,
                contingent,
            });
            self.delay_exact.push(false);
        }
        let (f, t) = (self.stn_of[from.index()], self.stn_of[to.index()]);
        self.add_stn(f, t, lo, hi, contingent)
    }

    /// Adds a constraint of C.
    pub(crate) fn add_constraint(&mut self, c: &Constraint) -> Result<(), Dead> {
        match c {
            Constraint::Temporal(t) => self.add_temporal(t.from, t.to, t.min, t.max, false),
            Constraint::Contingent(l) => {
                self.contingents.push(Contingent {
                    from: l.from,
                    to: l.to,
                    min: l.min,
                    max: l.max,
                });
                self.add_temporal(l.from, l.to, Some(l.min), Some(l.max), true)
            }
            Constraint::Eq(a, b) => Ok(self.bindings.unify(self.arg(*a), self.arg(*b))?),
            Constraint::Neq(a, b) => {
                self.bindings.post_neq(self.arg(*a), self.arg(*b));
                Ok(())
            }
            Constraint::InSet { term, values } => {
                let mut d = Domain::empty(self.prep.values.universe.len());
                for v in values {
                    if let Some(i) = self.prep.values.universe.index(*v) {
                        d.insert(i);
                    }
                }
                match self.arg(*term) {
                    Arg::Var(v) => Ok(self.bindings.restrict(v, &d)?),
                    Arg::Val(x) => d.contains(x).then_some(()).ok_or(Dead),
                }
            }
            Constraint::Table {
                constant,
                args,
                value,
            } => {
                let scope: Vec<Arg> = args
                    .iter()
                    .chain(std::iter::once(value))
                    .map(|&t| self.arg(t))
                    .collect();
                self.bindings.post_table(constant.index() as u32, scope);
                Ok(())
            }
        }
    }

    fn add_assertion(&mut self, a: TemporalAssertion, pa: PlanAssertion) -> Result<usize, Dead> {
        self.add_constraint(&a.implied_constraint())?;
        let k = self.assertions.len();
        if self
            .separation_cache
            .get(k)
            .is_none_or(|row| row.assertion != a)
        {
            let row = SeparationRow {
                assertion: a.clone(),
                stamp: self.next_stamp,
                pairs: FxHashMap::default(),
            };
            self.next_stamp += 1;
            match self.separation_cache.get_mut(k) {
                Some(old) => *old = row,
                None => self.separation_cache.push(row),
            }
        }
        self.assertions.push(PlanAssertion { assertion: a, ..pa });
        Ok(self.assertions.len() - 1)
    }

    /// Registers imported elements (of φ0 or of an instance).
    fn register(&mut self, imported: Imported, owner: Option<usize>) -> Result<(), Dead> {
        for a in imported.supported {
            let pa = PlanAssertion {
                assertion: a.clone(),
                needs_support: false,
                a_priori: true,
                from_link: false,
                owner,
                link: None,
                committed_to: None,
            };
            self.add_assertion(a, pa)?;
        }
        for a in imported.assertions {
            let pa = PlanAssertion {
                assertion: a.clone(),
                needs_support: a.needs_support(),
                a_priori: !a.needs_support(),
                from_link: false,
                owner,
                link: None,
                committed_to: None,
            };
            self.add_assertion(a, pa)?;
        }
        for c in &imported.constraints {
            self.add_constraint(c)?;
        }
        for t in imported.tasks {
            // Whatever refines the task lasts at least this long: its start
            // and end are the refinement's.
            let least = self.prep.task_min_durations[t.task.index()];
            if least > 0 {
                let (s, e) = (self.stn_of[t.start.index()], self.stn_of[t.end.index()]);
                self.add_stn(s, e, Some(least), None, false)?;
            }
            self.tasks.push(PlanTask {
                task: t,
                owner,
                refined_by: None,
            });
        }
        Ok(())
    }

    /// Instantiates `template`: imports its chronicle with fresh ids, binds
    /// its start and end to `interval` (shared STN timepoints) and its
    /// parameters to `args`, adds the action's duration. Returns the instance.
    pub(crate) fn instantiate(
        &mut self,
        template: Template,
        interval: Option<(TimepointId, TimepointId)>,
        args: Option<&[Term]>,
        refines: Option<usize>,
    ) -> Result<usize, Dead> {
        let ch = self.prep.chronicle(template);
        let renaming = self.chronicle.import(ch);
        let imported = self.take_elements();
        for d in self.prep.template_domains(template) {
            self.bindings.add_var(d.clone());
        }
        let origin = self.stn.origin();
        for j in 0..ch.timepoints.len() {
            let shared = match interval {
                Some((s, _)) if j == ch.start.index() => Some(self.stn_of[s.index()]),
                Some((_, e)) if j == ch.end.index() => Some(self.stn_of[e.index()]),
                _ => None,
            };
            let t = match shared {
                Some(t) => t,
                None => {
                    let t = self.stn.add_timepoint();
                    self.add_stn(origin, t, Some(0), None, false)?;
                    self.ends_within_plan(t)?;
                    t
                }
            };
            self.stn_of.push(t);
        }
        let action = self.prep.action_of(template);
        let params: &[VarId] = match template {
            Template::Action(a) => &self.prep.model.action(a).parameters,
            Template::Method(m) => &self.prep.model.method(m).parameters,
        };
        if let Some(args) = args {
            for (p, a) in params.iter().zip(args) {
                let p = self.arg(Term::Var(renaming.var(*p)));
                self.bindings.unify(p, self.arg(*a))?;
            }
        }
        if let Template::Action(a) = template
            && let Some(table) = self.prep.reachable_table[a.index()]
        {
            // Only groundings reachable from φ0 (relaxed reachability).
            let scope = params
                .iter()
                .map(|p| self.arg(Term::Var(renaming.var(*p))))
                .collect();
            self.bindings.post_table(table, scope);
        }
        let duration = renaming.constraint(&self.prep.model.action(action).duration_constraint());
        self.add_constraint(&duration)?;
        let instance = self.instances.len();
        self.instances.push(Instance {
            template,
            action,
            start: renaming.timepoint(ch.start),
            end: renaming.timepoint(ch.end),
            renaming,
            refines,
        });
        self.register(imported, Some(instance))?;
        Ok(instance)
    }

    /// Propagates the binding network, filters the open goals by the
    /// supporters they may still get (downward-only refinement,
    /// [`PartialPlan::filter_goals_by_supporters`]), posts exact delays of
    /// bound delay variables, narrows the others' domains to what the STN
    /// allows ([`PartialPlan::narrow_delay`]) and posts the tighter bounds,
    /// to a fixpoint of the two networks, and, unless controllability is
    /// ignored, rejects a plan whose STN squeezes a contingent duration
    /// (pseudo-controllability).
    pub(crate) fn close(&mut self) -> Result<(), Dead> {
        loop {
            self.bindings.propagate()?;
            self.filter_goals_by_supporters()?;
            let mut narrowed = false;
            for i in 0..self.delays.len() {
                if self.delay_exact[i] {
                    continue;
                }
                let d = self.delays[i];
                let bound = |x: Option<Delay>, b: &Bindings| {
                    x.and_then(Delay::var)
                        .is_none_or(|v| b.domain(v.index() as u32).singleton().is_some())
                };
                let (f, t) = (self.stn_of[d.from.index()], self.stn_of[d.to.index()]);
                if bound(d.min, &self.bindings) && bound(d.max, &self.bindings) {
                    let lo = d.min.and_then(|x| self.delay_bounds(x).0);
                    let hi = d.max.and_then(|x| self.delay_bounds(x).1);
                    self.add_stn(f, t, lo, hi, d.contingent)?;
                    self.delay_exact[i] = true;
                    self.trail.push(Undo::DelayExact(i));
                } else if !d.contingent && self.narrow_delay(d)? {
                    let lo = d.min.and_then(|x| self.delay_bounds(x).0);
                    let hi = d.max.and_then(|x| self.delay_bounds(x).1);
                    self.add_stn(f, t, lo, hi, false)?;
                    narrowed = true;
                }
            }
            if !narrowed {
                break;
            }
        }
        if self.controllability != Controllability::None && !self.pseudo_controllable() {
            return Err(Dead);
        }
        Ok(())
    }

    /// Narrows the domains of a requirement's delay variables to the
    /// values the STN allows (bounds consistency): a lower bound `x + plus`
    /// above the greatest `to − from` the network allows, or an upper bound
    /// below the least, is removed, the extreme values first until one is
    /// allowed (a contingent duration is not narrowed: its values are
    /// nature's, and a network that excludes one squeezes it). Whether a
    /// domain changed.
    fn narrow_delay(&mut self, d: VariableDelay) -> Result<bool, Dead> {
        let (f, t) = (self.stn_of[d.from.index()], self.stn_of[d.to.index()]);
        let mut narrowed = false;
        for (delay, upper) in [(d.min, false), (d.max, true)] {
            let Some(Delay::Var { var, plus }) = delay else {
                continue;
            };
            let v = var.index() as u32;
            let mut values: Vec<(i64, u32)> = self
                .bindings
                .domain(v)
                .iter()
                .filter_map(|i| self.prep.values.universe.int(i).map(|x| (x, i)))
                .collect();
            // A lower bound is tried greatest first, an upper bound least first.
            if !upper {
                values.reverse();
            }
            let mut excluded = Vec::new();
            for &(x, i) in &values {
                let allowed = if upper {
                    // `to − from ≤ x + plus` is allowed unless `to − from ≥ x + plus + 1` is implied.
                    !self.stn.within(t, f, -(x + plus) - 1)
                } else {
                    !self.stn.within(f, t, x + plus - 1)
                };
                if allowed {
                    break;
                }
                excluded.push(i);
            }
            if excluded.is_empty() {
                continue;
            }
            let mut allowed = self.bindings.domain(v).clone();
            for i in excluded {
                allowed.remove(i);
            }
            self.bindings.restrict(v, &allowed)?;
            narrowed = true;
        }
        Ok(narrowed)
    }

    /// Whether no contingent duration is squeezed by the STN: for each link
    /// `[l, u]` the STN still allows both `l` and `u`.
    pub(crate) fn pseudo_controllable(&mut self) -> bool {
        for i in 0..self.contingents.len() {
            let c = self.contingents[i];
            let (Some(l), Some(u)) = (self.delay_bounds(c.min).0, self.delay_bounds(c.max).1)
            else {
                return false;
            };
            let (a, b) = (self.stn_of[c.from.index()], self.stn_of[c.to.index()]);
            if a == b {
                return false;
            }
            // Squeezed: `b − a ≤ u − 1` or `a − b ≤ −l − 1` is implied.
            if self.stn.within(a, b, u - 1) || self.stn.within(b, a, -l - 1) {
                return false;
            }
        }
        true
    }

    /// Refines task `task` by `template` (a method of it or a primitive action
    /// of it): FAPE's semantics, the task's interval is the action's.
    pub(crate) fn refine(&mut self, task: usize, template: Template) -> Result<(), Dead> {
        let t = self.tasks[task].task.clone();
        let instance =
            self.instantiate(template, Some((t.start, t.end)), Some(&t.args), Some(task))?;
        self.tasks[task].refined_by = Some(instance);
        self.trail.push(Undo::Refined(task));
        Ok(())
    }

    /// Commits open goal `supported` to task `task`: the goal waits until the
    /// task is refined, then only assertions and open tasks of its
    /// refinement may support it; the task starts early enough for one of
    /// its refinements' changes (`delay`, from
    /// [`Prepared::task_change_delays`]) to come before the goal.
    pub(crate) fn commit(&mut self, supported: usize, task: usize) -> Result<(), Dead> {
        let before = self.assertions[supported].committed_to;
        self.assertions[supported].committed_to = Some(task);
        self.trail.push(Undo::Committed(supported, before));
        let needed = self.assertions[supported].assertion.start;
        let sv = self.symbol(supported).index();
        let start = self.tasks[task].task.start;
        match self.prep.task_change_delays[self.tasks[task].task.task.index()][sv] {
            None => Err(Dead),
            Some(d) if d <= UNBOUNDED_DELAY => Ok(()),
            Some(d) => self.add_constraint(&Constraint::Temporal(chronicle::TemporalConstraint {
                from: start,
                to: needed.timepoint,
                min: Some(Delay::Const(d - needed.offset)),
                max: None,
            })),
        }
    }

    /// Whether `instance` (`None`: φ0 or a causal link) descends from task
    /// `task`: it refines it, or the instance owning the task it refines
    /// does, recursively.
    pub(crate) fn descends_from(&self, mut instance: Option<usize>, task: usize) -> bool {
        while let Some(i) = instance {
            let Some(t) = self.instances[i].refines else {
                return false;
            };
            if t == task {
                return true;
            }
            instance = self.tasks[t].owner;
        }
        false
    }

    /// The instant from which `supporter` gives its end value: its end for a
    /// change, its start for an a-priori persistence.
    pub(crate) fn available_from(&self, supporter: usize) -> Time {
        let a = &self.assertions[supporter].assertion;
        if a.is_change() { a.end } else { a.start }
    }

    /// Adds the causal link `supporter → supported`: same state variable, the
    /// supporter's value, available no later than the supported's start, and
    /// the persistence carrying the value in between (in S_T).
    pub(crate) fn link(&mut self, supporter: usize, supported: usize) -> Result<(), Dead> {
        let beta = self.assertions[supporter].assertion.clone();
        let alpha = self.assertions[supported].assertion.clone();
        for (x, y) in beta
            .state_variable
            .args
            .iter()
            .zip(&alpha.state_variable.args)
        {
            self.bindings.unify(self.arg(*x), self.arg(*y))?;
        }
        let needed = alpha.start_value().ok_or(Dead)?;
        self.bindings
            .unify(self.arg(beta.end_value()), self.arg(needed))?;
        let from = self.available_from(supporter);
        let persistence = if from == alpha.start {
            None
        } else {
            let p = TemporalAssertion::persistence(
                from,
                alpha.start,
                alpha.state_variable.clone(),
                needed,
            );
            let pa = PlanAssertion {
                assertion: p.clone(),
                needs_support: false,
                a_priori: false,
                from_link: true,
                owner: None,
                link: None,
                committed_to: None,
            };
            Some(self.add_assertion(p, pa)?)
        };
        self.links.push(CausalLink {
            supporter,
            supported,
            persistence,
        });
        self.assertions[supported].link = Some(self.links.len() - 1);
        self.trail.push(Undo::Supported(supported));
        Ok(())
    }

    /// Adds an instance of `template` (not refining any task) whose
    /// assertion number `change` supports `supported`.
    pub(crate) fn insert_supporter(
        &mut self,
        template: Template,
        change: usize,
        supported: usize,
    ) -> Result<(), Dead> {
        let first = self.assertions.len();
        self.instantiate(template, None, None, None)?;
        // A new supporter that does nothing else really changes the value:
        // an instance whose only change is `x == v :-> v`, with no subtask,
        // and not `motivated` (no task needs it) can be left out of any plan
        // that has it, the supporter of its condition persisting instead.
        // One that does more may not: a persistence of `v` cannot cross its
        // change, so a goal it supports in a plan that needs its other
        // changes has no other supporter. Asking every new supporter to
        // change its value made the search incomplete: with exact resolver
        // counts (`crate::search`) airport p01, p02 and pipesworld p01 were
        // reported unsolvable.
        let ch = self.prep.chronicle(template);
        let does_nothing_else = ch.all_assertions().filter(|a| a.is_change()).count() == 1
            && ch.tasks.is_empty()
            && !self
                .prep
                .model
                .action(self.prep.action_of(template))
                .motivated;
        let c = &self.assertions[first + change].assertion;
        if does_nothing_else
            && c.is_change()
            && let Some(from) = c.start_value()
        {
            self.add_constraint(&Constraint::Neq(from, c.end_value()))?;
        }
        self.link(first + change, supported)
    }

    /// Adds an instance of `template` (refining no task) whose
    /// subtask number `subtask` is refined by instance `instance`.
    pub(crate) fn insert_parent(
        &mut self,
        template: Template,
        subtask: usize,
        instance: usize,
    ) -> Result<(), Dead> {
        let first = self.tasks.len();
        self.instantiate(template, None, None, None)?;
        self.motivate(instance, first + subtask)
    }

    /// Lets instance `instance` (of a motivated action, refining no task yet)
    /// be the refinement of task `task`.
    pub(crate) fn motivate(&mut self, instance: usize, task: usize) -> Result<(), Dead> {
        let t = self.tasks[task].task.clone();
        let inst = self.instances[instance].clone();
        let params = &self.prep.model.action(inst.action).parameters;
        for (p, a) in params.iter().zip(&t.args) {
            let p = self.arg(Term::Var(inst.renaming.var(*p)));
            self.bindings.unify(p, self.arg(*a))?;
        }
        self.add_constraint(&Constraint::same_time(
            Time::at(t.start),
            Time::at(inst.start),
        ))?;
        self.add_constraint(&Constraint::same_time(Time::at(t.end), Time::at(inst.end)))?;
        self.tasks[task].refined_by = Some(instance);
        self.trail.push(Undo::Refined(task));
        self.instances[instance].refines = Some(task);
        self.trail.push(Undo::Motivated(instance));
        Ok(())
    }

    /// The separation disjuncts of assertions `i < j` (`None` when they
    /// cannot conflict whatever the constraints), from the cache.
    pub(crate) fn raw_separations(&mut self, i: usize, j: usize) -> Option<Disjuncts> {
        let stamp = self.separation_cache[i].stamp;
        if let Some((s, d)) = self.separation_cache[j].pairs.get(&i)
            && *s == stamp
        {
            return d.clone();
        }
        let d =
            separation_constraints(&self.assertions[i].assertion, &self.assertions[j].assertion)
                .map(Rc::from);
        self.separation_cache[j].pairs.insert(i, (stamp, d.clone()));
        d
    }

    /// Records that assertions `i < j` can no longer conflict below this
    /// decision level.
    pub(crate) fn mark_safe(&mut self, i: usize, j: usize) {
        self.safe_pairs.insert((i, j));
        self.trail.push(Undo::Safe(i, j));
    }

    /// Binds variable `var` to value index `value`.
    pub(crate) fn bind(&mut self, var: u32, value: u32) -> Result<(), Dead> {
        Ok(self.bindings.unify(Arg::Var(var), Arg::Val(value))?)
    }

    /// The state variable symbol of assertion `i`.
    pub(crate) fn symbol(&self, i: usize) -> StateVarId {
        self.assertions[i].assertion.state_variable.state_variable
    }
}

/// The separation disjuncts of one assertion index `j` against those
/// before it (see `PartialPlan::separation_cache`).
#[derive(Debug)]
struct SeparationRow {
    /// The assertion they were computed for.
    assertion: TemporalAssertion,
    /// Changes whenever another assertion takes index `j`: the disjuncts of
    /// a later index with this one are valid only for the stamp they record.
    stamp: u64,
    /// By index `i < j`: the stamp of `i` then, and the disjuncts.
    pairs: FxHashMap<usize, (u64, Option<Disjuncts>)>,
}

/// The elements of a chronicle just imported.
pub(crate) struct Imported {
    tasks: Vec<QualifiedTask>,
    supported: Vec<TemporalAssertion>,
    assertions: Vec<TemporalAssertion>,
    constraints: Vec<Constraint>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Flaw;
    use crate::flaws::tests::model;

    /// `tour` takes one `go` or two, `walk` one `go` or a `go` and a `walk`
    /// (a recursion with a base case), `twice` a `tour` then a `walk`, and
    /// `spin` a `go` then a `spin` (a recursion without one).
    const TOURS: &str = "
        type Loc;
        instance Loc a, b, c;
        fluent Loc at;
        action go(Loc x, Loc y) { motivated; duration := 10; [all] at == x :-> y; };
        action tour(Loc y) {
          motivated;
          :decomposition { constant Loc x; [all] go(x, y); };
          :decomposition { constant Loc x; constant Loc w; [all] ordered(go(x, w), go(w, y)); };
        };
        action walk(Loc y) {
          motivated;
          :decomposition { constant Loc x; [all] go(x, y); };
          :decomposition { constant Loc x; constant Loc w; [all] ordered(go(x, w), walk(y)); };
        };
        action twice(Loc y) { motivated; :decomposition { [all] ordered(tour(y), walk(y)); }; };
        action spin() { motivated; :decomposition { [all] ordered(go(a, b), spin()); }; };
        fluent boolean done;
        action mark() { motivated; duration := 1; [all] done == false :-> true; };
        action tidy() { motivated; :decomposition { [all] ordered(tour(c), mark()); }; };
        [start] at := a;
        [start] done := false;
        [all] contains twice(c);
    ";

    #[test]
    fn a_task_lasts_at_least_its_shortest_refinement() {
        let m = model(TOURS);
        let prep = Prepared::new(&m).expect("prepared");
        let least =
            |name: &str| prep.task_min_durations[m.task_by_name(name).expect("a task").index()];
        assert_eq!(least("go"), 10);
        assert_eq!(least("tour"), 10);
        assert_eq!(least("walk"), 10);
        assert_eq!(least("twice"), 20);
        // Without a base case the bound grows by a `go` each round until
        // the rounds stop (each is a lower bound).
        assert_eq!(least("spin"), 10 * MIN_DURATION_ROUNDS as i64);
        assert_eq!(least("tidy"), 11);
        // φ0's unrefined `twice(c)` ends 20 after the start at the earliest.
        let plan = PartialPlan::new(&m, Controllability::Dynamic)
            .expect("supported")
            .expect("consistent");
        let end = plan.tasks()[0].task.end;
        assert_eq!(plan.window(Time::at(end)).0, Some(20));
    }

    /// The delay from a task's start to its change of a state variable
    /// counts the least durations of the subtasks before the change: `tidy`
    /// changes `done` by its `mark` (1 long), which follows a `tour` (at
    /// least 10), so 11; without the subtasks' durations, `mark` could
    /// start at `tidy`'s start and the delay was 1.
    #[test]
    fn a_change_delay_counts_the_subtasks_before_the_change() {
        let m = model(TOURS);
        let prep = Prepared::new(&m).expect("prepared");
        let task = |name: &str| m.task_by_name(name).expect("a task").index();
        let Some(chronicle::Symbol::StateVariable(done)) = m.function_by_name("done") else {
            panic!("`done` is a fluent");
        };
        let done = done.index();
        assert_eq!(prep.task_change_delays[task("mark")][done], Some(1));
        assert_eq!(prep.task_change_delays[task("tidy")][done], Some(11));
        assert_eq!(prep.task_change_delays[task("tour")][done], None);
    }

    /// `fire(k)` lasts `fireTime(k)`: 8 in the small kiln, 20 in the big
    /// one; φ0 bakes for 15 inside a fire of a kiln it does not name.
    const KILNS: &str = "
        type Kiln;
        instance Kiln small, big;
        constant integer fireTime(Kiln k);
        fireTime(small) := 8;
        fireTime(big) := 20;
        action fire(Kiln k) { motivated; duration := fireTime(k); };
        action bake() { motivated; duration := 15; };
        constant Kiln k;
        [all] contains f : fire(k);
        [start(f), end(f)] contains bake();
    ";

    /// Once the fire's task is refined, the STN makes the fire last at
    /// least 15 (the bake's task, unrefined, at least its refinement's
    /// 15): the duration's variable loses 8, and the binding network the
    /// small kiln, before any binding is chosen (without this narrowing,
    /// `k` stayed open until the search tried `small` and failed deep
    /// below: tms-hier p06, 51 s instead of 3). Undone, both come back.
    #[test]
    fn a_duration_the_network_excludes_leaves_its_variable() {
        let m = model(KILNS);
        let mut plan = PartialPlan::new(&m, Controllability::Dynamic)
            .expect("supported")
            .expect("consistent");
        let k = plan.problem_var(0);
        let object =
            |name: &str| chronicle::Value::Object(m.object_by_name(name).expect("an object"));
        assert_eq!(plan.domain(k), vec![object("small"), object("big")]);
        let fire = plan.resolvers(&Flaw::UnrefinedTask(0));
        assert_eq!(fire.len(), 1, "{fire:?}");
        assert!(plan.apply(&fire[0]));
        assert_eq!(plan.domain(k), vec![object("big")]);
        assert!(plan.undo());
        assert_eq!(plan.domain(k), vec![object("small"), object("big")]);
    }
}
