//! A sequential plan as a guide for TemPlan on a problem without tasks.
//!
//! The plan-space search of a long flat problem (driverlog_ipc8 p03: 16
//! packages, 7 trucks, 7 drivers, some 130 actions) spends its nodes on
//! thousands of possible threats between the assertions of actions whose
//! drivers and trucks are still unbound. A forward search over the ground
//! actions, one at a time (each action's conditions hold in the state
//! before it, its changes give the state after it), finds such plans in a
//! few hundred expansions: greedy best-first on the FF heuristic (the size
//! of a relaxed plan extracted from h_add's best supporters, Hoffmann &
//! Nebel 2001), with helpful actions in a second, preferred queue and
//! evaluation deferred to expansion (Richter & Helmert 2009).
//!
//! Its plan is then lifted into the partial plan ([`PartialPlan::lift`]):
//! every action instantiated with its ground arguments, every condition and
//! goal linked to its establisher in the sequence, and every threat
//! separated by the disjunct that the sequence's own schedule satisfies.
//! What comes out is a partial-order plan that TemPlan's flaws check like
//! any other (the search accepts it only when it has no flaw left and its
//! STNU is controllable); the sequence only chose its resolvers. A
//! sequence that the temporal semantics reject (required concurrency,
//! timed events, deadlines that even its partial order misses) fails to
//! lift, and the search that asked for it gives up without any claim about
//! the problem.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::rc::Rc;

use chronicle::{ActionId, Constraint, Term};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use crate::Flaw;
use crate::heuristic::{Budget, primitive_groundings};
use crate::state::{Dead, PartialPlan, Template};

/// No value (a ground state variable φ0 does not initialise).
const UNKNOWN: u32 = u32::MAX;

/// The most nodes the forward search keeps; beyond it, it gives up.
const MAX_NODES: usize = 2_000_000;

/// The most open entries (32 bytes each) it keeps: with many applicable
/// actions per state the queues outgrow the nodes.
const MAX_OPEN: usize = 30_000_000;

/// The expansions the preferred queue gets in a row each time the
/// heuristic reaches a new least value (Richter & Helmert's boost).
const PREFERRED_BOOST: u32 = 1_000;

/// A ground action, sequentially: its conditions hold in the state before
/// it, its changes give the state after it.
#[derive(Debug)]
struct GroundStep {
    action: ActionId,
    /// The value of each variable of the action's chronicle.
    values: Vec<u32>,
    /// Condition fluents (indices into [`SequentialProblem::fluents`]).
    conditions: Vec<u32>,
}

/// A flat problem as a sequential planning problem over ground state
/// variables (indices) and their values.
#[derive(Debug)]
pub(crate) struct SequentialProblem {
    steps: Vec<GroundStep>,
    /// Per fluent: its ground state variable and value.
    fluents: Vec<(u32, u32)>,
    /// Per ground state variable and value: its fluent.
    fluent_of: HashMap<(u32, u32), u32>,
    /// Per fluent: the steps that have it as a condition.
    consumers: Lists,
    /// Per step: its effect fluents (contiguous: the relaxation reads them
    /// for every step it reaches).
    step_effects: Lists,
    /// Per step: the number of its conditions.
    condition_counts: Vec<u32>,
    /// Per fluent: the steps whose first condition it is.
    first_condition: Vec<Vec<u32>>,
    /// Steps without conditions.
    unconditional: Vec<u32>,
    initial: Vec<u32>,
    goals: Vec<u32>,
    /// Per fluent: whether it is a goal.
    is_goal: Vec<bool>,
}

