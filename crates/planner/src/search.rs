//! TemPlan's search: nondeterministic choice of a resolver made by
//! best-first (weighted) or depth-first search over partial plans. One
//! [`PartialPlan`] is kept; moving to another node undoes decision levels to
//! the common ancestor and re-applies the resolvers on the way down.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::rc::Rc;
use std::time::Instant;

use chronicle::Model;

use crate::config::{
    Controllability, Outcome, PlanError, PlannerConfig, Progress, Ranking, SearchStats, Strategy,
};
use crate::flaws::{Flaw, Resolver};
use crate::sequential::{ForwardSearch, ForwardStep, SequentialProblem};
use crate::state::{PartialPlan, Prepared};

/// A search node: the resolver that made it from its parent, and the
/// forced separations its expansion applied (see [`Search::step`]).
struct Node {
    parent: u32,
    resolver: Option<Resolver>,
    /// Separations of threats that had only one, applied in place at its
    /// expansion, each in a decision level of its own after `resolver`'s:
    /// its plan, and its children's parent, is the plan with them.
    forced: Vec<Resolver>,
    /// Decision levels from φ0 to the plan it was created with (its forced
    /// separations not counted).
    depth: u32,
    /// Added to the node's rank: its path inserted `motivated` actions as
    /// supporters in a problem with a task network.
    penalty: u64,
}

const ROOT: u32 = u32::MAX;

/// The rank added per `motivated` action inserted as a supporter when φ0
/// has tasks: such problems mean their motivated actions to come from
/// refining tasks, so best-first tries that first, and flaw selection does
/// not count these resolvers (still complete: the penalised nodes stay
/// open). Measured on the corpus: without it, `docks-hier/hier.1`,
/// `race.arms_to_side1` and `brackets.1` are not solved in 10 s; with it
/// they are, as are the goal-only `docks-hier-pers.1` and
/// `international-travel.1`, which need the insertion.
const MOTIVATED_INSERTION_PENALTY: u64 = 100;

/// The rank added per supporter inserted for a value it already requires
/// (its supporting change is `x == v :-> v`): such an action supports the
/// goal only in a plan that needs its other effects, where a later flaw
/// would insert it for one of those and link the goal to it; flaw selection
/// does not count these resolvers either. Asking every new supporter to
/// change the value instead (airport p03 in 18.9 s) cost completeness: the
/// goal's supporter must come after such an action, a persistence cannot
/// cross its change, and with exact resolver counts airport p01, p02 and
/// pipesworld p01 were reported unsolvable. Without this rank airport p03
/// (which FAPE solves) was not solved in 60 s (307 377 nodes), with it in
/// 161 277 nodes; pipesworld p02 pays for it, 165 769 nodes against 26 159.
const SELF_CHANGE_PENALTY: u64 = 100;

/// The rank a child made by `resolver` adds to its parent's: see
/// [`MOTIVATED_INSERTION_PENALTY`] and [`SELF_CHANGE_PENALTY`]. Resolvers
/// with a penalty are not counted by [`select`].
fn penalty(plan: &PartialPlan<'_>, hierarchical: bool, resolver: &Resolver) -> u64 {
    let mut p = 0;
    if hierarchical && plan.inserts_motivated(resolver) {
        p += MOTIVATED_INSERTION_PENALTY;
    }
    if plan.inserts_self_change(resolver) {
        p += SELF_CHANGE_PENALTY;
    }
    p
}

/// The open nodes, in the order the strategy explores them.
enum Open {
    Best(BinaryHeap<Reverse<(u64, Reverse<u32>, u32)>>),
    /// A dive's stack, the next node on top; a bounded dive's children
    /// beyond its bound wait in [`DiveBound`].
    Depth(Vec<u32>, Option<DiveBound>),
}

/// A bounded dive's limit on g + h (instances plus heuristic and penalty)
/// and the children that exceeded it. When the stack is empty the limit
/// grows to admit the least of them, and by half at least, and those within
/// it go back on the stack: a depth-first search of plans of growing size,
/// which no recursion can lead down forever, and which expands no node
/// twice.
#[derive(Default)]
struct DiveBound {
    limit: Option<u64>,
    deferred: Vec<(u64, u32)>,
}

/// A bounded dive's first limit: this many times the g + h of φ0's child
/// it ranks last (the greatest h plus penalty), or of 4 if that is less.
const DIVE_BOUND_FACTOR: u64 = 2;

impl Open {
    fn pop(&mut self) -> Option<u32> {
        match self {
            Open::Best(h) => h.pop().map(|Reverse((_, _, id))| id),
            Open::Depth(stack, bound) => {
                if stack.is_empty()
                    && let Some(b) = bound
                    && let Some(least) = b.deferred.iter().map(|&(f, _)| f).min()
                {
                    let old = b.limit.unwrap_or(0);
                    let limit = least.max(old + old / 2);
                    b.limit = Some(limit);
                    let (mut back, beyond): (Vec<_>, Vec<_>) =
                        b.deferred.drain(..).partition(|&(f, _)| f <= limit);
                    b.deferred = beyond;
                    back.sort_by_key(|&(f, id)| (Reverse(f), Reverse(id)));
                    stack.extend(back.into_iter().map(|(_, id)| id));
                }
                stack.pop()
            }
        }
    }
}

/// Moves `plan` from the node of `path` to node `target`.
fn goto(
    plan: &mut PartialPlan<'_>,
    nodes: &[Node],
    path: &mut Vec<u32>,
    target: u32,
    replayed: &mut u64,
) -> bool {
    let mut wanted = Vec::new();
    let mut n = target;
    while n != 0 {
        wanted.push(n);
        n = nodes[n as usize].parent;
    }
    wanted.reverse();
    let common = path.iter().zip(&wanted).take_while(|(a, b)| a == b).count();
    for n in path.drain(common..).rev() {
        for _ in 0..=nodes[n as usize].forced.len() {
            plan.undo();
        }
    }
    for &n in &wanted[common..] {
        let node = &nodes[n as usize];
        let Some(r) = &node.resolver else {
            return false;
        };
        *replayed += 1 + node.forced.len() as u64;
        if !plan.apply(r) {
            return false;
        }
        // The forced separations succeeded when they were found.
        for (applied, f) in node.forced.iter().enumerate() {
            if !plan.apply(f) {
                for _ in 0..=applied {
                    plan.undo();
                }
                return false;
            }
        }
        path.push(n);
    }
    true
}

/// Which flaw to resolve: the first dead end or single-resolver flaw (in the
/// order of [`PartialPlan::flaws`]: threats first), else a threat between
/// assertions on one ground state variable, else the unrefined task that
/// may start first (FAPE's hierarchical-first order), else the fewest
/// resolvers, and only then a threat that exists for some values of the
/// assertions' arguments only. Stopping at the first single-resolver flaw
/// measured 32% faster on the dock-worker-robots problem than scanning
/// every flaw.
///
/// Refining tasks in the order of their earliest start, before open goals,
/// refines a plan front to back: the supporters a goal may get from the
/// tasks before it are in the plan by the time the goal is listed (see
/// [`Flaw::UnsupportedAssertion`]). Measured on the 141 problems at 20 s
/// against ranking tasks with the goals by resolver count: 85 solved
/// instead of 80, none lost (dwr.5 in 2.5 s, docks-hier-pers.2 in 0.08 s,
/// handover-hier.3 in 0.9 s, handover-flat.2 in 18.1 s, satellite_ipc8-hier
/// p01 in 6.2 s), 74 s instead of 90 s in all on the 80 both solve.
///
/// Deferring the threats of unbound arguments (least commitment: each would
/// otherwise be separated by a guess, most often `x ≠ y`, long before the
/// plan says which objects act) solved 18 more of the 88 corpus problems
/// unsolved at 60 s (docks-flat.1, blocks p04-1, satellite_ipc8 p01–p03,
/// tms, pipesworld, logistics p05-0…) in 10 s each, and lost one of the
/// 53 solved (satellite_ipc4_timewindows p04, which a member of the
/// portfolio that does not defer them solves, see [`members`]). Ranking them
/// with the other flaws by resolver count instead solved only 9 of those 18.
///
/// [`FlawOrder`] changes four of these rules, and how resolvers are
/// counted ([`FlawOrder::exact_counts`]).
fn select(
    plan: &mut PartialPlan<'_>,
    flaws: &[Flaw],
    hierarchical: bool,
    order: FlawOrder,
) -> (Flaw, Vec<Resolver>) {
    if !order.exact_counts {
        return select_by_rank(plan, flaws, hierarchical, order);
    }
    let mut best: Option<(SelectionKey, Flaw, Vec<Resolver>, Option<Probed>)> = None;
    let deferred = |plan: &PartialPlan<'_>, f: &Flaw| deferred_threat(plan, order, f);
    // Deferred threats are listed last. While other flaws are left, one is
    // chosen only if forced, so only that is checked (without building its
    // resolvers): the same choice, at a fraction of the cost when thousands
    // of them are open (satellite_ipc8-hier).
    let only_deferred = flaws.first().is_some_and(|f| deferred(plan, f).is_some());
    for f in flaws {
        if !only_deferred
            && let Some((i, j)) = deferred(plan, f)
            && !plan.forced_threat(i, j)
        {
            continue;
        }
        let rank = flaw_class(plan, order, f);
        let rs = plan.resolvers(f);
        // Penalised resolvers do not count (see `MOTIVATED_INSERTION_PENALTY`).
        let counted = |plan: &PartialPlan<'_>, r: &Resolver| penalty(plan, hierarchical, r) == 0;
        // With exact counts each candidate is applied to be counted, but
        // only as far as the count can still matter: a flaw whose class and
        // start rank after the best one's is chosen only if forced, so two
        // viable resolvers settle it; with the same class and start, as
        // many as the best one has.
        let (n, probed) = if order.exact_counts && rs.len() > 1 {
            let limit = match &best {
                Some(((bc, bs, bt, _), ..)) if rank > (*bc, *bs, *bt) => 2,
                Some(((bc, bs, bt, bn), ..)) if rank == (*bc, *bs, *bt) => (*bn).max(2),
                _ => usize::MAX,
            };
            let mut probed: Probed = vec![None; rs.len()];
            let mut n = 0;
            for (k, r) in rs.iter().enumerate() {
                if n == limit {
                    break;
                }
                if counted(plan, r) {
                    let v = plan.viable(r);
                    probed[k] = Some(v);
                    n += usize::from(v);
                }
            }
            (n, Some(probed))
        } else {
            (rs.iter().filter(|r| counted(plan, r)).count(), None)
        };
        let key = if n <= 1 {
            (0, 0, 0, n)
        } else {
            (rank.0, rank.1, rank.2, n)
        };
        if best.as_ref().is_none_or(|(k, ..)| key < *k) {
            best = Some((key, f.clone(), rs, probed));
        }
        if n <= 1 {
            break;
        }
    }
    let (_, f, rs, probed) = best.expect("select is called with at least one flaw");
    // With exact counts, the chosen flaw's candidates not probed yet (its
    // penalised ones) are probed now: its children are the viable ones.
    let rs = match probed {
        None => rs,
        Some(probed) => rs
            .into_iter()
            .zip(probed)
            .filter(|(r, v)| v.unwrap_or_else(|| plan.viable(r)))
            .map(|(r, _)| r)
            .collect(),
    };
    (f, rs)
}

