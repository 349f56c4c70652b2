//! The validator on plans the planner finds for corpus problems of many
//! domains: every plan is accepted; every corruption of one (a timepoint
//! shifted past its window, an action dropped, two arguments swapped, two
//! conflicting actions reordered, a method's ordering broken, a goal's
//! support removed) is rejected with a reason naming the mutated action (or,
//! for a goal, the goal); a flat plan written as IPC text validates the same.

#[path = "../../../tests/support/corpus.rs"]
#[allow(dead_code)]
mod corpus;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Instant;

use anml_parser::Sources;
use chronicle::{Chronicle, Constraint, Delay, Model, Term};
use planner::{Outcome, PlannerConfig};
use validator::{
    Controllability, Options, PlanAction, PlanInput, PlanValue, Refinement, Report, Subject,
    TaskNode,
};

/// Corpus problems the planner solves within `MAX_NODES` nodes.
const PROBLEMS: &[&str] = &[
    "rovers_ipc5/rovers_ipc5.p01.pb.anml",
    "rovers_ipc5/rovers_ipc5.p02.pb.anml",
    "rovers_ipc5/rovers_ipc5.p03.pb.anml",
    "rovers_ipc5/rovers_ipc5.p04.pb.anml",
    "rovers_ipc5-hier/rovers_ipc5-hier.p01.pb.anml",
    "rovers_ipc5-hier/rovers_ipc5-hier.p02.pb.anml",
    "rovers_ipc5-hier/rovers_ipc5-hier.p03.pb.anml",
    "rovers_ipc5-hier/rovers_ipc5-hier.p04.pb.anml",
    "satellite_ipc4_timewindows/satellite_ipc4_timewindows.p01_pfile1.pb.anml",
    "satellite_ipc4_timewindows/satellite_ipc4_timewindows.p02_pfile2.pb.anml",
    "satellite_ipc4_timewindows/satellite_ipc4_timewindows.p03_pfile3.pb.anml",
    "airport_ipc4/airport_ipc4.p01_airport1_p1.pb.anml",
    "airport_ipc4/airport_ipc4.p02_airport1_p1.pb.anml",
    "airport_ipc4_timewindows/airport_ipc4_timewindows.p02_airport1_p1_w1.pb.anml",
    "library/libraryflat.p2_2.pb.anml",
    "race/race.nav1.pb.anml",
    "tms/tmsflat.p01.pb.anml",
    "tms-hier/tmshier.p01.pb.anml",
    "blocks_ipc2/blocks_ipc2.p04-2.pb.anml",
    "blocks_ipc2-hier/blocks_ipc2-hier.p04-2.pb.anml",
    "docks-hier/hier.move.pb.anml",
    "docks-hier/hier.unco.pb.anml",
    "docks/docks-hier.1.pb.anml",
];

const MAX_NODES: u64 = 3000;

/// Most mutations of one kind derived from one plan.
const PER_KIND: usize = 8;

/// A solved problem.
struct Case {
    name: String,
    domain: String,
    model: Model,
    plan: PlanInput,
    /// Per action id: the `[earliest, latest]` windows of its start and end.
    windows: BTreeMap<usize, [(i64, Option<i64>); 2]>,
}

fn load(path: &std::path::Path) -> Model {
    let files = anml_parser::fileset::model_files(&[path.to_path_buf()], std::path::Path::is_file)
        .expect("the problem's domain is beside it");
    let mut sources = Sources::new();
    let ids: Vec<_> = files
        .iter()
        .map(|f| {
            let text = std::fs::read_to_string(f).expect("readable model file");
            sources.add(f.display().to_string(), text)
        })
        .collect();
    chronicle::parse_and_lower(&sources, &ids)
        .model
        .unwrap_or_else(|| panic!("{} lowers to a model", path.display()))
}

fn window(v: &serde_json::Value) -> (i64, Option<i64>) {
    (v[0].as_i64().expect("earliest"), v[1].as_i64())
}