impl SequentialProblem {
    /// The sequential problem of the partial plan `root` (φ0), or `None`
    /// when φ0 is not a flat problem of an initial state and final goals
    /// (tasks, actions, timed events, goals on unbound or changing state
    /// variables), when some action is `motivated`, or when grounding is
    /// capped.
    pub(crate) fn new(root: &PartialPlan<'_>) -> Option<SequentialProblem> {
        let prep = &root.prep;
        let model = prep.model;
        if !root.tasks.is_empty()
            || !root.instances.is_empty()
            || model.actions().iter().any(|a| a.motivated)
        {
            return None;
        }
        let mut variables: HashMap<(usize, Vec<u32>), u32> = HashMap::default();
        let mut fluent_of: HashMap<(u32, u32), u32> = HashMap::default();
        let mut fluents: Vec<(u32, u32)> = Vec::new();
        let mut variable = |sv: usize, args: Vec<u32>| -> u32 {
            let n = variables.len() as u32;
            *variables.entry((sv, args)).or_insert(n)
        };
        let mut fluent = |var: u32, value: u32, fluents: &mut Vec<(u32, u32)>| -> u32 {
            *fluent_of.entry((var, value)).or_insert_with(|| {
                fluents.push((var, value));
                fluents.len() as u32 - 1
            })
        };
        // φ0: assignments at its start, and goals.
        let mut initial: Vec<(u32, u32)> = Vec::new();
        let mut goals = Vec::new();
        for (i, a) in root.assertions.iter().enumerate() {
            let ta = &a.assertion;
            let (sv, args) = root.ground_state_variable(i)?;
            let var = variable(sv, args);
            if a.needs_support {
                if ta.is_change() {
                    return None;
                }
                let value = root.bindings.value(root.arg(ta.start_value()?))?;
                goals.push(fluent(var, value, &mut fluents));
            } else {
                let at = root.available_from(i);
                if root.window(at) != (Some(0), Some(0)) {
                    return None;
                }
                let value = root.bindings.value(root.arg(ta.end_value()))?;
                initial.push((var, value));
            }
        }
        // Ground actions, among the reachable groundings when known.
        let mut steps = Vec::new();
        let mut effects_of: Vec<Vec<u32>> = Vec::new();
        let mut budget = Budget::full();
        let action_domains = prep.action_domains();
        for (i, groundings) in
            primitive_groundings(model, &prep.values, action_domains, &mut budget)?
        {
            let template = &model.actions()[i];
            let id = model.action_by_name(&template.name)?;
            let ch = &template.chronicle;
            let reachable = prep.reach.as_ref().and_then(|r| r.groundings[i].as_ref());
            for values in groundings {
                let params: Vec<u32> = template
                    .parameters
                    .iter()
                    .map(|p| values[p.index()])
                    .collect();
                if reachable.is_some_and(|rows| rows.binary_search(&params).is_err()) {
                    continue;
                }
                let term = |t: Term| match t {
                    Term::Var(v) => Some(values[v.index()]),
                    Term::Value(x) => prep.values.universe.index(x),
                };
                let key = |a: &chronicle::TemporalAssertion| -> Option<(usize, Vec<u32>)> {
                    let args: Option<Vec<u32>> =
                        a.state_variable.args.iter().map(|&t| term(t)).collect();
                    Some((a.state_variable.state_variable.index(), args?))
                };
                // The action's own assignments (S_T) give their values to
                // its conditions on them.
                let assigned: Vec<(usize, Vec<u32>)> =
                    ch.supported.iter().filter_map(&key).collect();
                let mut conditions = Vec::new();
                let mut effects = Vec::new();
                let mut ok = true;
                for a in &ch.assertions {
                    let (Some(k), Some(v)) = (key(a), a.start_value()) else {
                        ok &= a.start_value().is_none();
                        continue;
                    };
                    if !a.is_change() && assigned.contains(&k) {
                        continue;
                    }
                    let Some(v) = term(v) else {
                        ok = false;
                        continue;
                    };
                    let var = variable(k.0, k.1);
                    conditions.push(fluent(var, v, &mut fluents));
                }
                for a in ch.all_assertions() {
                    if !(a.is_change() || ch.supported.contains(a)) {
                        continue;
                    }
                    let (Some(k), Some(v)) = (key(a), term(a.end_value())) else {
                        ok = false;
                        continue;
                    };
                    let var = variable(k.0, k.1);
                    effects.push(fluent(var, v, &mut fluents));
                }
                if ok {
                    conditions.sort_unstable();
                    conditions.dedup();
                    steps.push(GroundStep {
                        action: id,
                        values,
                        conditions,
                    });
                    effects_of.push(effects);
                }
            }
        }
        let mut state = vec![UNKNOWN; variables.len()];
        for (var, value) in initial {
            state[var as usize] = value;
        }
        let mut consumers: Vec<Vec<u32>> = vec![Vec::new(); fluents.len()];
        let mut first_condition = vec![Vec::new(); fluents.len()];
        let mut unconditional = Vec::new();
        for (s, step) in steps.iter().enumerate() {
            for &f in &step.conditions {
                consumers[f as usize].push(s as u32);
            }
            match step.conditions.first() {
                Some(&f) => first_condition[f as usize].push(s as u32),
                None => unconditional.push(s as u32),
            }
        }
        goals.sort_unstable();
        goals.dedup();
        let mut is_goal = vec![false; fluents.len()];
        for &g in &goals {
            is_goal[g as usize] = true;
        }
        let step_effects = Lists::new(&effects_of);
        let condition_counts = steps.iter().map(|s| s.conditions.len() as u32).collect();
        Some(SequentialProblem {
            steps,
            fluents,
            fluent_of,
            consumers: Lists::new(&consumers),
            step_effects,
            condition_counts,
            first_condition,
            unconditional,
            initial: state,
            goals,
            is_goal,
        })
    }