/// [`select`] when resolvers are not counted exactly, choosing as it does
/// (the first forced flaw in the listing's order, else among the flaws of
/// the least class and start the first of the fewest resolvers) but
/// counting in full only the resolvers of the flaws of the least class and
/// start: of any other, two tell whether it is forced (none cut off is
/// penalised, see [`PartialPlan::resolvers_up_to`]; a threat's are
/// counted by [`PartialPlan::forced_threat`]).
fn select_by_rank(
    plan: &mut PartialPlan<'_>,
    flaws: &[Flaw],
    hierarchical: bool,
    order: FlawOrder,
) -> (Flaw, Vec<Resolver>) {
    let counted = |plan: &PartialPlan<'_>, rs: &[Resolver]| {
        rs.iter()
            .filter(|r| penalty(plan, hierarchical, r) == 0)
            .count()
    };
    // Deferred threats are listed last and rank last: unless they are all
    // that is left, the least rank is among the flaws before them.
    let others = flaws
        .iter()
        .position(|f| deferred_threat(plan, order, f).is_some())
        .unwrap_or(flaws.len());
    let ranked = if others == 0 { flaws.len() } else { others };
    let ranks: Vec<_> = flaws[..ranked]
        .iter()
        .map(|f| flaw_class(plan, order, f))
        .collect();
    let least = ranks.iter().min().copied();
    let mut best: Option<(usize, &Flaw, Vec<Resolver>)> = None;
    for (k, f) in flaws.iter().enumerate() {
        if k >= ranked
            && let Some((i, j)) = deferred_threat(plan, order, f)
            && !plan.forced_threat(i, j)
        {
            continue;
        }
        let rank = ranks
            .get(k)
            .copied()
            .unwrap_or_else(|| flaw_class(plan, order, f));
        let rs = match f {
            _ if Some(rank) == least => plan.resolvers(f),
            // Cheap binding-only separations are counted first.
            Flaw::ConflictingAssertions(i, j) if !plan.forced_threat(*i, *j) => continue,
            Flaw::ConflictingAssertions(..) => plan.resolvers(f),
            _ => plan.resolvers_up_to(f, 2),
        };
        let n = counted(plan, &rs);
        if n <= 1 {
            return (f.clone(), rs);
        }
        if Some(rank) == least && best.as_ref().is_none_or(|&(m, ..)| n < m) {
            best = Some((n, f, rs));
        }
    }
    let (_, f, rs) = best.expect("select is called with at least one flaw");
    (f.clone(), rs)
}

/// The pair of a threat that [`select`] defers in `order`: one between
/// assertions on the same state variable only for some values of their
/// arguments.
fn deferred_threat(plan: &PartialPlan<'_>, order: FlawOrder, f: &Flaw) -> Option<(usize, usize)> {
    match f {
        Flaw::ConflictingAssertions(i, j) if order.defer_threats => {
            (!plan.same_state_variable(*i, *j)).then_some((*i, *j))
        }
        _ => None,
    }
}

/// The class and start of [`SelectionKey`] for a flaw that is not forced.
fn flaw_class(plan: &PartialPlan<'_>, order: FlawOrder, f: &Flaw) -> (u8, i64, u8) {
    if order.earliest_first {
        let (threat, goal) = if order.goals_before_threats {
            (1, 0)
        } else {
            (0, 1)
        };
        return match f {
            Flaw::ConflictingAssertions(i, j) => (
                4,
                plan.earliest_need(*i).max(plan.earliest_need(*j)),
                threat,
            ),
            Flaw::UnsupportedAssertion(a) => (4, plan.earliest_need(*a), goal),
            Flaw::UnrefinedTask(t) => (4, plan.earliest_start(*t), 2),
            _ => (5, 0, 0),
        };
    }
    let (class, start) = match f {
        _ if deferred_threat(plan, order, f).is_some() => (6, 0),
        Flaw::UnsupportedAssertion(a) if order.goals_by_abstraction => {
            (1, i64::from(plan.abstraction_level(*a)))
        }
        Flaw::ConflictingAssertions(..) => (2, 0),
        Flaw::UnsupportedAssertion(_) if order.goals_first => (3, 0),
        Flaw::UnsupportedAssertion(a) if order.goals_by_time => (4, plan.earliest_need(*a)),
        Flaw::UnrefinedTask(t) => (4, plan.earliest_start(*t)),
        _ => (5, 0),
    };
    (class, start, 0)
}

/// Per candidate resolver of a flaw, whether [`PartialPlan::viable`] found
/// it viable; `None` where [`select`] did not probe it (exact counts only).
type Probed = Vec<Option<bool>>;

/// How [`select`] ranks a flaw, least first: its class (forced, goal when
/// goals rank by abstraction, threat, goal when goals come first, task (and
/// goal when goals rank by time, and every flaw when the earliest comes
/// first), other, deferred threat), the abstraction level of a goal's state
/// variable or the earliest start of a task (or time a goal is needed, or a
/// threat's later assertion starts), which kind goes first at the same time
/// (threat, goal, task; earliest first only), the number of resolvers.
type SelectionKey = (u8, i64, u8, usize);

/// How [`select`] departs from its default order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FlawOrder {
    /// Open goals come before unrefined tasks (problems with a task
    /// network): a method's own conditions are linked, and its variables
    /// bound, before its subtasks are refined.
    goals_first: bool,
    /// Open goals rank with the unrefined tasks by the earliest time each is
    /// needed (an assertion's start, a task's start), as FAPE's `earliest`
    /// flaw comparator ranks them, instead of after every task: the plan
    /// is refined front to back, goals and tasks alike.
    goals_by_time: bool,
    /// Threats that exist only for some values of their arguments wait
    /// (the default); `false` ranks them with the other threats.
    defer_threats: bool,
    /// Open goals wait for the unrefined tasks that may support them (the
    /// default, [`PartialPlan::set_goals_wait`]).
    goals_wait: bool,
    /// Each flaw with several candidate resolvers counts only those that
    /// apply and leave no threat unsolvable ([`PartialPlan::viable`]), as
    /// FAPE counts its open goals' resolvers: more flaws are seen to be
    /// forced or dead ends, at the price of applying the candidates of the
    /// flaws looked at. A flaw's candidates are applied only while its count
    /// can still beat the best flaw's (two, for a flaw that wins only if
    /// forced), which chooses as applying them all does, in 1.4 to 2 times
    /// less time (docks-hier hier.2c: 8 663 nodes in 3.3 s instead of 4.7 s,
    /// with the search alone).
    exact_counts: bool,
    /// A waiting goal waits only for the tasks whose ground refinements may
    /// change its ground state variable
    /// ([`PartialPlan::set_goals_wait_by_arguments`]).
    goals_wait_by_arguments: bool,
    /// Open goals come before threats (and tasks), the more abstract state
    /// variables' first (their level in the abstraction hierarchy), then by
    /// resolver count: FAPE's `ogf` and `abs` flaw comparators. Linking the
    /// goals of a level first leaves the actions that serve them to bring
    /// in the goals of the levels below, so the plan is built top down
    /// (see `members` for what it solves).
    goals_by_abstraction: bool,
    /// Open goals do not wait: each may also be committed to an open task
    /// that may change its state variable in time
    /// ([`PartialPlan::set_goals_commit`]), and no `motivated` action is
    /// inserted to support one (FAPE's downward-only action insertion).
    goals_commit: bool,
    /// Every flaw ranks by the earliest time it is about (a task's start,
    /// the time a goal is needed, the later start of a threat's two
    /// assertions), as FAPE's flaw order for entirely hierarchical problems
    /// (`earliest` first) does: the plan is refined front to back. At the
    /// same time threats come first, then goals, then tasks: a method's
    /// conditions at its start are linked before its subtasks, which may
    /// start at the same time, are refined. With tasks before goals (FAPE's
    /// `hier-fifo` before `ogf`) the search alone did not solve blocks
    /// full-hier p04-0 to p04-2 in 20 s: `uncover(onA)` was refined before
    /// `[start] on(onA) == a` said what `onA` is, to a depth of 6 852 in
    /// 60 s on p05-0. Goals first: p04-0, p04-1, p04-2 in 1 933, 16 623 and
    /// 6 516 nodes, docks-full-hier p0 in 428 nodes instead of 5 541,
    /// hiking p03 in 1 033 instead of 3 805, turnandopen_ipc8-hier p00 in
    /// 2 439 instead of 2 584 (release, `--strategy front-to-back`, session
    /// 22, before [`Member::drops_dead_children`]).
    earliest_first: bool,
    /// With [`earliest_first`](Self::earliest_first), goals come before
    /// threats at the same time: a goal's link binds variables on which a
    /// threat's separations would branch (docks-hier hier.3: the bounded
    /// front-to-back search alone in 4 485 nodes instead of 8 552).
    goals_before_threats: bool,
}

impl FlawOrder {
    const DEFAULT: FlawOrder = FlawOrder {
        goals_first: false,
        goals_by_time: false,
        defer_threats: true,
        goals_wait: true,
        exact_counts: false,
        goals_wait_by_arguments: false,
        goals_by_abstraction: false,
        goals_commit: false,
        earliest_first: false,
        goals_before_threats: false,
    };
}

/// The work a best-first search of a portfolio does in its turn, in the
/// units of [`Search::work`]: about 7 to 9 ms, computed from the time of a
/// unit (68 to 87 ns, see [`PartialPlan::work`]), not timed.
///
/// Turns are measured in work, not in expansions: a dive's deep nodes cost
/// far more than best-first's shallow ones (on handover-flat.2, with turns
/// of 64 and 16 expansions, the two dives took 91 % of the time, 1 500
/// expansions each in 10 s against 6 000 for each best-first search). Work
/// follows the time and, unlike the clock, keeps the searches
/// deterministic. The network's work alone did not follow it well enough,
/// since unification tests, propagation and threat checks were not
/// counted: 97 to 739 ns a unit among the searches of turnandopen_ipc8-hier
/// p02's portfolio (the front-to-back search, on the cheapest units, had
/// 6 s of the 60), 145 to 1 644 ns among those of satellite_ipc8-hier
/// p04's.
const SLICE: u64 = 3 * 32_768;

/// The work a depth-first search of a portfolio does in its turn: a
/// quarter of [`SLICE`], so that adding the dives to the portfolio slows the
/// best-first searches by a fifth rather than by half. Measured on the
/// corpus (with turns counted in expansions): the dives solve
/// satellite_ipc8 p01 and p02 and logistics-hier p04-0, which best-first
/// does not in 10 s, and with equal turns best-first lost airport p04 (37 s
/// alone) at 60 s.
const DIVE_SLICE: u64 = SLICE / 4;

/// The work of one expansion besides its plan's ([`PartialPlan::work`]:
/// flaw listing, resolvers, heuristic), in the units of [`Search::work`]
/// (fitted with the plan's weights: 14 µs).
const EXPANSION_WORK: u64 = 160;

