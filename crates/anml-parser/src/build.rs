//! From pest pairs to the AST.
//!
//! The grammar is deliberately loose where a check in Rust gives a better
//! message: names are plain identifiers there and classified here (`start`,
//! `true`, `duration` ...), keywords used as names are reported here, and
//! statements are read as `expression tail?` and sorted into kinds here.
//! Expressions arrive flat and get their precedence here, without recursion;
//! trees deeper than [`MAX_EXPR_DEPTH`] are refused, so that everything that
//! walks the AST recursively (printing, comparing, dropping) stays shallow.

use pest::iterators::{Pair, Pairs};

use crate::ast::*;
use crate::diagnostic::Diagnostic;
use crate::grammar::Rule;
use crate::span::{FileId, Span};

/// Deepest expression tree built (chains like `1 + 1 + ... + 1` count one
/// level per operator).
pub const MAX_EXPR_DEPTH: usize = 256;

pub(crate) struct Builder<'t> {
    file: FileId,
    /// The whole file.
    text: &'t [u8],
    /// Where the parsed slice starts in `text`.
    offset: usize,
    pub diagnostics: Vec<Diagnostic>,
}

/// A statement as read from `expression tail?`, before it gets its timing.
/// Short-lived (one per statement), so its size does not matter.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Body {
    Assertion(AssertionKind),
    Subtask(TaskGroup),
    Block(Vec<Statement>),
    Other(StatementKind),
}

impl<'t> Builder<'t> {
    /// A builder for pairs of `text` (comments blanked) parsed from `offset`.
    pub fn new(file: FileId, text: &'t str, offset: usize) -> Self {
        Builder {
            file,
            text: text.as_bytes(),
            offset,
            diagnostics: Vec::new(),
        }
    }

    // ------------------------------------------------------------ spans

    fn span(&self, pair: &Pair<'_, Rule>) -> Span {
        let s = pair.as_span();
        let start = self.offset + s.start();
        let end = self.trim_end(start, self.offset + s.end());
        Span::new(self.file, start, end)
    }

    /// Pairs end after the blanks (and blanked comments) that follow their
    /// last token; spans end at the token.
    fn trim_end(&self, start: usize, mut end: usize) -> usize {
        while end > start && self.text[end - 1].is_ascii_whitespace() {
            end -= 1;
        }
        end
    }

    fn error(&mut self, span: Span, message: impl Into<String>, label: impl Into<String>) {
        self.diagnostics.push(
            Diagnostic::error(message)
                .with_code("syntax")
                .with_primary(span, label),
        );
    }

    // ------------------------------------------------------------ names

    /// A declared or referenced name: keywords are refused.
    fn name(&mut self, pair: Pair<'_, Rule>) -> Ident {
        let span = self.span(&pair);
        let text = pair.as_str();
        if is_keyword(text) {
            self.diagnostics.push(keyword_as_name(text, span));
        }
        Ident::new(text, span)
    }

    // ------------------------------------------------------------ items

    /// Items of `file`.
    pub fn items(&mut self, file: Pair<'_, Rule>) -> Vec<Item> {
        let mut items = Vec::new();
        for pair in file.into_inner() {
            match pair.as_rule() {
                Rule::EOI => {}
                Rule::empty_stmt => self.empty_statement(&pair),
                Rule::type_decl => items.push(Item::Type(self.type_decl(pair))),
                Rule::instance_decl => items.push(Item::Instance(self.instance_decl(pair))),
                Rule::function_decl => items.push(Item::Function(self.function_decl(pair))),
                Rule::action_decl => items.push(Item::Action(self.action_decl(pair))),
                _ => items.push(Item::Statement(self.statement(pair))),
            }
        }
        items
    }

    fn empty_statement(&mut self, pair: &Pair<'_, Rule>) {
        let span = self.span(pair);
        self.diagnostics.push(
            Diagnostic::warning("unnecessary `;`")
                .with_code("empty-statement")
                .with_primary(span, "this `;` ends no statement")
                .with_hint("remove it"),
        );
    }

    fn type_decl(&mut self, pair: Pair<'_, Rule>) -> TypeDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.name(inner.next().expect("type name"));
        let mut parent = None;
        let mut fields = Vec::new();
        for p in inner {
            match p.as_rule() {
                Rule::ident => parent = Some(self.name(p)),
                Rule::type_fields => {
                    fields = p.into_inner().map(|f| self.function_decl(f)).collect();
                }
                _ => unreachable!("type_decl child {:?}", p.as_rule()),
            }
        }
        TypeDecl {
            span,
            name,
            parent,
            fields,
        }
    }

    fn instance_decl(&mut self, pair: Pair<'_, Rule>) -> InstanceDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let ty = self.type_ref(inner.next().expect("instance type"));
        let names = inner.map(|p| self.name(p)).collect();
        InstanceDecl { span, ty, names }
    }

