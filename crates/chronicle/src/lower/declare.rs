//! Declarations: types, fields and functions, instances, tasks, constant
//! definitions, closed-world completion of rigid relations.

use anml_parser::ast::{
    self, AssertionKind, ExprKind, FunctionKind, Item, SpanMut, StatementKind, TypeRefKind,
};
use anml_parser::{Diagnostic, Span};

use super::Lowerer;
use crate::assertion::{StateVarTerm, TemporalAssertion, Time};
use crate::hash::{FastMap, FastSet};
use crate::id::{ConstantId, TypeId};
use crate::model::{ModelError, Parameter, Symbol, ValueType};
use crate::term::{Term, Value};

impl<'a> Lowerer<'a> {
    /// Declares every type, parents first, wherever the parent is declared.
    pub(super) fn declare_types(&mut self) {
        let decls: Vec<&'a ast::TypeDecl> = self
            .items()
            .filter_map(|i| match i {
                Item::Type(t) => Some(t),
                _ => None,
            })
            .collect();
        let mut order = Vec::new();
        for d in &decls {
            match self.type_decls.get(&d.name.name) {
                Some(first) => {
                    let identical = first.without_spans() == d.without_spans();
                    self.redeclared("type", &d.name, first.name.span, identical);
                }
                None => {
                    self.type_decls.insert(d.name.name.clone(), d);
                    order.push(*d);
                }
            }
        }
        let mut visiting = Vec::new();
        for d in order {
            self.declare_type(d, &mut visiting);
        }
    }

    fn declare_type(&mut self, d: &'a ast::TypeDecl, visiting: &mut Vec<String>) -> Option<TypeId> {
        if let Some(t) = self.model.type_by_name(&d.name.name) {
            return Some(t);
        }
        if visiting.contains(&d.name.name) {
            self.error(
                d.name.span,
                format!("type `{}` inherits from itself", d.name.name),
                "this type is its own ancestor",
            );
            return None;
        }
        let parent = match &d.parent {
            None => None,
            Some(p) => match self.type_decls.get(&p.name).copied() {
                Some(pd) => {
                    visiting.push(d.name.name.clone());
                    let t = self.declare_type(pd, visiting);
                    visiting.pop();
                    Some(t?)
                }
                None => {
                    self.undeclared_type(p);
                    None
                }
            },
        };
        match self.model.add_type(&d.name.name, parent) {
            Ok(t) => Some(t),
            Err(e) => {
                self.error(d.name.span, e.to_string(), "");
                None
            }
        }
    }

    pub(super) fn undeclared_type(&mut self, name: &ast::Ident) {
        let mut d = Diagnostic::error(format!("cannot find type `{}`", name.name))
            .with_code("undeclared")
            .with_primary(name.span, "not declared");
        if let Some(c) = super::closest(&name.name, self.type_decls.keys().map(String::as_str)) {
            d = d.with_hint(format!("a type with a similar name exists: `{c}`"));
        }
        self.push(d);
    }

    /// "`kind` `name` is declared twice": an error, or a warning when the
    /// second declaration is the same as the first.
    pub(super) fn redeclared(
        &mut self,
        kind: &str,
        name: &ast::Ident,
        first: Span,
        identical: bool,
    ) {
        let d = if identical {
            Diagnostic::warning(format!(
                "{kind} `{}` is declared twice, identically",
                name.name
            ))
            .with_primary(name.span, "this declaration repeats the first one")
            .with_hint("remove one of them")
        } else {
            Diagnostic::error(format!("{kind} `{}` is declared twice", name.name))
                .with_primary(name.span, "redeclared here")
        };
        self.push(
            d.with_code("redeclared")
                .with_secondary(first, "first declared here"),
        );
    }

    /// The value type a type reference denotes.
    pub(super) fn value_type(&mut self, t: &ast::TypeRef) -> Option<ValueType> {
        Some(match &t.kind {
            TypeRefKind::Boolean => ValueType::Boolean,
            TypeRefKind::Integer(range) => {
                let (min, max) = match range {
                    None => (None, None),
                    Some(r) => (self.int_bound(&r.lower)?, self.int_bound(&r.upper)?),
                };
                ValueType::Integer { min, max }
            }
            TypeRefKind::Float(range) => {
                let (min, max) = match range {
                    None => (None, None),
                    Some(r) => (self.real_bound(&r.lower)?, self.real_bound(&r.upper)?),
                };
                ValueType::Real { min, max }
            }
            TypeRefKind::Named(name) => match self.model.type_by_name(&name.name) {
                Some(t) => ValueType::Object(t),
                None => {
                    if !self.type_decls.contains_key(&name.name) {
                        self.undeclared_type(name);
                    }
                    return None;
                }
            },
            TypeRefKind::Union(names) => {
                let mut members = Vec::new();
                for n in names {
                    match self.model.type_by_name(&n.name) {
                        Some(t) => members.push(t),
                        None => {
                            if !self.type_decls.contains_key(&n.name) {
                                self.undeclared_type(n);
                            }
                            return None;
                        }
                    }
                }
                ValueType::Object(self.model.union_type(&members))
            }
        })
    }

