//! Lowering: the ANML syntax tree of one model (several files, in order) into
//! the typed [`Model`], with every semantic check of `docs/ANML.md` reported
//! as a [`Diagnostic`] carrying the span of the offending text.
//!
//! Names are resolved over the whole model, not in file order: an action may
//! use a type, a function or a task declared further down (FAPE refuses
//! `handover-hier` for this). The passes:
//! 1. types (single inheritance, parents anywhere in the model), then their
//!    `with` fields and the top-level functions, instances and tasks (one per
//!    action);
//! 2. the definitions of constants (`adjacent(d1, w1) := true;`,
//!    `k1.attached := d1;`, also inside top-level `forall`s), so that tables
//!    are complete before any body reads them (integer variables holding a
//!    table's value get the table's bounds);
//! 3. each action becomes an [`ActionTemplate`](crate::ActionTemplate), each
//!    of its `:decomposition`s a [`Method`](crate::Method);
//! 4. the remaining top-level statements become φ0.
//!
//! FAPE semantics chosen where ANML leaves room (see `docs/chronicle-format.md`):
//! - `[t] x := v` is `[t - 1, t] x := v`; `[a, b] x := v` (an interval) is
//!   FAPE's reading, a change over `[a, b]` with `x = v` at `b`, and is warned
//!   about; an untimed statement of an action holds over `[all]`;
//! - `[a, b] contains S` places `S` on fresh timepoints inside `[a, b]`; on an
//!   assignment or a transition it is warned about (ANML 2008 reads it
//!   differently);
//! - a subtask's annotation is its own interval (`start(s) = a`,
//!   `end(s) = b`); with `contains`, or without annotation, or as a member of
//!   `ordered`/`unordered`, it lies inside the interval; `ordered` puts each
//!   member's end no later than the next member's start (FAPE's reading: the
//!   corpus writes `ordered(.., p: pickup(a), s: stack(a, b)); end(p) = start(s);`);
//! - a boolean `constant` (rigid relation) is closed-world: at arguments the
//!   problem does not define it is `false` (the corpus comes from PDDL); a
//!   constant of another type has no value there;
//! - a top-level 0-ary `constant Robot r;` that the problem never defines is a
//!   free variable of φ0;
//! - an action without a `duration` lasts at least 1 time unit.
//!
//! - UP's default values: a constant's rows where none is defined, a fluent's
//!   value at the start where φ0 assigns none (`[start - 1, start] f(x) := d`).
//!
//! What the planner cannot plan with yet (numeric resources and effects,
//! numeric comparisons, conditional effects, disjunctions, quantifiers in
//! conditions, open intervals) gives a warning "not
//! supported yet: ..." naming the construct, and no model: the ANML is valid,
//! but a model without it would be wrong.

mod declare;
mod resolve;
mod statements;

use anml_parser::ast::{self, Document};
use anml_parser::{Diagnostic, FileId, Sources, Span};

use crate::annotation::ExecutionAnnotation;
use crate::assertion::Time;
use crate::chronicle::Chronicle;
use crate::hash::{FastMap, FastSet};
use crate::id::{ConstantId, ObjectId, TaskId, TimepointId, VarId};
use crate::model::{Model, Symbol};
use crate::term::Term;

/// The candidate closest to `name` by edit distance, if close enough to be
/// a likely typo: at most one edit per three characters (so names shorter
/// than three characters get no suggestion).
fn closest<'c>(name: &str, candidates: impl Iterator<Item = &'c str>) -> Option<&'c str> {
    let limit = name.chars().count() / 3;
    if limit == 0 {
        return None;
    }
    candidates
        .filter(|c| *c != name)
        .map(|c| (anml_parser::edit_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min()
        .map(|(_, c)| c)
}

/// Every tuple of the cartesian product of `domains`, in lexicographic order
/// of positions (one empty tuple for no domain, none if a domain is empty).
fn cartesian(
    domains: &[Vec<crate::term::Value>],
) -> impl Iterator<Item = Vec<crate::term::Value>> + '_ {
    let mut next = (!domains.iter().any(Vec::is_empty)).then(|| vec![0usize; domains.len()]);
    std::iter::from_fn(move || {
        let tuple = next.take()?;
        let values = tuple.iter().zip(domains).map(|(&i, d)| d[i]).collect();
        // Advance the odometer: the last position turns fastest.
        let mut following = tuple;
        for k in (0..following.len()).rev() {
            following[k] += 1;
            if following[k] < domains[k].len() {
                next = Some(following);
                break;
            }
            following[k] = 0;
        }
        Some(values)
    })
}

/// A total order of spans (file, then position), for sorted span lists.
fn span_order(s: &Span) -> (FileId, u32, u32) {
    (s.file, s.start, s.end)
}

/// Largest integer range enumerated (by `forall`, closed-world tables).
const MAX_ENUMERATED: i64 = 100_000;

/// Largest absolute integer in a time or delay expression: far beyond any
/// horizon, and far from overflow.
const MAX_TIME: i64 = 1 << 40;