    /// The sequence without step `k`, and without each later step whose
    /// conditions no longer hold when its turn comes; `None` unless it
    /// still ends in a state of the goals.
    fn without_step(&self, steps: &[u32], k: usize) -> Option<Vec<u32>> {
        let mut state = self.initial.clone();
        let mut kept = Vec::with_capacity(steps.len());
        for (i, &s) in steps.iter().enumerate() {
            let step = &self.steps[s as usize];
            if i == k || !step.conditions.iter().all(|&f| self.holds(&state, f)) {
                continue;
            }
            for &f in self.step_effects.get(s) {
                let (var, value) = self.fluents[f as usize];
                state[var as usize] = value;
            }
            kept.push(s);
        }
        self.goals
            .iter()
            .all(|&g| self.holds(&state, g))
            .then_some(kept)
    }

    /// A valid sequence without the steps it reaches its goals without
    /// (Nakhost & Müller's action elimination, 2010): each step in turn is
    /// left out, with the later ones that then lose a condition, if the
    /// rest still reaches the goals; a greedy search adds moves there and
    /// back.
    fn without_redundant(&self, mut steps: Vec<u32>) -> Vec<u32> {
        let mut k = 0;
        while k < steps.len() {
            match self.without_step(&steps, k) {
                Some(shorter) => steps = shorter,
                None => k += 1,
            }
        }
        steps
    }

    fn holds(&self, state: &[u32], f: u32) -> bool {
        let (var, value) = self.fluents[f as usize];
        state[var as usize] == value
    }

    /// The fluents that hold in `state`, by ground state variable (those
    /// of its values that some action or goal mentions).
    fn present(&self, state: &[u32]) -> Vec<u32> {
        state
            .iter()
            .enumerate()
            .filter(|&(_, &value)| value != UNKNOWN)
            .filter_map(|(var, &value)| self.fluent_of.get(&(var as u32, value)).copied())
            .collect()
    }
}

/// Lists of indices, one per index, stored contiguously.
#[derive(Debug)]
struct Lists {
    /// Where each list starts in `items` (one more entry than lists).
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Lists {
    fn new<'a>(lists: impl IntoIterator<Item = &'a Vec<u32>>) -> Lists {
        let mut starts = vec![0];
        let mut items = Vec::new();
        for l in lists {
            items.extend_from_slice(l);
            starts.push(items.len() as u32);
        }
        Lists { starts, items }
    }

    fn get(&self, i: u32) -> &[u32] {
        let i = i as usize;
        &self.items[self.starts[i] as usize..self.starts[i + 1] as usize]
    }
}

/// One node of the forward search: a state, and how it was reached.
#[derive(Debug)]
struct ForwardNode {
    state: Rc<[u32]>,
    parent: u32,
    step: u32,
}

/// An open entry: the parent's heuristic value (evaluation is deferred to
/// expansion), the order it was pushed in, the parent and the step.
type OpenEntry = Reverse<(u64, u64, u32, u32)>;

/// What one expansion of the forward search found.
pub(crate) enum ForwardStep {
    /// The search goes on.
    Open,
    /// A sequence of ground actions reaching the goals: each one's action
    /// and the values of its chronicle's variables.
    Found(Vec<(ActionId, Vec<u32>)>),
    /// No state is left (or a cap on nodes or open entries was reached): no
    /// sequential plan found.
    Exhausted,
}

/// The greatest h_add cost the relaxation tells apart (more saturates):
/// costs index its bucket queue, and sums of costs may grow exponentially
/// with the depth of conjunctive conditions.
const MAX_RELAXED_COST: u64 = 1 << 16;

/// Scratch space of the FF heuristic, reused across evaluations.
#[derive(Debug, Default)]
struct Relaxation {
    /// Dial's bucket queue of the relaxation: `buckets[c]` the fluents
    /// reached at cost `c` (costs are integers, each popped cost at least
    /// the previous one).
    buckets: Vec<Vec<u32>>,
    /// One more than the greatest cost queued by the current (or last)
    /// evaluation: the buckets it takes (those above are empty), and those
    /// the next one empties first.
    used: usize,
    cost: Vec<u64>,
    best: Vec<u32>,
    unmet: Vec<u32>,
    sum: Vec<u64>,
    marked: Vec<bool>,
    done: Vec<bool>,
}

