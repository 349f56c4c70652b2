//! Names and terms: what an expression denotes in a body (a variable, an
//! object, a value, a fluent applied to terms, a constant applied to terms),
//! with arity and type checks through inheritance and `with` fields.

use anml_parser::Span;
use anml_parser::ast::{BinaryOp, Expr, ExprKind, Ref, UnaryOp};

use super::{Body, BodyKind, Lowerer};
use crate::assertion::{StateVarTerm, TemporalAssertion, Time};
use crate::constraint::Constraint;
use crate::id::ConstantId;
use crate::model::{Symbol, ValueType};
use crate::term::{Term, Value, VariableKind};

/// What an expression denotes.
#[derive(Clone, Debug)]
pub(super) enum Resolved {
    /// A variable or a value.
    Term(Term),
    /// A state variable applied to terms: its value depends on time.
    Fluent(StateVarTerm),
    /// A rigid relation or constant function applied to terms.
    Constant(ConstantId, Vec<Term>),
}

/// `r.loc`, `adjacent(d, w)`, `k.attached`: an expression as a name for
/// variables the lowering introduces.
pub(super) fn text(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Integer(i) => i.to_string(),
        ExprKind::Decimal(d) => d.clone(),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Infinity => "infinity".into(),
        ExprKind::Ref(r) => {
            let mut s = String::new();
            if let Some(rec) = &r.receiver {
                s.push_str(&text(rec));
                s.push('.');
            }
            s.push_str(&r.name.name);
            if let Some(args) = &r.args {
                s.push('(');
                s.push_str(&args.iter().map(text).collect::<Vec<_>>().join(", "));
                s.push(')');
            }
            s
        }
        ExprKind::Timepoint(t) => match t {
            anml_parser::ast::Timepoint::Start => "start".into(),
            anml_parser::ast::Timepoint::End => "end".into(),
            anml_parser::ast::Timepoint::StartOf(l) => format!("start({})", l.name),
            anml_parser::ast::Timepoint::EndOf(l) => format!("end({})", l.name),
        },
        ExprKind::Duration => "duration".into(),
        ExprKind::Unary { op, operand } => match op {
            UnaryOp::Not => format!("not {}", text(operand)),
            UnaryOp::Neg => format!("-{}", text(operand)),
        },
        ExprKind::Binary { op, lhs, rhs } => {
            format!("{} {} {}", text(lhs), op.token(), text(rhs))
        }
        ExprKind::Quantified { .. } => "quantified expression".into(),
    }
}

impl<'a> Lowerer<'a> {
    /// The name of a value type, as a modeller wrote it.
    pub(super) fn type_name(&self, t: &ValueType) -> String {
        match t {
            ValueType::Object(ty) => self.model.type_(*ty).name.clone(),
            ValueType::Boolean => "boolean".into(),
            ValueType::Integer { .. } => "integer".into(),
            ValueType::Real { .. } => "float".into(),
        }
    }

    /// The type of a term of `body`.
    pub(super) fn term_type(&self, body: &Body, t: Term) -> ValueType {
        match t {
            Term::Var(v) => body.chronicle.variable(v).value_type.clone(),
            Term::Value(Value::Object(o)) => ValueType::Object(self.model.object(o).type_id),
            Term::Value(Value::Bool(_)) => ValueType::Boolean,
            Term::Value(Value::Int(_)) => ValueType::INTEGER,
        }
    }

    /// The type of the values an expression denotes.
    pub(super) fn resolved_type(&self, body: &Body, r: &Resolved) -> ValueType {
        match r {
            Resolved::Term(t) => self.term_type(body, *t),
            Resolved::Fluent(sv) => self
                .model
                .state_variable(sv.state_variable)
                .value_type
                .clone(),
            Resolved::Constant(c, _) => self.model.constant(*c).value_type.clone(),
        }
    }

