//! The syntax tree of an ANML file, as written (no name resolution).
//!
//! Every node carries the [`Span`] it was read from. Nodes compare with `==`
//! *including* spans; to compare syntax only, compare
//! [`SpanMut::without_spans`] copies (what the printer's round-trip oracle
//! does) or use [`Document::same_syntax`].
//!
//! Each type's doc says how it reads in ANML. Where the grammar cannot tell
//! two constructs apart without knowing what a name denotes, the AST says so
//! and leaves the choice to lowering; there are two such places:
//! - an unlabelled `f(args);` is an [`AssertionKind::BoolTerm`]: it is a
//!   subtask when `f` names an action, a condition when it names a predicate;
//! - the operands of a [`TemporalConstraint`] may be named timepoints (`t`)
//!   or integer terms (`d`) alike.

use crate::span::{FileId, Span};

/// A name as written, with its span.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

impl Ident {
    pub fn new(name: impl Into<String>, span: Span) -> Ident {
        Ident {
            name: name.into(),
            span,
        }
    }

    pub fn as_str(&self) -> &str {
        &self.name
    }
}

/// One parsed file: its items in source order, and its comments (kept so that
/// `fmt` does not lose them).
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub file: FileId,
    pub items: Vec<Item>,
    pub comments: Vec<Comment>,
}

impl Document {
    /// Same items and same comment texts, wherever they are.
    pub fn same_syntax(&self, other: &Document) -> bool {
        self.without_spans() == other.without_spans()
    }
}

/// A `// line` or `/* block */` comment, text included.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Comment {
    pub span: Span,
    pub text: String,
}

/// A top-level item of a domain or problem file.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `type Robot < Location with { variable Loc at; };`
    Type(TypeDecl),
    /// `instance Robot r1, r2;`
    Instance(InstanceDecl),
    /// `fluent Location loc(Robot r);`, `predicate clear(Block b);`,
    /// `constant integer k := 3;`, and FAPE's problem variables
    /// (`constant Robot r;`: a 0-ary constant whose value the planner picks).
    Function(FunctionDecl),
    /// `action Move(Robot r, Loc a, Loc b) { ... };`
    Action(ActionDecl),
    /// A statement of the problem: initial state (`[start] x := v;`, untimed
    /// `x := v;`), timed effects (`[10] x := v;`), goals (`[end] x == v;`),
    /// tasks (`bring(c, p);`), constraints, `forall`, annotations.
    Statement(Statement),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Type(d) => d.span,
            Item::Instance(d) => d.span,
            Item::Function(d) => d.span,
            Item::Action(d) => d.span,
            Item::Statement(s) => s.span,
        }
    }
}

// ------------------------------------------------------------------ declarations

/// `type Name;`, `type Name < Parent;`, `type Name < Parent with { fields };`.
/// A field `variable Loc at;` of `Robot` declares the function
/// `Robot.at(Robot)`, read as `r.at` (or `Robot.at(r)`). An empty `with { }`
/// is the same as none.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeDecl {
    pub span: Span,
    pub name: Ident,
    pub parent: Option<Ident>,
    pub fields: Vec<FunctionDecl>,
}

/// `instance Type a, b, c;` declares objects of a type.
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceDecl {
    pub span: Span,
    pub ty: TypeRef,
    pub names: Vec<Ident>,
}

/// A function symbol: `KIND TYPE name(params) := default;`.
///
/// `fluent T f(..)`, `function T f(..)` and `variable T v` are state
/// variables; `predicate p(..)` is a boolean one (its `ty` is
/// [`TypeRefKind::Boolean`], spanning the keyword); `constant T c(..)` is
/// rigid; resource kinds (`consumable integer [0,100] fuel(..)`) are numeric
/// state variables changed by `:produce`/`:consume`/`:use`. `params` is `None`
/// when no parentheses were written (`variable Room c;`), `Some(vec![])` for
/// `p()`; both are 0-ary. `default` is UP's initial/default value.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDecl {
    pub span: Span,
    pub kind: FunctionKind,
    pub ty: TypeRef,
    pub name: Ident,
    pub params: Option<Vec<Param>>,
    pub default: Option<Expr>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FunctionKind {
    Fluent,
    Function,
    Variable,
    Predicate,
    Constant,
    Resource(ResourceKind),
}