impl Relaxation {
    /// Queues fluent `f` at `cost` (already saturated).
    fn queue(&mut self, cost: u64, f: u32) {
        let c = cost as usize;
        if self.buckets.len() <= c {
            self.buckets.resize_with(c + 1, Vec::new);
        }
        self.buckets[c].push(f);
        self.used = self.used.max(c + 1);
    }
}

/// Greedy best-first search with deferred evaluation and helpful actions
/// over a [`SequentialProblem`], one expansion per [`step`](Self::step).
#[derive(Debug)]
pub(crate) struct ForwardSearch {
    problem: SequentialProblem,
    nodes: Vec<ForwardNode>,
    seen: HashSet<Rc<[u32]>>,
    regular: BinaryHeap<OpenEntry>,
    preferred: BinaryHeap<OpenEntry>,
    pushed: u64,
    best_h: u64,
    boost: u32,
    turn: bool,
    scratch: Relaxation,
    /// Elementary operations done so far (see [`work`](Self::work)).
    operations: u64,
}

impl ForwardSearch {
    pub(crate) fn new(problem: SequentialProblem) -> ForwardSearch {
        let initial: Rc<[u32]> = problem.initial.clone().into();
        let mut search = ForwardSearch {
            problem,
            nodes: Vec::new(),
            seen: HashSet::default(),
            regular: BinaryHeap::new(),
            preferred: BinaryHeap::new(),
            pushed: 0,
            best_h: u64::MAX,
            boost: 0,
            turn: false,
            scratch: Relaxation::default(),
            operations: 0,
        };
        search.seen.insert(Rc::clone(&initial));
        search.nodes.push(ForwardNode {
            state: Rc::clone(&initial),
            parent: u32::MAX,
            step: u32::MAX,
        });
        search.expand_node(0);
        search
    }

    /// The work done, in units of [`PartialPlan::work`] (68 to 87 ns):
    /// elementary operations (queue operations, conditions checked, fluents
    /// relaxed) take 6.4 to 7.4 ns each (driverlog p03 and p05 alone,
    /// session 28), so eleven make a unit.
    pub(crate) fn work(&self) -> u64 {
        self.operations / 11
    }

    /// Expands the next open entry.
    pub(crate) fn step(&mut self) -> ForwardStep {
        if self.nodes.len() >= MAX_NODES || self.regular.len() + self.preferred.len() >= MAX_OPEN {
            return ForwardStep::Exhausted;
        }
        let take_preferred = !self.preferred.is_empty() && (self.boost > 0 || self.turn);
        self.turn = !self.turn;
        let entry = if take_preferred {
            self.boost = self.boost.saturating_sub(1);
            self.preferred.pop()
        } else {
            self.regular.pop().or_else(|| self.preferred.pop())
        };
        let Some(Reverse((_, _, parent, step))) = entry else {
            return ForwardStep::Exhausted;
        };
        self.operations += 1;
        let mut state = self.nodes[parent as usize].state.to_vec();
        for &f in self.problem.step_effects.get(step) {
            let (var, value) = self.problem.fluents[f as usize];
            state[var as usize] = value;
        }
        let state: Rc<[u32]> = state.into();
        if !self.seen.insert(Rc::clone(&state)) {
            return ForwardStep::Open;
        }
        let node = self.nodes.len() as u32;
        self.nodes.push(ForwardNode {
            state,
            parent,
            step,
        });
        if self
            .problem
            .goals
            .iter()
            .all(|&g| self.problem.holds(&self.nodes[node as usize].state, g))
        {
            return ForwardStep::Found(self.sequence(node));
        }
        self.expand_node(node);
        ForwardStep::Open
    }

    /// The steps from the initial state to `node`, without those the
    /// sequence reaches its goals without ([`SequentialProblem::without_redundant`]).
    fn sequence(&self, mut node: u32) -> Vec<(ActionId, Vec<u32>)> {
        let mut steps = Vec::new();
        while self.nodes[node as usize].parent != u32::MAX {
            steps.push(self.nodes[node as usize].step);
            node = self.nodes[node as usize].parent;
        }
        steps.reverse();
        self.problem
            .without_redundant(steps)
            .into_iter()
            .map(|k| {
                let s = &self.problem.steps[k as usize];
                (s.action, s.values.clone())
            })
            .collect()
    }