/// The result of lowering one model: the model if no error (and no
/// unsupported construct) was found, and every diagnostic, errors and
/// warnings, in source order.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// The model; `None` if a diagnostic is an error or a construct is not
    /// supported yet.
    pub model: Option<Model>,
    /// Errors and warnings, sorted by position.
    pub diagnostics: Vec<Diagnostic>,
}

impl Lowered {
    /// Whether some diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Lowers the documents of one model (a domain then its problem, or a single
/// file), in order, into a [`Model`]. Never panics on any syntax tree.
pub fn lower(documents: &[Document]) -> Lowered {
    let mut lowerer = Lowerer::new(documents);
    lowerer.run();
    lowerer.finish()
}

/// Parses the files `files` of `sources`, in order, as one model, and lowers
/// it. The diagnostics are the parser's then the lowering's; a syntax error
/// means no model (the lowering still runs, to report what else it finds).
pub fn parse_and_lower(sources: &Sources, files: &[FileId]) -> Lowered {
    let mut diagnostics = Vec::new();
    let mut documents = Vec::new();
    for &id in files {
        let parsed = anml_parser::parse(id, sources.text(id));
        diagnostics.extend(parsed.diagnostics);
        documents.push(parsed.document);
    }
    let syntax_errors = diagnostics.iter().any(Diagnostic::is_error);
    let mut lowered = lower(&documents);
    diagnostics.append(&mut lowered.diagnostics);
    Lowered {
        model: if syntax_errors { None } else { lowered.model },
        diagnostics,
    }
}

/// Counts describing a lowered model (what `anml-plan check --stats` prints).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ModelStats {
    /// Declared and disjunctive types.
    pub types: usize,
    /// Instances.
    pub objects: usize,
    /// State variable symbols (fluents and fields).
    pub state_variables: usize,
    /// Action templates.
    pub action_templates: usize,
    /// Methods.
    pub methods: usize,
    /// Assertions of φ0, supported and to support.
    pub problem_assertions: usize,
}

impl ModelStats {
    /// The counts of `model`.
    pub fn of(model: &Model) -> ModelStats {
        ModelStats {
            types: model.types().len(),
            objects: model.objects().len(),
            state_variables: model.state_variables().len(),
            action_templates: model.actions().len(),
            methods: model.methods().len(),
            problem_assertions: model.problem().supported.len() + model.problem().assertions.len(),
        }
    }
}

/// Where a chronicle being built stands: an action's body, a method (body
/// plus one decomposition), or the problem φ0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BodyKind {
    Action,
    Method,
    Problem,
}

/// A chronicle under construction and the names in scope in it.
#[derive(Clone, Debug)]
struct Body {
    kind: BodyKind,
    chronicle: Chronicle,
    /// Parameters and local `constant`s.
    vars: FastMap<String, VarId>,
    /// Names bound by a `forall` expansion.
    bindings: FastMap<String, Term>,
    /// Named timepoints (`[t]`, `t :in start + [1, 2]`).
    timepoints: FastMap<String, TimepointId>,
    /// Labelled subtasks: `start(label)`, `end(label)`, and whether a
    /// subtask with that label was lowered already (a label names one task).
    labels: FastMap<String, (TimepointId, TimepointId, Span)>,
    /// The interval over which a fluent read inside a term is evaluated (the
    /// condition being lowered); `None` where no fluent may be read.
    reading: Option<(Time, Time)>,
    /// `::(...)` annotations for the executive.
    annotations: Vec<ExecutionAnnotation>,
    /// The variable holding each constant application `c(args)` met so far
    /// (one variable per application, however often it is written).
    constant_values: FastMap<(ConstantId, Vec<Term>), VarId>,
}

impl Body {
    fn new(kind: BodyKind) -> Body {
        Body {
            kind,
            chronicle: Chronicle::new(),
            vars: FastMap::default(),
            bindings: FastMap::default(),
            timepoints: FastMap::default(),
            labels: FastMap::default(),
            reading: None,
            annotations: Vec::new(),
            constant_values: FastMap::default(),
        }
    }
}