    /// Checks that `term` (written at `span`) has type `expected`. A variable
    /// of a wider type that shares instances with `expected` is restricted to
    /// them by a membership constraint.
    pub(super) fn check_fits(
        &mut self,
        body: &mut Body,
        term: Term,
        expected: &ValueType,
        span: Span,
        declared: impl FnOnce(&Self) -> Option<(Span, String)>,
    ) -> bool {
        let actual = self.term_type(body, term);
        let ok = match (&actual, expected) {
            (ValueType::Object(a), ValueType::Object(b)) => {
                if self.model.is_subtype(*a, *b) {
                    true
                } else if let Term::Var(_) = term {
                    let allowed: Vec<Value> = self
                        .model
                        .instances_of(*a)
                        .into_iter()
                        .filter(|&o| self.model.is_subtype(self.model.object(o).type_id, *b))
                        .map(Value::Object)
                        .collect();
                    let related = self.model.is_subtype(*b, *a) || !allowed.is_empty();
                    if related {
                        body.chronicle.constraints.push(Constraint::InSet {
                            term,
                            values: allowed,
                        });
                    }
                    related
                } else {
                    false
                }
            }
            (ValueType::Boolean, ValueType::Boolean) => true,
            (ValueType::Integer { .. }, ValueType::Integer { .. } | ValueType::Real { .. }) => {
                match term {
                    Term::Value(v) => self.model.has_type(v, expected),
                    Term::Var(_) => true,
                }
            }
            _ => false,
        };
        if !ok {
            let found = match term {
                Term::Value(Value::Int(i)) if matches!(actual, ValueType::Integer { .. }) => {
                    if matches!(expected, ValueType::Integer { .. }) {
                        format!("{i}, outside the range")
                    } else {
                        "integer".into()
                    }
                }
                _ => format!("`{}`", self.type_name(&actual)),
            };
            let mut d = anml_parser::Diagnostic::error(format!(
                "mismatched types: expected `{}`, found {found}",
                self.type_name(expected)
            ))
            .with_code("type")
            .with_primary(span, format!("this is {}", self.describe(body, term)));
            if let Some((s, l)) = declared(self) {
                d = d.with_secondary(s, l);
            }
            self.push(d);
        }
        ok
    }

    fn describe(&self, body: &Body, term: Term) -> String {
        match term {
            Term::Var(v) => {
                let var = body.chronicle.variable(v);
                format!(
                    "`{}` of type `{}`",
                    var.name,
                    self.type_name(&var.value_type)
                )
            }
            Term::Value(Value::Object(o)) => {
                let obj = self.model.object(o);
                format!(
                    "`{}` of type `{}`",
                    obj.name,
                    self.model.type_(obj.type_id).name
                )
            }
            Term::Value(Value::Bool(b)) => format!("the boolean `{b}`"),
            Term::Value(Value::Int(i)) => format!("the integer `{i}`"),
        }
    }

    /// The term an expression denotes; a constant applied to terms becomes its
    /// value (or a variable constrained by the table), a fluent a variable
    /// holding its value over the condition being lowered.
    pub(super) fn term(&mut self, body: &mut Body, e: &Expr) -> Option<Term> {
        let r = self.resolve(body, e)?;
        self.as_term(body, r, e)
    }

    pub(super) fn as_term(&mut self, body: &mut Body, r: Resolved, e: &Expr) -> Option<Term> {
        match r {
            Resolved::Term(t) => Some(t),
            Resolved::Constant(c, args) => Some(self.constant_term(body, c, args, e)),
            Resolved::Fluent(sv) => {
                let Some((start, end)) = body.reading else {
                    self.unsupported(e.span, "reading a fluent's value outside a condition");
                    return None;
                };
                let vt = self
                    .model
                    .state_variable(sv.state_variable)
                    .value_type
                    .clone();
                let v = body
                    .chronicle
                    .add_variable(&text(e), vt, VariableKind::Local);
                body.chronicle
                    .assertions
                    .push(TemporalAssertion::persistence(start, end, sv, Term::Var(v)));
                Some(Term::Var(v))
            }
        }
    }

