//! The incremental STN with random push/pop equals Floyd–Warshall (and
//! Johnson) recomputed from scratch, on 10 000 random operation sequences.

use proptest::prelude::*;
use stnu::{AddError, DistanceGraph, Interval, Stn, Timepoint};

#[derive(Clone, Debug)]
enum Op {
    AddTimepoint,
    Add(usize, usize, Option<i64>, Option<i64>),
    Push,
    Pop,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        1 => Just(Op::AddTimepoint),
        6 => (0usize..8, 0usize..8, proptest::option::of(-10i64..=10), proptest::option::of(-10i64..=10))
            .prop_map(|(a, b, lo, hi)| Op::Add(a, b, lo, hi)),
        2 => Just(Op::Push),
        2 => Just(Op::Pop),
    ]
}

/// The constraints the network should hold, by decision level.
#[derive(Default)]
struct Model {
    timepoints: Vec<usize>,
    constraints: Vec<Vec<(usize, usize, Interval)>>,
}

impl Model {
    fn graph(&self, extra: Option<(usize, usize, Interval)>) -> DistanceGraph {
        let n = *self.timepoints.last().expect("base level");
        let mut g = DistanceGraph::new(n);
        for &(a, b, iv) in self.constraints.iter().flatten().chain(extra.iter()) {
            if let Some(h) = iv.hi {
                g.add_edge(Timepoint::new(a), Timepoint::new(b), h);
            }
            if let Some(l) = iv.lo {
                g.add_edge(Timepoint::new(b), Timepoint::new(a), -l);
            }
        }
        g
    }
}

fn run(ops: &[Op]) -> Result<(), TestCaseError> {
    let mut stn = Stn::new();
    let mut model = Model {
        timepoints: vec![1],
        constraints: vec![Vec::new()],
    };
    for _ in 0..3 {
        stn.add_timepoint();
    }
    *model.timepoints.last_mut().expect("base") = 4;
    for op in ops {
        let work = stn.work();
        match *op {
            Op::AddTimepoint => {
                let t = stn.add_timepoint();
                *model.timepoints.last_mut().expect("level") += 1;
                prop_assert_eq!(t.index() + 1, stn.num_timepoints());
            }
            Op::Push => {
                stn.push();
                let n = *model.timepoints.last().expect("level");
                model.timepoints.push(n);
                model.constraints.push(Vec::new());
            }
            Op::Pop => {
                let popped = stn.pop();
                prop_assert_eq!(popped, model.timepoints.len() > 1);
                if popped {
                    model.timepoints.pop();
                    model.constraints.pop();
                }
            }
            Op::Add(a, b, lo, hi) => {
                let n = stn.num_timepoints();
                let (a, b) = (a % n, b % n);
                let iv = Interval { lo, hi };
                let oracle = model.graph(Some((a, b, iv))).floyd_warshall();
                match stn.add_constraint(Timepoint::new(a), Timepoint::new(b), iv) {
                    Ok(_) => {
                        prop_assert!(oracle.is_ok(), "accepted an inconsistent constraint");
                        model
                            .constraints
                            .last_mut()
                            .expect("level")
                            .push((a, b, iv));
                    }
                    Err(AddError::Inconsistent(inc)) => {
                        prop_assert!(oracle.is_err(), "rejected a consistent constraint");
                        // The rejected constraint and the cycle's constraints are
                        // inconsistent on their own.
                        let mut g = DistanceGraph::new(n);
                        for c in inc
                            .cycle
                            .iter()
                            .map(|&c| stn.constraint(c).expect("listed constraint exists"))
                            .chain([(Timepoint::new(a), Timepoint::new(b), iv)])
                        {
                            if let Some(h) = c.2.hi {
                                g.add_edge(c.0, c.1, h);
                            }
                            if let Some(l) = c.2.lo {
                                g.add_edge(c.1, c.0, -l);
                            }
                        }
                        prop_assert!(
                            g.bellman_ford().is_err(),
                            "cycle {:?} is consistent",
                            inc.cycle
                        );
                    }
                    Err(AddError::Invalid(e)) => return Err(TestCaseError::fail(format!("{e}"))),
                }
            }
        }
        // The work counter only grows: undoing a level keeps it.
        prop_assert!(stn.work() >= work);
        compare(&mut stn, &model)?;
    }
    Ok(())
}

