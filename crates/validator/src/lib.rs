//! `validator`: re-checks a plan against the chronicle model alone, sharing
//! only the parser and the chronicle model with the planner, never its search
//! state (VAL's role for PDDL).
//!
//! - [`PlanInput`] reads anml-plan's JSON plan (`docs/plan-format.md`, with
//!   its own serde types) or IPC text (`start: (name args) [duration]`).
//! - [`validate`] grounds every action (and φ0) as an instance of its template
//!   chronicle and checks, as `docs/validator.md` details: every action is an
//!   instance of a template with well-typed arguments satisfying its
//!   constraints; every task of φ0 (and of every method instance) is refined
//!   through actions and methods whose constraints hold; the dispatch times
//!   satisfy every temporal constraint and duration within φ0's horizon;
//!   every condition and goal is supported by an effect or the initial state
//!   and no state variable has two values at once; `motivated` actions refine
//!   a task; the plan's causal links are true; its STNU agrees with its
//!   actions, its dispatch satisfies it and (with contingent links) whether it
//!   is dynamically controllable.
//! - The answer is a [`Report`]: each [`Failure`] names the action or
//!   assertion at fault ([`Subject`]), the time, the value expected and the
//!   value found, and a source span when a [`SourceMap`] of the model's
//!   syntax trees is given.
//!
//! What it must not depend on: the planner (its plans are read as data), the
//! CLI. It does no I/O, prints nothing, reads no environment variable and
//! never panics on any plan or model.

mod findings;
mod ground;
mod hierarchy;
mod infer;
mod input;
mod instances;
mod network;
mod report;
mod source;
mod timeline;

pub use input::{
    CausalLink, DurationData, FORMAT_VERSION, InputError, InstanceData, PlanAction, PlanFormat,
    PlanInput, PlanStnu, PlanValue, Refinement, StnuContingentLink, StnuRequirement, StnuTimepoint,
    TaskNode,
};
pub use network::Controllability;
pub use report::{ControllabilityReport, Failure, FailureKind, Report, Subject};
pub use source::SourceMap;

use chronicle::Model;

use findings::Findings;
use ground::{Ids, Instance, Partial, Template};

/// How to validate.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options<'a> {
    /// What contingent durations must satisfy (default: dynamic controllability).
    pub controllability: Controllability,
    /// The model's source, to give failures their spans.
    pub sources: Option<&'a SourceMap>,
}

/// The largest time (in absolute value) a plan may hold: the STNU's bound on
/// finite weights, so that no difference of two times overflows.
pub const MAX_TIME: i64 = stnu::MAX_WEIGHT;

/// Every time of the plan is within ±[`MAX_TIME`].
fn check_times(plan: &PlanInput) -> Result<(), InputError> {
    let mut times: Vec<i64> = Vec::new();
    for a in &plan.actions {
        times.extend([a.start, a.end]);
        if let Some(i) = &a.instance {
            times.extend(&i.timepoints);
        }
        if let Some(d) = a.duration {
            times.push(d.min);
            times.extend(d.max);
        }
    }
    if let Some(p) = &plan.problem {
        times.extend(&p.timepoints);
    }
    for l in &plan.causal_links {
        times.extend([l.from, l.to]);
    }
    if let Some(s) = &plan.stnu {
        times.extend(s.timepoints.iter().map(|t| t.dispatch));
        for r in &s.requirements {
            times.extend(r.min.into_iter().chain(r.max));
        }
        times.extend(s.contingent_links.iter().flat_map(|l| [l.min, l.max]));
    }
    match times
        .into_iter()
        .find(|t| !(-MAX_TIME..=MAX_TIME).contains(t))
    {
        Some(t) => Err(InputError::new(format!(
            "the time {t} is out of range: plans hold times within ±{MAX_TIME}"
        ))),
        None => Ok(()),
    }
}

/// Whether a plan needs a hierarchy to be checked: φ0 has tasks, or the
/// model has methods, actions with subtasks or `motivated` actions (which a
/// plan may use without φ0 having tasks).
fn hierarchical(model: &Model) -> bool {
    !model.problem().tasks.is_empty()
        || !model.methods().is_empty()
        || model
            .actions()
            .iter()
            .any(|a| a.motivated || !a.chronicle.tasks.is_empty())
}

/// Validates `plan` against `model`. An IPC text plan (which has no
/// hierarchy) for a hierarchical problem, or a time beyond ±[`MAX_TIME`], is
/// an [`InputError`]; everything else is judged and reported.
pub fn validate(
    model: &Model,
    plan: &PlanInput,
    options: &Options<'_>,
) -> Result<Report, InputError> {
    if plan.format == PlanFormat::Ipc && hierarchical(model) {
        return Err(InputError::new(
            "an IPC text plan says nothing of tasks and methods, and this problem is hierarchical \
             (φ0 has tasks, or the model has methods, actions with subtasks or motivated \
             actions): validate its JSON plan instead",
        ));
    }
    check_times(plan)?;
    let mut findings = Findings::default();
    let mut notes = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for a in &plan.actions {
        if !seen.insert(a.id) {
            findings.push(
                Failure::new(
                    FailureKind::InconsistentPlan,
                    Subject::Action {
                        id: a.id,
                        name: Some(a.name.clone()),
                    },
                    format!("two actions have the id {}", a.id),
                ),
                None,
            );
        }
    }
    let mut partials: Vec<Partial<'_>> = ground::partials(model, plan, &mut findings);
    let inferred = partials
        .iter()
        .any(|p| p.values.iter().any(Option::is_none) || p.times.iter().any(Option::is_none));
    let makespan = plan.actions.iter().map(|a| a.end).max().unwrap_or(0);
    infer::complete(model, &mut partials, makespan, &mut findings);
    if inferred {
        notes.push(
            "the plan does not give every value and time of its instances (as in IPC text): \
             the others were inferred (docs/validator.md)"
                .to_string(),
        );
    }
    let instances: Vec<Instance<'_>> = partials.into_iter().filter_map(Partial::ground).collect();
    let ids = Ids::new(plan, &instances);
    let refinements = hierarchy::check(model, plan, &instances, &ids, &mut findings);
    let shared = refinements.shared(&instances);
    let horizon = instances
        .iter()
        .find(|i| i.template == Template::Problem)
        .map(Instance::end);
    for i in 0..instances.len() {
        instances::check(model, &instances, i, horizon, &shared, &mut findings);
    }
    timeline::check(model, &instances, &plan.causal_links, &ids, &mut findings);
    let controllability = match &plan.stnu {
        Some(stnu) => network::check(
            model,
            stnu,
            &instances,
            &ids,
            options.controllability,
            &mut findings,
        ),
        None => {
            let contingent = instances.iter().any(|i| {
                i.action.is_some_and(|a| {
                    matches!(
                        model.action(a).duration,
                        chronicle::Duration::Contingent { .. }
                    )
                })
            });
            notes.push(if contingent {
                "the plan has no STNU: its contingent durations were checked at their dispatch \
                 only, not for controllability"
                    .to_string()
            } else {
                "the plan has no STNU: the dispatch was checked against the model's constraints \
                 only"
                    .to_string()
            });
            None
        }
    };
    Ok(Report {
        format: plan.format,
        actions: plan.actions.len(),
        failures: findings.finish(model, options.sources),
        controllability,
        notes,
    })
}