    /// The value of `c(args)`: evaluated when the arguments are ground, else
    /// a fresh variable (named as `written`) constrained by the table.
    pub(super) fn constant_term(
        &mut self,
        body: &mut Body,
        c: ConstantId,
        args: Vec<Term>,
        written: &Expr,
    ) -> Term {
        let constant = self.model.constant(c);
        let ground: Option<Vec<Value>> = args
            .iter()
            .map(|a| match a {
                Term::Value(v) => Some(*v),
                Term::Var(_) => None,
            })
            .collect();
        if let Some(values) = &ground {
            if let Some(v) = constant.value(values) {
                return Term::Value(v);
            }
            if constant.value_type == ValueType::Boolean {
                return Term::bool(false);
            }
        }
        if let Some(&v) = body.constant_values.get(&(c, args.clone())) {
            return Term::Var(v);
        }
        let value_type = match &constant.value_type {
            ValueType::Integer { min, max } => {
                let ints = constant.rows().iter().filter_map(|r| match r.value {
                    Value::Int(i) => Some(i),
                    _ => None,
                });
                let (lo, hi) =
                    ints.fold((None, None), |(lo, hi): (Option<i64>, Option<i64>), i| {
                        (
                            Some(lo.map_or(i, |l| l.min(i))),
                            Some(hi.map_or(i, |h| h.max(i))),
                        )
                    });
                ValueType::Integer {
                    min: lo.or(*min),
                    max: hi.or(*max),
                }
            }
            t => t.clone(),
        };
        if value_type == ValueType::Boolean {
            self.negated_relations.insert(c);
        }
        let v = body
            .chronicle
            .add_variable(&text(written), value_type, VariableKind::Local);
        body.constant_values.insert((c, args.clone()), v);
        body.chronicle.constraints.push(Constraint::Table {
            constant: c,
            args,
            value: Term::Var(v),
        });
        Term::Var(v)
    }

    /// `c(args) = value` as a table constraint (checked now when ground).
    pub(super) fn table(&mut self, body: &mut Body, c: ConstantId, args: Vec<Term>, value: Term) {
        if value != Term::bool(true) && self.model.constant(c).value_type == ValueType::Boolean {
            self.negated_relations.insert(c);
        }
        body.chronicle.constraints.push(Constraint::Table {
            constant: c,
            args,
            value,
        });
    }

    /// Resolves an expression that denotes a value or a function application.
    pub(super) fn resolve(&mut self, body: &mut Body, e: &Expr) -> Option<Resolved> {
        match &e.kind {
            ExprKind::Integer(i) => Some(Resolved::Term(Term::int(*i))),
            ExprKind::Bool(b) => Some(Resolved::Term(Term::bool(*b))),
            ExprKind::Unary {
                op: UnaryOp::Neg,
                operand,
            } if matches!(operand.kind, ExprKind::Integer(_)) => {
                let ExprKind::Integer(i) = operand.kind else {
                    return None;
                };
                Some(Resolved::Term(Term::int(-i)))
            }
            ExprKind::Ref(r) => self.resolve_ref(body, r, e.span),
            ExprKind::Decimal(_) => {
                self.unsupported(e.span, "real numbers");
                None
            }
            ExprKind::Timepoint(_) | ExprKind::Duration => {
                self.error(
                    e.span,
                    "a timepoint is not a value",
                    "timepoints appear in temporal annotations and constraints only",
                );
                None
            }
            ExprKind::Infinity => {
                self.error(
                    e.span,
                    "`infinity` is not a value",
                    "allowed in ranges only",
                );
                None
            }
            ExprKind::Binary { op, .. } if op.is_comparison() || *op == BinaryOp::And => {
                self.error(e.span, "expected a value, found a condition", "a condition");
                None
            }
            ExprKind::Binary { op, .. } => {
                self.unsupported(e.span, &format!("arithmetic (`{}`) on values", op.token()));
                None
            }
            ExprKind::Unary { .. } | ExprKind::Quantified { .. } => {
                self.error(e.span, "expected a value, found a condition", "a condition");
                None
            }
        }
    }

    /// Whether a bare name is bound in `body` (so `Name.f(x)` does not read
    /// `Name` as a type).
    fn is_bound(&self, body: &Body, name: &str) -> bool {
        body.bindings.contains_key(name)
            || body.vars.contains_key(name)
            || self.object(name).is_some()
    }

