//! The reachability heuristic: ground the primitive action templates over
//! their typed variables (filtered by their binding and table constraints),
//! compute h_add costs of ground fluents by relaxed reachability from φ0's
//! supported assertions, keep only the reachable groundings (a table
//! constraint on each action instance's parameters) and rank partial plans by
//! the h_add cost of their open goals plus their unrefined tasks.
//!
//! Tasks get costs too ([`task_costs`]): the methods are grounded the same
//! way, and a ground task costs what its cheapest ground refinement brings
//! in (its conditions' h_add costs and its subtasks' costs, plus one), so
//! that a search can tell a task's methods apart by what refining the task
//! leaves to do. A task that no refinement can achieve (a recursion with
//! no way out, a method condition that is unreachable) prunes the plan.
//!
//! The relaxation is temporal: an effect of an action needs only the
//! conditions that the action's own constraints place strictly before the
//! effect's value appears (a condition that may come after it, such as a
//! lifted bomb that must be defused before the lift ends, may be achieved
//! with that very effect). It stays an over-approximation of what a plan
//! can reach, so pruning by it loses no plan. It also knows how long a
//! value may last ([`lasting`]): an action's own later change of a state
//! variable ends the value its earlier one gave (a kiln `fire`d for 8 units
//! is ready for 6), and a ground action whose condition must hold longer
//! than any supporter's value may last is dropped (a 15-unit `bake` in that
//! kiln). When every action is
//! `motivated` only the ground actions that refining φ0's tasks may bring
//! in take part ([`descendants_of_phi0`]): no other action can be in a plan.
//!
//! Grounding is capped ([`MAX_GROUND_ACTIONS`] ground actions,
//! [`MAX_GROUNDING_TRIES`] values tried); beyond it the heuristic falls
//! back to counting open goals and tasks, with no pruning. The methods are
//! grounded within what the actions left of the cap; beyond it, tasks count
//! one each.

use std::collections::HashMap;

use chronicle::{Chronicle, Constraint, Delay, Model, TemporalConstraint, Term, Time};

use crate::Ranking;
use crate::bindings::{Arg, Domain, Values};
use crate::state::PartialPlan;

/// The most ground actions the analysis builds before giving up.
pub(crate) const MAX_GROUND_ACTIONS: usize = 200_000;

/// The most values the grounding tries (over all templates and variables)
/// before giving up: it bounds the enumeration's work, which ground actions
/// alone do not when most partial assignments fail their constraints.
const MAX_GROUNDING_TRIES: usize = 20_000_000;

/// What the grounding may still spend.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget {
    /// Ground actions it may still build.
    actions: usize,
    /// Values it may still try.
    tries: usize,
}

impl Budget {
    /// The whole budget of one grounding ([`MAX_GROUND_ACTIONS`],
    /// [`MAX_GROUNDING_TRIES`]).
    pub(crate) fn full() -> Budget {
        Budget {
            actions: MAX_GROUND_ACTIONS,
            tries: MAX_GROUNDING_TRIES,
        }
    }
}

/// The greatest h_add cost of a reachable fluent. A fluent's cost sums
/// the costs of all the conditions of the action that gives it, so costs
/// grow exponentially along a chain of actions with several conditions
/// each. Without a cap they passed the old bound of 2^63 on the long taxi
/// routes of airport p21–p50, whose fluents were then taken as unreachable
/// and every plan pruned at φ0. The cap leaves room to add thousands of
/// capped costs and weigh them.
const MAX_COST: u64 = 1 << 40;

/// `start` plus `costs`, capped at [`MAX_COST`]; `None` when a cost is
/// `u64::MAX` (unreachable).
fn capped_sum(start: u64, costs: impl IntoIterator<Item = u64>) -> Option<u64> {
    costs.into_iter().try_fold(start.min(MAX_COST), |c, x| {
        (x != u64::MAX).then(|| c.saturating_add(x).min(MAX_COST))
    })
}

/// Lowers `cost` to `c` if `c` is less; whether it did (a fixpoint step).
fn lower(cost: &mut u64, c: Option<u64>) -> bool {
    match c {
        Some(c) if c < *cost => {
            *cost = c;
            true
        }
        _ => false,
    }
}

/// A ground fluent: state variable, argument values, value (value indices).
type Fluent = (usize, Vec<u32>, u32);

/// A ground action: its condition fluents, its effect fluents each with the
/// conditions it needs (positions in the first list), its template, the
/// values of its parameters, and the subtasks its body names, ground
/// (`None` if an argument is outside the universe).
type GroundAction = (
    Vec<usize>,
    Vec<(usize, Vec<usize>)>,
    usize,
    Vec<u32>,
    Option<Vec<GroundTask>>,
);

/// A ground task: its symbol and its arguments' values.
type GroundTask = (usize, Vec<u32>);

/// The minimal network of a template's constant temporal constraints (its
/// own, its duration's and its assertions' intervals; variable delays are
/// ignored, which only loosens it), by stnu's Floyd–Warshall on its few
/// timepoints; `None` when they are inconsistent.
pub(crate) fn template_network(
    ch: &Chronicle,
    duration: &Constraint,
) -> Option<stnu::MinimalNetwork> {
    template_graph(ch, duration).floyd_warshall().ok()
}

/// The distance graph of [`template_network`]'s constraints, on the
/// template's timepoints (`stnu::Timepoint::new(t.index())`).
pub(crate) fn template_graph(ch: &Chronicle, duration: &Constraint) -> stnu::DistanceGraph {
    template_graph_with(ch, duration, |d| match d {
        Delay::Const(m) => Some(m),
        Delay::Var { .. } => None,
    })
}

/// [`template_graph`] with each delay's value given by `delay` (`None`:
/// no edge), so that a ground action's variable delays count too.
fn template_graph_with(
    ch: &Chronicle,
    duration: &Constraint,
    delay: impl Fn(Delay) -> Option<i64>,
) -> stnu::DistanceGraph {
    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
    let mut graph = stnu::DistanceGraph::new(ch.timepoints.len());
    let mut post = |t: &TemporalConstraint| {
        if let Some(m) = t.max.and_then(&delay) {
            graph.add_edge(tp(t.from), tp(t.to), m);
        }
        if let Some(m) = t.min.and_then(&delay) {
            graph.add_edge(tp(t.to), tp(t.from), -m);
        }
    };
    let temporal = |c: &Constraint| match c {
        Constraint::Temporal(t) => Some(*t),
        Constraint::Contingent(l) => Some(TemporalConstraint {
            from: l.from,
            to: l.to,
            min: Some(l.min),
            max: Some(l.max),
        }),
        _ => None,
    };
    let implied = ch.all_assertions().map(|a| a.implied_constraint());
    for c in ch
        .constraints
        .iter()
        .cloned()
        .chain([duration.clone()])
        .chain(implied)
    {
        if let Some(t) = temporal(&c) {
            post(&t);
        }
    }
    graph
}

/// For each effect of `ch` (position in `all_assertions()`), the conditions
/// (positions in `assertions`) that necessarily start strictly before the
/// effect's value appears, by `network`, the minimal network of the
/// chronicle's constant temporal constraints ([`template_network`]: variable
/// delays are ignored, which only drops conditions and keeps the relaxation
/// sound; `None` when they are inconsistent).
fn conditions_before(ch: &Chronicle, network: Option<&stnu::MinimalNetwork>) -> Vec<Vec<usize>> {
    // An inconsistent template is never applicable: no condition is needed
    // for the relaxation (it stays an over-approximation).
    let Some(network) = network else {
        return vec![Vec::new(); ch.all_assertions().count()];
    };
    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
    // `a < b` is entailed when the greatest `a − b` is at most −1 (integer
    // time). Not `≤`: a condition at the very instant an effect appears may
    // be achieved at that instant by an effect that needs this one.
    let before = |a: Time, b: Time| {
        network
            .upper(tp(b.timepoint), tp(a.timepoint))
            .is_some_and(|bound| bound + a.offset - b.offset < 0)
    };
    ch.all_assertions()
        .map(|e| {
            let appears = if e.is_change() { e.end } else { e.start };
            ch.assertions
                .iter()
                .enumerate()
                .filter(|(_, c)| c.start_value().is_some() && before(c.start, appears))
                .map(|(i, _)| i)
                .collect()
        })
        .collect()
}

/// How long the values of a template's effects may last (see
/// [`lasting`]).
struct HoldEnds {
    /// Per assertion of `all_assertions()` that gives a value: the later
    /// changes of the same state variable (the same argument terms) that
    /// may end it.
    ends: Vec<Vec<usize>>,
    /// The state-variable symbols of the assertions some change may end.
    bounded: Vec<usize>,
    /// The persistence conditions (positions in `assertions`) and their
    /// state-variable symbols; once restricted, only those on symbols
    /// whose values some template may end.
    persistences: Vec<(usize, usize)>,
}

