//! What the validator finds, as data: a [`Report`] with one [`Failure`] per
//! problem, each naming what is at fault ([`Subject`]), when, and the value
//! expected against the value found.

use std::fmt;

use anml_parser::{Diagnostic, Span};
use serde::Serialize;

use crate::input::PlanFormat;

/// What a failure is about.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Subject {
    /// An action of the plan, by id; `name` is `None` when the plan has no
    /// action of that id (a hierarchy node or causal link names a missing one).
    Action {
        /// The action's id in the plan.
        id: usize,
        /// Its template's name, when the plan has the action.
        name: Option<String>,
    },
    /// φ0: its initial state, goals, tasks and constraints.
    Problem,
    /// The plan as a whole (its STNU, its controllability).
    Plan,
}

impl fmt::Display for Subject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Subject::Action {
                id,
                name: Some(name),
            } => write!(f, "action {id} `{name}`"),
            Subject::Action { id, name: None } => write!(f, "action {id} (not in the plan)"),
            Subject::Problem => f.write_str("the problem"),
            Subject::Plan => f.write_str("the plan"),
        }
    }
}

/// The kinds of failure, each with a stable code (its JSON name).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// No action template has the action's name.
    UnknownAction,
    /// The instance names no method of its action, or an action with
    /// decompositions is given without one.
    UnknownMethod,
    /// A value that is no object of the model, or cannot be read as its type.
    UnknownValue,
    /// The instance does not give one value per variable and one time per
    /// timepoint of its template chronicle, or the arguments per parameter.
    MalformedInstance,
    /// The plan's data disagree with each other: reported arguments, times,
    /// duration or `primitive` against the instance, duplicate ids, hierarchy
    /// nodes against the template's tasks, STNU dispatch against action times.
    InconsistentPlan,
    /// No values of the template's local variables satisfy its constraints
    /// (when the validator grounds an action itself, as for IPC text).
    Ungroundable,
    /// A variable holds a value outside its type.
    WrongType,
    /// A constraint of the template (binding, membership, table, temporal)
    /// does not hold.
    Constraint,
    /// The action's duration is outside its bounds.
    Duration,
    /// An assertion's interval is empty (`start > end`, or `start ≥ end` for a change).
    EmptyInterval,
    /// A timepoint before time 0 or after the end of φ0.
    Horizon,
    /// A task is refined by no action.
    UnrefinedTask,
    /// The action said to refine a task does not fit it: another task, other
    /// arguments, another interval, another kind of refinement.
    Refinement,
    /// One action refines two tasks.
    RefinesTwice,
    /// A `motivated` action refines no task.
    Unmotivated,
    /// An action that φ0 lists is not in the plan.
    MissingProblemAction,
    /// A condition or goal does not have its value when it needs it.
    Unsupported,
    /// A state variable has two values at once, or a value while changing.
    Conflict,
    /// A causal link of the plan is false.
    CausalLink,
    /// The dispatch schedule violates a constraint of the plan's STNU.
    StnuViolated,
    /// The plan's STNU cannot be read (indices, bounds).
    StnuMalformed,
    /// A contingent duration of an action is not a contingent link of the STNU.
    ContingentLinkMissing,
    /// The plan's STNU squeezes a contingent duration.
    NotPseudoControllable,
    /// The plan's STNU is not dynamically controllable.
    NotControllable,
}

impl FailureKind {
    /// The stable code of the kind (`unsupported`, `conflict`, ...).
    pub fn code(self) -> &'static str {
        match self {
            FailureKind::UnknownAction => "unknown_action",
            FailureKind::UnknownMethod => "unknown_method",
            FailureKind::UnknownValue => "unknown_value",
            FailureKind::MalformedInstance => "malformed_instance",
            FailureKind::InconsistentPlan => "inconsistent_plan",
            FailureKind::Ungroundable => "ungroundable",
            FailureKind::WrongType => "wrong_type",
            FailureKind::Constraint => "constraint",
            FailureKind::Duration => "duration",
            FailureKind::EmptyInterval => "empty_interval",
            FailureKind::Horizon => "horizon",
            FailureKind::UnrefinedTask => "unrefined_task",
            FailureKind::Refinement => "refinement",
            FailureKind::RefinesTwice => "refines_twice",
            FailureKind::Unmotivated => "unmotivated",
            FailureKind::MissingProblemAction => "missing_problem_action",
            FailureKind::Unsupported => "unsupported",
            FailureKind::Conflict => "conflict",
            FailureKind::CausalLink => "causal_link",
            FailureKind::StnuViolated => "stnu_violated",
            FailureKind::StnuMalformed => "stnu_malformed",
            FailureKind::ContingentLinkMissing => "contingent_link_missing",
            FailureKind::NotPseudoControllable => "not_pseudo_controllable",
            FailureKind::NotControllable => "not_controllable",
        }
    }
}

