//! Object constraints maintained by TemPlan: variables with finite domains
//! (bitsets over one universe of values), equalities by union-find, `≠`,
//! membership and table constraints (rigid relations, reachable groundings)
//! kept generalised-arc-consistent. Everything is undone by a trail.

use std::cell::Cell;

use chronicle::{Model, TypeId, Value, ValueType};

use crate::PlanError;

/// Every value a variable of the model may take, numbered: objects first,
/// then `false`, `true`, then the integers that appear in the model.
#[derive(Clone, Debug)]
pub(crate) struct Universe {
    objects: usize,
    ints: Vec<i64>,
}

/// The most distinct integers the value universe may hold (those of the
/// model and of its small bounded integer types together).
const MAX_INTEGERS: usize = 1 << 16;

impl Universe {
    pub(crate) fn new(objects: usize, mut ints: Vec<i64>) -> Result<Universe, PlanError> {
        ints.sort_unstable();
        ints.dedup();
        if ints.len() > MAX_INTEGERS {
            return Err(PlanError::Unsupported(format!(
                "more than {MAX_INTEGERS} distinct integer values"
            )));
        }
        Ok(Universe { objects, ints })
    }

    pub(crate) fn len(&self) -> usize {
        self.objects + 2 + self.ints.len()
    }

    pub(crate) fn index(&self, value: Value) -> Option<u32> {
        let i = match value {
            Value::Object(o) => o.index(),
            Value::Bool(b) => self.objects + usize::from(b),
            Value::Int(i) => self.objects + 2 + self.ints.binary_search(&i).ok()?,
        };
        Some(i as u32)
    }

    /// The integer of value `index`, if it is one.
    pub(crate) fn int(&self, index: u32) -> Option<i64> {
        let i = index as usize;
        (i >= self.objects + 2).then(|| self.ints[i - self.objects - 2])
    }
}

/// A set of value indices.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Domain(Vec<u64>);

impl Domain {
    pub(crate) fn empty(n: usize) -> Domain {
        Domain(vec![0; n.div_ceil(64).max(1)])
    }

    pub(crate) fn insert(&mut self, i: u32) {
        self.0[i as usize / 64] |= 1 << (i % 64);
    }

    pub(crate) fn remove(&mut self, i: u32) -> bool {
        let w = &mut self.0[i as usize / 64];
        let had = *w & (1 << (i % 64)) != 0;
        *w &= !(1 << (i % 64));
        had
    }

    pub(crate) fn contains(&self, i: u32) -> bool {
        self.0
            .get(i as usize / 64)
            .is_some_and(|w| w & (1 << (i % 64)) != 0)
    }

    pub(crate) fn len(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }

    pub(crate) fn intersects(&self, other: &Domain) -> bool {
        self.0.iter().zip(&other.0).any(|(a, b)| a & b != 0)
    }

    /// `self ∩ other`.
    pub(crate) fn and(&self, other: &Domain) -> Domain {
        Domain(self.0.iter().zip(&other.0).map(|(a, b)| a & b).collect())
    }

    pub(crate) fn singleton(&self) -> Option<u32> {
        let mut found = None;
        for (k, &w) in self.0.iter().enumerate() {
            if w != 0 {
                if found.is_some() || w.count_ones() > 1 {
                    return None;
                }
                found = Some(k as u32 * 64 + w.trailing_zeros());
            }
        }
        found
    }

    pub(crate) fn iter(&self) -> impl Iterator<Item = u32> + '_ {
        self.0.iter().enumerate().flat_map(|(k, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros();
                w &= w - 1;
                Some(k as u32 * 64 + b)
            })
        })
    }
}

/// A term of the binding network: a variable (by its chronicle index) or a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Arg {
    Var(u32),
    Val(u32),
}

/// A constraint propagated by the network.
#[derive(Clone, Debug)]
enum Prop {
    Neq(Arg, Arg),
    /// `(args…)` is a row of table `table`.
    Table {
        table: u32,
        args: Vec<Arg>,
    },
}

/// The network is inconsistent: some variable has no value left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Wipeout;

#[derive(Clone, Debug)]
enum Undo {
    Domain(u32, Domain),
    Parent(u32),
    Size(u32, u32),
    Watch(u32, usize),
}