fn compare(stn: &mut Stn, model: &Model) -> Result<(), TestCaseError> {
    let n = *model.timepoints.last().expect("level");
    prop_assert_eq!(stn.num_timepoints(), n);
    let g = model.graph(None);
    let fw = g.floyd_warshall().expect("the model stays consistent");
    prop_assert_eq!(&fw, &g.johnson().expect("consistent"));
    let o = stn.origin();
    let schedule = stn.schedule();
    for (a, b, iv) in model.constraints.iter().flatten() {
        prop_assert!(
            iv.contains(schedule[*b] - schedule[*a]),
            "schedule violates a constraint"
        );
    }
    for i in 0..n {
        let t = Timepoint::new(i);
        prop_assert_eq!(stn.latest(t), fw.upper(o, t), "latest of {}", i);
        prop_assert_eq!(
            stn.earliest(t),
            fw.upper(t, o).map(|d| -d),
            "earliest of {}",
            i
        );
    }
    let (a, b) = (Timepoint::new(n / 2), Timepoint::new(n - 1));
    prop_assert_eq!(stn.distance(a, b), fw.upper(a, b));
    for (x, y) in [(a, b), (b, a), (o, b), (b, o)] {
        let d = fw.upper(x, y);
        for bound in [-50, -7, -1, 0, 1, 7, 50]
            .into_iter()
            .chain(d.into_iter().flat_map(|d| [d - 1, d, d + 1]))
        {
            let expected = d.is_some_and(|d| d <= bound);
            // A bounded search answers right or not at all.
            let bounded = stn.try_within(x, y, bound, 1);
            prop_assert!(
                bounded.is_none_or(|w| w == expected),
                "try_within({:?}, {:?}, {}, 1)",
                x,
                y,
                bound
            );
            prop_assert_eq!(
                stn.within(x, y, bound),
                expected,
                "within({:?}, {:?}, {})",
                x,
                y,
                bound
            );
        }
    }
    prop_assert_eq!(stn.interval(b, a), fw.interval(b, a));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, ..ProptestConfig::default() })]

    #[test]
    fn incremental_stn_equals_floyd_warshall(ops in proptest::collection::vec(op(), 1..40)) {
        run(&ops)?;
    }
}