impl HoldEnds {
    fn new(template: &chronicle::ActionTemplate) -> HoldEnds {
        let ch = &template.chronicle;
        let all: Vec<_> = ch.all_assertions().collect();
        let ends: Vec<Vec<usize>> = all
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if !(a.is_change() || ch.supported.contains(a)) {
                    return Vec::new();
                }
                all.iter()
                    .enumerate()
                    .filter(|&(j, b)| {
                        j != k && b.is_change() && b.state_variable == a.state_variable
                    })
                    .map(|(j, _)| j)
                    .collect()
            })
            .collect();
        let bounded = all
            .iter()
            .zip(&ends)
            .filter(|(_, e)| !e.is_empty())
            .map(|(a, _)| a.state_variable.state_variable.index())
            .collect();
        let persistences = ch
            .assertions
            .iter()
            .enumerate()
            .filter(|(_, a)| !a.is_change())
            .map(|(c, a)| (c, a.state_variable.state_variable.index()))
            .collect();
        HoldEnds {
            ends,
            bounded,
            persistences,
        }
    }

    /// The most the value of effect `k` of `all` (the template's
    /// `all_assertions()`) may last once it appears (at the end of a change,
    /// the start of an a-priori persistence): until the latest start
    /// of a change of the same ground state variable that the template
    /// places no earlier than the value appears (a persistence of the value
    /// can neither overlap that change nor, having begun before it, follow
    /// it). `None` when no such change bounds it.
    fn hold(
        &self,
        all: &[&chronicle::TemporalAssertion],
        k: usize,
        network: &stnu::MinimalNetwork,
    ) -> Option<i64> {
        let a = all[k];
        let appears = if a.is_change() { a.end } else { a.start };
        self.ends[k]
            .iter()
            .filter_map(|&j| {
                let start = all[j].start;
                let earliest = -distance(network, start, appears)?;
                (earliest >= 0)
                    .then(|| distance(network, appears, start))
                    .flatten()
            })
            .min()
    }
}

/// The greatest `b − a` that `network` allows, `None` if unbounded.
fn distance(network: &stnu::MinimalNetwork, a: Time, b: Time) -> Option<i64> {
    let tp = |t: chronicle::TimepointId| stnu::Timepoint::new(t.index());
    Some(network.upper(tp(a.timepoint), tp(b.timepoint))? + b.offset - a.offset)
}

/// The least `end − start` of assertion `a` in `network` (0 if unbounded).
fn least_length(a: &chronicle::TemporalAssertion, network: &stnu::MinimalNetwork) -> i64 {
    distance(network, a.end, a.start).map_or(0, |d| -d)
}

/// The minimal network of a ground action: [`template_network`] with the
/// template's variable delays at their ground values (`vals`).
fn ground_network(
    ch: &Chronicle,
    duration: &Constraint,
    values: &Values,
    vals: &[u32],
) -> Option<stnu::MinimalNetwork> {
    let delay = |d: Delay| match d {
        Delay::Const(m) => Some(m),
        Delay::Var { var, plus } => match values.value(*vals.get(var.index())?) {
            chronicle::Value::Int(i) => Some(i + plus),
            _ => None,
        },
    };
    template_graph_with(ch, duration, delay)
        .floyd_warshall()
        .ok()
}

/// What a ground action's constraints say of how long its values and
/// conditions last: per effect (in its effect list) the most its value may
/// last ([`HoldEnds::hold`]), and per persistence condition (position in
/// its condition list) its least length.
struct Lengths {
    holds: Vec<Option<i64>>,
    lasts: Vec<(usize, i64)>,
}

/// Which ground actions may happen, by how long values last: a
/// persistence condition is supported by one change (or a-priori
/// assertion), and no change of its state variable may overlap it or the
/// causal link's persistence before it, so it lasts no longer than the
/// value of some effect may last. A fluent of φ0 (`unbounded`) may last
/// forever. An action with a condition longer than every effect giving it
/// may last cannot happen; dropping it may shorten what other fluents last
/// (a fixpoint). A `fire` whose kiln stays ready for six units cannot host
/// a fifteen-unit `bake` (tms).
fn lasting(actions: &[GroundAction], lengths: &[Lengths], unbounded: &[bool]) -> Vec<bool> {
    let mut alive = vec![true; actions.len()];
    loop {
        let mut longest: Vec<i64> = unbounded
            .iter()
            .map(|&u| if u { i64::MAX } else { i64::MIN })
            .collect();
        for (a, (_, eff, ..)) in actions.iter().enumerate().filter(|&(a, _)| alive[a]) {
            for ((f, _), hold) in eff.iter().zip(&lengths[a].holds) {
                longest[*f] = longest[*f].max(hold.unwrap_or(i64::MAX));
            }
        }
        let mut changed = false;
        for (((pre, ..), l), alive) in actions.iter().zip(lengths).zip(&mut alive) {
            if *alive && l.lasts.iter().any(|&(p, least)| least > longest[pre[p]]) {
                *alive = false;
                changed = true;
            }
        }
        if !changed {
            return alive;
        }
    }
}

/// Keeps the items of `items` whose flag in `keep` is set.
fn retain_by<T>(items: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    items.retain(|_| *flags.next().unwrap_or(&true));
}

/// The result of the reachability analysis.
#[derive(Clone, Debug)]
pub(crate) struct Reachability {
    /// Per state variable: reachable ground fluents `(args, value, cost)`.
    fluents: Vec<Vec<(Vec<u32>, u32, u64)>>,
    /// State variables the analysis does not cover (changed by method
    /// bodies, or by φ0 assertions that are not ground): cost 0, no pruning.
    uncovered: Vec<bool>,
    /// Per action template: the reachable groundings of its parameters
    /// (`None` for non-primitive templates).
    pub(crate) groundings: Vec<Option<Vec<Vec<u32>>>>,
    /// Per task: the cost of each ground task that some refinement can
    /// achieve, by its argument values (see [`task_costs`]); `None` when
    /// grounding the methods was capped.
    tasks: Option<Vec<HashMap<Vec<u32>, u64>>>,
    /// What each ground task may change (see [`TaskChanges`]); `None` when
    /// grounding the methods was capped, or the sets would be too large.
    changes: Option<TaskChanges>,
}

/// The ground state variables that each ground task may change, and the
/// values it may give them: a change of a primitive action of the task or
/// of a method of it, or one its subtasks may change, recursively (a least
/// fixpoint over the ground refinements of [`task_costs`]). It tells an
/// open goal whether an unrefined task may bring in its supporter: one that
/// ends with the value the goal needs, when that value is known.
#[derive(Clone, Debug)]
pub(crate) struct TaskChanges {
    /// The ground state variables some ground refinement changes, and the
    /// values it gives them.
    keys: HashMap<ChangeKey, usize>,
    /// Per task symbol, per ground task's arguments: its set in `sets`.
    tasks: Vec<HashMap<Vec<u32>, usize>>,
    /// Per ground task: a bit set over `keys`.
    sets: Vec<Vec<u64>>,
}

/// The most bits [`TaskChanges`] keeps (ground tasks times keys: ground
/// state variables, and the values their changes give): 32 MiB.
const MAX_CHANGE_BITS: usize = 1 << 28;

/// The most groundings (ground state variables, times the values needed
/// when by value) by which [`PartialPlan::changed_keys`] looks a goal up.
const MAX_CHANGE_KEYS: usize = 64;

/// Calls `f` with each tuple that takes one value of each of `choices`.
fn for_each_combination(choices: &[Vec<u32>], mut f: impl FnMut(&[u32])) {
    if choices.iter().any(Vec::is_empty) {
        return;
    }
    let mut at = vec![0; choices.len()];
    let mut combo: Vec<u32> = choices.iter().map(|c| c[0]).collect();
    loop {
        f(&combo);
        // The next tuple, last position fastest.
        let mut i = choices.len();
        loop {
            if i == 0 {
                return;
            }
            i -= 1;
            at[i] += 1;
            if at[i] < choices[i].len() {
                combo[i] = choices[i][at[i]];
                break;
            }
            at[i] = 0;
            combo[i] = choices[i][0];
        }
    }
}

/// A ground state variable: its symbol and its arguments' values.
type GroundStateVariable = (usize, Vec<u32>);

/// What a ground change is known by in [`TaskChanges`]: its ground state
/// variable, or that and the value it gives it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum ChangeKey {
    Variable(GroundStateVariable),
    Value(Fluent),
}

/// A reachable ground primitive action, for [`task_costs`]: its
/// conditions' summed h_add cost, its task, its parameters (the task's
/// arguments), the ground fluents its changes give, and the ground
/// subtasks of its body (an action without methods may still name
/// subtasks, as `turn_and_open` names `turn_doorknob` and `open_door`;
/// `None` if one is outside the universe).
type GroundPrimitive = (u64, usize, Vec<u32>, Vec<Fluent>, Option<Vec<GroundTask>>);

/// Per task, the cost of each ground task by its arguments
/// ([`task_costs`]), and what the ground tasks may change.
type GroundTasks = (Vec<HashMap<Vec<u32>, u64>>, Option<TaskChanges>);

/// A ground refinement of a ground task: the task (its index among the
/// ground tasks), the h_add costs of the refinement's conditions summed,
/// and its ground subtasks.
type GroundRefinement = (usize, u64, Vec<usize>);

/// Calls `each` with every method and each grounding of its variables
/// (their values, by variable index); `false` when `budget` runs out.
fn for_each_method_grounding(
    model: &Model,
    values: &Values,
    method_domains: &[Vec<Domain>],
    budget: &mut Budget,
    each: &mut dyn FnMut(&chronicle::Method, &[u32]),
) -> bool {
    model.methods().iter().enumerate().all(|(m, method)| {
        ground_chronicle(
            model,
            values,
            &method.chronicle,
            &method_domains[m],
            budget,
            &mut |vals| each(method, vals),
        )
    })
}