#[derive(Clone, Copy, Debug)]
struct Level {
    trail: usize,
    vars: usize,
    props: usize,
}

/// The binding constraint network of a partial plan.
#[derive(Clone, Debug)]
pub(crate) struct Bindings {
    parent: Vec<u32>,
    size: Vec<u32>,
    domain: Vec<Domain>,
    /// Per class representative: the propagators that mention a member.
    watch: Vec<Vec<u32>>,
    props: Vec<Prop>,
    /// Rows of value indices; the first ones are the model's constants.
    tables: Vec<Vec<Vec<u32>>>,
    /// Per table, per column, per value: the rows with that value there
    /// (table propagation scans only the rows of its most selective column).
    index: Vec<Vec<Vec<Vec<u32>>>>,
    trail: Vec<Undo>,
    levels: Vec<Level>,
    queue: Vec<u32>,
    queued: Vec<bool>,
    /// Work done so far, in the units of [`stnu::Stn::work`]: one per
    /// [`Bindings::can_unify`], [`REVISION_WORK`] per propagator revision.
    work: Cell<u64>,
}

/// The work of one propagator revision, in the units of
/// [`stnu::Stn::work`] (fitted with [`crate::state::PartialPlan::work`]'s
/// other weights).
const REVISION_WORK: u64 = 12;

impl Bindings {
    pub(crate) fn new(tables: Vec<Vec<Vec<u32>>>) -> Bindings {
        let index = tables
            .iter()
            .map(|rows| {
                let arity = rows.first().map_or(0, Vec::len);
                (0..arity)
                    .map(|j| {
                        let top = rows
                            .iter()
                            .map(|r| r[j])
                            .max()
                            .map_or(0, |m| m as usize + 1);
                        let mut by_value = vec![Vec::new(); top];
                        for (k, r) in rows.iter().enumerate() {
                            by_value[r[j] as usize].push(k as u32);
                        }
                        by_value
                    })
                    .collect()
            })
            .collect();
        Bindings {
            index,
            parent: Vec::new(),
            size: Vec::new(),
            domain: Vec::new(),
            watch: Vec::new(),
            props: Vec::new(),
            tables,
            trail: Vec::new(),
            levels: Vec::new(),
            queue: Vec::new(),
            queued: Vec::new(),
            work: Cell::new(0),
        }
    }

    /// The work done so far (never undone by [`Bindings::pop`]).
    pub(crate) fn work(&self) -> u64 {
        self.work.get()
    }

    pub(crate) fn push(&mut self) {
        self.levels.push(Level {
            trail: self.trail.len(),
            vars: self.parent.len(),
            props: self.props.len(),
        });
    }

    pub(crate) fn pop(&mut self) {
        let Some(level) = self.levels.pop() else {
            return;
        };
        while self.trail.len() > level.trail {
            match self.trail.pop() {
                Some(Undo::Domain(v, d)) => self.domain[v as usize] = d,
                Some(Undo::Parent(v)) => self.parent[v as usize] = v,
                Some(Undo::Size(v, s)) => self.size[v as usize] = s,
                Some(Undo::Watch(v, n)) => self.watch[v as usize].truncate(n),
                None => {}
            }
        }
        self.parent.truncate(level.vars);
        self.size.truncate(level.vars);
        self.domain.truncate(level.vars);
        self.watch.truncate(level.vars);
        self.props.truncate(level.props);
        self.queue.clear();
        self.queued.truncate(level.props);
        self.queued.iter_mut().for_each(|q| *q = false);
    }

    pub(crate) fn add_var(&mut self, domain: Domain) -> u32 {
        let v = self.parent.len() as u32;
        self.parent.push(v);
        self.size.push(1);
        self.domain.push(domain);
        self.watch.push(Vec::new());
        v
    }

    pub(crate) fn find(&self, mut v: u32) -> u32 {
        while self.parent[v as usize] != v {
            v = self.parent[v as usize];
        }
        v
    }

    pub(crate) fn domain(&self, v: u32) -> &Domain {
        &self.domain[self.find(v) as usize]
    }

