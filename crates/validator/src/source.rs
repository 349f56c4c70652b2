//! Where the templates of a model are written, so that a failure can point
//! at its source: the chronicle model keeps no spans, so they are found
//! again in the syntax tree.
//!
//! An action template points at its name, a method at its `:decomposition`,
//! a duration at its `duration` statement. An assertion, task or rigid
//! relation constraint of a template points at the statement it comes from:
//! the statements of the body that assert something about the same function
//! with the same kind (condition, transition, assignment), or name the same
//! task, are matched to the chronicle's elements of that kind in order, when
//! there are as many of each (a `forall` or a fresh variable can break the
//! count; then only a single such statement is matched, else the template's
//! head).

use std::collections::HashMap;

use anml_parser::Span;
use anml_parser::ast::{
    ActionItem, AssertionKind as AstAssertion, Document, Expr, ExprKind, Item, MethodItem,
    Statement, StatementKind, TaskGroup, UnaryOp,
};
use chronicle::{AssertionKind, Chronicle, Constraint, Model, TemporalAssertion};

use crate::ground::Template;

/// What a statement asserts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    /// `x == v`, `x != v`, `x in {..}`, `p(..)`: a persistence.
    Condition,
    /// `x == a :-> b`: a change with a prior value.
    Transition,
    /// `x := v`: a change from any value.
    Assignment,
}

/// The key matching a statement to chronicle elements.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Key {
    /// An assertion about the function of this name.
    Assertion(String, Class),
    /// A subtask of this name.
    Task(String),
    /// An unlabelled `f(args);`: a condition when `f` is a predicate, a
    /// subtask when it is an action (the syntax cannot tell).
    Call(String),
}

impl Key {
    fn matches_assertion(&self, name: &str, class: Class) -> bool {
        match self {
            Key::Assertion(n, c) => n == name && *c == class,
            Key::Call(n) => n == name && class == Class::Condition,
            Key::Task(_) => false,
        }
    }

    fn matches_task(&self, name: &str) -> bool {
        match self {
            Key::Task(n) | Key::Call(n) => n == name,
            Key::Assertion(..) => false,
        }
    }
}

/// The source of one template: its head and its statements in order.
#[derive(Clone, Debug, Default)]
struct Body {
    head: Option<Span>,
    duration: Option<Span>,
    statements: Vec<(Key, Span)>,
}

/// Spans of the templates and φ0 of one model, from its syntax trees.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    actions: HashMap<String, Body>,
    methods: HashMap<String, Body>,
    problem: Body,
}

impl SourceMap {
    /// The spans of the model written in `documents` (the documents it was
    /// lowered from, in the same order).
    pub fn new(documents: &[Document]) -> SourceMap {
        let mut map = SourceMap::default();
        for document in documents {
            for item in &document.items {
                match item {
                    Item::Action(a) => {
                        let mut body = Body {
                            head: Some(a.name.span),
                            ..Body::default()
                        };
                        let mut decompositions = Vec::new();
                        for item in &a.body {
                            match item {
                                ActionItem::Statement(s) => collect(&mut body.statements, s),
                                ActionItem::Duration(d) => body.duration = Some(d.span),
                                ActionItem::Decomposition(d) => decompositions.push(d),
                                ActionItem::Motivated(_) | ActionItem::Local(_) => {}
                            }
                        }
                        for (i, d) in decompositions.into_iter().enumerate() {
                            let keyword = ":decomposition".len();
                            let mut method = Body {
                                head: Some(Span::new(
                                    d.span.file,
                                    d.span.start as usize,
                                    (d.span.start as usize + keyword).min(d.span.end as usize),
                                )),
                                ..body.clone()
                            };
                            for item in &d.body {
                                if let MethodItem::Statement(s) = item {
                                    collect(&mut method.statements, s);
                                }
                            }
                            map.methods.insert(format!("{}.{i}", a.name.name), method);
                        }
                        map.actions.insert(a.name.name.clone(), body);
                    }
                    Item::Statement(s) => collect(&mut map.problem.statements, s),
                    Item::Type(_) | Item::Instance(_) | Item::Function(_) => {}
                }
            }
        }
        map
    }

    fn body(&self, model: &Model, template: Template) -> Option<&Body> {
        match template {
            Template::Problem => Some(&self.problem),
            Template::Action(a) => self.actions.get(&model.action(a).name),
            Template::Method(m) => self.methods.get(&model.method(m).name),
        }
    }

    /// The template's own place: an action's name, a method's `:decomposition`.
    pub(crate) fn template(&self, model: &Model, template: Template) -> Option<Span> {
        self.body(model, template)?.head
    }

    /// The `duration` statement of the template's action, else its head.
    pub(crate) fn duration(&self, model: &Model, template: Template) -> Option<Span> {
        let body = self.body(model, template)?;
        body.duration.or(body.head)
    }

    /// The statement of assertion `index` (in `all_assertions()` order) of
    /// the template's chronicle, else the template's head.
    pub(crate) fn assertion(
        &self,
        model: &Model,
        template: Template,
        chronicle: &Chronicle,
        index: usize,
    ) -> Option<Span> {
        let body = self.body(model, template)?;
        let all: Vec<&TemporalAssertion> = chronicle.all_assertions().collect();
        let key = |a: &TemporalAssertion| {
            let name = model
                .state_variable(a.state_variable.state_variable)
                .name
                .clone();
            let class = match a.kind {
                AssertionKind::Persistence { .. } => Class::Condition,
                AssertionKind::Change { from: Some(_), .. } => Class::Transition,
                AssertionKind::Change { from: None, .. } => Class::Assignment,
            };
            (name, class)
        };
        let (name, class) = key(all.get(index)?);
        let same: Vec<usize> = (0..all.len())
            .filter(|&j| key(all[j]) == (name.clone(), class))
            .collect();
        let ordinal = same.iter().position(|&j| j == index)?;
        let candidates: Vec<Span> = body
            .statements
            .iter()
            .filter(|(k, _)| k.matches_assertion(&name, class))
            .map(|(_, s)| *s)
            .collect();
        pick(&candidates, same.len(), ordinal).or(body.head)
    }

