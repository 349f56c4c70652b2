//! The plan's STNU (a JSON plan's `stnu`): its dispatch schedule satisfies
//! every requirement and contingent link, agrees with the actions' times
//! (a timepoint `aID.NAME` is timepoint `NAME` of action `ID`), every
//! contingent duration of an action is one of its contingent links, and,
//! when it has contingent links, whether it is pseudo- and dynamically
//! controllable (stnu's Morris 2014 check: not the planner's RUL⁻).

use chronicle::{Duration, Model};
use stnu::{ContingentLink, Interval, Stn, Stnu, Timepoint};

use crate::findings::{Findings, Origin};
use crate::ground::{Ids, Instance, Lookup};
use crate::input::PlanStnu;
use crate::report::{ControllabilityReport, Failure, FailureKind, Subject};

/// What a plan's contingent durations must satisfy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Controllability {
    /// Nothing: controllability is only reported.
    None,
    /// No contingent duration is squeezed by the STNU's constraints.
    Pseudo,
    /// The STNU is dynamically controllable.
    #[default]
    Dynamic,
}

struct Network<'a, 'm> {
    stnu: &'a PlanStnu,
    instances: &'a [Instance<'m>],
    ids: &'a Ids,
}

impl Network<'_, '_> {
    /// What timepoint `k` belongs to, by its name, and the template
    /// timepoint name after the dot.
    fn owner(&self, k: usize) -> (Subject, Option<(usize, &str)>) {
        let name = self.stnu.timepoints[k].name.as_str();
        let problem = || {
            self.instances
                .iter()
                .position(|i| i.subject == Subject::Problem)
        };
        if let Some(rest) = name.strip_prefix("problem.") {
            return (Subject::Problem, problem().map(|p| (p, rest)));
        }
        if let Some((head, rest)) = name.split_once('.')
            && let Some(id) = head.strip_prefix('a').and_then(|d| d.parse::<usize>().ok())
        {
            return match self.ids.lookup(id) {
                Lookup::Instance(j) => (self.instances[j].subject.clone(), Some((j, rest))),
                Lookup::Ungrounded => (Subject::Plan, None),
                Lookup::Missing(s) => (s, None),
            };
        }
        (Subject::Plan, None)
    }

    fn name(&self, k: usize) -> &str {
        &self.stnu.timepoints[k].name
    }

    fn dispatch(&self, k: usize) -> i64 {
        self.stnu.timepoints[k].dispatch
    }

    /// The subject of a constraint from `from` to `to` and its other party.
    fn parties(&self, from: usize, to: usize) -> (Subject, Subject) {
        let (a, b) = (self.owner(from).0, self.owner(to).0);
        if b == Subject::Plan { (a, b) } else { (b, a) }
    }
}

fn interval_text(min: Option<i64>, max: Option<i64>) -> String {
    format!(
        "[{}, {}]",
        min.map_or("-∞".into(), |m| m.to_string()),
        max.map_or("∞".into(), |m| m.to_string())
    )
}