    pub fn function_decl(&mut self, pair: Pair<'_, Rule>) -> FunctionDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let head = inner.next().expect("function kind");
        let (kind, ty) = if head.as_rule() == Rule::predicate {
            let kw = self.span(&head);
            (
                FunctionKind::Predicate,
                TypeRef {
                    span: kw,
                    kind: TypeRefKind::Boolean,
                },
            )
        } else {
            let kind = match head.as_str() {
                "fluent" => FunctionKind::Fluent,
                "function" => FunctionKind::Function,
                "variable" => FunctionKind::Variable,
                "constant" => FunctionKind::Constant,
                "consumable" => FunctionKind::Resource(ResourceKind::Consumable),
                "producible" => FunctionKind::Resource(ResourceKind::Producible),
                "reusable" => FunctionKind::Resource(ResourceKind::Reusable),
                _ => FunctionKind::Resource(ResourceKind::Replenishable),
            };
            (kind, self.type_ref(inner.next().expect("function type")))
        };
        let name = self.name(inner.next().expect("function name"));
        let mut params = None;
        let mut default = None;
        for p in inner {
            match p.as_rule() {
                Rule::param_list => params = Some(self.param_list(p)),
                Rule::expr => default = Some(self.expr(p)),
                _ => unreachable!("function_decl child {:?}", p.as_rule()),
            }
        }
        FunctionDecl {
            span,
            kind,
            ty,
            name,
            params,
            default,
        }
    }

    fn type_ref(&mut self, pair: Pair<'_, Rule>) -> TypeRef {
        let span = self.span(&pair);
        let inner = pair.into_inner().next().expect("type");
        let kind = match inner.as_rule() {
            Rule::boolean => TypeRefKind::Boolean,
            Rule::ident => TypeRefKind::Named(self.name(inner)),
            Rule::union_type => {
                TypeRefKind::Union(inner.into_inner().map(|p| self.name(p)).collect())
            }
            Rule::numeric_type => {
                let mut parts = inner.into_inner();
                let is_integer = parts.next().expect("numeric kind").as_rule() == Rule::integer;
                let range = parts.next().map(|r| self.range(r));
                if is_integer {
                    TypeRefKind::Integer(range)
                } else {
                    TypeRefKind::Float(range)
                }
            }
            other => unreachable!("type_ref child {other:?}"),
        };
        TypeRef { span, kind }
    }

    fn range(&mut self, pair: Pair<'_, Rule>) -> Range {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let lower_open = inner.next().expect("range open").as_str() == "(";
        let lower = self.expr(inner.next().expect("lower bound"));
        let upper = self.expr(inner.next().expect("upper bound"));
        let upper_open = inner.next().expect("range close").as_str() == ")";
        Range {
            span,
            lower,
            upper,
            lower_open,
            upper_open,
        }
    }

    fn param_list(&mut self, pair: Pair<'_, Rule>) -> Vec<Param> {
        pair.into_inner().map(|p| self.param(p)).collect()
    }

    fn param(&mut self, pair: Pair<'_, Rule>) -> Param {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let ty = self.type_ref(inner.next().expect("param type"));
        let name = self.name(inner.next().expect("param name"));
        Param { span, ty, name }
    }

    // ------------------------------------------------------------ actions

    fn action_decl(&mut self, pair: Pair<'_, Rule>) -> ActionDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.name(inner.next().expect("action name"));
        let params = self.param_list(inner.next().expect("action params"));
        let mut annotations = Vec::new();
        let mut body = Vec::new();
        for p in inner {
            match p.as_rule() {
                Rule::annotation => annotations.push(self.annotation(p)),
                _ => {
                    if let Some(item) = self.action_item(p) {
                        body.push(item);
                    }
                }
            }
        }
        ActionDecl {
            span,
            name,
            params,
            annotations,
            body,
        }
    }

    pub fn action_item(&mut self, pair: Pair<'_, Rule>) -> Option<ActionItem> {
        Some(match pair.as_rule() {
            Rule::empty_stmt => {
                self.empty_statement(&pair);
                return None;
            }
            Rule::duration_item => ActionItem::Duration(self.duration(pair)),
            Rule::motivated_item => ActionItem::Motivated(self.span(&pair)),
            Rule::local_decl => ActionItem::Local(self.local_decl(pair)),
            Rule::decomposition => {
                let span = self.span(&pair);
                let body = pair
                    .into_inner()
                    .filter_map(|p| self.method_item(p))
                    .collect();
                ActionItem::Decomposition(Decomposition { span, body })
            }
            _ => ActionItem::Statement(self.statement(pair)),
        })
    }

    pub fn method_item(&mut self, pair: Pair<'_, Rule>) -> Option<MethodItem> {
        Some(match pair.as_rule() {
            Rule::empty_stmt => {
                self.empty_statement(&pair);
                return None;
            }
            Rule::local_decl => MethodItem::Local(self.local_decl(pair)),
            _ => MethodItem::Statement(self.statement(pair)),
        })
    }

