//! What the planner is asked (configuration, limits) and what it answers.

use std::fmt;
use std::time::Duration;

use serde::Serialize;

use crate::output::Plan;

/// How the open partial plans are explored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Weighted best-first: least `g + weight · h` first (`g` the number of
    /// actions, `h` the heuristic estimate), deeper first on ties.
    BestFirst,
    /// Depth-first, best resolver first.
    DepthFirst,
    /// FAPE's search of an entirely hierarchical problem (every action
    /// `motivated`): a depth-first dive that ranks children by open flaws,
    /// refines the flaw about the earliest time first (threats, then tasks,
    /// then goals, at the same time), and supports an open goal by a causal
    /// link or by committing it to an open task whose ground refinements may
    /// change its state variable, never by inserting a `motivated` action.
    /// The ranking is ignored. Where some action is not motivated, a plan
    /// whose supporter is a motivated action below an inserted one is not
    /// found.
    FrontToBack,
    /// A greedy forward search over the ground actions, one at a time, whose
    /// sequential plan is lifted into a partial-order plan of TemPlan
    /// (`crate::sequential`): flat problems of an initial state and final
    /// goals only. It proves nothing: when it finds no sequential plan, or
    /// its plan does not fit the temporal model, the answer is
    /// [`Outcome::LimitReached`].
    Sequential,
    /// Both, each in its own search, interleaved; the first answer wins.
    /// Depth-first dives solve big problems of FAPE's corpus that
    /// best-first does not finish (logistics and satellite hierarchies),
    /// best-first the ones where the first dive goes wrong; best-first keeps
    /// the portfolio complete where the plan space is infinite. With
    /// [`Ranking::Portfolio`], a problem with a task network has h_add
    /// best-first in the usual flaw order, open-flaws best-first with open
    /// goals ranked with the tasks by time, h_add best-first with open goals
    /// before tasks and task costs ([`Ranking::HAddTasks`]), the h_add
    /// dive (when every action is `motivated`, the [`Strategy::FrontToBack`]
    /// search instead), a bounded h_add dive with open goals before tasks, h_add
    /// best-first counting resolvers exactly (each candidate applied), and,
    /// on quarter turns, two h_add best-first searches whose open goals wait
    /// only for the tasks that may change their ground state variable (the
    /// second with open goals first by abstraction level); a flat
    /// problem has h_add best-first, then, with open goals before threats
    /// by abstraction level, open flaws at weights 1 and 2, h_add at weight
    /// 1, the h_add dive, an h_add dive that does not defer threats and, on
    /// quarter turns, h_add best-first; then, on quarter turns, h_add at
    /// weight 1 counting resolvers exactly, open flaws at weight 2, and, on
    /// eight turns, the [`Strategy::Sequential`] search.
    Portfolio,
}

/// How partial plans are ranked (both prune by reachability).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ranking {
    /// `h` = the h_add cost of the open goals (relaxed reachability over
    /// ground actions) plus the unrefined tasks.
    HAdd,
    /// `h` = the h_add cost of the open goals that no assertion of the plan
    /// may support by a causal link (the others count nothing: their
    /// supporters are there, or come from the tasks counted next) plus, for
    /// each unrefined task, the cost of its cheapest ground refinement: one
    /// plus the h_add costs of its conditions plus its subtasks' costs (a
    /// fixpoint over the ground methods and primitive actions). Where
    /// methods cannot be grounded (the grounding cap), each task counts one,
    /// as with [`Ranking::HAdd`].
    HAddTasks,
    /// `h` = the number of open goals plus the unrefined tasks.
    OpenFlaws,
    /// Both rankings, each with its own search, interleaved; the first
    /// answer wins. They solve different problems of FAPE's corpus (h_add
    /// the logistics and blocks problems, open flaws the rovers and library
    /// ones: see `bench/README.md`).
    Portfolio,
}