/// The state of one lowering run.
struct Lowerer<'a> {
    documents: &'a [Document],
    model: Model,
    diagnostics: Vec<Diagnostic>,
    /// A construct the model cannot hold was met: no model.
    unsupported: bool,
    /// Declaration of each type by name (first one).
    type_decls: FastMap<String, &'a ast::TypeDecl>,
    /// Span of each declared object's name, by name.
    /// Each declared object by name, with the span of its name.
    objects: FastMap<String, (ObjectId, Span)>,
    /// Declaration of each function symbol.
    symbol_decls: FastMap<Symbol, &'a ast::FunctionDecl>,
    /// Declaration of each action by name.
    action_decls: FastMap<String, &'a ast::ActionDecl>,
    /// The actions whose task is declared, in source order, with the task:
    /// the ones pass 3 lowers.
    declared_actions: Vec<(&'a ast::ActionDecl, TaskId)>,
    /// Top-level 0-ary constants the problem never defines: free variables
    /// of φ0, with their declarations.
    problem_variables: FastMap<String, &'a ast::FunctionDecl>,
    /// Top-level statements read as constant definitions (by span), which
    /// φ0 skips; sorted by [`span_order`] once the definitions are read.
    definitions: Vec<Span>,
    /// Boolean constants read with a value other than `true` somewhere: their
    /// tables are completed with `false` (closed world).
    negated_relations: FastSet<ConstantId>,
    /// The declared range of integer constants: the model's constant is an
    /// unbounded integer (FAPE accepts definitions outside the range, with a
    /// warning here), its variables get the bounds of the table.
    constant_ranges: FastMap<ConstantId, (Option<i64>, Option<i64>)>,
    /// Relations `in(x, v1, ..., vn)` built for `x in {..}` with variables,
    /// by parameter types.
    membership_relations: FastMap<String, ConstantId>,
    /// UP's default values (`fluent boolean free(Loc l) := true;`): a
    /// constant's rows where the problem defines none, a fluent's initial
    /// value where φ0 assigns none at the start.
    defaults: Vec<(Symbol, &'a ast::Expr)>,
    /// Derived integer constants (`length(s) / 30`), by (constant, operator, operand).
    derived: FastMap<(ConstantId, char, i64), ConstantId>,
}

impl<'a> Lowerer<'a> {
    fn new(documents: &'a [Document]) -> Lowerer<'a> {
        Lowerer {
            documents,
            model: Model::new(),
            diagnostics: Vec::new(),
            unsupported: false,
            type_decls: FastMap::default(),
            objects: FastMap::default(),
            symbol_decls: FastMap::default(),
            action_decls: FastMap::default(),
            declared_actions: Vec::new(),
            problem_variables: FastMap::default(),
            definitions: Vec::new(),
            negated_relations: FastSet::default(),
            derived: FastMap::default(),
            defaults: Vec::new(),
            constant_ranges: FastMap::default(),
            membership_relations: FastMap::default(),
        }
    }

    fn items(&self) -> impl Iterator<Item = &'a ast::Item> + 'a {
        self.documents.iter().flat_map(|d| d.items.iter())
    }

    fn run(&mut self) {
        self.declare_types();
        self.declare_functions();
        self.declare_instances();
        self.declare_tasks();
        self.define_constants();
        self.apply_defaults(true);
        self.lower_actions();
        self.lower_problem();
        self.apply_defaults(false);
        self.complete_relations();
    }

    fn finish(mut self) -> Lowered {
        self.diagnostics.sort_by_key(|d| d.sort_key());
        let ok = !self.unsupported && !self.diagnostics.iter().any(Diagnostic::is_error);
        Lowered {
            model: ok.then_some(self.model),
            diagnostics: self.diagnostics,
        }
    }

    // ----- diagnostics -----

    fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.diagnostics
            .push(Diagnostic::error(message).with_primary(span, label));
    }

    fn push(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// The values of a type, if finite and small enough to enumerate (an
    /// integer range of at most [`MAX_ENUMERATED`] values).
    fn finite_domain(&self, t: &crate::model::ValueType) -> Option<Vec<crate::term::Value>> {
        if let crate::model::ValueType::Integer {
            min: Some(lo),
            max: Some(hi),
        } = t
            && hi.saturating_sub(*lo) > MAX_ENUMERATED
        {
            return None;
        }
        self.model.domain(t)
    }

    /// The object named `name`.
    fn object(&self, name: &str) -> Option<ObjectId> {
        self.objects.get(name).map(|&(o, _)| o)
    }

    /// "not supported yet: {what}": a warning, and no model.
    fn unsupported(&mut self, span: Span, what: &str) {
        self.unsupported = true;
        self.diagnostics.push(
            Diagnostic::warning(format!("not supported yet: {what}"))
                .with_code("unsupported")
                .with_primary(span, "the planner cannot use this yet")
                .with_hint("the file is valid ANML, but no model is built from it"),
        );
    }
}

#[cfg(test)]
mod cartesian_tests {
    use super::cartesian;
    use crate::term::Value;

    #[test]
    fn enumerates_every_tuple_last_position_fastest() {
        let d = vec![
            vec![Value::Int(1), Value::Int(2)],
            vec![Value::Bool(false), Value::Bool(true), Value::Int(7)],
        ];
        let all: Vec<Vec<Value>> = cartesian(&d).collect();
        assert_eq!(all.len(), 6);
        assert_eq!(all[0], vec![Value::Int(1), Value::Bool(false)]);
        assert_eq!(all[2], vec![Value::Int(1), Value::Int(7)]);
        assert_eq!(all[3], vec![Value::Int(2), Value::Bool(false)]);
        assert_eq!(all[5], vec![Value::Int(2), Value::Int(7)]);
    }

    #[test]
    fn no_domain_gives_one_empty_tuple_and_an_empty_domain_none() {
        assert_eq!(
            cartesian(&[]).collect::<Vec<_>>(),
            vec![Vec::<Value>::new()]
        );
        let d = vec![vec![Value::Int(1)], vec![]];
        assert_eq!(cartesian(&d).count(), 0);
    }
}