    fn local_decl(&mut self, pair: Pair<'_, Rule>) -> LocalDecl {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let ty = self.type_ref(inner.next().expect("local type"));
        let names = inner.map(|p| self.name(p)).collect();
        LocalDecl { span, ty, names }
    }

    fn duration(&mut self, pair: Pair<'_, Rule>) -> Duration {
        let span = self.span(&pair);
        let form = pair.into_inner().next().expect("duration form");
        let kind = match form.as_rule() {
            Rule::duration_fixed => {
                DurationKind::Fixed(self.expr(form.into_inner().next().expect("duration")))
            }
            Rule::duration_range => {
                let mut inner = form.into_inner();
                let min = self.expr(inner.next().expect("min"));
                let max = self.expr(inner.next().expect("max"));
                DurationKind::Uncontrollable { min, max }
            }
            _ => {
                let mut bounds = Vec::new();
                for bound in form.into_inner() {
                    let bound_span = self.span(&bound);
                    let mut inner = bound.into_inner();
                    let op = inner.next().expect("bound op").as_str();
                    let value = self.expr(inner.next().expect("bound value"));
                    let lower = op.starts_with('>');
                    let strict = !op.ends_with('=');
                    bounds.push((lower, DurationBound { value, strict }, bound_span));
                }
                let (second_lower, second, second_span) = bounds.pop().expect("two bounds");
                let (first_lower, first, _) = bounds.pop().expect("two bounds");
                if first_lower == second_lower {
                    self.error(
                        second_span,
                        "a duration needs one lower and one upper bound",
                        if second_lower {
                            "a second lower bound"
                        } else {
                            "a second upper bound"
                        },
                    );
                }
                let (min, max) = if first_lower {
                    (first, second)
                } else {
                    (second, first)
                };
                DurationKind::Bounded { min, max }
            }
        };
        Duration { span, kind }
    }

    // ------------------------------------------------------------ annotations

    fn annotation(&mut self, pair: Pair<'_, Rule>) -> Annotation {
        let span = self.span(&pair);
        let entries = pair
            .into_inner()
            .map(|entry| {
                let entry_span = self.span(&entry);
                match entry.as_rule() {
                    Rule::observation_conditions => {
                        let mut inner = entry.into_inner();
                        let timepoint = self.expr(inner.next().expect("timepoint"));
                        let conditions = self.block_items(inner);
                        AnnotationEntry::ObservationConditions {
                            span: entry_span,
                            timepoint,
                            conditions,
                        }
                    }
                    Rule::dispatchable => AnnotationEntry::Dispatchable {
                        span: entry_span,
                        timepoints: entry.into_inner().map(|e| self.expr(e)).collect(),
                    },
                    _ => {
                        let value = entry.into_inner().next().expect("annotation value");
                        AnnotationEntry::Value(match value.as_rule() {
                            Rule::string => {
                                let text = value.as_str();
                                AnnotationValue::Text {
                                    span: self.span(&value),
                                    text: text[1..text.len() - 1].to_string(),
                                }
                            }
                            Rule::number => AnnotationValue::Literal(self.number(&value)),
                            _ => match value.as_str() {
                                "true" | "false" => AnnotationValue::Literal(Expr {
                                    span: self.span(&value),
                                    kind: ExprKind::Bool(value.as_str() == "true"),
                                }),
                                _ => AnnotationValue::Name(self.name(value)),
                            },
                        })
                    }
                }
            })
            .collect();
        Annotation { span, entries }
    }

    // ------------------------------------------------------------ statements

    /// Statements of a block body (empty statements warned about and dropped).
    fn block_items(&mut self, pairs: Pairs<'_, Rule>) -> Vec<Statement> {
        let mut out = Vec::new();
        for p in pairs {
            match p.as_rule() {
                Rule::empty_stmt => self.empty_statement(&p),
                _ => out.push(self.statement(p)),
            }
        }
        out
    }