/// Each primitive action template (its index) with the groundings of its
/// chronicle's variables ([`ground_chronicle`] over `action_domains`);
/// `None` when `budget` runs out.
pub(crate) fn primitive_groundings(
    model: &Model,
    values: &Values,
    action_domains: &[Vec<Domain>],
    budget: &mut Budget,
) -> Option<Vec<(usize, Vec<Vec<u32>>)>> {
    let mut all = Vec::new();
    for (i, template) in model.actions().iter().enumerate() {
        let id = model.action_by_name(&template.name)?;
        if !model.is_primitive(id) {
            continue;
        }
        let mut out = Vec::new();
        let complete = ground_chronicle(
            model,
            values,
            &template.chronicle,
            &action_domains[i],
            budget,
            &mut |vals| out.push(vals.to_vec()),
        );
        if !complete {
            return None;
        }
        all.push((i, out));
    }
    Some(all)
}

/// The value of `t` in a grounding `vals` of its chronicle's variables.
fn ground_term(values: &Values, vals: &[u32], t: Term) -> Option<u32> {
    match t {
        Term::Var(v) => Some(vals[v.index()]),
        Term::Value(x) => values.universe.index(x),
    }
}

/// The values of `method`'s parameters (its task's arguments) in a
/// grounding `vals` of its variables.
fn method_args(values: &Values, method: &chronicle::Method, vals: &[u32]) -> Option<Vec<u32>> {
    method
        .parameters
        .iter()
        .map(|&p| ground_term(values, vals, Term::Var(p)))
        .collect()
}

/// The cost of every ground task of `model` that a refinement can achieve:
/// the least, over its ground refinements (a primitive action of the task,
/// or a method), of one plus the h_add costs of the refinement's conditions
/// plus the costs of its subtasks, by a fixpoint over the ground
/// refinements (the least one: a recursive task costs what its cheapest
/// finite refinement tree does). It is what the heuristic adds for an
/// unrefined task instead of one, so that the methods of a task, and the
/// tasks of the ground methods, are told apart by what refining them
/// brings in. `condition_cost` is a condition fluent's h_add cost
/// (`u64::MAX`: unreachable); `primitive` lists the reachable ground
/// primitive actions as (their conditions' summed cost, their task, their
/// parameters, which are the task's arguments, the ground fluents their
/// changes give, and the ground subtasks their bodies name, refined with
/// them). With the costs come the ground state variables each ground task
/// may change, and the values it may give them ([`TaskChanges`]). `None`
/// when grounding the methods exceeds `budget` or meets a value outside the
/// universe.
fn task_costs(
    model: &Model,
    values: &Values,
    method_domains: &[Vec<Domain>],
    condition_cost: &dyn Fn(&Fluent) -> u64,
    primitive: &[GroundPrimitive],
    budget: &mut Budget,
) -> Option<GroundTasks> {
    let mut index: HashMap<(usize, Vec<u32>), usize> = HashMap::new();
    let mut keys: HashMap<ChangeKey, usize> = HashMap::new();
    // A change gives its refinement two keys: its state variable's and its
    // fluent's.
    let keys_of = |(sv, args, v): Fluent, keys: &mut HashMap<ChangeKey, usize>| {
        let mut key = |k: ChangeKey| {
            let n = keys.len();
            *keys.entry(k).or_insert(n)
        };
        [
            key(ChangeKey::Variable((sv, args.clone()))),
            key(ChangeKey::Value((sv, args, v))),
        ]
    };
    // Per ground refinement (as `refinements`): the keys it changes itself.
    let mut own: Vec<Vec<usize>> = Vec::new();
    let ground = |task: usize, args: Vec<u32>, index: &mut HashMap<(usize, Vec<u32>), usize>| {
        let n = index.len();
        *index.entry((task, args)).or_insert(n)
    };
    let mut refinements: Vec<GroundRefinement> = Vec::new();
    for (fixed, task, args, changed, subtasks) in primitive {
        let t = ground(*task, args.clone(), &mut index);
        let subs = subtasks
            .as_ref()?
            .iter()
            .map(|(s, sargs)| ground(*s, sargs.clone(), &mut index))
            .collect();
        refinements.push((t, *fixed, subs));
        own.push(
            changed
                .iter()
                .flat_map(|f| keys_of(f.clone(), &mut keys))
                .collect(),
        );
    }
    let mut failed = false;
    let complete = for_each_method_grounding(
        model,
        values,
        method_domains,
        budget,
        &mut |method, vals| {
            let ch = &method.chronicle;
            let term = |t: Term| ground_term(values, vals, t);
            let args = method_args(values, method, vals);
            let terms = |ts: &[Term]| ts.iter().map(|&t| term(t)).collect::<Option<Vec<u32>>>();
            let fluent = |a: &chronicle::TemporalAssertion, v: Term| -> Option<Fluent> {
                let args = terms(&a.state_variable.args)?;
                Some((a.state_variable.state_variable.index(), args, term(v)?))
            };
            let mut fixed = 0u64;
            for a in &ch.assertions {
                let Some(v) = a.start_value() else { continue };
                let Some(f) = fluent(a, v) else {
                    failed = true;
                    return;
                };
                let c = condition_cost(&f);
                if c == u64::MAX {
                    return;
                }
                fixed = fixed.saturating_add(c).min(MAX_COST);
            }
            let mut subs = Vec::with_capacity(ch.tasks.len());
            for sub in &ch.tasks {
                let Some(sargs) = terms(&sub.args) else {
                    failed = true;
                    return;
                };
                subs.push(ground(sub.task.index(), sargs, &mut index));
            }
            let Some(args) = args else {
                failed = true;
                return;
            };
            let mut changed = Vec::new();
            for a in ch.all_assertions().filter(|a| a.is_change()) {
                let Some(f) = fluent(a, a.end_value()) else {
                    failed = true;
                    return;
                };
                changed.extend(keys_of(f, &mut keys));
            }
            let t = ground(method.task.index(), args, &mut index);
            refinements.push((t, fixed, subs));
            own.push(changed);
        },
    );
    if !complete || failed {
        return None;
    }
    let mut cost = vec![u64::MAX; index.len()];
    loop {
        let mut changed = false;
        for (t, fixed, subs) in &refinements {
            let c = capped_sum(fixed.saturating_add(1), subs.iter().map(|&s| cost[s]));
            changed |= lower(&mut cost[*t], c);
        }
        if !changed {
            break;
        }
    }
    let changes = task_changes(&refinements, &own, index.len(), keys.len()).map(|sets| {
        let mut tasks = vec![HashMap::new(); model.tasks().len()];
        for ((task, args), &t) in &index {
            tasks[*task].insert(args.clone(), t);
        }
        TaskChanges { keys, tasks, sets }
    });
    let mut tasks = vec![HashMap::new(); model.tasks().len()];
    for ((task, args), t) in index {
        if cost[t] != u64::MAX {
            tasks[task].insert(args, cost[t]);
        }
    }
    Some((tasks, changes))
}