    fn resolve_ref(&mut self, body: &mut Body, r: &Ref, span: Span) -> Option<Resolved> {
        let name = &r.name.name;
        // The symbol, and the owner of a field read `owner.field(args)`.
        let (symbol, owner) = match &r.receiver {
            Some(rec) => {
                // `Type.field(self, args)`
                if let ExprKind::Ref(Ref {
                    receiver: None,
                    name: type_name,
                    args: None,
                }) = &rec.kind
                    && !self.is_bound(body, &type_name.name)
                    && let Some(ty) = self.model.type_by_name(&type_name.name)
                {
                    let Some(symbol) = self.model.field(ty, name) else {
                        self.no_field(r, &type_name.name, ty);
                        return None;
                    };
                    (symbol, None)
                } else {
                    let owner = self.term(body, rec)?;
                    let owner_type = self.term_type(body, owner);
                    let ValueType::Object(ty) = owner_type else {
                        self.error(
                            rec.span,
                            format!(
                                "`{}` has no fields: it is of type `{}`",
                                text(rec),
                                self.type_name(&owner_type)
                            ),
                            "not an object",
                        );
                        return None;
                    };
                    let Some(symbol) = self.model.field(ty, name) else {
                        let tn = self.model.type_(ty).name.clone();
                        self.no_field(r, &tn, ty);
                        return None;
                    };
                    (symbol, Some((owner, rec.span)))
                }
            }
            None if r.args.is_none() => {
                if let Some(&t) = body.bindings.get(name) {
                    return Some(Resolved::Term(t));
                }
                if let Some(&v) = body.vars.get(name) {
                    return Some(Resolved::Term(Term::Var(v)));
                }
                if let Some(o) = self.object(name) {
                    return Some(Resolved::Term(Term::object(o)));
                }
                if let Some(decl) = self.problem_variables.get(name) {
                    let decl_span = decl.name.span;
                    self.push(
                        anml_parser::Diagnostic::error(format!(
                            "`{name}` is a variable of the problem: an action cannot use it"
                        ))
                        .with_code("undeclared")
                        .with_primary(r.name.span, "not in scope here")
                        .with_secondary(decl_span, "declared at top level here"),
                    );
                    return None;
                }
                match self.model.function_by_name(name) {
                    Some(s) => (s, None),
                    None => {
                        self.undeclared_name(body, r);
                        return None;
                    }
                }
            }
            None => match self.model.function_by_name(name) {
                Some(s) => (s, None),
                None => {
                    self.undeclared_name(body, r);
                    return None;
                }
            },
        };
        let written = r.args.as_deref().unwrap_or(&[]);
        let mut args = Vec::with_capacity(usize::from(owner.is_some()) + written.len());
        args.extend(owner.map(|(t, _)| t));
        for a in written {
            args.push(self.term(body, a)?);
        }
        // Where the argument at position `i` is written.
        let arg_span = |i: usize| match owner {
            Some((_, s)) if i == 0 => s,
            Some(_) => written[i - 1].span,
            None => written[i].span,
        };
        let arity = match symbol {
            Symbol::StateVariable(s) => self.model.state_variable(s).parameters.len(),
            Symbol::Constant(c) => self.model.constant(c).parameters.len(),
        };
        let name_of = |this: &Self| match symbol {
            Symbol::StateVariable(s) => this.model.state_variable(s).name.clone(),
            Symbol::Constant(c) => this.model.constant(c).name.clone(),
        };
        let decl_span = |this: &Self| this.symbol_decls.get(&symbol).map(|d| d.name.span);
        if args.len() != arity {
            let owned = usize::from(r.receiver.is_some());
            let expected = arity.saturating_sub(owned);
            let found = args.len().saturating_sub(owned);
            let mut d = anml_parser::Diagnostic::error(format!(
                "`{}` takes {expected} argument{}, but {found} {} given",
                name_of(self),
                if expected == 1 { "" } else { "s" },
                if found == 1 { "was" } else { "were" }
            ))
            .with_code("arity")
            .with_primary(span, format!("expected {expected}"));
            if let Some(s) = decl_span(self) {
                d = d.with_secondary(s, "declared here");
            }
            self.push(d);
            return None;
        }
        let mut ok = true;
        for (i, &t) in args.iter().enumerate() {
            let expected = match symbol {
                Symbol::StateVariable(sv) => self.model.state_variable(sv).parameters[i]
                    .value_type
                    .clone(),
                Symbol::Constant(c) => self.model.constant(c).parameters[i].value_type.clone(),
            };
            let declared = |this: &Self| {
                let p = match symbol {
                    Symbol::StateVariable(sv) => &this.model.state_variable(sv).parameters[i],
                    Symbol::Constant(c) => &this.model.constant(c).parameters[i],
                };
                decl_span(this).map(|d| {
                    (
                        d,
                        format!(
                            "parameter `{}` of `{}` is a `{}`",
                            p.name,
                            name_of(this),
                            this.type_name(&p.value_type)
                        ),
                    )
                })
            };
            ok &= self.check_fits(body, t, &expected, arg_span(i), declared);
        }
        if !ok {
            return None;
        }
        Some(match symbol {
            Symbol::StateVariable(s) => Resolved::Fluent(StateVarTerm::new(s, args)),
            Symbol::Constant(c) => Resolved::Constant(c, args),
        })
    }

