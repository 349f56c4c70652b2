//! Bodies: actions, methods and the problem; statements into assertions,
//! subtasks and constraints, with FAPE's semantics (see the module above).

use anml_parser::ast::{
    self, ActionItem, AssertionKind, BinaryOp, DurationKind, Expr, ExprKind, Item, MethodItem,
    Statement, StatementKind, TaskGroup, TemporalAnnotationKind, TemporalOp, Timing, UnaryOp,
};
use anml_parser::{Diagnostic, Span};

use super::resolve::{Resolved, text};
use super::{Body, BodyKind, Lowerer};
use crate::annotation::{AnnotatedChronicle, ExecutionAnnotation};
use crate::assertion::{StateVarTerm, TemporalAssertion, Time};
use crate::chronicle::{QualifiedTask, TimepointKind};
use crate::constraint::{Constraint, ContingentLink, Delay, TemporalConstraint};
use crate::hash::FastMap;
use crate::id::{ConstantId, TaskId, TimepointId, VarId};
use crate::model::{Symbol, ValueType};
use crate::template::{ActionTemplate, Duration, Method};
use crate::term::{Term, Value, VariableKind};

fn entry_span(entry: &ast::AnnotationEntry) -> Span {
    match entry {
        ast::AnnotationEntry::ObservationConditions { span, .. }
        | ast::AnnotationEntry::Dispatchable { span, .. } => *span,
        ast::AnnotationEntry::Value(_) => Span::DUMMY,
    }
}

/// A constant's row read from the problem: constant, arguments, value, the
/// statement's span and its left-hand side as written.
type Definition<'a> = (ConstantId, Vec<Value>, Value, Span, &'a Expr);

/// Where and how a statement holds.
#[derive(Clone, Copy, Debug)]
struct Placement {
    start: Time,
    end: Time,
    /// `[t]`: one instant.
    point: bool,
    /// `contains`: somewhere inside `[start, end]`.
    contains: bool,
    /// Written with an annotation (else the default of the body).
    timed: bool,
    /// The annotation's span (the statement's when untimed).
    span: Span,
}

/// A linear combination of timepoints, integer variables and a constant.
#[derive(Clone, Debug, Default)]
struct Linear {
    timepoints: Vec<(TimepointId, i64)>,
    vars: Vec<(VarId, i64)>,
    constant: i64,
}

impl Linear {
    fn constant(c: i64) -> Linear {
        Linear {
            constant: c,
            ..Linear::default()
        }
    }

    fn scaled(mut self, k: i64) -> Linear {
        self.timepoints
            .iter_mut()
            .for_each(|(_, c)| *c = c.saturating_mul(k));
        self.vars
            .iter_mut()
            .for_each(|(_, c)| *c = c.saturating_mul(k));
        self.constant = self.constant.saturating_mul(k);
        self
    }

    fn plus(mut self, other: Linear) -> Linear {
        for (t, c) in other.timepoints {
            match self.timepoints.iter_mut().find(|(u, _)| *u == t) {
                Some((_, d)) => *d = d.saturating_add(c),
                None => self.timepoints.push((t, c)),
            }
        }
        for (v, c) in other.vars {
            match self.vars.iter_mut().find(|(u, _)| *u == v) {
                Some((_, d)) => *d = d.saturating_add(c),
                None => self.vars.push((v, c)),
            }
        }
        self.timepoints.retain(|(_, c)| *c != 0);
        self.vars.retain(|(_, c)| *c != 0);
        self.constant = self.constant.saturating_add(other.constant);
        self
    }
}

impl<'a> Lowerer<'a> {
    // ----- constant definitions -----

    /// Pass 2: untimed top-level `c(args) := v;` on constants, also inside
    /// blocks and `forall`s, fill the tables.
    pub(super) fn define_constants(&mut self) {
        let statements: Vec<&'a Statement> = self
            .items()
            .filter_map(|i| match i {
                Item::Statement(s) => Some(s),
                _ => None,
            })
            .collect();
        let mut scratch = Body::new(BodyKind::Problem);
        let mut rows = Vec::new();
        for s in statements {
            self.define_in(&mut scratch, s, &mut rows);
        }
        self.definitions.sort_unstable_by_key(super::span_order);
        self.definitions.dedup();
        // By constant, then by arguments (stably: a repeated row after the
        // first), so that each row lands at the end of its table. Problems
        // usually define each table in order: only the others are sorted.
        let mut tables: Vec<Vec<Definition<'a>>> = Vec::new();
        for row in rows {
            let c = row.0.index();
            if c >= tables.len() {
                tables.resize_with(c + 1, Vec::new);
            }
            tables[c].push(row);
        }
        for table in &mut tables {
            if !table.is_sorted_by(|a, b| a.1 <= b.1) {
                table.sort_by(|a, b| a.1.cmp(&b.1));
            }
        }
        for (c, args, v, span, lhs) in tables.into_iter().flatten() {
            match self.model.define_constant(c, args, v) {
                Ok(Some(old)) if old != v => self.error(
                    span,
                    format!("`{}` is defined twice, with different values", text(lhs)),
                    "redefined here",
                ),
                Ok(_) => {}
                Err(e) => self.error(span, e.to_string(), ""),
            }
        }
    }

    fn define_in(&mut self, scratch: &mut Body, s: &'a Statement, rows: &mut Vec<Definition<'a>>) {
        match &s.kind {
            StatementKind::Block(b) if b.timing.is_none() => {
                for s in &b.body {
                    self.define_in(scratch, s, rows);
                }
            }
            StatementKind::Forall(f) => {
                let Some(tuples) = self.forall_tuples(&f.params) else {
                    return;
                };
                for tuple in tuples {
                    let saved = scratch.bindings.clone();
                    scratch.bindings.extend(tuple);
                    for s in &f.body {
                        self.define_in(scratch, s, rows);
                    }
                    scratch.bindings = saved;
                }
            }
            StatementKind::Assertion(ast::Assertion {
                timing: None,
                kind: AssertionKind::Assign { lhs, value },
            }) => self.define(scratch, s, lhs, value, rows),
            _ => {}
        }
    }

    fn define(
        &mut self,
        scratch: &mut Body,
        s: &'a Statement,
        lhs: &'a Expr,
        value: &Expr,
        rows: &mut Vec<Definition<'a>>,
    ) {
        let before = self.diagnostics.len();
        let unsupported = self.unsupported;
        let target = self.resolve(scratch, lhs);
        let Some(Resolved::Constant(c, args)) = target else {
            // Not a definition: φ0 lowers it (and reports what is wrong).
            self.diagnostics.truncate(before);
            self.unsupported = unsupported;
            return;
        };
        self.definitions.push(s.span);
        let ground: Option<Vec<Value>> = args
            .iter()
            .map(|a| match a {
                Term::Value(v) => Some(*v),
                Term::Var(_) => None,
            })
            .collect();
        let Some(ground) = ground else {
            self.error(
                lhs.span,
                "a constant's definition needs ground arguments",
                "not ground",
            );
            return;
        };
        let Some(v) = self.term(scratch, value) else {
            return;
        };
        let Term::Value(v) = v else {
            self.error(
                value.span,
                "a constant's value must be ground",
                "not ground",
            );
            return;
        };
        let vt = self.model.constant(c).value_type.clone();
        if !self.check_fits(scratch, Term::Value(v), &vt, value.span, |_| None) {
            return;
        }
        if let (Some(&(min, max)), Value::Int(i)) = (self.constant_ranges.get(&c), v)
            && (min.is_some_and(|m| i < m) || max.is_some_and(|m| i > m))
        {
            let decl = self.symbol_decls[&Symbol::Constant(c)].ty.span;
            self.push(
                Diagnostic::warning(format!(
                    "{i} is outside the declared range of `{}`",
                    self.model.constant(c).name
                ))
                .with_code("range")
                .with_primary(value.span, "outside the range")
                .with_secondary(decl, "range declared here")
                .with_hint("the value is kept, as FAPE keeps it"),
            );
        }
        rows.push((c, ground, v, s.span, lhs));
    }