    /// Any statement rule (also `annotation_item`).
    pub fn statement(&mut self, pair: Pair<'_, Rule>) -> Statement {
        let span = self.span(&pair);
        let kind = match pair.as_rule() {
            Rule::annotation_item => StatementKind::Annotation(
                self.annotation(pair.into_inner().next().expect("annotation")),
            ),
            Rule::forall_stmt => {
                let mut inner = pair.into_inner();
                let params = self.param_list(inner.next().expect("forall params"));
                let body = self.block_items(inner);
                StatementKind::Forall(Forall { params, body })
            }
            Rule::when_stmt => {
                let mut inner = pair.into_inner().peekable();
                let annotation = match inner.peek().map(Pair::as_rule) {
                    Some(Rule::temporal_annotation) => {
                        Some(self.temporal_annotation(inner.next().expect("annotation")))
                    }
                    _ => None,
                };
                let condition = self.expr(inner.next().expect("condition"));
                let mut body = Vec::new();
                for p in inner {
                    match p.as_rule() {
                        Rule::empty_stmt => self.empty_statement(&p),
                        _ => body.push(self.statement(p)),
                    }
                }
                StatementKind::When(When {
                    annotation,
                    condition,
                    body,
                })
            }
            Rule::goal_stmt => StatementKind::Goal(Box::new(
                self.statement(pair.into_inner().next().expect("goal body")),
            )),
            Rule::timed_stmt => {
                let mut inner = pair.into_inner();
                let annotation = self.temporal_annotation(inner.next().expect("annotation"));
                let mut body = inner.next().expect("timed body");
                let contains = body.as_rule() == Rule::contains;
                if contains {
                    body = inner.next().expect("timed body");
                }
                let timing = Timing {
                    annotation,
                    contains,
                };
                let body = self.body(body, true);
                self.with_timing(Some(timing), body)
            }
            _ => {
                let body = self.body(pair, false);
                self.with_timing(None, body)
            }
        };
        Statement { span, kind }
    }

    /// `block`, `group_stmt` or `assertion_stmt`, under a timing or not.
    fn body(&mut self, pair: Pair<'_, Rule>, timed: bool) -> Body {
        match pair.as_rule() {
            Rule::block => Body::Block(self.block_items(pair.into_inner())),
            Rule::group_stmt => {
                Body::Subtask(self.task_group(pair.into_inner().next().expect("task group")))
            }
            Rule::assertion_stmt => {
                self.assertion(pair.into_inner().next().expect("assertion"), timed)
            }
            other => unreachable!("statement body {other:?}"),
        }
    }

    fn with_timing(&mut self, timing: Option<Timing>, body: Body) -> StatementKind {
        match body {
            Body::Assertion(kind) => StatementKind::Assertion(Assertion { timing, kind }),
            Body::Subtask(task) => StatementKind::Subtask(SubtaskStatement { timing, task }),
            Body::Block(body) => StatementKind::Block(Block { timing, body }),
            Body::Other(kind) => {
                if let Some(t) = timing {
                    let what = match kind {
                        StatementKind::ContingentConstraint(_) => "a contingent constraint",
                        _ => "a temporal constraint",
                    };
                    self.error(
                        t.annotation.span,
                        format!("{what} takes no temporal annotation"),
                        "remove this annotation",
                    );
                }
                kind
            }
        }
    }

    fn temporal_annotation(&mut self, pair: Pair<'_, Rule>) -> TemporalAnnotation {
        let form = pair.into_inner().next().expect("annotation form");
        let span = self.span(&form);
        let start_open = form.as_rule() == Rule::annotation_open;
        let mut inner = form.into_inner();
        let first = inner.next().expect("annotation start");
        let kind = match inner.next() {
            None if is_bare(&first, "all") => TemporalAnnotationKind::All,
            None => TemporalAnnotationKind::At(self.expr(first)),
            Some(second) => {
                let start = self.expr(first);
                let end = self.expr(second);
                let end_open = inner
                    .next()
                    .expect("interval end")
                    .as_str()
                    .starts_with(')');
                TemporalAnnotationKind::Interval {
                    start,
                    end,
                    start_open,
                    end_open,
                }
            }
        };
        TemporalAnnotation { span, kind }
    }

    fn task_group(&mut self, pair: Pair<'_, Rule>) -> TaskGroup {
        let span = self.span(&pair);
        let ordered = pair.as_str().starts_with("ordered");
        let members = pair
            .into_inner()
            .map(|m| match m.as_rule() {
                Rule::task_group => self.task_group(m),
                Rule::labelled_task => {
                    let span = self.span(&m);
                    let mut inner = m.into_inner();
                    let label = self.name(inner.next().expect("label"));
                    let mut task = self.task(inner.next().expect("task"));
                    task.span = span;
                    task.label = Some(label);
                    TaskGroup::Task(task)
                }
                _ => TaskGroup::Task(self.task(m)),
            })
            .collect();
        if ordered {
            TaskGroup::Ordered { span, members }
        } else {
            TaskGroup::Unordered { span, members }
        }
    }

    fn task(&mut self, pair: Pair<'_, Rule>) -> Subtask {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let name = self.name(inner.next().expect("task name"));
        let args = inner
            .next()
            .map(|a| a.into_inner().map(|e| self.expr(e)).collect())
            .unwrap_or_default();
        Subtask {
            span,
            label: None,
            name,
            args,
        }
    }

