//! Grounding what a plan does not say (IPC text gives only each action's
//! name, arguments, start and duration; φ0's values are never in it):
//!
//! 1. values forced by the template's constraints: `x = y`, `x ∈ {v}`, and a
//!    table constraint with one open position that one row fits (a constant
//!    function's value, such as `travel_time(a, b)`);
//! 2. a variable that is the value a condition needs (`[start] at(r) == from`)
//!    takes the value the state variable has then, set by the latest change
//!    (or a-priori assertion) of the other instances at or before it;
//! 3. any variable left takes the first values of its type that satisfy the
//!    template's binding constraints;
//! 4. timepoints take their earliest times consistent with the template's
//!    temporal constraints, the given start and end, and time ≥ 0; φ0's end
//!    is no earlier than the end of every action.
//!
//! The checks then judge the instance as if the plan had given these values.

use std::collections::HashMap;

use chronicle::{Constraint, Delay, Model, StateVarId, Term, Value, ValueType};

use crate::findings::{Findings, Origin};
use crate::ground::{Partial, Template};
use crate::report::{Failure, FailureKind};

/// Most value combinations tried for the free variables of one instance.
const SEARCH_LIMIT: usize = 100_000;

/// Completes every partial instance; `makespan` is the latest action end.
pub(crate) fn complete(
    model: &Model,
    partials: &mut [Partial<'_>],
    makespan: i64,
    findings: &mut Findings,
) {
    let open: Vec<usize> = (0..partials.len())
        .filter(|&i| {
            partials[i].values.iter().any(Option::is_none)
                || partials[i].times.iter().any(Option::is_none)
        })
        .collect();
    if open.is_empty() {
        return;
    }
    let given: Vec<Vec<bool>> = partials
        .iter()
        .map(|p| p.times.iter().map(Option::is_some).collect())
        .collect();
    for &i in &open {
        propagate(model, &mut partials[i]);
        schedule(&mut partials[i], &given[i], makespan);
    }
    loop {
        let establishers = establishers(partials);
        let mut changed = false;
        for &i in &open {
            if from_state(&mut partials[i], i, &establishers) {
                propagate(model, &mut partials[i]);
                schedule(&mut partials[i], &given[i], makespan);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    for &i in &open {
        let p = &mut partials[i];
        if p.values.iter().any(Option::is_none) && !search(model, p) {
            let free: Vec<String> = (0..p.values.len())
                .filter(|&v| p.values[v].is_none())
                .map(|v| format!("`{}`", p.chronicle.variables[v].name))
                .collect();
            findings.push(
                Failure::new(
                    FailureKind::Ungroundable,
                    p.subject.clone(),
                    format!(
                        "{}: no values of {} satisfy its template's constraints",
                        p.subject,
                        free.join(", ")
                    ),
                ),
                Some(Origin::Template(p.template)),
            );
            continue;
        }
        schedule(p, &given[i], makespan);
    }
}

fn known(p: &Partial<'_>, t: Term) -> Option<Value> {
    match t {
        Term::Var(v) => p.values[v.index()],
        Term::Value(x) => Some(x),
    }
}

/// Sets the values the constraints force; whether one was set.
fn propagate(model: &Model, p: &mut Partial<'_>) -> bool {
    let mut any = false;
    loop {
        let mut changed = false;
        for c in &p.chronicle.constraints {
            let forced: Option<(Term, Value)> = match c {
                Constraint::Eq(a, b) => match (known(p, *a), known(p, *b)) {
                    (Some(x), None) => Some((*b, x)),
                    (None, Some(y)) => Some((*a, y)),
                    _ => None,
                },
                Constraint::InSet { term, values } if values.len() == 1 => {
                    known(p, *term).is_none().then(|| (*term, values[0]))
                }
                Constraint::Table {
                    constant,
                    args,
                    value,
                } => {
                    let terms: Vec<Term> =
                        args.iter().chain(std::iter::once(value)).copied().collect();
                    let open: Vec<usize> = (0..terms.len())
                        .filter(|&k| known(p, terms[k]).is_none())
                        .collect();
                    match open.as_slice() {
                        [k] => {
                            let mut fits =
                                model.constant(*constant).rows().iter().filter_map(|row| {
                                    let cells: Vec<Value> = row
                                        .args
                                        .iter()
                                        .chain(std::iter::once(&row.value))
                                        .copied()
                                        .collect();
                                    (0..terms.len())
                                        .all(|j| j == *k || known(p, terms[j]) == Some(cells[j]))
                                        .then_some(cells[*k])
                                });
                            match (fits.next(), fits.next()) {
                                (Some(v), None) => Some((terms[*k], v)),
                                _ => None,
                            }
                        }
                        _ => None,
                    }
                }
                _ => None,
            };
            if let Some((Term::Var(v), x)) = forced {
                p.values[v.index()] = Some(x);
                changed = true;
            }
        }
        if !changed {
            return any;
        }
        any = true;
    }
}

/// A ground state variable.
type Key = (StateVarId, Vec<Value>);

/// When a value is available on a ground state variable: `(time, value,
/// instance, assertion index)`, from the end of a change or the start of an
/// a-priori persistence.
type Establishers = HashMap<Key, Vec<(i64, Value, usize, usize)>>;

fn establishers(partials: &[Partial<'_>]) -> Establishers {
    let mut out: Establishers = HashMap::new();
    for (i, p) in partials.iter().enumerate() {
        let supported = p.chronicle.supported.len();
        for (k, a) in p.chronicle.all_assertions().enumerate() {
            let a_priori = k < supported || !a.needs_support();
            let (time, value) = if a.is_change() {
                (a.end, a.end_value())
            } else if a_priori {
                (a.start, a.end_value())
            } else {
                continue;
            };
            let args: Option<Vec<Value>> =
                a.state_variable.args.iter().map(|&t| known(p, t)).collect();
            let (Some(args), Some(value), Some(t)) =
                (args, known(p, value), p.times[time.timepoint.index()])
            else {
                continue;
            };
            out.entry((a.state_variable.state_variable, args))
                .or_default()
                .push((t.saturating_add(time.offset), value, i, k));
        }
    }
    out
}

/// Binds the open variables that are the value a condition needs to the
/// state variable's value at that time; whether one was bound.
fn from_state(p: &mut Partial<'_>, me: usize, establishers: &Establishers) -> bool {
    let mut changed = false;
    let supported = p.chronicle.supported.len();
    for (j, a) in p.chronicle.assertions.iter().enumerate() {
        let Some(Term::Var(v)) = a.start_value() else {
            continue;
        };
        if p.values[v.index()].is_some() {
            continue;
        }
        let args: Option<Vec<Value>> = a.state_variable.args.iter().map(|&t| known(p, t)).collect();
        let (Some(args), Some(start)) = (args, p.times[a.start.timepoint.index()]) else {
            continue;
        };
        let at = start.saturating_add(a.start.offset);
        let latest = establishers
            .get(&(a.state_variable.state_variable, args))
            .into_iter()
            .flatten()
            .filter(|&&(t, _, i, k)| t <= at && (i, k) != (me, supported + j))
            .max_by_key(|&&(t, ..)| t);
        if let Some(&(_, value, ..)) = latest {
            p.values[v.index()] = Some(value);
            changed = true;
        }
    }
    changed
}

/// Gives the open variables the first values of their types that satisfy
/// the binding constraints; whether it found some.
fn search(model: &Model, p: &mut Partial<'_>) -> bool {
    let open: Vec<usize> = (0..p.values.len())
        .filter(|&v| p.values[v].is_none())
        .collect();
    let mut domains = Vec::with_capacity(open.len());
    for &v in &open {
        let ty = &p.chronicle.variables[v].value_type;
        if let ValueType::Integer {
            min: Some(lo),
            max: Some(hi),
        } = ty
            && hi.saturating_sub(*lo) > SEARCH_LIMIT as i64
        {
            return false;
        }
        match model.domain(ty) {
            Some(d) if !d.is_empty() => domains.push(d),
            _ => return false,
        }
    }
    let mut tried = 0;
    extend(model, p, &open, &domains, 0, &mut tried)
}

fn extend(
    model: &Model,
    p: &mut Partial<'_>,
    open: &[usize],
    domains: &[Vec<Value>],
    k: usize,
    tried: &mut usize,
) -> bool {
    if k == open.len() {
        return true;
    }
    for &value in &domains[k] {
        *tried += 1;
        if *tried > SEARCH_LIMIT {
            return false;
        }
        p.values[open[k]] = Some(value);
        if bindings_hold(model, p) && extend(model, p, open, domains, k + 1, tried) {
            return true;
        }
    }
    p.values[open[k]] = None;
    false
}

/// Whether every binding constraint whose terms all have values holds.
fn bindings_hold(model: &Model, p: &Partial<'_>) -> bool {
    p.chronicle.constraints.iter().all(|c| match c {
        Constraint::Eq(a, b) => match (known(p, *a), known(p, *b)) {
            (Some(x), Some(y)) => x == y,
            _ => true,
        },
        Constraint::Neq(a, b) => match (known(p, *a), known(p, *b)) {
            (Some(x), Some(y)) => x != y,
            _ => true,
        },
        Constraint::InSet { term, values } => known(p, *term).is_none_or(|x| values.contains(&x)),
        Constraint::Table {
            constant,
            args,
            value,
        } => {
            let args: Option<Vec<Value>> = args.iter().map(|&a| known(p, a)).collect();
            match (args, known(p, *value)) {
                (Some(args), Some(v)) => model.constant(*constant).value(&args) == Some(v),
                _ => true,
            }
        }
        Constraint::Temporal(_) | Constraint::Contingent(_) => true,
    })
}

/// Earliest times for the timepoints the plan does not give (`given`),
/// consistent with the constraints whose bounds are known; when those are
/// inconsistent, the start's time (the checks then report what fails).
fn schedule(p: &mut Partial<'_>, given: &[bool], makespan: i64) {
    let ch = p.chronicle;
    let n = ch.timepoints.len() + 1;
    let origin = 0;
    let node = |t: chronicle::TimepointId| t.index() + 1;
    // (u, v, w): t[v] − t[u] ≤ w.
    let mut edges: Vec<(usize, usize, i64)> = Vec::new();
    for (k, fixed) in given.iter().enumerate() {
        match (*fixed, p.times[k]) {
            (true, Some(c)) => {
                edges.push((origin, k + 1, c));
                edges.push((k + 1, origin, c.saturating_neg()));
            }
            _ => edges.push((k + 1, origin, 0)),
        }
    }
    let delay = |d: Delay| match d {
        Delay::Const(c) => Some(c),
        Delay::Var { var, plus } => match p.values[var.index()] {
            Some(Value::Int(i)) => i.checked_add(plus),
            _ => None,
        },
    };
    let mut between = |from: usize, to: usize, min: Option<i64>, max: Option<i64>| {
        if let Some(max) = max {
            edges.push((from, to, max));
        }
        if let Some(min) = min.and_then(i64::checked_neg) {
            edges.push((to, from, min));
        }
    };
    for c in &ch.constraints {
        match c {
            Constraint::Temporal(t) => between(
                node(t.from),
                node(t.to),
                t.min.and_then(delay),
                t.max.and_then(delay),
            ),
            Constraint::Contingent(l) => {
                between(node(l.from), node(l.to), delay(l.min), delay(l.max))
            }
            _ => {}
        }
    }
    for a in ch.all_assertions() {
        let gap = a
            .end
            .offset
            .saturating_sub(a.start.offset)
            .saturating_sub(i64::from(a.is_change()));
        edges.push((node(a.end.timepoint), node(a.start.timepoint), gap));
    }
    if p.template == Template::Problem {
        edges.push((node(ch.end), origin, makespan.saturating_neg()));
    }
    // Shortest distance from each node to the origin (Bellman–Ford on the
    // reversed edges): the earliest time of t is −dist(t → origin).
    const INF: i64 = i64::MAX;
    let mut dist = vec![INF; n];
    dist[origin] = 0;
    let mut consistent = false;
    for _ in 0..=n {
        let mut changed = false;
        for &(u, v, w) in &edges {
            if dist[v] != INF {
                let d = dist[v].saturating_add(w);
                if d < dist[u] {
                    dist[u] = d;
                    changed = true;
                }
            }
        }
        if !changed {
            consistent = true;
            break;
        }
    }
    let fallback = p.times[ch.start.index()].unwrap_or(0);
    for k in 0..ch.timepoints.len() {
        if !given[k] {
            p.times[k] = Some(if consistent && dist[k + 1] != INF {
                dist[k + 1].saturating_neg()
            } else {
                fallback
            });
        }
    }
}