impl FunctionKind {
    pub fn keyword(self) -> &'static str {
        match self {
            FunctionKind::Fluent => "fluent",
            FunctionKind::Function => "function",
            FunctionKind::Variable => "variable",
            FunctionKind::Predicate => "predicate",
            FunctionKind::Constant => "constant",
            FunctionKind::Resource(r) => r.keyword(),
        }
    }
}

/// FAPE's resource kinds (parsed; planning with them may be unsupported).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ResourceKind {
    Consumable,
    Producible,
    Reusable,
    Replenishable,
}

impl ResourceKind {
    pub fn keyword(self) -> &'static str {
        match self {
            ResourceKind::Consumable => "consumable",
            ResourceKind::Producible => "producible",
            ResourceKind::Reusable => "reusable",
            ResourceKind::Replenishable => "replenishable",
        }
    }
}

/// A type as written where a type is expected.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeRef {
    pub span: Span,
    pub kind: TypeRefKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TypeRefKind {
    /// `boolean`
    Boolean,
    /// `integer` or `integer [lo, hi]`
    Integer(Option<Range>),
    /// `float` or `float [lo, hi]`
    Float(Option<Range>),
    /// A declared type: `Robot`.
    Named(Ident),
    /// A disjunctive type `(A or B or C)`: values of any of them.
    Union(Vec<Ident>),
}

/// A numeric range `[lo, hi]`; UP also writes open ends `(-infinity, 10]`.
/// Bounds are numbers, possibly negated, or `infinity`.
#[derive(Clone, Debug, PartialEq)]
pub struct Range {
    pub span: Span,
    pub lower: Expr,
    pub upper: Expr,
    pub lower_open: bool,
    pub upper_open: bool,
}

/// `Type name` in a parameter list (of an action, a function, a `forall`).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub span: Span,
    pub ty: TypeRef,
    pub name: Ident,
}

// ------------------------------------------------------------------ actions

/// `action Name(params) :: (annotations)? { body };`. An action is also a
/// task of the same name; its `:decomposition`s are the methods refining it.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    pub span: Span,
    pub name: Ident,
    pub params: Vec<Param>,
    /// UP's `:: (...)` between the parameters and the body.
    pub annotations: Vec<Annotation>,
    pub body: Vec<ActionItem>,
}

/// What an action body holds besides statements.
// Nearly every item is a statement, the largest variant: boxing it would
// cost an allocation per statement and save no memory.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum ActionItem {
    /// `duration := e;`, `duration :in [a, b];`, `duration >= a and duration <= b;`
    Duration(Duration),
    /// `motivated;`: the action may appear in a plan only to refine a task.
    Motivated(Span),
    /// `constant Loc via;`: FAPE's local (existential) variables of the action.
    Local(LocalDecl),
    /// `:decomposition { ... };`: one method for the action's task.
    Decomposition(Decomposition),
    Statement(Statement),
}

/// The duration of an action (`end - start`).
#[derive(Clone, Debug, PartialEq)]
pub struct Duration {
    pub span: Span,
    pub kind: DurationKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DurationKind {
    /// `duration := e;`: controllable and fixed.
    Fixed(Expr),
    /// `duration :in [min, max];`: uncontrollable (a contingent link from
    /// start to end).
    Uncontrollable { min: Expr, max: Expr },
    /// UP's `duration >= min and duration <= max;` (`>`/`<` for open bounds):
    /// controllable within bounds; the lower bound is printed first.
    Bounded {
        min: DurationBound,
        max: DurationBound,
    },
}

/// One bound of [`DurationKind::Bounded`]; `strict` for `>`/`<`.
#[derive(Clone, Debug, PartialEq)]
pub struct DurationBound {
    pub value: Expr,
    pub strict: bool,
}

/// `constant Type a, b;` inside an action or a method: variables the planner
/// binds, existentially quantified over the action or method.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalDecl {
    pub span: Span,
    pub ty: TypeRef,
    pub names: Vec<Ident>,
}