/// What one expansion step of a [`Search`] found.
enum Step {
    /// The search goes on.
    Open,
    /// A solution (its candidate passed the controllability check).
    Solved,
    /// No open node is left: no plan exists.
    Exhausted,
}

/// One best-first or depth-first search over the partial plans of φ0, under
/// one ranking; it can be stopped after any expansion and resumed.
struct Search<'m> {
    plan: PartialPlan<'m>,
    nodes: Vec<Node>,
    open: Open,
    /// `path[k]` is the node of decision level k + 1; node 0 (φ0) is level 0.
    path: Vec<u32>,
    weight: u64,
    /// Work per turn in a portfolio.
    slice: u64,
    /// Nodes it expanded.
    expansions: u64,
    /// The work it may have done by the end of its current turn.
    allowance: u64,
    hierarchical: bool,
    order: FlawOrder,
    controllability: Controllability,
    /// See [`Member::drops_dead_children`].
    drops_dead_children: bool,
    /// While it runs: the forward search whose plan seeds this one
    /// ([`Member::sequential`]).
    forward: Option<ForwardSearch>,
    /// The forward search's work once it is done.
    forward_work: u64,
    /// Whether running out of nodes proves that no plan exists: not for a
    /// search seeded by a sequential plan, whose root is not φ0.
    proves_unsolvable: bool,
    /// It has given up (its forward search found no plan, or the plan did
    /// not lift, or its seeded space ran out): it takes no more turns.
    idle: bool,
}

impl<'m> Search<'m> {
    /// The search from φ0; `None` when φ0's constraints are inconsistent.
    fn new(
        prep: &Rc<Prepared<'m>>,
        config: &PlannerConfig,
        Member {
            strategy,
            ranking,
            order,
            bounded,
            weight,
            turn,
            drops_dead_children,
            sequential,
        }: Member,
    ) -> Result<Option<Search<'m>>, PlanError> {
        let model = prep.model;
        let Some(mut plan) = PartialPlan::from_prepared(Rc::clone(prep), config.controllability)?
        else {
            return Ok(None);
        };
        plan.set_ranking(ranking);
        plan.set_goals_wait(order.goals_wait && !order.goals_commit);
        plan.set_goals_commit(order.goals_commit);
        plan.set_goals_wait_by_arguments(order.goals_wait_by_arguments);
        let forward = if sequential {
            SequentialProblem::new(&plan).map(ForwardSearch::new)
        } else {
            None
        };
        Ok(Some(Search {
            idle: sequential && forward.is_none(),
            forward,
            forward_work: 0,
            proves_unsolvable: !sequential,
            plan,
            nodes: vec![Node {
                parent: ROOT,
                resolver: None,
                forced: Vec::new(),
                depth: 0,
                penalty: 0,
            }],
            open: match strategy {
                Strategy::DepthFirst | Strategy::FrontToBack | Strategy::Sequential => {
                    Open::Depth(vec![0], bounded.then(DiveBound::default))
                }
                Strategy::BestFirst | Strategy::Portfolio => {
                    Open::Best(BinaryHeap::from([Reverse((0, Reverse(0), 0))]))
                }
            },
            path: Vec::new(),
            weight: u64::from(weight.unwrap_or(config.heuristic_weight)),
            expansions: 0,
            allowance: 0,
            slice: match turn {
                Some(work) => work,
                None if strategy == Strategy::DepthFirst && !bounded => DIVE_SLICE,
                None => SLICE,
            },
            hierarchical: !model.problem().tasks.is_empty(),
            order,
            controllability: config.controllability,
            drops_dead_children,
        }))
    }

    /// Its work so far: its plan's ([`PartialPlan::work`]) plus
    /// [`EXPANSION_WORK`] per expansion, plus its forward search's.
    fn work(&self) -> u64 {
        let forward = self
            .forward
            .as_ref()
            .map_or(self.forward_work, ForwardSearch::work);
        self.plan.work() + EXPANSION_WORK * self.expansions + forward
    }

    /// One expansion of the forward search; once it has found a plan, the
    /// plan lifted into the root (or the search idle).
    fn step_forward(&mut self, stats: &mut SearchStats) {
        let Some(forward) = &mut self.forward else {
            return;
        };
        let found = forward.step();
        stats.nodes_expanded += 1;
        match found {
            ForwardStep::Open => return,
            ForwardStep::Exhausted => self.idle = true,
            ForwardStep::Found(steps) => self.idle = self.plan.lift(&steps).is_err(),
        }
        self.forward_work = forward.work();
        self.forward = None;
    }

    /// Expands the next open node; on [`Step::Solved`] the plan is the
    /// solution's.
    fn step(&mut self, stats: &mut SearchStats, last_flaws: &mut u64, depth: &mut u64) -> Step {
        if self.forward.is_some() {
            self.step_forward(stats);
            return Step::Open;
        }
        if self.idle {
            return Step::Open;
        }
        let Some(id) = self.open.pop() else {
            if self.proves_unsolvable {
                return Step::Exhausted;
            }
            self.idle = true;
            return Step::Open;
        };
        let plan = &mut self.plan;
        if !goto(
            plan,
            &self.nodes,
            &mut self.path,
            id,
            &mut stats.resolvers_replayed,
        ) {
            return Step::Open;
        }
        stats.nodes_expanded += 1;
        self.expansions += 1;
        // A threat with one separation left gets no node of its own: when
        // the flaw chosen is one, it is separated here, with every other
        // such threat on one ground state variable (listed first, they are
        // chosen before any other flaw, one node each), and the flaws are
        // listed again. The same tree as one node per forced separation
        // (taken in another order where best-first ranked such a node after
        // others), at a listing per pass instead of one per separation
        // (pipesworld_deadlines p02, open flaws at weight 2: two thirds of
        // the 40 625 expansions were such threats; 13 043 expansions now).
        let mut forced = Vec::new();
        let (flaws, resolvers) = loop {
            let flaws = plan.flaws();
            if flaws.is_empty() {
                break (flaws, Vec::new());
            }
            let (flaw, resolvers) = select(plan, &flaws, self.hierarchical, self.order);
            if !matches!(flaw, Flaw::ConflictingAssertions(..)) || resolvers.len() != 1 {
                break (flaws, resolvers);
            }
            let before = forced.len();
            let mut alive = plan.separate_forced_threats(&flaws, &mut forced);
            // A threat of unbound arguments (which the pass leaves: a goal
            // or task forced after it would come first), or one that exact
            // counts found forced where the pass's count does not: it is
            // separated alone.
            if alive && forced.len() == before {
                alive = plan.apply(&resolvers[0]);
                if alive {
                    forced.extend(resolvers);
                }
            }
            if !alive {
                stats.forced_separations += forced.len() as u64;
                self.nodes[id as usize].forced = forced;
                return Step::Open;
            }
        };
        stats.forced_separations += forced.len() as u64;
        let forced_levels = forced.len() as u32;
        self.nodes[id as usize].forced = forced;
        *last_flaws = flaws.len() as u64;
        *depth = u64::from(self.nodes[id as usize].depth);
        if flaws.is_empty() {
            if self.controllability == Controllability::Dynamic {
                let dc = plan
                    .network()
                    .is_ok_and(|net| stnu::rul(&net).is_controllable());
                if !dc {
                    stats.rejected_not_dc += 1;
                    return Step::Open;
                }
            }
            return Step::Solved;
        }
        let depth = self.nodes[id as usize].depth + forced_levels + 1;
        let mut children = Vec::new();
        for r in resolvers {
            let first_new = plan.assertions.len();
            if plan.apply(&r) {
                if self.drops_dead_children && plan.has_unsolvable_threat_since(first_new) {
                    plan.undo();
                    continue;
                }
                let g = plan.instances().len() as u64;
                let h = plan.heuristic();
                plan.undo();
                // No refinement can support some open goal: prune.
                let Some(h) = h else {
                    continue;
                };
                stats.nodes_generated += 1;
                stats.max_depth = stats.max_depth.max(u64::from(depth));
                let child = self.nodes.len() as u32;
                let penalty =
                    self.nodes[id as usize].penalty + penalty(plan, self.hierarchical, &r);
                self.nodes.push(Node {
                    parent: id,
                    resolver: Some(r),
                    forced: Vec::new(),
                    depth,
                    penalty,
                });
                children.push((g + self.weight * h + penalty, h + penalty, child, g));
            }
        }
        match &mut self.open {
            Open::Best(heap) => {
                for (f, _, child, _) in children {
                    heap.push(Reverse((f, Reverse(depth), child)));
                }
            }
            Open::Depth(stack, bound) => {
                // Best (least h plus penalty, so that a dive tries
                // motivated insertions last; then first listed) on top.
                children.sort_by_key(|&(_, h, child, _)| (Reverse(h), Reverse(child)));
                for (_, h, child, g) in children {
                    let f = g + h;
                    let Some(b) = bound else {
                        stack.push(child);
                        continue;
                    };
                    if f > *b.limit.get_or_insert(DIVE_BOUND_FACTOR * f.max(4)) {
                        b.deferred.push((f, child));
                    } else {
                        stack.push(child);
                    }
                }
            }
        }
        Step::Open
    }
}

/// One search of a portfolio.
#[derive(Clone, Copy, Debug)]
struct Member {
    strategy: Strategy,
    ranking: Ranking,
    order: FlawOrder,
    /// A dive bounded by [`DiveBound`]. Its turns are a best-first
    /// search's: with an unbounded dive's quarter turn, the fifth search of
    /// a task network solved 87 of the 141 problems at 20 s instead of 90.
    bounded: bool,
    /// The heuristic's weight in a best-first search; `None`:
    /// [`PlannerConfig::heuristic_weight`].
    weight: Option<u32>,
    /// The work of each of its turns, whatever the strategy; `None`: an
    /// unbounded dive's [`DIVE_SLICE`], any other search's [`SLICE`].
    /// [`DIVE_SLICE`] for a best-first search that solves few problems, but
    /// those in few nodes; several slices for the front-to-back search of an
    /// entirely hierarchical problem's portfolio (see [`members`]).
    turn: Option<u64>,
    /// A child whose new assertions leave a threat that no separation can
    /// resolve ([`PartialPlan::has_unsolvable_threat_since`]) is not
    /// generated. For the front-to-back search, which expands every child
    /// it ranks first: on turnandopen_ipc8-hier p00, 1 293 of its 2 439
    /// nodes were such children, 1 278 of them a goal linked to a change
    /// that a later change of the same state variable must follow (1 146
    /// nodes with the check, 2.5 s instead of 4.0). Not for the other
    /// dives: with it the bounded dive of blocks_ipc2-full-hier p05-1 took
    /// 2.5 times as long per node, and the portfolio did not solve that
    /// problem in 70 s (45.6 s without).
    drops_dead_children: bool,
    /// Before its own search, a forward search over the ground actions
    /// finds a sequential plan and lifts it into its root
    /// ([`crate::sequential`]); then it searches from there (finding the
    /// lifted plan a solution at once, unless its STNU is not
    /// controllable). It never proves a problem unsolvable.
    sequential: bool,
}

