//! The incremental STN as the planner uses it: on a network of a few hundred
//! timepoints, open a level, add a constraint, read bounds, backtrack.
//!
//! `cargo bench -p stnu --bench stn`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use stnu::generator::SplitMix64;
use stnu::{Interval, Stn, Timepoint};

/// A chain-and-cross network of `n` timepoints after the origin.
fn base(n: usize, rng: &mut SplitMix64) -> Stn {
    let mut stn = Stn::new();
    let t: Vec<Timepoint> = (0..n).map(|_| stn.add_timepoint()).collect();
    for i in 0..n {
        let _ = stn.add_constraint(stn.origin(), t[i], Interval::new(0, 10_000));
        if i > 0 {
            let _ = stn.add_constraint(
                t[i - 1],
                t[i],
                Interval::new(rng.range(0, 5), rng.range(5, 50)),
            );
        }
        if i > 10 && rng.chance(0.3) {
            let j = (rng.next_u64() % i as u64) as usize;
            let _ = stn.add_constraint(t[j], t[i], Interval::at_least(rng.range(0, 20)));
        }
    }
    stn
}

/// Two timepoints of [`base`]'s `n` drawn at random, the earlier first.
fn ordered_pair(rng: &mut SplitMix64, n: usize) -> (Timepoint, Timepoint) {
    let a = 1 + (rng.next_u64() % n as u64) as usize;
    let b = 1 + (rng.next_u64() % n as u64) as usize;
    (Timepoint::new(a.min(b)), Timepoint::new(a.max(b)))
}

fn push_add_pop(c: &mut Criterion) {
    let mut rng = SplitMix64::new(3);
    let n = 300;
    let mut stn = base(n, &mut rng);
    let pairs: Vec<(Timepoint, Timepoint, i64)> = (0..1024)
        .map(|_| {
            let (x, y) = ordered_pair(&mut rng, n);
            (x, y, rng.range(0, 200))
        })
        .collect();
    let mut i = 0;
    c.bench_function("stn/push-add-pop/300", |b| {
        b.iter(|| {
            let (x, y, w) = pairs[i % pairs.len()];
            i += 1;
            stn.push();
            let r = stn.add_constraint(x, y, Interval::at_least(w));
            black_box((r.is_ok(), stn.earliest(y), stn.latest(x)));
            stn.pop();
        })
    });
}

/// The planner's threat checks: below each new level, the same entailment
/// queries over and over (here 64 pairs), while each level adds one
/// constraint. Most answers are remembered from the level above.
fn queries_below_new_levels(c: &mut Criterion) {
    let mut rng = SplitMix64::new(5);
    let n = 300;
    let mut stn = base(n, &mut rng);
    let queries: Vec<(Timepoint, Timepoint, i64)> = (0..64)
        .map(|_| {
            let (x, y) = ordered_pair(&mut rng, n);
            (y, x, -rng.range(0, 40))
        })
        .collect();
    let additions: Vec<(Timepoint, Timepoint, i64)> = (0..1024)
        .map(|_| {
            let (x, y) = ordered_pair(&mut rng, n);
            (x, y, rng.range(0, 200))
        })
        .collect();
    let mut i = 0;
    c.bench_function("stn/queries-below-new-levels/300", |b| {
        b.iter(|| {
            let (x, y, w) = additions[i % additions.len()];
            i += 1;
            stn.push();
            let _ = stn.add_constraint(x, y, Interval::at_least(w));
            let entailed = queries
                .iter()
                .filter(|&&(from, to, bound)| stn.within(from, to, bound))
                .count();
            black_box(entailed);
            // Every eighth level stays open (up to 64), as a dive's do.
            if i % 8 != 0 || stn.level() > 64 {
                stn.pop();
            }
        })
    });
}

criterion_group!(benches, push_add_pop, queries_below_new_levels);
criterion_main!(benches);