/// `:decomposition { ... };`: a method of the enclosing action's task. Its
/// statements join the action's; its subtasks form the method's network.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    pub span: Span,
    pub body: Vec<MethodItem>,
}

/// A `constant` or a statement of a method.
// As for `ActionItem`: statements are the common and the large variant.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum MethodItem {
    Local(LocalDecl),
    Statement(Statement),
}

// ------------------------------------------------------------------ statements

/// A statement of an action, a method, a block or a problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    pub span: Span,
    pub kind: StatementKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum StatementKind {
    /// A condition or an effect on state variables, or a constraint on
    /// variables: `[t] x == v;`, `x := v;` ...
    Assertion(Assertion),
    /// Labelled subtasks and ordered/unordered groups of subtasks:
    /// `[all] contains s1 : Pick(r, x);`, `[all] ordered(a(), b());`.
    Subtask(SubtaskStatement),
    /// `[all] { s1; s2; };`: statements sharing one annotation (a statement
    /// inside may have its own).
    Block(Block),
    /// `end(s1) < start(s2);`, `end = start + 5;`, `t - 2 >= t2;`.
    TemporalConstraint(TemporalConstraint),
    /// `t :in start + [30, 60];`: the timepoint `t` happens, out of the
    /// planner's control, between 30 and 60 after `start`.
    ContingentConstraint(ContingentConstraint),
    /// `forall(Type x, ...) { statements };`
    Forall(Forall),
    /// UP's conditional effect `when [start] c { effects };`.
    When(When),
    /// UP's `goal [end] x == v;` (or `goal { ... };`).
    Goal(Box<Statement>),
    /// `::(observation_conditions(t) { ... })`, `::(dispatchable(t))`.
    Annotation(Annotation),
}

/// `[annotation] contains? ...` in front of a statement. Without `contains`
/// the statement holds over the whole interval (or at the point); with it,
/// somewhere inside the interval (FAPE: without requiring it false outside).
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    pub annotation: TemporalAnnotation,
    pub contains: bool,
}

/// A temporal annotation: when a statement holds.
#[derive(Clone, Debug, PartialEq)]
pub struct TemporalAnnotation {
    pub span: Span,
    pub kind: TemporalAnnotationKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TemporalAnnotationKind {
    /// `[all]`: from the start to the end of the enclosing action (of the
    /// problem, at top level).
    All,
    /// `[t]`: at one timepoint: `[start]`, `[end - 1]`, `[10]` (absolute:
    /// 10 after the origin), `[t]` (a named timepoint), `[end(s1)]`.
    At(Expr),
    /// `[a, b]` (closed), UP's `(a, b]`, `[a, b)`, `(a, b)` (open ends).
    Interval {
        start: Expr,
        end: Expr,
        start_open: bool,
        end_open: bool,
    },
}

/// A condition or effect: `timing? lhs OP ...`.
#[derive(Clone, Debug, PartialEq)]
pub struct Assertion {
    pub timing: Option<Timing>,
    pub kind: AssertionKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum AssertionKind {
    /// `lhs == rhs`: persistence of a state variable's value over the
    /// annotation (a condition), or, untimed and between variables or rigid
    /// terms, an equality constraint.
    Equality { lhs: Expr, rhs: Expr },
    /// `lhs != rhs`: the value differs (a constraint between variables when
    /// untimed).
    Inequality { lhs: Expr, rhs: Expr },
    /// `lhs == from :-> to`: the value is `from` at the start of the
    /// annotation and `to` at its end (a transition).
    Transition { lhs: Expr, from: Expr, to: Expr },
    /// `lhs := value`: an assignment (an effect at the end of the annotation;
    /// untimed at top level, a rigid function's value or the initial state).
    Assign { lhs: Expr, value: Expr },
    /// `lhs :increase e`, `:decrease`, FAPE's `:produce`, `:consume`, `:use`.
    Change {
        lhs: Expr,
        op: ChangeOp,
        amount: Expr,
    },
    /// `lhs in {a, b}`: the value is one of the set.
    Membership { lhs: Expr, values: Vec<Expr> },
    /// A boolean term: `connected(a, b);`, `[end] battery > 5;`,
    /// `[start] (x and not y);`. An unlabelled `Task(args);` is read here too
    /// (see the module doc).
    BoolTerm(Expr),
}

/// Numeric changes. UP's `:+=`/`:-=` read as `:increase`/`:decrease`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ChangeOp {
    Increase,
    Decrease,
    Produce,
    Consume,
    Use,
}

impl ChangeOp {
    pub fn token(self) -> &'static str {
        match self {
            ChangeOp::Increase => ":increase",
            ChangeOp::Decrease => ":decrease",
            ChangeOp::Produce => ":produce",
            ChangeOp::Consume => ":consume",
            ChangeOp::Use => ":use",
        }
    }
}