/// One reason why the plan is invalid.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Failure {
    /// What kind of failure.
    pub kind: FailureKind,
    /// One sentence naming the subject and what is wrong.
    pub message: String,
    /// What is at fault.
    pub subject: Subject,
    /// Other parties: the action a conflict is with, the one that set the
    /// value found, the action refining a task, the actions whose timepoints
    /// a violated constraint relates.
    pub related: Vec<Subject>,
    /// The template element at fault as the model writes it
    /// (`[start, end] loc(r):(from, to)`, `from ≠ to`, `bring(r, c, p)`).
    pub element: Option<String>,
    /// The same element, ground (`[3, 5] loc(r1):(d1, w1)`).
    pub ground: Option<String>,
    /// When it goes wrong.
    pub time: Option<i64>,
    /// What should be.
    pub expected: Option<String>,
    /// What is.
    pub found: Option<String>,
    /// Where in the ANML source the element (or its template) is written,
    /// when the validator was given the source.
    #[serde(skip)]
    pub span: Option<Span>,
}

impl Failure {
    pub(crate) fn new(kind: FailureKind, subject: Subject, message: impl Into<String>) -> Failure {
        Failure {
            kind,
            message: message.into(),
            subject,
            related: Vec::new(),
            element: None,
            ground: None,
            time: None,
            expected: None,
            found: None,
            span: None,
        }
    }

    pub(crate) fn related(mut self, subject: Subject) -> Failure {
        if subject != self.subject && !self.related.contains(&subject) {
            self.related.push(subject);
        }
        self
    }

    pub(crate) fn element(mut self, element: impl Into<String>) -> Failure {
        self.element = Some(element.into());
        self
    }

    pub(crate) fn ground(mut self, ground: impl Into<String>) -> Failure {
        self.ground = Some(ground.into());
        self
    }

    pub(crate) fn time(mut self, time: i64) -> Failure {
        self.time = Some(time);
        self
    }

    pub(crate) fn expected(mut self, expected: impl Into<String>) -> Failure {
        self.expected = Some(expected.into());
        self
    }

    pub(crate) fn found(mut self, found: impl Into<String>) -> Failure {
        self.found = Some(found.into());
        self
    }

    /// Whether the failure names `subject`, as what is at fault or as a party.
    pub fn names(&self, subject: &Subject) -> bool {
        let same = |s: &Subject| match (s, subject) {
            (Subject::Action { id: a, .. }, Subject::Action { id: b, .. }) => a == b,
            _ => s == subject,
        };
        same(&self.subject) || self.related.iter().any(same)
    }

    /// The details as one line: `at 12: expected loc(r1) = w1, found loc(r1) =
    /// w3; with action 2 `navigate`` (the related subjects not named already).
    pub fn details(&self) -> String {
        let mut out = match self.time {
            Some(t) => format!("at {t}: "),
            None => String::new(),
        };
        match (&self.expected, &self.found) {
            (Some(e), Some(f)) => out += &format!("expected {e}, found {f}"),
            (Some(e), None) => out += &format!("expected {e}"),
            (None, Some(f)) => out += &format!("found {f}"),
            (None, None) => {}
        }
        let said = format!("{} {out}", self.message);
        let unnamed: Vec<String> = self
            .related
            .iter()
            .map(Subject::to_string)
            .filter(|name| !said.contains(name.as_str()))
            .collect();
        if !unnamed.is_empty() {
            out += &format!("; with {}", unnamed.join(", "));
        }
        out.trim_start_matches("; ")
            .trim_end_matches(": ")
            .to_string()
    }

    /// The failure as a diagnostic (an error with the failure's code), for
    /// rendering like every other diagnostic: the details label the source
    /// span when there is one, else they follow the message.
    pub fn diagnostic(&self) -> Diagnostic {
        let details = self.details();
        let diagnostic = match self.span {
            Some(span) => {
                let label = match &self.element {
                    Some(e) if details.is_empty() => e.clone(),
                    _ => details,
                };
                Diagnostic::error(self.message.clone()).with_primary(span, label)
            }
            None if details.is_empty() => Diagnostic::error(self.message.clone()),
            None => Diagnostic::error(format!("{}: {details}", self.message)),
        };
        diagnostic.with_code(self.kind.code())
    }
}

/// Whether the plan's STNU is controllable, for a plan with contingent links.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ControllabilityReport {
    /// Contingent links of the STNU.
    pub contingent_links: usize,
    /// No contingent duration is squeezed by the network's constraints.
    pub pseudo_controllable: bool,
    /// Some dynamic execution strategy satisfies every requirement whatever
    /// the contingent durations (stnu's Morris 2014 check, independent of the
    /// planner's RUL⁻).
    pub dynamically_controllable: bool,
}

/// The validator's verdict on one plan.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Report {
    /// JSON or IPC text.
    pub format: PlanFormat,
    /// Number of actions in the plan.
    pub actions: usize,
    /// Every failure found; none means the plan is valid.
    pub failures: Vec<Failure>,
    /// For a plan whose STNU has contingent links.
    pub controllability: Option<ControllabilityReport>,
    /// What was not checked, and why (an IPC plan has no STNU, ...).
    pub notes: Vec<String>,
}

impl Report {
    /// Whether no failure was found.
    pub fn is_valid(&self) -> bool {
        self.failures.is_empty()
    }
}