    /// Every binding of the parameters of a `forall`, in order.
    fn forall_tuples(&mut self, params: &[ast::Param]) -> Option<Vec<Vec<(String, Term)>>> {
        let mut domains = Vec::with_capacity(params.len());
        for p in params {
            let t = self.value_type(&p.ty)?;
            let Some(domain) = self.finite_domain(&t) else {
                self.error(
                    p.ty.span,
                    "`forall` needs a type with finitely many values",
                    "infinite",
                );
                return None;
            };
            domains.push(domain);
        }
        let tuples = super::cartesian(&domains)
            .map(|values| {
                params
                    .iter()
                    .zip(values)
                    .map(|(p, v)| (p.name.name.clone(), Term::Value(v)))
                    .collect()
            })
            .collect();
        Some(tuples)
    }

    // ----- actions and methods -----

    pub(super) fn lower_actions(&mut self) {
        for (a, task) in std::mem::take(&mut self.declared_actions) {
            self.lower_action(a, task);
        }
    }

    fn declare_local(
        &mut self,
        body: &mut Body,
        local: &ast::LocalDecl,
        seen: &mut FastMap<String, Span>,
    ) {
        let Some(t) = self.value_type(&local.ty) else {
            return;
        };
        for n in &local.names {
            if let Some(&first) = seen.get(&n.name) {
                self.redeclared("variable", n, first, false);
                continue;
            }
            seen.insert(n.name.clone(), n.span);
            let v = body
                .chronicle
                .add_variable(&n.name, t.clone(), VariableKind::Local);
            body.vars.insert(n.name.clone(), v);
        }
    }

    fn lower_action(&mut self, a: &'a ast::ActionDecl, task: TaskId) {
        if let Some(ann) = a.annotations.first() {
            self.unsupported(ann.span, "action annotations `::(...)`");
        }
        let mut body = Body::new(BodyKind::Action);
        let mut seen: FastMap<String, Span> = FastMap::default();
        let mut parameters = Vec::new();
        for (p, decl) in self.model.task(task).parameters.iter().zip(&a.params) {
            let v =
                body.chronicle
                    .add_variable(&p.name, p.value_type.clone(), VariableKind::Parameter);
            body.vars.insert(p.name.clone(), v);
            seen.insert(p.name.clone(), decl.name.span);
            parameters.push(v);
        }
        let mut motivated = false;
        let mut duration: Option<&ast::Duration> = None;
        let mut statements = Vec::new();
        let mut decompositions = Vec::new();
        for item in &a.body {
            match item {
                ActionItem::Local(l) => self.declare_local(&mut body, l, &mut seen),
                ActionItem::Motivated(_) => motivated = true,
                ActionItem::Duration(d) => {
                    if let Some(first) = duration {
                        self.push(
                            Diagnostic::error("the duration is given twice")
                                .with_code("redeclared")
                                .with_primary(d.span, "second duration")
                                .with_secondary(first.span, "first given here"),
                        );
                    } else {
                        duration = Some(d);
                    }
                }
                ActionItem::Statement(s) => statements.push(s),
                ActionItem::Decomposition(d) => decompositions.push(d),
            }
        }
        let duration = match duration {
            None => Duration::Requirement {
                min: Delay::Const(1),
                max: None,
            },
            Some(d) => match self.duration(&mut body, d) {
                Some(d) => d,
                None => return,
            },
        };
        self.collect_labels(&mut body, statements.iter().copied());
        for s in &statements {
            self.statement(&mut body, s, None);
        }
        // The methods start from the action's body: copied only for them.
        let chronicle = if decompositions.is_empty() {
            std::mem::take(&mut body.chronicle)
        } else {
            body.chronicle.clone()
        };
        let action = ActionTemplate {
            name: a.name.name.clone(),
            task,
            parameters: parameters.clone(),
            chronicle,
            duration,
            motivated,
        };
        let Ok(action_id) = self.model.add_action(action) else {
            return;
        };
        for a in &body.annotations {
            self.model
                .add_execution_annotation(AnnotatedChronicle::Action(action_id), a.clone());
        }
        for (i, d) in decompositions.into_iter().enumerate() {
            let mut method = body.clone();
            method.kind = BodyKind::Method;
            let mut seen = seen.clone();
            let mut statements = Vec::new();
            for item in &d.body {
                match item {
                    MethodItem::Local(l) => self.declare_local(&mut method, l, &mut seen),
                    MethodItem::Statement(s) => statements.push(s),
                }
            }
            self.collect_labels(&mut method, statements.iter().copied());
            for s in &statements {
                self.statement(&mut method, s, None);
            }
            let method_id = self.model.add_method(Method {
                name: format!("{}.{i}", a.name.name),
                task,
                action: action_id,
                parameters: parameters.clone(),
                chronicle: method.chronicle,
            });
            for a in method.annotations {
                self.model
                    .add_execution_annotation(AnnotatedChronicle::Method(method_id), a);
            }
        }
    }

    fn duration(&mut self, body: &mut Body, d: &ast::Duration) -> Option<Duration> {
        let at_least_one = |this: &mut Self, delay: Delay, span: Span| {
            if let Delay::Const(k) = delay
                && k < 1
            {
                this.push(
                    Diagnostic::error(format!("an action lasts at least 1 time unit, not {k}"))
                        .with_code("duration")
                        .with_primary(span, "too short")
                        .with_hint("FAPE gives every action a duration of at least 1"),
                );
                return false;
            }
            true
        };
        match &d.kind {
            DurationKind::Fixed(e) => {
                let delay = self.delay(body, e)?;
                at_least_one(self, delay, e.span).then_some(Duration::Requirement {
                    min: delay,
                    max: Some(delay),
                })
            }
            DurationKind::Uncontrollable { min, max } => {
                let lo = self.delay(body, min)?;
                let hi = self.delay(body, max)?;
                if let (Delay::Const(l), Delay::Const(h)) = (lo, hi)
                    && l > h
                {
                    self.error(
                        d.span,
                        format!("empty duration range [{l}, {h}]"),
                        "min > max",
                    );
                    return None;
                }
                at_least_one(self, lo, min.span)
                    .then_some(Duration::Contingent { min: lo, max: hi })
            }
            DurationKind::Bounded { min, max } => {
                let lo = self.delay(body, &min.value)?.shift(i64::from(min.strict));
                let hi = self.delay(body, &max.value)?.shift(-i64::from(max.strict));
                at_least_one(self, lo, min.value.span).then_some(Duration::Requirement {
                    min: lo,
                    max: Some(hi),
                })
            }
        }
    }