/// `timing? task` where task is a labelled subtask or a group.
#[derive(Clone, Debug, PartialEq)]
pub struct SubtaskStatement {
    pub timing: Option<Timing>,
    pub task: TaskGroup,
}

/// Subtasks: one task, or `ordered(...)` (each member ends before the next
/// starts) or `unordered(...)` (no order) of members.
#[derive(Clone, Debug, PartialEq)]
pub enum TaskGroup {
    Task(Subtask),
    Ordered { span: Span, members: Vec<TaskGroup> },
    Unordered { span: Span, members: Vec<TaskGroup> },
}

impl TaskGroup {
    pub fn span(&self) -> Span {
        match self {
            TaskGroup::Task(t) => t.span,
            TaskGroup::Ordered { span, .. } | TaskGroup::Unordered { span, .. } => *span,
        }
    }
}

/// `label : Name(args)`: an instance of task `Name`; `start(label)` and
/// `end(label)` are its timepoints. `args` is empty for `Name` and `Name()`.
#[derive(Clone, Debug, PartialEq)]
pub struct Subtask {
    pub span: Span,
    pub label: Option<Ident>,
    pub name: Ident,
    pub args: Vec<Expr>,
}

/// `{ statements };` under an optional timing.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub timing: Option<Timing>,
    pub body: Vec<Statement>,
}

/// `lhs OP rhs` between time expressions (timepoints plus or minus integer
/// terms): a requirement constraint of the temporal network.
#[derive(Clone, Debug, PartialEq)]
pub struct TemporalConstraint {
    pub lhs: Expr,
    pub op: TemporalOp,
    pub rhs: Expr,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TemporalOp {
    Lt,
    Le,
    Gt,
    Ge,
    /// `=` (FAPE) or `==` between time expressions.
    Eq,
}

impl TemporalOp {
    pub fn token(self) -> &'static str {
        match self {
            TemporalOp::Lt => "<",
            TemporalOp::Le => "<=",
            TemporalOp::Gt => ">",
            TemporalOp::Ge => ">=",
            TemporalOp::Eq => "=",
        }
    }
}

/// `target :in source + [min, max];` (`source` omitted: from the origin).
#[derive(Clone, Debug, PartialEq)]
pub struct ContingentConstraint {
    pub target: Expr,
    pub source: Option<Expr>,
    pub min: Expr,
    pub max: Expr,
}

/// `forall(T x, U y) { statements };`: the statements for every binding.
#[derive(Clone, Debug, PartialEq)]
pub struct Forall {
    pub params: Vec<Param>,
    pub body: Vec<Statement>,
}

/// `when [annotation]? condition { effects };`: the effects apply when the
/// condition holds.
#[derive(Clone, Debug, PartialEq)]
pub struct When {
    pub annotation: Option<TemporalAnnotation>,
    pub condition: Expr,
    pub body: Vec<Statement>,
}