/// Which controllability the planner enforces on contingent durations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Controllability {
    /// Contingent links are read as requirements (plain STN consistency).
    None,
    /// Pseudo-controllability: a partial plan whose STN squeezes a
    /// contingent duration is rejected.
    Pseudo,
    /// Pseudo-controllability during search, and dynamic controllability
    /// (stnu's RUL⁻ check) of every candidate solution: a plan that is not
    /// DC is rejected and the search goes on.
    Dynamic,
}

/// The planner's configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Best-first or depth-first.
    pub strategy: Strategy,
    /// The heuristic that ranks partial plans.
    pub ranking: Ranking,
    /// Weight of the heuristic in best-first search (1 is A*-like, larger is
    /// greedier). The full portfolio of a flat problem gives it to two h_add
    /// best-first searches (in the usual flaw order, and with open goals
    /// ranked by time); its other best-first searches have weights 1 and 2
    /// ([`Strategy::Portfolio`]). With a task network, every best-first
    /// search has it.
    pub heuristic_weight: u32,
    /// Stop with [`Outcome::LimitReached`] after this much time.
    pub timeout: Option<Duration>,
    /// Stop with [`Outcome::LimitReached`] after expanding this many nodes.
    pub max_nodes: Option<u64>,
    /// Controllability enforced.
    pub controllability: Controllability,
    /// Report [`Progress`] every this many expanded nodes (0: never).
    pub progress_every: u64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            strategy: Strategy::Portfolio,
            ranking: Ranking::Portfolio,
            heuristic_weight: 3,
            timeout: None,
            max_nodes: None,
            controllability: Controllability::Dynamic,
            progress_every: 256,
        }
    }
}

/// Figures of a search.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Partial plans whose flaws were computed, and states the forward
    /// search of [`Strategy::Sequential`] expanded.
    pub nodes_expanded: u64,
    /// Partial plans created by a consistent resolver.
    pub nodes_generated: u64,
    /// Deepest partial plan created (resolvers applied from φ0).
    pub max_depth: u64,
    /// Resolvers re-applied to move from one partial plan to the next (the
    /// plan is never copied: decision levels are undone to the common
    /// ancestor, then the resolvers down to the next node are re-applied).
    pub resolvers_replayed: u64,
    /// Threats separated in place at the node whose expansion found them
    /// left with one separation (no node of their own).
    pub forced_separations: u64,
    /// Candidate solutions rejected as not dynamically controllable.
    pub rejected_not_dc: u64,
    /// Wall time in seconds.
    pub elapsed_seconds: f64,
}

/// What the search is doing, reported to the caller's callback.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Progress {
    /// Partial plans expanded so far.
    pub nodes_expanded: u64,
    /// Partial plans generated so far.
    pub nodes_generated: u64,
    /// Depth of the partial plan being expanded.
    pub depth: u64,
    /// Its number of flaws.
    pub open_flaws: u64,
    /// Seconds since the search started.
    pub elapsed_seconds: f64,
}

/// The planner's answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Outcome {
    /// A plan (its statistics are `plan.stats`).
    Solved(Box<Plan>),
    /// The search space is exhausted: no plan exists.
    Unsolvable {
        /// Figures of the search.
        stats: SearchStats,
    },
    /// The time or node limit was reached first, or every search left was
    /// one that proves nothing ([`Strategy::Sequential`]) and it gave up.
    LimitReached {
        /// Figures of the search.
        stats: SearchStats,
    },
}

impl Outcome {
    /// The figures of the search, whatever the answer.
    pub fn stats(&self) -> &SearchStats {
        match self {
            Outcome::Solved(p) => &p.stats,
            Outcome::Unsolvable { stats } | Outcome::LimitReached { stats } => stats,
        }
    }
}

/// A model the planner cannot plan with.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanError {
    /// A construct the planner does not support, named.
    Unsupported(String),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Unsupported(what) => write!(f, "not supported by the planner yet: {what}"),
        }
    }
}

impl std::error::Error for PlanError {}