fn cases() -> &'static [Case] {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    CASES.get_or_init(|| {
        let dir = corpus::corpus_dir();
        let config = PlannerConfig {
            max_nodes: Some(MAX_NODES),
            ..PlannerConfig::default()
        };
        let clock = Instant::now();
        let mut out = Vec::new();
        for problem in PROBLEMS {
            let path: PathBuf = dir.join(problem);
            let model = load(&path);
            let outcome = planner::plan(&model, &config, &mut |_| {}).expect("a plannable model");
            if !matches!(outcome, Outcome::Solved(_)) {
                eprintln!("{problem}: no plan within {MAX_NODES} nodes");
                continue;
            }
            let json = serde_json::to_string(&outcome).expect("the outcome serializes");
            let value: serde_json::Value = serde_json::from_str(&json).expect("JSON");
            let windows = value["actions"]
                .as_array()
                .expect("actions")
                .iter()
                .map(|a| {
                    let id = a["id"].as_u64().expect("id") as usize;
                    (id, [window(&a["start_window"]), window(&a["end_window"])])
                })
                .collect();
            let plan = PlanInput::from_json(&json).expect("the planner's JSON reads");
            out.push(Case {
                name: problem.to_string(),
                domain: problem.split('/').next().expect("folder").to_string(),
                model,
                plan,
                windows,
            });
        }
        eprintln!(
            "planned {} of {} problems in {:.1} s",
            out.len(),
            PROBLEMS.len(),
            clock.elapsed().as_secs_f64()
        );
        out
    })
}

fn validate(model: &Model, plan: &PlanInput) -> Report {
    validator::validate(
        model,
        plan,
        &Options {
            controllability: Controllability::Dynamic,
            sources: None,
        },
    )
    .expect("a readable plan")
}

fn action(plan: &PlanInput, id: usize) -> &PlanAction {
    plan.actions.iter().find(|a| a.id == id).expect("action id")
}

fn action_mut(plan: &mut PlanInput, id: usize) -> &mut PlanAction {
    plan.actions
        .iter_mut()
        .find(|a| a.id == id)
        .expect("action id")
}

/// The template chronicle and parameters an action instantiates.
fn template<'m>(model: &'m Model, a: &PlanAction) -> (&'m Chronicle, &'m [chronicle::VarId]) {
    let action = model.action(model.action_by_name(&a.name).expect("known action"));
    match a.instance.as_ref().and_then(|i| i.method.as_ref()) {
        None => (&action.chronicle, &action.parameters),
        Some(name) => {
            let m = model
                .methods()
                .iter()
                .find(|m| &m.name == name)
                .expect("known method");
            (&m.chronicle, &m.parameters)
        }
    }
}

/// Sets timepoint `tp` of action `id` to `time`, in its instance, its
/// start/end and the STNU timepoint named after it.
fn set_time(model: &Model, plan: &mut PlanInput, id: usize, tp: usize, time: i64) {
    let (ch, _) = template(model, action(plan, id));
    let name = format!("a{id}.{}", ch.timepoints[tp].name);
    let a = action_mut(plan, id);
    a.instance.as_mut().expect("instance").timepoints[tp] = time;
    if tp == ch.start.index() {
        a.start = time;
    }
    if tp == ch.end.index() {
        a.end = time;
    }
    if let Some(stnu) = &mut plan.stnu {
        for t in stnu.timepoints.iter_mut().filter(|t| t.name == name) {
            t.dispatch = time;
        }
    }
}

/// Moves every timepoint of action `id` by `delta`.
fn move_action(model: &Model, plan: &mut PlanInput, id: usize, delta: i64) {
    let times = action(plan, id)
        .instance
        .as_ref()
        .expect("instance")
        .timepoints
        .clone();
    for (tp, t) in times.into_iter().enumerate() {
        set_time(model, plan, id, tp, t + delta);
    }
}

fn text(v: &PlanValue) -> String {
    v.to_string()
}

/// The ground state variables an action's assertions are on, with whether
/// it changes them.
fn touched(model: &Model, a: &PlanAction) -> Vec<(String, bool)> {
    assertions_of(model, a)
        .into_iter()
        .map(|(sv, change, _)| (sv, change))
        .collect()
}