/// `::(entry, ...)`: information for the executive or the reader.
#[derive(Clone, Debug, PartialEq)]
pub struct Annotation {
    pub span: Span,
    pub entries: Vec<AnnotationEntry>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum AnnotationEntry {
    /// `observation_conditions(tp) { conditions }`: the contingent timepoint
    /// `tp` is observed only when the conditions hold (POSTNU).
    ObservationConditions {
        span: Span,
        timepoint: Expr,
        conditions: Vec<Statement>,
    },
    /// `dispatchable(tp, ...)`: the executive may trigger these timepoints.
    Dispatchable { span: Span, timepoints: Vec<Expr> },
    /// A literal of UP's action annotations: a number, a boolean, `"text"`
    /// or a name.
    Value(AnnotationValue),
}

#[derive(Clone, Debug, PartialEq)]
pub enum AnnotationValue {
    /// `"text"`, without the quotes.
    Text {
        span: Span,
        text: String,
    },
    /// `1`, `2.5`, `true`, `false`.
    Literal(Expr),
    Name(Ident),
}

// ------------------------------------------------------------------ expressions

/// An expression: a term, a timepoint, an arithmetic or boolean combination.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub span: Span,
    pub kind: ExprKind,
}

impl Expr {
    pub fn new(kind: ExprKind, span: Span) -> Expr {
        Expr { span, kind }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// `42`
    Integer(i64),
    /// `2.5`, kept as written (digits, one `.`, digits).
    Decimal(String),
    /// `true`, `false`
    Bool(bool),
    /// `infinity` (in ranges and bounds).
    Infinity,
    /// A name, maybe applied and maybe reached through a receiver.
    Ref(Ref),
    /// `start`, `end`, `start(label)`, `end(label)`.
    Timepoint(Timepoint),
    /// `duration`: `end - start` of the enclosing action.
    Duration,
    /// `not e`, `-e`
    Unary { op: UnaryOp, operand: Box<Expr> },
    /// `lhs OP rhs`
    Binary {
        op: BinaryOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// UP's `forall(T x) { e1; e2 }` / `exists(...) { ... }` in a condition:
    /// the conjunction of the body for all (some) bindings.
    Quantified {
        quantifier: Quantifier,
        params: Vec<Param>,
        body: Vec<Expr>,
    },
}

/// `name`, `name(args)`, `receiver.name`, `receiver.name(args)`.
///
/// A bare name is a variable, parameter, object, constant or 0-ary function;
/// `r.loc` reads the field `loc` of `r`'s type (the function `loc(r)`);
/// `Robot.loc(r)` names the field through the type. `args` is `None` without
/// parentheses, `Some(vec![])` for `f()`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ref {
    pub receiver: Option<Box<Expr>>,
    pub name: Ident,
    pub args: Option<Vec<Expr>>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Timepoint {
    /// `start`: of the enclosing action, or the origin at top level.
    Start,
    /// `end`: of the enclosing action, or the horizon at top level.
    End,
    /// `start(label)` of a labelled subtask.
    StartOf(Ident),
    /// `end(label)` of a labelled subtask.
    EndOf(Ident),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnaryOp {
    Not,
    Neg,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantifier {
    Forall,
    Exists,
}

/// Binary operators, loosest first: `implies`; `iff`; `or`, `xor`; `and`;
/// comparisons; `+`, `-`; `*`, `/`. All associate to the left except
/// `implies`. (`not` binds looser than comparisons, `-` tighter than `*`.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    Implies,
    Iff,
    Or,
    Xor,
    And,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    Add,
    Sub,
    Mul,
    Div,
}

impl BinaryOp {
    pub fn token(self) -> &'static str {
        match self {
            BinaryOp::Implies => "implies",
            BinaryOp::Iff => "iff",
            BinaryOp::Or => "or",
            BinaryOp::Xor => "xor",
            BinaryOp::And => "and",
            BinaryOp::Eq => "==",
            BinaryOp::Ne => "!=",
            BinaryOp::Lt => "<",
            BinaryOp::Le => "<=",
            BinaryOp::Gt => ">",
            BinaryOp::Ge => ">=",
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
        }
    }

    pub fn from_token(token: &str) -> Option<BinaryOp> {
        Some(match token {
            "implies" => BinaryOp::Implies,
            "iff" => BinaryOp::Iff,
            "or" => BinaryOp::Or,
            "xor" => BinaryOp::Xor,
            "and" => BinaryOp::And,
            "==" => BinaryOp::Eq,
            "!=" => BinaryOp::Ne,
            "<" => BinaryOp::Lt,
            "<=" => BinaryOp::Le,
            ">" => BinaryOp::Gt,
            ">=" => BinaryOp::Ge,
            "+" => BinaryOp::Add,
            "-" => BinaryOp::Sub,
            "*" => BinaryOp::Mul,
            "/" => BinaryOp::Div,
            _ => return None,
        })
    }

    /// Binding strength: higher binds tighter.
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Implies => 1,
            BinaryOp::Iff => 2,
            BinaryOp::Or | BinaryOp::Xor => 3,
            BinaryOp::And => 4,
            BinaryOp::Eq
            | BinaryOp::Ne
            | BinaryOp::Lt
            | BinaryOp::Le
            | BinaryOp::Gt
            | BinaryOp::Ge => 6,
            BinaryOp::Add | BinaryOp::Sub => 7,
            BinaryOp::Mul | BinaryOp::Div => 8,
        }
    }