    /// A bound of an integer range: `None` for infinity.
    fn int_bound(&mut self, e: &ast::Expr) -> Option<Option<i64>> {
        match &e.kind {
            ExprKind::Integer(i) => Some(Some(*i)),
            ExprKind::Infinity => Some(None),
            ExprKind::Unary {
                op: ast::UnaryOp::Neg,
                operand,
            } => match &operand.kind {
                ExprKind::Integer(i) => Some(Some(-*i)),
                ExprKind::Infinity => Some(None),
                _ => self.bad_bound(e),
            },
            _ => self.bad_bound(e),
        }
    }

    fn real_bound(&mut self, e: &ast::Expr) -> Option<Option<f64>> {
        let (neg, inner) = match &e.kind {
            ExprKind::Unary {
                op: ast::UnaryOp::Neg,
                operand,
            } => (true, &**operand),
            _ => (false, e),
        };
        let x = match &inner.kind {
            ExprKind::Integer(i) => *i as f64,
            ExprKind::Decimal(d) => match d.parse::<f64>() {
                Ok(x) => x,
                Err(_) => return self.bad_bound(e),
            },
            ExprKind::Infinity => return Some(None),
            _ => return self.bad_bound(e),
        };
        Some(Some(if neg { -x } else { x }))
    }

    fn bad_bound<T>(&mut self, e: &ast::Expr) -> Option<T> {
        self.error(
            e.span,
            "a range bound must be a number or `infinity`",
            "not a number",
        );
        None
    }

