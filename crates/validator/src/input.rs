//! The plans the validator reads, as its own plain data: anml-plan's JSON plan
//! (`docs/plan-format.md`, read with these serde types, not the planner's) and
//! IPC text plans (`start: (name args) [duration]` lines).
//!
//! Both become a [`PlanInput`]. What the text does not say stays empty: an
//! IPC plan has no instances (the validator grounds each action from its
//! template), no hierarchy, no causal links and no STNU.

use std::fmt;

use serde::{Deserialize, Serialize};

/// The JSON plan format version this validator reads.
pub const FORMAT_VERSION: u32 = 1;

/// Where a plan came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanFormat {
    /// anml-plan's JSON plan.
    #[default]
    Json,
    /// IPC text: `start: (name args) [duration]` lines.
    Ipc,
}

/// A value in a plan: an object's name, a boolean or an integer (IPC text
/// gives every argument as a name; it is read by the parameter's type).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PlanValue {
    /// An instance, by name (or, from IPC text, any argument as written).
    Object(String),
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
}

impl fmt::Display for PlanValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanValue::Object(name) => f.write_str(name),
            PlanValue::Bool(b) => write!(f, "{b}"),
            PlanValue::Int(i) => write!(f, "{i}"),
        }
    }
}

/// Duration bounds a plan reports for an action, `end − start`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DurationData {
    /// Least duration.
    pub min: i64,
    /// Greatest duration (`None`: unbounded).
    pub max: Option<i64>,
    /// Whether nature chooses it (a contingent link).
    pub contingent: bool,
}

/// The values an instance gives its template chronicle's variables and
/// timepoints, in the chronicle's order.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InstanceData {
    /// The method whose chronicle is instantiated (`None`: the action's own).
    pub method: Option<String>,
    /// One value per variable of the template chronicle.
    pub variables: Vec<PlanValue>,
    /// One time per timepoint of the template chronicle.
    pub timepoints: Vec<i64>,
}

/// An action of a plan.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanAction {
    /// The action's id, which the hierarchy, causal links and STNU names use
    /// (its position in the IPC text).
    pub id: usize,
    /// The action template's name.
    pub name: String,
    /// One value per template parameter.
    pub arguments: Vec<PlanValue>,
    /// Whether the plan says it is a primitive (dispatched, not refined by a method).
    #[serde(default)]
    pub primitive: Option<bool>,
    /// Dispatch start.
    pub start: i64,
    /// Dispatch end.
    pub end: i64,
    /// The duration bounds the plan reports.
    #[serde(default)]
    pub duration: Option<DurationData>,
    /// The instantiated template; `None` (IPC text): grounded by the validator.
    #[serde(default)]
    pub instance: Option<InstanceData>,
    /// The line of the IPC text it was read from.
    #[serde(skip)]
    pub line: Option<usize>,
}

/// How a task of the hierarchy is refined.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Refinement {
    /// By the action template's own chronicle: a primitive, or an action
    /// without methods whose body has subtasks.
    Action {
        /// The action's id.
        action: usize,
        /// The tasks of the action's body, in its chronicle's order, refined in turn.
        #[serde(default)]
        subtasks: Vec<TaskNode>,
    },
    /// By the method `method` of the action `action`, into `subtasks`.
    Method {
        /// The method's name.
        method: String,
        /// The refined action's id.
        action: usize,
        /// The method's tasks, in the method chronicle's order, refined in turn.
        subtasks: Vec<TaskNode>,
    },
}

/// A task of the hierarchy and its refinement.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TaskNode {
    /// The task's name.
    pub task: String,
    /// Its label, if any.
    #[serde(default)]
    pub label: Option<String>,
    /// Its arguments.
    #[serde(default)]
    pub arguments: Vec<PlanValue>,
    /// How it is refined.
    pub refinement: Refinement,
    /// A root that is no task of φ0 but an action the planner inserted (it
    /// has subtasks); such roots follow φ0's tasks.
    #[serde(default)]
    pub inserted: bool,
}

/// A causal link the plan claims.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CausalLink {
    /// The ground state variable, `name(args)`.
    pub state_variable: String,
    /// The value carried.
    pub value: PlanValue,
    /// The supporting action's id (`None`: φ0).
    pub supporter: Option<usize>,
    /// The supported action's id (`None`: φ0).
    pub supported: Option<usize>,
    /// When the supporter makes the value available.
    pub from: i64,
    /// When the supported assertion needs it.
    pub to: i64,
}

/// A timepoint of the plan's STNU.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StnuTimepoint {
    /// `origin`, `problem.NAME` or `aID.NAME`.
    pub name: String,
    /// Whether nature sets it.
    #[serde(default)]
    pub contingent: bool,
    /// Its time in the dispatch schedule.
    pub dispatch: i64,
}

