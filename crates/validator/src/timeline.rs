//! The timelines of the ground plan: every assertion of every instance (and
//! of φ0) on its ground state variable.
//!
//! - No state variable has two values at once: two assertions conflict when
//!   they share an instant where one is changing or their values differ (the
//!   semantics of `chronicle::assertion`: a change `[s, e] x:(a, b)` has `a`
//!   at `s`, no value over `(s, e)`, `b` at `e`). A change ending where a
//!   condition starts with another value is reported once, as the
//!   condition's missing support.
//! - Every condition (an assertion to support: a persistence, or a change
//!   with a prior value, that is not a priori) and every goal of φ0 finds its
//!   value at its start: the latest establisher at or before it (the end of
//!   a change, or the start of an a-priori persistence such as an exogenous
//!   event) gives that value. With no conflict, nothing clobbers it later.
//! - Every causal link the plan claims is true: the supporter makes that
//!   value available at `from`, the supported needs it at `to`, `from ≤ to`.

use std::collections::HashMap;

use chronicle::{AssertionKind, Model, Printer, StateVarId, Value};

use crate::findings::{Findings, Origin};
use crate::ground::{Ids, Instance, Lookup, call_text, value_text};
use crate::input::CausalLink;
use crate::report::{Failure, FailureKind, Subject};

/// A ground state variable.
type Key = (StateVarId, Vec<Value>);

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Persistence(Value),
    Change(Option<Value>, Value),
}

/// A ground assertion.
struct Ground {
    /// The instance it belongs to.
    owner: usize,
    /// Its index in the owner's `all_assertions()`.
    index: usize,
    key: Key,
    start: i64,
    end: i64,
    kind: Kind,
    /// Needs a causal support.
    condition: bool,
    /// A priori supported (S_T, or an assignment): may establish a value.
    a_priori: bool,
}

impl Ground {
    /// When and which value it makes available, if it establishes one.
    fn establishes(&self) -> Option<(i64, Value)> {
        match self.kind {
            Kind::Change(_, to) => Some((self.end, to)),
            Kind::Persistence(v) if self.a_priori => Some((self.start, v)),
            Kind::Persistence(_) => None,
        }
    }

    /// The value it needs at its start, if it is a condition.
    fn needs(&self) -> Option<Value> {
        if !self.condition {
            return None;
        }
        match self.kind {
            Kind::Persistence(v) | Kind::Change(Some(v), _) => Some(v),
            Kind::Change(None, _) => None,
        }
    }

    /// `(lo, hi, open, value)` pieces: `value` is `None` while changing.
    fn pieces(&self) -> Vec<(i64, i64, bool, Option<Value>)> {
        match self.kind {
            Kind::Persistence(v) => vec![(self.start, self.end, false, Some(v))],
            Kind::Change(from, to) => {
                let mut p = Vec::with_capacity(3);
                if let Some(f) = from {
                    p.push((self.start, self.start, false, Some(f)));
                }
                p.push((self.start, self.end, true, None));
                p.push((self.end, self.end, false, Some(to)));
                p
            }
        }
    }
}

/// Whether `x` is a change ending where condition `c` starts: the value it
/// gives there is judged by the support of `c` (reported as unsupported
/// when it differs), not as a conflict.
fn hands_over(x: &Ground, c: &Ground) -> bool {
    c.condition && matches!(x.kind, Kind::Change(..)) && x.end == c.start
}

/// The first instant at which `a` and `b` conflict, with what each says then.
fn conflict(a: &Ground, b: &Ground) -> Option<(i64, Option<Value>, Option<Value>)> {
    let pieces = |x: &Ground, y: &Ground| {
        let mut p = x.pieces();
        if hands_over(x, y) {
            p.pop();
        }
        p
    };
    let mut first: Option<(i64, Option<Value>, Option<Value>)> = None;
    for (l1, h1, o1, v1) in pieces(a, b) {
        for (l2, h2, o2, v2) in pieces(b, a) {
            let meet = if o1 || o2 {
                l1 < h2 && l2 < h1
            } else {
                l1 <= h2 && l2 <= h1
            };
            if meet && (v1.is_none() || v2.is_none() || v1 != v2) {
                let at = l1.max(l2);
                if first.is_none_or(|(t, ..)| at < t) {
                    first = Some((at, v1, v2));
                }
            }
        }
    }
    first
}

struct Timelines<'a, 'm> {
    model: &'m Model,
    instances: &'a [Instance<'m>],
    all: Vec<Ground>,
    by_key: HashMap<Key, Vec<usize>>,
    /// Per instance, its ground assertions.
    by_owner: Vec<Vec<usize>>,
}

impl Timelines<'_, '_> {
    fn sv_text(&self, key: &Key) -> String {
        call_text(self.model, &self.model.state_variable(key.0).name, &key.1)
    }

    fn text(&self, g: &Ground) -> String {
        let interval = if g.start == g.end {
            format!("[{}]", g.start)
        } else {
            format!("[{}, {}]", g.start, g.end)
        };
        let v = |x: Value| value_text(self.model, x);
        let what = match g.kind {
            Kind::Persistence(x) => format!(" = {}", v(x)),
            Kind::Change(Some(a), b) => format!(":({}, {})", v(a), v(b)),
            Kind::Change(None, b) => format!(" := {}", v(b)),
        };
        format!("{interval} {}{what}", self.sv_text(&g.key))
    }