    fn assertion(&mut self, pair: Pair<'_, Rule>, timed: bool) -> Body {
        let mut inner = pair.into_inner();
        let head = inner.next().expect("expression");
        let Some(tail) = inner.next() else {
            let e = self.expr(head);
            return untailed(e, timed);
        };
        match tail.as_rule() {
            Rule::label_tail => {
                let label_span = self.span(&head);
                let label = match bare_name(&head) {
                    Some(name) => self.name(name),
                    None => {
                        self.error(
                            label_span,
                            "a label must be a plain name",
                            "expected a name like `s1` before `:`",
                        );
                        Ident::new("_", label_span)
                    }
                };
                let mut task = self.task(tail.into_inner().next().expect("task"));
                task.span = label_span.to(task.span);
                task.label = Some(label);
                Body::Subtask(TaskGroup::Task(task))
            }
            Rule::transition_tail => {
                let e = self.expr(head);
                let to = self.expr(tail.into_inner().next().expect("to"));
                match e.kind {
                    ExprKind::Binary {
                        op: BinaryOp::Eq,
                        lhs,
                        rhs,
                    } => Body::Assertion(AssertionKind::Transition {
                        lhs: *lhs,
                        from: *rhs,
                        to,
                    }),
                    _ => {
                        self.diagnostics.push(
                            Diagnostic::error("`:->` needs `fluent == value` before it")
                                .with_code("syntax")
                                .with_primary(e.span, "expected `fluent == value` here")
                                .with_hint("a transition reads `[start, end] x == from :-> to;`"),
                        );
                        Body::Assertion(AssertionKind::BoolTerm(e))
                    }
                }
            }
            Rule::assign_tail => {
                let lhs = self.expr(head);
                if matches!(lhs.kind, ExprKind::Duration) {
                    self.diagnostics.push(
                        Diagnostic::error("`duration` is set only directly in an action body")
                            .with_code("syntax")
                            .with_primary(lhs.span, "not allowed here")
                            .with_hint("move `duration := ...;` into the action, outside any block or decomposition"),
                    );
                }
                let value = self.expr(tail.into_inner().next().expect("value"));
                Body::Assertion(AssertionKind::Assign { lhs, value })
            }
            Rule::change_tail => {
                let lhs = self.expr(head);
                let mut parts = tail.into_inner();
                let op = match parts.next().expect("change op").as_str() {
                    ":increase" | ":+=" => ChangeOp::Increase,
                    ":decrease" | ":-=" => ChangeOp::Decrease,
                    ":produce" => ChangeOp::Produce,
                    ":consume" => ChangeOp::Consume,
                    _ => ChangeOp::Use,
                };
                let amount = self.expr(parts.next().expect("amount"));
                Body::Assertion(AssertionKind::Change { lhs, op, amount })
            }
            Rule::membership_tail => {
                let lhs = self.expr(head);
                let values = tail.into_inner().map(|e| self.expr(e)).collect();
                Body::Assertion(AssertionKind::Membership { lhs, values })
            }
            Rule::contingent_tail => {
                let target = self.expr(head);
                let mut parts: Vec<Expr> = tail.into_inner().map(|e| self.expr(e)).collect();
                let max = parts.pop().expect("max");
                let min = parts.pop().expect("min");
                let source = parts.pop();
                Body::Other(StatementKind::ContingentConstraint(ContingentConstraint {
                    target,
                    source,
                    min,
                    max,
                }))
            }
            Rule::timepoint_eq_tail => {
                let lhs = self.expr(head);
                let rhs = self.expr(tail.into_inner().next().expect("rhs"));
                if !is_time_expr(&lhs) || !is_time_expr(&rhs) {
                    self.diagnostics.push(
                        Diagnostic::error("`=` relates timepoints only")
                            .with_code("syntax")
                            .with_primary(
                                lhs.span.to(rhs.span),
                                "not a relation between timepoints",
                            )
                            .with_hint("write `==` to compare values, `:=` to assign one"),
                    );
                }
                Body::Other(StatementKind::TemporalConstraint(TemporalConstraint {
                    lhs,
                    op: TemporalOp::Eq,
                    rhs,
                }))
            }
            other => unreachable!("assertion tail {other:?}"),
        }
    }

    // ------------------------------------------------------------ expressions

    fn number(&mut self, pair: &Pair<'_, Rule>) -> Expr {
        let span = self.span(pair);
        let text = pair.as_str();
        let kind = if text.contains('.') {
            ExprKind::Decimal(text.to_string())
        } else {
            match text.parse::<i64>() {
                Ok(n) => ExprKind::Integer(n),
                Err(_) => {
                    self.diagnostics.push(
                        Diagnostic::error("integer too large")
                            .with_code("number")
                            .with_primary(span, format!("larger than {}", i64::MAX)),
                    );
                    ExprKind::Integer(0)
                }
            }
        };
        Expr { span, kind }
    }

    /// `expr` or `arith_expr`: flat operands and operators, given their
    /// precedence with two stacks.
    pub fn expr(&mut self, pair: Pair<'_, Rule>) -> Expr {
        self.expr_depth(pair).0
    }

