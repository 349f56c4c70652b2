//! The seed's flaws of a partial plan and their resolvers: nonrefined tasks,
//! nonsupported assertions, conflicting assertions; plus FAPE's unmotivated
//! actions and support by a future task (a goal committed to an open task),
//! and, at the end, unbound variables (forward checking).

use std::collections::HashMap;

use chronicle::{Constraint, Delay, Term, Time, Value};
use serde::Serialize;

use crate::bindings::Arg;
use crate::state::{PartialPlan, Separations, Template};

/// A flaw of a partial plan: what keeps it from being a solution.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Flaw {
    /// Task `PartialPlan::tasks()[i]` is not refined.
    UnrefinedTask(usize),
    /// Assertion `PartialPlan::assertions()[i]` needs a causal support. By
    /// default it is listed only once no unrefined task may change its state
    /// variable in time: until then its supporter may come from a
    /// refinement, which linking it now would reach only through an
    /// inserted action motivated later
    /// ([`PartialPlan::set_goals_wait`]). One committed to a task
    /// ([`Resolver::CommitToTask`]) is listed once that task is refined.
    UnsupportedAssertion(usize),
    /// Two assertions may conflict in some ground instance of the plan.
    ConflictingAssertions(usize, usize),
    /// Instance `PartialPlan::instances()[i]` is of a `motivated` action
    /// that no task refines (listed once no task is left unrefined; while
    /// one is, refining it by the instance is one of the task's resolvers).
    UnmotivatedAction(usize),
    /// Variable `chronicle().variables[i]` has several values left (only a
    /// flaw once no other flaw is left).
    UnboundVariable(usize),
}

/// A way to resolve a flaw; applying it transforms the partial plan.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Resolver {
    /// Refine the task by an instance of a method of it or of a primitive
    /// action of it (start, end and arguments bound to the task's).
    Refine {
        /// The task.
        task: usize,
        /// The method or primitive action.
        template: Template,
    },
    /// Causal link from an existing assertion, with the binding constraints
    /// (same arguments, same value) and the persistence that carries the value.
    Link {
        /// The supporting assertion.
        supporter: usize,
        /// The supported assertion.
        supported: usize,
    },
    /// Insert a new action (or a method of a non-primitive action) whose
    /// change `change` (index in the template's S_T then T) supports the
    /// assertion by a causal link. A `motivated` action inserted so is an
    /// unmotivated action until a task takes it.
    InsertAction {
        /// The template to instantiate.
        template: Template,
        /// The supporting change of the template.
        change: usize,
        /// The supported assertion.
        supported: usize,
    },
    /// Commit the assertion to an open task that may change its state
    /// variable in time: the task's refinements must bring its supporter
    /// (FAPE's support by a future task), and the goal waits until the task
    /// is refined.
    CommitToTask {
        /// The task.
        task: usize,
        /// The supported assertion.
        supported: usize,
    },
    /// Add one conjunction of separation constraints (temporal or binding).
    Separate {
        /// The conjunction, on the plan's ids.
        constraints: Vec<Constraint>,
    },
    /// Let an unmotivated action instance refine a task of its action.
    Motivate {
        /// The instance.
        instance: usize,
        /// The task.
        task: usize,
    },
    /// Insert an instance of a method or action (refining no task) one of
    /// whose subtasks the unmotivated action instance refines.
    InsertParent {
        /// The method or action.
        template: Template,
        /// The subtask's index in the method's chronicle.
        subtask: usize,
        /// The unmotivated action instance.
        instance: usize,
    },
    /// Bind a variable to a value.
    Bind {
        /// The variable.
        variable: usize,
        /// The value.
        value: Value,
    },
}

/// The search effort (entries popped) that telling a threat forced may
/// spend on each temporal atom of its separations before counting the atom
/// possible. Flaw selection asks it of every threat at every node, and the
/// exact answer was most of the time per node of a long plan
/// (turnandopen_ipc8-hier p02, front-to-back: 57 %); a threat missed so is
/// still chosen, by its rank, and its resolvers are exact. Front-to-back
/// search alone on turnandopen_ipc8-hier p00, p02, p04: 2 585, 6 176 and 10
/// 233 nodes against 2 630, 6 214 and a 60 s limit exactly.
const FORCED_CHECK_POPS: u64 = 16;

/// Per task index, its ground change set once built (see
/// [`PartialPlan::task_change_set`]; `None`: the analysis does not say).
type TaskChangeSets = HashMap<usize, Option<Vec<u64>>>;