    fn written(&self, g: &Ground) -> String {
        let inst = &self.instances[g.owner];
        let a = inst
            .chronicle
            .all_assertions()
            .nth(g.index)
            .expect("the index is of one of the owner's assertions");
        Printer::new(self.model, inst.chronicle).assertion(a)
    }

    fn subject(&self, g: &Ground) -> &Subject {
        &self.instances[g.owner].subject
    }

    fn origin(&self, g: &Ground) -> Option<Origin> {
        Some(Origin::Assertion(self.instances[g.owner].template, g.index))
    }
}

/// `= v`, or `changing`.
fn claim_text(model: &Model, v: Option<Value>) -> String {
    match v {
        Some(x) => format!("= {}", value_text(model, x)),
        None => "changing".into(),
    }
}

/// Checks conflicts, supports and the plan's causal links.
pub(crate) fn check(
    model: &Model,
    instances: &[Instance<'_>],
    links: &[CausalLink],
    ids: &Ids,
    findings: &mut Findings,
) {
    let mut all = Vec::new();
    for (owner, inst) in instances.iter().enumerate() {
        let supported = inst.chronicle.supported.len();
        for (index, a) in inst.chronicle.all_assertions().enumerate() {
            let a_priori = index < supported || !a.needs_support();
            let kind = match &a.kind {
                AssertionKind::Persistence { value } => Kind::Persistence(inst.term(*value)),
                AssertionKind::Change { from, to } => {
                    Kind::Change(from.map(|f| inst.term(f)), inst.term(*to))
                }
            };
            all.push(Ground {
                owner,
                index,
                key: (
                    a.state_variable.state_variable,
                    a.state_variable
                        .args
                        .iter()
                        .map(|&t| inst.term(t))
                        .collect(),
                ),
                start: inst.time(a.start),
                end: inst.time(a.end),
                kind,
                condition: !a_priori,
                a_priori,
            });
        }
    }
    let mut by_key: HashMap<Key, Vec<usize>> = HashMap::new();
    for (g, ground) in all.iter().enumerate() {
        by_key.entry(ground.key.clone()).or_default().push(g);
    }
    for list in by_key.values_mut() {
        list.sort_by_key(|&g| (all[g].start, all[g].end, g));
    }
    let mut by_owner = vec![Vec::new(); instances.len()];
    for (g, ground) in all.iter().enumerate() {
        by_owner[ground.owner].push(g);
    }
    let t = Timelines {
        model,
        instances,
        all,
        by_key,
        by_owner,
    };
    conflicts(&t, findings);
    supports(&t, findings);
    causal_links(&t, links, ids, findings);
}

fn conflicts(t: &Timelines<'_, '_>, findings: &mut Findings) {
    let mut keys: Vec<&Key> = t.by_key.keys().collect();
    keys.sort();
    for key in keys {
        let list = &t.by_key[key];
        for (n, &x) in list.iter().enumerate() {
            let a = &t.all[x];
            for &y in &list[n + 1..] {
                let b = &t.all[y];
                if b.start > a.end {
                    break;
                }
                let Some((at, va, vb)) = conflict(a, b) else {
                    continue;
                };
                // The change is at fault, unless both are (or neither is):
                // then the later one, preferring an action to φ0.
                let problem = |g: &Ground| *t.subject(g) == Subject::Problem;
                let a_first = match (
                    matches!(a.kind, Kind::Change(..)),
                    matches!(b.kind, Kind::Change(..)),
                ) {
                    (true, false) => !problem(a),
                    (false, true) => problem(b),
                    _ => problem(b),
                };
                let (fault, other, vf, vo) = if a_first {
                    (a, b, va, vb)
                } else {
                    (b, a, vb, va)
                };
                let sv = t.sv_text(key);
                findings.push(
                    Failure::new(
                        FailureKind::Conflict,
                        t.subject(fault).clone(),
                        format!(
                            "{}: `{}` and `{}` of {} give `{sv}` two values at once",
                            t.subject(fault),
                            t.text(fault),
                            t.text(other),
                            t.subject(other)
                        ),
                    )
                    .related(t.subject(other).clone())
                    .element(t.written(fault))
                    .ground(t.text(fault))
                    .time(at)
                    .expected(format!("one value of {sv} at a time"))
                    .found(format!(
                        "{sv} {} for {}, {} for {}",
                        claim_text(t.model, vo),
                        t.subject(other),
                        claim_text(t.model, vf),
                        t.subject(fault)
                    )),
                    t.origin(fault),
                );
            }
        }
    }
}

fn supports(t: &Timelines<'_, '_>, findings: &mut Findings) {
    for (c, cond) in t.all.iter().enumerate() {
        let Some(needed) = cond.needs() else {
            continue;
        };
        let list = &t.by_key[&cond.key];
        let mut best: Option<(i64, Value, usize)> = None;
        for &g in list {
            if g == c {
                continue;
            }
            let Some((time, value)) = t.all[g].establishes() else {
                continue;
            };
            let better = match best {
                None => true,
                Some((bt, bv, _)) => time > bt || (time == bt && bv != needed && value == needed),
            };
            if time <= cond.start && better {
                best = Some((time, value, g));
            }
        }
        let sv = t.sv_text(&cond.key);
        let (mut found, mut related) = match best {
            Some((_, value, _)) if value == needed => continue,
            Some((time, value, g)) => (
                format!(
                    "{sv} = {}, set at {time} by {}",
                    value_text(t.model, value),
                    t.subject(&t.all[g])
                ),
                vec![t.subject(&t.all[g]).clone()],
            ),
            None => (
                format!("no value of {sv} set at or before {}", cond.start),
                Vec::new(),
            ),
        };
        // The first establisher of the needed value after the condition:
        // a support that comes too late.
        let late = list
            .iter()
            .filter_map(|&g| t.all[g].establishes().map(|(time, v)| (time, v, g)))
            .filter(|&(time, v, _)| time > cond.start && v == needed)
            .min_by_key(|&(time, ..)| time);
        if let Some((time, _, g)) = late {
            found += &format!("; {} sets it only at {time}", t.subject(&t.all[g]));
            related.push(t.subject(&t.all[g]).clone());
        }
        let what = if *t.subject(cond) == Subject::Problem {
            "goal"
        } else {
            "condition"
        };
        let mut f = Failure::new(
            FailureKind::Unsupported,
            t.subject(cond).clone(),
            format!(
                "{}: its {what} `{}` is not supported",
                t.subject(cond),
                t.text(cond)
            ),
        )
        .element(t.written(cond))
        .ground(t.text(cond))
        .time(cond.start)
        .expected(format!("{sv} = {}", value_text(t.model, needed)))
        .found(found);
        for r in related {
            f = f.related(r);
        }
        findings.push(f, t.origin(cond));
    }
}

fn causal_links(t: &Timelines<'_, '_>, links: &[CausalLink], ids: &Ids, findings: &mut Findings) {
    let problem = t
        .instances
        .iter()
        .position(|i| i.subject == Subject::Problem);
    for (n, link) in links.iter().enumerate() {
        let what = format!(
            "causal link {} ({} = {}, {} → {})",
            n + 1,
            link.state_variable,
            link.value,
            link.from,
            link.to
        );
        // `Err(None)`: an instance that could not be grounded (reported).
        let resolve = |id: Option<usize>| match id {
            None => problem.ok_or(None),
            Some(id) => match ids.lookup(id) {
                Lookup::Instance(i) => Ok(i),
                Lookup::Ungrounded => Err(None),
                Lookup::Missing(s) => Err(Some(s)),
            },
        };
        let (supporter, supported) = match (resolve(link.supporter), resolve(link.supported)) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => {
                for (role, missing) in [("supporter", a), ("supported", b)] {
                    if let Err(Some(subject)) = missing {
                        findings.push(
                            Failure::new(
                                FailureKind::CausalLink,
                                subject.clone(),
                                format!("{what}: its {role}, {subject}, has no instance"),
                            ),
                            None,
                        );
                    }
                }
                continue;
            }
        };
        // Plans write a state variable without arguments as `name()`.
        let sv = link
            .state_variable
            .strip_suffix("()")
            .unwrap_or(&link.state_variable);
        let of = |owner: usize| {
            t.by_owner[owner]
                .iter()
                .map(|&g| &t.all[g])
                .filter(|g| t.sv_text(&g.key) == sv)
        };
        let value_is = |v: Value| value_text(t.model, v) == link.value.to_string();
        let gives = of(supporter).any(|g| {
            g.establishes()
                .is_some_and(|(time, v)| time == link.from && value_is(v))
        });
        let needs = of(supported).any(|g| g.start == link.to && g.needs().is_some_and(value_is));
        let subject = |i: usize| t.instances[i].subject.clone();
        if !gives {
            findings.push(
                Failure::new(
                    FailureKind::CausalLink,
                    subject(supporter),
                    format!(
                        "{what}: {} does not make `{} = {}` available at {}",
                        subject(supporter),
                        link.state_variable,
                        link.value,
                        link.from
                    ),
                )
                .related(subject(supported))
                .time(link.from),
                None,
            );
        }
        if !needs {
            findings.push(
                Failure::new(
                    FailureKind::CausalLink,
                    subject(supported),
                    format!(
                        "{what}: {} has no condition `{} = {}` at {}",
                        subject(supported),
                        link.state_variable,
                        link.value,
                        link.to
                    ),
                )
                .related(subject(supporter))
                .time(link.to),
                None,
            );
        }
        if link.from > link.to {
            findings.push(
                Failure::new(
                    FailureKind::CausalLink,
                    subject(supported),
                    format!("{what}: the value is available only after it is needed"),
                )
                .related(subject(supporter))
                .time(link.to)
                .expected(format!("available by {}", link.to))
                .found(format!("available from {}", link.from)),
                None,
            );
        }
    }
}