#[test]
fn rejected_constraint_leaves_the_network_unchanged() {
    let mut stn = Stn::new();
    let a = stn.add_timepoint();
    let b = stn.add_timepoint();
    let c1 = stn
        .add_constraint(stn.origin(), a, Interval::new(0, 10))
        .unwrap();
    let c2 = stn.add_constraint(a, b, Interval::new(5, 5)).unwrap();
    assert_eq!(stn.latest(b), Some(15));
    let err = stn
        .add_constraint(b, stn.origin(), Interval::at_least(0))
        .unwrap_err();
    match err {
        AddError::Inconsistent(inc) => {
            let mut cycle = inc.cycle.clone();
            cycle.sort();
            assert_eq!(cycle, vec![c1, c2]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(stn.num_constraints(), 2);
    assert_eq!((stn.earliest(b), stn.latest(b)), (Some(5), Some(15)));
}

#[test]
fn work_counts_the_searches_of_a_query_not_its_fast_paths() {
    let mut stn = Stn::new();
    let a = stn.add_timepoint();
    let b = stn.add_timepoint();
    stn.add_constraint(stn.origin(), a, Interval::new(0, 10))
        .unwrap();
    stn.add_constraint(stn.origin(), b, Interval::new(0, 10))
        .unwrap();
    stn.add_constraint(a, b, Interval::new(0, 3)).unwrap();
    let before = stn.work();
    // b − a ≤ 20 follows from the origin's bounds: no search.
    assert!(stn.within(a, b, 20));
    assert_eq!(stn.work(), before);
    // b − a ≤ 3 needs the path a → b: a search.
    assert!(stn.within(a, b, 3));
    assert!(stn.work() > before);
}

/// A query a search answered is answered again from what the search
/// established: for one unit of work while no constraint is added, and
/// after screening only the edges added since when none of them can shorten
/// the path.
#[test]
fn a_searched_answer_is_remembered_until_a_new_edge_may_change_it() {
    let mut stn = Stn::new();
    let o = stn.origin();
    let t: Vec<Timepoint> = (0..5).map(|_| stn.add_timepoint()).collect();
    for (k, &x) in t.iter().enumerate() {
        let window = if k < 3 { (0, 100) } else { (200, 300) };
        stn.add_constraint(o, x, Interval::new(window.0, window.1))
            .unwrap();
    }
    // A chain t0 → t1 → t2, each step of 0 to 10.
    stn.add_constraint(t[0], t[1], Interval::new(0, 10))
        .unwrap();
    stn.add_constraint(t[1], t[2], Interval::new(0, 10))
        .unwrap();
    // t2 − t0 ≤ 15 is not entailed (20 is possible), but no schedule kept
    // tells: a search.
    let before = stn.work();
    assert!(!stn.within(t[0], t[2], 15));
    let searched = stn.work() - before;
    assert!(searched > 0);
    let before = stn.work();
    assert!(!stn.within(t[0], t[2], 15));
    assert_eq!(stn.work(), before + 1, "asked again: one unit, no search");
    // t4 at most 50 after t3, both much later than the chain: an edge that
    // cannot shorten it, screened, not searched.
    stn.push();
    stn.add_constraint(t[3], t[4], Interval::at_most(50))
        .unwrap();
    let before = stn.work();
    assert!(!stn.within(t[0], t[2], 15));
    assert!(stn.work() - before < searched, "screened, not searched");
    // An edge that does shorten it: t2 − t0 ≤ 12 by t1 − t0 ≤ 2.
    stn.add_constraint(t[0], t[1], Interval::new(0, 2)).unwrap();
    assert!(stn.within(t[0], t[2], 15));
    // Undone, the shorter path is gone again.
    stn.pop();
    assert!(!stn.within(t[0], t[2], 15));
    assert_eq!(stn.try_within(t[0], t[2], 15, 0), Some(false));
}

/// An edge that the network already implies changes no distance and is left
/// out of the graph the searches walk, when that is known without a search:
/// a duplicate, a weaker parallel edge, one the bounds from the origin imply,
/// one a remembered answer implies. One that only a search would find
/// implied is added, as is a tighter one; undone, the network is as before.
#[test]
fn an_edge_the_network_implies_is_left_out() {
    let mut stn = Stn::new();
    let o = stn.origin();
    let t: Vec<Timepoint> = (0..4).map(|_| stn.add_timepoint()).collect();
    stn.add_constraint(o, t[0], Interval::new(0, 3)).unwrap();
    stn.add_constraint(o, t[3], Interval::new(0, 10)).unwrap();
    stn.add_constraint(t[0], t[1], Interval::at_most(5))
        .unwrap();
    stn.add_constraint(t[1], t[2], Interval::at_most(5))
        .unwrap();
    let edges = |stn: &Stn| stn.distance_graph().edges.len();
    let base = edges(&stn);
    stn.push();
    // A duplicate and a weaker parallel edge.
    stn.add_constraint(t[0], t[1], Interval::at_most(5))
        .unwrap();
    stn.add_constraint(t[0], t[1], Interval::at_most(7))
        .unwrap();
    // t3 − t0 ≤ 10: t3 is at most 10, t0 at least 0.
    stn.add_constraint(t[0], t[3], Interval::at_most(10))
        .unwrap();
    assert_eq!(edges(&stn), base);
    // t2 − t0 ≤ 10 by the path through t1: added, unless a search has
    // found that path since the last edge.
    stn.push();
    stn.add_constraint(t[0], t[2], Interval::at_most(10))
        .unwrap();
    assert_eq!(edges(&stn), base + 1);
    stn.pop();
    assert!(stn.within(t[0], t[2], 10));
    stn.add_constraint(t[0], t[2], Interval::at_most(10))
        .unwrap();
    assert_eq!(edges(&stn), base);
    assert_eq!(stn.num_constraints(), 8);
    stn.add_constraint(t[0], t[2], Interval::at_most(8))
        .unwrap();
    assert_eq!(edges(&stn), base + 1);
    assert_eq!(stn.distance(t[0], t[2]), Some(8));
    stn.pop();
    assert_eq!(edges(&stn), base);
    assert_eq!(stn.distance(t[0], t[2]), Some(10));
}

#[test]
fn malformed_constraints_are_errors() {
    let mut stn = Stn::new();
    let t = stn.add_timepoint();
    assert!(matches!(
        stn.add_constraint(t, Timepoint::new(7), Interval::new(0, 1)),
        Err(AddError::Invalid(_))
    ));
    assert!(matches!(
        stn.add_constraint(t, stn.origin(), Interval::at_most(i64::MAX)),
        Err(AddError::Invalid(_))
    ));
    assert!(matches!(
        stn.add_constraint(t, stn.origin(), Interval::new(3, 2)),
        Err(AddError::Inconsistent(_))
    ));
}