    /// The single value of `a`, if it has one.
    pub(crate) fn value(&self, a: Arg) -> Option<u32> {
        match a {
            Arg::Val(x) => Some(x),
            Arg::Var(v) => self.domain(v).singleton(),
        }
    }

    fn contains(&self, a: Arg, x: u32) -> bool {
        match a {
            Arg::Val(y) => x == y,
            Arg::Var(v) => self.domain(v).contains(x),
        }
    }

    fn enqueue_class(&mut self, rep: u32) {
        for &p in &self.watch[rep as usize] {
            if !self.queued[p as usize] {
                self.queued[p as usize] = true;
                self.queue.push(p);
            }
        }
    }

    /// Restricts `v` to `allowed`.
    pub(crate) fn restrict(&mut self, v: u32, allowed: &Domain) -> Result<(), Wipeout> {
        let r = self.find(v);
        let new = self.domain[r as usize].and(allowed);
        if new == self.domain[r as usize] {
            return Ok(());
        }
        if new.is_empty() {
            return Err(Wipeout);
        }
        let old = std::mem::replace(&mut self.domain[r as usize], new);
        self.trail.push(Undo::Domain(r, old));
        self.enqueue_class(r);
        Ok(())
    }

    fn assign(&mut self, v: u32, x: u32) -> Result<(), Wipeout> {
        let mut d = Domain::empty(self.domain[0].0.len() * 64);
        d.insert(x);
        self.restrict(v, &d)
    }

    fn remove(&mut self, v: u32, x: u32) -> Result<(), Wipeout> {
        let r = self.find(v);
        if !self.domain[r as usize].contains(x) {
            return Ok(());
        }
        let mut d = self.domain[r as usize].clone();
        d.remove(x);
        self.restrict(r, &d)
    }

    /// Posts `a = b`.
    pub(crate) fn unify(&mut self, a: Arg, b: Arg) -> Result<(), Wipeout> {
        match (a, b) {
            (Arg::Val(x), Arg::Val(y)) => (x == y).then_some(()).ok_or(Wipeout),
            (Arg::Var(v), Arg::Val(x)) | (Arg::Val(x), Arg::Var(v)) => self.assign(v, x),
            (Arg::Var(v), Arg::Var(w)) => {
                let (rv, rw) = (self.find(v), self.find(w));
                if rv == rw {
                    return Ok(());
                }
                let (big, small) = if self.size[rv as usize] >= self.size[rw as usize] {
                    (rv, rw)
                } else {
                    (rw, rv)
                };
                let merged = self.domain[big as usize].and(&self.domain[small as usize]);
                if merged.is_empty() {
                    return Err(Wipeout);
                }
                self.parent[small as usize] = big;
                self.trail.push(Undo::Parent(small));
                self.trail.push(Undo::Size(big, self.size[big as usize]));
                self.size[big as usize] += self.size[small as usize];
                self.trail
                    .push(Undo::Watch(big, self.watch[big as usize].len()));
                let moved = self.watch[small as usize].clone();
                self.watch[big as usize].extend(moved);
                if merged != self.domain[big as usize] {
                    let old = std::mem::replace(&mut self.domain[big as usize], merged);
                    self.trail.push(Undo::Domain(big, old));
                }
                // The class changed: every constraint on it is revised.
                self.enqueue_class(big);
                Ok(())
            }
        }
    }

    fn post(&mut self, prop: Prop, args: &[Arg]) {
        let id = self.props.len() as u32;
        self.props.push(prop);
        self.queued.push(true);
        self.queue.push(id);
        let mut reps: Vec<u32> = args
            .iter()
            .filter_map(|a| match a {
                Arg::Var(v) => Some(self.find(*v)),
                Arg::Val(_) => None,
            })
            .collect();
        reps.sort_unstable();
        reps.dedup();
        for r in reps {
            self.trail
                .push(Undo::Watch(r, self.watch[r as usize].len()));
            self.watch[r as usize].push(id);
        }
    }

    /// Posts `a ≠ b`.
    pub(crate) fn post_neq(&mut self, a: Arg, b: Arg) {
        self.post(Prop::Neq(a, b), &[a, b]);
    }