/// Per ground task, the bit set of the keys its refinements may change
/// (`own`, per ground refinement, and its subtasks' sets, recursively): a
/// least fixpoint. `None` beyond [`MAX_CHANGE_BITS`].
fn task_changes(
    refinements: &[GroundRefinement],
    own: &[Vec<usize>],
    ntasks: usize,
    nkeys: usize,
) -> Option<Vec<Vec<u64>>> {
    let words = nkeys.div_ceil(64);
    if ntasks.saturating_mul(words * 64) > MAX_CHANGE_BITS {
        return None;
    }
    let mut sets = vec![vec![0u64; words]; ntasks];
    for ((t, _, _), keys) in refinements.iter().zip(own) {
        for &k in keys {
            sets[*t][k / 64] |= 1 << (k % 64);
        }
    }
    loop {
        let mut changed = false;
        for (t, _, subs) in refinements {
            for &s in subs {
                let (from, into) = match s.cmp(t) {
                    std::cmp::Ordering::Equal => continue,
                    std::cmp::Ordering::Less => {
                        let (low, high) = sets.split_at_mut(*t);
                        (&low[s], &mut high[0])
                    }
                    std::cmp::Ordering::Greater => {
                        let (low, high) = sets.split_at_mut(s);
                        (&high[0], &mut low[*t])
                    }
                };
                for (d, &x) in into.iter_mut().zip(from) {
                    if x & !*d != 0 {
                        *d |= x;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return Some(sets);
        }
    }
}

/// Enumerates the assignments of `domains` that satisfy the binding
/// constraints of `ch`, calling `each`; `false` when `budget` runs out
/// (each value tried and each assignment found spends one of its units).
fn ground_chronicle(
    model: &Model,
    values: &Values,
    ch: &Chronicle,
    domains: &[Domain],
    budget: &mut Budget,
    each: &mut dyn FnMut(&[u32]),
) -> bool {
    let arg = |t: Term| -> Option<Arg> {
        match t {
            Term::Var(v) => Some(Arg::Var(v.index() as u32)),
            Term::Value(x) => values.universe.index(x).map(Arg::Val),
        }
    };
    // Each constraint is checked once its last variable has a value.
    let n = domains.len();
    let mut checks: Vec<Vec<&Constraint>> = vec![Vec::new(); n + 1];
    for c in &ch.constraints {
        if matches!(c, Constraint::Temporal(_) | Constraint::Contingent(_)) {
            continue;
        }
        let last = c
            .variables()
            .iter()
            .map(|v| v.index() + 1)
            .max()
            .unwrap_or(0);
        checks[last].push(c);
    }
    let holds = |c: &Constraint, vals: &[u32]| -> bool {
        let get = |t: Term| match arg(t) {
            Some(Arg::Var(v)) => Some(vals[v as usize]),
            Some(Arg::Val(x)) => Some(x),
            None => None,
        };
        match c {
            Constraint::Eq(a, b) => get(*a) == get(*b),
            Constraint::Neq(a, b) => get(*a) != get(*b),
            Constraint::InSet { term, values: set } => set.iter().any(|v| {
                values.universe.index(*v).is_some() && values.universe.index(*v) == get(*term)
            }),
            Constraint::Table {
                constant,
                args,
                value,
            } => {
                let args: Vec<chronicle::Value> = args
                    .iter()
                    .filter_map(|&a| get(a).map(|x| values.value(x)))
                    .collect();
                let v = get(*value).map(|x| values.value(x));
                v.is_some() && model.constant(*constant).value(&args) == v
            }
            Constraint::Temporal(_) | Constraint::Contingent(_) => true,
        }
    };
    if !checks[0].iter().all(|c| holds(c, &[])) {
        return true;
    }
    // A variable that a table constraint defines from earlier variables
    // (an action's duration `slew_time(d_prev, d_new)`) takes the table's
    // value only, instead of every value of its domain in turn.
    let defined_by: Vec<Option<&Constraint>> = (0..n)
        .map(|k| {
            ch.constraints.iter().find(|c| match c {
                Constraint::Table { args, value, .. } => {
                    matches!(value, Term::Var(v) if v.index() == k)
                        && args.iter().all(|a| match a {
                            Term::Var(v) => v.index() < k,
                            Term::Value(_) => true,
                        })
                }
                _ => false,
            })
        })
        .collect();
    // The table's value at the current values of the earlier variables,
    // if the table has one in the variable's domain.
    let table_value = |k: usize, c: &Constraint, vals: &[u32]| -> Vec<u32> {
        let Constraint::Table { constant, args, .. } = c else {
            return Vec::new();
        };
        let args: Vec<chronicle::Value> = args
            .iter()
            .map(|&a| match a {
                Term::Var(v) => values.value(vals[v.index()]),
                Term::Value(x) => x,
            })
            .collect();
        model
            .constant(*constant)
            .value(&args)
            .and_then(|v| values.universe.index(v))
            .filter(|&x| domains[k].contains(x))
            .into_iter()
            .collect()
    };
    let mut vals = vec![0u32; n];
    // The values to try at each level; a defined variable's are set when
    // its level is entered.
    let mut options: Vec<Vec<u32>> = domains.iter().map(|d| d.iter().collect()).collect();
    let enter = |k: usize, vals: &[u32], options: &mut Vec<Vec<u32>>| {
        if let Some(c) = defined_by[k] {
            options[k] = table_value(k, c, vals);
        }
    };
    // Iterative depth-first enumeration.
    let mut pos = vec![0usize; n];
    let mut k = 0usize;
    if n == 0 {
        if budget.actions == 0 {
            return false;
        }
        budget.actions -= 1;
        each(&vals);
        return true;
    }
    enter(0, &vals, &mut options);
    loop {
        if pos[k] < options[k].len() {
            if budget.tries == 0 {
                return false;
            }
            budget.tries -= 1;
            vals[k] = options[k][pos[k]];
            pos[k] += 1;
            if checks[k + 1].iter().all(|c| holds(c, &vals)) {
                if k + 1 == n {
                    if budget.actions == 0 {
                        return false;
                    }
                    budget.actions -= 1;
                    each(&vals);
                } else {
                    k += 1;
                    pos[k] = 0;
                    enter(k, &vals, &mut options);
                }
            }
        } else if k == 0 {
            return true;
        } else {
            k -= 1;
        }
    }
}

/// The most ground tasks one task of φ0 may stand for in
/// [`descendants_of_phi0`] (the product of its arguments' domains).
const MAX_PHI0_GROUNDINGS: usize = 100_000;

/// The ground tasks that refining φ0's tasks may bring in: each task of φ0
/// for each value its arguments may take, and, recursively, the subtasks of
/// every ground refinement of a ground task of the set (a primitive
/// action's body, or a method's, whatever its conditions). When every action
/// is `motivated` (the only case it is asked for), every action of a plan
/// descends from a task of φ0, so only these ground tasks' primitive
/// actions can happen. `None` when φ0 has no task or grounding exceeds
/// `budget`.
fn descendants_of_phi0(
    model: &Model,
    values: &Values,
    problem_domains: &[Domain],
    method_domains: &[Vec<Domain>],
    actions: &[GroundAction],
    budget: &mut Budget,
) -> Option<std::collections::HashSet<GroundTask>> {
    let problem = model.problem();
    if problem.tasks.is_empty() {
        return None;
    }
    // φ0's tasks, and the tasks of the actions φ0 names itself.
    let roots: Vec<(usize, &[Term])> = problem
        .tasks
        .iter()
        .map(|t| (t.task.index(), &t.args[..]))
        .chain(
            problem
                .actions
                .iter()
                .map(|a| (model.action(a.action).task.index(), &a.args[..])),
        )
        .collect();
    // Per ground task, the subtasks of each of its ground refinements.
    let mut bodies: HashMap<GroundTask, Vec<GroundTask>> = HashMap::new();
    for (_, _, i, params, subtasks) in actions {
        let task = (model.actions()[*i].task.index(), params.clone());
        bodies.entry(task).or_default().extend(subtasks.clone()?);
    }
    let mut failed = false;
    let complete = for_each_method_grounding(
        model,
        values,
        method_domains,
        budget,
        &mut |method, vals| {
            let term = |t: Term| ground_term(values, vals, t);
            let args = method_args(values, method, vals);
            let subs: Option<Vec<GroundTask>> = method
                .chronicle
                .tasks
                .iter()
                .map(|sub| {
                    Some((
                        sub.task.index(),
                        sub.args
                            .iter()
                            .map(|&t| term(t))
                            .collect::<Option<Vec<u32>>>()?,
                    ))
                })
                .collect();
            match (args, subs) {
                (Some(args), Some(subs)) => bodies
                    .entry((method.task.index(), args))
                    .or_default()
                    .extend(subs),
                _ => failed = true,
            }
        },
    );
    if !complete || failed {
        return None;
    }
    let mut seen = std::collections::HashSet::new();
    let mut todo: Vec<GroundTask> = Vec::new();
    for (symbol, args) in roots {
        let choices: Vec<Vec<u32>> = args
            .iter()
            .map(|&t| match t {
                Term::Var(v) => Some(problem_domains[v.index()].iter().collect()),
                Term::Value(x) => values.universe.index(x).map(|i| vec![i]),
            })
            .collect::<Option<_>>()?;
        let count = choices
            .iter()
            .try_fold(1usize, |n, c| n.checked_mul(c.len()))?;
        if count > MAX_PHI0_GROUNDINGS {
            return None;
        }
        for_each_combination(&choices, |args| todo.push((symbol, args.to_vec())));
    }
    while let Some(t) = todo.pop() {
        if !seen.insert(t.clone()) {
            continue;
        }
        if let Some(subs) = bodies.get(&t) {
            todo.extend(subs.iter().filter(|s| !seen.contains(*s)).cloned());
        }
    }
    Some(seen)
}

impl Reachability {
    /// Runs the analysis (restricted to what φ0's tasks bring in when
    /// `downward_only`: every action is `motivated`); `None` when grounding
    /// exceeds the cap or a template has a variable with an empty type.
    pub(crate) fn new(
        model: &Model,
        values: &Values,
        action_domains: &[Vec<Domain>],
        method_domains: &[Vec<Domain>],
        problem_domains: &[Domain],
        downward_only: bool,
    ) -> Option<Reachability> {
        let nsv = model.state_variables().len();
        let mut uncovered = vec![false; nsv];
        for m in model.methods() {
            for a in m.chronicle.all_assertions().filter(|a| a.is_change()) {
                uncovered[a.state_variable.state_variable.index()] = true;
            }
        }
        let mut index: HashMap<Fluent, usize> = HashMap::new();
        let mut cost: Vec<u64> = Vec::new();
        let fluent_of = |f: Fluent, index: &mut HashMap<Fluent, usize>, cost: &mut Vec<u64>| {
            *index.entry(f).or_insert_with(|| {
                cost.push(u64::MAX);
                cost.len() - 1
            })
        };
        let ground_term = |t: Term| match t {
            Term::Value(x) => values.universe.index(x),
            Term::Var(_) => None,
        };
        let problem = model.problem();
        for a in problem.all_assertions() {
            let sv = a.state_variable.state_variable.index();
            if a.needs_support() && !problem.supported.contains(a) {
                if a.is_change() {
                    uncovered[sv] = true;
                }
                continue;
            }
            let args: Option<Vec<u32>> = a
                .state_variable
                .args
                .iter()
                .map(|&t| ground_term(t))
                .collect();
            match (args, ground_term(a.end_value())) {
                (Some(args), Some(v)) => {
                    let f = fluent_of((sv, args, v), &mut index, &mut cost);
                    cost[f] = 0;
                }
                _ => uncovered[sv] = true,
            }
        }
        // Ground actions: preconditions and effects as fluent indices.
        let mut actions: Vec<GroundAction> = Vec::new();
        // Parallel to `actions` when some template ends a value of its own
        // (`any_end`), empty otherwise.
        let mut lengths: Vec<Lengths> = Vec::new();
        let mut budget = Budget::full();
        let groundings = primitive_groundings(model, values, action_domains, &mut budget)?;
        let mut with_ends: Vec<HoldEnds> = model.actions().iter().map(HoldEnds::new).collect();
        let mut bounded = vec![false; nsv];
        for h in &with_ends {
            for &sv in &h.bounded {
                bounded[sv] = true;
            }
        }
        for h in &mut with_ends {
            h.persistences.retain(|&(_, sv)| bounded[sv]);
        }
        let any_end = bounded.contains(&true);
        for (i, out) in groundings {
            let template = &model.actions()[i];
            let ch = &template.chronicle;
            let all: Vec<_> = ch.all_assertions().collect();
            let duration = template.duration_constraint();
            let network = template_network(ch, &duration);
            let needs = conditions_before(ch, network.as_ref());
            let ends = &with_ends[i];
            let timed = !ends.bounded.is_empty() || !ends.persistences.is_empty();
            // The variables of its delays: a ground action's network depends
            // on their values only, so it is computed once per tuple.
            let mut delay_vars: Vec<usize> = ch
                .constraints
                .iter()
                .chain([&duration])
                .filter(|c| matches!(c, Constraint::Temporal(_) | Constraint::Contingent(_)))
                .flat_map(|c| c.variables())
                .map(|v| v.index())
                .collect();
            delay_vars.sort_unstable();
            delay_vars.dedup();
            let constant = network.filter(|_| timed && delay_vars.is_empty());
            let mut ground: HashMap<Vec<u32>, Option<stnu::MinimalNetwork>> = HashMap::new();
            for vals in out {
                let network = if timed && !delay_vars.is_empty() {
                    let key = delay_vars.iter().map(|&v| vals[v]).collect();
                    ground
                        .entry(key)
                        .or_insert_with(|| ground_network(ch, &duration, values, &vals))
                        .as_ref()
                } else {
                    constant.as_ref()
                };
                let term = |t: Term| match t {
                    Term::Var(v) => Some(vals[v.index()]),
                    Term::Value(x) => values.universe.index(x),
                };
                let fluent = |a: &chronicle::TemporalAssertion, v: Term| -> Option<Fluent> {
                    let args: Option<Vec<u32>> =
                        a.state_variable.args.iter().map(|&t| term(t)).collect();
                    Some((a.state_variable.state_variable.index(), args?, term(v)?))
                };
                // Conditions, by their position in `ch.assertions`.
                let mut pre = Vec::new();
                let mut position = vec![None; ch.assertions.len()];
                for (k, a) in ch.assertions.iter().enumerate() {
                    if let Some(v) = a.start_value()
                        && let Some(f) = fluent(a, v)
                    {
                        position[k] = Some(pre.len());
                        pre.push(fluent_of(f, &mut index, &mut cost));
                    }
                }
                let mut eff = Vec::new();
                let mut holds = Vec::new();
                for (k, a) in ch.all_assertions().enumerate() {
                    if (a.is_change() || ch.supported.contains(a))
                        && let Some(f) = fluent(a, a.end_value())
                    {
                        let f = fluent_of(f, &mut index, &mut cost);
                        let needed = needs[k]
                            .iter()
                            .filter_map(|&c| position[c])
                            .filter(|&p| pre[p] != f)
                            .collect();
                        eff.push((f, needed));
                        if any_end {
                            holds.push(network.and_then(|n| ends.hold(&all, k, n)));
                        }
                    }
                }
                let lasts = match network {
                    Some(n) => ends
                        .persistences
                        .iter()
                        .filter_map(|&(c, _)| {
                            Some((position[c]?, least_length(&ch.assertions[c], n)))
                        })
                        .collect(),
                    None => Vec::new(),
                };
                if any_end {
                    lengths.push(Lengths { holds, lasts });
                }
                let params = template
                    .parameters
                    .iter()
                    .map(|p| vals[p.index()])
                    .collect();
                let subtasks = ch
                    .tasks
                    .iter()
                    .map(|sub| {
                        let sargs: Option<Vec<u32>> = sub.args.iter().map(|&t| term(t)).collect();
                        Some((sub.task.index(), sargs?))
                    })
                    .collect();
                actions.push((pre, eff, i, params, subtasks));
            }
        }
        // When every action descends from φ0's tasks, only the primitive
        // actions of the ground tasks they may bring in can happen.
        if downward_only
            && let Some(descendants) = descendants_of_phi0(
                model,
                values,
                problem_domains,
                method_domains,
                &actions,
                &mut { budget },
            )
        {
            let keep: Vec<bool> = actions
                .iter()
                .map(|(_, _, i, params, _)| {
                    descendants.contains(&(model.actions()[*i].task.index(), params.clone()))
                })
                .collect();
            retain_by(&mut actions, &keep);
            retain_by(&mut lengths, &keep);
        }
        // Ground actions whose conditions last longer than their values can.
        if any_end {
            let mut unbounded = vec![false; cost.len()];
            for (&(sv, ..), &f) in &index {
                unbounded[f] = uncovered[sv] || cost[f] == 0;
            }
            let keep = lasting(&actions, &lengths, &unbounded);
            retain_by(&mut actions, &keep);
        }
        // h_add by a fixpoint over the ground actions. An effect is
        // reachable when the conditions it needs are; its cost is capped
        // (`u64::MAX` stands for unreachable only).
        loop {
            let mut changed = false;
            for (pre, eff, ..) in &actions {
                for (e, needed) in eff {
                    let c = capped_sum(1, needed.iter().map(|&p| cost[pre[p]]));
                    changed |= lower(&mut cost[*e], c);
                }
            }
            if !changed {
                break;
            }
        }
        let mut fluents = vec![Vec::new(); nsv];
        for ((sv, args, v), &f) in &index {
            if cost[f] != u64::MAX {
                fluents[*sv].push((args.clone(), *v, cost[f]));
            }
        }
        let mut groundings: Vec<Option<Vec<Vec<u32>>>> = model
            .actions()
            .iter()
            .map(|a| {
                model
                    .action_by_name(&a.name)
                    .filter(|&id| model.is_primitive(id))
                    .map(|_| Vec::new())
            })
            .collect();
        for (pre, _, i, params, _) in &actions {
            if pre.iter().all(|&p| cost[p] != u64::MAX)
                && let Some(rows) = &mut groundings[*i]
            {
                rows.push(params.clone());
            }
        }
        for rows in groundings.iter_mut().flatten() {
            rows.sort_unstable();
            rows.dedup();
        }
        let condition_cost = |f: &Fluent| {
            if uncovered[f.0] {
                0
            } else {
                index.get(f).map_or(u64::MAX, |&k| cost[k])
            }
        };
        let by_index: HashMap<usize, &Fluent> = index.iter().map(|(f, &k)| (k, f)).collect();
        let primitive: Vec<_> = actions
            .iter()
            .filter_map(|(pre, eff, i, params, subtasks)| {
                let fixed = capped_sum(0, pre.iter().map(|&p| cost[p]))?;
                let changed = eff.iter().map(|(f, _)| by_index[f].clone()).collect();
                Some((
                    fixed,
                    model.actions()[*i].task.index(),
                    params.clone(),
                    changed,
                    subtasks.clone(),
                ))
            })
            .collect();
        let tasks = task_costs(
            model,
            values,
            method_domains,
            &condition_cost,
            &primitive,
            &mut budget,
        );
        let (tasks, changes) = match tasks {
            Some((tasks, changes)) => (Some(tasks), changes),
            None => (None, None),
        };
        Some(Reachability {
            fluents,
            uncovered,
            groundings,
            tasks,
            changes,
        })
    }
}

impl PartialPlan<'_> {
    /// The indices among the keys of [`TaskChanges`] of the changes that
    /// may support assertion `a`: one per ground state variable its
    /// arguments may still name (each unbound argument taking each value of
    /// its domain) and, with `by_value` (a goal being committed to a task),
    /// per value it may still need. (Goals that wait wait for any change of
    /// their state variable: waiting by value too, handover-hier.4 took
    /// 24.9 s in the portfolio instead of 2.4, 138 951 nodes instead of
    /// 18 612.) Empty when no ground task makes such a change; `None` when
    /// the analysis does not say (capped, or more than
    /// [`MAX_CHANGE_KEYS`] groundings). By value, a goal with too many
    /// groundings is looked up by its state variables only.
    pub(crate) fn changed_keys(&self, a: usize, by_value: bool) -> Option<Vec<usize>> {
        let changes = self.prep.reach.as_ref()?.changes.as_ref()?;
        let alpha = &self.assertions[a].assertion;
        let symbol = alpha.state_variable.state_variable.index();
        let args = &alpha.state_variable.args;
        let value = alpha.start_value().filter(|_| by_value);
        // The number of groundings of the arguments and `extra`, if within
        // the cap.
        let groundings = |extra: Option<Term>| {
            args.iter()
                .copied()
                .chain(extra)
                .try_fold(1usize, |n, t| n.checked_mul(self.value_count(t)))
                .filter(|&n| n <= MAX_CHANGE_KEYS)
        };
        let by_value = value.filter(|&v| groundings(Some(v)).is_some());
        if by_value.is_none() {
            groundings(None)?;
        }
        let mut choices: Vec<Vec<u32>> = args.iter().map(|&x| self.values_of(x)).collect();
        let mut keys = Vec::new();
        if let Some(v) = by_value {
            choices.push(self.values_of(v));
            for_each_combination(&choices, |combo| {
                if let Some((v, args)) = combo.split_last() {
                    let key = ChangeKey::Value((symbol, args.to_vec(), *v));
                    keys.extend(changes.keys.get(&key));
                }
            });
            return Some(keys);
        }
        for_each_combination(&choices, |combo| {
            let key = ChangeKey::Variable((symbol, combo.to_vec()));
            keys.extend(changes.keys.get(&key));
        });
        Some(keys)
    }

    /// Filters the arguments and needed value of each open goal by the
    /// supporters it may still get, when nothing but the refinement of
    /// tasks can add assertions to the plan (goals commit to tasks and
    /// every action is `motivated`: FAPE's downward-only refinement). A
    /// grounding of the goal (each unbound term taking each value of its
    /// domain, at most [`MAX_CHANGE_KEYS`] groundings) stays possible only
    /// if an assertion of the plan that may support it by a causal link
    /// may match it, or an open task that may change its state variable in
    /// time may give that ground state variable that value
    /// ([`TaskChanges`]); each term keeps the values of the possible
    /// groundings. A goal committed to a task looks only at that task (or,
    /// once it is refined, at what its refinement brought). Forward
    /// checking of the goals: `c.pile == po` with `c` on `p12` and only
    /// tasks that may move it to `p11` keeps `po` in `{p11, p12}`, and so
    /// the dock and crane of `po`'s method before its subtasks are refined.
    pub(crate) fn filter_goals_by_supporters(&mut self) -> Result<(), crate::state::Dead> {
        if !self.goals_commit || !self.prep.downward_only {
            return Ok(());
        }
        let prep = std::rc::Rc::clone(&self.prep);
        let Some(changes) = prep.reach.as_ref().and_then(|r| r.changes.as_ref()) else {
            return Ok(());
        };
        let universe = self.prep.values.universe.len();
        // Each open task's ground change set, built once for all goals.
        let mut sets: HashMap<usize, Option<Vec<u64>>> = HashMap::new();
        for a in 0..self.assertions.len() {
            let pa = &self.assertions[a];
            if !pa.needs_support || pa.link.is_some() {
                continue;
            }
            let alpha = &pa.assertion;
            let Some(needed) = alpha.start_value() else {
                continue;
            };
            let terms: Vec<Term> = alpha
                .state_variable
                .args
                .iter()
                .copied()
                .chain([needed])
                .collect();
            if terms.iter().all(|&t| self.bound_value(t).is_some()) {
                continue;
            }
            let count = terms
                .iter()
                .try_fold(1usize, |n, &t| n.checked_mul(self.value_count(t)))
                .filter(|&n| n <= MAX_CHANGE_KEYS);
            if count.is_none() {
                continue;
            }
            let committed = pa.committed_to;
            let links: Vec<usize> = self
                .link_candidates(a)
                .filter(|&b| {
                    committed.is_none_or(|t| self.descends_from(self.assertions[b].owner, t))
                })
                .collect();
            let candidates: Vec<usize> = match committed {
                Some(t) if self.tasks[t].refined_by.is_none() => vec![t],
                _ => self
                    .open_tasks()
                    .into_iter()
                    .filter(|&k| {
                        committed.is_none_or(|t| self.descends_from(self.tasks[k].owner, t))
                    })
                    .collect(),
            };
            let tasks: Vec<usize> = candidates
                .into_iter()
                .filter(|&k| self.may_change_in_time(k, a))
                .collect();
            for &k in &tasks {
                sets.entry(k).or_insert_with(|| self.task_change_set(k));
            }
            let symbol = self.assertions[a]
                .assertion
                .state_variable
                .state_variable
                .index();
            let choices: Vec<Vec<u32>> = terms.iter().map(|&t| self.values_of(t)).collect();
            let mut allowed = vec![Domain::empty(universe); terms.len()];
            for_each_combination(&choices, |combo| {
                let Some((&value, args)) = combo.split_last() else {
                    return;
                };
                let by_link = links.iter().any(|&b| {
                    let beta = &self.assertions[b].assertion;
                    beta.state_variable
                        .args
                        .iter()
                        .zip(args)
                        .all(|(&t, &x)| self.may_take(self.arg(t), x))
                        && self.may_take(self.arg(beta.end_value()), value)
                });
                let by_task = || {
                    let key = ChangeKey::Value((symbol, args.to_vec(), value));
                    changes.keys.get(&key).is_some_and(|&bit| {
                        tasks.iter().any(|k| {
                            sets[k]
                                .as_ref()
                                .is_none_or(|set| set[bit / 64] & (1 << (bit % 64)) != 0)
                        })
                    })
                };
                if by_link || by_task() {
                    for (d, &x) in allowed.iter_mut().zip(combo) {
                        d.insert(x);
                    }
                }
            });
            for (&t, d) in terms.iter().zip(&allowed) {
                if let Arg::Var(v) = self.arg(t) {
                    self.bindings.restrict(v, d)?;
                }
            }
        }
        Ok(self.bindings.propagate()?)
    }

    /// The ground state variables (a bit set over those of [`TaskChanges`])
    /// that some refinement of the unrefined task `t` may change, for the
    /// values its arguments may still take: the union of the sets of the
    /// ground tasks it may match. `None` when the analysis does not say.
    pub(crate) fn task_change_set(&self, t: usize) -> Option<Vec<u64>> {
        let changes = self.prep.reach.as_ref()?.changes.as_ref()?;
        let task = &self.tasks[t].task;
        let mut union = vec![0; changes.keys.len().div_ceil(64)];
        self.for_each_ground_match(&changes.tasks[task.task.index()], &task.args, |&g| {
            for (u, &w) in union.iter_mut().zip(&changes.sets[g]) {
                *u |= w;
            }
        });
        Some(union)
    }

    /// Calls `f` with the entry of `ground` (ground tasks of one symbol, by
    /// their arguments) of each ground task that a task with arguments
    /// `args` may match: the one entry of its values when all are bound.
    fn for_each_ground_match<V>(
        &self,
        ground: &HashMap<Vec<u32>, V>,
        args: &[Term],
        mut f: impl FnMut(&V),
    ) {
        let bound: Option<Vec<u32>> = args.iter().map(|&x| self.bound_value(x)).collect();
        if let Some(vals) = bound {
            ground.get(&vals).into_iter().for_each(f);
            return;
        }
        let args: Vec<Arg> = args.iter().map(|&x| self.arg(x)).collect();
        for (ta, v) in ground {
            if ta.iter().zip(&args).all(|(&x, &a)| self.may_take(a, x)) {
                f(v);
            }
        }
    }

    /// Whether `a` may take the value `x`.
    fn may_take(&self, a: Arg, x: u32) -> bool {
        match a {
            Arg::Val(y) => x == y,
            Arg::Var(v) => self.bindings.domain(v).contains(x),
        }
    }

    /// How many values `t` may still take.
    fn value_count(&self, t: Term) -> usize {
        match self.arg(t) {
            Arg::Val(_) => 1,
            Arg::Var(v) => self.bindings.domain(v).len(),
        }
    }

    /// The values `t` may still take.
    fn values_of(&self, t: Term) -> Vec<u32> {
        match self.arg(t) {
            Arg::Val(x) => vec![x],
            Arg::Var(v) => self.bindings.domain(v).iter().collect(),
        }
    }

    /// The value of `t` if it has one.
    fn bound_value(&self, t: Term) -> Option<u32> {
        match self.arg(t) {
            Arg::Val(x) => Some(x),
            Arg::Var(v) => self.bindings.domain(v).singleton(),
        }
    }

    /// The heuristic estimate of a partial plan: the h_add cost of each open
    /// goal (the cheapest reachable ground fluent it may match) plus one per
    /// unrefined task and unmotivated action; with [`Ranking::HAddTasks`],
    /// an unrefined task adds the least cost of the ground tasks it may
    /// match (`task_costs`) instead of one, and an open goal that some
    /// assertion of the plan may support by a causal link adds nothing.
    /// `None` when an open goal matches no reachable fluent, or such a task
    /// no ground task that a refinement achieves: no refinement can support
    /// or refine it.
    pub fn heuristic(&self) -> Option<u64> {
        let model = self.prep.model;
        let h_add = matches!(self.ranking, Ranking::HAdd | Ranking::HAddTasks);
        let with_task_costs = self.ranking == Ranking::HAddTasks;
        let mut h: u64 = 0;
        for (i, a) in self
            .assertions
            .iter()
            .enumerate()
            .filter(|(_, a)| a.needs_support && a.link.is_none())
        {
            let Some(reach) = &self.prep.reach else {
                h += 1;
                continue;
            };
            if !h_add {
                h += 1;
            }
            let alpha = &a.assertion;
            let sv = alpha.state_variable.state_variable.index();
            if reach.uncovered[sv] {
                continue;
            }
            let Some(needed) = alpha.start_value() else {
                continue;
            };
            let args: Vec<Arg> = alpha
                .state_variable
                .args
                .iter()
                .map(|&t| self.arg(t))
                .collect();
            let value = self.arg(needed);
            let best = reach.fluents[sv]
                .iter()
                .filter(|(fa, fv, _)| {
                    self.may_take(value, *fv)
                        && fa.iter().zip(&args).all(|(&x, &a)| self.may_take(a, x))
                })
                .map(|(_, _, c)| *c)
                .min()?;
            // With task costs, a goal that an assertion already in the plan
            // may support counts nothing: in a task network most goals are
            // met by the effects of their siblings or of φ0, and the actions
            // still to come are counted in the costs of the open tasks.
            if h_add && !(with_task_costs && self.link_candidates(i).next().is_some()) {
                h += best;
            }
        }
        let task_costs = self
            .prep
            .reach
            .as_ref()
            .and_then(|r| r.tasks.as_ref())
            .filter(|_| self.ranking == Ranking::HAddTasks);
        for t in self.tasks.iter().filter(|t| t.refined_by.is_none()) {
            let Some(costs) = task_costs else {
                h += 1;
                continue;
            };
            let mut best: Option<u64> = None;
            self.for_each_ground_match(&costs[t.task.task.index()], &t.task.args, |&c| {
                best = Some(best.map_or(c, |b| b.min(c)));
            });
            let best = best?;
            h = h.saturating_add(best);
        }
        h += self
            .instances
            .iter()
            .filter(|i| i.refines.is_none() && model.action(i.action).motivated)
            .count() as u64;
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::flaws::tests::model;

    /// A duration given by a table of its action's parameters is read from
    /// the table: 3 + 9 + 9 values tried, not one per integer of its range
    /// ([1, 5000], all in the universe here) for each of the 9 pairs.
    #[test]
    fn a_duration_defined_by_a_table_is_looked_up_not_enumerated() {
        let m = model(
            "type Dir;
             instance Dir a, b, c;
             constant integer [1,99999] slew(Dir x, Dir y);
             action turn(Dir x, Dir y) { duration := slew(x, y); };
             slew(a,a) := 1; slew(a,b) := 2; slew(a,c) := 3;
             slew(b,a) := 4; slew(b,b) := 5; slew(b,c) := 6;
             slew(c,a) := 7; slew(c,b) := 8; slew(c,c) := 5000;",
        );
        let values = Values::new(&m, (1..=5000).collect()).expect("values");
        let ch = &m.actions()[0].chronicle;
        let domains: Vec<Domain> = ch
            .variables
            .iter()
            .map(|v| values.domain_of(&m, &v.value_type).expect("a domain"))
            .collect();
        let mut budget = Budget {
            actions: 100,
            tries: 1000,
        };
        let mut found = Vec::new();
        let complete = ground_chronicle(&m, &values, ch, &domains, &mut budget, &mut |vals| {
            found.push(vals.to_vec())
        });
        assert!(complete);
        assert_eq!(1000 - budget.tries, 21);
        let durations: Vec<Option<i64>> = found
            .iter()
            .map(|vals| vals.iter().find_map(|&x| values.universe.int(x)))
            .collect();
        let table = [1, 2, 3, 4, 5, 6, 7, 8, 5000];
        assert_eq!(durations, table.map(Some));
    }

    /// `f` applied to φ0 of the model `text` (no controllability).
    fn with_phi0<R>(text: &str, f: impl FnOnce(&mut PartialPlan<'_>) -> R) -> R {
        let m = model(text);
        let mut plan = PartialPlan::new(&m, crate::Controllability::None)
            .expect("supported")
            .expect("consistent");
        f(&mut plan)
    }

    /// A walk along `next` from `a`: `go` needs to be where it starts, and
    /// `walk(y)` is done at `a` or walks to the place before `y` first;
    /// `spin` only refines into itself.
    const WALKS: &str = "
        type Loc;
        instance Loc a, b, c;
        fluent Loc at;
        constant boolean next(Loc x, Loc y);
        next(a, b) := true; next(b, c) := true;
        next(a, a) := false; next(a, c) := false; next(b, a) := false;
        next(b, b) := false; next(c, a) := false; next(c, b) := false;
        next(c, c) := false;
        action go(Loc x, Loc y) { next(x, y); [all] at == x :-> y; };
        action walk(Loc y) {
          :decomposition { y == a; };
          :decomposition {
            constant Loc x;
            next(x, y);
            [all] contains { s1 : walk(x); s2 : go(x, y); };
            end(s1) <= start(s2);
          };
        };
        action spin(Loc y) {
          :decomposition { [all] contains { s : spin(y); }; };
        };
        [start] at := a;
    ";

    /// Two robots; `move(r, y)` brings `r` to `y` by a `go` or is already
    /// there, `stay(r)` changes nothing, `hop(r)` has no method but names a
    /// `go` from `a` to `b` in its body.
    const ROBOTS: &str = "
        type Loc;
        type Bot with { fluent Loc at; };
        instance Loc a, b;
        instance Bot r1, r2;
        action go(Bot r, Loc x, Loc y) { [all] r.at == x :-> y; };
        action move(Bot r, Loc y) {
          :decomposition { [all] r.at == y; };
          :decomposition { constant Loc x; x != y; [all] go(r, x, y); };
        };
        action stay(Bot r) { :decomposition { [all] r.at == a; }; };
        action hop(Bot r) { [all] go(r, a, b); };
        [start] r1.at := a;
        [start] r2.at := a;
    ";

    /// A goal waits for `move(r1, b)` when goals wait by symbol, and also
    /// by arguments if it is on `r1.at`; on `r2.at` it waits by symbol only,
    /// since no refinement of `move(r1, b)` changes `r2.at`. `stay` changes
    /// nothing, so no goal waits for it.
    #[test]
    fn a_goal_waits_by_arguments_only_for_a_task_that_may_change_it() {
        let listed = |tasks: &str, goal: &str, by_arguments: bool| {
            with_phi0(&format!("{ROBOTS} {tasks} [50] {goal} == b;"), |plan| {
                plan.set_goals_wait_by_arguments(by_arguments);
                plan.flaws()
                    .iter()
                    .any(|f| matches!(f, crate::Flaw::UnsupportedAssertion(_)))
            })
        };
        let move_r1 = "[0, 100] move(r1, b);";
        assert!(!listed(move_r1, "r1.at", false));
        assert!(!listed(move_r1, "r1.at", true));
        assert!(!listed(move_r1, "r2.at", false));
        assert!(listed(move_r1, "r2.at", true));
        let stay = "[0, 100] stay(r1);";
        assert!(listed(stay, "r1.at", true));
        // What the subtasks of an action's body change, the action's task
        // may change.
        let hop = "[0, 100] hop(r1);";
        assert!(!listed(hop, "r1.at", true));
        assert!(listed(hop, "r2.at", true));
    }

    /// Whether, committing goals by arguments, the first goal of φ0 (goals
    /// do not wait) has a commitment to a task among its resolvers.
    fn committable(problem: &str) -> bool {
        with_phi0(problem, |plan| {
            plan.set_goals_wait(false);
            plan.set_goals_wait_by_arguments(true);
            plan.set_goals_commit(true);
            let flaws = plan.flaws();
            let goal = flaws
                .iter()
                .find(|f| matches!(f, crate::Flaw::UnsupportedAssertion(_)))
                .expect("the goal, listed");
            plan.resolvers(goal)
                .iter()
                .any(|r| matches!(r, crate::Resolver::CommitToTask { .. }))
        })
    }

    /// `trip(y)` goes to `y` from wherever `at` is; `go` motivated or not.
    fn trip(go_motivated: bool) -> String {
        let motivated = if go_motivated { "motivated;" } else { "" };
        format!(
            "type Loc;
             instance Loc a, b, c;
             fluent Loc at;
             action go(Loc x, Loc y) {{ {motivated} [all] at == x :-> y; }};
             action trip(Loc y) {{
               motivated;
               :decomposition {{ constant Loc x; [all] go(x, y); }};
             }};
             [start] at := a;
             [0, 10] trip(b);
             [20] at == c;"
        )
    }

    /// Every action motivated, only what refining φ0's `trip(b)` brings in
    /// can happen: `go(x, b)`, never `go(a, c)`. So `at == c` is
    /// unreachable (φ0 is pruned at once), and `go` keeps two reachable
    /// groundings, `(a, b)` and `(b, b)` (`go(c, b)` needs `at == c`). With
    /// `go` free to insert, `at == c` is reachable and `go` has all nine.
    #[test]
    fn only_what_phi0s_tasks_bring_in_is_reachable_when_every_action_is_motivated() {
        let analysis = |go_motivated: bool| {
            with_phi0(&trip(go_motivated), |plan| {
                let go = plan.model().action_by_name("go").expect("declared").index();
                let reach = plan.prep.reach.as_ref().expect("grounded");
                let rows = reach.groundings[go].as_ref().expect("primitive").len();
                (plan.heuristic(), rows)
            })
        };
        assert_eq!(analysis(true), (None, 2));
        // φ0 naming `go(b, c)` itself, `at == c` is reachable.
        let named = format!("{} [10, 20] go(b, c);", trip(true));
        assert!(with_phi0(&named, |plan| plan.heuristic()).is_some());
        let (h, rows) = analysis(false);
        assert!(h.is_some());
        assert_eq!(rows, 9);
    }

    /// A kiln stays ready for its firing time less two units (tms's
    /// `fire`, its duration from a table of the kiln); a bake needs it ready
    /// throughout. `short` fires for 8, ready for 6: it can bake `small` (6,
    /// exactly as long) but not `big` (7). Ready at φ0's start, it stays so
    /// until a change: every bake may happen.
    fn bakes(short_ready_at_start: bool) -> Vec<(String, String)> {
        let text = format!(
            "type Kiln with {{ predicate ready(); }};
             type Piece with {{ predicate baked(); }};
             instance Kiln short, long;
             instance Piece small, big;
             constant integer fireTime(Kiln k);
             constant integer bakeTime(Piece p);
             fireTime(short) := 8; fireTime(long) := 20;
             bakeTime(small) := 6; bakeTime(big) := 7;
             action fire(Kiln k) {{
               duration := fireTime(k);
               [start, start + 1] k.ready == false :-> true;
               [end - 1, end] k.ready == true :-> false;
             }};
             action bake(Kiln k, Piece p) {{
               duration := bakeTime(p);
               [all] k.ready == true;
               [end] p.baked := true;
             }};
             [start] {{ short.ready := {short_ready_at_start}; long.ready := false; }};
             [start] {{ small.baked := false; big.baked := false; }};"
        );
        with_phi0(&text, |plan| {
            let model = plan.model();
            let bake = model.action_by_name("bake").expect("declared").index();
            let reach = plan.prep.reach.as_ref().expect("grounded");
            let name = |x: u32| match plan.prep.values.value(x) {
                chronicle::Value::Object(o) => model.object(o).name.clone(),
                v => format!("{v:?}"),
            };
            reach.groundings[bake]
                .as_ref()
                .expect("primitive")
                .iter()
                .map(|row| (name(row[0]), name(row[1])))
                .collect()
        })
    }

    #[test]
    fn a_condition_longer_than_its_value_may_last_is_unreachable() {
        let pairs = |p: &[(&str, &str)]| -> Vec<(String, String)> {
            p.iter()
                .map(|(k, x)| (k.to_string(), x.to_string()))
                .collect()
        };
        let mut fired = bakes(false);
        fired.sort();
        assert_eq!(
            fired,
            pairs(&[("long", "big"), ("long", "small"), ("short", "small")])
        );
        assert_eq!(bakes(true).len(), 4);
    }

    /// Every action motivated: only refining `move(r1, b)` adds to the plan.
    const MOTIVATED_ROBOTS: &str = "
        type Loc;
        type Bot with { fluent Loc at; };
        instance Loc a, b, c;
        instance Bot r1, r2;
        action go(Bot r, Loc x, Loc y) { motivated; [all] r.at == x :-> y; };
        action move(Bot r, Loc y) {
          motivated;
          :decomposition { constant Loc x; x != y; [all] go(r, x, y); };
        };
        [start] r1.at := a;
        [start] r2.at := a;
        [0, 10] move(r1, b);
    ";

    /// The values φ0's variables `names` keep when its goals, which commit
    /// to tasks (`commit`) or not, are filtered by their supporters; `None`
    /// when a goal has none left.
    fn filtered(goals: &str, names: &[&str], commit: bool) -> Option<Vec<Vec<String>>> {
        with_phi0(&format!("{MOTIVATED_ROBOTS} {goals}"), |plan| {
            plan.set_goals_wait(false);
            plan.set_goals_commit(commit);
            plan.filter_goals_by_supporters().ok()?;
            let printer = chronicle::Printer::new(plan.model(), plan.chronicle());
            let vars = &plan.model().problem().variables;
            Some(
                names
                    .iter()
                    .map(|&name| {
                        let v = vars.iter().position(|v| v.name == name).expect("declared");
                        plan.domain(plan.problem_var(v))
                            .into_iter()
                            .map(|x| printer.value(x))
                            .collect()
                    })
                    .collect(),
            )
        })
    }

    /// Downward only, `r1.at == z` can be supported by φ0's `r1.at := a` or
    /// by what `move(r1, b)` brings, so `z` keeps `a` and `b`; `r2.at == w`
    /// only by `r2.at := a` (no refinement of `move(r1, b)` changes
    /// `r2.at`); no bot can be at `c` at 50, so `q.at == c` is a dead end.
    /// Goals that do not commit to tasks may get supporters inserted
    /// anywhere: nothing is filtered.
    #[test]
    fn downward_only_goals_keep_the_values_their_possible_supporters_give() {
        let goals = "constant Loc z; constant Loc w; [50] r1.at == z; [50] r2.at == w;";
        let names = ["z", "w"];
        let strings = |d: &[&[&str]]| -> Vec<Vec<String>> {
            d.iter()
                .map(|x| x.iter().map(|s| s.to_string()).collect())
                .collect()
        };
        assert_eq!(
            filtered(goals, &names, true),
            Some(strings(&[&["a", "b"], &["a"]]))
        );
        assert_eq!(
            filtered(goals, &names, false),
            Some(strings(&[&["a", "b", "c"], &["a", "b", "c"]]))
        );
        assert_eq!(
            filtered("constant Bot q; [50] q.at == c;", &["q"], true),
            None
        );
    }

    /// Whether no goal of φ0 is listed: each waits for a task.
    fn goals_wait_by_arguments(problem: &str) -> bool {
        with_phi0(problem, |plan| {
            plan.set_goals_wait_by_arguments(true);
            !plan
                .flaws()
                .iter()
                .any(|f| matches!(f, crate::Flaw::UnsupportedAssertion(_)))
        })
    }

    /// Committing goals by arguments, a goal whose value is known is
    /// committed only to a task that may give its state variable that
    /// value: `move(r1, b)` brings `r1.at` to `b` and never to `a`, so
    /// `r1.at == a` may not be committed to it, and `r1.at == b` may. Goals
    /// that wait keep waiting for any task that may change their ground
    /// state variable: `r1.at == a` waits for `move(r1, b)`.
    #[test]
    fn a_goal_is_committed_by_arguments_only_to_a_task_that_may_give_its_value() {
        let problem = |goal: &str| format!("{ROBOTS} [0, 100] move(r1, b); [50] {goal};");
        assert!(!committable(&problem("r1.at == a")));
        assert!(committable(&problem("r1.at == b")));
        assert!(goals_wait_by_arguments(&problem("r1.at == a")));
    }

    /// A goal whose arguments are not bound yet is looked up by each ground
    /// state variable they may still name: `z.at == b`, `z` either robot,
    /// may be committed to `move(r1, b)` but not to `move(r1, a)`, which
    /// never gives `b` (before, a goal with an unbound argument could be
    /// committed to any task changing `at`: docks-full-hier committed a
    /// robot's `loc == d1` to `navigate`, which only reaches waypoints, and
    /// recursed down it without end). With `z != r1` the goal names
    /// `r2.at` only, which no refinement of `move(r1, b)` changes: it no
    /// longer waits for it.
    #[test]
    fn a_goal_with_unbound_arguments_is_looked_up_by_each_grounding() {
        let problem = |task: &str, constraint: &str| {
            format!("{ROBOTS} constant Bot z; {constraint} [0, 100] {task}; [50] z.at == b;")
        };
        assert!(committable(&problem("move(r1, b)", "")));
        assert!(!committable(&problem("move(r1, a)", "")));
        assert!(goals_wait_by_arguments(&problem("move(r1, b)", "")));
        assert!(!goals_wait_by_arguments(&problem(
            "move(r1, b)",
            "z != r1;"
        )));
    }

    /// Ground task costs are the least fixpoint: `go(x, y)` costs one plus
    /// `at == x`'s h_add cost (`at = b` costs 1, `at = c` 2), `walk(a)` is
    /// its first method (1), `walk(b)` = 1 + walk(a) + go(a, b) = 3 and
    /// `walk(c)` = 1 + walk(b) + go(b, c) = 6; a `go` off `next` and every
    /// `spin` have no refinement, so no cost.
    #[test]
    fn task_costs_are_the_cheapest_refinement_tree() {
        let m = model(WALKS);
        let prep = crate::state::Prepared::new(&m).expect("supported");
        let reach = prep.reach.as_ref().expect("grounded");
        let costs = reach.tasks.as_ref().expect("methods grounded");
        let value = |name: &str| {
            let object = m.object_by_name(name).expect("an instance");
            prep.values
                .universe
                .index(chronicle::Value::Object(object))
                .expect("in the universe")
        };
        let cost = |task: &str, args: &[&str]| {
            let t = m.task_by_name(task).expect("a task");
            let args: Vec<u32> = args.iter().map(|a| value(a)).collect();
            costs[t.index()].get(&args).copied()
        };
        assert_eq!(cost("go", &["a", "b"]), Some(1));
        assert_eq!(cost("go", &["b", "c"]), Some(2));
        assert_eq!(cost("go", &["a", "c"]), None);
        assert_eq!(cost("walk", &["a"]), Some(1));
        assert_eq!(cost("walk", &["b"]), Some(3));
        assert_eq!(cost("walk", &["c"]), Some(6));
        for y in ["a", "b", "c"] {
            assert_eq!(cost("spin", &[y]), None);
        }
    }

    /// The heuristic of φ0 with one task: one for the task with plain h_add,
    /// the task's cost with task costs, and no estimate (the plan is
    /// pruned) for a task no refinement achieves.
    #[test]
    fn a_task_counts_its_cost_and_an_unachievable_one_prunes() {
        let heuristic = |task: &str, ranking: Ranking| {
            with_phi0(&format!("{WALKS} [0, 100] {task};"), |plan| {
                plan.set_ranking(ranking);
                plan.heuristic()
            })
        };
        assert_eq!(heuristic("walk(c)", Ranking::HAdd), Some(1));
        assert_eq!(heuristic("walk(c)", Ranking::HAddTasks), Some(6));
        assert_eq!(heuristic("spin(b)", Ranking::HAdd), Some(1));
        assert_eq!(heuristic("spin(b)", Ranking::HAddTasks), None);
    }

    /// With task costs, an open goal that an assertion of the plan may
    /// support counts nothing: once φ0's task `go(a, b)` is refined,
    /// `at == b` at 50 (h_add 1) may be linked to its change, but not at 5,
    /// before that change ends; `at == c`, which nothing in the plan gives,
    /// counts its h_add cost (2).
    #[test]
    fn with_task_costs_a_goal_a_link_may_support_counts_nothing() {
        let heuristic = |goal: &str, ranking: Ranking| {
            with_phi0(&format!("{WALKS} [10, 20] go(a, b); {goal}"), |plan| {
                plan.set_ranking(ranking);
                let task = plan
                    .flaws()
                    .into_iter()
                    .find(|f| matches!(f, crate::Flaw::UnrefinedTask(_)))
                    .expect("the task");
                let refine = plan.resolvers(&task).into_iter().next().expect("go");
                assert!(plan.apply(&refine));
                plan.heuristic()
            })
        };
        assert_eq!(heuristic("[50] at == b;", Ranking::HAdd), Some(1));
        assert_eq!(heuristic("[50] at == b;", Ranking::HAddTasks), Some(0));
        assert_eq!(heuristic("[5] at == b;", Ranking::HAddTasks), Some(1));
        assert_eq!(heuristic("[50] at == c;", Ranking::HAddTasks), Some(2));
    }
}
