//! Each ground instance on its own: values of the right types, every
//! constraint of its template, its action's duration, non-empty assertion
//! intervals, every timepoint at or after time 0 and every timepoint of an
//! action at or before φ0's end.

use std::collections::HashMap;

use chronicle::{Constraint, Delay, Duration, Model, Printer, TimepointId, Value};

use crate::findings::{Findings, Origin};
use crate::ground::{Instance, value_text};
use crate::report::{Failure, FailureKind, Subject};

/// Who else a timepoint of an instance belongs to: the action refining the
/// task whose start or end it is.
pub(crate) type SharedTimepoints = HashMap<(usize, TimepointId), Subject>;

/// Checks instance `i`; `horizon` is φ0's end, when φ0 is ground.
pub(crate) fn check(
    model: &Model,
    instances: &[Instance<'_>],
    i: usize,
    horizon: Option<i64>,
    shared: &SharedTimepoints,
    findings: &mut Findings,
) {
    let inst = &instances[i];
    let ch = inst.chronicle;
    let printer = Printer::new(model, ch);
    let subject = &inst.subject;
    for (v, var) in ch.variables.iter().enumerate() {
        let value = inst.values[v];
        if !model.has_type(value, &var.value_type) {
            findings.push(
                Failure::new(
                    FailureKind::WrongType,
                    subject.clone(),
                    format!(
                        "{subject}: `{}` is {}, not a value of `{}`",
                        var.name,
                        value_text(model, value),
                        printer.value_type(&var.value_type)
                    ),
                )
                .element(var.name.clone())
                .expected(printer.value_type(&var.value_type))
                .found(value_text(model, value)),
                Some(Origin::Template(inst.template)),
            );
        }
    }
    let related = |c: &Constraint| -> Vec<Subject> {
        c.timepoints()
            .into_iter()
            .filter_map(|t| shared.get(&(i, t)).cloned())
            .collect()
    };
    for (k, c) in ch.constraints.iter().enumerate() {
        if let Err((expected, found, time)) = holds(model, inst, c) {
            let mut f = Failure::new(
                FailureKind::Constraint,
                subject.clone(),
                format!(
                    "{subject}: constraint `{}` does not hold",
                    printer.constraint(c)
                ),
            )
            .element(printer.constraint(c))
            .expected(expected)
            .found(found);
            if let Some(t) = time {
                f = f.time(t);
            }
            for r in related(c) {
                f = f.related(r);
            }
            findings.push(f, Some(Origin::Constraint(inst.template, k)));
        }
    }
    if let Some(action) = inst.action {
        let (min, max) = match model.action(action).duration {
            Duration::Requirement { min, max } => (min, max),
            Duration::Contingent { min, max } => (min, Some(max)),
        };
        let lasts = inst.end().saturating_sub(inst.start());
        let bounds = (bound(inst, Some(min)), bound(inst, max));
        let fits = match &bounds {
            (Ok(lo), Ok(hi)) => lo.is_none_or(|l| lasts >= l) && hi.is_none_or(|h| lasts <= h),
            _ => false,
        };
        if !fits {
            let expected = match bounds {
                (Ok(lo), Ok(hi)) => interval_text(lo, hi),
                _ => "bounds whose variables hold integers".into(),
            };
            findings.push(
                Failure::new(
                    FailureKind::Duration,
                    subject.clone(),
                    format!("{subject}: it lasts {lasts}, outside its duration {expected}"),
                )
                .time(inst.end())
                .expected(expected)
                .found(lasts.to_string()),
                Some(Origin::Duration(inst.template)),
            );
        }
    }
    for (k, a) in ch.all_assertions().enumerate() {
        let (s, e) = (inst.time(a.start), inst.time(a.end));
        if s > e || (a.is_change() && s == e) {
            findings.push(
                Failure::new(
                    FailureKind::EmptyInterval,
                    subject.clone(),
                    format!(
                        "{subject}: `{}` is over [{s}, {e}], an empty interval",
                        printer.assertion(a)
                    ),
                )
                .element(printer.assertion(a))
                .time(s)
                .expected(if a.is_change() {
                    "start < end"
                } else {
                    "start ≤ end"
                })
                .found(format!("[{s}, {e}]")),
                Some(Origin::Assertion(inst.template, k)),
            );
        }
    }
    for (k, tp) in ch.timepoints.iter().enumerate() {
        let t = inst.times[k];
        // φ0's own timepoints (exogenous events) may lie after its end.
        let late = inst.action.is_some() && horizon.is_some_and(|h| t > h);
        if t < 0 || late {
            let window = match horizon {
                Some(h) => format!("[0, {h}]"),
                None => "[0, ∞)".into(),
            };
            findings.push(
                Failure::new(
                    FailureKind::Horizon,
                    subject.clone(),
                    format!(
                        "{subject}: `{}` is at {t}, {} φ0",
                        tp.name,
                        if late {
                            "after the end of"
                        } else {
                            "before the start of"
                        }
                    ),
                )
                .element(tp.name.clone())
                .time(t)
                .expected(window)
                .found(t.to_string()),
                Some(Origin::Template(inst.template)),
            );
        }
    }
}

fn bound(inst: &Instance<'_>, d: Option<Delay>) -> Result<Option<i64>, String> {
    match d {
        None => Ok(None),
        Some(d) => inst
            .delay(d)
            .map(Some)
            .ok_or_else(|| "a bound whose variable holds no integer".to_string()),
    }
}

fn interval_text(min: Option<i64>, max: Option<i64>) -> String {
    match (min, max) {
        (Some(lo), Some(hi)) => format!("[{lo}, {hi}]"),
        (Some(lo), None) => format!("[{lo}, ∞)"),
        (None, Some(hi)) => format!("(-∞, {hi}]"),
        (None, None) => "(-∞, ∞)".into(),
    }
}

/// Whether `c` holds in the instance; else `(expected, found, time)`.
pub(crate) fn holds(
    model: &Model,
    inst: &Instance<'_>,
    c: &Constraint,
) -> Result<(), (String, String, Option<i64>)> {
    let text = |v: Value| value_text(model, v);
    match c {
        Constraint::Temporal(t) => temporal(inst, t.from, t.to, t.min, t.max),
        Constraint::Contingent(l) => temporal(inst, l.from, l.to, Some(l.min), Some(l.max)),
        Constraint::Eq(a, b) => {
            let (x, y) = (inst.term(*a), inst.term(*b));
            if x == y {
                Ok(())
            } else {
                Err((
                    "equal values".into(),
                    format!("{} and {}", text(x), text(y)),
                    None,
                ))
            }
        }
        Constraint::Neq(a, b) => {
            let (x, y) = (inst.term(*a), inst.term(*b));
            if x != y {
                Ok(())
            } else {
                Err((
                    "two different values".into(),
                    format!("{} twice", text(x)),
                    None,
                ))
            }
        }
        Constraint::InSet { term, values } => {
            let x = inst.term(*term);
            if values.contains(&x) {
                Ok(())
            } else {
                let set: Vec<String> = values.iter().map(|&v| text(v)).collect();
                Err((format!("one of {{{}}}", set.join(", ")), text(x), None))
            }
        }
        Constraint::Table {
            constant,
            args,
            value,
        } => {
            let k = model.constant(*constant);
            let args: Vec<Value> = args.iter().map(|&a| inst.term(a)).collect();
            let want = inst.term(*value);
            let call = crate::ground::call_text(model, &k.name, &args);
            match k.value(&args) {
                Some(v) if v == want => Ok(()),
                Some(v) => Err((
                    format!("{call} = {}", text(want)),
                    format!("{call} = {}", text(v)),
                    None,
                )),
                None => Err((
                    format!("{call} = {}", text(want)),
                    format!("no value for {call}"),
                    None,
                )),
            }
        }
    }
}

fn temporal(
    inst: &Instance<'_>,
    from: TimepointId,
    to: TimepointId,
    min: Option<Delay>,
    max: Option<Delay>,
) -> Result<(), (String, String, Option<i64>)> {
    let names = |t: TimepointId| inst.chronicle.timepoint(t).name.clone();
    let d = inst.at(to).saturating_sub(inst.at(from));
    let diff = format!("{} − {}", names(to), names(from));
    let (lo, hi) = match (bound(inst, min), bound(inst, max)) {
        (Ok(lo), Ok(hi)) => (lo, hi),
        (Err(e), _) | (_, Err(e)) => return Err((format!("{diff} within its bounds"), e, None)),
    };
    if lo.is_some_and(|l| d < l) || hi.is_some_and(|h| d > h) {
        Err((
            format!("{diff} ∈ {}", interval_text(lo, hi)),
            format!(
                "{diff} = {d} ({} at {}, {} at {})",
                names(to),
                inst.at(to),
                names(from),
                inst.at(from)
            ),
            Some(inst.at(to)),
        ))
    } else {
        Ok(())
    }
}
