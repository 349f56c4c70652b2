//! The chronicle model of the seed ("Deliberation with Temporal Models"),
//! shared by the planner, the validator and the executive.
//!
//! - The typed [`Model`]: types with single inheritance and `with` fields,
//!   disjunctive types, instances, state variables, rigid relations and
//!   constant functions with their tables, [`Task`]s, [`ActionTemplate`]s,
//!   [`Method`]s and the initial chronicle φ0. Everything is interned: ids
//!   ([`TypeId`], [`ObjectId`], [`StateVarId`], [`VarId`], [`TimepointId`], ...)
//!   index arenas.
//! - [`Chronicle`] φ = (A, S_T, T, C): temporally qualified tasks and actions,
//!   a priori supported assertions, assertions to support, constraints. It
//!   represents problems (φ0), partial plans and the bodies of templates.
//! - [`TemporalAssertion`]s exactly as the seed defines them: persistence
//!   `[t1, t2] x = v` and change `[t1, t2] x:(v1, v2)` (with the assignment
//!   `x := v` as a change from any prior value); see [`assertion`] for the
//!   semantics. [`Constraint`]s: temporal (STN requirements and
//!   [`ContingentLink`]s), binding, membership, table.
//! - The seed's timeline notions: [`Timeline`] (T, C) with
//!   [`is_consistent`](Timeline::is_consistent) and
//!   [`is_secure`](Timeline::is_secure), [`separation_constraints`] of a pair
//!   of possibly conflicting assertions, and
//!   [`support_candidates`](Timeline::support_candidates) (the three ways of
//!   finding causal support).
//! - Every model type is `serde::Serialize` (JSON described in
//!   `docs/chronicle-format.md`); [`Printer`] renders the seed's notation,
//!   [`model_listing`] a whole model.
//! - [`lower()`] turns the ANML syntax tree of one model (several files, in
//!   order) into a [`Model`], with every semantic check as a diagnostic
//!   carrying source spans ([`lower`] module); [`ModelStats`] counts what a
//!   model holds; [`ExecutionAnnotation`]s keep POSTNU's observation
//!   conditions and dispatchable timepoints for the executive.
//!
//! What it must not depend on: no I/O (nothing read or printed, no environment
//! variables), no planner, no STNU engine, no CLI. It depends on `anml-parser`
//! only to lower ANML into this model; the model itself knows no source text.

pub mod annotation;
pub mod assertion;
mod chronicle;
mod conflict;
mod constraint;
mod domain;
mod ground;
mod hash;
mod id;
mod listing;
pub mod lower;
mod model;
mod render;
mod stn;
mod support;
mod template;
mod term;
mod timeline;

pub use annotation::{AnnotatedChronicle, ExecutionAnnotation};
pub use assertion::{AssertionKind, StateVarTerm, TemporalAssertion, Time};
pub use chronicle::{
    Chronicle, QualifiedAction, QualifiedTask, Renaming, Timepoint, TimepointKind,
};
pub use conflict::separation_constraints;
pub use constraint::{Constraint, ContingentLink, Delay, TemporalConstraint};
pub use domain::{Domains, TimelineError};
pub use id::{
    ActionId, ConstantId, MethodId, ObjectId, StateVarId, TaskId, TimepointId, TypeId, VarId,
};
pub use listing::model_listing;
pub use lower::{Lowered, ModelStats, lower, parse_and_lower};
pub use model::{
    Constant, Field, Model, ModelError, Namespace, Object, Parameter, StateVariable, Symbol,
    TableRow, Type, TypeKind, ValueType,
};
pub use render::Printer;
pub use support::SupportCandidate;
pub use template::{ActionTemplate, Duration, Method, Task};
pub use term::{Term, Value, Variable, VariableKind};
pub use timeline::{Conflict, Timeline};