impl Member {
    fn new(strategy: Strategy, ranking: Ranking, order: FlawOrder) -> Member {
        Member {
            strategy,
            ranking,
            order,
            bounded: false,
            weight: None,
            turn: None,
            drops_dead_children: false,
            sequential: false,
        }
    }

    /// The search seeded by a sequential plan ([`Member::sequential`]), a
    /// dive from the lifted plan.
    fn sequential() -> Member {
        Member {
            sequential: true,
            turn: Some(8 * SLICE),
            ..Member::new(Strategy::DepthFirst, Ranking::HAdd, FlawOrder::DEFAULT)
        }
    }

    /// A best-first search of the default flaw order whose heuristic has
    /// weight `weight`.
    fn weighted(ranking: Ranking, weight: u32) -> Member {
        Member {
            weight: Some(weight),
            ..Member::new(Strategy::BestFirst, ranking, FlawOrder::DEFAULT)
        }
    }
    /// h_add best-first whose open goals wait only for the tasks that may
    /// change their ground state variable
    /// ([`FlawOrder::goals_wait_by_arguments`]).
    fn waiting_by_arguments() -> Member {
        Member::new(
            Strategy::BestFirst,
            Ranking::HAdd,
            FlawOrder {
                goals_wait_by_arguments: true,
                ..FlawOrder::DEFAULT
            },
        )
    }

    /// FAPE's search of an entirely hierarchical problem
    /// ([`Strategy::FrontToBack`]): a dive that ranks children by open flaws,
    /// refines every flaw earliest first ([`FlawOrder::earliest_first`]),
    /// defers no threat, and commits open goals to the tasks whose ground
    /// refinements may support them ([`FlawOrder::goals_commit`], by
    /// arguments).
    fn front_to_back() -> Member {
        Member {
            drops_dead_children: true,
            ..Member::new(
                Strategy::DepthFirst,
                Ranking::OpenFlaws,
                FlawOrder {
                    goals_commit: true,
                    earliest_first: true,
                    defer_threats: false,
                    goals_wait: false,
                    goals_wait_by_arguments: true,
                    ..FlawOrder::DEFAULT
                },
            )
        }
    }

    /// The front-to-back search as a bounded dive ([`DiveBound`]: plans of
    /// growing size), goals before threats at the same time
    /// ([`FlawOrder::goals_before_threats`]): a recursion that the dive
    /// follows down forever (docks-full-hier p0's `navigate`, whose every
    /// refinement but the recursive one failed) cannot hold it.
    fn front_to_back_bounded() -> Member {
        let dive = Member::front_to_back();
        Member {
            bounded: true,
            order: FlawOrder {
                goals_before_threats: true,
                ..dive.order
            },
            ..dive
        }
    }

    /// The same search with open goals ranked by abstraction
    /// ([`FlawOrder::goals_by_abstraction`]).
    fn by_abstraction(self) -> Member {
        Member {
            order: FlawOrder {
                goals_by_abstraction: true,
                ..self.order
            },
            ..self
        }
    }
}