    /// An expression and the depth of its tree.
    fn expr_depth(&mut self, pair: Pair<'_, Rule>) -> (Expr, usize) {
        let whole = self.span(&pair);
        let mut inner = pair.into_inner().peekable();
        let first = inner.next().expect("operand");
        // Most expressions are one operand: no stacks needed.
        if !matches!(first.as_rule(), Rule::not | Rule::neg) {
            let Some(operand) = self.operand(first, &mut inner, whole) else {
                return (placeholder(whole), 0);
            };
            if inner.peek().is_none() {
                return operand;
            }
            return self.operators(vec![operand], Vec::new(), inner, whole);
        }
        self.operators(
            Vec::new(),
            Vec::new(),
            std::iter::once(first).chain(inner).peekable(),
            whole,
        )
    }

    /// The rest of a flat expression, with operand and operator stacks.
    fn operators<'i>(
        &mut self,
        mut operands: Vec<(Expr, usize)>,
        mut ops: Vec<PendingOp>,
        mut inner: std::iter::Peekable<impl Iterator<Item = Pair<'i, Rule>>>,
        whole: Span,
    ) -> (Expr, usize) {
        while let Some(p) = inner.next() {
            match p.as_rule() {
                Rule::not | Rule::neg => ops.push(PendingOp::Prefix {
                    op: if p.as_rule() == Rule::not {
                        UnaryOp::Not
                    } else {
                        UnaryOp::Neg
                    },
                    start: self.span(&p).start as usize,
                }),
                Rule::infix | Rule::arith_op => {
                    let op = BinaryOp::from_token(p.as_str()).expect("infix token");
                    while let Some(top) = ops.last() {
                        let reduce = match *top {
                            PendingOp::Prefix { op: prefix, .. } => {
                                prefix.precedence() >= op.precedence()
                            }
                            PendingOp::Infix(prev) => {
                                prev.precedence() > op.precedence()
                                    || (prev.precedence() == op.precedence()
                                        && !op.is_right_associative())
                            }
                        };
                        if !reduce {
                            break;
                        }
                        let top = ops.pop().expect("operator");
                        if !self.reduce(top, &mut operands, whole) {
                            return (placeholder(whole), 0);
                        }
                    }
                    ops.push(PendingOp::Infix(op));
                }
                _ => match self.operand(p, &mut inner, whole) {
                    Some(operand) => operands.push(operand),
                    None => return (placeholder(whole), 0),
                },
            }
        }
        while let Some(top) = ops.pop() {
            if !self.reduce(top, &mut operands, whole) {
                return (placeholder(whole), 0);
            }
        }
        match operands.pop() {
            Some(built) if operands.is_empty() => built,
            _ => unreachable!("unbalanced expression"),
        }
    }

    /// A primary and the fields after it (`r.loc`, `a.b(c).d`); `None`
    /// (after reporting) if too deep.
    fn operand<'i>(
        &mut self,
        primary: Pair<'i, Rule>,
        inner: &mut std::iter::Peekable<impl Iterator<Item = Pair<'i, Rule>>>,
        whole: Span,
    ) -> Option<(Expr, usize)> {
        let mut operand = match inner.peek().map(Pair::as_rule) {
            Some(Rule::call_args) => {
                let args = inner.next();
                self.primary(primary, args)
            }
            Some(Rule::quantified) => {
                let body = inner.next().expect("quantified");
                self.quantified(primary, body)
            }
            _ => self.primary(primary, None),
        };
        if operand.1 > MAX_EXPR_DEPTH {
            self.too_deep(whole);
            return None;
        }
        while let Some(Rule::field) = inner.peek().map(Pair::as_rule) {
            let field = inner.next().expect("field");
            let end = self.span(&field).end as usize;
            let mut parts = field.into_inner();
            let name = self.name(parts.next().expect("field name"));
            let (args, args_depth) = match parts.next() {
                Some(a) => {
                    let (args, d) = self.args(a);
                    (Some(args), d)
                }
                None => (None, 0),
            };
            let span = Span::new(self.file, operand.0.span.start as usize, end);
            let depth = operand.1.max(args_depth) + 1;
            if depth > MAX_EXPR_DEPTH {
                self.too_deep(whole);
                return None;
            }
            operand = (
                Expr {
                    span,
                    kind: ExprKind::Ref(Ref {
                        receiver: Some(Box::new(operand.0)),
                        name,
                        args,
                    }),
                },
                depth,
            );
        }
        Some(operand)
    }

    /// Applies one operator; false (after reporting) if the tree gets too deep.
    fn reduce(&mut self, op: PendingOp, operands: &mut Vec<(Expr, usize)>, whole: Span) -> bool {
        let (expr, depth) = match op {
            PendingOp::Prefix { op, start } => {
                let (operand, depth) = operands.pop().expect("operand");
                let span = Span::new(self.file, start, operand.span.end as usize);
                (
                    Expr {
                        span,
                        kind: ExprKind::Unary {
                            op,
                            operand: Box::new(operand),
                        },
                    },
                    depth + 1,
                )
            }
            PendingOp::Infix(op) => {
                let (rhs, rd) = operands.pop().expect("rhs");
                let (lhs, ld) = operands.pop().expect("lhs");
                let span = lhs.span.to(rhs.span);
                (
                    Expr {
                        span,
                        kind: ExprKind::Binary {
                            op,
                            lhs: Box::new(lhs),
                            rhs: Box::new(rhs),
                        },
                    },
                    ld.max(rd) + 1,
                )
            }
        };
        if depth > MAX_EXPR_DEPTH {
            self.too_deep(whole);
            return false;
        }
        operands.push((expr, depth));
        true
    }

    fn too_deep(&mut self, span: Span) {
        self.diagnostics.push(
            Diagnostic::error(format!(
                "expression nested more than {MAX_EXPR_DEPTH} operators deep"
            ))
            .with_code("too-deep")
            .with_primary(span, "in this expression")
            .with_hint("split it, e.g. with intermediate constants"),
        );
    }

    /// Call arguments and the depth of the deepest.
    fn args(&mut self, pair: Pair<'_, Rule>) -> (Vec<Expr>, usize) {
        let mut depth = 0;
        let args = pair
            .into_inner()
            .map(|e| {
                let (e, d) = self.expr_depth(e);
                depth = depth.max(d);
                e
            })
            .collect();
        (args, depth)
    }

    /// A primary operand, with its depth.
    fn primary(&mut self, pair: Pair<'_, Rule>, args: Option<Pair<'_, Rule>>) -> (Expr, usize) {
        match pair.as_rule() {
            Rule::number => (self.number(&pair), 0),
            Rule::paren => self.expr_depth(pair.into_inner().next().expect("parenthesised")),
            _ => self.name_ref(pair, args),
        }
    }

    /// `forall(T x, ...) { e; ... }` or `exists(...)`, read as the name
    /// `quantifier` followed by `body` (the parameters onwards).
    fn quantified(&mut self, quantifier: Pair<'_, Rule>, body: Pair<'_, Rule>) -> (Expr, usize) {
        let start = self.span(&quantifier).start as usize;
        let span = Span::new(self.file, start, self.span(&body).end as usize);
        let quantifier = match quantifier.as_str() {
            "forall" => Quantifier::Forall,
            "exists" => Quantifier::Exists,
            other => {
                self.error(
                    span,
                    format!(
                        "`{other}(...)` has typed parameters, as only `forall` and `exists` do"
                    ),
                    "expected arguments, not parameters",
                );
                return (placeholder(span), 0);
            }
        };
        let mut params = Vec::new();
        let mut exprs = Vec::new();
        let mut depth = 0;
        for p in body.into_inner() {
            if p.as_rule() == Rule::param {
                params.push(self.param(p));
            } else {
                let (e, d) = self.expr_depth(p);
                depth = depth.max(d);
                exprs.push(e);
            }
        }
        let e = Expr {
            span,
            kind: ExprKind::Quantified {
                quantifier,
                params,
                body: exprs,
            },
        };
        (e, depth + 1)
    }

    /// An identifier, maybe applied: names with a meaning (`start`, `true`,
    /// `duration` ...) become their own nodes.
    fn name_ref(&mut self, ident: Pair<'_, Rule>, args: Option<Pair<'_, Rule>>) -> (Expr, usize) {
        let ident_span = self.span(&ident);
        let span = match &args {
            Some(a) => Span::new(
                self.file,
                ident_span.start as usize,
                self.span(a).end as usize,
            ),
            None => ident_span,
        };
        let text = ident.as_str();
        let simple = |kind| (Expr { span, kind }, 0);
        match (text, args) {
            ("true", None) => simple(ExprKind::Bool(true)),
            ("false", None) => simple(ExprKind::Bool(false)),
            ("infinity", None) => simple(ExprKind::Infinity),
            ("duration", None) => simple(ExprKind::Duration),
            ("start", None) => simple(ExprKind::Timepoint(Timepoint::Start)),
            ("end", None) => simple(ExprKind::Timepoint(Timepoint::End)),
            ("start" | "end", Some(args)) => {
                let mut inner = args.into_inner();
                let label = match (inner.next(), inner.next()) {
                    (Some(only), None) => bare_name(&only),
                    _ => None,
                };
                let label = match label {
                    Some(l) => self.name(l),
                    None => {
                        self.error(
                            span,
                            format!("`{text}(...)` takes the label of a subtask"),
                            "expected one label, as in `end(s1)`",
                        );
                        Ident::new("_", span)
                    }
                };
                simple(ExprKind::Timepoint(if text == "start" {
                    Timepoint::StartOf(label)
                } else {
                    Timepoint::EndOf(label)
                }))
            }
            (_, args) => {
                let name = self.name(ident);
                let (args, depth) = match args {
                    Some(a) => {
                        let (args, d) = self.args(a);
                        (Some(args), d + 1)
                    }
                    None => (None, 0),
                };
                let e = Expr {
                    span,
                    kind: ExprKind::Ref(Ref {
                        receiver: None,
                        name,
                        args,
                    }),
                };
                (e, depth)
            }
        }
    }
}