/// Checks the plan's STNU; returns the controllability report when it has
/// contingent links.
pub(crate) fn check(
    model: &Model,
    stnu: &PlanStnu,
    instances: &[Instance<'_>],
    ids: &Ids,
    required: Controllability,
    findings: &mut Findings,
) -> Option<ControllabilityReport> {
    let net = Network {
        stnu,
        instances,
        ids,
    };
    let n = stnu.timepoints.len();
    let malformed = |findings: &mut Findings, message: String| {
        findings.push(
            Failure::new(FailureKind::StnuMalformed, Subject::Plan, message),
            None,
        );
    };
    if n == 0 {
        malformed(
            findings,
            "the plan's STNU has no timepoint, not even the origin".into(),
        );
        return None;
    }
    if net.dispatch(0) != 0 {
        findings.push(
            Failure::new(
                FailureKind::StnuViolated,
                Subject::Plan,
                format!(
                    "the STNU's origin `{}` is dispatched at {}",
                    net.name(0),
                    net.dispatch(0)
                ),
            )
            .time(net.dispatch(0))
            .expected("0")
            .found(net.dispatch(0).to_string()),
            None,
        );
    }
    for k in 0..n {
        agreement(&net, k, findings);
    }
    let mut network = Stnu::new();
    for k in 0..n {
        // Plan names need not be unique; the check needs none.
        if network.add_timepoint(format!("t{k}")).is_err() {
            return None;
        }
    }
    let _ = network.set_origin(Timepoint::new(0));
    for (r, req) in stnu.requirements.iter().enumerate() {
        if req.from >= n || req.to >= n {
            malformed(
                findings,
                format!(
                    "requirement {} names a timepoint the STNU does not have",
                    r + 1
                ),
            );
            continue;
        }
        let d = net.dispatch(req.to).saturating_sub(net.dispatch(req.from));
        if req.min.is_some_and(|m| d < m) || req.max.is_some_and(|m| d > m) {
            let (subject, other) = net.parties(req.from, req.to);
            let constraint = format!(
                "{} − {} ∈ {}",
                net.name(req.to),
                net.name(req.from),
                interval_text(req.min, req.max)
            );
            findings.push(
                Failure::new(
                    FailureKind::StnuViolated,
                    subject.clone(),
                    format!(
                        "{subject}: the dispatch violates the STNU's requirement `{constraint}`"
                    ),
                )
                .related(other)
                .element(constraint.clone())
                .time(net.dispatch(req.to))
                .expected(constraint)
                .found(format!(
                    "{} − {} = {d}",
                    net.name(req.to),
                    net.name(req.from)
                )),
                None,
            );
        }
        if req.min.is_none() && req.max.is_none() {
            continue;
        }
        let interval = Interval {
            lo: req.min,
            hi: req.max,
        };
        if let Err(e) =
            network.add_requirement(Timepoint::new(req.from), Timepoint::new(req.to), interval)
        {
            malformed(findings, format!("requirement {}: {e}", r + 1));
        }
    }
    let mut links = Vec::new();
    for (c, link) in stnu.contingent_links.iter().enumerate() {
        if link.from >= n || link.to >= n {
            malformed(
                findings,
                format!(
                    "contingent link {} names a timepoint the STNU does not have",
                    c + 1
                ),
            );
            continue;
        }
        let d = net
            .dispatch(link.to)
            .saturating_sub(net.dispatch(link.from));
        if d < link.min || d > link.max {
            let (subject, other) = net.parties(link.from, link.to);
            let constraint = format!(
                "{} ∈ {} + [{}, {}]",
                net.name(link.to),
                net.name(link.from),
                link.min,
                link.max
            );
            findings.push(
                Failure::new(
                    FailureKind::StnuViolated,
                    subject.clone(),
                    format!(
                        "{subject}: the dispatch violates the STNU's contingent link `{constraint}`"
                    ),
                )
                .related(other)
                .element(constraint.clone())
                .time(net.dispatch(link.to))
                .expected(constraint)
                .found(format!(
                    "{} − {} = {d}",
                    net.name(link.to),
                    net.name(link.from)
                )),
                None,
            );
        }
        let added = network.add_contingent(ContingentLink {
            activation: Timepoint::new(link.from),
            lower: link.min,
            upper: link.max,
            contingent: Timepoint::new(link.to),
        });
        match added {
            Ok(_) => links.push(*link),
            Err(e) => malformed(findings, format!("contingent link {}: {e}", c + 1)),
        }
    }
    contingent_durations(model, &net, findings);
    if links.is_empty() {
        return None;
    }
    let pseudo = pseudo_controllable(&network);
    let verdict = stnu::morris2014(&network);
    let report = ControllabilityReport {
        contingent_links: links.len(),
        pseudo_controllable: pseudo,
        dynamically_controllable: verdict.is_controllable(),
    };
    if required == Controllability::Dynamic && !report.dynamically_controllable {
        let mut f = Failure::new(
            FailureKind::NotControllable,
            Subject::Plan,
            "the plan's STNU is not dynamically controllable: some durations nature may choose make it fail",
        )
        .expected("dynamically controllable")
        .found("not dynamically controllable");
        if let Some(conflict) = verdict.conflict() {
            for &c in &conflict.contingents {
                let link = network.contingent(c);
                f = f.related(net.owner(link.contingent.index()).0);
            }
        }
        findings.push(f, None);
    }
    if required != Controllability::None && !report.pseudo_controllable {
        findings.push(
            Failure::new(
                FailureKind::NotPseudoControllable,
                Subject::Plan,
                "the plan's STNU squeezes a contingent duration",
            )
            .expected("every contingent duration's full range allowed")
            .found("a narrower range"),
            None,
        );
    }
    Some(report)
}

/// The dispatch of STNU timepoint `k` is the time of the instance timepoint it names.
fn agreement(net: &Network<'_, '_>, k: usize, findings: &mut Findings) {
    let (subject, Some((j, tp))) = net.owner(k) else {
        if let (s @ Subject::Action { name: None, .. }, _) = net.owner(k) {
            findings.push(
                Failure::new(
                    FailureKind::InconsistentPlan,
                    s.clone(),
                    format!("the STNU's timepoint `{}` belongs to {s}", net.name(k)),
                ),
                None,
            );
        }
        return;
    };
    let inst = &net.instances[j];
    let times: Vec<i64> = inst
        .chronicle
        .timepoints
        .iter()
        .enumerate()
        .filter(|(_, t)| t.name == tp)
        .map(|(i, _)| inst.times[i])
        .collect();
    let dispatch = net.dispatch(k);
    if times.contains(&dispatch) {
        return;
    }
    let expected = match times.first() {
        Some(t) => t.to_string(),
        None => format!("a timepoint `{tp}` of its template"),
    };
    findings.push(
        Failure::new(
            FailureKind::InconsistentPlan,
            subject.clone(),
            format!(
                "{subject}: the STNU dispatches `{}` at {dispatch}, its instance says otherwise",
                net.name(k)
            ),
        )
        .time(dispatch)
        .expected(expected)
        .found(dispatch.to_string()),
        Some(Origin::Template(inst.template)),
    );
}

/// Every action with a contingent duration has it as a contingent link.
fn contingent_durations(model: &Model, net: &Network<'_, '_>, findings: &mut Findings) {
    for inst in net.instances {
        let Some(a) = inst.action else { continue };
        let Duration::Contingent { min, max } = model.action(a).duration else {
            continue;
        };
        let (Some(lo), Some(hi)) = (inst.delay(min), inst.delay(max)) else {
            continue;
        };
        let found = net.stnu.contingent_links.iter().any(|l| {
            l.from < net.stnu.timepoints.len()
                && l.to < net.stnu.timepoints.len()
                && net.dispatch(l.from) == inst.start()
                && net.dispatch(l.to) == inst.end()
                && (l.min, l.max) == (lo, hi)
        });
        if !found {
            findings.push(
                Failure::new(
                    FailureKind::ContingentLinkMissing,
                    inst.subject.clone(),
                    format!(
                        "{}: its contingent duration [{lo}, {hi}] is no contingent link of the plan's STNU",
                        inst.subject
                    ),
                )
                .time(inst.start())
                .expected(format!("a contingent link start → end of [{lo}, {hi}]"))
                .found("none"),
                Some(Origin::Duration(inst.template)),
            );
        }
    }
}

/// Whether the network, its contingent links read as requirements, allows
/// every duration of every contingent link (no link is squeezed): its STN
/// is consistent and the implied interval of each link contains the link's.
fn pseudo_controllable(network: &Stnu) -> bool {
    let mut stn = Stn::new();
    while stn.num_timepoints() < network.num_timepoints() {
        stn.add_timepoint();
    }
    let origin = stn.origin();
    let after_origin =
        (1..network.num_timepoints()).map(|k| (origin, Timepoint::new(k), Interval::at_least(0)));
    let requirements = network
        .requirements()
        .iter()
        .map(|r| (r.source, r.target, r.interval));
    let links = network
        .contingents()
        .iter()
        .map(|l| (l.activation, l.contingent, Interval::new(l.lower, l.upper)));
    for (from, to, interval) in after_origin.chain(requirements).chain(links) {
        if stn.add_constraint(from, to, interval).is_err() {
            return false;
        }
    }
    network.contingents().iter().all(|l| {
        let implied = stn.interval(l.activation, l.contingent);
        implied.lo.is_none_or(|lo| lo <= l.lower) && implied.hi.is_none_or(|hi| hi >= l.upper)
    })
}