/// Each assertion of an action: its ground state variable, whether it is a
/// change, and the assertion itself, ground (interval relative to the
/// action's start and end, values).
fn assertions_of(model: &Model, a: &PlanAction) -> Vec<(String, bool, String)> {
    let (ch, _) = template(model, a);
    let values = &a.instance.as_ref().expect("instance").variables;
    let term = |t: &Term| match t {
        Term::Var(v) => text(&values[v.index()]),
        Term::Value(chronicle::Value::Object(o)) => model.object(*o).name.clone(),
        Term::Value(v) => format!("{v:?}"),
    };
    let time = |t: chronicle::Time| {
        let at = if t.timepoint == ch.start {
            "start".to_owned()
        } else if t.timepoint == ch.end {
            "end".to_owned()
        } else {
            format!("t{}", t.timepoint.index())
        };
        format!("{at}{:+}", t.offset)
    };
    ch.all_assertions()
        .map(|x| {
            let args: Vec<String> = x.state_variable.args.iter().map(term).collect();
            let name = &model.state_variable(x.state_variable.state_variable).name;
            let ground = format!(
                "[{}, {}] {:?} :-> {}",
                time(x.start),
                time(x.end),
                x.start_value().as_ref().map(term),
                term(&x.end_value())
            );
            (
                format!("{name}({})", args.join(", ")),
                x.is_change(),
                ground,
            )
        })
        .collect()
}

/// Whether exchanging `a` and `b` leaves every timeline they share as it
/// was: equal durations, and the same ground assertions on each state
/// variable both touch. Such an exchange may keep the plan valid, so it is
/// no corruption: two equal actions (rovers-hier p03 repeats
/// `navigate(rover1, waypoint0, waypoint1)`) leave the same timed actions,
/// and two `communicate_*_data` of rovers p01 each hold the lander's
/// channel for 5 with everything they need already there.
fn commute(model: &Model, a: &PlanAction, b: &PlanAction) -> bool {
    let (xa, xb) = (assertions_of(model, a), assertions_of(model, b));
    let on = |xs: &[(String, bool, String)], sv: &str| {
        let mut v: Vec<String> = xs
            .iter()
            .filter(|(s, ..)| s == sv)
            .map(|(.., g)| g.clone())
            .collect();
        v.sort();
        v
    };
    a.end - a.start == b.end - b.start
        && xa
            .iter()
            .filter(|(sv, ..)| xb.iter().any(|(s, ..)| s == sv))
            .all(|(sv, ..)| on(&xa, sv) == on(&xb, sv))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Shift,
    Drop,
    Swap,
    Reorder,
    MethodOrder,
    GoalSupport,
}

struct Mutation {
    kind: Kind,
    what: String,
    plan: PlanInput,
    /// The mutated actions: a failure must name one of them.
    actions: Vec<usize>,
    /// For a removed goal support: the goal's ground state variable.
    goal: Option<String>,
}

/// Up to `PER_KIND` items spread over `all`.
fn spread<T>(all: Vec<T>) -> Vec<T> {
    let step = all.len().div_ceil(PER_KIND).max(1);
    all.into_iter().step_by(step).collect()
}

fn shifts(case: &Case) -> Vec<Mutation> {
    let mut out = Vec::new();
    for a in &case.plan.actions {
        let (ch, _) = template(&case.model, a);
        for (which, tp) in [(0, ch.start.index()), (1, ch.end.index())] {
            let (earliest, latest) = case.windows[&a.id][which];
            let time = match latest {
                Some(l) => l + 1,
                None => earliest - 1,
            };
            let mut plan = case.plan.clone();
            set_time(&case.model, &mut plan, a.id, tp, time);
            out.push(Mutation {
                kind: Kind::Shift,
                what: format!(
                    "{} of action {} `{}` to {time} (window [{earliest}, {latest:?}])",
                    ["start", "end"][which],
                    a.id,
                    a.name
                ),
                plan,
                actions: vec![a.id],
                goal: None,
            });
        }
    }
    spread(out)
}

fn drops(case: &Case) -> Vec<Mutation> {
    let out = case
        .plan
        .actions
        .iter()
        .map(|a| {
            let mut plan = case.plan.clone();
            plan.actions.retain(|b| b.id != a.id);
            Mutation {
                kind: Kind::Drop,
                what: format!("drop action {} `{}`", a.id, a.name),
                plan,
                actions: vec![a.id],
                goal: None,
            }
        })
        .collect();
    spread(out)
}