    pub fn is_right_associative(self) -> bool {
        self == BinaryOp::Implies
    }

    pub fn is_comparison(self) -> bool {
        self.precedence() == 6
    }
}

impl UnaryOp {
    /// `not` sits between `and` and the comparisons; `-` above `*`.
    pub fn precedence(self) -> u8 {
        match self {
            UnaryOp::Not => 5,
            UnaryOp::Neg => 9,
        }
    }
}

// ------------------------------------------------------------------ spans

/// Visits every span of a node, e.g. to erase them before comparing syntax.
pub trait SpanMut {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span));

    /// A copy whose spans are all [`Span::DUMMY`].
    fn without_spans(&self) -> Self
    where
        Self: Clone + Sized,
    {
        let mut copy = self.clone();
        copy.for_each_span_mut(&mut |s| *s = Span::DUMMY);
        copy
    }
}

impl SpanMut for Span {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        f(self)
    }
}

impl<T: SpanMut> SpanMut for Option<T> {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        if let Some(x) = self {
            x.for_each_span_mut(f)
        }
    }
}

impl<T: SpanMut> SpanMut for Vec<T> {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        for x in self {
            x.for_each_span_mut(f)
        }
    }
}

impl<T: SpanMut> SpanMut for Box<T> {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        (**self).for_each_span_mut(f)
    }
}

/// `impl SpanMut` for a struct by visiting the listed fields.
macro_rules! span_fields {
    ($($ty:ident { $($field:ident),* })*) => {$(
        impl SpanMut for $ty {
            fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
                $(self.$field.for_each_span_mut(f);)*
            }
        }
    )*};
}

span_fields! {
    Ident { span }
    Document { items, comments }
    Comment { span }
    TypeDecl { span, name, parent, fields }
    InstanceDecl { span, ty, names }
    FunctionDecl { span, ty, name, params, default }
    TypeRef { span, kind }
    Range { span, lower, upper }
    Param { span, ty, name }
    ActionDecl { span, name, params, annotations, body }
    Duration { span, kind }
    DurationBound { value }
    LocalDecl { span, ty, names }
    Decomposition { span, body }
    Statement { span, kind }
    Timing { annotation }
    TemporalAnnotation { span, kind }
    Assertion { timing, kind }
    SubtaskStatement { timing, task }
    Subtask { span, label, name, args }
    Block { timing, body }
    TemporalConstraint { lhs, rhs }
    ContingentConstraint { target, source, min, max }
    Forall { params, body }
    When { annotation, condition, body }
    Annotation { span, entries }
    Expr { span, kind }
    Ref { receiver, name, args }
}