    /// The steps applicable in `state`, whose fluents are `present`, in
    /// index order.
    fn applicable(&mut self, state: &[u32], present: &[u32]) -> Vec<u32> {
        let p = &self.problem;
        let mut applicable = Vec::new();
        let mut check = |s: u32, ops: &mut u64| {
            let step = &p.steps[s as usize];
            *ops += step.conditions.len() as u64;
            if step.conditions.iter().all(|&f| p.holds(state, f)) {
                applicable.push(s);
            }
        };
        let mut ops = 0;
        for &s in &p.unconditional {
            check(s, &mut ops);
        }
        for &f in present {
            for &s in &p.first_condition[f as usize] {
                check(s, &mut ops);
            }
        }
        self.operations += ops;
        applicable.sort_unstable();
        applicable
    }

    /// Evaluates `node` and pushes its applicable steps (the helpful ones
    /// into the preferred queue too); nothing when the goals are
    /// unreachable from it.
    fn expand_node(&mut self, node: u32) {
        let state = Rc::clone(&self.nodes[node as usize].state);
        let present = self.problem.present(&state);
        let Some((h, helpful)) = self.ff(&present) else {
            return;
        };
        if h < self.best_h {
            self.best_h = h;
            self.boost += PREFERRED_BOOST;
        }
        for s in self.applicable(&state, &present) {
            self.pushed += 1;
            let entry = Reverse((h, self.pushed, node, s));
            if helpful.contains(&s) {
                self.preferred.push(entry);
            }
            self.regular.push(entry);
        }
    }

    /// The FF heuristic of the state whose fluents are `present` (the
    /// number of actions of a relaxed plan read off h_add's best supporters)
    /// and the helpful actions (those of the relaxed plan applicable in
    /// it); `None` when some goal is unreachable even relaxed.
    fn ff(&mut self, present: &[u32]) -> Option<(u64, HashSet<u32>)> {
        let p = &self.problem;
        let r = &mut self.scratch;
        let (nf, ns) = (p.fluents.len(), p.steps.len());
        r.cost.clear();
        r.cost.resize(nf, u64::MAX);
        r.best.clear();
        r.best.resize(nf, u32::MAX);
        r.sum.clear();
        r.sum.resize(ns, 0);
        r.unmet.clear();
        r.unmet.extend_from_slice(&p.condition_counts);
        let mut ops = (nf + ns) as u64 / 8;
        for b in &mut r.buckets[..r.used] {
            b.clear();
        }
        r.used = 0;
        for &f in present {
            r.cost[f as usize] = 0;
            r.queue(0, f);
        }
        let relax = |s: u32, cost: u64, r: &mut Relaxation| {
            let cost = cost.min(MAX_RELAXED_COST);
            for &e in p.step_effects.get(s) {
                if cost < r.cost[e as usize] {
                    r.cost[e as usize] = cost;
                    r.best[e as usize] = s;
                    r.queue(cost, e);
                }
            }
        };
        for &s in &p.unconditional {
            relax(s, 1, r);
        }
        // Each fluent is taken once at its final cost (it is queued again
        // only when its cost goes down), the fluents of a cost in index
        // order as a heap of `(cost, fluent)` would pop them. A cost's
        // bucket grows while it is taken only at the saturated cost (every
        // step costs 1 more than its conditions): it is then taken again.
        let mut goals_left = p.goals.len();
        let mut c = 0;
        'relaxation: while c < r.used {
            let mut bucket = std::mem::take(&mut r.buckets[c]);
            bucket.sort_unstable();
            for &f in &bucket {
                ops += 1;
                if c as u64 > r.cost[f as usize] {
                    continue;
                }
                if p.is_goal[f as usize] {
                    goals_left -= 1;
                    if goals_left == 0 {
                        break 'relaxation;
                    }
                }
                let cost = c as u64;
                for &s in p.consumers.get(f) {
                    ops += 1;
                    let k = s as usize;
                    r.sum[k] = r.sum[k].saturating_add(cost);
                    r.unmet[k] -= 1;
                    if r.unmet[k] == 0 {
                        relax(s, r.sum[k].saturating_add(1), r);
                    }
                }
            }
            bucket.clear();
            if r.buckets[c].is_empty() {
                r.buckets[c] = bucket;
                c += 1;
            }
        }
        self.operations += ops;
        if p.goals.iter().any(|&g| r.cost[g as usize] == u64::MAX) {
            return None;
        }
        // The relaxed plan: best supporters, from the goals back.
        r.marked.clear();
        r.marked.resize(ns, false);
        let mut h = 0;
        let mut helpful = HashSet::default();
        let mut todo: Vec<u32> = p.goals.clone();
        r.done.clear();
        r.done.resize(nf, false);
        while let Some(f) = todo.pop() {
            if std::mem::replace(&mut r.done[f as usize], true) || r.cost[f as usize] == 0 {
                continue;
            }
            let s = r.best[f as usize];
            if s == u32::MAX || std::mem::replace(&mut r.marked[s as usize], true) {
                continue;
            }
            h += 1;
            let conditions = &p.steps[s as usize].conditions;
            if conditions.iter().all(|&c| r.cost[c as usize] == 0) {
                helpful.insert(s);
            }
            todo.extend(conditions.iter().copied());
        }
        Some((h, helpful))
    }
}

