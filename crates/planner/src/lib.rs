//! `planner`: TemPlan, the seed's temporal planner ("Deliberation with
//! Temporal Models", part "Temporal planning"): flaw-driven refinement of an
//! initial chronicle φ0 into a secure, causally supported chronicle whose
//! tasks are all refined into primitive actions, with contingent durations
//! kept as contingent links and the plan checked dynamically controllable.
//!
//! - A search node is a [`PartialPlan`]: φ = (A, S_T, T, C) with action and
//!   task instances (instantiated from the model's templates and methods by
//!   [`chronicle::Chronicle::import`]), causal links, an incremental STN
//!   ([`stnu::Stn`], undone by its trail) and object variables with finite
//!   domains kept arc-consistent (`=` by union-find, `≠`, membership, table
//!   constraints of rigid relations with generalised arc consistency). The
//!   two networks meet in durations that depend on a variable
//!   (`duration := fireTime(k)`): the STN holds their bounds over the
//!   variable's domain, and the domain loses the values the STN excludes
//!   (bounds consistency, to a fixpoint of both).
//! - [`Flaw`]s as the seed lists them (unrefined tasks, unsupported
//!   assertions, conflicting assertions) plus unmotivated actions and, at the
//!   end, unbound variables (forward checking); their [`Resolver`]s.
//! - [`plan`] searches best-first (weighted, with a reachability heuristic),
//!   depth-first, or both interleaved, under the limits of a [`PlannerConfig`], and returns an
//!   [`Outcome`]; a solution is a [`Plan`], plain `serde` data (the format is
//!   documented in `docs/plan-format.md`).
//!
//! # Design decisions
//!
//! - **One partial plan, undone by a trail.** Every resolver opens a decision
//!   level (STN, binding network and the plan's own vectors); best-first
//!   search moves between nodes by undoing levels to the common ancestor and
//!   re-applying the resolvers down to the next node
//!   ([`SearchStats::resolvers_replayed`] counts them). Nothing is copied.
//! - **Tasks and actions share timepoints.** A task and the action (or
//!   method) that refines it use the same STN timepoints for start and end
//!   (FAPE's semantics), so a contingent duration stays a contingent link on
//!   the task's own end; parameters are bound to the task's arguments by
//!   unification.
//! - **Causal links.** The seed's "adding constraints" and "adding a
//!   persistence" are one resolver: the supporter's value (from the end of a
//!   change, or the start of an a-priori persistence) is available no later
//!   than the supported assertion's start, and a persistence carries it in
//!   between (in S_T, so that threats to it are seen). Supporters are
//!   changes and a-priori assertions, never other persistences. A new
//!   action inserted as a supporter that does nothing else really changes
//!   the value (`a ≠ b` for its change `x == a :-> b`): one that keeps it
//!   could be left out of any plan, the supporter of its own condition
//!   persisting instead. One with other changes may keep the value (a
//!   persistence cannot cross its change, so a goal after it may need it
//!   as supporter); when it keeps it by its very terms (`x == v :-> v`) its
//!   node is ranked later and the flaw's count leaves it out.
//! - **Threats.** A pair of assertions is a conflict unless one of its
//!   separation disjuncts ([`chronicle::separation_constraints`]) is
//!   entailed; "before" and "meets with the same value" merge into "no later
//!   than" when the values are already equal. A separation is offered when
//!   each of its atoms alone is consistent with the network (exact for one
//!   temporal atom, by shortest paths); whether the conjunction survives
//!   propagation is found when it is applied. (Applying every separation of
//!   every threat during flaw selection took three quarters of the time per
//!   node on satellite_ipc8; offering them so multiplied its node rate by
//!   about 35 and left the nodes of the seed's DWR unchanged.) A pair found
//!   unable to conflict stays so below its node (constraints only grow), so
//!   it is remembered on the trail and not checked again (on the seed's DWR
//!   this halved the time per node); a pair's separation disjuncts are
//!   computed once while both assertions exist.
//! - **Flaw selection**: dead ends and single-resolver flaws first, then
//!   threats between assertions on one ground state variable, then fewest
//!   resolvers; a threat that exists only for some values of unbound
//!   arguments waits until nothing else is left (least commitment). An unsupported assertion whose state
//!   variable an unrefined task may still change waits until that task is
//!   refined (its supporter may come from the refinement; choosing one
//!   earlier would lose plans); likewise an unmotivated action waits while
//!   tasks are open (refining a task by it is one of the task's resolvers).
//!   In one h_add best-first search of a task network, a goal waits only
//!   for the tasks some ground refinement of which (for their arguments'
//!   remaining values) changes its ground state variable, or one of them
//!   for the remaining values of its own arguments.
//!   Without a task network, all searches but three rank open goals before
//!   threats, by the level of their state variable in the model's
//!   abstraction hierarchy (Knoblock's, lifted to state-variable symbols as
//!   FAPE lifts it: a template's changed state variables are at a level no
//!   lower than those it requires), the most abstract first; with one, a
//!   search whose goals wait by arguments does so too, before the tasks.
//!   Unbound variables are flaws only at the end (forward checking).
//! - **A forced threat takes no node.** When the flaw chosen is a threat
//!   left with one separation, the expansion separates it in place, with
//!   every other such threat on one ground state variable (those are listed
//!   first, so each would be the next node's flaw), and lists the flaws
//!   again; its children grow from the plan with those separations, which
//!   the node's replay applies after its resolver
//!   ([`SearchStats::forced_separations`] counts them). The same tree as a
//!   node per forced separation (best-first may take it in another order:
//!   such a node was ranked on its own), at a listing per pass instead of
//!   one per separation: two thirds of the nodes of the search that solves
//!   pipesworld_deadlines p02 were such threats.
//! - **Reachability**: the primitive templates are grounded over their typed
//!   variables (filtered by their binding and table constraints, capped at
//!   200 000 ground actions and 20 million values tried, beyond which it is
//!   skipped; a variable a table defines from earlier ones, such as a
//!   duration `slew_time(a, b)`, is read from the table); relaxed reachability
//!   from φ0 gives h_add costs. It prunes the parameters of every primitive
//!   instance to its reachable groundings (a table constraint) and prunes a
//!   partial plan with an open goal no reachable fluent matches. The
//!   relaxation is temporal (an effect needs only the conditions its action
//!   places strictly before it), so required concurrency stays reachable.
//!   A ground action whose persistence condition must last longer than any
//!   supporter's value may (an action's own later change of a state
//!   variable ends the value its earlier one gave) is dropped first: tms's
//!   kiln `k0_8`, fired for 8 units and ready for 6, can host no 15-unit
//!   `bake`, so every such bake's kiln is `k0_20` when it is inserted (the
//!   portfolio then solved flat tms p05 in 1.1–1.3 s instead of 24–27, p06
//!   in 1.6–1.9 s instead of more than 120). The methods are grounded too,
//!   and a ground task costs its cheapest refinement: one plus its
//!   conditions' h_add costs plus its subtasks' costs, a least fixpoint ([`Ranking::HAddTasks`] counts an open task at
//!   that cost, and a task with none prunes the plan; it counts nothing for
//!   an open goal that an assertion of the plan may support by a causal
//!   link, since the actions still to come are in the tasks' costs). Another fixpoint over
//!   the same ground refinements gives the ground state variables each
//!   ground task may change (for goals waiting by arguments). When every
//!   action is `motivated`, every action of a plan descends from φ0's
//!   tasks: only the primitive actions of the ground tasks that refining
//!   them may bring in (whatever the methods' conditions) take part in the
//!   relaxation, so what only other actions could reach is unreachable.
//!   Refined downward only (goals committed to tasks, nothing inserted),
//!   each open goal keeps the arguments and values that an assertion of the
//!   plan or an open task in time may still give it (forward checking).
//! - **Ranking and strategy**: h_add of the open goals ([`Ranking::HAdd`])
//!   and the count of open goals and tasks ([`Ranking::OpenFlaws`]) solve
//!   different problems of FAPE's corpus, and so do best-first search and
//!   depth-first dives. By default ([`Strategy::Portfolio`],
//!   [`Ranking::Portfolio`]) the four combinations search side by side,
//!   interleaved in turns of work (the STN's shortest-path work, so that a
//!   dive's costly deep nodes do not crowd out best-first; the dives get a
//!   quarter of a best-first search's turn), and the first answer wins;
//!   best-first keeps it complete.
//! - **A sequential plan as a seed** ([`Strategy::Sequential`], a member of
//!   a flat problem's portfolio): greedy best-first search over the ground
//!   actions taken one at a time (FF heuristic, helpful actions, deferred
//!   evaluation) finds a sequence, which is lifted into the partial plan:
//!   each action instantiated with its ground arguments, each condition and
//!   goal linked to its establisher in the sequence, each threat separated
//!   by the disjunct the sequence's schedule satisfies. The result is a
//!   partial-order plan checked by the same flaws and the same DC test;
//!   the search that made it never claims a problem unsolvable (a sequence
//!   of whole actions misses plans that need concurrency).
//! - **Motivated actions** may be inserted as supporters; each is then an
//!   unmotivated action that an open task, or a new parent (a method or
//!   action with a subtask of its task), takes. When φ0 has tasks these
//!   insertions are ranked last (a penalty) and not counted in flaw
//!   selection: such problems mean motivated actions to come from tasks.
//!   [`Strategy::FrontToBack`] (FAPE's search of an entirely hierarchical
//!   problem) inserts none: a goal is linked, or committed to an open task
//!   whose ground refinements may change its state variable in time (FAPE's
//!   support by a future task), and then takes its supporter from that
//!   task's refinement.
//! - **Controllability**: contingent links are requirements of the STN during
//!   search; pseudo-controllability is checked after every resolver (no
//!   contingent duration squeezed); in dynamic mode every candidate solution
//!   is checked by stnu's RUL⁻ algorithm and rejected if not DC.
//! - **Time**: every timepoint is at or after φ0's start (time 0); every
//!   timepoint of an instance is at or before φ0's end.
//! - φ0's `actions` are instantiated by the planner (their templates'
//!   chronicles are imported), so the lowering lists them without bodies.
//!
//! It depends on `chronicle` (the model) and `stnu` (temporal networks and
//! controllability checks), never on the ANML parser or the CLI. It does no
//! I/O, prints nothing, reads no environment variable and never panics on a
//! model: constructs it cannot plan with are a [`PlanError`].

mod bindings;
mod config;
mod flaws;
mod heuristic;
mod output;
mod search;
mod sequential;
mod state;

pub use config::{
    Controllability, Outcome, PlanError, PlannerConfig, Progress, Ranking, SearchStats, Strategy,
};
pub use flaws::{Flaw, Resolver};
pub use output::{
    FORMAT_VERSION, Plan, PlanCausalLink, PlanConstraint, PlanContingentLink, PlanDuration,
    PlanInstance, PlanStnu, PlanTaskNode, PlanTimepoint, PlanValue, PlannedAction, Refinement,
};
pub use search::plan;
pub use state::{CausalLink, Instance, PartialPlan, PlanAssertion, PlanTask, Template};