/// The searches `config` asks for: one per strategy and ranking (best-first
/// before depth-first, h_add before open flaws), in the default flaw order.
/// The full portfolio (both strategies, both rankings) is a list of its
/// own for each kind of problem, departing from that one as follows:
/// - with a task network, a seventh search, h_add best-first on quarter
///   turns, has goals that wait only for the tasks that may change their
///   ground state variable ([`FlawOrder::goals_wait_by_arguments`]): a goal
///   no open task can support is resolved (or found a dead end) at once
///   instead of after every task is refined. Alone it solves
///   handover-hier.4 in 974 nodes (0.08 s), which no search solved in 60 s
///   (FAPE fails to load it), and handover-hier.3b in 0.2 s (5.3 s with goals
///   waiting for every task). In the place of the usual h_add search, at 10 s
///   on the 85 problems of the 141 whose domain has methods: 54 solved
///   instead of 51, none lost, but at 60 s on the 141, dwr.5 (FAPE 8 s) took
///   61 s instead of 24 s: that search solves it, in 23 192 nodes (7.7 s)
///   alone instead of 18 225 (4.3 s). In every search but the exact-counts
///   one: 53 of the 85, the same two gained; in every search: 53, but
///   docks-hier hier.2 (FAPE 12.8 s) lost, which the exact-counts search
///   solves alone in 0.4 s with goals waiting for every task, and not in
///   20 s by arguments. As its own search: handover-hier.4 in 2.7 s,
///   handover-hier.3b in 2.2 s, dwr.5 in 34.5 s, hier.2 in 9.1 s (the
///   portfolio alone on each). An eighth, the same search on quarter turns
///   with open goals before threats and tasks by abstraction
///   ([`FlawOrder::goals_by_abstraction`]), solves docks-full-hier p0 alone
///   in 5 644 nodes (0.4 s), which the seventh does not in 40 000 (FAPE
///   11.1 s; p1 likewise), and does not solve handover-hier.4 in 40 000. At
///   60 s on the 72 problems of the 141 with a task network: 55 solved
///   instead of 54, p0 and p1 gained (6.1 and 7.8 s); in the seventh's
///   place, 54: handover-hier.4 lost. Docks-hier hier.2c and
///   satellite_ipc8-hier p04, solved in 51 and 43 s without it, took 64 s
///   with it in a run of their own, in 683 002 and 34 947 nodes instead of
///   675 277 and 34 202: they are within seconds of the limit either way
///   (41 and 32 s in a first 60 s run of the 141 with the seventh search by
///   abstraction instead, on a faster day).
/// - with a task network whose actions are all `motivated` (an entirely
///   hierarchical problem, as FAPE calls it), the h_add dive of the usual
///   order (the third search) gives way to FAPE's search of such problems
///   ([`Member::front_to_back`], [`Strategy::FrontToBack`]), on the same
///   quarter turns; in the 141, no such problem was solved by that dive in
///   session 18's run at 60 s. Alone (release), the new search solves
///   hiking p03, p05 and p06 in 3.5 to 5.3 s (FAPE fails to load them, no
///   search of ours solved them in 60 s), docks-full-hier p0, p0b, p1 in
///   0.7 to 0.9 s (5 to 11 s in the portfolio before), turnandopen-hier p00
///   and p01 in 2 630 and 3 743 nodes (11 to 17 s and 17 to 26 s; FAPE 6.5
///   and 7.6 s), which no other search solves in 60 s; it does not solve
///   blocks full-hier p04-*, docks-hier hier.2*, tms-hier p03 and beyond in
///   20 s. Each of its parts is needed on turnandopen-hier p00 (alone, 30 s
///   each): without commitments (insertions instead), without the earliest
///   first order, without goals matched to tasks by arguments, or with
///   motivated insertions, it is not solved. At 60 s on the 41 entirely
///   hierarchical problems of the 141: 29 solved against 26 (hiking p03,
///   p05, p06 gained in 33, 52 and 41 s), none lost. Given more of the
///   work it solves turnandopen-hier in the portfolio but costs others
///   more than it gains: on turns of three [`SLICE`]s as a ninth search, 28
///   (hier.2c lost: the new search's deep nodes take about twice the time
///   per unit of work of the others', 16.4 of 30 s on hier.2c with 34 % of
///   the work); of eight, 29 (turnandopen-hier p00 and p01 in 32 and 52 s,
///   but hier.2b, hier.2c and tms-hier p06 lost). Session 20 made its
///   nodes cheaper (the STN's remembered queries, threats rechecked only
///   among the pairs still open, bounded forced checks: 1 000 nodes of
///   turnandopen-hier p00 in 8.6 billion instructions instead of 31.2) and
///   gave it turns of two [`SLICE`]s: on the 20 of those 41
///   problems that any build solves slowly or not at all, at 60 s, 13
///   solved against 10 on quarter turns (turnandopen-hier p00 and p01 in 25
///   and 34 s, hiking p07 in 57 s), none lost; on one slice, 12 (p00 and
///   p01 in 43 and 58 s); on four (a build whose STN work did not yet
///   count remembered queries), 13 (p00 and p01 in 11 and 15 s, hiking p07
///   in 40 s, but hier.2c took 60.05 s and hier.2b 31 s). Session 21
///   counted unification tests, revisions and threat checks as work
///   ([`PartialPlan::work`]): on two slices the new search's share of the
///   time rose to its share of the work (on turnandopen-hier p02 it had had
///   6 s of 60 with a quarter of the work), and on those 20 problems 13
///   were solved (p00 and p01 in 11 and 14 s, hiking p07 in 43 s, none
///   lost); on four slices, 15 (turnandopen-hier p02 and p03 in 38 and
///   41 s, hiking p07 in 35 s, none lost; hier.2c in 47 s, blocks full-hier
///   p05-1 in 46 s). Four kept.
/// - with a task network whose actions are all `motivated`, a ninth search:
///   the front-to-back search again, as a bounded dive with goals before
///   threats ([`Member::front_to_back_bounded`]). Session 26 restricted the
///   reachability analysis of such problems to what refining φ0's tasks may
///   bring in (`descendants_of_phi0`): the front-to-back dive alone then
///   solved docks-hier hier.2, hier.2b, hier.2c in 535, 647 and 245 nodes
///   (9 919, 33 627, 2 738 before), but no longer docks-full-hier p0, p0b,
///   p1, p1b (it followed `navigate`'s recursion down forever, 2 000 nodes
///   in 20 s at depth 1 000), and not hier.3 in 20 s (153 002 nodes). As a
///   bounded dive with goals before threats, alone at 20 s on the 41
///   entirely hierarchical problems of the 141: 28 solved (the dive: 32),
///   p0, p0b, p1, p1b in 1 070, 1 767, 3 131 and 5 396 nodes, hier.3 (FAPE
///   6.1 s, the last problem FAPE solves that we did not) in 4 485 (0.6 s);
///   without goals before threats 27, hier.3 in 8 552, p1b in 18 181.
/// - with a task network, the open-flaws dive gives way to an h_add best-first
///   search that selects goals first. Measured on the corpus at 20 s with goals
///   first in every search: hiking_ipc8-hier p1-2-8 solved (1.2 s) and p1-2-7
///   in 0.75 s instead of 9 s, but race move_obj1/1b and handover-hier.2, which
///   the usual order solves, lost. The h_add best-first search alone, goals
///   first, solves p1-2-8 in 1 430 nodes (0.45 s); no dive solved p1-2-8,
///   move_obj1/1b or handover-hier.2 in 10 s. A fifth search, also goals first,
///   is a bounded dive ([`DiveBound`]) whose goals do not wait for the tasks
///   that may support them: a recursive method's condition then binds its
///   variables before the recursion goes on (blocks_ipc2-full-hier's `uncover`,
///   whose condition `[start] on(onA) == a` picks the block to remove), and the
///   bound stops a recursion the conditions do not. Measured on the 141
///   problems at 20 s: as a best-first search, 87 solved instead of 85, none
///   lost (blocks full-hier p04-1 in 11.5 s, p05-1 in 14.6 s); as the bounded
///   dive, 90, none lost against that (p04-1 in 3.5 s, p05-1 in 8.7 s, and
///   satellite_ipc8-hier p02, p03 and p05 in 3.2, 8.9 and 14.9 s, all five of
///   which FAPE solves). With goals not waiting in the fourth search instead,
///   hiking p1-2-8 is lost; bounding the h_add dive of the usual order costs
///   logistics-hier p04-0 192 327 nodes instead of 210. Its open-flaws
///   best-first search ranks open goals with the tasks by time
///   ([`FlawOrder::goals_by_time`]). Alone, 8 s each, that search solves
///   tms-hier p05 (1.4 s) and p06 (3.2 s; FAPE 3.9 s), which no search in the
///   usual order or with goals first does, and springdoor door.1 and door.2
///   (0.10 s, 0.60 s), which among the others only the usual open-flaws search
///   solved fast; but on the other 66 problems of the 141 it solved 19 against
///   that search's 23 (eight lost, among them dwr.5, race move_obj1b and
///   blocks-hier p04-1, p05-0 and p05-1; four gained), and h_add in that order
///   solved 23 against 27. In the portfolio, on the 72 problems of the 141 with
///   a task network at 20 s: 44 solved, as many as at 60 s before; tms-hier p05
///   and p06 and brackets.2 gained; dwr.5 (29 s at 60 s, 4.4 s before),
///   handover-hier.3b and satellite_ipc8-hier p04 (25 s each at 60 s, 41 and 42
///   s before) take longer than 20 s.
/// - with a task network, the goals-first h_add best-first search counts
///   each unrefined task at the cost of its cheapest ground refinement
///   ([`Ranking::HAddTasks`]) instead of one. Alone at 10 s on the 85
///   problems of the 141 whose domain has methods, that search solves 36
///   instead of 33, none lost: race move_obj2 (1.5 s) and move_obj2b
///   (0.43 s), which no search solved in 60 s, and logistics-hier p04-0
///   (1.6 s); springdoor door.1 and door.2 take 0.02 s instead of 2.4 and
///   6.7 s. Task costs lose problems that FAPE solves in the other searches:
///   dwr.5 in the usual h_add best-first search (alone at 10 s, 39 solved
///   instead of 37, dwr.5 lost) and in the exact-counts search (42 instead of
///   43); in the two dives, logistics-hier p05-0, satellite_ipc8-hier p03 and
///   p05 and blocks full-hier p05-1 (none solved in 20 s; 0.04 to 2.6 s with
///   one per task). With task costs an open goal that a link may support
///   counts nothing instead of its h_add cost: alone, that search solves
///   docks-full-hier p0b in 5 140 nodes and p1b in 6 056 (FAPE solves
///   both; no search did in 60 s), and in the portfolio dwr.5 takes 13 986
///   nodes (0.7 to 1.4 s; 29 s at 60 s before). In the portfolio at 10 s on
///   the 85, 56 solved instead of 54 (tms-hier p05, 9.0 s before, lost);
///   counting such goals one each instead, 50; counting nothing for them
///   in every h_add search, 47.
/// - without one, the open-flaws dive gives way to an h_add dive that does
///   not defer threats, which solves satellite_ipc4_timewindows p04 in
///   208 nodes (0.12 s) where
///   every search that defers them fails in 8 s. Its open-flaws best-first
///   search gives way to best-first searches of lesser weight: open flaws
///   at weight 1, h_add at weight 1, open flaws at weight 2. Greedy
///   searches grow plans deep where a shallower one is right: alone, in
///   10 s, open flaws at weight 1 solves blocks p05-0
///   (6.4 s) and p05-1 (0.25 s), h_add at weight 1 docks-flat.2 (2.4 s),
///   open flaws at weight 2 satellite_ipc8 p05 (1.7 s), and no search at
///   weight 3 or dive solves any of them. These were measured on 75
///   problems of the 141 taken as flat, of which 65 are (the ten of
///   rovers-hier and tms-hier have a task network, so they ran the other
///   portfolio): of the 54 of them the portfolio solved at 60 s, open flaws
///   at weight 1 solves every one that open flaws at weight 3 solves; at
///   60 s without the h_add dive, 58 solved instead of 54, none lost. The
///   h_add dive stays: without it, seven rovers problems of the whole
///   corpus that it solves alone in 0.1–1.6 s were lost at 10 s; with it,
///   61 of the 82 (the 75 and those seven) are solved at 20 s against 55,
///   none lost. A seventh search, h_add best-first, takes quarter turns.
///   It ranked goals by time: alone it solved satellite_ipc4_timewindows
///   p05 in 0.03 s (FAPE 6.1 s), which no other search did in 8 s, and
///   none of the other 15 flat problems of the 141 unsolved at 60 s; in
///   the place of h_add at weight 1 it lost docks-flat.2. It now ranks
///   them by abstraction (next item), and solves p05 in 995 nodes (0.07 s)
///   and p04 in 2 179 (0.19 s), alone at 8 s.
/// - without one, every search but the first and the exact-counts one ranks
///   open goals before threats by abstraction
///   ([`FlawOrder::goals_by_abstraction`]), and a ninth, open flaws at
///   weight 2, keeps the usual order. Measured at 10 s on the 71 problems
///   of the 141 without a task network (the 56 whose domain has no
///   methods, and 15 of docks, handover, international-travel and
///   turnandopen_ipc8): 61 solved instead of 51, none lost. Gained:
///   library p3_3 (1.5 s) and driverlog p02 (5.3 s), which FAPE solves and
///   no search did in 60 s; driverlog p01 and turnandopen_ipc8 p00 and p01
///   (5.3, 2.8 and 7.1 s; FAPE reaches its 60 s limit on each);
///   airport_ipc4 p03 and its time-window variant, blocks p05-0,
///   docks-flat.3 and satellite_ipc8 p04 (0.2 to 9.8 s; 17 to 56 s at
///   60 s before). Alone, h_add at weight 1 by abstraction solves library p3_3
///   in 3 745 nodes, open flaws at weight 2 driverlog p02 in 836. With every
///   search by abstraction: 58 of the 71, docks-hier-pers.2, satellite_ipc8
///   p05 and tms p03 lost, which the first search solves in the usual order
///   (all but satellite_ipc8 p05, solved by open flaws at weight 2 in 1 589
///   nodes); with all but the first: 59 (satellite_ipc8 p05 lost); all but
///   the first and the fourth: 60, but driverlog p02 not solved in 10 s.
///   The exact-counts search solves tms p05 alone in the usual order in
///   2 644 nodes (1.6 s), not by abstraction in 30 s; in the portfolio at
///   60 s, tms p05 was lost with that search by abstraction and took 54 s
///   without.
///   Goals ranked by abstraction after the threats (only among goals)
///   solve neither library p3_3 nor driverlog p02 in 20 s. With a task
///   network, goals ranked by abstraction after the threats in every
///   search lost seven problems at 10 s (blocks full-hier p04-1 and
///   p05-1, hiking p1-2-8, race move_obj2 and move_obj2b, brackets.2,
///   satellite_ipc8-hier p03) and gained dwr.5.
/// - in both, a last search counts each flaw's resolvers exactly
///   ([`FlawOrder::exact_counts`]): h_add best-first with a task network,
///   on full turns, h_add at weight 1 without one, on quarter turns. With a
///   task network it is the search that solved docks-hier hier.2, hier.2b
///   and hier.2c in every run of the portfolio (FAPE 12.8, 11.4 and 3.6 s):
///   on quarter turns it had a twentieth of the portfolio's work, and
///   hier.2c took 51 s or more (the limit in some runs). At 60 s on the 72
///   problems of the 141 with a task network, one build run twice:
///   57 solved on full turns against 56, hier.2c gained (16.0 s), none
///   lost; hier.2 3.2 s instead of 12.1, hier.2b 12.4 instead of 39.5; the
///   others' share of the work falls by an eighth, and satellite_ipc8-hier
///   p04 took 51.6 s instead of 42.5, p05 25.0 instead of 16.1, tms-hier
///   p06 33.0 instead of 25.0. A trade-off at a short limit: at 10 s on the
///   301 problems with methods, 90 solved against 94 (hier.2 gained; five
///   lost that took 7.6 to 9.5 s, docks-full-hier p0 and p1 among them).
///   Alone it solves
///   docks-hier hier.2 in 4 640 nodes and docks-flat.3 in 1 406 (FAPE: 185
///   and 58 expansions), which no other search solved in 60 s (docks-flat.3
///   not in 300 s, 2.6 million nodes). With exact counts in every search
///   (and the old rule that every new supporter changes its value, which
///   made some searches report false dead ends, see `insert_supporter`), at
///   20 s on the 141 problems, hier.2, hier.2b and docks-flat.3 were solved
///   but about thirty others lost, most of them to time: each expansion
///   applied every candidate of every flaw it looked at, before the early stop
///   of [`FlawOrder::exact_counts`] (6 508 nodes in 59 s
///   on airport p03, measured in a build with debugging hooks).
/// - with a task network whose actions are not all `motivated`, the bounded
///   goals-first dive takes turns of two [`SLICE`]s: it is the search that
///   solves satellite_ipc8-hier (p01–p05 in 486 to 10 056 of its nodes; p04
///   in 1 145, 1.7 s alone, 9.2 s in the portfolio on one slice of the
///   5.75 its searches' turns add up to; FAPE 8.6 s). On two: p04 in 5.7 s, p03 2.3 s
///   instead of 4.3, p05 2.8 instead of 5.2, and the other problems of the
///   141 with such a task network, which other searches solve, 15 to 60 %
///   slower (handover-hier.4 1.3 to 1.7 s; none above 2 s). At 10 s on the
///   169 such problems of the corpus, 85 solved instead of 84:
///   satellite_ipc8-hier p04 and p06 gained, handover-hier.4c lost (7.5 s
///   at 60 s instead of 6.3; session 30, measured in release).
fn members(config: &PlannerConfig, hierarchical: bool, entirely: bool) -> Vec<Member> {
    let best_first = |ranking| Member::new(Strategy::BestFirst, ranking, FlawOrder::DEFAULT);
    let dive = |order| Member::new(Strategy::DepthFirst, Ranking::HAdd, order);
    if config.strategy == Strategy::Portfolio && config.ranking == Ranking::Portfolio {
        let goals_first = FlawOrder {
            goals_first: true,
            ..FlawOrder::DEFAULT
        };
        let goals_by_time = FlawOrder {
            goals_by_time: true,
            ..FlawOrder::DEFAULT
        };
        let exact_counts = FlawOrder {
            exact_counts: true,
            ..FlawOrder::DEFAULT
        };
        let waiting_by_arguments = Member {
            turn: Some(DIVE_SLICE),
            ..Member::waiting_by_arguments()
        };
        return if hierarchical {
            let mut searches = vec![
                best_first(Ranking::HAdd),
                Member::new(Strategy::BestFirst, Ranking::OpenFlaws, goals_by_time),
                if entirely {
                    Member {
                        turn: Some(4 * SLICE),
                        ..Member::front_to_back()
                    }
                } else {
                    dive(FlawOrder::DEFAULT)
                },
                Member::new(Strategy::BestFirst, Ranking::HAddTasks, goals_first),
                Member {
                    bounded: true,
                    turn: (!entirely).then_some(2 * SLICE),
                    ..dive(FlawOrder {
                        goals_wait: false,
                        ..goals_first
                    })
                },
                Member::new(Strategy::BestFirst, Ranking::HAdd, exact_counts),
                waiting_by_arguments,
                waiting_by_arguments.by_abstraction(),
            ];
            if entirely {
                searches.push(Member::front_to_back_bounded());
            }
            searches
        } else {
            vec![
                best_first(Ranking::HAdd),
                Member::weighted(Ranking::OpenFlaws, 1).by_abstraction(),
                Member::weighted(Ranking::HAdd, 1).by_abstraction(),
                Member::weighted(Ranking::OpenFlaws, 2).by_abstraction(),
                dive(FlawOrder::DEFAULT).by_abstraction(),
                dive(FlawOrder {
                    defer_threats: false,
                    ..FlawOrder::DEFAULT
                })
                .by_abstraction(),
                Member {
                    turn: Some(DIVE_SLICE),
                    ..best_first(Ranking::HAdd).by_abstraction()
                },
                Member {
                    order: exact_counts,
                    turn: Some(DIVE_SLICE),
                    ..Member::weighted(Ranking::HAdd, 1)
                },
                Member::weighted(Ranking::OpenFlaws, 2),
                Member::sequential(),
            ]
        };
    }
    if config.strategy == Strategy::FrontToBack {
        return vec![Member::front_to_back()];
    }
    if config.strategy == Strategy::Sequential {
        return vec![Member::sequential()];
    }
    let strategies: &[Strategy] = match config.strategy {
        Strategy::Portfolio => &[Strategy::BestFirst, Strategy::DepthFirst],
        Strategy::BestFirst => &[Strategy::BestFirst],
        Strategy::DepthFirst | Strategy::FrontToBack | Strategy::Sequential => {
            &[Strategy::DepthFirst]
        }
    };
    let rankings: &[Ranking] = match config.ranking {
        Ranking::Portfolio => &[Ranking::HAdd, Ranking::OpenFlaws],
        Ranking::HAdd => &[Ranking::HAdd],
        Ranking::HAddTasks => &[Ranking::HAddTasks],
        Ranking::OpenFlaws => &[Ranking::OpenFlaws],
    };
    strategies
        .iter()
        .flat_map(|&s| {
            rankings
                .iter()
                .map(move |&r| Member::new(s, r, FlawOrder::DEFAULT))
        })
        .collect()
}