    /// Creates `start(l)` and `end(l)` for every label of the statements.
    fn collect_labels<'s>(
        &mut self,
        body: &mut Body,
        statements: impl Iterator<Item = &'s Statement>,
    ) {
        fn group(this: &mut Lowerer<'_>, body: &mut Body, g: &TaskGroup) {
            match g {
                TaskGroup::Task(t) => {
                    if let Some(l) = &t.label {
                        if let Some(&(_, _, first)) = body.labels.get(&l.name) {
                            this.redeclared("label", l, first, false);
                            return;
                        }
                        let s = body.chronicle.add_timepoint(
                            &format!("start({})", l.name),
                            TimepointKind::Controllable,
                        );
                        let e = body.chronicle.add_timepoint(
                            &format!("end({})", l.name),
                            TimepointKind::Controllable,
                        );
                        body.labels.insert(l.name.clone(), (s, e, l.span));
                    }
                }
                TaskGroup::Ordered { members, .. } | TaskGroup::Unordered { members, .. } => {
                    for m in members {
                        group(this, body, m);
                    }
                }
            }
        }
        fn walk(this: &mut Lowerer<'_>, body: &mut Body, s: &Statement) {
            match &s.kind {
                StatementKind::Subtask(t) => group(this, body, &t.task),
                StatementKind::Block(b) => {
                    for s in &b.body {
                        walk(this, body, s);
                    }
                }
                StatementKind::Goal(g) => walk(this, body, g),
                _ => {}
            }
        }
        for s in statements {
            walk(self, body, s);
        }
    }

    // ----- the problem -----

    pub(super) fn lower_problem(&mut self) {
        let mut body = Body::new(BodyKind::Problem);
        let mut vars: Vec<&'a ast::FunctionDecl> =
            self.problem_variables.values().copied().collect();
        vars.sort_by_key(|d| (d.span.file, d.span.start));
        for d in vars {
            if let Some(t) = self.value_type(&d.ty) {
                let v = body
                    .chronicle
                    .add_variable(&d.name.name, t, VariableKind::Local);
                body.vars.insert(d.name.name.clone(), v);
            }
        }
        let statements: Vec<&'a Statement> = self
            .items()
            .filter_map(|i| match i {
                Item::Statement(s) => Some(s),
                _ => None,
            })
            .collect();
        self.collect_labels(&mut body, statements.iter().copied());
        for s in statements {
            self.statement(&mut body, s, None);
        }
        *self.model.problem_mut() = body.chronicle;
        for a in body.annotations {
            self.model
                .add_execution_annotation(AnnotatedChronicle::Problem, a);
        }
    }

    // ----- statements -----

    fn statement(&mut self, body: &mut Body, s: &Statement, inherited: Option<&Timing>) {
        if body.kind == BodyKind::Problem
            && self
                .definitions
                .binary_search_by_key(&super::span_order(&s.span), super::span_order)
                .is_ok()
        {
            return;
        }
        match &s.kind {
            StatementKind::Assertion(a) => {
                let Some(p) = self.placement(body, a.timing.as_ref().or(inherited), s.span) else {
                    return;
                };
                self.assertion(body, &a.kind, p, s.span);
            }
            StatementKind::Subtask(t) => {
                let Some(p) = self.placement(body, t.timing.as_ref().or(inherited), s.span) else {
                    return;
                };
                self.task_group(body, &t.task, p, false);
            }
            StatementKind::Block(b) => {
                let timing = b.timing.as_ref().or(inherited);
                for s in &b.body {
                    self.statement(body, s, timing);
                }
            }
            StatementKind::TemporalConstraint(c) => self.temporal_constraint(body, c),
            StatementKind::ContingentConstraint(c) => self.contingent_constraint(body, c),
            StatementKind::Forall(f) => {
                let Some(tuples) = self.forall_tuples(&f.params) else {
                    return;
                };
                for tuple in tuples {
                    let saved = body.bindings.clone();
                    body.bindings.extend(tuple);
                    for s in &f.body {
                        self.statement(body, s, inherited);
                    }
                    body.bindings = saved;
                }
            }
            StatementKind::When(_) => self.unsupported(s.span, "conditional effects (`when`)"),
            StatementKind::Goal(g) => self.statement(body, g, inherited),
            StatementKind::Annotation(a) => self.annotation(body, a),
        }
    }

    /// `::(observation_conditions(tp) { ... })`, `::(dispatchable(tp, ...))`.
    fn annotation(&mut self, body: &mut Body, a: &ast::Annotation) {
        for entry in &a.entries {
            match entry {
                ast::AnnotationEntry::ObservationConditions {
                    timepoint,
                    conditions,
                    ..
                } => {
                    let Some(tp) = self.plain_timepoint(body, timepoint) else {
                        continue;
                    };
                    let (n_assertions, n_constraints) = (
                        body.chronicle.assertions.len(),
                        body.chronicle.constraints.len(),
                    );
                    let (n_supported, n_tasks) =
                        (body.chronicle.supported.len(), body.chronicle.tasks.len());
                    for c in conditions {
                        self.statement(body, c, None);
                    }
                    if body.chronicle.supported.len() > n_supported
                        || body.chronicle.tasks.len() > n_tasks
                    {
                        body.chronicle.supported.truncate(n_supported);
                        body.chronicle.tasks.truncate(n_tasks);
                        self.error(
                            entry_span(entry),
                            "observation conditions hold only conditions",
                            "an effect or a task here",
                        );
                        continue;
                    }
                    let conditions = body.chronicle.assertions.split_off(n_assertions);
                    let constraints = body.chronicle.constraints.split_off(n_constraints);
                    body.annotations
                        .push(ExecutionAnnotation::ObservationConditions {
                            timepoint: tp,
                            conditions,
                            constraints,
                        });
                }
                ast::AnnotationEntry::Dispatchable { timepoints, .. } => {
                    for t in timepoints {
                        if let Some(tp) = self.plain_timepoint(body, t) {
                            body.annotations
                                .push(ExecutionAnnotation::Dispatchable { timepoint: tp });
                        }
                    }
                }
                ast::AnnotationEntry::Value(_) => {
                    self.unsupported(a.span, "annotation values `::(...)`");
                }
            }
        }
    }

    fn plain_timepoint(&mut self, body: &mut Body, e: &Expr) -> Option<TimepointId> {
        let t = self.time(body, e)?;
        if t.offset != 0 {
            self.error(
                e.span,
                "expected a timepoint, without offset",
                "not a timepoint",
            );
            return None;
        }
        Some(t.timepoint)
    }

    fn placement(
        &mut self,
        body: &mut Body,
        timing: Option<&Timing>,
        span: Span,
    ) -> Option<Placement> {
        let (start, end) = (Time::at(body.chronicle.start), Time::at(body.chronicle.end));
        let Some(timing) = timing else {
            return Some(Placement {
                start,
                end,
                point: false,
                contains: false,
                timed: false,
                span,
            });
        };
        let ann = &timing.annotation;
        let (start, end, point) = match &ann.kind {
            TemporalAnnotationKind::All => (start, end, false),
            TemporalAnnotationKind::At(e) => {
                let t = self.time(body, e)?;
                (t, t, true)
            }
            TemporalAnnotationKind::Interval {
                start,
                end,
                start_open,
                end_open,
            } => {
                if *start_open || *end_open {
                    self.unsupported(ann.span, "open intervals");
                    return None;
                }
                let s = self.time(body, start);
                let e = self.time(body, end);
                (s?, e?, false)
            }
        };
        Some(Placement {
            start,
            end,
            point,
            contains: timing.contains,
            timed: true,
            span: ann.span,
        })
    }

    /// Two fresh timepoints inside the placement (for `contains`); `strict`
    /// makes the first strictly before the second.
    fn inside(&mut self, body: &mut Body, p: Placement, strict: bool) -> (Time, Time) {
        let s = body
            .chronicle
            .add_timepoint("contains.start", TimepointKind::Controllable);
        let e = body
            .chronicle
            .add_timepoint("contains.end", TimepointKind::Controllable);
        let (s, e) = (Time::at(s), Time::at(e));
        let c = &mut body.chronicle.constraints;
        c.push(Constraint::no_later(p.start, s));
        c.push(if strict {
            Constraint::before(s, e)
        } else {
            Constraint::no_later(s, e)
        });
        c.push(Constraint::no_later(e, p.end));
        (s, e)
    }

    fn condition_reading(p: Placement) -> Option<(Time, Time)> {
        (!p.contains).then_some((p.start, p.end))
    }

    fn assertion(&mut self, body: &mut Body, kind: &AssertionKind, p: Placement, span: Span) {
        match kind {
            AssertionKind::Equality { lhs, rhs } => self.equality(body, lhs, rhs, p, false),
            AssertionKind::Inequality { lhs, rhs } => self.equality(body, lhs, rhs, p, true),
            AssertionKind::Transition { lhs, from, to } => {
                self.transition(body, lhs, from, to, p, span)
            }
            AssertionKind::Assign { lhs, value } => self.assign(body, lhs, value, p, span),
            AssertionKind::Change { op, .. } => {
                self.unsupported(span, &format!("numeric changes (`{}`)", op.token()))
            }
            AssertionKind::Membership { lhs, values } => self.membership(body, lhs, values, p),
            AssertionKind::BoolTerm(e) => self.bool_term(body, e, p, true),
        }
    }

    /// Resolves both sides of a condition, reading fluents over `p`.
    fn sides(
        &mut self,
        body: &mut Body,
        lhs: &Expr,
        rhs: &Expr,
        p: Placement,
    ) -> Option<(Resolved, Resolved)> {
        self.with_reading(body, Self::condition_reading(p), |this, body| {
            let l = this.resolve(body, lhs);
            let r = this.resolve(body, rhs);
            Some((l?, r?))
        })
    }

    /// Whether the two sides may be equal. Comparing types with no common
    /// value is an error for `==` and a warning for `!=` (always true: the
    /// constraint is dropped).
    fn check_comparable(
        &mut self,
        body: &Body,
        l: &Resolved,
        r: &Resolved,
        span: Span,
        negated: bool,
    ) -> bool {
        let (a, b) = (self.resolved_type(body, l), self.resolved_type(body, r));
        let ok = match (&a, &b) {
            (ValueType::Object(x), ValueType::Object(y)) => {
                self.model.is_subtype(*x, *y)
                    || self.model.is_subtype(*y, *x)
                    || self
                        .model
                        .instances_of(*x)
                        .iter()
                        .any(|o| self.model.is_subtype(self.model.object(*o).type_id, *y))
            }
            (ValueType::Boolean, ValueType::Boolean) => true,
            (
                ValueType::Integer { .. } | ValueType::Real { .. },
                ValueType::Integer { .. } | ValueType::Real { .. },
            ) => true,
            _ => false,
        };
        if !ok {
            let message = format!(
                "mismatched types: `{}` and `{}` have no value in common",
                self.type_name(&a),
                self.type_name(&b)
            );
            self.push(if negated {
                Diagnostic::warning(message).with_code("type").with_primary(
                    span,
                    "these are always different: the constraint is dropped",
                )
            } else {
                Diagnostic::error(message)
                    .with_code("type")
                    .with_primary(span, "these can never be equal")
            });
        }
        ok
    }

    /// `lhs == rhs` (or `!=` when `negated`).
    fn equality(&mut self, body: &mut Body, lhs: &Expr, rhs: &Expr, p: Placement, negated: bool) {
        let Some((l, r)) = self.sides(body, lhs, rhs, p) else {
            return;
        };
        if !self.check_comparable(body, &l, &r, lhs.span.to(rhs.span), negated) {
            return;
        }
        let reading = Self::condition_reading(p);
        let fluent = match (l, r) {
            (Resolved::Fluent(sv), other) => Ok((sv, other, rhs)),
            (other, Resolved::Fluent(sv)) => Ok((sv, other, lhs)),
            pair => Err(pair),
        };
        match fluent {
            Ok((sv, other, other_expr)) => {
                let Some(value) = self.with_reading(body, reading, |this, body| {
                    this.as_term(body, other, other_expr)
                }) else {
                    return;
                };
                let value = if negated {
                    let vt = self
                        .model
                        .state_variable(sv.state_variable)
                        .value_type
                        .clone();
                    let name = format!("value of {}", self.sv_text(body, &sv));
                    let v = body.chronicle.add_variable(&name, vt, VariableKind::Local);
                    body.chronicle
                        .constraints
                        .push(Constraint::Neq(Term::Var(v), value));
                    Term::Var(v)
                } else {
                    value
                };
                self.persist(body, sv, value, p);
            }
            Err(pair) => self.rigid_equality(body, pair, lhs, rhs, negated),
        }
    }

    fn rigid_equality(
        &mut self,
        body: &mut Body,
        pair: (Resolved, Resolved),
        lhs: &Expr,
        rhs: &Expr,
        negated: bool,
    ) {
        match pair {
            (Resolved::Constant(c, args), Resolved::Term(t))
            | (Resolved::Term(t), Resolved::Constant(c, args))
                if !negated =>
            {
                self.table(body, c, args, t);
            }
            (l, r) => {
                let a = self.as_term(body, l, lhs);
                let b = self.as_term(body, r, rhs);
                let (Some(a), Some(b)) = (a, b) else {
                    return;
                };
                body.chronicle.constraints.push(if negated {
                    Constraint::Neq(a, b)
                } else {
                    Constraint::Eq(a, b)
                });
            }
        }
    }

    fn sv_text(&self, body: &Body, sv: &StateVarTerm) -> String {
        crate::render::Printer::new(&self.model, &body.chronicle).state_variable(sv)
    }

    fn persist(&mut self, body: &mut Body, sv: StateVarTerm, value: Term, p: Placement) {
        let (s, e) = if p.contains {
            self.inside(body, p, false)
        } else {
            (p.start, p.end)
        };
        body.chronicle
            .assertions
            .push(TemporalAssertion::persistence(s, e, sv, value));
    }

    /// The fluent an effect or a transition is about.
    fn target(&mut self, body: &mut Body, lhs: &Expr, what: &str) -> Option<StateVarTerm> {
        match self.with_reading(body, None, |this, body| this.resolve(body, lhs))? {
            Resolved::Fluent(sv) => Some(sv),
            Resolved::Constant(c, _) => {
                let decl = self.symbol_decls[&Symbol::Constant(c)].name.span;
                self.push(
                    Diagnostic::error(format!(
                        "cannot {what} the constant `{}` outside its definition",
                        self.model.constant(c).name
                    ))
                    .with_code("assign-constant")
                    .with_primary(lhs.span, "a constant never changes")
                    .with_secondary(decl, "declared `constant` here")
                    .with_hint("a constant is defined by an untimed top-level statement `c(args) := value;`"),
                );
                None
            }
            Resolved::Term(_) => {
                self.error(
                    lhs.span,
                    format!("cannot {what} `{}`: it is not a fluent", text(lhs)),
                    "not a fluent",
                );
                None
            }
        }
    }

    fn effect_value(&mut self, body: &mut Body, sv: &StateVarTerm, value: &Expr) -> Option<Term> {
        let v = self.with_reading(body, None, |this, body| this.term(body, value))?;
        let id = sv.state_variable;
        let vt = self.model.state_variable(id).value_type.clone();
        let declared = |this: &Self| {
            let decl = this.model.state_variable(id);
            this.symbol_decls.get(&Symbol::StateVariable(id)).map(|d| {
                (
                    d.ty.span,
                    format!(
                        "`{}` holds `{}` values",
                        decl.name,
                        this.type_name(&decl.value_type)
                    ),
                )
            })
        };
        self.check_fits(body, v, &vt, value.span, declared)
            .then_some(v)
    }

    fn transition(
        &mut self,
        body: &mut Body,
        lhs: &Expr,
        from: &Expr,
        to: &Expr,
        p: Placement,
        span: Span,
    ) {
        let Some(sv) = self.target(body, lhs, "change") else {
            return;
        };
        let a = self.effect_value(body, &sv, from);
        let b = self.effect_value(body, &sv, to);
        let (Some(a), Some(b)) = (a, b) else {
            return;
        };
        if p.point {
            self.push(
                Diagnostic::error("a transition `== a :-> b` needs an interval, not one timepoint")
                    .with_code("transition-point")
                    .with_primary(p.span, "a single timepoint")
                    .with_hint("write e.g. `[start, start + 1] x == a :-> b`"),
            );
            return;
        }
        let (s, e) = if p.contains {
            self.contains_effect_warning(p, span, "a transition");
            self.inside(body, p, true)
        } else {
            (p.start, p.end)
        };
        body.chronicle
            .assertions
            .push(TemporalAssertion::change(s, e, sv, a, b));
    }

    fn contains_effect_warning(&mut self, p: Placement, span: Span, what: &str) {
        self.push(
            Diagnostic::warning(format!("`contains` on {what}"))
                .with_code("contains-effect")
                .with_primary(
                    span,
                    format!("read as: {what} happening somewhere inside the interval"),
                )
                .with_secondary(p.span, "this interval")
                .with_hint("ANML 2008 gives `contains` effects another meaning; FAPE's is used"),
        );
    }

    fn assign(&mut self, body: &mut Body, lhs: &Expr, value: &Expr, p: Placement, span: Span) {
        let Some(sv) = self.target(body, lhs, "assign to") else {
            return;
        };
        let Some(v) = self.effect_value(body, &sv, value) else {
            return;
        };
        let (s, e) = if p.contains {
            self.contains_effect_warning(p, span, "an assignment");
            let (_, t) = self.inside(body, p, true);
            (t.plus(-1), t)
        } else if p.point {
            (p.end.plus(-1), p.end)
        } else if !p.timed && body.kind == BodyKind::Problem {
            // Untimed at top level: the initial state.
            let t = Time::at(body.chronicle.start);
            (t.plus(-1), t)
        } else {
            if p.timed {
                self.push(
                    Diagnostic::warning("`:=` with a non-instantaneous annotation")
                        .with_code("assign-interval")
                        .with_primary(p.span, "an interval, not a timepoint")
                        .with_hint(
                            "read as FAPE does: the value changes over the interval and holds at its end; write `[t] x := v` for an instantaneous assignment",
                        ),
                );
            }
            body.chronicle
                .constraints
                .push(Constraint::before(p.start, p.end));
            (p.start, p.end)
        };
        body.chronicle
            .supported
            .push(TemporalAssertion::assignment(s, e, sv, v));
    }

    fn membership(&mut self, body: &mut Body, lhs: &Expr, values: &[Expr], p: Placement) {
        let mut set = Vec::new();
        let reading = Self::condition_reading(p);
        for v in values {
            match self.with_reading(body, reading, |this, body| this.term(body, v)) {
                Some(t) => set.push(t),
                None => return,
            }
        }
        let Some(l) = self.with_reading(body, reading, |this, body| this.resolve(body, lhs)) else {
            return;
        };
        let term = match l {
            Resolved::Fluent(sv) => {
                let vt = self
                    .model
                    .state_variable(sv.state_variable)
                    .value_type
                    .clone();
                let v = body
                    .chronicle
                    .add_variable(&text(lhs), vt, VariableKind::Local);
                self.persist(body, sv, Term::Var(v), p);
                Term::Var(v)
            }
            other => match self.as_term(body, other, lhs) {
                Some(t) => t,
                None => return,
            },
        };
        let ground: Option<Vec<Value>> = set
            .iter()
            .map(|t| match t {
                Term::Value(v) => Some(*v),
                Term::Var(_) => None,
            })
            .collect();
        match ground {
            Some(mut values) => {
                values.sort();
                values.dedup();
                body.chronicle
                    .constraints
                    .push(Constraint::InSet { term, values });
            }
            None => {
                // `x in {y, z}` with variables: the rigid relation "x is one
                // of the others", as a table over the types' values.
                let mut args = vec![term];
                args.extend(set);
                let types: Vec<ValueType> = args.iter().map(|&t| self.term_type(body, t)).collect();
                let Some(c) = self.membership_relation(types, lhs.span) else {
                    return;
                };
                self.table(body, c, args, Term::bool(true));
            }
        }
    }

    /// The relation `in(x, v1, ..., vn)`: `x` is one of the `vi`.
    fn membership_relation(&mut self, types: Vec<ValueType>, span: Span) -> Option<ConstantId> {
        let key = format!("{types:?}");
        if let Some(&c) = self.membership_relations.get(&key) {
            return Some(c);
        }
        let mut domains = Vec::new();
        for t in &types {
            match self.finite_domain(t) {
                Some(d) => domains.push(d),
                None => {
                    self.unsupported(span, "`in { ... }` with variables of infinite types");
                    return None;
                }
            }
        }
        let size = domains
            .iter()
            .map(Vec::len)
            .try_fold(1usize, |a, n| a.checked_mul(n));
        if size.is_none_or(|s| s > 200_000) {
            self.unsupported(
                span,
                "`in { ... }` with variables over more than 200000 combinations",
            );
            return None;
        }
        let params = types
            .iter()
            .enumerate()
            .map(|(i, t)| {
                crate::model::Parameter::new(
                    if i == 0 {
                        "x".to_string()
                    } else {
                        format!("v{i}")
                    },
                    t.clone(),
                )
            })
            .collect();
        let names: Vec<String> = types.iter().map(|t| self.type_name(t)).collect();
        let name = format!("in({})", names.join(", "));
        let c = self
            .model
            .add_constant(&name, None, params, ValueType::Boolean)
            .ok()?;
        for args in super::cartesian(&domains) {
            if args[1..].contains(&args[0]) {
                let _ = self.model.define_constant(c, args, Value::Bool(true));
            }
        }
        self.membership_relations.insert(key, c);
        Some(c)
    }

    /// A bare boolean term: a subtask, a boolean condition, a relation.
    fn bool_term(&mut self, body: &mut Body, e: &Expr, p: Placement, positive: bool) {
        match &e.kind {
            ExprKind::Ref(r)
                if r.receiver.is_none()
                    && self.model.function_by_name(&r.name.name).is_none()
                    && !body.vars.contains_key(&r.name.name)
                    && !body.bindings.contains_key(&r.name.name)
                    && self.model.task_by_name(&r.name.name).is_some() =>
            {
                if !positive {
                    self.error(e.span, "a task cannot be negated", "a task");
                    return;
                }
                let args = r.args.clone().unwrap_or_default();
                let sub = ast::Subtask {
                    span: e.span,
                    label: None,
                    name: r.name.clone(),
                    args,
                };
                self.task_group(body, &TaskGroup::Task(sub), p, false);
            }
            ExprKind::Ref(r)
                if r.receiver.is_none()
                    && r.args.is_some()
                    && self.model.function_by_name(&r.name.name).is_none()
                    && self.model.task_by_name(&r.name.name).is_none() =>
            {
                self.push(
                    Diagnostic::error(format!(
                        "no action or method provides the task `{}`",
                        r.name.name
                    ))
                    .with_code("undeclared-task")
                    .with_primary(r.name.span, "unknown task")
                    .with_hint(format!("no predicate is named `{}` either", r.name.name)),
                );
            }
            ExprKind::Unary {
                op: UnaryOp::Not,
                operand,
            } => self.bool_term(body, operand, p, !positive),
            ExprKind::Binary {
                op: BinaryOp::And,
                lhs,
                rhs,
            } if positive => {
                self.bool_term(body, lhs, p, true);
                self.bool_term(body, rhs, p, true);
            }
            ExprKind::Binary {
                op: op @ (BinaryOp::Eq | BinaryOp::Ne),
                lhs,
                rhs,
            } => self.equality(body, lhs, rhs, p, (*op == BinaryOp::Ne) == positive),
            ExprKind::Binary { op, .. } if op.is_comparison() => {
                self.unsupported(e.span, &format!("numeric comparisons (`{}`)", op.token()))
            }
            ExprKind::Binary { op, .. } => {
                self.unsupported(e.span, &format!("`{}` in conditions", op.token()))
            }
            ExprKind::Quantified { quantifier, .. } => self.unsupported(
                e.span,
                match quantifier {
                    ast::Quantifier::Forall => "`forall` in conditions",
                    ast::Quantifier::Exists => "`exists` in conditions",
                },
            ),
            ExprKind::Bool(b) if *b == positive => {}
            _ => {
                let Some(l) = self.with_reading(body, Self::condition_reading(p), |this, body| {
                    this.resolve(body, e)
                }) else {
                    return;
                };
                let t = self.resolved_type(body, &l);
                if t != ValueType::Boolean {
                    self.push(
                        Diagnostic::error(format!(
                            "expected a condition, found a value of type `{}`",
                            self.type_name(&t)
                        ))
                        .with_code("type")
                        .with_primary(e.span, "not a boolean"),
                    );
                    return;
                }
                match l {
                    Resolved::Fluent(sv) => self.persist(body, sv, Term::bool(positive), p),
                    Resolved::Constant(c, args) => self.table(body, c, args, Term::bool(positive)),
                    Resolved::Term(t) => {
                        body.chronicle
                            .constraints
                            .push(Constraint::Eq(t, Term::bool(positive)));
                    }
                }
            }
        }
    }

    // ----- subtasks -----

    /// Lowers subtasks; returns the (start, end) of each task lowered.
    fn task_group(
        &mut self,
        body: &mut Body,
        g: &TaskGroup,
        p: Placement,
        inside: bool,
    ) -> Vec<(TimepointId, TimepointId)> {
        match g {
            TaskGroup::Task(t) => self.subtask(body, t, p, inside).into_iter().collect(),
            TaskGroup::Unordered { members, .. } => members
                .iter()
                .flat_map(|m| self.task_group(body, m, p, true))
                .collect(),
            TaskGroup::Ordered { members, .. } => {
                let mut all = Vec::new();
                let mut previous: Vec<(TimepointId, TimepointId)> = Vec::new();
                for m in members {
                    let tasks = self.task_group(body, m, p, true);
                    for &(_, end) in &previous {
                        for &(start, _) in &tasks {
                            body.chronicle
                                .constraints
                                .push(Constraint::no_later(Time::at(end), Time::at(start)));
                        }
                    }
                    all.extend(tasks.iter().copied());
                    previous = tasks;
                }
                all
            }
        }
    }

    fn subtask(
        &mut self,
        body: &mut Body,
        t: &ast::Subtask,
        p: Placement,
        inside: bool,
    ) -> Option<(TimepointId, TimepointId)> {
        let Some(task) = self.model.task_by_name(&t.name.name) else {
            let mut d = Diagnostic::error(format!(
                "no action or method provides the task `{}`",
                t.name.name
            ))
            .with_code("undeclared-task")
            .with_primary(t.name.span, "unknown task");
            if self.model.function_by_name(&t.name.name).is_some() {
                d = d.with_hint(format!("`{}` is a function, not an action", t.name.name));
            } else if let Some(c) =
                super::closest(&t.name.name, self.action_decls.keys().map(String::as_str))
            {
                d = d.with_hint(format!("an action with a similar name exists: `{c}`"));
            }
            self.push(d);
            return None;
        };
        let params = self.model.task(task).parameters.clone();
        if params.len() != t.args.len() {
            let decl = self.action_decls[&t.name.name].name.span;
            self.push(
                Diagnostic::error(format!(
                    "task `{}` takes {} argument{}, but {} {} given",
                    t.name.name,
                    params.len(),
                    if params.len() == 1 { "" } else { "s" },
                    t.args.len(),
                    if t.args.len() == 1 { "was" } else { "were" }
                ))
                .with_code("arity")
                .with_primary(t.span, format!("expected {}", params.len()))
                .with_secondary(decl, "action declared here"),
            );
            return None;
        }
        let mut args = Vec::new();
        let mut ok = true;
        for (a, param) in t.args.iter().zip(&params) {
            let Some(term) = self.with_reading(body, None, |this, body| this.term(body, a)) else {
                ok = false;
                continue;
            };
            let decl = self.action_decls[&t.name.name].name.span;
            ok &= self.check_fits(body, term, &param.value_type, a.span, |this: &Self| {
                Some((
                    decl,
                    format!(
                        "parameter `{}` is a `{}`",
                        param.name,
                        this.type_name(&param.value_type)
                    ),
                ))
            });
            args.push(term);
        }
        if !ok {
            return None;
        }
        let (start, end) = match &t.label {
            Some(l) => match body.labels.get(&l.name) {
                Some(&(s, e, first)) if first == l.span => (s, e),
                // A second task with this label: reported as redeclared.
                Some(_) => return None,
                // Labels are collected outside `forall`s only.
                None => {
                    self.unsupported(l.span, "labelled subtasks inside `forall`");
                    return None;
                }
            },
            // Unlabelled: named after the task, numbered from the second
            // one on (`start(bake)`, `start(bake#2)`, …) and past any label
            // spelt as the task, so that timepoint names stay unique.
            None => {
                let name = &t.name.name;
                let taken = |tag: &str| {
                    let start = format!("start({tag})");
                    body.chronicle.timepoints.iter().any(|tp| tp.name == start)
                };
                let mut tag = name.clone();
                let mut k = 1;
                while taken(&tag) {
                    k += 1;
                    tag = format!("{name}#{k}");
                }
                (
                    body.chronicle
                        .add_timepoint(&format!("start({tag})"), TimepointKind::Controllable),
                    body.chronicle
                        .add_timepoint(&format!("end({tag})"), TimepointKind::Controllable),
                )
            }
        };
        let (s, e) = (Time::at(start), Time::at(end));
        // An action's or method's unannotated subtask is placed only by the
        // constraints that name it, possibly outside the action's interval
        // (`getVisa : GetVisa(b); end(getVisa) < start;`); φ0's lies in φ0.
        let free = !p.timed && !inside && body.kind != BodyKind::Problem;
        let c = &mut body.chronicle.constraints;
        if free {
            // No constraint with the action's interval.
        } else if inside || p.contains || !p.timed {
            c.push(Constraint::no_later(p.start, s));
            c.push(Constraint::no_later(e, p.end));
        } else if p.point {
            c.push(Constraint::same_time(p.start, s));
        } else {
            c.push(Constraint::same_time(p.start, s));
            c.push(Constraint::same_time(p.end, e));
        }
        body.chronicle.tasks.push(QualifiedTask {
            label: t.label.as_ref().map(|l| l.name.clone()),
            task,
            args,
            start,
            end,
        });
        Some((start, end))
    }

    // ----- time -----

    /// A linear time or integer expression. Unknown bare names become named
    /// timepoints when `new_timepoints`.
    fn linear(&mut self, body: &mut Body, e: &Expr, new_timepoints: bool) -> Option<Linear> {
        let l = self.linear_unchecked(body, e, new_timepoints)?;
        let too_large = |x: i64| x.unsigned_abs() > super::MAX_TIME as u64;
        if too_large(l.constant)
            || l.timepoints.iter().any(|&(_, c)| too_large(c))
            || l.vars.iter().any(|&(_, c)| too_large(c))
        {
            self.error(e.span, "this number is too large for a time", "too large");
            return None;
        }
        Some(l)
    }

    fn linear_unchecked(
        &mut self,
        body: &mut Body,
        e: &Expr,
        new_timepoints: bool,
    ) -> Option<Linear> {
        let tp = |t: TimepointId| Linear {
            timepoints: vec![(t, 1)],
            ..Linear::default()
        };
        let var = |v: VarId| Linear {
            vars: vec![(v, 1)],
            ..Linear::default()
        };
        Some(match &e.kind {
            ExprKind::Integer(i) => Linear::constant(*i),
            ExprKind::Timepoint(t) => match t {
                ast::Timepoint::Start => tp(body.chronicle.start),
                ast::Timepoint::End => tp(body.chronicle.end),
                ast::Timepoint::StartOf(l) | ast::Timepoint::EndOf(l) => {
                    let Some(&(s, en, _)) = body.labels.get(&l.name) else {
                        self.push(
                            Diagnostic::error(format!("cannot find label `{}`", l.name))
                                .with_code("undeclared")
                                .with_primary(l.span, "no subtask has this label"),
                        );
                        return None;
                    };
                    tp(if matches!(t, ast::Timepoint::StartOf(_)) {
                        s
                    } else {
                        en
                    })
                }
            },
            ExprKind::Duration => {
                if body.kind == BodyKind::Problem {
                    self.error(
                        e.span,
                        "`duration` is only defined inside an action",
                        "outside an action",
                    );
                    return None;
                }
                tp(body.chronicle.end).plus(tp(body.chronicle.start).scaled(-1))
            }
            ExprKind::Ref(r) if r.receiver.is_none() && r.args.is_none() => {
                let name = &r.name.name;
                if let Some(&t) = body.timepoints.get(name) {
                    tp(t)
                } else if body.bindings.contains_key(name)
                    || body.vars.contains_key(name)
                    || self.object(name).is_some()
                    || self.model.function_by_name(name).is_some()
                    || self.problem_variables.contains_key(name)
                {
                    self.int_linear(body, e)?
                } else if new_timepoints {
                    let t = body
                        .chronicle
                        .add_timepoint(name, TimepointKind::Controllable);
                    body.timepoints.insert(name.clone(), t);
                    tp(t)
                } else {
                    self.error(
                        e.span,
                        format!("cannot find timepoint `{name}`"),
                        "not declared",
                    );
                    return None;
                }
            }
            ExprKind::Ref(_) => self.int_linear(body, e)?,
            ExprKind::Unary {
                op: UnaryOp::Neg,
                operand,
            } => self.linear(body, operand, new_timepoints)?.scaled(-1),
            ExprKind::Binary {
                op: op @ (BinaryOp::Add | BinaryOp::Sub),
                lhs,
                rhs,
            } => {
                let l = self.linear(body, lhs, new_timepoints);
                let r = self.linear(body, rhs, new_timepoints);
                let r = r?.scaled(if *op == BinaryOp::Sub { -1 } else { 1 });
                l?.plus(r)
            }
            ExprKind::Binary {
                op: op @ (BinaryOp::Mul | BinaryOp::Div),
                lhs,
                rhs,
            } => {
                let k = match &rhs.kind {
                    ExprKind::Integer(k) => *k,
                    _ => {
                        self.unsupported(e.span, "products and quotients of non-constant terms");
                        return None;
                    }
                };
                if *op == BinaryOp::Mul
                    && let ExprKind::Integer(a) = lhs.kind
                {
                    Linear::constant(a.saturating_mul(k))
                } else if let Some(Resolved::Constant(c, args)) =
                    self.with_reading(body, None, |this, body| this.resolve(body, lhs))
                {
                    let op = if *op == BinaryOp::Mul { '*' } else { '/' };
                    if op == '/' && k == 0 {
                        self.error(rhs.span, "division by zero", "zero");
                        return None;
                    }
                    let derived = self.derived_constant(c, op, k);
                    match self.constant_term(body, derived, args, e) {
                        Term::Var(v) => var(v),
                        Term::Value(Value::Int(i)) => Linear::constant(i),
                        Term::Value(_) => return None,
                    }
                } else if *op == BinaryOp::Mul {
                    self.linear(body, lhs, new_timepoints)?.scaled(k)
                } else {
                    self.unsupported(e.span, "division of time expressions");
                    return None;
                }
            }
            _ => {
                self.error(e.span, "expected a time or an integer", "not a number");
                return None;
            }
        })
    }

    /// An integer term as a linear expression (a variable or a value).
    fn int_linear(&mut self, body: &mut Body, e: &Expr) -> Option<Linear> {
        let t = self.with_reading(body, None, |this, body| this.term(body, e))?;
        match t {
            Term::Value(Value::Int(i)) => Some(Linear::constant(i)),
            Term::Var(v)
                if matches!(
                    body.chronicle.variable(v).value_type,
                    ValueType::Integer { .. }
                ) =>
            {
                Some(Linear {
                    vars: vec![(v, 1)],
                    ..Linear::default()
                })
            }
            _ => {
                let ty = self.term_type(body, t);
                self.error(
                    e.span,
                    format!(
                        "expected an integer, found a value of type `{}`",
                        self.type_name(&ty)
                    ),
                    "not an integer",
                );
                None
            }
        }
    }

    /// The constant `c op k` (`length(s) / 30`): same parameters, each row's
    /// value combined with `k` (integer division rounds toward zero).
    fn derived_constant(&mut self, c: ConstantId, op: char, k: i64) -> ConstantId {
        if let Some(&d) = self.derived.get(&(c, op, k)) {
            return d;
        }
        let base = self.model.constant(c).clone();
        let name = format!("{} {op} {k}", base.name);
        let rows: Vec<(Vec<Value>, Value)> = base
            .rows()
            .iter()
            .filter_map(|r| match r.value {
                Value::Int(i) => {
                    let v = if op == '*' {
                        i.checked_mul(k)
                    } else {
                        i.checked_div(k)
                    };
                    v.map(|v| (r.args.clone(), Value::Int(v)))
                }
                _ => None,
            })
            .collect();
        let id = self
            .model
            .add_constant(&name, None, base.parameters.clone(), ValueType::INTEGER);
        let Ok(id) = id else {
            return c;
        };
        for (args, v) in rows {
            let _ = self.model.define_constant(id, args, v);
        }
        self.derived.insert((c, op, k), id);
        id
    }

    /// A time: one timepoint plus a constant; a bare integer is absolute
    /// (from φ0's origin).
    fn time(&mut self, body: &mut Body, e: &Expr) -> Option<Time> {
        let l = self.linear(body, e, true)?;
        match (l.timepoints.as_slice(), l.vars.is_empty()) {
            ([(t, 1)], true) => Some(Time {
                timepoint: *t,
                offset: l.constant,
            }),
            ([], true) if body.kind == BodyKind::Problem => Some(Time {
                timepoint: body.chronicle.start,
                offset: l.constant,
            }),
            ([], true) => {
                self.push(
                    Diagnostic::error("an absolute time inside an action")
                        .with_code("time")
                        .with_primary(e.span, "relative to what?")
                        .with_hint("write `start + k` or `end - k`"),
                );
                None
            }
            _ => {
                self.unsupported(
                    e.span,
                    "annotations that are not a timepoint plus a constant",
                );
                None
            }
        }
    }

    /// An integer delay: a constant or one integer variable plus a constant.
    fn delay(&mut self, body: &mut Body, e: &Expr) -> Option<Delay> {
        let l = self.linear(body, e, false)?;
        match (l.timepoints.is_empty(), l.vars.as_slice()) {
            (true, []) => Some(Delay::Const(l.constant)),
            (true, [(v, 1)]) => Some(Delay::Var {
                var: *v,
                plus: l.constant,
            }),
            _ => {
                self.unsupported(
                    e.span,
                    "delays that are not one integer term plus a constant",
                );
                None
            }
        }
    }

    fn temporal_constraint(&mut self, body: &mut Body, c: &ast::TemporalConstraint) {
        let l = self.linear(body, &c.lhs, true);
        let r = self.linear(body, &c.rhs, true);
        let (Some(l), Some(r)) = (l, r) else {
            return;
        };
        let span = c.lhs.span.to(c.rhs.span);
        let mut d = l.plus(r.scaled(-1));
        // One timepoint: relative to φ0's origin.
        if let [(_, k)] = d.timepoints.as_slice()
            && (*k == 1 || *k == -1)
            && body.kind == BodyKind::Problem
        {
            let k = *k;
            d = d.plus(Linear {
                timepoints: vec![(body.chronicle.start, -k)],
                ..Linear::default()
            });
        }
        let (p, q) = match d.timepoints.as_slice() {
            [(a, 1), (b, -1)] => (*a, *b),
            [(b, -1), (a, 1)] => (*a, *b),
            [] => {
                self.unsupported(span, "comparisons of integer terms");
                return;
            }
            _ => {
                self.push(
                    Diagnostic::error("a temporal constraint must compare two timepoints")
                        .with_code("time")
                        .with_primary(span, "not of the form `t1 - t2 OP k`"),
                );
                return;
            }
        };
        // p - q + constant + s·v OP 0.
        let (var, s) = match d.vars.as_slice() {
            [] => (None, -1),
            [(v, s)] if *s == 1 || *s == -1 => (Some(*v), *s),
            _ => {
                self.unsupported(span, "temporal constraints over several integer variables");
                return;
            }
        };
        let delay = |plus: i64| match var {
            Some(v) => Delay::Var { var: v, plus },
            None => Delay::Const(plus),
        };
        let flip = |op: TemporalOp| match op {
            TemporalOp::Lt => TemporalOp::Gt,
            TemporalOp::Le => TemporalOp::Ge,
            TemporalOp::Gt => TemporalOp::Lt,
            TemporalOp::Ge => TemporalOp::Le,
            TemporalOp::Eq => TemporalOp::Eq,
        };
        // With s = -1 (or no variable): p - q OP v - constant.
        // With s = +1: q - p OP' v + constant.
        let (from, to, op, bound) = if s == -1 {
            (q, p, c.op, delay(-d.constant))
        } else {
            (p, q, flip(c.op), delay(d.constant))
        };
        let (min, max) = match op {
            TemporalOp::Lt => (None, Some(bound.shift(-1))),
            TemporalOp::Le => (None, Some(bound)),
            TemporalOp::Gt => (Some(bound.shift(1)), None),
            TemporalOp::Ge => (Some(bound), None),
            TemporalOp::Eq => (Some(bound), Some(bound)),
        };
        body.chronicle
            .constraints
            .push(Constraint::Temporal(TemporalConstraint {
                from,
                to,
                min,
                max,
            }));
    }

    fn contingent_constraint(&mut self, body: &mut Body, c: &ast::ContingentConstraint) {
        let Some(target) = self.linear(body, &c.target, true) else {
            return;
        };
        let to = match (
            target.timepoints.as_slice(),
            target.vars.is_empty(),
            target.constant,
        ) {
            ([(t, 1)], true, 0) => *t,
            _ => {
                self.error(
                    c.target.span,
                    "a contingent constraint sets one timepoint",
                    "not a timepoint",
                );
                return;
            }
        };
        let (from, offset) = match &c.source {
            None if body.kind == BodyKind::Problem => (body.chronicle.start, 0),
            None => {
                self.error(
                    c.target.span,
                    "a contingent constraint inside an action needs a source timepoint",
                    "from what?",
                );
                return;
            }
            Some(s) => {
                let Some(l) = self.linear(body, s, true) else {
                    return;
                };
                match (l.timepoints.as_slice(), l.vars.is_empty()) {
                    ([(t, 1)], true) => (*t, l.constant),
                    _ => {
                        self.error(
                            s.span,
                            "expected a timepoint plus a constant",
                            "not a timepoint",
                        );
                        return;
                    }
                }
            }
        };
        if to == body.chronicle.start || to == from {
            self.error(
                c.target.span,
                "this timepoint cannot be contingent",
                "not a free timepoint",
            );
            return;
        }
        let min = self.delay(body, &c.min);
        let max = self.delay(body, &c.max);
        let (Some(min), Some(max)) = (min, max) else {
            return;
        };
        body.chronicle.timepoints[to.index()].kind = TimepointKind::Contingent;
        body.chronicle
            .constraints
            .push(Constraint::Contingent(ContingentLink {
                from,
                to,
                min: min.shift(offset),
                max: max.shift(offset),
            }));
    }
}