fn swaps(case: &Case) -> Vec<Mutation> {
    let mut out = Vec::new();
    for a in &case.plan.actions {
        let (ch, params) = template(&case.model, a);
        let mut pair = None;
        'find: for p in 0..params.len() {
            for q in p + 1..params.len() {
                let same_type =
                    ch.variable(params[p]).value_type == ch.variable(params[q]).value_type;
                if same_type && a.arguments[p] != a.arguments[q] {
                    pair = Some((p, q));
                    break 'find;
                }
            }
        }
        let Some((p, q)) = pair else { continue };
        let mut plan = case.plan.clone();
        let b = action_mut(&mut plan, a.id);
        b.arguments.swap(p, q);
        let vars = &mut b.instance.as_mut().expect("instance").variables;
        vars.swap(params[p].index(), params[q].index());
        out.push(Mutation {
            kind: Kind::Swap,
            what: format!("swap arguments {p} and {q} of action {} `{}`", a.id, a.name),
            plan,
            actions: vec![a.id],
            goal: None,
        });
    }
    spread(out)
}

fn reorders(case: &Case) -> Vec<Mutation> {
    let primitives: Vec<&PlanAction> = case
        .plan
        .actions
        .iter()
        .filter(|a| a.primitive == Some(true))
        .collect();
    let mut out = Vec::new();
    for (n, a) in primitives.iter().enumerate() {
        let ta = touched(&case.model, a);
        for b in &primitives[n + 1..] {
            if b.start <= a.start {
                continue;
            }
            let tb = touched(&case.model, b);
            let conflicting = ta
                .iter()
                .any(|(x, cx)| tb.iter().any(|(y, cy)| x == y && (*cx || *cy)));
            if !conflicting || commute(&case.model, a, b) {
                continue;
            }
            let delta = b.start - a.start;
            let mut plan = case.plan.clone();
            move_action(&case.model, &mut plan, a.id, delta);
            move_action(&case.model, &mut plan, b.id, -delta);
            out.push(Mutation {
                kind: Kind::Reorder,
                what: format!(
                    "exchange the starts of actions {} `{}` and {} `{}`",
                    a.id, a.name, b.id, b.name
                ),
                plan,
                actions: vec![a.id, b.id],
                goal: None,
            });
        }
    }
    spread(out)
}

/// The nodes of a hierarchy whose refinement has subtasks: `(refining
/// action id, subtasks)` (a method instance, or an action whose body has tasks).
fn method_nodes<'h>(nodes: &'h [TaskNode], out: &mut Vec<(usize, &'h [TaskNode])>) {
    for n in nodes {
        let (Refinement::Method {
            action, subtasks, ..
        }
        | Refinement::Action { action, subtasks }) = &n.refinement;
        if !subtasks.is_empty() {
            out.push((*action, subtasks));
            method_nodes(subtasks, out);
        }
    }
}

fn refining(node: &TaskNode) -> usize {
    match &node.refinement {
        Refinement::Action { action, .. } | Refinement::Method { action, .. } => *action,
    }
}

/// Whether plans of the model need no hierarchy (IPC text suits them).
fn is_flat(model: &Model) -> bool {
    model.methods().is_empty()
        && model.problem().tasks.is_empty()
        && model
            .actions()
            .iter()
            .all(|a| !a.motivated && a.chronicle.tasks.is_empty())
}

/// The pairs `(i, j)` of tasks of a chronicle such that its temporal
/// constraints (those with constant bounds) entail `end(i) ≤ start(j)`.
fn orderings(ch: &Chronicle) -> Vec<(usize, usize)> {
    const INF: i64 = i64::MAX / 4;
    let n = ch.timepoints.len();
    let mut d = vec![vec![INF; n]; n];
    for (k, row) in d.iter_mut().enumerate() {
        row[k] = 0;
    }
    for c in &ch.constraints {
        let Constraint::Temporal(t) = c else { continue };
        let (f, to) = (t.from.index(), t.to.index());
        if let Some(Delay::Const(max)) = t.max {
            d[f][to] = d[f][to].min(max);
        }
        if let Some(Delay::Const(min)) = t.min {
            d[to][f] = d[to][f].min(-min);
        }
    }
    for k in 0..n {
        for a in 0..n {
            for b in 0..n {
                let via = d[a][k].saturating_add(d[k][b]);
                if via < d[a][b] {
                    d[a][b] = via;
                }
            }
        }
    }
    let tasks = &ch.tasks;
    let mut out = Vec::new();
    for i in 0..tasks.len() {
        for j in 0..tasks.len() {
            if i != j && d[tasks[j].start.index()][tasks[i].end.index()] <= 0 {
                out.push((i, j));
            }
        }
    }
    out
}