impl PartialPlan<'_> {
    /// Turns the sequence `steps` into the partial plan (see the module
    /// doc): on φ0's plan, with no decision level open, instantiates each
    /// step's action with its values, links every open goal and condition
    /// to its establisher in the sequence, and separates every threat by a
    /// disjunct the sequence's schedule satisfies. `Err` when the sequence
    /// does not fit the temporal model; the plan is then unusable.
    pub(crate) fn lift(&mut self, steps: &[(ActionId, Vec<u32>)]) -> Result<(), Dead> {
        let mut instances = Vec::with_capacity(steps.len());
        for (action, values) in steps {
            let k = self.instantiate(Template::Action(*action), None, None, None)?;
            let renaming = self.instances[k].renaming.variables.clone();
            for (v, &x) in renaming.iter().zip(values) {
                self.bind(v.index() as u32, x)?;
            }
            instances.push(k);
        }
        self.close()?;
        // The sequence's schedule: each action one instant after the
        // previous one's end, its own timepoints at their least offsets
        // from its start (the instances are not yet ordered, so their
        // earliest times are those offsets), φ0's start at 0 and φ0's
        // other timepoints after the last action: the goals hold in the
        // sequence's final state, and whether they do so by their times is
        // the network's to say once the links are in.
        let n = self.stn_of.len();
        let after = |plan: &Self, t: chronicle::TimepointId| {
            plan.stn.earliest(plan.stn_of[t.index()]).ok_or(Dead)
        };
        let mut schedule = vec![0; n];
        let mut base = 0;
        let mut placed = vec![false; n];
        for &k in &instances {
            let inst = &self.instances[k];
            let start = after(self, inst.start)?;
            for &t in &inst.renaming.timepoints {
                schedule[t.index()] = base + after(self, t)? - start;
                placed[t.index()] = true;
            }
            base = schedule[inst.end.index()] + 1;
        }
        let origin = self.chronicle.start.index();
        for t in 0..n {
            if !placed[t] && t != origin {
                schedule[t] = base;
            }
        }
        let links = self.establishers(&schedule)?;
        for (supporter, supported) in links {
            self.link(supporter, supported)?;
        }
        self.close()?;
        // Threats, each by the first separation the schedule satisfies,
        // all those listed at once (one that an earlier separation resolved
        // is passed over), until none is left.
        loop {
            let flaws = self.flaws();
            if flaws.is_empty() {
                return Ok(());
            }
            for flaw in flaws {
                let Flaw::ConflictingAssertions(i, j) = flaw else {
                    return Err(Dead);
                };
                let Some(disjuncts) = self.separations(i, j) else {
                    continue;
                };
                let chosen = disjuncts
                    .into_iter()
                    .find(|d| d.iter().all(|c| self.holds_at(&schedule, c)))
                    .ok_or(Dead)?;
                for c in &chosen {
                    self.add_constraint(c)?;
                }
            }
            self.close()?;
        }
    }

    /// For each assertion that needs support, the latest change (or a
    /// priori assertion) of its ground state variable available by its
    /// start in `schedule` (for a goal of φ0, the latest of all); `Err`
    /// when that one gives another value.
    fn establishers(&self, schedule: &[i64]) -> Result<Vec<(usize, usize)>, Dead> {
        let at = |t: chronicle::Time| schedule[t.timepoint.index()] + t.offset;
        let keys: Vec<Option<(usize, Vec<u32>)>> = (0..self.assertions.len())
            .map(|i| self.ground_state_variable(i))
            .collect();
        let mut links = Vec::new();
        for (i, a) in self.assertions.iter().enumerate() {
            if !a.needs_support || a.link.is_some() {
                continue;
            }
            let key = keys[i].as_ref().ok_or(Dead)?;
            let needed = a.assertion.start_value().ok_or(Dead)?;
            // A goal of φ0 holds in the sequence's final state, whatever
            // its time.
            let start = match a.owner {
                Some(_) => at(a.assertion.start),
                None => i64::MAX,
            };
            let supporter = (0..self.assertions.len())
                .filter(|&j| j != i && keys[j].as_ref() == Some(key))
                .filter(|&j| {
                    let b = &self.assertions[j];
                    b.assertion.is_change() || b.a_priori
                })
                .map(|j| {
                    (
                        at(self.available_from(j)),
                        self.assertions[j].assertion.is_change(),
                        j,
                    )
                })
                .filter(|&(t, ..)| t <= start)
                .max()
                .ok_or(Dead)?
                .2;
            let value = |t: Term| self.bindings.value(self.arg(t));
            if value(self.assertions[supporter].assertion.end_value()) != value(needed) {
                return Err(Dead);
            }
            links.push((supporter, i));
        }
        Ok(links)
    }

    /// Assertion `i`'s ground state variable (its symbol's index, its
    /// arguments' values), once its arguments are bound.
    fn ground_state_variable(&self, i: usize) -> Option<(usize, Vec<u32>)> {
        let a = &self.assertions[i].assertion;
        let args: Option<Vec<u32>> = a
            .state_variable
            .args
            .iter()
            .map(|&t| self.bindings.value(self.arg(t)))
            .collect();
        Some((a.state_variable.state_variable.index(), args?))
    }

    /// Whether constraint `c` holds when every timepoint is at its time in
    /// `schedule` (binding constraints: whether they are entailed).
    fn holds_at(&mut self, schedule: &[i64], c: &Constraint) -> bool {
        match c {
            Constraint::Temporal(t) => {
                let d = schedule[t.to.index()] - schedule[t.from.index()];
                let lo = t.min.and_then(|m| self.delay_bounds(m).0);
                let hi = t.max.and_then(|m| self.delay_bounds(m).1);
                lo.is_none_or(|l| d >= l) && hi.is_none_or(|h| d <= h)
            }
            _ => self.entails(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flaws::tests::model;

    /// Two robots on a line `a – b – c` (`road` both ways): `r1` must reach
    /// `c`, `r2` `b`.
    const LINE: &str = "
        type Loc;
        type Bot with { fluent Loc at; };
        constant boolean road(Loc x, Loc y);
        instance Loc a, b, c;
        instance Bot r1, r2;
        road(a, b) := true; road(b, a) := true;
        road(b, c) := true; road(c, b) := true;
        action go(Bot r, Loc x, Loc y) {
          duration := 10;
          road(x, y) == true;
          [all] r.at == x :-> y;
        };
        [start] r1.at := a;
        [start] r2.at := a;
        [end] r1.at == c;
        [end] r2.at == b;
    ";

    fn root(m: &chronicle::Model) -> PartialPlan<'_> {
        PartialPlan::new(m, crate::Controllability::None)
            .expect("supported")
            .expect("consistent")
    }

    /// The forward search until it answers, with the names of its steps.
    fn sequence(plan: &PartialPlan<'_>) -> Option<Vec<(ActionId, Vec<u32>)>> {
        let mut search = ForwardSearch::new(SequentialProblem::new(plan)?);
        loop {
            match search.step() {
                ForwardStep::Open => {}
                ForwardStep::Found(steps) => return Some(steps),
                ForwardStep::Exhausted => return None,
            }
        }
    }

    fn names(plan: &PartialPlan<'_>, steps: &[(ActionId, Vec<u32>)]) -> Vec<String> {
        let m = plan.prep.model;
        steps
            .iter()
            .map(|(a, values)| {
                let action = m.action(*a);
                let args: Vec<String> = action
                    .parameters
                    .iter()
                    .map(|p| match plan.prep.values.value(values[p.index()]) {
                        chronicle::Value::Object(o) => m.object(o).name.clone(),
                        v => format!("{v:?}"),
                    })
                    .collect();
                format!("{}({})", action.name, args.join(", "))
            })
            .collect()
    }

    #[test]
    fn the_forward_search_finds_the_shortest_sequence_on_a_line() {
        let m = model(LINE);
        let plan = root(&m);
        let steps = sequence(&plan).expect("a sequence");
        let mut got = names(&plan, &steps);
        got.sort();
        assert_eq!(got, ["go(r1, a, b)", "go(r1, b, c)", "go(r2, a, b)"]);
    }

    /// Level `i` of a ladder needs both fluents of level `i − 1`, so its
    /// h_add cost is `2^i − 1`: past level 16 the costs saturate at
    /// [`MAX_RELAXED_COST`], where the relaxation's bucket grows while it is
    /// taken. The relaxation still reaches the top (its goal), and the
    /// search climbs: two steps a level but the last.
    #[test]
    fn costs_past_the_saturation_still_reach_their_goals() {
        const LEVELS: usize = 20;
        let mut text = String::new();
        for i in 0..=LEVELS {
            text += &format!("fluent boolean a{i}; fluent boolean b{i};\n");
            text += &format!("[start] a{i} := {}; [start] b{i} := {};\n", i == 0, i == 0);
        }
        for i in 1..=LEVELS {
            let j = i - 1;
            for x in ["a", "b"] {
                text += &format!(
                    "action up_{x}{i}() {{ duration := 1; [start] a{j} == true; \
                     [start] b{j} == true; [end] {x}{i} := true; }};\n"
                );
            }
        }
        text += &format!("[end] a{LEVELS} == true;\n");
        let m = model(&text);
        let plan = root(&m);
        let mut search = ForwardSearch::new(SequentialProblem::new(&plan).expect("sequential"));
        let state = Rc::clone(&search.nodes[0].state);
        let present = search.problem.present(&state);
        let (h, _) = search.ff(&present).expect("the goal is reachable relaxed");
        assert_eq!(h, 2 * LEVELS as u64 - 1);
        let steps = sequence(&plan).expect("the ladder has a sequence");
        assert_eq!(steps.len(), 2 * LEVELS - 1);
    }

    /// The lifted plan keeps only the orderings its causal links and
    /// threats need: `r2`'s move runs beside `r1`'s first one instead of
    /// after `r1`'s second (the sequence's schedule ends at 32, the plan's
    /// earliest schedule at 20).
    #[test]
    fn a_lifted_sequence_keeps_only_the_orderings_its_links_and_threats_need() {
        let m = model(LINE);
        let mut plan = root(&m);
        let steps = sequence(&plan).expect("a sequence");
        plan.lift(&steps).expect("the sequence lifts");
        assert!(plan.flaws().is_empty());
        assert_eq!(plan.links().len(), 5, "three conditions and two goals");
        let mut starts: Vec<(String, i64)> = plan
            .instances()
            .iter()
            .zip(names(&plan, &steps))
            .map(|(inst, name)| {
                (
                    name,
                    plan.window(chronicle::Time::at(inst.start)).0.unwrap(),
                )
            })
            .collect();
        starts.sort();
        assert_eq!(
            starts,
            [
                ("go(r1, a, b)".to_string(), 0),
                ("go(r1, b, c)".to_string(), 10),
                ("go(r2, a, b)".to_string(), 0),
            ]
        );
    }

    /// Deadlines that the sequence, one action after another (32 time
    /// units), misses and its lifted plan, whose two robots move side by
    /// side, meets: the goals hold in the sequence's final state, and the
    /// network places them by their times.
    #[test]
    fn a_sequence_too_slow_for_its_deadlines_lifts_into_a_plan_that_meets_them() {
        let timed = LINE
            .replace("[end] r1.at == c;", "[20] r1.at == c;")
            .replace("[end] r2.at == b;", "[20] r2.at == b;");
        let m = model(&timed);
        let mut plan = root(&m);
        let steps = sequence(&plan).expect("a sequence");
        plan.lift(&steps).expect("the sequence lifts");
        assert!(plan.flaws().is_empty());
        let ends: Vec<i64> = plan
            .instances()
            .iter()
            .map(|inst| plan.window(chronicle::Time::at(inst.end)).0.unwrap())
            .collect();
        assert!(ends.iter().all(|&e| e <= 20), "{ends:?}");
    }

    /// A goal no road leads to is unreachable even relaxed: nothing is
    /// expanded. Two goals on one state variable are each reachable, but
    /// not together: the search runs out of the nine states.
    #[test]
    fn the_forward_search_runs_out_on_unreachable_goals() {
        let far = LINE
            .replace("instance Loc a, b, c;", "instance Loc a, b, c, d;")
            .replace("[end] r2.at == b;", "[end] r2.at == d;");
        let m = model(&far);
        let plan = root(&m);
        let mut search = ForwardSearch::new(SequentialProblem::new(&plan).expect("flat"));
        assert!(matches!(search.step(), ForwardStep::Exhausted));
        let m = model(&LINE.replace("[end] r2.at == b;", "[end] r2.at == b; [end] r1.at == a;"));
        assert_eq!(sequence(&root(&m)), None);
    }

    /// φ0 with an event after its start is not a sequential problem.
    #[test]
    fn timed_events_are_not_sequential() {
        let m = model(&LINE.replace("[start] r2.at := a;", "[5] r2.at := a;"));
        assert!(SequentialProblem::new(&root(&m)).is_none());
    }
}