/// A requirement `min ≤ t[to] − t[from] ≤ max` of the plan's STNU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StnuRequirement {
    /// Index into [`PlanStnu::timepoints`].
    pub from: usize,
    /// Index into [`PlanStnu::timepoints`].
    pub to: usize,
    /// Least difference (`None`: unbounded).
    pub min: Option<i64>,
    /// Greatest difference (`None`: unbounded).
    pub max: Option<i64>,
}

/// A contingent link `t[to] ∈ t[from] + [min, max]` of the plan's STNU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StnuContingentLink {
    /// Index of the activation timepoint.
    pub from: usize,
    /// Index of the contingent timepoint.
    pub to: usize,
    /// Least duration.
    pub min: i64,
    /// Greatest duration.
    pub max: i64,
}

/// The plan's STNU; timepoint 0 is the origin.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanStnu {
    /// The timepoints.
    pub timepoints: Vec<StnuTimepoint>,
    /// The requirement constraints.
    #[serde(default)]
    pub requirements: Vec<StnuRequirement>,
    /// The contingent links.
    #[serde(default)]
    pub contingent_links: Vec<StnuContingentLink>,
}

/// A plan to validate.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanInput {
    /// JSON or IPC text.
    #[serde(skip)]
    pub format: PlanFormat,
    /// The actions.
    pub actions: Vec<PlanAction>,
    /// φ0's tasks and their refinements, in φ0's order, then the inserted
    /// actions that have subtasks (`None`: the plan does not say, as in IPC
    /// text; the validator then finds a refining action for each task itself).
    #[serde(default)]
    pub hierarchy: Option<Vec<TaskNode>>,
    /// The causal links the plan claims.
    #[serde(default)]
    pub causal_links: Vec<CausalLink>,
    /// The values of φ0's variables and timepoints (`None`: grounded by the validator).
    #[serde(default)]
    pub problem: Option<InstanceData>,
    /// The plan's STNU, if given.
    #[serde(default)]
    pub stnu: Option<PlanStnu>,
}

/// A plan that cannot be read: its text, not its content, is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// What is wrong.
    pub message: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
}

impl InputError {
    /// An error with no position.
    pub fn new(message: impl Into<String>) -> InputError {
        InputError {
            message: message.into(),
            line: None,
            column: None,
        }
    }