fn method_orders(case: &Case) -> Vec<Mutation> {
    let mut nodes = Vec::new();
    if let Some(h) = &case.plan.hierarchy {
        method_nodes(h, &mut nodes);
    }
    let mut out = Vec::new();
    for (x, subtasks) in nodes {
        let (ch, _) = template(&case.model, action(&case.plan, x));
        for (i, j) in orderings(ch) {
            if i >= subtasks.len() || j >= subtasks.len() {
                continue;
            }
            let (y, z) = (refining(&subtasks[i]), refining(&subtasks[j]));
            let delta = action(&case.plan, z).start - action(&case.plan, y).start;
            if delta <= 0 {
                continue;
            }
            let mut plan = case.plan.clone();
            move_action(&case.model, &mut plan, y, delta);
            move_action(&case.model, &mut plan, z, -delta);
            for (k, id) in [(i, y), (j, z)] {
                let (s, e) = (action(&plan, id).start, action(&plan, id).end);
                set_time(&case.model, &mut plan, x, ch.tasks[k].start.index(), s);
                set_time(&case.model, &mut plan, x, ch.tasks[k].end.index(), e);
            }
            out.push(Mutation {
                kind: Kind::MethodOrder,
                what: format!(
                    "exchange subtasks {i} (action {y}) and {j} (action {z}) of method instance {x} `{}`",
                    action(&case.plan, x).name
                ),
                plan,
                actions: vec![y, z],
                goal: None,
            });
        }
    }
    spread(out)
}

fn goal_supports(case: &Case) -> Vec<Mutation> {
    let mut out = Vec::new();
    for link in &case.plan.causal_links {
        let (None, Some(k)) = (link.supported, link.supporter) else {
            continue;
        };
        // Another action setting the same value would still support the goal.
        let setters = case
            .plan
            .actions
            .iter()
            .filter(|a| {
                touched(&case.model, a)
                    .iter()
                    .any(|(sv, c)| *c && sv == &link.state_variable)
            })
            .count();
        if setters != 1 {
            continue;
        }
        let mut plan = case.plan.clone();
        plan.actions.retain(|a| a.id != k);
        plan.causal_links
            .retain(|l| l.supporter != Some(k) && l.supported != Some(k));
        out.push(Mutation {
            kind: Kind::GoalSupport,
            what: format!(
                "remove action {k} `{}`, the support of the goal {} = {}",
                action(&case.plan, k).name,
                link.state_variable,
                link.value
            ),
            plan,
            actions: vec![k],
            goal: Some(link.state_variable.clone()),
        });
    }
    spread(out)
}

fn mutations(case: &Case) -> Vec<Mutation> {
    let mut all = shifts(case);
    all.extend(drops(case));
    all.extend(swaps(case));
    all.extend(reorders(case));
    all.extend(method_orders(case));
    all.extend(goal_supports(case));
    all
}

/// Whether the report names one of the mutation's actions (or its goal).
fn names_the_mutation(report: &Report, m: &Mutation) -> bool {
    report.failures.iter().any(|f| {
        m.actions
            .iter()
            .any(|&id| f.names(&Subject::Action { id, name: None }))
            || m.goal.as_ref().is_some_and(|g| {
                f.subject == Subject::Problem
                    && f.ground
                        .as_ref()
                        .is_some_and(|text| text.contains(g.as_str()))
            })
    })
}

#[test]
fn every_plan_the_planner_finds_is_valid() {
    let cases = cases();
    let mut domains: BTreeMap<&str, usize> = BTreeMap::new();
    for case in cases {
        let report = validate(&case.model, &case.plan);
        assert!(report.is_valid(), "{}: {:#?}", case.name, report.failures);
        *domains.entry(&case.domain).or_default() += 1;
    }
    eprintln!("valid plans per domain: {domains:?}");
    assert!(cases.len() >= 20, "only {} plans", cases.len());
    assert!(domains.len() >= 10, "only {} domains", domains.len());
}

