//! Incremental simple temporal network with decision levels, for search.

use crate::interval::{INF, Interval, add, weight_in_range};
use crate::network::{Error, Timepoint};
use rustc_hash::FxHashMap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Index of a constraint added to an [`Stn`] (in order of addition; the ids of
/// constraints removed by [`Stn::pop`] are reused).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConstraintId(pub(crate) u32);

impl ConstraintId {
    /// Its position in the order of addition.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Why [`Stn::add_constraint`] rejected a constraint: the rejected constraint and
/// the listed constraints of the network form a negative cycle (no schedule
/// satisfies them together). The list follows the cycle and is empty when the
/// constraint contradicts itself (`lo > hi`, or `lo > 0` from a timepoint to itself).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Inconsistency {
    /// The constraints of the network on the cycle, in cycle order, each once.
    pub cycle: Vec<ConstraintId>,
}

/// Error of [`Stn::add_constraint`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AddError {
    /// The constraint would make the network inconsistent; it was not added and
    /// the network is unchanged.
    #[error("inconsistent with {} constraint(s) of the network", .0.cycle.len())]
    Inconsistent(Inconsistency),
    /// The constraint is malformed (unknown timepoint, bound out of range).
    #[error(transparent)]
    Invalid(#[from] Error),
}

#[derive(Clone, Copy, Debug)]
struct Edge {
    source: u32,
    target: u32,
    weight: i64,
    constraint: u32,
    /// Unique over the network's life (never reused after a pop): with the
    /// edge's position, it tells whether the edges up to it are still the
    /// ones they were.
    serial: u64,
}

/// The first `len` edges of the network, as they were when a fact was
/// learned (the last of them had serial `serial`).
#[derive(Clone, Copy, Debug)]
struct EdgePrefix {
    len: usize,
    serial: u64,
}

/// What past [`Stn::within`] queries established about the distance of one
/// ordered pair, each bound with the edges it was learned on.
#[derive(Clone, Copy, Debug, Default)]
struct DistanceFacts {
    /// `distance ≤ bound`: holds while those edges remain (more edges only
    /// shorten paths).
    at_most: Option<(i64, EdgePrefix)>,
    /// `distance > bound`: holds while those edges remain and no edge added
    /// since opens a path that short (see [`Stn::still_above`]).
    above: Option<(i64, EdgePrefix)>,
}

/// The largest `s(to) − s(from)` over the schedules `(potential, −to_origin,
/// from_origin)` (the last two where bounded): a lower bound on `d(from,
/// to)`, since each satisfies every constraint.
fn distance_lower_bound(
    (potential, to_origin, from_origin): (&[i64], &[i64], &[i64]),
    from: usize,
    to: usize,
) -> i64 {
    let mut gap = potential[to] - potential[from];
    if to_origin[from] != INF && to_origin[to] != INF {
        gap = gap.max(to_origin[from] - to_origin[to]);
    }
    if from_origin[from] != INF && from_origin[to] != INF {
        gap = gap.max(from_origin[to] - from_origin[from]);
    }
    gap
}

/// The outcome of a bounded search for a short path.
enum Search {
    /// Found, of this length (at most the bound).
    Within(i64),
    /// None that short.
    Beyond,
    /// The search ran out of budget before it could tell.
    GaveUp,
}

/// How many distance facts [`Stn::within`] keeps before forgetting them all.
const MAX_FACTS: usize = 1 << 18;
/// How many edges added since a `distance > bound` fact was learned are
/// screened before searching afresh instead.
const MAX_SCREENED_EDGES: usize = 64;

/// Which per-timepoint value an undo entry restores.
#[derive(Clone, Copy, Debug)]
enum Field {
    Potential,
    FromOrigin,
    ToOrigin,
}

#[derive(Clone, Copy, Debug)]
struct Undo {
    field: Field,
    node: u32,
    old: i64,
}

#[derive(Clone, Copy, Debug)]
struct Level {
    trail: usize,
    edges: usize,
    constraints: usize,
    timepoints: usize,
}

/// An incrementally maintained, always consistent simple temporal network
/// (constraints `lo ≤ tj − ti ≤ hi`) with decision levels, built for the inner
/// loop of a plan-space planner: thousands of add/push/pop per second on a few
/// hundred timepoints.
///
/// Invariants and costs (n timepoints, m distance-graph edges, "affected" = the
/// timepoints whose value changes):
/// * a feasible schedule (the *potential*) is kept at all times; adding a
///   constraint repairs it with a Dijkstra over reduced costs restricted to the
///   affected timepoints, O(m + n log n) worst case, O(1) when the current schedule
///   already satisfies the constraint — this also detects negative cycles;
/// * the earliest and latest time of every timepoint relative to the origin
///   (shortest paths to/from it) are updated the same way after each addition;
/// * [`Stn::push`] is O(1); [`Stn::pop`] undoes exactly the changes made since the
///   matching push (values from a trail, edges and timepoints by truncation), in
///   time proportional to their number. The network is never copied;
/// * [`Stn::within`] searches (A*, bounded) only when O(1) bounds do not
///   answer, and remembers what a search established about the pair for as
///   long as the edges it ran on remain: asked again below, it screens only
///   the edges added since.
#[derive(Clone, Debug)]
pub struct Stn {
    out: Vec<Vec<u32>>,
    inn: Vec<Vec<u32>>,
    potential: Vec<i64>,
    from_origin: Vec<i64>,
    to_origin: Vec<i64>,
    edges: Vec<Edge>,
    constraints: Vec<(Timepoint, Timepoint, Interval)>,
    trail: Vec<Undo>,
    levels: Vec<Level>,
    scratch: Scratch,
    /// The serial of the next edge.
    next_serial: u64,
    /// Memo of [`Stn::within`]'s searches, by `(from, to)`.
    facts: FxHashMap<(u32, u32), DistanceFacts>,
}

/// Reusable buffers of the Dijkstra runs (reset in O(1) by a generation stamp).
#[derive(Clone, Debug, Default)]
struct Scratch {
    value: Vec<i64>,
    pred: Vec<u32>,
    stamp: Vec<u32>,
    done: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Reverse<(i64, u32)>>,
    touched: Vec<u32>,
    /// Heap entries popped by every run so far.
    pops: u64,
}

const NO_EDGE: u32 = u32::MAX;

impl Scratch {
    fn grow(&mut self, n: usize) {
        if self.value.len() < n {
            self.value.resize(n, 0);
            self.pred.resize(n, NO_EDGE);
            self.stamp.resize(n, 0);
            self.done.resize(n, 0);
        }
    }

    fn start(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.done.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        self.heap.clear();
        self.touched.clear();
    }

    /// Current value of `v` in this run, `default` if untouched.
    fn get(&self, v: u32, default: i64) -> i64 {
        if self.stamp[v as usize] == self.generation {
            self.value[v as usize]
        } else {
            default
        }
    }

    fn set(&mut self, v: u32, value: i64, pred: u32) {
        let i = v as usize;
        if self.stamp[i] != self.generation {
            self.stamp[i] = self.generation;
            self.touched.push(v);
        }
        self.value[i] = value;
        self.pred[i] = pred;
    }

    fn settle(&mut self, v: u32) -> bool {
        let i = v as usize;
        if self.done[i] == self.generation {
            false
        } else {
            self.done[i] = self.generation;
            true
        }
    }
}

impl Default for Stn {
    fn default() -> Self {
        Stn::new()
    }
}

impl Stn {
    /// A network with one timepoint, the origin (time 0).
    pub fn new() -> Stn {
        let mut stn = Stn {
            out: Vec::new(),
            inn: Vec::new(),
            potential: Vec::new(),
            from_origin: Vec::new(),
            to_origin: Vec::new(),
            edges: Vec::new(),
            constraints: Vec::new(),
            trail: Vec::new(),
            levels: Vec::new(),
            scratch: Scratch::default(),
            next_serial: 0,
            facts: FxHashMap::default(),
        };
        stn.add_timepoint();
        stn.from_origin[0] = 0;
        stn.to_origin[0] = 0;
        stn
    }

    /// The entries popped from the priority queue by every search of this
    /// network so far (propagation and queries), plus one for each query
    /// [`within`](Self::within) answers past its O(1) bounds and one for
    /// each edge it screens: a deterministic measure of the work it did.
    pub fn work(&self) -> u64 {
        self.scratch.pops
    }

    /// The origin, the timepoint that earliest/latest times are relative to.
    pub fn origin(&self) -> Timepoint {
        Timepoint(0)
    }

    /// Adds an unconstrained timepoint, O(1). It is removed by the [`Stn::pop`] of
    /// the current decision level.
    pub fn add_timepoint(&mut self) -> Timepoint {
        let t = self.out.len() as u32;
        self.out.push(Vec::new());
        self.inn.push(Vec::new());
        self.potential.push(0);
        self.from_origin.push(INF);
        self.to_origin.push(INF);
        self.scratch.grow(self.out.len());
        Timepoint(t)
    }

    /// Number of timepoints (including the origin).
    pub fn num_timepoints(&self) -> usize {
        self.out.len()
    }

    /// Number of constraints currently in the network.
    pub fn num_constraints(&self) -> usize {
        self.constraints.len()
    }

    /// The constraint `id` as `(from, to, interval)`: `interval ∋ to − from`.
    pub fn constraint(&self, id: ConstraintId) -> Option<(Timepoint, Timepoint, Interval)> {
        self.constraints.get(id.index()).copied()
    }

    fn check(&self, t: Timepoint) -> Result<(), Error> {
        if t.index() < self.out.len() {
            Ok(())
        } else {
            Err(Error::UnknownTimepoint(t.0))
        }
    }

    /// Adds `interval.lo ≤ to − from ≤ interval.hi`. On success the network stays
    /// consistent; otherwise nothing changes and the error lists a negative cycle.
    /// Cost: see the type's documentation (each finite bound is one edge).
    pub fn add_constraint(
        &mut self,
        from: Timepoint,
        to: Timepoint,
        interval: Interval,
    ) -> Result<ConstraintId, AddError> {
        self.check(from)?;
        self.check(to)?;
        for w in [interval.lo, interval.hi].into_iter().flatten() {
            if !weight_in_range(w) {
                return Err(Error::WeightOutOfRange(w).into());
            }
        }
        if interval.is_empty() || (from == to && !interval.contains(0)) {
            return Err(AddError::Inconsistent(Inconsistency { cycle: Vec::new() }));
        }
        let id = self.constraints.len() as u32;
        let mark = (self.trail.len(), self.edges.len());
        self.constraints.push((from, to, interval));
        let mut edges = Vec::with_capacity(2);
        if let Some(h) = interval.hi {
            edges.push((from.0, to.0, h));
        }
        if let Some(l) = interval.lo {
            edges.push((to.0, from.0, -l));
        }
        for (s, t, w) in edges {
            if let Err(cycle) = self.add_edge(s, t, w, id) {
                self.undo_to(mark.0);
                self.truncate_edges(mark.1);
                self.constraints.pop();
                let mut seen = Vec::new();
                for c in cycle {
                    if c != id && !seen.contains(&c) {
                        seen.push(c);
                    }
                }
                return Err(AddError::Inconsistent(Inconsistency {
                    cycle: seen.into_iter().map(ConstraintId).collect(),
                }));
            }
        }
        Ok(ConstraintId(id))
    }

    /// Convenience for `add_constraint(from, to, Interval::at_most(hi))`.
    pub fn add_upper_bound(
        &mut self,
        from: Timepoint,
        to: Timepoint,
        hi: i64,
    ) -> Result<ConstraintId, AddError> {
        self.add_constraint(from, to, Interval::at_most(hi))
    }

    fn record(&mut self, field: Field, node: u32) {
        let old = match field {
            Field::Potential => self.potential[node as usize],
            Field::FromOrigin => self.from_origin[node as usize],
            Field::ToOrigin => self.to_origin[node as usize],
        };
        self.trail.push(Undo { field, node, old });
    }

    /// Inserts edge `s → t` (t − s ≤ w) and restores the invariants; on a negative
    /// cycle returns its constraints (the edge is left inserted, the caller undoes).
    fn add_edge(&mut self, s: u32, t: u32, w: i64, constraint: u32) -> Result<(), Vec<u32>> {
        if self.implied(s, t, w) {
            return Ok(());
        }
        let e = self.edges.len() as u32;
        self.edges.push(Edge {
            source: s,
            target: t,
            weight: w,
            constraint,
            serial: self.next_serial,
        });
        self.next_serial += 1;
        self.out[s as usize].push(e);
        self.inn[t as usize].push(e);
        self.repair_potential(e)?;
        self.propagate_from_origin(e);
        self.propagate_to_origin(e);
        Ok(())
    }

    /// Whether the network already implies `t − s ≤ w`, so that the edge
    /// would change no distance and is left out: an edge `s → t` no heavier
    /// is in, or [`try_within`](Self::try_within) tells without a search
    /// (from the bounds of the origin and the schedules, or a remembered
    /// answer). No distance changes; the searches of a plan's threats walk
    /// fewer edges, and those on a budget may answer where they gave up
    /// before. Front-to-back search alone on turnandopen_ipc8-hier p04,
    /// the same 2 172 nodes: 127.1 billion instructions with every edge,
    /// 100.0 with parallel edges left out, 88.6 with a search of up to 64
    /// entries per new edge, 89.3 without a search (which also keeps
    /// the cost of an added edge: `stn/push-add-pop/300` 7.2 µs against
    /// 6.9–7.6 µs, 8.9 µs with the search).
    fn implied(&mut self, s: u32, t: u32, w: i64) -> bool {
        let (out, inn) = (&self.out[s as usize], &self.inn[t as usize]);
        let edge = |e: &u32| self.edges[*e as usize];
        let parallel = if out.len() <= inn.len() {
            out.iter().map(edge).any(|e| e.target == t && e.weight <= w)
        } else {
            inn.iter().map(edge).any(|e| e.source == s && e.weight <= w)
        };
        parallel || self.try_within(Timepoint(s), Timepoint(t), w, 0) == Some(true)
    }

    /// Restores `potential[target] ≤ potential[source] + weight` for every edge
    /// after inserting edge `e`, by lowering potentials along a Dijkstra over the
    /// reduced costs of the old potential.
    fn repair_potential(&mut self, e: u32) -> Result<(), Vec<u32>> {
        let Edge {
            source: s,
            target: t,
            weight: w,
            ..
        } = self.edges[e as usize];
        let p = &self.potential;
        let delta0 = p[s as usize] + w - p[t as usize];
        if delta0 >= 0 {
            return Ok(());
        }
        if s == t {
            return Err(vec![self.edges[e as usize].constraint]);
        }
        let sc = &mut self.scratch;
        sc.start();
        sc.set(t, delta0, e);
        sc.heap.push(Reverse((delta0, t)));
        while let Some(Reverse((d, x))) = sc.heap.pop() {
            sc.pops += 1;
            if d != sc.get(x, 0) || !sc.settle(x) {
                continue;
            }
            for &f in &self.out[x as usize] {
                let edge = self.edges[f as usize];
                let y = edge.target;
                let rc = edge.weight + p[x as usize] - p[y as usize];
                let cand = d + rc;
                if cand < sc.get(y, 0) {
                    if y == s {
                        // s must decrease: the new edge closes a negative cycle.
                        let mut cycle = vec![edge.constraint];
                        let mut v = x;
                        loop {
                            let pe = self.edges[sc.pred[v as usize] as usize];
                            cycle.push(pe.constraint);
                            if pe.source == s {
                                break;
                            }
                            v = pe.source;
                        }
                        cycle.reverse();
                        return Err(cycle);
                    }
                    sc.set(y, cand, f);
                    sc.heap.push(Reverse((cand, y)));
                }
            }
        }
        let touched = std::mem::take(&mut self.scratch.touched);
        for &v in &touched {
            let d = self.scratch.value[v as usize];
            self.record(Field::Potential, v);
            self.potential[v as usize] += d;
        }
        self.scratch.touched = touched;
        Ok(())
    }

    /// Lowers latest times (distances from the origin) after inserting edge `e`.
    fn propagate_from_origin(&mut self, e: u32) {
        let Edge {
            source: s,
            target: t,
            weight: w,
            ..
        } = self.edges[e as usize];
        let cand = add(self.from_origin[s as usize], w);
        if cand >= self.from_origin[t as usize] {
            return;
        }
        let sc = &mut self.scratch;
        sc.start();
        let p = &self.potential;
        // key = distance − potential: non-decreasing along edges (reduced costs ≥ 0).
        sc.set(t, cand, e);
        sc.heap.push(Reverse((cand - p[t as usize], t)));
        while let Some(Reverse((key, x))) = sc.heap.pop() {
            sc.pops += 1;
            let d = sc.get(x, INF);
            if key != d - p[x as usize] || !sc.settle(x) {
                continue;
            }
            for &f in &self.out[x as usize] {
                let edge = self.edges[f as usize];
                let y = edge.target;
                let cand = d + edge.weight;
                if cand < sc.get(y, self.from_origin[y as usize]) {
                    sc.set(y, cand, f);
                    sc.heap.push(Reverse((cand - p[y as usize], y)));
                }
            }
        }
        let touched = std::mem::take(&mut self.scratch.touched);
        for &v in &touched {
            self.record(Field::FromOrigin, v);
            self.from_origin[v as usize] = self.scratch.value[v as usize];
        }
        self.scratch.touched = touched;
    }

    /// Raises earliest times (lowers distances to the origin) after inserting `e`.
    fn propagate_to_origin(&mut self, e: u32) {
        let Edge {
            source: s,
            target: t,
            weight: w,
            ..
        } = self.edges[e as usize];
        let cand = add(self.to_origin[t as usize], w);
        if cand >= self.to_origin[s as usize] {
            return;
        }
        let sc = &mut self.scratch;
        sc.start();
        let p = &self.potential;
        // Backward search: key = distance + potential is non-decreasing.
        sc.set(s, cand, e);
        sc.heap.push(Reverse((cand + p[s as usize], s)));
        while let Some(Reverse((key, x))) = sc.heap.pop() {
            sc.pops += 1;
            let d = sc.get(x, INF);
            if key != d + p[x as usize] || !sc.settle(x) {
                continue;
            }
            for &f in &self.inn[x as usize] {
                let edge = self.edges[f as usize];
                let y = edge.source;
                let cand = d + edge.weight;
                if cand < sc.get(y, self.to_origin[y as usize]) {
                    sc.set(y, cand, f);
                    sc.heap.push(Reverse((cand + p[y as usize], y)));
                }
            }
        }
        let touched = std::mem::take(&mut self.scratch.touched);
        for &v in &touched {
            self.record(Field::ToOrigin, v);
            self.to_origin[v as usize] = self.scratch.value[v as usize];
        }
        self.scratch.touched = touched;
    }

    fn undo_to(&mut self, len: usize) {
        while self.trail.len() > len {
            let u = self.trail.pop().expect("trail longer than len");
            let slot = match u.field {
                Field::Potential => &mut self.potential,
                Field::FromOrigin => &mut self.from_origin,
                Field::ToOrigin => &mut self.to_origin,
            };
            slot[u.node as usize] = u.old;
        }
    }

    fn truncate_edges(&mut self, len: usize) {
        while self.edges.len() > len {
            let e = self.edges.pop().expect("edges longer than len");
            // Edges are appended in order, so each is last in both adjacency lists.
            self.out[e.source as usize].pop();
            self.inn[e.target as usize].pop();
        }
    }

    /// Opens a decision level, O(1).
    pub fn push(&mut self) {
        self.levels.push(Level {
            trail: self.trail.len(),
            edges: self.edges.len(),
            constraints: self.constraints.len(),
            timepoints: self.out.len(),
        });
    }

    /// Closes the innermost decision level, removing every constraint and
    /// timepoint added since the matching [`Stn::push`] and restoring all times.
    /// Returns `false` (and does nothing) when no level is open. O(changes).
    pub fn pop(&mut self) -> bool {
        let Some(level) = self.levels.pop() else {
            return false;
        };
        self.undo_to(level.trail);
        self.truncate_edges(level.edges);
        self.constraints.truncate(level.constraints);
        self.out.truncate(level.timepoints);
        self.inn.truncate(level.timepoints);
        self.potential.truncate(level.timepoints);
        self.from_origin.truncate(level.timepoints);
        self.to_origin.truncate(level.timepoints);
        true
    }

    /// Number of open decision levels.
    pub fn level(&self) -> usize {
        self.levels.len()
    }

    /// Earliest time of `t` relative to the origin (`t − origin ≥ earliest`);
    /// `None` when `t` is not bounded below. O(1).
    pub fn earliest(&self, t: Timepoint) -> Option<i64> {
        match self.to_origin.get(t.index()) {
            Some(&d) if d != INF => Some(-d),
            _ => None,
        }
    }

    /// Latest time of `t` relative to the origin (`t − origin ≤ latest`); `None`
    /// when `t` is not bounded above. O(1).
    pub fn latest(&self, t: Timepoint) -> Option<i64> {
        match self.from_origin.get(t.index()) {
            Some(&d) if d != INF => Some(d),
            _ => None,
        }
    }

    /// The tightest implied upper bound on `to − from` (shortest path), `None`
    /// when unbounded. One Dijkstra over reduced costs, O(m + n log n).
    pub fn distance(&mut self, from: Timepoint, to: Timepoint) -> Option<i64> {
        self.shortest_path(from, to, None)
    }

    /// Whether the network implies `to − from ≤ bound`, i.e. whether
    /// [`distance`](Self::distance)`(from, to) ≤ bound`: the same Dijkstra,
    /// stopped as soon as no path that short can remain (keys are reduced
    /// distances `d(x) − p(x)`, popped in non-decreasing order, and `to` is
    /// reached within `bound` exactly when its key is at most
    /// `bound − p(to)`). A query about two unrelated timepoints no longer
    /// explores all that is reachable from `from`.
    ///
    /// Answered in O(1) first when the bounds to and from the origin decide
    /// it: the path through the origin gives `d(from, to) ≤ latest(to) −
    /// earliest(from)`, and the schedules kept (the earliest, the latest and
    /// the potential), which satisfy every constraint, give `d(from, to) ≥
    /// s(to) − s(from)`.
    ///
    /// Then from what earlier searches of the pair established, while the
    /// edges they ran on remain: a shorter distance stays as short below
    /// them; a longer one stays longer unless one of the edges added since
    /// may close a path that short, which the schedules screen each edge for
    /// ([`still_above`](Self::still_above)). A search below a plan's search
    /// node so repeats only where the node's constraints may have changed the
    /// answer.
    pub fn within(&mut self, from: Timepoint, to: Timepoint, bound: i64) -> bool {
        self.try_within(from, to, bound, u64::MAX)
            .is_some_and(|within| within)
    }

    /// [`within`](Self::within), but `None` instead of an answer that would
    /// take a search popping more than `max_pops` entries (O(1) and
    /// remembered answers are given whatever the budget).
    pub fn try_within(
        &mut self,
        from: Timepoint,
        to: Timepoint,
        bound: i64,
        max_pops: u64,
    ) -> Option<bool> {
        if self.check(to).is_err() || self.check(from).is_err() {
            return Some(false);
        }
        let gap = |a: Option<i64>, b: Option<i64>| a.zip(b).map(|(a, b)| b - a);
        if gap(self.earliest(from), self.latest(to)).is_some_and(|g| g <= bound) {
            return Some(true);
        }
        if self.schedule_gap(from, to) > bound {
            return Some(false);
        }
        // A query past the O(1) bounds counts as one unit of work, answered
        // from memory or not.
        self.scratch.pops += 1;
        let key = (from.0, to.0);
        let facts = self.facts.get(&key).copied().unwrap_or_default();
        if let Some((d, prefix)) = facts.at_most
            && d <= bound
            && self.intact(prefix)
        {
            return Some(true);
        }
        if let Some((d, prefix)) = facts.above
            && d >= bound
            && let Some(d) = self.still_above(from, to, d, prefix)
            && d >= bound
        {
            let above = Some((d, self.current_prefix()));
            self.facts.insert(key, DistanceFacts { above, ..facts });
            return Some(false);
        }
        let found = match self.path_within(from, to, bound, max_pops) {
            Search::Within(d) => Some(d),
            Search::Beyond => None,
            Search::GaveUp => return None,
        };
        let prefix = self.current_prefix();
        let learned = match found {
            // Settled: the exact distance (never above `bound`).
            Some(d) => DistanceFacts {
                at_most: Some((d, prefix)),
                above: Some((d - 1, prefix)),
            },
            None => DistanceFacts {
                above: Some((bound, prefix)),
                ..facts
            },
        };
        if self.facts.len() >= MAX_FACTS {
            self.facts.clear();
        }
        self.facts.insert(key, learned);
        Some(found.is_some_and(|d| d <= bound))
    }

    /// The largest `s(to) − s(from)` over the schedules kept (each satisfies
    /// every constraint, so `d(from, to)` is at least as large).
    fn schedule_gap(&self, from: Timepoint, to: Timepoint) -> i64 {
        distance_lower_bound(
            (&self.potential, &self.to_origin, &self.from_origin),
            from.index(),
            to.index(),
        )
    }

    /// The network's current edges, as a prefix.
    fn current_prefix(&self) -> EdgePrefix {
        EdgePrefix {
            len: self.edges.len(),
            serial: self.edges.last().map_or(0, |e| e.serial),
        }
    }

    /// Whether the first `prefix.len` edges are still those of `prefix`
    /// (edges are only appended and truncated, and serials never reused).
    fn intact(&self, prefix: EdgePrefix) -> bool {
        prefix.len <= self.edges.len()
            && (prefix.len == 0 || self.edges[prefix.len - 1].serial == prefix.serial)
    }

    /// Given `d(from, to) > bound` on the edges of `prefix`, a bound that
    /// `d(from, to)` still exceeds now, if the edges added since are few and
    /// none may close a shorter path: a path that does enters its first new
    /// edge `u → v` from a path of old edges, so it is at least as long as
    /// `gap(from, u) + w(u, v) + gap(v, to)` (the schedules' gaps bound
    /// distances below). `None` when some edge may, or the prefix is gone.
    fn still_above(
        &mut self,
        from: Timepoint,
        to: Timepoint,
        bound: i64,
        prefix: EdgePrefix,
    ) -> Option<i64> {
        if !self.intact(prefix) || self.edges.len() - prefix.len > MAX_SCREENED_EDGES {
            return None;
        }
        let mut above = bound;
        for k in prefix.len..self.edges.len() {
            let e = self.edges[k];
            let (u, v) = (Timepoint(e.source), Timepoint(e.target));
            let shortest = self.schedule_gap(from, u) + e.weight + self.schedule_gap(v, to);
            // Every path through the edge is longer than `shortest − 1`.
            above = above.min(shortest - 1);
        }
        // Counted as work: a screened edge is about as costly as a popped entry.
        self.scratch.pops += (self.edges.len() - prefix.len) as u64;
        Some(above)
    }

    /// A* from `from` to `to` for a path no longer than `bound`, guided by
    /// the schedules' gaps to `to` (each schedule `s` gives the consistent
    /// lower bound `s(to) − s(x)` on `d(x, to)`, and so does their maximum):
    /// the distance once `to` is settled (exact, at most `bound`), `None` as
    /// soon as no path that short can remain. Timepoints that cannot be on
    /// such a path are never queued.
    fn path_within(&mut self, from: Timepoint, to: Timepoint, bound: i64, max_pops: u64) -> Search {
        let sc = &mut self.scratch;
        sc.start();
        let schedules = (
            &self.potential[..],
            &self.to_origin[..],
            &self.from_origin[..],
        );
        let to_go = |x: usize| distance_lower_bound(schedules, x, to.index());
        sc.set(from.0, 0, NO_EDGE);
        sc.heap.push(Reverse((to_go(from.index()), from.0)));
        let mut budget = max_pops;
        while let Some(Reverse((key, x))) = sc.heap.pop() {
            sc.pops += 1;
            if key > bound {
                return Search::Beyond;
            }
            if budget == 0 {
                return Search::GaveUp;
            }
            budget -= 1;
            // The heuristic is consistent, so reduced weights are not
            // negative and the first entry of `x` popped carries its final
            // distance: a later one is stale.
            if !sc.settle(x) {
                continue;
            }
            let d = sc.get(x, INF);
            if x == to.0 {
                return Search::Within(d);
            }
            for &f in &self.out[x as usize] {
                let edge = self.edges[f as usize];
                let y = edge.target;
                let cand = d + edge.weight;
                if cand < sc.get(y, INF) {
                    let key = cand + to_go(y as usize);
                    if key <= bound {
                        sc.set(y, cand, f);
                        sc.heap.push(Reverse((key, y)));
                    }
                }
            }
        }
        Search::Beyond
    }

    /// Dijkstra from `from` over reduced costs until `to` is settled, or
    /// until the keys pass `limit` (then `None`).
    fn shortest_path(&mut self, from: Timepoint, to: Timepoint, limit: Option<i64>) -> Option<i64> {
        if self.check(from).is_err() || self.check(to).is_err() {
            return None;
        }
        let p = &self.potential;
        let sc = &mut self.scratch;
        sc.start();
        sc.set(from.0, 0, NO_EDGE);
        sc.heap.push(Reverse((-p[from.index()], from.0)));
        while let Some(Reverse((key, x))) = sc.heap.pop() {
            sc.pops += 1;
            if limit.is_some_and(|l| key > l) {
                return None;
            }
            let d = sc.get(x, INF);
            if key != d - p[x as usize] || !sc.settle(x) {
                continue;
            }
            if x == to.0 {
                return Some(d);
            }
            for &f in &self.out[x as usize] {
                let edge = self.edges[f as usize];
                let cand = d + edge.weight;
                if cand < sc.get(edge.target, INF) {
                    sc.set(edge.target, cand, f);
                    sc.heap
                        .push(Reverse((cand - p[edge.target as usize], edge.target)));
                }
            }
        }
        None
    }

    /// The implied interval of `to − from`: `[−distance(to, from), distance(from, to)]`.
    pub fn interval(&mut self, from: Timepoint, to: Timepoint) -> Interval {
        Interval {
            lo: self.distance(to, from).map(|d| -d),
            hi: self.distance(from, to),
        }
    }

    /// A schedule satisfying every constraint, with the origin at 0 (index =
    /// timepoint). O(n).
    pub fn schedule(&self) -> Vec<i64> {
        let p0 = self.potential[0];
        self.potential.iter().map(|p| p - p0).collect()
    }

    /// The distance-graph edges `(from, to, weight)` (`to − from ≤ weight`), for
    /// the all-pairs algorithms of [`crate::DistanceGraph`]: those of the
    /// constraints, without the edges the network already implied when
    /// they were added (the distances are the same).
    pub fn distance_graph(&self) -> crate::DistanceGraph {
        crate::DistanceGraph {
            num_nodes: self.out.len(),
            edges: self
                .edges
                .iter()
                .map(|e| (Timepoint(e.source), Timepoint(e.target), e.weight))
                .collect(),
        }
    }
}