impl SpanMut for Item {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            Item::Type(d) => d.for_each_span_mut(f),
            Item::Instance(d) => d.for_each_span_mut(f),
            Item::Function(d) => d.for_each_span_mut(f),
            Item::Action(d) => d.for_each_span_mut(f),
            Item::Statement(s) => s.for_each_span_mut(f),
        }
    }
}

impl SpanMut for TypeRefKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            TypeRefKind::Boolean => {}
            TypeRefKind::Integer(r) | TypeRefKind::Float(r) => r.for_each_span_mut(f),
            TypeRefKind::Named(name) => name.for_each_span_mut(f),
            TypeRefKind::Union(names) => names.for_each_span_mut(f),
        }
    }
}

impl SpanMut for ActionItem {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            ActionItem::Duration(d) => d.for_each_span_mut(f),
            ActionItem::Motivated(span) => f(span),
            ActionItem::Local(l) => l.for_each_span_mut(f),
            ActionItem::Decomposition(d) => d.for_each_span_mut(f),
            ActionItem::Statement(s) => s.for_each_span_mut(f),
        }
    }
}

impl SpanMut for DurationKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            DurationKind::Fixed(e) => e.for_each_span_mut(f),
            DurationKind::Uncontrollable { min, max } => {
                min.for_each_span_mut(f);
                max.for_each_span_mut(f);
            }
            DurationKind::Bounded { min, max } => {
                min.for_each_span_mut(f);
                max.for_each_span_mut(f);
            }
        }
    }
}

impl SpanMut for MethodItem {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            MethodItem::Local(l) => l.for_each_span_mut(f),
            MethodItem::Statement(s) => s.for_each_span_mut(f),
        }
    }
}

impl SpanMut for StatementKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            StatementKind::Assertion(a) => a.for_each_span_mut(f),
            StatementKind::Subtask(s) => s.for_each_span_mut(f),
            StatementKind::Block(b) => b.for_each_span_mut(f),
            StatementKind::TemporalConstraint(c) => c.for_each_span_mut(f),
            StatementKind::ContingentConstraint(c) => c.for_each_span_mut(f),
            StatementKind::Forall(x) => x.for_each_span_mut(f),
            StatementKind::When(w) => w.for_each_span_mut(f),
            StatementKind::Goal(g) => g.for_each_span_mut(f),
            StatementKind::Annotation(a) => a.for_each_span_mut(f),
        }
    }
}

impl SpanMut for TemporalAnnotationKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            TemporalAnnotationKind::All => {}
            TemporalAnnotationKind::At(e) => e.for_each_span_mut(f),
            TemporalAnnotationKind::Interval { start, end, .. } => {
                start.for_each_span_mut(f);
                end.for_each_span_mut(f);
            }
        }
    }
}

impl SpanMut for AssertionKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            AssertionKind::Equality { lhs, rhs } | AssertionKind::Inequality { lhs, rhs } => {
                lhs.for_each_span_mut(f);
                rhs.for_each_span_mut(f);
            }
            AssertionKind::Transition { lhs, from, to } => {
                lhs.for_each_span_mut(f);
                from.for_each_span_mut(f);
                to.for_each_span_mut(f);
            }
            AssertionKind::Assign { lhs, value } => {
                lhs.for_each_span_mut(f);
                value.for_each_span_mut(f);
            }
            AssertionKind::Change { lhs, amount, .. } => {
                lhs.for_each_span_mut(f);
                amount.for_each_span_mut(f);
            }
            AssertionKind::Membership { lhs, values } => {
                lhs.for_each_span_mut(f);
                values.for_each_span_mut(f);
            }
            AssertionKind::BoolTerm(e) => e.for_each_span_mut(f),
        }
    }
}

impl SpanMut for TaskGroup {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            TaskGroup::Task(t) => t.for_each_span_mut(f),
            TaskGroup::Ordered { span, members } | TaskGroup::Unordered { span, members } => {
                f(span);
                members.for_each_span_mut(f);
            }
        }
    }
}