#[test]
fn every_corrupted_plan_is_rejected_naming_the_mutated_action() {
    let clock = Instant::now();
    let mut per_kind: BTreeMap<Kind, usize> = BTreeMap::new();
    let mut per_plan = Vec::new();
    let mut total = 0;
    for case in cases() {
        let mutations = mutations(case);
        per_plan.push((case.name.as_str(), mutations.len()));
        for m in mutations {
            let report = validate(&case.model, &m.plan);
            assert!(
                !report.is_valid(),
                "{}: accepted after: {}",
                case.name,
                m.what
            );
            assert!(
                names_the_mutation(&report, &m),
                "{}: after {}, no failure names the mutated action: {:#?}",
                case.name,
                m.what,
                report.failures
            );
            *per_kind.entry(m.kind).or_default() += 1;
            if !matches!(m.kind, Kind::Shift | Kind::Drop) {
                // Not only the plan's own claims (causal links, STNU) but
                // the model itself rejects it. (Not so for every shift: a
                // window may come from the planner's ordering choices; nor
                // for every drop: a planner may insert a redundant action,
                // as `navigate(r2, w, w)` in docks-hier.1, whose drop only
                // falsifies the causal link to it.)
                let mut bare = m.plan.clone();
                bare.stnu = None;
                bare.causal_links.clear();
                let report = validate(&case.model, &bare);
                assert!(
                    !report.is_valid(),
                    "{}: accepted without causal links and STNU after: {}",
                    case.name,
                    m.what
                );
            }
            total += 1;
        }
    }
    eprintln!(
        "{total} corrupted plans rejected in {:.2} s; per kind: {per_kind:?}; per plan: {per_plan:?}",
        clock.elapsed().as_secs_f64()
    );
    assert!(total >= 500, "only {total} corrupted plans");
    assert!(per_kind.len() == 6, "kinds: {per_kind:?}");
}

/// A plan's primitive actions as IPC text, as `anml-plan plan --format ipc` writes it.
fn ipc(plan: &PlanInput) -> String {
    plan.actions
        .iter()
        .filter(|a| a.primitive == Some(true))
        .map(|a| {
            let args: Vec<String> = a.arguments.iter().map(text).collect();
            format!(
                "{}: ({} {}) [{}]\n",
                a.start,
                a.name,
                args.join(" "),
                a.end - a.start
            )
        })
        .collect()
}

#[test]
fn flat_plans_as_ipc_text_validate_the_same() {
    let mut flat = 0;
    let (mut drops_total, mut redundant) = (0, Vec::new());
    for case in cases() {
        let text = ipc(&case.plan);
        let read = PlanInput::from_ipc(&text).expect("IPC text reads");
        let result = validator::validate(&case.model, &read, &Options::default());
        if is_flat(&case.model) {
            let report = result.expect("a flat problem takes IPC plans");
            assert!(
                report.is_valid(),
                "{}: {:#?}\n{text}",
                case.name,
                report.failures
            );
            for m in drops(case) {
                let report = validate(&case.model, &PlanInput::from_ipc(&ipc(&m.plan)).unwrap());
                // The same verdict as the JSON plan without its causal
                // links and STNU (IPC text has neither).
                let mut bare = m.plan.clone();
                bare.stnu = None;
                bare.causal_links.clear();
                assert_eq!(
                    report.is_valid(),
                    validate(&case.model, &bare).is_valid(),
                    "{}: IPC text and JSON disagree after {}",
                    case.name,
                    m.what
                );
                drops_total += 1;
                if report.is_valid() {
                    // Only a redundant action may go, as `goto(p1, p1)` in
                    // libraryflat p2_2.
                    redundant.push(format!("{}: {}", case.name, m.what));
                }
            }
            flat += 1;
        } else {
            let e = result.expect_err("a hierarchical problem refuses IPC plans");
            assert!(e.message.contains("hierarchical"), "{e}");
        }
    }
    assert!(flat >= 10, "only {flat} flat plans");
    eprintln!("{drops_total} drops as IPC text; accepted (redundant actions): {redundant:?}");
    assert!(
        redundant.len() * 20 <= drops_total,
        "more than one drop in 20 accepted: {redundant:?}"
    );
}