    /// Posts "`args` is a row of `table`".
    pub(crate) fn post_table(&mut self, table: u32, args: Vec<Arg>) {
        let scope = args.clone();
        self.post(Prop::Table { table, args }, &scope);
    }

    /// Revises queued constraints until a fixpoint or a wipeout.
    pub(crate) fn propagate(&mut self) -> Result<(), Wipeout> {
        while let Some(p) = self.queue.pop() {
            self.queued[p as usize] = false;
            if let Err(e) = self.revise(p) {
                for &q in &self.queue {
                    self.queued[q as usize] = false;
                }
                self.queue.clear();
                return Err(e);
            }
        }
        Ok(())
    }

    fn revise(&mut self, p: u32) -> Result<(), Wipeout> {
        self.work.set(self.work.get() + REVISION_WORK);
        match self.props[p as usize].clone() {
            Prop::Neq(a, b) => {
                if let (Arg::Var(v), Arg::Var(w)) = (a, b)
                    && self.find(v) == self.find(w)
                {
                    return Err(Wipeout);
                }
                match (self.value(a), self.value(b)) {
                    (Some(x), Some(y)) if x == y => Err(Wipeout),
                    (Some(x), None) => match b {
                        Arg::Var(w) => self.remove(w, x),
                        Arg::Val(_) => Ok(()),
                    },
                    (None, Some(y)) => match a {
                        Arg::Var(v) => self.remove(v, y),
                        Arg::Val(_) => Ok(()),
                    },
                    _ => Ok(()),
                }
            }
            Prop::Table { table, args } => {
                let n = self.domain.first().map_or(64, |d| d.0.len() * 64);
                let mut supported: Vec<Domain> = args.iter().map(|_| Domain::empty(n)).collect();
                let reps: Vec<Option<u32>> = args
                    .iter()
                    .map(|a| match a {
                        Arg::Var(v) => Some(self.find(*v)),
                        Arg::Val(_) => None,
                    })
                    .collect();
                let mut any = false;
                let rows = &self.tables[table as usize];
                let index = &self.index[table as usize];
                // The column whose values select the fewest rows.
                let mut best: Option<(usize, usize)> = None;
                for (j, a) in args.iter().enumerate() {
                    let count = |x: u32| {
                        index
                            .get(j)
                            .and_then(|column| column.get(x as usize))
                            .map_or(0, Vec::len)
                    };
                    let n = match a {
                        Arg::Val(x) => count(*x),
                        Arg::Var(v) => self.domain(*v).iter().map(count).sum(),
                    };
                    if best.is_none_or(|(m, _)| n < m) {
                        best = Some((n, j));
                    }
                }
                let candidates: Box<dyn Iterator<Item = &Vec<u32>>> = match best {
                    Some((n, j)) if n < rows.len() => {
                        let values: Vec<u32> = match args[j] {
                            Arg::Val(x) => vec![x],
                            Arg::Var(v) => self.domain(v).iter().collect(),
                        };
                        Box::new(values.into_iter().flat_map(move |x| {
                            index
                                .get(j)
                                .and_then(|column| column.get(x as usize))
                                .into_iter()
                                .flatten()
                                .map(|&k| &rows[k as usize])
                        }))
                    }
                    _ => Box::new(rows.iter()),
                };
                'rows: for row in candidates {
                    for (j, a) in args.iter().enumerate() {
                        if !self.contains(*a, row[j]) {
                            continue 'rows;
                        }
                        // Two positions of one class take one value.
                        if let Some(r) = reps[j]
                            && reps[..j]
                                .iter()
                                .zip(row)
                                .any(|(q, &x)| *q == Some(r) && x != row[j])
                        {
                            continue 'rows;
                        }
                    }
                    any = true;
                    for (j, s) in supported.iter_mut().enumerate() {
                        s.insert(row[j]);
                    }
                }
                if !any {
                    return Err(Wipeout);
                }
                for (j, a) in args.iter().enumerate() {
                    if let Arg::Var(v) = a {
                        self.restrict(*v, &supported[j])?;
                    }
                }
                Ok(())
            }
        }
    }

    /// Whether `a = b` is possible: same class, or intersecting domains and no
    /// `≠` between the two classes.
    pub(crate) fn can_unify(&self, a: Arg, b: Arg) -> bool {
        self.work.set(self.work.get() + 1);
        match (a, b) {
            (Arg::Val(x), Arg::Val(y)) => x == y,
            (Arg::Var(v), Arg::Val(x)) | (Arg::Val(x), Arg::Var(v)) => self.domain(v).contains(x),
            (Arg::Var(v), Arg::Var(w)) => {
                let (rv, rw) = (self.find(v), self.find(w));
                rv == rw
                    || (self.domain[rv as usize].intersects(&self.domain[rw as usize])
                        && !self.separated(rv, rw))
            }
        }
    }

    /// Whether a `≠` joins classes `rv` and `rw`.
    fn separated(&self, rv: u32, rw: u32) -> bool {
        let (small, other) = if self.watch[rv as usize].len() <= self.watch[rw as usize].len() {
            (rv, rw)
        } else {
            (rw, rv)
        };
        self.watch[small as usize]
            .iter()
            .any(|&p| match self.props[p as usize] {
                Prop::Neq(Arg::Var(x), Arg::Var(y)) => {
                    let (fx, fy) = (self.find(x), self.find(y));
                    (fx == small && fy == other) || (fx == other && fy == small)
                }
                _ => false,
            })
    }

    /// Whether `a = b` holds in every solution the domains allow.
    pub(crate) fn entails_eq(&self, a: Arg, b: Arg) -> bool {
        if let (Arg::Var(v), Arg::Var(w)) = (a, b)
            && self.find(v) == self.find(w)
        {
            return true;
        }
        matches!((self.value(a), self.value(b)), (Some(x), Some(y)) if x == y)
    }

    /// Whether `a ≠ b` holds in every solution the domains allow.
    pub(crate) fn entails_neq(&self, a: Arg, b: Arg) -> bool {
        !self.can_unify(a, b)
    }

    /// The variables (class representatives) with more than one value left.
    pub(crate) fn unbound(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.parent.len() as u32)
            .filter(|&v| self.parent[v as usize] == v && self.domain[v as usize].len() > 1)
    }
}