impl SpanMut for AnnotationEntry {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            AnnotationEntry::ObservationConditions {
                span,
                timepoint,
                conditions,
            } => {
                f(span);
                timepoint.for_each_span_mut(f);
                conditions.for_each_span_mut(f);
            }
            AnnotationEntry::Dispatchable { span, timepoints } => {
                f(span);
                timepoints.for_each_span_mut(f);
            }
            AnnotationEntry::Value(v) => v.for_each_span_mut(f),
        }
    }
}

impl SpanMut for AnnotationValue {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            AnnotationValue::Text { span, .. } => f(span),
            AnnotationValue::Literal(e) => e.for_each_span_mut(f),
            AnnotationValue::Name(n) => n.for_each_span_mut(f),
        }
    }
}

impl SpanMut for ExprKind {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            ExprKind::Integer(_)
            | ExprKind::Decimal(_)
            | ExprKind::Bool(_)
            | ExprKind::Infinity
            | ExprKind::Duration => {}
            ExprKind::Ref(r) => r.for_each_span_mut(f),
            ExprKind::Timepoint(t) => t.for_each_span_mut(f),
            ExprKind::Unary { operand, .. } => operand.for_each_span_mut(f),
            ExprKind::Binary { lhs, rhs, .. } => {
                lhs.for_each_span_mut(f);
                rhs.for_each_span_mut(f);
            }
            ExprKind::Quantified { params, body, .. } => {
                params.for_each_span_mut(f);
                body.for_each_span_mut(f);
            }
        }
    }
}

impl SpanMut for Timepoint {
    fn for_each_span_mut(&mut self, f: &mut dyn FnMut(&mut Span)) {
        match self {
            Timepoint::Start | Timepoint::End => {}
            Timepoint::StartOf(l) | Timepoint::EndOf(l) => l.for_each_span_mut(f),
        }
    }
}

/// Words of the language: never names of declared things.
pub const KEYWORDS: &[&str] = &[
    "action",
    "all",
    "and",
    "boolean",
    "constant",
    "consumable",
    "contains",
    "duration",
    "end",
    "exists",
    "false",
    "float",
    "fluent",
    "forall",
    "function",
    "goal",
    "iff",
    "implies",
    "infinity",
    "instance",
    "integer",
    "motivated",
    "not",
    "or",
    "ordered",
    "predicate",
    "producible",
    "replenishable",
    "reusable",
    "start",
    "true",
    "type",
    "unordered",
    "variable",
    "when",
    "with",
    "xor",
];

/// Whether `word` is reserved (see [`KEYWORDS`]).
pub fn is_keyword(word: &str) -> bool {
    let Some(letter) = word.bytes().next().filter(u8::is_ascii_lowercase) else {
        return false;
    };
    let (from, to) = KEYWORDS_BY_LETTER[(letter - b'a') as usize];
    // Comparing lengths first spares nearly every string comparison.
    KEYWORDS[from as usize..to as usize]
        .iter()
        .any(|k| k.len() == word.len() && *k == word)
}

/// For each letter `a`..`z`, the range of [`KEYWORDS`] starting with it
/// (they are sorted).
static KEYWORDS_BY_LETTER: [(u8, u8); 26] = {
    let mut ranges = [(0u8, 0u8); 26];
    let mut i = 0;
    while i < KEYWORDS.len() {
        let letter = (KEYWORDS[i].as_bytes()[0] - b'a') as usize;
        if ranges[letter].1 == 0 {
            ranges[letter].0 = i as u8;
        }
        ranges[letter].1 = i as u8 + 1;
        i += 1;
    }
    ranges
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keywords_are_sorted_by_letter() {
        assert!(KEYWORDS.windows(2).all(|w| w[0] < w[1]));
        assert!(KEYWORDS.iter().all(|k| is_keyword(k)));
        assert!(!is_keyword("in") && !is_keyword("use") && !is_keyword("starting"));
        for word in [
            "", "a", "actions", "en", "ends", "Start", "_all", "zero", "x_or",
        ] {
            assert!(!is_keyword(word), "{word}");
        }
    }
}