/// Plans for `model`: refines φ0 until no flaw is left (TemPlan), under the
/// limits of `config`, calling `progress` every `config.progress_every`
/// expanded nodes. With [`Strategy::Portfolio`] or [`Ranking::Portfolio`]
/// the searches of the portfolio (one per strategy and ranking; with both,
/// the searches [`Strategy::Portfolio`] lists) run side by
/// side, taking turns of equal work (an unbounded dive's turn is a quarter
/// of a best-first search's), and the first answer wins (any one
/// exhausting its space proves that no plan exists). `Err` only for models
/// the planner cannot handle.
pub fn plan(
    model: &Model,
    config: &PlannerConfig,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome, PlanError> {
    let started = Instant::now();
    let mut stats = SearchStats::default();
    let finish = |mut stats: SearchStats| {
        stats.elapsed_seconds = started.elapsed().as_secs_f64();
        stats
    };
    let mut searches = Vec::new();
    let prep = Rc::new(Prepared::new(model)?);
    let hierarchical = !model.problem().tasks.is_empty();
    let entirely = hierarchical && prep.downward_only;
    for member in members(config, hierarchical, entirely) {
        match Search::new(&prep, config, member)? {
            Some(search) => searches.push(search),
            None => {
                return Ok(Outcome::Unsolvable {
                    stats: finish(stats),
                });
            }
        }
    }
    let (mut open_flaws, mut depth) = (0, 0);
    // A search's turn lasts while its work is under its allowance, which
    // grows by its slice at each of its turns: a search whose expansion
    // overran its turn skips turns until the others catch up.
    for search in &mut searches {
        search.allowance = search.work();
    }
    searches[0].allowance += searches[0].slice;
    let mut current = 0;
    loop {
        if config.timeout.is_some_and(|t| started.elapsed() >= t)
            || config.max_nodes.is_some_and(|m| stats.nodes_expanded >= m)
        {
            return Ok(Outcome::LimitReached {
                stats: finish(stats),
            });
        }
        if searches.iter().all(|s| s.idle) {
            // Only searches that make no claim were left, and they gave up.
            return Ok(Outcome::LimitReached {
                stats: finish(stats),
            });
        }
        // An idle search is passed over (some search is not idle).
        while searches[current].idle || searches[current].work() >= searches[current].allowance {
            current = (current + 1) % searches.len();
            searches[current].allowance += searches[current].slice;
        }
        let search = &mut searches[current];
        let before = stats.nodes_expanded;
        let step = search.step(&mut stats, &mut open_flaws, &mut depth);
        if config.progress_every > 0
            && stats.nodes_expanded > before
            && stats.nodes_expanded % config.progress_every == 0
        {
            progress(&Progress {
                nodes_expanded: stats.nodes_expanded,
                nodes_generated: stats.nodes_generated,
                depth,
                open_flaws,
                elapsed_seconds: started.elapsed().as_secs_f64(),
            });
        }
        match step {
            Step::Open => {}
            Step::Exhausted => {
                return Ok(Outcome::Unsolvable {
                    stats: finish(stats),
                });
            }
            Step::Solved => {
                let stats = finish(stats);
                return Ok(Outcome::Solved(Box::new(search.plan.to_plan(stats))));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flaws::tests::model;

    /// A bounded dive takes the nodes beyond its limit only once its stack
    /// is empty, raising the limit to the least of them (and by half at
    /// least), one limit at a time, and then none is left.
    #[test]
    fn a_bounded_dive_raises_its_limit_only_when_its_stack_is_empty() {
        let mut open = Open::Depth(
            vec![3],
            Some(DiveBound {
                limit: Some(10),
                deferred: vec![(20, 6), (12, 5), (14, 4)],
            }),
        );
        assert_eq!(open.pop(), Some(3));
        // Limit max(12, 15) = 15: nodes 5 and 4, the better (5) on top.
        assert_eq!(open.pop(), Some(5));
        assert_eq!(open.pop(), Some(4));
        // Limit max(20, 22) = 22: node 6.
        assert_eq!(open.pop(), Some(6));
        assert_eq!(open.pop(), None);
        let Open::Depth(_, Some(bound)) = open else {
            panic!("a bounded dive");
        };
        assert_eq!(bound.limit, Some(22));
    }

    /// Two tasks of φ0: `visit`, listed first, has two methods and may
    /// start at 20; `tour` has three and may start at 0.
    const TWO_TASKS: &str = "
type Room;
instance Room r0, r1, r2;
fluent Room loc;
action move(Room a, Room b) { duration := 3; [all] loc == a :-> b; };
action visit(Room target) {
  :decomposition { [all] loc == target; };
  :decomposition { constant Room from; [all] move(from, target); };
};
action tour(Room target) {
  :decomposition { [all] loc == target; };
  :decomposition { [all] move(r0, target); };
  :decomposition { [all] move(r2, target); };
};
[start] loc := r0;
[20, 30] visit(r2);
[0, 10] tour(r1);
";

    /// φ0 holds `loc = a`; the plan needs `b` over [10, 20] and `a` again
    /// at 30.
    const THERE_AND_BACK: &str = "
type Room;
instance Room a, b;
fluent Room loc;
action go(Room x, Room y) { duration := 5; [all] loc == x :-> y; };
[start] loc := a;
[10, 20] loc == b;
[30, 30] loc == a;
";

    /// φ0's partial plan, controllability ignored.
    fn phi0(m: &Model) -> PartialPlan<'_> {
        PartialPlan::new(m, Controllability::None)
            .expect("supported")
            .expect("consistent")
    }

    /// The first flaw of `plan` with a causal link among its candidates, and
    /// its candidates (in THERE_AND_BACK, the goal at 30).
    fn goal_with_a_link_candidate(plan: &mut PartialPlan<'_>) -> (Flaw, Vec<Resolver>) {
        let goal = plan
            .flaws()
            .into_iter()
            .find(|f| {
                plan.resolvers(f)
                    .iter()
                    .any(|r| matches!(r, Resolver::Link { .. }))
            })
            .expect("the goal at 30 has a link candidate");
        let candidates = plan.resolvers(&goal);
        (goal, candidates)
    }

    #[test]
    fn exact_counts_leave_out_a_link_whose_threat_nothing_can_separate() {
        let m = model(THERE_AND_BACK);
        let mut plan = phi0(&m);
        // The goal at 30: φ0's `a` persisting to 30 would cross [10, 20].
        let (goal, candidates) = goal_with_a_link_candidate(&mut plan);
        assert!(
            matches!(
                candidates.as_slice(),
                [Resolver::Link { .. }, Resolver::InsertAction { .. }]
            ),
            "{candidates:?}"
        );
        // The link applies; only the threat it leaves has no separation.
        assert!(plan.apply(&candidates[0]));
        plan.undo();
        assert!(!plan.viable(&candidates[0]));
        assert!(plan.viable(&candidates[1]));
        let flaws = [goal];
        let (_, usual) = select(&mut plan, &flaws, false, FlawOrder::DEFAULT);
        assert_eq!(usual.len(), 2);
        let exact = FlawOrder {
            exact_counts: true,
            ..FlawOrder::DEFAULT
        };
        let (_, counted) = select(&mut plan, &flaws, false, exact);
        assert_eq!(counted, vec![candidates[1].clone()]);
    }

    /// Every pair with an assertion from `first_new` on has the cached
    /// disjuncts `separation_constraints` computes afresh.
    fn assert_cached_separations_are_fresh(
        plan: &mut PartialPlan<'_>,
        first_new: usize,
        r: &Resolver,
    ) {
        for j in first_new..plan.assertions().len() {
            for i in 0..j {
                let fresh = chronicle::separation_constraints(
                    &plan.assertions()[i].assertion,
                    &plan.assertions()[j].assertion,
                );
                let cached = plan.raw_separations(i, j).map(|d| d.to_vec());
                assert_eq!(cached, fresh, "{r:?}: pair ({i}, {j})");
            }
        }
    }

    /// A pair's cached separation disjuncts survive the undoing of its
    /// assertions, but are used only for the assertions they were computed
    /// for: after another resolver puts another assertion at the same index,
    /// and after the first is re-applied, they are those computed afresh.
    #[test]
    fn cached_separations_follow_the_assertion_at_their_index() {
        let m = model(THERE_AND_BACK);
        let mut plan = phi0(&m);
        let (_, candidates) = goal_with_a_link_candidate(&mut plan);
        assert_eq!(candidates.len(), 2, "the goal at 30: {candidates:?}");
        let first_new = plan.assertions().len();
        let mut seen = Vec::new();
        for r in [&candidates[0], &candidates[1], &candidates[0]] {
            assert!(plan.apply(r));
            assert!(
                plan.assertions().len() > first_new,
                "{r:?} adds an assertion"
            );
            assert_cached_separations_are_fresh(&mut plan, first_new, r);
            seen.push(plan.assertions()[first_new].assertion.clone());
            plan.undo();
        }
        // The two resolvers put different assertions at the same index.
        assert_ne!(seen[0], seen[1]);
        assert_eq!(seen[0], seen[2]);
    }

    /// The two methods of `visit` add two assertions each: the first
    /// differ, the second are the same.
    const TWO_WAYS: &str = "
type Room;
instance Room a, b;
fluent Room loc;
action visit() {
  :decomposition { [start] loc == a; [end] loc == b; };
  :decomposition { [start] loc == b; [end] loc == b; };
};
[start] loc := a;
[0, 10] visit();
";

    /// When a resolver re-creates the same assertion at an index after a
    /// different one at an earlier index, the pair of the two is computed
    /// afresh: the earlier index's stamp has changed.
    #[test]
    fn cached_separations_follow_the_earlier_assertion_of_the_pair() {
        let m = model(TWO_WAYS);
        let mut plan = phi0(&m);
        let task = plan.flaws().into_iter().next().expect("the task of φ0");
        let methods = plan.resolvers(&task);
        assert_eq!(methods.len(), 2);
        let first_new = plan.assertions().len();
        let mut added = Vec::new();
        for r in &methods {
            assert!(plan.apply(r));
            assert_cached_separations_are_fresh(&mut plan, first_new, r);
            added.push(
                plan.assertions()[first_new..]
                    .iter()
                    .map(|a| a.assertion.clone())
                    .collect::<Vec<_>>(),
            );
            plan.undo();
        }
        let (one, other) = (&added[0], &added[1]);
        assert_eq!(one.len(), 2, "{one:?}");
        assert_ne!(one[0], other[0]);
        assert_eq!(one[1], other[1]);
    }

    /// The search `member` alone, from `model`'s φ0.
    fn alone(model: &Model, member: Member) -> Search<'_> {
        let prep = Rc::new(Prepared::new(model).expect("supported"));
        Search::new(&prep, &PlannerConfig::default(), member)
            .expect("supported")
            .expect("consistent")
    }

    /// The nodes `member` alone expands to solve `model`, within `budget`.
    fn nodes_alone(model: &Model, member: Member, budget: u64) -> Option<u64> {
        let mut search = alone(model, member);
        let mut stats = SearchStats::default();
        let (mut flaws, mut depth) = (0, 0);
        while stats.nodes_expanded < budget {
            match search.step(&mut stats, &mut flaws, &mut depth) {
                Step::Solved => return Some(stats.nodes_expanded),
                Step::Exhausted => return None,
                Step::Open => {}
            }
        }
        None
    }

    /// The first step's children: how many the root's flaw gave.
    fn children_of_root(model: &Model, member: Member) -> u64 {
        let mut search = alone(model, member);
        let mut stats = SearchStats::default();
        let (mut flaws, mut depth) = (0, 0);
        assert!(matches!(
            search.step(&mut stats, &mut flaws, &mut depth),
            Step::Open
        ));
        stats.nodes_generated
    }

    /// `[20] x == true` may be linked to the initial `x := true` or to
    /// `[12] x := true`; the first leaves `[10] x := false` inside the
    /// link's persistence, a threat that no separation resolves. The
    /// front-to-back search does not generate that child; without
    /// [`Member::drops_dead_children`] it does.
    #[test]
    fn the_front_to_back_search_generates_no_child_with_an_unsolvable_threat() {
        let m = model(
            "
            fluent boolean x;
            [start] x := true;
            [10] x := false;
            [12] x := true;
            [20] x == true;
            ",
        );
        assert_eq!(children_of_root(&m, Member::front_to_back()), 1);
        let keeping = Member {
            drops_dead_children: false,
            ..Member::front_to_back()
        };
        assert_eq!(children_of_root(&m, keeping), 2);
    }

    /// docks-flat.2: h_add at weight 1 alone solves it in 557 nodes with
    /// exact counts, in 19 451 without (measured in release).
    #[test]
    fn exact_counts_solve_docks_flat_2_in_far_fewer_nodes() {
        let m = crate::flaws::tests::corpus_model(
            "docks",
            "docks-flat.dom.anml",
            "docks-flat.2.pb.anml",
        );
        let usual = Member::weighted(Ranking::HAdd, 1);
        let exact = Member {
            order: FlawOrder {
                exact_counts: true,
                ..FlawOrder::DEFAULT
            },
            ..usual
        };
        let budget = 4_000;
        let counted = nodes_alone(&m, exact, budget);
        assert!(counted.is_some(), "exact counts: {counted:?}");
        assert_eq!(nodes_alone(&m, usual, budget), None);
    }

    /// springdoor door.1: h_add best-first with goals first alone solves it
    /// in 172 nodes with task costs, in 17 332 with one per task (measured
    /// in release).
    #[test]
    fn task_costs_solve_springdoor_door_1_in_far_fewer_nodes() {
        let m = crate::flaws::tests::corpus_model("springdoor", "door.dom.anml", "door.1.pb.anml");
        let goals_first = FlawOrder {
            goals_first: true,
            ..FlawOrder::DEFAULT
        };
        let one_per_task = Member::new(Strategy::BestFirst, Ranking::HAdd, goals_first);
        let task_costs = Member {
            ranking: Ranking::HAddTasks,
            ..one_per_task
        };
        solves_where_the_other_does_not(&m, task_costs, one_per_task, 2_000);
    }

    /// docks-full-hier p0b (two `bring` tasks, each solved alone in 115
    /// nodes by the portfolio): h_add best-first with goals first and task
    /// costs alone solves it in 5 140 nodes now that goals a link may support
    /// count nothing, and not in 18 746 (10 s) when they counted their h_add
    /// cost (measured in release).
    #[test]
    fn goals_a_link_may_support_count_nothing_with_task_costs() {
        let m = crate::flaws::tests::corpus_model(
            "docks-full-hier",
            "docks-full-hier.dom.anml",
            "docks-full-hier.p0b.pb.anml",
        );
        let goals_first = FlawOrder {
            goals_first: true,
            ..FlawOrder::DEFAULT
        };
        let task_costs = Member::new(Strategy::BestFirst, Ranking::HAddTasks, goals_first);
        let solved = nodes_alone(&m, task_costs, 8_000);
        assert!(solved.is_some(), "{solved:?}");
    }

    /// `solver` alone solves `model` within `budget` nodes, `other` does not.
    fn solves_where_the_other_does_not(model: &Model, solver: Member, other: Member, budget: u64) {
        let solved = nodes_alone(model, solver, budget);
        assert!(solved.is_some(), "{solver:?}: {solved:?}");
        assert_eq!(nodes_alone(model, other, budget), None, "{other:?}");
    }

    /// A delivery: `unload` needs the truck at p2 and changes `loaded` and
    /// `delivered`; `load` needs it at p1; `drive` changes only `at`.
    const DELIVERY: &str = "
type Place;
instance Place p1, p2;
fluent Place at;
fluent boolean loaded;
fluent boolean delivered;
action drive(Place a, Place b) { duration := 2; [all] at == a :-> b; };
action load() { duration := 1; [all] at == p1; [all] loaded == false :-> true; };
action unload() {
  duration := 1;
  [all] at == p2;
  [all] loaded == true :-> false;
  [end] delivered := true;
};
[start] at := p1;
[start] loaded := false;
[start] delivered := false;
[end] delivered == true;
";

    /// `loaded` and `delivered` change together, and both need `at`, which
    /// no action that changes `at` needs in turn: they share the top level,
    /// `at` is below.
    #[test]
    fn the_abstraction_hierarchy_puts_what_an_action_requires_below_what_it_changes() {
        let m = model(DELIVERY);
        let prep = Prepared::new(&m).expect("supported");
        let level = |name: &str| {
            let sv = m
                .state_variables()
                .iter()
                .position(|sv| sv.name == name)
                .expect("declared");
            prep.abstraction_level[sv]
        };
        assert_eq!(level("loaded"), 0);
        assert_eq!(level("delivered"), 0);
        assert_eq!(level("at"), 1);
    }

    /// Flat problems that FAPE solves and that no search in the usual order
    /// solved in 60 s (measured in release, each search alone at 10 s): with
    /// goals ranked by abstraction, h_add at weight 1 solves library p3_3 in
    /// 3 745 nodes and open flaws at weight 2 driverlog p02 in 836; in the
    /// usual order neither does in 10 s.
    #[test]
    fn goals_by_abstraction_solve_library_p3_3_and_driverlog_p02() {
        for (folder, domain, problem, usual, budget) in [
            (
                "library",
                "libraryflat.dom.anml",
                "libraryflat.p3_3.pb.anml",
                Member::weighted(Ranking::HAdd, 1),
                5_000,
            ),
            (
                "driverlog_ipc8",
                "driverlog_ipc8.dom.anml",
                "driverlog_ipc8.p02.pb.anml",
                Member::weighted(Ranking::OpenFlaws, 2),
                1_500,
            ),
        ] {
            let m = crate::flaws::tests::corpus_model(folder, domain, problem);
            solves_where_the_other_does_not(&m, usual.by_abstraction(), usual, budget);
        }
    }

    /// handover-hier.4 (which FAPE fails to load): h_add best-first alone
    /// solves it in 974 nodes when goals wait by arguments, and not in 15 s
    /// when they wait for every task that may change their state
    /// variable's symbol, nor in 40 000 when open goals come first by
    /// abstraction (measured in release).
    #[test]
    fn goals_waiting_by_arguments_solve_handover_hier_4() {
        let m = crate::flaws::tests::corpus_model(
            "handover-hier",
            "handover-hier.dom.anml",
            "handover-hier.4.pb.anml",
        );
        let by_symbol = Member::new(Strategy::BestFirst, Ranking::HAdd, FlawOrder::DEFAULT);
        let by_arguments = Member::waiting_by_arguments();
        solves_where_the_other_does_not(&m, by_arguments, by_symbol, 2_000);
        solves_where_the_other_does_not(&m, by_arguments, by_arguments.by_abstraction(), 2_000);
    }

    /// docks-full-hier p0 (FAPE: 11.1 s): the bounded front-to-back search
    /// solves it alone in 1 070 nodes; the dive follows `navigate`'s
    /// recursion down (release: 1 200 nodes at depths past 500). (Before
    /// session 26's reachability of what φ0's tasks bring in, the search
    /// whose goals wait by arguments solved it in 5 644 nodes with goals
    /// first by abstraction, not in 40 000 without; with it, neither does
    /// in 30 s.)
    #[test]
    fn the_bounded_front_to_back_search_solves_docks_full_hier_p0() {
        let m = crate::flaws::tests::corpus_model(
            "docks-full-hier",
            "docks-full-hier.dom.anml",
            "docks-full-hier.p0.pb.anml",
        );
        solves_where_the_other_does_not(
            &m,
            Member::front_to_back_bounded(),
            Member::front_to_back(),
            1_200,
        );
    }

    /// Race move_obj2 (entirely hierarchical): the search that refines
    /// front to back solves it alone in 2 006 nodes (0.2 s in release).
    #[test]
    fn the_front_to_back_search_solves_race_move_obj2() {
        let m =
            crate::flaws::tests::corpus_model("race", "race.dom.anml", "race.move_obj2.pb.anml");
        let solved = nodes_alone(&m, Member::front_to_back(), 2_500);
        assert!(solved.is_some(), "{solved:?}");
    }

    /// Blocks full-hier p04-0 (entirely hierarchical): refining front to
    /// back with goals before the tasks that may start with them, the
    /// search solves it alone in 1 925 nodes (1 933 in session 22; 0.1 s
    /// in release); with tasks first it does not within this budget
    /// (session 21's build: not in 20 s, 6 867 nodes), refining
    /// `uncover(onA)` before linking `[start] on(onA) == a`.
    #[test]
    fn the_front_to_back_search_solves_blocks_full_hier_p04_0() {
        let m = crate::flaws::tests::corpus_model(
            "blocks_ipc2-full-hier",
            "blocks_ipc2-full-hier.dom.anml",
            "blocks_ipc2-full-hier.p04-0.pb.anml",
        );
        let solved = nodes_alone(&m, Member::front_to_back(), 2_500);
        assert!(solved.is_some(), "{solved:?}");
    }

    /// [`select`] as first written: every resolver of every flaw looked at
    /// is listed and, with exact counts, applied (penalised ones too).
    fn select_probing_all(
        plan: &mut PartialPlan<'_>,
        flaws: &[Flaw],
        hierarchical: bool,
        order: FlawOrder,
    ) -> (Flaw, Vec<Resolver>) {
        let deferred = |plan: &PartialPlan<'_>, f: &Flaw| deferred_threat(plan, order, f);
        let only_deferred = flaws.first().is_some_and(|f| deferred(plan, f).is_some());
        let least = flaws
            .iter()
            .take_while(|f| only_deferred || deferred(plan, f).is_none())
            .map(|f| flaw_class(plan, order, f))
            .min();
        let mut best: Option<(SelectionKey, Flaw, Vec<Resolver>)> = None;
        for f in flaws {
            if !only_deferred
                && let Some((i, j)) = deferred(plan, f)
                && !plan.forced_threat(i, j)
            {
                continue;
            }
            let mut rs = plan.resolvers(f);
            if order.exact_counts && rs.len() > 1 {
                rs.retain(|r| plan.viable(r));
            }
            let mut n = rs
                .iter()
                .filter(|r| penalty(plan, hierarchical, r) == 0)
                .count();
            // Without exact counts, whether a threat of another rank than
            // the least is forced is what `forced_threat` tells (its
            // searches are bounded): one it misses ranks as any other.
            if let Flaw::ConflictingAssertions(i, j) = *f
                && !order.exact_counts
                && n <= 1
                && Some(flaw_class(plan, order, f)) != least
                && !plan.forced_threat(i, j)
            {
                n = 2;
            }
            let (class, start, tie) = if n <= 1 {
                (0, 0, 0)
            } else {
                flaw_class(plan, order, f)
            };
            let key = (class, start, tie, n);
            if best.as_ref().is_none_or(|(k, ..)| key < *k) {
                best = Some((key, f.clone(), rs));
            }
            if n <= 1 {
                break;
            }
        }
        let (_, f, rs) = best.expect("a flaw");
        (f, rs)
    }

    /// Along six random walks down the search of each corpus problem
    /// (`steps` steps at most), `select` chooses the flaw and children that
    /// [`select_probing_all`] does, in the problem's `order`.
    fn select_as_probing_all_along_walks(cases: &[(&str, &str, &str, FlawOrder, usize)]) {
        for &(folder, domain, problem, order, steps) in cases {
            let m = crate::flaws::tests::corpus_model(folder, domain, problem);
            let hierarchical = !m.problem().tasks.is_empty();
            let mut plan = phi0(&m);
            plan.set_goals_wait(order.goals_wait && !order.goals_commit);
            plan.set_goals_commit(order.goals_commit);
            plan.set_goals_wait_by_arguments(order.goals_wait_by_arguments);
            let (mut choices, mut seed) = (0, 7_u64);
            for walk in 0..6 {
                while plan.undo() {}
                for step in 0..steps {
                    let flaws = plan.flaws();
                    if flaws.is_empty() {
                        break;
                    }
                    let fast = select(&mut plan, &flaws, hierarchical, order);
                    let all = select_probing_all(&mut plan, &flaws, hierarchical, order);
                    assert_eq!(fast, all, "{problem}, walk {walk}, step {step}");
                    choices += usize::from(fast.1.len() > 1);
                    // Down a child drawn at random (a linear congruential
                    // generator), for walks unlike the search's.
                    seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                    let Some(r) = fast.1.get((seed >> 33) as usize % fast.1.len().max(1)) else {
                        break;
                    };
                    // A single candidate is not probed: it may fail.
                    if !plan.apply(r) {
                        break;
                    }
                }
            }
            assert!(choices > 0, "{problem}: the walks met choices");
        }
    }

    /// Exact counts stop probing a flaw's candidates once its count can no
    /// longer win; along a walk down the search of a corpus problem, with
    /// and without a task network, the flaw chosen and its children are the
    /// same as when every candidate is probed.
    #[test]
    fn exact_counts_stop_early_and_choose_as_probing_every_candidate() {
        // A random walk in race had over 300 flaws by step 60, at 0.2 s a
        // step in a debug build.
        let exact = |order| FlawOrder {
            exact_counts: true,
            ..order
        };
        let goals_first = FlawOrder {
            goals_first: true,
            ..FlawOrder::DEFAULT
        };
        select_as_probing_all_along_walks(&[
            (
                "docks",
                "docks-flat.dom.anml",
                "docks-flat.2.pb.anml",
                exact(FlawOrder::DEFAULT),
                150,
            ),
            (
                "docks-hier",
                "hier.dom.anml",
                "hier.2c.pb.anml",
                exact(FlawOrder::DEFAULT),
                150,
            ),
            (
                "race",
                "race.dom.anml",
                "race.move_obj1.pb.anml",
                exact(FlawOrder::DEFAULT),
                25,
            ),
            (
                "docks-hier",
                "hier.dom.anml",
                "hier.2c.pb.anml",
                exact(goals_first),
                150,
            ),
        ]);
    }

    /// Without exact counts, only the flaws of the least class and start
    /// have their resolvers counted in full (the others only as far as
    /// telling whether they are forced); the choice is the same as when
    /// every flaw's are, in the usual order, with goals by time, and in the
    /// order of the search that refines front to back (goals committed to
    /// tasks, flaws earliest first).
    #[test]
    fn counting_only_the_least_ranked_flaws_in_full_chooses_as_counting_all() {
        let by_time = FlawOrder {
            goals_by_time: true,
            ..FlawOrder::DEFAULT
        };
        let front_to_back = Member::front_to_back().order;
        select_as_probing_all_along_walks(&[
            (
                "docks",
                "docks-flat.dom.anml",
                "docks-flat.2.pb.anml",
                FlawOrder::DEFAULT,
                150,
            ),
            (
                "tms-hier",
                "tmshier.dom.anml",
                "tmshier.p05.pb.anml",
                by_time,
                150,
            ),
            (
                "turnandopen_ipc8-hier",
                "turnandopen_ipc8-hier.dom.anml",
                "turnandopen_ipc8-hier.p00.pb.anml",
                front_to_back,
                40,
            ),
            (
                "hiking",
                "hikinghier.dom.anml",
                "hikinghier.p03.pb.anml",
                front_to_back,
                40,
            ),
        ]);
    }

    /// Refining front to back, a goal needed at 15 ranks after the task that
    /// may start at 0 and before the one that may start at 20, and a goal
    /// needed at 0 before the task that may start then; goals in the usual
    /// order rank after every task.
    #[test]
    fn earliest_first_ranks_goals_and_tasks_by_the_time_they_are_about() {
        let m = model(&format!("{TWO_TASKS} [15] loc == r1; [0] loc == r0;"));
        let mut plan = phi0(&m);
        plan.set_goals_wait(false);
        let goals: Vec<Flaw> = plan
            .flaws()
            .into_iter()
            .filter(|f| matches!(f, Flaw::UnsupportedAssertion(_)))
            .collect();
        let [goal, at_start] = &goals[..] else {
            panic!("the two goals, listed: {goals:?}");
        };
        let (visit, tour) = (Flaw::UnrefinedTask(0), Flaw::UnrefinedTask(1));
        let rank = |order, f: &Flaw| flaw_class(&plan, order, f);
        let earliest = Member::front_to_back().order;
        assert_eq!(rank(earliest, at_start).1, rank(earliest, &tour).1);
        assert!(rank(earliest, at_start) < rank(earliest, &tour));
        assert!(rank(earliest, &tour) < rank(earliest, goal));
        assert!(rank(earliest, goal) < rank(earliest, &visit));
        let usual = FlawOrder::DEFAULT;
        assert!(rank(usual, &visit) < rank(usual, goal));
    }

    /// At the same time, the front-to-back search ranks a threat before a
    /// goal; its bounded form, goals before threats, the other way round.
    #[test]
    fn the_bounded_front_to_back_search_ranks_goals_before_threats() {
        let m = model(
            "type Loc; instance Loc a, b; fluent Loc loc; [start] loc := a; [0, 10] loc == b;",
        );
        let mut plan = phi0(&m);
        plan.set_goals_wait(false);
        let flaws = plan.flaws();
        let kind = |threat: bool| {
            flaws
                .iter()
                .find(|f| matches!(f, Flaw::ConflictingAssertions(..)) == threat)
                .expect("a threat and a goal")
        };
        let (threat, goal) = (kind(true), kind(false));
        assert!(matches!(goal, Flaw::UnsupportedAssertion(_)), "{flaws:?}");
        let rank = |order, f: &Flaw| flaw_class(&plan, order, f);
        let (dive, bounded) = (
            Member::front_to_back().order,
            Member::front_to_back_bounded().order,
        );
        assert_eq!(rank(dive, threat).1, rank(dive, goal).1);
        assert!(rank(dive, threat) < rank(dive, goal));
        assert!(rank(bounded, goal) < rank(bounded, threat));
        assert!(Member::front_to_back_bounded().bounded);
    }

    #[test]
    fn the_task_that_may_start_first_is_refined_first() {
        let m = model(TWO_TASKS);
        let mut plan = phi0(&m);
        let flaws = plan.flaws();
        assert_eq!(flaws, vec![Flaw::UnrefinedTask(0), Flaw::UnrefinedTask(1)]);
        assert_eq!(plan.earliest_start(0), 20);
        assert_eq!(plan.earliest_start(1), 0);
        assert_eq!(plan.resolvers(&flaws[0]).len(), 2);
        // `tour` has more resolvers but may start first.
        let (flaw, resolvers) = select(&mut plan, &flaws, true, FlawOrder::DEFAULT);
        assert_eq!(flaw, Flaw::UnrefinedTask(1));
        assert_eq!(resolvers.len(), 3);
    }
}