    /// The statement of constraint `index` of the template's chronicle when
    /// it is a rigid relation or constant function written as a statement
    /// (`road(x, y);`), else the template's head.
    pub(crate) fn constraint(
        &self,
        model: &Model,
        template: Template,
        chronicle: &Chronicle,
        index: usize,
    ) -> Option<Span> {
        let body = self.body(model, template)?;
        let constant_of = |c: &Constraint| match c {
            Constraint::Table { constant, .. } => Some(*constant),
            _ => None,
        };
        let Some(constant) = chronicle.constraints.get(index).and_then(constant_of) else {
            return body.head;
        };
        let same: Vec<usize> = (0..chronicle.constraints.len())
            .filter(|&j| constant_of(&chronicle.constraints[j]) == Some(constant))
            .collect();
        let ordinal = same.iter().position(|&j| j == index)?;
        let name = &model.constant(constant).name;
        let candidates: Vec<Span> = body
            .statements
            .iter()
            .filter(|(k, _)| k.matches_assertion(name, Class::Condition))
            .map(|(_, s)| *s)
            .collect();
        pick(&candidates, same.len(), ordinal).or(body.head)
    }

    /// The statement of task `index` of the template's chronicle, else the
    /// template's head.
    pub(crate) fn task(
        &self,
        model: &Model,
        template: Template,
        chronicle: &Chronicle,
        index: usize,
    ) -> Option<Span> {
        let body = self.body(model, template)?;
        let task = chronicle.tasks.get(index)?.task;
        let same: Vec<usize> = (0..chronicle.tasks.len())
            .filter(|&j| chronicle.tasks[j].task == task)
            .collect();
        let ordinal = same.iter().position(|&j| j == index)?;
        let name = &model.task(task).name;
        let candidates: Vec<Span> = body
            .statements
            .iter()
            .filter(|(k, _)| k.matches_task(name))
            .map(|(_, s)| *s)
            .collect();
        pick(&candidates, same.len(), ordinal).or(body.head)
    }
}

/// The `ordinal`-th of `count` elements among `candidates` statements: by
/// position when the counts agree, the only candidate when there is one.
fn pick(candidates: &[Span], count: usize, ordinal: usize) -> Option<Span> {
    if candidates.len() == count {
        candidates.get(ordinal).copied()
    } else if candidates.len() == 1 {
        Some(candidates[0])
    } else {
        None
    }
}

/// The name of the function (or task) an expression applies: `loc` in
/// `loc(r)`, `r.loc`, `not at(r, l)`.
fn head(e: &Expr) -> Option<&str> {
    match &e.kind {
        ExprKind::Ref(r) => Some(&r.name.name),
        ExprKind::Unary {
            op: UnaryOp::Not,
            operand,
        } => head(operand),
        _ => None,
    }
}

/// Appends the keys of statement `s` (and of the statements it contains).
fn collect(out: &mut Vec<(Key, Span)>, s: &Statement) {
    match &s.kind {
        StatementKind::Assertion(a) => {
            let key = match &a.kind {
                AstAssertion::Equality { lhs, .. }
                | AstAssertion::Inequality { lhs, .. }
                | AstAssertion::Membership { lhs, .. } => {
                    head(lhs).map(|n| Key::Assertion(n.to_string(), Class::Condition))
                }
                AstAssertion::Transition { lhs, .. } => {
                    head(lhs).map(|n| Key::Assertion(n.to_string(), Class::Transition))
                }
                AstAssertion::Assign { lhs, .. } => {
                    head(lhs).map(|n| Key::Assertion(n.to_string(), Class::Assignment))
                }
                AstAssertion::BoolTerm(e) => match &e.kind {
                    ExprKind::Ref(r) => Some(Key::Call(r.name.name.clone())),
                    _ => head(e).map(|n| Key::Assertion(n.to_string(), Class::Condition)),
                },
                AstAssertion::Change { .. } => None,
            };
            if let Some(key) = key {
                out.push((key, s.span));
            }
        }
        StatementKind::Subtask(t) => tasks(out, &t.task),
        StatementKind::Block(b) => b.body.iter().for_each(|s| collect(out, s)),
        StatementKind::Forall(f) => f.body.iter().for_each(|s| collect(out, s)),
        StatementKind::Goal(inner) => collect(out, inner),
        StatementKind::TemporalConstraint(_)
        | StatementKind::ContingentConstraint(_)
        | StatementKind::When(_)
        | StatementKind::Annotation(_) => {}
    }
}

fn tasks(out: &mut Vec<(Key, Span)>, group: &TaskGroup) {
    match group {
        TaskGroup::Task(t) => out.push((Key::Task(t.name.name.clone()), t.span)),
        TaskGroup::Ordered { members, .. } | TaskGroup::Unordered { members, .. } => {
            members.iter().for_each(|m| tasks(out, m))
        }
    }
}