/// Domains of the model's value types, and the conversion of terms.
#[derive(Clone, Debug)]
pub(crate) struct Values {
    pub(crate) universe: Universe,
    object_ids: Vec<chronicle::ObjectId>,
}

impl Values {
    pub(crate) fn new(model: &Model, ints: Vec<i64>) -> Result<Values, PlanError> {
        let universe = Universe::new(model.objects().len(), ints)?;
        // An `ObjectId` is only handed out by the model: every object is an
        // instance of its own declared type.
        let mut object_ids: Vec<chronicle::ObjectId> = Vec::new();
        let mut types: Vec<TypeId> = model.objects().iter().map(|o| o.type_id).collect();
        types.sort();
        types.dedup();
        for t in types {
            object_ids.extend(model.instances_of(t));
        }
        object_ids.sort();
        object_ids.dedup();
        Ok(Values {
            universe,
            object_ids,
        })
    }

    pub(crate) fn value(&self, index: u32) -> Value {
        let i = index as usize;
        match self.object_ids.get(i) {
            Some(&o) => Value::Object(o),
            None => {
                if let Some(k) = self.universe.int(index) {
                    Value::Int(k)
                } else {
                    Value::Bool(i == self.universe.objects + 1)
                }
            }
        }
    }

    pub(crate) fn index(&self, value: Value) -> Result<u32, PlanError> {
        self.universe
            .index(value)
            .ok_or_else(|| PlanError::Unsupported(format!("value {value:?} outside the model")))
    }