/// An expression statement without tail: its top operator decides (an
/// untimed comparison of time expressions is a temporal constraint).
pub(crate) fn untailed(e: Expr, timed: bool) -> Body {
    let ExprKind::Binary { op, .. } = &e.kind else {
        return Body::Assertion(AssertionKind::BoolTerm(e));
    };
    let op = *op;
    let ExprKind::Binary { lhs, rhs, .. } = e.kind else {
        unreachable!()
    };
    let temporal = match op {
        _ if timed => None,
        BinaryOp::Lt => Some(TemporalOp::Lt),
        BinaryOp::Le => Some(TemporalOp::Le),
        BinaryOp::Gt => Some(TemporalOp::Gt),
        BinaryOp::Ge => Some(TemporalOp::Ge),
        BinaryOp::Eq if mentions_timepoint(&lhs) || mentions_timepoint(&rhs) => {
            Some(TemporalOp::Eq)
        }
        _ => None,
    };
    match temporal {
        Some(op) if is_time_expr(&lhs) && is_time_expr(&rhs) => {
            Body::Other(StatementKind::TemporalConstraint(TemporalConstraint {
                lhs: *lhs,
                op,
                rhs: *rhs,
            }))
        }
        _ => match op {
            BinaryOp::Eq => Body::Assertion(AssertionKind::Equality {
                lhs: *lhs,
                rhs: *rhs,
            }),
            BinaryOp::Ne => Body::Assertion(AssertionKind::Inequality {
                lhs: *lhs,
                rhs: *rhs,
            }),
            _ => Body::Assertion(AssertionKind::BoolTerm(Expr {
                span: e.span,
                kind: ExprKind::Binary { op, lhs, rhs },
            })),
        },
    }
}