impl PartialPlan<'_> {
    /// The flaws of the partial plan: threats between assertions on one
    /// ground state variable, unsupported assertions, unrefined tasks,
    /// unmotivated actions, then the threats that depend on unbound
    /// arguments; when none is left, the unbound variables. Empty for a solution plan (up to dynamic controllability,
    /// checked by [`crate::plan`]).
    pub fn flaws(&mut self) -> Vec<Flaw> {
        let (definite, possible): (Vec<_>, Vec<_>) = self
            .conflicts()
            .into_iter()
            .partition(|&(i, j)| self.same_state_variable(i, j));
        let mut flaws: Vec<Flaw> = definite
            .into_iter()
            .map(|(i, j)| Flaw::ConflictingAssertions(i, j))
            .collect();
        // An assertion waits while an unrefined task may still bring in a
        // change of its state variable early enough to support it: its
        // supporter may come from that task's refinement. Unless goals wait,
        // no task is looked at. Waiting by arguments, a task counts only if
        // some ground refinement of it may change the assertion's ground
        // state variable (`changed_keys`, `task_change_set`, each task's set
        // built once per listing and only when a goal asks; `None`: the
        // analysis does not say).
        let open_tasks: Vec<usize> = if self.goals_wait {
            self.open_tasks()
        } else {
            Vec::new()
        };
        let mut sets = TaskChangeSets::new();
        for i in 0..self.assertions.len() {
            let a = &self.assertions[i];
            if !a.needs_support || a.link.is_some() {
                continue;
            }
            // A committed goal waits for its task's refinement only.
            if let Some(t) = a.committed_to {
                if self.tasks[t].refined_by.is_some() {
                    flaws.push(Flaw::UnsupportedAssertion(i));
                }
                continue;
            }
            let waits = !open_tasks.is_empty()
                && !self
                    .tasks_that_may_support(i, &open_tasks, 1, &mut sets, false)
                    .is_empty();
            if !waits {
                flaws.push(Flaw::UnsupportedAssertion(i));
            }
        }
        for (i, t) in self.tasks.iter().enumerate() {
            if t.refined_by.is_none() {
                flaws.push(Flaw::UnrefinedTask(i));
            }
        }
        // While a task is open, an unmotivated action may still refine it
        // (a resolver of the task): the flaw waits until no task is left.
        let model = self.prep.model;
        if !flaws.iter().any(|f| matches!(f, Flaw::UnrefinedTask(_))) {
            for (i, inst) in self.instances.iter().enumerate() {
                if inst.refines.is_none() && model.action(inst.action).motivated {
                    flaws.push(Flaw::UnmotivatedAction(i));
                }
            }
        }
        // Last: the threats between assertions that are on the same state
        // variable only for some values of their arguments (see
        // `crate::search`: they are chosen only when forced or alone).
        flaws.extend(
            possible
                .into_iter()
                .map(|(i, j)| Flaw::ConflictingAssertions(i, j)),
        );
        if flaws.is_empty() {
            flaws.extend(
                self.bindings
                    .unbound()
                    .map(|v| Flaw::UnboundVariable(v as usize)),
            );
        }
        flaws
    }

    /// Whether `time` may come at least `delay` after timepoint `from`:
    /// `time − from ≥ delay` is possible unless `time − from ≤ delay − 1` is
    /// entailed.
    fn may_follow_by(&mut self, from: chronicle::TimepointId, time: Time, delay: i64) -> bool {
        if delay <= crate::state::UNBOUNDED_DELAY {
            return true;
        }
        let (f, t) = (
            self.stn_of[from.index()],
            self.stn_of[time.timepoint.index()],
        );
        !self.stn.within(f, t, delay - time.offset - 1)
    }

    /// Whether assertions `i` and `j` are on the same ground state variable
    /// in every instance of the plan (their arguments are entailed equal).
    pub(crate) fn same_state_variable(&self, i: usize, j: usize) -> bool {
        let (a, b) = (&self.assertions[i].assertion, &self.assertions[j].assertion);
        a.state_variable
            .args
            .iter()
            .zip(&b.state_variable.args)
            .all(|(x, y)| self.bindings.entails_eq(self.arg(*x), self.arg(*y)))
    }

    /// The pairs of assertions that may conflict (no separation is entailed),
    /// by state variable symbol, then in index order.
    ///
    /// Only the pairs the closest level above found possibly conflicting,
    /// and those of the assertions added since, are looked at (see
    /// [`PartialPlan::open_pairs`]): not every pair of a symbol's assertions,
    /// most of them long safe, which was the larger part of the time per node
    /// of a long plan (turnandopen_ipc8-hier p01: a third).
    pub(crate) fn conflicts(&mut self) -> Vec<(usize, usize)> {
        let level = self.open_pairs.len() - 1;
        let (known, mut pairs): (usize, Vec<(usize, usize, usize)>) = match self.open_pairs
            [..=level]
            .iter()
            .rev()
            .find_map(Option::as_ref)
        {
            Some(open) => (
                open.assertions,
                open.pairs
                    .iter()
                    .map(|&(i, j)| (self.symbol(i).index(), i, j))
                    .collect(),
            ),
            None => (0, Vec::new()),
        };
        let n = self.assertions.len();
        if known < n {
            let mut by_symbol: Vec<Vec<usize>> =
                vec![Vec::new(); self.prep.model.state_variables().len()];
            for i in 0..n {
                by_symbol[self.symbol(i).index()].push(i);
            }
            for j in known..n {
                let symbol = self.symbol(j).index();
                pairs.extend(
                    by_symbol[symbol]
                        .iter()
                        .take_while(|&&i| i < j)
                        .map(|&i| (symbol, i, j)),
                );
            }
        }
        pairs.retain(|&(_, i, j)| !self.safe_pairs.contains(&(i, j)));
        pairs.sort_unstable();
        let mut found = Vec::new();
        for (_, i, j) in pairs {
            match self.unentailed_separations(i, j) {
                Some(separations) => {
                    self.current_separations.insert((i, j), separations);
                    found.push((i, j));
                }
                None => self.mark_safe(i, j),
            }
        }
        self.open_pairs[level] = Some(crate::state::OpenPairs {
            assertions: n,
            pairs: found.clone(),
        });
        found
    }

    /// Whether some assertion from index `first_new` on (those the last
    /// resolver added) may conflict with another assertion that no
    /// separation can keep it from: every disjunct is already violated.
    /// Constraints only accumulate below this node, so no refinement of the
    /// plan can resolve that threat.
    pub(crate) fn has_unsolvable_threat_since(&mut self, first_new: usize) -> bool {
        let n = self.assertions.len();
        for k in first_new..n {
            let symbol = self.symbol(k);
            for i in 0..n {
                // Pairs of two new assertions are looked at once, from the later.
                if i == k || (i >= first_new && i > k) || self.symbol(i) != symbol {
                    continue;
                }
                let (a, b) = (i.min(k), i.max(k));
                if self.safe_pairs.contains(&(a, b)) {
                    continue;
                }
                // An entailed disjunct is possible: no need to ask first.
                if let Some((raw, merged)) = self.candidate_separations(a, b) {
                    let disjuncts = merged.as_deref().unwrap_or(&raw);
                    if !disjuncts.iter().any(|d| self.may_separate(d)) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Whether `resolver` is one: applying it propagates without
    /// inconsistency and leaves no threat of a new assertion unsolvable
    /// ([`has_unsolvable_threat_since`](Self::has_unsolvable_threat_since),
    /// the check FAPE makes on its open goals' resolvers). The plan is left as
    /// it was.
    pub(crate) fn viable(&mut self, resolver: &Resolver) -> bool {
        let first_new = self.assertions.len();
        if !self.apply(resolver) {
            return false;
        }
        let viable = !self.has_unsolvable_threat_since(first_new);
        self.undo();
        viable
    }

    /// The separation disjuncts of a possibly conflicting pair, `None` when
    /// the pair cannot conflict (some separation is entailed).
    pub(crate) fn separations(&mut self, i: usize, j: usize) -> Option<Vec<Vec<Constraint>>> {
        let (raw, merged) = self.current_or_unentailed_separations(i, j)?;
        Some(merged.unwrap_or_else(|| raw.to_vec()))
    }

    /// [`unentailed_separations`](Self::unentailed_separations), taken from
    /// what [`conflicts`](Self::conflicts) found in this state if it did.
    fn current_or_unentailed_separations(&mut self, i: usize, j: usize) -> Option<Separations> {
        match self.current_separations.remove(&(i, j)) {
            Some(s) => Some(s),
            None => self.unentailed_separations(i, j),
        }
    }

    /// The cached disjuncts of the pair and, when some meet and strict
    /// orderings merge, the merged list; `None` when the arguments cannot
    /// unify, the windows order the pair, or a disjunct is entailed.
    fn unentailed_separations(&mut self, i: usize, j: usize) -> Option<Separations> {
        let (raw, merged) = self.candidate_separations(i, j)?;
        let disjuncts: &[Vec<Constraint>] = merged.as_deref().unwrap_or(&raw);
        if disjuncts.iter().any(|d| self.entails_all(d)) {
            return None;
        }
        Some((raw, merged))
    }

    /// The cached disjuncts of the pair and the merged list, as in
    /// [`unentailed_separations`](Self::unentailed_separations), but without
    /// asking whether one is entailed: `None` only when the arguments cannot
    /// unify or the windows order the pair.
    fn candidate_separations(&mut self, i: usize, j: usize) -> Option<Separations> {
        self.pair_checks += 1;
        let (a, b) = (&self.assertions[i].assertion, &self.assertions[j].assertion);
        for (x, y) in a.state_variable.args.iter().zip(&b.state_variable.args) {
            if !self.bindings.can_unify(self.arg(*x), self.arg(*y)) {
                return None;
            }
        }
        let strictly_before = |p: &Self, e: chronicle::Time, s: chronicle::Time| matches!((p.window(e).1, p.window(s).0), (Some(l), Some(x)) if l < x);
        if strictly_before(self, a.end, b.start) || strictly_before(self, b.end, a.start) {
            return None;
        }
        let raw = self.raw_separations(i, j)?;
        let merged = self.merge_meetings(&raw);
        Some((raw, merged))
    }

    fn entails_all(&mut self, d: &[Constraint]) -> bool {
        // Binding atoms first: they are cheap.
        d.iter()
            .filter(|c| !matches!(c, Constraint::Temporal(_)))
            .all(|c| self.entails(c))
            && d.iter()
                .filter(|c| matches!(c, Constraint::Temporal(_)))
                .all(|c| self.entails(c))
    }

    /// Whether every ground instance of the plan satisfies `c`.
    pub(crate) fn entails(&mut self, c: &Constraint) -> bool {
        match c {
            Constraint::Eq(a, b) => self.bindings.entails_eq(self.arg(*a), self.arg(*b)),
            Constraint::Neq(a, b) => self.bindings.entails_neq(self.arg(*a), self.arg(*b)),
            Constraint::Temporal(t) => {
                let (f, to) = (self.stn_of[t.from.index()], self.stn_of[t.to.index()]);
                let max_ok = match t.max {
                    None => true,
                    Some(Delay::Const(m)) => self.stn.within(f, to, m),
                    Some(Delay::Var { .. }) => false,
                };
                max_ok
                    && match t.min {
                        None => true,
                        Some(Delay::Const(m)) => self.stn.within(to, f, -m),
                        Some(Delay::Var { .. }) => false,
                    }
            }
            _ => false,
        }
    }

    /// Whether the plan's domains allow `a = b`.
    fn may_equal(&self, a: Term, b: Term) -> bool {
        self.bindings.can_unify(self.arg(a), self.arg(b))
    }

    /// Whether a template's term can take a value the plan's term may take.
    fn template_term_fits(&self, template: Template, t: Term, plan_term: Term) -> bool {
        let plan = self.arg(plan_term);
        match t {
            Term::Value(v) => match self.prep.values.universe.index(v) {
                Some(x) => self.bindings.can_unify(Arg::Val(x), plan),
                None => false,
            },
            Term::Var(v) => {
                let d = &self.prep.template_domains(template)[v.index()];
                match plan {
                    Arg::Val(x) => d.contains(x),
                    Arg::Var(w) => d.intersects(self.bindings.domain(w)),
                }
            }
        }
    }

    /// The candidate resolvers of `flaw`, in order of preference (least
    /// commitment first). Cheap filters only: applying one may still fail.
    pub fn resolvers(&mut self, flaw: &Flaw) -> Vec<Resolver> {
        self.resolvers_up_to(flaw, usize::MAX)
    }

    /// The resolvers of `flaw`, but of an open goal's causal links and
    /// commitments (never penalised in the search) only the first `limit`:
    /// enough to tell whether the goal is forced (`limit` 2) without checking
    /// every candidate. All of them when fewer than `limit` come back.
    pub(crate) fn resolvers_up_to(&mut self, flaw: &Flaw, limit: usize) -> Vec<Resolver> {
        match *flaw {
            Flaw::UnrefinedTask(t) => self.refinements(t),
            Flaw::UnsupportedAssertion(a) => self.supports(a, limit),
            Flaw::ConflictingAssertions(i, j) => self.separators(i, j).unwrap_or_default(),
            Flaw::UnmotivatedAction(i) => self.motivations(i),
            Flaw::UnboundVariable(v) => self
                .bindings
                .domain(v as u32)
                .iter()
                .map(|x| Resolver::Bind {
                    variable: v,
                    value: self.prep.values.value(x),
                })
                .collect(),
        }
    }

    /// Merges "α strictly before β" with "α meets β with the same value" into
    /// "α no later than β" when the value is already known to be the same:
    /// one resolver instead of two, and no needless gap in the schedule.
    /// `None` when nothing merges (the disjuncts stand as they are).
    fn merge_meetings(&self, raw: &[Vec<Constraint>]) -> Option<Vec<Vec<Constraint>>> {
        let mut merged: Option<Vec<Vec<Constraint>>> = None;
        let mut k = 0;
        loop {
            let disjuncts = merged.as_deref().unwrap_or(raw);
            let Some(d) = disjuncts.get(k) else {
                return merged;
            };
            let strict = match d.as_slice() {
                [Constraint::Temporal(meet), rest @ ..]
                    if rest.iter().all(|c| match c {
                        Constraint::Eq(a, b) => {
                            self.bindings.entails_eq(self.arg(*a), self.arg(*b))
                        }
                        _ => false,
                    }) =>
                {
                    match (meet.min, meet.max) {
                        (Some(Delay::Const(m)), Some(Delay::Const(n))) if m == n => disjuncts
                            .iter()
                            .position(|d| {
                                matches!(d.as_slice(), [Constraint::Temporal(b)]
                                if b.from == meet.from && b.to == meet.to
                                    && b.min == Some(Delay::Const(m + 1)) && b.max.is_none())
                            })
                            .map(|strict| {
                                (
                                    strict,
                                    Constraint::Temporal(chronicle::TemporalConstraint {
                                        from: meet.from,
                                        to: meet.to,
                                        min: Some(Delay::Const(m)),
                                        max: None,
                                    }),
                                )
                            }),
                        _ => None,
                    }
                }
                _ => None,
            };
            match strict {
                Some((strict, c)) => {
                    let disjuncts = merged.get_or_insert_with(|| raw.to_vec());
                    disjuncts[strict] = vec![c];
                    disjuncts.remove(k);
                }
                None => k += 1,
            }
        }
    }

    /// Whether disjunct `d` is offered as a separation: each of its atoms
    /// alone is consistent with the networks ([`possible`](Self::possible),
    /// [`temporally_possible`](Self::temporally_possible); exact for one
    /// temporal atom).
    fn may_separate(&mut self, d: &[Constraint]) -> bool {
        self.possible(d) && self.temporally_possible(d, u64::MAX)
    }

    /// Whether no binding atom of `d` is already violated.
    fn possible(&self, d: &[Constraint]) -> bool {
        d.iter().all(|c| match c {
            Constraint::Eq(a, b) => self.may_equal(*a, *b),
            Constraint::Neq(a, b) => !self.bindings.entails_eq(self.arg(*a), self.arg(*b)),
            _ => true,
        })
    }

    /// Whether the threat between assertions `i` and `j` has at most one
    /// separation to offer (what [`resolvers`](Self::resolvers) would list),
    /// counting cheap binding-only disjuncts first and stopping at two.
    pub(crate) fn forced_threat(&mut self, i: usize, j: usize) -> bool {
        // Taken from this state's conflicts, put back once counted.
        let Some((raw, merged)) = self.current_or_unentailed_separations(i, j) else {
            return true;
        };
        let forced = self.offers_at_most_one(merged.as_deref().unwrap_or(&raw));
        self.current_separations.insert((i, j), (raw, merged));
        forced
    }

    /// The separations of the threat between assertions `i` and `j` that
    /// the network still allows, as resolvers; `None` when the pair cannot
    /// conflict any more. Each atom is checked alone against the current
    /// network (exact for one temporal atom); whether the conjunction
    /// survives propagation is left to `apply`, which measured three
    /// quarters of the time per node on satellite_ipc8 when it was run here
    /// for every threat `select` looks at.
    fn separators(&mut self, i: usize, j: usize) -> Option<Vec<Resolver>> {
        let disjuncts = self.separations(i, j)?;
        Some(
            disjuncts
                .into_iter()
                .filter(|d| self.may_separate(d))
                .map(|constraints| Resolver::Separate { constraints })
                .collect(),
        )
    }

    /// Separates, each in a decision level of its own, every threat of
    /// `flaws` between assertions on one ground state variable left with
    /// exactly one separation, in the listing's order,
    /// pushing what it applies to `applied`; `false` at a threat left with
    /// none (or whose one separation fails to propagate): a dead end, with
    /// what it applied before still applied. A forced separation only
    /// tightens the plan, so the threats after it are checked in the
    /// tightened plan, and the result does not depend on the order: a
    /// threat that an earlier separation made safe had only that
    /// separation left.
    ///
    /// The disjuncts are those the listing found (`conflicts`' store, which
    /// each separation's decision level would empty): they stay the pair's
    /// separations as constraints accumulate, merged less than a new
    /// listing would merge them; a pair an earlier separation made safe
    /// has its one possible separation entailed, and is passed over.
    pub(crate) fn separate_forced_threats(
        &mut self,
        flaws: &[Flaw],
        applied: &mut Vec<Resolver>,
    ) -> bool {
        let mut listed = std::mem::take(&mut self.current_separations);
        for f in flaws {
            let Flaw::ConflictingAssertions(i, j) = *f else {
                continue;
            };
            if !self.same_state_variable(i, j) {
                continue;
            }
            let Some((raw, merged)) = listed
                .remove(&(i, j))
                .or_else(|| self.unentailed_separations(i, j))
            else {
                continue;
            };
            let disjuncts = merged.as_deref().unwrap_or(&raw);
            // The cheap bounded count first: most threats offer two.
            if !self.offers_at_most_one(disjuncts) {
                continue;
            }
            let mut separators: Vec<&Vec<Constraint>> = Vec::new();
            for d in disjuncts {
                if self.may_separate(d) {
                    separators.push(d);
                }
            }
            let [d] = separators[..] else {
                if separators.is_empty() {
                    return false;
                }
                continue;
            };
            // Made safe by an earlier separation of the pass.
            if self.entails_all(d) {
                continue;
            }
            let r = Resolver::Separate {
                constraints: d.clone(),
            };
            if !self.apply(&r) {
                return false;
            }
            applied.push(r);
        }
        true
    }

    /// Whether at most one of `disjuncts` is possible, as far as searches of
    /// [`FORCED_CHECK_POPS`] entries tell.
    fn offers_at_most_one(&mut self, disjuncts: &[Vec<Constraint>]) -> bool {
        let temporal = |d: &Vec<Constraint>| d.iter().any(|c| matches!(c, Constraint::Temporal(_)));
        let mut offered = 0;
        for d in disjuncts
            .iter()
            .filter(|d| !temporal(d))
            .chain(disjuncts.iter().filter(|d| temporal(d)))
        {
            if self.possible(d) && self.temporally_possible(d, FORCED_CHECK_POPS) {
                offered += 1;
                if offered == 2 {
                    return false;
                }
            }
        }
        true
    }

    /// Whether each temporal atom of `d` is consistent with the STN: the
    /// earliest or the latest schedule satisfies it, or else the shortest
    /// paths between its timepoints allow it. An atom whose answer would take
    /// a search popping more than `max_pops` entries counts as consistent.
    fn temporally_possible(&mut self, d: &[Constraint], max_pops: u64) -> bool {
        d.iter().all(|c| {
            let Constraint::Temporal(t) = c else {
                return true;
            };
            let bound = |x: Option<Delay>| match x {
                Some(Delay::Const(m)) => Some(m),
                _ => None,
            };
            let (lo, hi) = (bound(t.min), bound(t.max));
            if let (Some(lo), Some(hi)) = (lo, hi)
                && lo > hi
            {
                return false;
            }
            let (f, to) = (self.stn_of[t.from.index()], self.stn_of[t.to.index()]);
            // `to − from ≤ hi` needs `hi + d(to, from) ≥ 0`; `to − from ≥ lo`
            // needs `d(from, to) ≥ lo`.
            let entailed_below =
                |p: &mut Self, x, y, bound| p.stn.try_within(x, y, bound, max_pops) == Some(true);
            hi.is_none_or(|h| !entailed_below(self, to, f, -h - 1))
                && lo.is_none_or(|l| !entailed_below(self, f, to, l - 1))
        })
    }

    fn refinements(&self, t: usize) -> Vec<Resolver> {
        let model = self.prep.model;
        let task = &self.tasks[t].task;
        let fits = |template: Template, params: &[chronicle::VarId]| {
            params
                .iter()
                .zip(&task.args)
                .all(|(p, a)| self.template_term_fits(template, Term::Var(*p), *a))
        };
        let mut out = Vec::new();
        for m in model.methods_of(task.task) {
            let template = Template::Method(m);
            if fits(template, &model.method(m).parameters) {
                out.push(Resolver::Refine { task: t, template });
            }
        }
        for a in model.actions_of(task.task) {
            let template = Template::Action(a);
            if model.is_primitive(a) && fits(template, &model.action(a).parameters) {
                out.push(Resolver::Refine { task: t, template });
            }
        }
        for (i, inst) in self.instances.iter().enumerate() {
            if inst.refines.is_none()
                && model.action(inst.action).motivated
                && model.action(inst.action).task == task.task
            {
                out.push(Resolver::Motivate {
                    instance: i,
                    task: t,
                });
            }
        }
        out
    }

    /// The resolvers of an unmotivated action instance: an open task of its
    /// action takes it, or a new parent method whose subtask it refines.
    fn motivations(&self, i: usize) -> Vec<Resolver> {
        let model = self.prep.model;
        let inst = &self.instances[i];
        let action = model.action(inst.action);
        let mut out: Vec<Resolver> = (0..self.tasks.len())
            .filter(|&t| {
                self.tasks[t].refined_by.is_none() && self.tasks[t].task.task == action.task
            })
            .map(|t| Resolver::Motivate {
                instance: i,
                task: t,
            })
            .collect();
        for &(template, subtask) in &self.prep.parents[action.task.index()] {
            if !self.may_get_motivated(template) {
                continue;
            }
            let sub = &self.prep.chronicle(template).tasks[subtask];
            let fits = sub.args.iter().zip(&action.parameters).all(|(a, p)| {
                self.template_term_fits(template, *a, Term::Var(inst.renaming.var(*p)))
            });
            if fits {
                out.push(Resolver::InsertParent {
                    template,
                    subtask,
                    instance: i,
                });
            }
        }
        out
    }

    /// The assertions of the plan that may support the open goal `a` by a
    /// causal link: changes and a-priori assertions on its state variable
    /// whose arguments and value may equal its own, and whose value may be
    /// available before it starts.
    pub(crate) fn link_candidates(&self, a: usize) -> impl Iterator<Item = usize> + '_ {
        let alpha = &self.assertions[a].assertion;
        let needed = alpha.start_value();
        let symbol = alpha.state_variable.state_variable;
        let latest_start = self.window(alpha.start).1;
        self.assertions
            .iter()
            .enumerate()
            .filter(move |&(b, pb)| {
                let beta = &pb.assertion;
                let Some(needed) = needed else {
                    return false;
                };
                if b == a
                    || beta.state_variable.state_variable != symbol
                    || pb.from_link
                    || !(beta.is_change() || pb.a_priori)
                {
                    return false;
                }
                let args_fit = beta
                    .state_variable
                    .args
                    .iter()
                    .zip(&alpha.state_variable.args)
                    .all(|(x, y)| self.may_equal(*x, *y));
                if !args_fit || !self.may_equal(beta.end_value(), needed) {
                    return false;
                }
                let earliest = self.window(self.available_from(b)).0;
                !matches!((earliest, latest_start), (Some(e), Some(l)) if e > l)
            })
            .map(|(b, _)| b)
    }

    /// The resolvers of open goal `a`: causal links, then commitments to
    /// open tasks (when goals commit), then new supporters (when goals
    /// commit, of actions that are not `motivated` only). A goal committed
    /// to a task that is now refined takes its supporter from that
    /// refinement: links from its assertions and commitments to its open
    /// subtasks only.
    fn supports(&mut self, a: usize, limit: usize) -> Vec<Resolver> {
        let alpha = &self.assertions[a].assertion;
        let Some(needed) = alpha.start_value() else {
            return Vec::new();
        };
        let symbol = alpha.state_variable.state_variable;
        let committed = self.assertions[a].committed_to;
        let mut out: Vec<Resolver> = self
            .link_candidates(a)
            .filter(|&b| committed.is_none_or(|t| self.descends_from(self.assertions[b].owner, t)))
            .take(limit)
            .map(|b| Resolver::Link {
                supporter: b,
                supported: a,
            })
            .collect();
        if self.goals_commit && out.len() < limit {
            let candidates: Vec<usize> = self
                .open_tasks()
                .into_iter()
                .filter(|&k| committed.is_none_or(|t| self.descends_from(self.tasks[k].owner, t)))
                .collect();
            let left = limit - out.len();
            let tasks =
                self.tasks_that_may_support(a, &candidates, left, &mut HashMap::new(), true);
            for task in tasks {
                out.push(Resolver::CommitToTask { task, supported: a });
            }
        }
        if committed.is_some() || out.len() >= limit {
            return out;
        }
        let alpha = &self.assertions[a].assertion;
        for &(template, change) in &self.prep.producers[symbol.index()] {
            // Goals that commit to tasks get a motivated action's change
            // only from a task's refinement (FAPE's downward-only insertion).
            if (self.goals_commit && self.is_motivated(template))
                || !self.may_get_motivated(template)
            {
                continue;
            }
            let ch = self.prep.chronicle(template);
            let Some(c) = ch.all_assertions().nth(change) else {
                continue;
            };
            let fits = c
                .state_variable
                .args
                .iter()
                .zip(&alpha.state_variable.args)
                .all(|(x, y)| self.template_term_fits(template, *x, *y))
                && self.template_term_fits(template, c.end_value(), needed);
            if fits {
                out.push(Resolver::InsertAction {
                    template,
                    change,
                    supported: a,
                });
            }
        }
        out
    }

    /// The unrefined tasks, in index order.
    pub(crate) fn open_tasks(&self) -> Vec<usize> {
        (0..self.tasks.len())
            .filter(|&k| self.tasks[k].refined_by.is_none())
            .collect()
    }

    /// Those of the unrefined tasks `candidates` some refinement of which
    /// may change the state variable of goal `a` early enough to support it
    /// (when goals wait by arguments: its ground state variable, and with
    /// `by_value` the value `a` needs, see [`PartialPlan::changed_keys`]), at
    /// most `limit`: the tasks it waits for, or (`by_value`) may be
    /// committed to.
    /// `sets` keeps each task's ground change set
    /// ([`PartialPlan::task_change_set`]) once built, for the goals of one
    /// listing.
    fn tasks_that_may_support(
        &mut self,
        a: usize,
        candidates: &[usize],
        limit: usize,
        sets: &mut TaskChangeSets,
        by_value: bool,
    ) -> Vec<usize> {
        if candidates.is_empty() {
            return Vec::new();
        }
        // The goal's keys, looked up at the first candidate in time.
        let mut keys: Option<Option<Vec<usize>>> = None;
        let mut out = Vec::new();
        for &k in candidates {
            if out.len() == limit {
                break;
            }
            if !self.may_change_in_time(k, a) {
                continue;
            }
            let goal_keys = keys.get_or_insert_with(|| {
                self.goals_wait_by_arguments
                    .then(|| self.changed_keys(a, by_value))
                    .flatten()
            });
            let may_change = match goal_keys {
                Some(keys) => {
                    !keys.is_empty()
                        && sets
                            .entry(k)
                            .or_insert_with(|| self.task_change_set(k))
                            .as_ref()
                            .is_none_or(|set| {
                                keys.iter()
                                    .any(|&bit| set[bit / 64] & (1 << (bit % 64)) != 0)
                            })
                }
                None => true,
            };
            if may_change {
                out.push(k);
            }
        }
        out
    }

    /// Whether some refinement of task `k` may change the state variable of
    /// goal `a` early enough to support it (its least change delay).
    pub(crate) fn may_change_in_time(&mut self, k: usize, a: usize) -> bool {
        let (sv, needed_at) = (self.symbol(a).index(), self.assertions[a].assertion.start);
        let t = &self.tasks[k];
        let (start, symbol) = (t.task.start, t.task.task.index());
        self.prep.task_change_delays[symbol][sv]
            .is_some_and(|delay| self.may_follow_by(start, needed_at, delay))
    }

    /// Whether an instance of `template` inserted outside the task network
    /// can still be part of a solution: its action is not `motivated`, or a
    /// task of it may come from an action that is not, or from refining a
    /// task that is open. Otherwise no chain of parents can ever motivate it.
    fn may_get_motivated(&self, template: Template) -> bool {
        let model = self.prep.model;
        let action = model.action(self.prep.action_of(template));
        let task = action.task.index();
        !action.motivated
            || self.prep.freely_motivated[task]
            || self.tasks.iter().any(|t| {
                t.refined_by.is_none() && self.prep.task_descendants[t.task.task.index()][task]
            })
    }

    /// Whether `template` is (a method of) a `motivated` action.
    fn is_motivated(&self, template: Template) -> bool {
        self.prep
            .model
            .action(self.prep.action_of(template))
            .motivated
    }

    /// Whether `resolver` inserts a `motivated` action as a supporter.
    pub(crate) fn inserts_motivated(&self, resolver: &Resolver) -> bool {
        matches!(resolver, Resolver::InsertAction { template, .. } if self.is_motivated(*template))
    }

    /// Whether `resolver` inserts a supporter whose supporting change gives
    /// the value it requires (`x == v :-> v`, one term on both sides): it
    /// supports the goal only if the plan needs its other effects.
    pub(crate) fn inserts_self_change(&self, resolver: &Resolver) -> bool {
        let Resolver::InsertAction {
            template, change, ..
        } = resolver
        else {
            return false;
        };
        self.prep
            .chronicle(*template)
            .all_assertions()
            .nth(*change)
            .is_some_and(|c| c.is_change() && c.start_value() == Some(c.end_value()))
    }

    /// Applies `resolver` in a new decision level and propagates. Returns
    /// `false`, leaving the plan as it was, when the result is inconsistent
    /// (or squeezes a contingent duration, unless controllability is ignored).
    pub fn apply(&mut self, resolver: &Resolver) -> bool {
        self.push();
        let done = match resolver {
            Resolver::Refine { task, template } => self.refine(*task, *template),
            Resolver::Link {
                supporter,
                supported,
            } => self.link(*supporter, *supported),
            Resolver::InsertAction {
                template,
                change,
                supported,
            } => self.insert_supporter(*template, *change, *supported),
            Resolver::Separate { constraints } => {
                constraints.iter().try_for_each(|c| self.add_constraint(c))
            }
            Resolver::Motivate { instance, task } => self.motivate(*instance, *task),
            Resolver::CommitToTask { task, supported } => self.commit(*supported, *task),
            Resolver::InsertParent {
                template,
                subtask,
                instance,
            } => self.insert_parent(*template, *subtask, *instance),
            Resolver::Bind { variable, value } => match self.prep.values.universe.index(*value) {
                Some(x) => self.bind(*variable as u32, x),
                None => Err(crate::state::Dead),
            },
        };
        let ok = done.and_then(|()| self.close()).is_ok();
        if !ok {
            self.undo();
        }
        ok
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::Controllability;

    /// The model of an ANML text, which must lower without errors.
    pub(crate) fn model(text: &str) -> chronicle::Model {
        let mut sources = anml_parser::Sources::new();
        let id = sources.add("test.anml", text);
        let lowered = chronicle::parse_and_lower(&sources, &[id]);
        assert!(
            lowered.diagnostics.iter().all(|d| !d.is_error()),
            "{:?}",
            lowered.diagnostics
        );
        lowered.model.expect("a model")
    }

    /// `go` and `trip` are motivated: only refining φ0's `trip(b)` brings a
    /// change of `at` to `b`.
    const TRIP: &str = "
        type Loc;
        instance Loc a, b;
        fluent Loc at;
        action go(Loc x, Loc y) { motivated; duration := 10; [all] at == x :-> y; };
        action trip(Loc y) {
          motivated;
          :decomposition { constant Loc x; [all] go(x, y); };
        };
        [start] at := a;
        [0, 10] trip(b);
        [20] at == b;
    ";

    /// φ0 of `m` as a plan whose goals commit to tasks and do not wait, and
    /// its one goal.
    fn committing(m: &chronicle::Model) -> (PartialPlan<'_>, usize) {
        let mut plan = PartialPlan::new(m, Controllability::Dynamic)
            .expect("supported")
            .expect("consistent");
        plan.set_goals_wait(false);
        plan.set_goals_commit(true);
        let goal = (0..plan.assertions().len())
            .find(|&a| plan.assertions()[a].needs_support)
            .expect("the goal");
        (plan, goal)
    }

    /// Asserts that the only resolver of open goal `goal` is its commitment
    /// to task 0 and applies it; the commitment.
    fn commit_to_first_task(plan: &mut PartialPlan<'_>, goal: usize) -> Resolver {
        let commit = Resolver::CommitToTask {
            task: 0,
            supported: goal,
        };
        assert_eq!(
            plan.resolvers(&Flaw::UnsupportedAssertion(goal)),
            vec![commit.clone()]
        );
        assert!(plan.apply(&commit));
        commit
    }

    /// A subtask that its method does not place after the task's start
    /// (`s : go(x, y);` alone) may change `at` at any time: the delay from
    /// `trip`'s start to its change of `at` has no lower bound, and adding
    /// `go`'s duration of 10 to it still gives none, so the commitment adds
    /// no ordering and applies (it failed when such a sum counted as a
    /// bound: docks-hier hier.1 was proved unsolvable so).
    #[test]
    fn a_commitment_to_a_task_whose_change_delay_is_unbounded_applies() {
        let m = model(&TRIP.replace("[all] go(x, y);", "s : go(x, y);"));
        let (mut plan, goal) = committing(&m);
        commit_to_first_task(&mut plan, goal);
    }

    /// With goals that commit, the goal `at == b` is not linked to a new
    /// action (`go` is motivated) but committed to the task that may bring
    /// its change; it is not listed again until the task is refined, then
    /// only what descends from that task may support it: a commitment to
    /// its subtask `go`, and once `go` is in, a link to `go`'s change.
    #[test]
    fn a_goal_committed_to_a_task_waits_for_it_and_then_commits_below_it() {
        let m = model(TRIP);
        let (mut plan, goal) = committing(&m);
        assert_eq!(
            plan.flaws(),
            vec![Flaw::UnsupportedAssertion(goal), Flaw::UnrefinedTask(0)]
        );
        let commit = commit_to_first_task(&mut plan, goal);
        assert_eq!(plan.flaws(), vec![Flaw::UnrefinedTask(0)]);
        // Refined, `trip` brings its subtask `go` (task 1): the goal may only
        // be committed further down (no link to φ0's `at`, no insertion).
        let refine = plan.resolvers(&Flaw::UnrefinedTask(0));
        assert_eq!(refine.len(), 1);
        assert!(plan.apply(&refine[0]));
        let down = Resolver::CommitToTask {
            task: 1,
            supported: goal,
        };
        assert_eq!(
            plan.resolvers(&Flaw::UnsupportedAssertion(goal)),
            vec![down.clone()]
        );
        assert!(plan.apply(&down));
        assert!(!plan.flaws().contains(&Flaw::UnsupportedAssertion(goal)));
        // Refined by `go`, whose change is the goal's only supporter.
        let go = plan.resolvers(&Flaw::UnrefinedTask(1));
        assert_eq!(go.len(), 1);
        assert!(plan.apply(&go[0]));
        assert!(plan.flaws().contains(&Flaw::UnsupportedAssertion(goal)));
        let supports = plan.resolvers(&Flaw::UnsupportedAssertion(goal));
        assert_eq!(supports.len(), 1, "{supports:?}");
        let Resolver::Link { supporter, .. } = supports[0] else {
            panic!("{supports:?}");
        };
        assert_eq!(plan.assertions()[supporter].owner, Some(1));
        // Undone, the goal is open again with its commitment as resolver.
        for _ in 0..4 {
            assert!(plan.undo());
        }
        assert_eq!(
            plan.resolvers(&Flaw::UnsupportedAssertion(goal)),
            vec![commit]
        );
    }

    /// A problem of the FAPE corpus: its domain file, then its problem file.
    pub(crate) fn corpus_model(folder: &str, domain: &str, problem: &str) -> chronicle::Model {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/corpus/fape/");
        let mut sources = anml_parser::Sources::new();
        let ids: Vec<_> = [domain, problem]
            .iter()
            .map(|f| {
                let path = format!("{dir}{folder}/{f}");
                let text = std::fs::read_to_string(&path).expect("corpus file");
                sources.add(path, text)
            })
            .collect();
        chronicle::parse_and_lower(&sources, &ids)
            .model
            .expect("a corpus model")
    }

    /// Draws of `0..n` (0 when `n` is 0) from a linear congruential
    /// generator started at `seed`.
    fn draws(mut seed: u64) -> impl FnMut(usize) -> usize {
        move |n| {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 33) as usize % n.max(1)
        }
    }

    /// φ0's partial plan of a corpus model.
    fn phi0_of(model: &chronicle::Model) -> PartialPlan<'_> {
        PartialPlan::new(model, Controllability::Dynamic)
            .expect("supported")
            .expect("consistent")
    }

    /// One step of a random walk: down a child drawn by `draw` (of any
    /// flaw, by any resolver), or back up a level when that child fails or
    /// one draw in `back` says so; `false` when no flaw is left.
    fn random_step(
        plan: &mut PartialPlan<'_>,
        draw: &mut impl FnMut(usize) -> usize,
        back: usize,
    ) -> bool {
        let flaws = plan.flaws();
        let Some(f) = flaws.get(draw(flaws.len())) else {
            return false;
        };
        let rs = plan.resolvers(f);
        let applied = match rs.get(draw(rs.len())) {
            Some(r) if draw(back) > 0 => plan.apply(r),
            _ => false,
        };
        if !applied {
            plan.undo();
        }
        true
    }

    /// `conflicts`, which rechecks only the pairs still open at the level
    /// above and those of new assertions, finds the pairs that checking every
    /// pair of a symbol's assertions finds, in the same order, at every node
    /// of random walks (children drawn at random, undoing a level now and
    /// then) down two corpus problems, one of them a long plan.
    #[test]
    fn conflicts_among_the_open_pairs_are_those_of_all_pairs() {
        let models = [
            ("docks", "docks-flat.dom.anml", "docks-flat.1.pb.anml"),
            (
                "turnandopen_ipc8-hier",
                "turnandopen_ipc8-hier.dom.anml",
                "turnandopen_ipc8-hier.p00.pb.anml",
            ),
        ];
        let (mut checked, mut found) = (0, 0);
        let mut draw = draws(11);
        for (folder, domain, problem) in models {
            let model = corpus_model(folder, domain, problem);
            let mut plan = phi0_of(&model);
            for step in 0..120 {
                let conflicts = plan.conflicts();
                let n = plan.assertions.len();
                let mut all = Vec::new();
                for i in 0..n {
                    for j in i + 1..n {
                        if plan.symbol(i) == plan.symbol(j)
                            && plan.unentailed_separations(i, j).is_some()
                        {
                            all.push((plan.symbol(i).index(), i, j));
                        }
                    }
                }
                all.sort_unstable();
                let all: Vec<_> = all.into_iter().map(|(_, i, j)| (i, j)).collect();
                assert_eq!(conflicts, all, "{problem}, step {step}");
                checked += 1;
                found += conflicts.len();
                if !random_step(&mut plan, &mut draw, 5) {
                    break;
                }
            }
        }
        assert!(
            checked > 200 && found > 100,
            "{checked} nodes, {found} pairs"
        );
    }

    /// `forced_threat` calls a threat forced only when `resolvers` offers
    /// one separation at most, and misses few of those (its searches are
    /// bounded by [`FORCED_CHECK_POPS`]), at every node of a depth-first
    /// search (first flaw, resolvers in order) of three corpus problems, 300
    /// nodes each.
    #[test]
    fn forced_threats_are_the_threats_with_one_resolver_at_most() {
        let models = [
            (
                "satellite_ipc8-hier",
                "satellite_ipc8-hier.dom.anml",
                "satellite_ipc8-hier.p01.pb.anml",
            ),
            ("docks", "docks-flat.dom.anml", "docks-flat.1.pb.anml"),
            (
                "blocks_ipc2",
                "blocks_ipc2.dom.anml",
                "blocks_ipc2.p04-1.pb.anml",
            ),
        ];
        let (mut threats, mut forced, mut missed) = (0, 0, 0);
        for (folder, domain, problem) in models {
            let model = corpus_model(folder, domain, problem);
            let mut plan = phi0_of(&model);
            // Per open level: the resolvers of its node and the next to try.
            let mut stack: Vec<(Vec<Resolver>, usize)> = Vec::new();
            let (mut visited, mut expand) = (0, true);
            while visited < 300 {
                if expand {
                    visited += 1;
                    let flaws = plan.flaws();
                    for f in &flaws {
                        if let Flaw::ConflictingAssertions(i, j) = *f {
                            let n = plan.resolvers(f).len();
                            let told = plan.forced_threat(i, j);
                            assert!(!told || n <= 1, "{problem}: {f:?}");
                            threats += 1;
                            forced += usize::from(n <= 1);
                            missed += usize::from(n <= 1 && !told);
                        }
                    }
                    let Some(f) = flaws.first() else { break };
                    let rs = plan.resolvers(f);
                    stack.push((rs, 0));
                }
                let Some((rs, next)) = stack.last_mut() else {
                    break;
                };
                if *next < rs.len() {
                    let r = rs[*next].clone();
                    *next += 1;
                    expand = plan.apply(&r);
                } else {
                    stack.pop();
                    plan.undo();
                    expand = false;
                }
            }
        }
        assert!(
            threats > 2000 && forced > 50 && missed * 10 <= forced,
            "{threats} threats, {forced} forced, {missed} of them missed"
        );
    }

    /// What a state looks like to the search: its flaws, each one's
    /// resolvers, and the window of each assertion's start and end.
    type Signature = (Vec<(Flaw, Vec<Resolver>)>, Vec<(Option<i64>, Option<i64>)>);

    fn signature(plan: &mut PartialPlan<'_>) -> Signature {
        let flaws = plan.flaws();
        let resolvers = flaws
            .into_iter()
            .map(|f| {
                let rs = plan.resolvers(&f);
                (f, rs)
            })
            .collect();
        let windows = (0..plan.assertions.len())
            .flat_map(|i| {
                let a = plan.assertions[i].assertion.clone();
                [plan.window(a.start), plan.window(a.end)]
            })
            .collect();
        (resolvers, windows)
    }

    /// The first threat of the listing with at most one separation, and
    /// that separation.
    fn first_forced_threat(plan: &mut PartialPlan<'_>) -> Option<Option<Resolver>> {
        plan.flaws().into_iter().find_map(|f| {
            let Flaw::ConflictingAssertions(..) = f else {
                return None;
            };
            let mut rs = plan.resolvers(&f);
            (rs.len() <= 1).then(|| rs.pop())
        })
    }

    /// Separating every forced threat of a listing in one pass
    /// (`separate_forced_threats`, then listing again until no threat is
    /// forced) reaches the plan that separating the first forced threat,
    /// one at a time, reaches: the same dead ends, and otherwise the same
    /// flaws, resolvers and assertion windows, at every node of random
    /// walks down two corpus problems whose plans are mostly such threats.
    #[test]
    fn forced_threats_separated_in_passes_leave_the_plan_of_one_at_a_time() {
        let models = [
            (
                "pipesworld_ipc4_deadlines",
                "pipesworld_ipc4_deadlines.dom.anml",
                "pipesworld_ipc4_deadlines.p02_p02_net1_b6_g4_dl.pb.anml",
            ),
            ("docks", "docks-flat.dom.anml", "docks-flat.1.pb.anml"),
        ];
        let (mut compared, mut separated, mut dead) = (0, 0, 0);
        let mut draw = draws(5);
        for (folder, domain, problem) in models {
            let model = corpus_model(folder, domain, problem);
            let mut plan = phi0_of(&model);
            for step in 0..150 {
                // One at a time.
                let mut levels = 0;
                let one_alive = loop {
                    match first_forced_threat(&mut plan) {
                        None => break true,
                        Some(Some(r)) if plan.apply(&r) => levels += 1,
                        Some(_) => break false,
                    }
                };
                let one = one_alive.then(|| signature(&mut plan));
                for _ in 0..levels {
                    plan.undo();
                }
                // In passes.
                let mut applied = Vec::new();
                let pass_alive = loop {
                    let Some(first) = first_forced_threat(&mut plan) else {
                        break true;
                    };
                    let before = applied.len();
                    let flaws = plan.flaws();
                    if !plan.separate_forced_threats(&flaws, &mut applied) {
                        break false;
                    }
                    // As the search does when the pass's bounded count
                    // missed the threat.
                    if applied.len() == before {
                        match first {
                            Some(r) if plan.apply(&r) => applied.push(r),
                            _ => break false,
                        }
                    }
                };
                let pass = pass_alive.then(|| signature(&mut plan));
                assert_eq!(one_alive, pass_alive, "{problem}, step {step}");
                assert!(one == pass, "{problem}, step {step}");
                compared += 1;
                separated += applied.len();
                dead += usize::from(!one_alive);
                for _ in 0..applied.len() {
                    plan.undo();
                }
                if !random_step(&mut plan, &mut draw, 6) {
                    break;
                }
            }
        }
        assert!(
            compared > 200 && separated > 100 && dead > 0,
            "{compared} nodes, {separated} forced separations, {dead} dead ends"
        );
    }
}