    /// The initial domain of a variable of type `value_type`.
    pub(crate) fn domain_of(
        &self,
        model: &Model,
        value_type: &ValueType,
    ) -> Result<Domain, PlanError> {
        let n = self.universe.len();
        let mut d = Domain::empty(n);
        match value_type {
            ValueType::Object(t) => {
                for o in model.instances_of(*t) {
                    d.insert(o.index() as u32);
                }
            }
            ValueType::Boolean => {
                d.insert(self.universe.objects as u32);
                d.insert(self.universe.objects as u32 + 1);
            }
            ValueType::Integer { min, max } => {
                for (k, &i) in self.universe.ints.iter().enumerate() {
                    if min.is_none_or(|m| m <= i) && max.is_none_or(|m| i <= m) {
                        d.insert((self.universe.objects + 2 + k) as u32);
                    }
                }
            }
            ValueType::Real { .. } => {
                return Err(PlanError::Unsupported(
                    "a variable of real type (numeric fluents)".into(),
                ));
            }
        }
        Ok(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Brute force: the values of each variable that some row allows, the
    /// row agreeing with every variable's domain and with the equalities
    /// between positions that share a variable.
    fn supported(rows: &[Vec<u32>], scope: &[u32], domains: &[Vec<u32>]) -> Option<Vec<Vec<u32>>> {
        let mut out = vec![Vec::new(); domains.len()];
        let mut any = false;
        for row in rows {
            let fits = scope
                .iter()
                .zip(row)
                .all(|(&v, x)| domains[v as usize].contains(x))
                && scope.iter().enumerate().all(|(i, &v)| {
                    scope[..i]
                        .iter()
                        .zip(row)
                        .all(|(&w, &y)| w != v || y == row[i])
                });
            if fits {
                any = true;
                for (&v, &x) in scope.iter().zip(row) {
                    out[v as usize].push(x);
                }
            }
        }
        for (v, values) in out.iter_mut().enumerate() {
            if !scope.contains(&(v as u32)) {
                *values = domains[v].clone();
            }
            values.sort_unstable();
            values.dedup();
        }
        any.then_some(out)
    }

    /// Work counts one per unification test and [`REVISION_WORK`] per
    /// revision, and a pop does not take it back.
    #[test]
    fn work_counts_unification_tests_and_revisions_and_is_not_undone() {
        let mut b = Bindings::new(Vec::new());
        let mut dom = Domain::empty(3);
        (0..3).for_each(|x| dom.insert(x));
        let (v, w) = (b.add_var(dom.clone()), b.add_var(dom));
        assert_eq!(b.work(), 0);
        assert!(b.can_unify(Arg::Var(v), Arg::Var(w)));
        assert_eq!(b.work(), 1);
        b.push();
        b.post_neq(Arg::Var(v), Arg::Var(w));
        let mut one = Domain::empty(3);
        one.insert(1);
        assert!(b.restrict(v, &one).is_ok());
        let before = b.work();
        assert!(b.propagate().is_ok());
        let revisions = (b.work() - before) / REVISION_WORK;
        assert!(revisions >= 1 && (b.work() - before).is_multiple_of(REVISION_WORK));
        assert!(!b.domain(w).contains(1));
        b.pop();
        assert!(b.domain(w).contains(1));
        assert_eq!(b.work(), before + revisions * REVISION_WORK);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// One table constraint propagated (with its column index) leaves
        /// exactly the supported values, or wipes out when no row fits.
        #[test]
        fn table_propagation_is_generalised_arc_consistency(
            rows in prop::collection::vec(prop::collection::vec(0u32..6, 3), 0..40),
            scope in prop::collection::vec(0u32..3, 3),
            domains in prop::collection::vec(prop::collection::btree_set(0u32..6, 1..6), 3),
        ) {
            let domains: Vec<Vec<u32>> = domains.into_iter().map(|d| d.into_iter().collect()).collect();
            let mut b = Bindings::new(vec![rows.clone()]);
            for d in &domains {
                let mut dom = Domain::empty(6);
                d.iter().for_each(|&x| dom.insert(x));
                b.add_var(dom);
            }
            b.post_table(0, scope.iter().map(|&v| Arg::Var(v)).collect());
            let result = b.propagate();
            match supported(&rows, &scope, &domains) {
                None => prop_assert!(result.is_err()),
                Some(expected) => {
                    // One revise reaches the fixpoint for a single table.
                    prop_assert!(result.is_ok());
                    for (v, values) in expected.iter().enumerate() {
                        let got: Vec<u32> = b.domain(v as u32).iter().collect();
                        prop_assert_eq!(&got, values, "variable {}", v);
                    }
                }
            }
        }
    }
}