/// An operator waiting for its operands.
#[derive(Clone, Copy)]
enum PendingOp {
    Prefix { op: UnaryOp, start: usize },
    Infix(BinaryOp),
}

/// What replaces an expression that could not be built (an error is reported).
fn placeholder(span: Span) -> Expr {
    Expr {
        span,
        kind: ExprKind::Integer(0),
    }
}

/// The expression pair is one identifier equal to `word`.
fn is_bare(expr: &Pair<'_, Rule>, word: &str) -> bool {
    bare_name(expr).is_some_and(|p| p.as_str() == word)
}

/// The identifier of an expression pair that is just a name.
fn bare_name<'i>(expr: &Pair<'i, Rule>) -> Option<Pair<'i, Rule>> {
    let mut inner = expr.clone().into_inner();
    match (inner.next(), inner.next()) {
        (Some(p), None) if p.as_rule() == Rule::ident => Some(p),
        _ => None,
    }
}

/// `start`, `end`, `start(l)`, `end(l)` or `duration` occur in `e`.
fn mentions_timepoint(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Timepoint(_) | ExprKind::Duration => true,
        ExprKind::Unary { operand, .. } => mentions_timepoint(operand),
        ExprKind::Binary { lhs, rhs, .. } => mentions_timepoint(lhs) || mentions_timepoint(rhs),
        _ => false,
    }
}

/// Sums and differences of timepoints, `duration`, plain names and integers.
fn is_time_expr(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Timepoint(_) | ExprKind::Duration | ExprKind::Integer(_) => true,
        ExprKind::Ref(r) => r.receiver.is_none() && r.args.is_none(),
        ExprKind::Unary {
            op: UnaryOp::Neg,
            operand,
        } => is_time_expr(operand),
        ExprKind::Binary {
            op: BinaryOp::Add | BinaryOp::Sub,
            lhs,
            rhs,
        } => is_time_expr(lhs) && is_time_expr(rhs),
        _ => false,
    }
}

fn keyword_as_name(word: &str, span: Span) -> Diagnostic {
    if word == "motivated" {
        return Diagnostic::error("`motivated` is allowed only in an action body")
            .with_code("keyword")
            .with_primary(span, "not in an action")
            .with_hint("`motivated;` marks an action that may only refine a task");
    }
    Diagnostic::error(format!(
        "`{word}` is a keyword and cannot be used as a name"
    ))
    .with_code("keyword")
    .with_primary(span, "keyword used as a name")
    .with_hint(format!("rename it, e.g. `{word}_`"))
}