    fn no_field(&mut self, r: &Ref, type_name: &str, ty: crate::id::TypeId) {
        let owners: Vec<String> = self
            .model
            .types()
            .iter()
            .filter(|t| t.fields.iter().any(|f| f.name == r.name.name))
            .map(|t| format!("`{}`", t.name))
            .collect();
        let mut d = anml_parser::Diagnostic::error(format!(
            "type `{type_name}` has no field `{}`",
            r.name.name
        ))
        .with_code("undeclared")
        .with_primary(r.name.span, "unknown field");
        if let Some(decl) = self.type_decls.get(type_name) {
            d = d.with_secondary(decl.name.span, format!("`{type_name}` is declared here"));
        }
        if !owners.is_empty() {
            d = d.with_hint(format!(
                "`{}` is a field of {}",
                r.name.name,
                owners.join(", ")
            ));
        }
        let _ = ty;
        self.push(d);
    }

    fn undeclared_name(&mut self, body: &Body, r: &Ref) {
        let name = &r.name.name;
        let mut d = if r.args.is_some() {
            anml_parser::Diagnostic::error(format!("cannot find function `{name}`"))
                .with_primary(r.name.span, "not declared")
        } else {
            anml_parser::Diagnostic::error(format!("cannot find `{name}` in this scope"))
                .with_primary(r.name.span, "not declared")
        };
        if self.model.task_by_name(name).is_some() {
            d = d.with_hint(format!(
                "`{name}` is an action: it cannot be used as a value"
            ));
        } else if self.model.type_by_name(name).is_some() {
            d = d.with_hint(format!("`{name}` is a type, not a value"));
        } else if body.kind != BodyKind::Problem && self.problem_variables.contains_key(name) {
            d = d.with_hint("problem variables are not visible in actions");
        } else if let Some(c) = if r.args.is_some() {
            super::closest(
                name,
                self.symbol_decls.values().map(|f| f.name.name.as_str()),
            )
        } else {
            super::closest(
                name,
                body.vars
                    .keys()
                    .chain(body.bindings.keys())
                    .chain(self.objects.keys())
                    .map(String::as_str)
                    .chain(self.symbol_decls.values().map(|f| f.name.name.as_str())),
            )
        } {
            d = d.with_hint(format!("a similar name exists: `{c}`"));
        }
        self.push(d.with_code("undeclared"));
    }

    /// The interval over which fluents read by a condition are evaluated.
    pub(super) fn with_reading<T>(
        &mut self,
        body: &mut Body,
        reading: Option<(Time, Time)>,
        f: impl FnOnce(&mut Self, &mut Body) -> T,
    ) -> T {
        let saved = std::mem::replace(&mut body.reading, reading);
        let r = f(self, body);
        body.reading = saved;
        r
    }
}