    fn at(line: usize, message: impl Into<String>) -> InputError {
        InputError {
            message: message.into(),
            line: Some(line),
            column: None,
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "line {l}, column {c}: {}", self.message),
            (Some(l), None) => write!(f, "line {l}: {}", self.message),
            _ => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for InputError {}

/// The top-level fields that say whether a JSON document is a plan at all.
#[derive(Deserialize)]
struct Envelope {
    status: Option<String>,
    format_version: Option<u32>,
}

impl PlanInput {
    /// Reads a plan: JSON when the text starts with `{`, IPC text otherwise.
    pub fn parse(text: &str) -> Result<PlanInput, InputError> {
        if text.trim_start().starts_with('{') {
            PlanInput::from_json(text)
        } else {
            PlanInput::from_ipc(text)
        }
    }

    /// Reads anml-plan's JSON plan: an outcome with `"status": "solved"` and
    /// `"format_version": 1` (fields the validator does not use are ignored).
    pub fn from_json(text: &str) -> Result<PlanInput, InputError> {
        let json_error = |e: serde_json::Error| InputError {
            message: e.to_string(),
            line: Some(e.line()),
            column: Some(e.column()),
        };
        let envelope: Envelope = serde_json::from_str(text).map_err(json_error)?;
        match envelope.status.as_deref() {
            Some("solved") | None => {}
            Some(other) => {
                return Err(InputError::new(format!(
                    "the file holds no plan: the planner's outcome is `{other}`"
                )));
            }
        }
        match envelope.format_version {
            Some(FORMAT_VERSION) => {}
            Some(v) => {
                return Err(InputError::new(format!(
                    "plan format version {v}: this validator reads version {FORMAT_VERSION}"
                )));
            }
            None => {
                return Err(InputError::new(
                    "no `format_version`: not an anml-plan JSON plan (docs/plan-format.md)",
                ));
            }
        }
        let mut plan: PlanInput = serde_json::from_str(text).map_err(json_error)?;
        plan.format = PlanFormat::Json;
        Ok(plan)
    }

    /// Reads an IPC text plan: one `start: (name arg...) [duration]` per line,
    /// `;` starting a comment. Times are integers (`10` or `10.000`).
    pub fn from_ipc(text: &str) -> Result<PlanInput, InputError> {
        let mut actions = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let content = raw.split(';').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let (time, rest) = content
                .split_once(':')
                .ok_or_else(|| InputError::at(line, "expected `start: (name args) [duration]`"))?;
            let start =
                integer_time(time.trim(), "start time").map_err(|m| InputError::at(line, m))?;
            let rest = rest.trim_start();
            let rest = rest
                .strip_prefix('(')
                .ok_or_else(|| InputError::at(line, "expected `(` before the action"))?;
            let (call, rest) = rest
                .split_once(')')
                .ok_or_else(|| InputError::at(line, "expected `)` after the action"))?;
            let mut words = call.split_whitespace();
            let name = words
                .next()
                .ok_or_else(|| InputError::at(line, "expected an action name after `(`"))?;
            let arguments = words.map(|w| PlanValue::Object(w.to_string())).collect();
            let rest = rest.trim();
            let duration = rest
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .ok_or_else(|| {
                    InputError::at(line, "expected the duration `[d]` after the action")
                })?;
            let duration =
                integer_time(duration.trim(), "duration").map_err(|m| InputError::at(line, m))?;
            let end = start
                .checked_add(duration)
                .ok_or_else(|| InputError::at(line, "the end time is out of range"))?;
            actions.push(PlanAction {
                id: actions.len(),
                name: name.to_string(),
                arguments,
                primitive: Some(true),
                start,
                end,
                duration: None,
                instance: None,
                line: Some(line),
            });
        }
        Ok(PlanInput {
            format: PlanFormat::Ipc,
            actions,
            hierarchy: None,
            causal_links: Vec::new(),
            problem: None,
            stnu: None,
        })
    }
}

/// `10` or `10.000` as the integer 10; anything else is refused (time is
/// integer in anml-plan).
fn integer_time(text: &str, what: &str) -> Result<i64, String> {
    if let Ok(t) = text.parse::<i64>() {
        return Ok(t);
    }
    let (whole, fraction) = text
        .split_once('.')
        .ok_or_else(|| format!("the {what} `{text}` is not a number"))?;
    if !fraction.chars().all(|c| c == '0') {
        return Err(format!(
            "the {what} `{text}` is not an integer (anml-plan's time is integer)"
        ));
    }
    whole
        .parse::<i64>()
        .map_err(|_| format!("the {what} `{text}` is not a number"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ipc_lines_read_with_comments_and_decimal_times() {
        let plan = PlanInput::from_ipc(
            "; a plan\n0.000: (move r1 l0 l1) [2.000]\n\n2: (move r1 l1 l2)  [2] ; second\n",
        )
        .unwrap();
        assert_eq!(plan.format, PlanFormat::Ipc);
        assert_eq!(plan.actions.len(), 2);
        let a = &plan.actions[1];
        assert_eq!((a.id, a.start, a.end, a.line), (1, 2, 4, Some(4)));
        assert_eq!(a.name, "move");
        assert_eq!(
            a.arguments,
            ["r1", "l1", "l2"].map(|s| PlanValue::Object(s.into()))
        );
    }

    #[test]
    fn ipc_errors_name_the_line() {
        let e = PlanInput::from_ipc("0: (a) [1]\n1: (b) [0.5]\n").unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("not an integer"), "{e}");
        let e = PlanInput::from_ipc("0: (a)\n").unwrap_err();
        assert!(e.message.contains("duration"), "{e}");
        let e = PlanInput::from_ipc("x: (a) [1]\n").unwrap_err();
        assert!(e.message.contains("not a number"), "{e}");
    }

    #[test]
    fn json_outcomes_without_a_plan_are_input_errors() {
        let e = PlanInput::from_json(r#"{"status": "unsolvable", "stats": {}}"#).unwrap_err();
        assert!(e.message.contains("unsolvable"), "{e}");
        let e = PlanInput::from_json(r#"{"status": "solved", "format_version": 9, "actions": []}"#)
            .unwrap_err();
        assert!(e.message.contains("version 9"), "{e}");
        let e = PlanInput::from_json(
            "{\"status\": \"solved\",\n \"format_version\": 1,\n \"actions\": 3}",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(3));
    }

    #[test]
    fn parse_tells_json_from_ipc() {
        let json = r#" {"status": "solved", "format_version": 1, "actions": [], "hierarchy": []}"#;
        let plan = PlanInput::parse(json).unwrap();
        assert_eq!(plan.format, PlanFormat::Json);
        assert_eq!(plan.hierarchy, Some(Vec::new()));
        assert_eq!(PlanInput::parse("").unwrap().format, PlanFormat::Ipc);
    }
}