    /// Typed parameters. Two parameters of one name are an error in an
    /// action (its body could not tell them apart) and a warning in a
    /// function declaration (the names are never used).
    fn params(&mut self, params: &[ast::Param], of_action: bool) -> Option<Vec<Parameter>> {
        let mut out = Vec::new();
        let mut seen: FastMap<&str, Span> = FastMap::default();
        let mut ok = true;
        for p in params {
            if let Some(&first) = seen.get(p.name.name.as_str()) {
                if of_action {
                    self.redeclared("parameter", &p.name, first, false);
                    ok = false;
                } else {
                    self.push(
                        Diagnostic::warning(format!(
                            "parameter `{}` is declared twice",
                            p.name.name
                        ))
                        .with_code("redeclared")
                        .with_primary(p.name.span, "same name as an earlier parameter")
                        .with_secondary(first, "first declared here"),
                    );
                }
            }
            seen.insert(&p.name.name, p.name.span);
            match self.value_type(&p.ty) {
                Some(t) => out.push(Parameter::new(p.name.name.clone(), t)),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// Declares the `with` fields (parents' before children's) and the
    /// top-level functions.
    pub(super) fn declare_functions(&mut self) {
        let mut typed: Vec<(TypeId, &'a ast::TypeDecl)> = self
            .type_decls
            .values()
            .filter_map(|d| self.model.type_by_name(&d.name.name).map(|t| (t, *d)))
            .collect();
        typed.sort_by_key(|(t, _)| *t);
        for (owner, d) in typed {
            for f in &d.fields {
                self.declare_function(f, Some(owner));
            }
        }
        let tops: Vec<&'a ast::FunctionDecl> = self
            .items()
            .filter_map(|i| match i {
                Item::Function(f) => Some(f),
                _ => None,
            })
            .collect();
        for f in tops {
            if f.kind == FunctionKind::Constant
                && f.params.as_ref().is_none_or(|p| p.is_empty())
                && f.default.is_none()
                && !self.is_defined_at_top_level(&f.name.name)
            {
                if let Some(first) = self.problem_variables.get(&f.name.name) {
                    let identical = first.without_spans() == f.without_spans();
                    self.redeclared("variable", &f.name, first.name.span, identical);
                } else if let Some(sym) = self.model.function_by_name(&f.name.name) {
                    let first = self.symbol_decls[&sym].name.span;
                    self.redeclared("function", &f.name, first, false);
                } else if self.value_type(&f.ty).is_some() {
                    self.problem_variables.insert(f.name.name.clone(), f);
                }
                continue;
            }
            if self.problem_variables.contains_key(&f.name.name) {
                let first = self.problem_variables[&f.name.name].name.span;
                self.redeclared("function", &f.name, first, false);
                continue;
            }
            self.declare_function(f, None);
        }
    }

    /// Whether some top-level statement (maybe inside a `forall`) is `name := v;`.
    fn is_defined_at_top_level(&self, name: &str) -> bool {
        fn defines(s: &ast::Statement, name: &str) -> bool {
            match &s.kind {
                StatementKind::Assertion(a) => match &a.kind {
                    AssertionKind::Assign { lhs, .. } => matches!(
                        &lhs.kind,
                        ExprKind::Ref(r) if r.receiver.is_none() && r.name.name == name
                            && r.args.as_ref().is_none_or(|a| a.is_empty())
                    ),
                    _ => false,
                },
                StatementKind::Block(b) => b.body.iter().any(|s| defines(s, name)),
                StatementKind::Forall(f) => f.body.iter().any(|s| defines(s, name)),
                _ => false,
            }
        }
        self.items().any(|i| match i {
            Item::Statement(s) => defines(s, name),
            _ => false,
        })
    }

    fn declare_function(&mut self, f: &'a ast::FunctionDecl, owner: Option<TypeId>) {
        if let FunctionKind::Resource(kind) = f.kind {
            self.unsupported(f.span, &format!("`{}` resources", kind.keyword()));
            return;
        }
        // Identical top-level redeclaration: a warning; anything else clashing: an error.
        if owner.is_none()
            && let Some(sym) = self.model.function_by_name(&f.name.name)
        {
            let first = self.symbol_decls[&sym];
            let identical = first.without_spans() == f.without_spans();
            self.redeclared("function", &f.name, first.name.span, identical);
            return;
        }
        let Some(value_type) = self.value_type(&f.ty) else {
            return;
        };
        let Some(params) = self.params(f.params.as_deref().unwrap_or(&[]), false) else {
            return;
        };
        let declared_range = match value_type {
            ValueType::Integer { min, max } if f.kind == FunctionKind::Constant => {
                (min.is_some() || max.is_some()).then_some((min, max))
            }
            _ => None,
        };
        let value_type = if declared_range.is_some() {
            ValueType::INTEGER
        } else {
            value_type
        };
        let result = if f.kind == FunctionKind::Constant {
            self.model
                .add_constant(&f.name.name, owner, params, value_type)
                .map(Symbol::Constant)
        } else {
            self.model
                .add_state_variable(&f.name.name, owner, params, value_type)
                .map(Symbol::StateVariable)
        };
        match result {
            Ok(sym) => {
                self.symbol_decls.insert(sym, f);
                if let (Symbol::Constant(c), Some(range)) = (sym, declared_range) {
                    self.constant_ranges.insert(c, range);
                }
                if let Some(default) = &f.default {
                    self.defaults.push((sym, default));
                }
            }
            Err(ModelError::RedeclaredField { existing, .. }) => {
                let first = self.symbol_decls[&existing];
                let identical = first.without_spans() == f.without_spans();
                self.redeclared("field", &f.name, first.name.span, identical);
            }
            Err(e) => self.error(f.name.span, e.to_string(), ""),
        }
    }

    pub(super) fn declare_instances(&mut self) {
        let decls: Vec<&'a ast::InstanceDecl> = self
            .items()
            .filter_map(|i| match i {
                Item::Instance(d) => Some(d),
                _ => None,
            })
            .collect();
        for d in decls {
            let ty = match &d.ty.kind {
                TypeRefKind::Named(n) => match self.model.type_by_name(&n.name) {
                    Some(t) => t,
                    None => {
                        if !self.type_decls.contains_key(&n.name) {
                            self.undeclared_type(n);
                        }
                        continue;
                    }
                },
                _ => {
                    self.error(
                        d.ty.span,
                        "instances must be of a declared type",
                        "not a declared type",
                    );
                    continue;
                }
            };
            for name in &d.names {
                if let Some(&(o, first)) = self.objects.get(&name.name) {
                    let identical = self.model.object(o).type_id == ty;
                    self.redeclared("instance", name, first, identical);
                    continue;
                }
                match self.model.add_object(&name.name, ty) {
                    Ok(o) => {
                        self.objects.insert(name.name.clone(), (o, name.span));
                    }
                    Err(e) => self.error(name.span, e.to_string(), ""),
                }
            }
        }
    }

    /// Every action declares the task of its name.
    pub(super) fn declare_tasks(&mut self) {
        let decls: Vec<&'a ast::ActionDecl> = self
            .items()
            .filter_map(|i| match i {
                Item::Action(a) => Some(a),
                _ => None,
            })
            .collect();
        for a in decls {
            if let Some(first) = self.action_decls.get(&a.name.name) {
                let identical = first.without_spans() == a.without_spans();
                let first = first.name.span;
                self.redeclared("action", &a.name, first, identical);
                continue;
            }
            let Some(params) = self.params(&a.params, true) else {
                continue;
            };
            match self.model.add_task(&a.name.name, params) {
                Ok(task) => {
                    self.action_decls.insert(a.name.name.clone(), a);
                    self.declared_actions.push((a, task));
                }
                Err(e) => self.error(a.name.span, e.to_string(), ""),
            }
        }
    }

    /// Applies UP's default values (see the module doc): those of constants
    /// (before any body reads the tables), or those of fluents (once φ0 is
    /// lowered).
    pub(super) fn apply_defaults(&mut self, constants: bool) {
        let (now, later): (Vec<_>, Vec<_>) = std::mem::take(&mut self.defaults)
            .into_iter()
            .partition(|(sym, _)| matches!(sym, Symbol::Constant(_)) == constants);
        self.defaults = later;
        for (sym, default) in now {
            let mut scratch = super::Body::new(super::BodyKind::Problem);
            let Some(value) = self.term(&mut scratch, default) else {
                continue;
            };
            let Term::Value(value) = value else {
                self.error(default.span, "a default value must be ground", "not ground");
                continue;
            };
            let (parameters, vt) = match sym {
                Symbol::StateVariable(s) => {
                    let s = self.model.state_variable(s);
                    (s.parameters.clone(), s.value_type.clone())
                }
                Symbol::Constant(c) => {
                    let c = self.model.constant(c);
                    (c.parameters.clone(), c.value_type.clone())
                }
            };
            if !self.check_fits(&mut scratch, Term::Value(value), &vt, default.span, |_| {
                None
            }) {
                continue;
            }
            let Some(tuples) = self.ground_tuples(&parameters, default.span) else {
                continue;
            };
            match sym {
                Symbol::Constant(c) => {
                    for args in tuples {
                        if self.model.constant(c).value(&args).is_none() {
                            let _ = self.model.define_constant(c, args, value);
                        }
                    }
                }
                Symbol::StateVariable(s) => {
                    let problem = self.model.problem();
                    let t = Time::at(problem.start);
                    let assigned: FastSet<Vec<Term>> = problem
                        .supported
                        .iter()
                        .filter(|a| a.state_variable.state_variable == s && a.end == t)
                        .map(|a| a.state_variable.args.clone())
                        .collect();
                    let mut initial = Vec::new();
                    for args in tuples {
                        let args: Vec<Term> = args.into_iter().map(Term::Value).collect();
                        if !assigned.contains(&args) {
                            initial.push(TemporalAssertion::assignment(
                                t.plus(-1),
                                t,
                                StateVarTerm::new(s, args),
                                Term::Value(value),
                            ));
                        }
                    }
                    self.model.problem_mut().supported.extend(initial);
                }
            }
        }
    }

    /// Every tuple of values of `parameters` (at most 100000).
    fn ground_tuples(&mut self, parameters: &[Parameter], span: Span) -> Option<Vec<Vec<Value>>> {
        let mut tuples = vec![Vec::new()];
        for p in parameters {
            let Some(domain) = self.finite_domain(&p.value_type) else {
                self.unsupported(span, "default values over parameters with infinite types");
                return None;
            };
            let mut next = Vec::new();
            for t in &tuples {
                for v in &domain {
                    let mut t = t.clone();
                    t.push(*v);
                    next.push(t);
                }
            }
            tuples = next;
            if tuples.len() > 100_000 {
                self.unsupported(span, "default values over more than 100000 tuples");
                return None;
            }
        }
        Some(tuples)
    }

    /// Closed world for rigid relations read as false: completes their tables.
    pub(super) fn complete_relations(&mut self) {
        let mut relations: Vec<ConstantId> = self.negated_relations.iter().copied().collect();
        relations.sort();
        for c in relations {
            let constant = self.model.constant(c);
            if constant.value_type != ValueType::Boolean {
                continue;
            }
            let mut domains = Vec::new();
            for p in &constant.parameters {
                match self.finite_domain(&p.value_type) {
                    Some(d) => domains.push(d),
                    None => {
                        self.error(
                            self.symbol_decls[&Symbol::Constant(c)].name.span,
                            format!(
                                "the relation `{}` is read as false, but its parameter `{}` has no finite domain",
                                constant.name, p.name
                            ),
                            "closed world needs finite parameter types",
                        );
                        return;
                    }
                }
            }
            let size = domains
                .iter()
                .map(Vec::len)
                .try_fold(1usize, |acc, n| acc.checked_mul(n));
            if size.is_none_or(|s| s > 100_000) {
                let span = self.symbol_decls[&Symbol::Constant(c)].name.span;
                self.unsupported(
                    span,
                    "a relation read as false over more than 100000 tuples",
                );
                continue;
            }
            for args in super::cartesian(&domains) {
                if self.model.constant(c).value(&args).is_none() {
                    // The arguments come from the parameter domains: always well typed.
                    let _ = self.model.define_constant(c, args, Value::Bool(false));
                }
            }
        }
    }
}
