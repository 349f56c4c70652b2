//! The typed model: types, instances, state variables, rigid relations and
//! constant functions, tasks, action templates, methods and the initial
//! chronicle φ0 (the seed's "Example" slides: domain objects, state variables,
//! rigid relations, primitives, tasks, methods, initial chronicle).

use std::fmt;

use serde::Serialize;

use crate::annotation::{AnnotatedChronicle, ExecutionAnnotation};
use crate::chronicle::{Chronicle, TimepointKind};
use crate::hash::FastMap;
use crate::id::{ActionId, ConstantId, MethodId, ObjectId, StateVarId, TaskId, TypeId};
use crate::template::{ActionTemplate, Duration, Method, Task};
use crate::term::Value;

/// The type of a value: of a variable, of a state variable, of a parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ValueType {
    /// The instances of a declared or disjunctive type (through inheritance).
    Object(TypeId),
    /// `{false, true}`.
    Boolean,
    /// The integers in `[min, max]`; a missing bound is unbounded.
    Integer {
        /// Least value, if bounded below.
        min: Option<i64>,
        /// Greatest value, if bounded above.
        max: Option<i64>,
    },
    /// The reals in `[min, max]`; a missing bound is unbounded. Real values are
    /// declared (numeric fluents) but no term holds one: no finite domain.
    Real {
        /// Least value, if bounded below.
        min: Option<f64>,
        /// Greatest value, if bounded above.
        max: Option<f64>,
    },
}

impl ValueType {
    /// An integer type with no bounds (ANML `integer`).
    pub const INTEGER: ValueType = ValueType::Integer {
        min: None,
        max: None,
    };
}

/// What a type is.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TypeKind {
    /// `type T < Parent;`: a declared type with at most one parent (single
    /// inheritance). Its instances are the objects declared of it or of a
    /// descendant.
    Declared {
        /// The parent, if any.
        parent: Option<TypeId>,
    },
    /// `(A or B)`: the union of declared types (the seed's `Docks ∪ Waypoints`).
    /// Its members are declared types, sorted, without duplicates, at least two.
    Union {
        /// The declared types whose instances the union gathers.
        members: Vec<TypeId>,
    },
}

/// A type of objects.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Type {
    /// The declared name; a union is named `(A or B)`.
    pub name: String,
    /// Declared or disjunctive.
    pub kind: TypeKind,
    /// The `with { ... }` fields declared on this type itself (inherited ones
    /// are found through [`Model::field`]).
    pub fields: Vec<Field>,
}

/// A `with` field of a type: `type Robot with { variable Loc location; };`
/// declares `location` as a state variable parameterised by its owner, read
/// `r.location` or `Robot.location(r)`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Field {
    /// The field name (`location`).
    pub name: String,
    /// The state variable or constant it declares; its first parameter is the owner.
    pub symbol: Symbol,
}

/// A function symbol: a state variable (varies over time) or a constant
/// (rigid: a relation or function fixed by the problem's definitions).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Symbol {
    /// A fluent: `fluent`, `function`, `variable`, `predicate`.
    StateVariable(StateVarId),
    /// A rigid relation or constant function: `constant`.
    Constant(ConstantId),
}

/// An instance: `instance Robot r1;`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Object {
    /// The instance name.
    pub name: String,
    /// Its declared (never disjunctive) type.
    pub type_id: TypeId,
}

/// A typed parameter of a state variable, constant or task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Parameter {
    /// The parameter name, for messages.
    pub name: String,
    /// The type of its values.
    pub value_type: ValueType,
}

impl Parameter {
    /// A parameter named `name` of type `value_type`.
    pub fn new(name: impl Into<String>, value_type: ValueType) -> Parameter {
        Parameter {
            name: name.into(),
            value_type,
        }
    }
}

/// A state variable symbol: `loc(r) ∈ Docks ∪ Waypoints for r ∈ Robots` is
/// `StateVariable { name: "loc", parameters: [r: Robots], value_type: Object(Docks ∪ Waypoints) }`.
/// Its value changes over time; temporal assertions say how.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StateVariable {
    /// The declared name (`loc`, or the field name `location`).
    pub name: String,
    /// The type whose `with` block declares it, if it is a field.
    pub owner: Option<TypeId>,
    /// The parameters; for a field the first one is the owner (named `self`).
    pub parameters: Vec<Parameter>,
    /// The type of its values.
    pub value_type: ValueType,
}

/// One row of a constant's table: `travel_time(A, B) := 10;` is
/// `TableRow { args: [A, B], value: 10 }`, `adjacent(d1, w1) := true;` is
/// `TableRow { args: [d1, w1], value: true }`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct TableRow {
    /// The arguments.
    pub args: Vec<Value>,
    /// The value of the constant at these arguments.
    pub value: Value,
}

/// A rigid relation or constant function (`constant boolean adjacent(docks d,
/// waypoints w);`, `constant integer travel_time(L a, L b);`, a `constant`
/// field such as `k.attached`). Its value is given by its table, defined by the
/// problem: at arguments with no row it has no value, so a table constraint on
/// them fails (the seed's rigid relations are the rows whose value is `true`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Constant {
    /// The declared name.
    pub name: String,
    /// The type whose `with` block declares it, if it is a field.
    pub owner: Option<TypeId>,
    /// The parameters; for a field the first one is the owner (named `self`).
    pub parameters: Vec<Parameter>,
    /// The type of its values (`Boolean` for a relation).
    pub value_type: ValueType,
    /// The rows, sorted by arguments, at most one per argument tuple.
    rows: Vec<TableRow>,
}

impl Constant {
    /// The table's rows, sorted by arguments.
    pub fn rows(&self) -> &[TableRow] {
        &self.rows
    }

    /// The value at `args`, if the table defines one.
    pub fn value(&self, args: &[Value]) -> Option<Value> {
        self.rows
            .binary_search_by(|row| row.args.as_slice().cmp(args))
            .ok()
            .map(|i| self.rows[i].value)
    }
}

/// The namespaces in which a name must be unique.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Namespace {
    /// Types.
    Type,
    /// Instances.
    Object,
    /// Top-level state variables and constants (one namespace: `loc(r)` must
    /// name one of them).
    Function,
    /// Tasks.
    Task,
    /// Action templates.
    Action,
}

impl Namespace {
    /// How many namespaces there are.
    const COUNT: usize = 5;

    /// A distinct index below [`Namespace::COUNT`].
    fn index(self) -> usize {
        match self {
            Namespace::Type => 0,
            Namespace::Object => 1,
            Namespace::Function => 2,
            Namespace::Task => 3,
            Namespace::Action => 4,
        }
    }
}

impl fmt::Display for Namespace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Namespace::Type => "type",
            Namespace::Object => "instance",
            Namespace::Function => "function",
            Namespace::Task => "task",
            Namespace::Action => "action",
        })
    }
}

/// Why the model refused an addition. Lowering turns these into diagnostics
/// with the source spans it keeps; the model knows no source text.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// The name is taken in its namespace (find the earlier one with the
    /// `*_by_name` lookups).
    Redeclared {
        /// Where the name clashes.
        namespace: Namespace,
        /// The name.
        name: String,
    },
    /// The type (or one of its ancestors) already has a field of this name.
    RedeclaredField {
        /// The type the new field was declared on.
        owner: TypeId,
        /// The field name.
        name: String,
        /// The field that has the name already.
        existing: Symbol,
    },
    /// A disjunctive type where only a declared one fits: as a parent, as the
    /// type of an instance, as the owner of a field.
    NotDeclared(TypeId),
    /// A constant's definition with the wrong number of arguments.
    Arity {
        /// The constant.
        constant: ConstantId,
        /// Its number of parameters.
        expected: usize,
        /// The number of arguments given.
        found: usize,
    },
    /// A value outside the type it must have (an argument of a constant's
    /// definition, or its value). `position` is the argument index, or `None`
    /// for the defined value.
    WrongType {
        /// The constant.
        constant: ConstantId,
        /// Which argument, or `None` for the value.
        position: Option<usize>,
        /// The offending value.
        value: Value,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Redeclared { namespace, name } => {
                write!(f, "{namespace} `{name}` is declared twice")
            }
            ModelError::RedeclaredField { name, .. } => {
                write!(f, "field `{name}` is declared twice")
            }
            ModelError::NotDeclared(_) => f.write_str("a disjunctive type cannot be used here"),
            ModelError::Arity {
                expected, found, ..
            } => write!(f, "expected {expected} arguments, found {found}"),
            ModelError::WrongType { position, .. } => match position {
                Some(i) => write!(f, "argument {} has the wrong type", i + 1),
                None => f.write_str("the value has the wrong type"),
            },
        }
    }
}

impl std::error::Error for ModelError {}

/// The whole lowered model: a planning domain and its problem. The arenas only
/// grow, so ids stay valid; names are unique per [`Namespace`].
#[derive(Clone, Debug, Serialize)]
pub struct Model {
    types: Vec<Type>,
    objects: Vec<Object>,
    state_variables: Vec<StateVariable>,
    constants: Vec<Constant>,
    tasks: Vec<Task>,
    actions: Vec<ActionTemplate>,
    methods: Vec<Method>,
    /// φ0: the initial chronicle. Its `start` is time 0 (absolute times such as
    /// `[10]` are `start + 10`), its `end` the end of the plan.
    problem: Chronicle,
    /// Annotations for the executive, by chronicle (absent from JSON when none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    execution_annotations: Vec<(AnnotatedChronicle, ExecutionAnnotation)>,
    /// The index of each name, one table per [`Namespace`] (by
    /// [`Namespace::index`]).
    #[serde(skip)]
    names: [FastMap<String, usize>; Namespace::COUNT],
    #[serde(skip)]
    functions: FastMap<String, Symbol>,
    #[serde(skip)]
    unions: FastMap<Vec<TypeId>, TypeId>,
}

impl Default for Model {
    fn default() -> Self {
        Model::new()
    }
}

impl Model {
    /// An empty model whose problem is an empty chronicle.
    pub fn new() -> Model {
        Model {
            types: Vec::new(),
            objects: Vec::new(),
            state_variables: Vec::new(),
            constants: Vec::new(),
            tasks: Vec::new(),
            actions: Vec::new(),
            methods: Vec::new(),
            problem: Chronicle::new(),
            execution_annotations: Vec::new(),
            names: Default::default(),
            functions: FastMap::default(),
            unions: FastMap::default(),
        }
    }

    fn claim(&mut self, namespace: Namespace, name: &str, index: usize) -> Result<(), ModelError> {
        let names = &mut self.names[namespace.index()];
        if names.contains_key(name) {
            return Err(ModelError::Redeclared {
                namespace,
                name: name.to_string(),
            });
        }
        names.insert(name.to_string(), index);
        Ok(())
    }

    fn lookup(&self, namespace: Namespace, name: &str) -> Option<usize> {
        self.names[namespace.index()].get(name).copied()
    }

    // ----- types -----

    /// All types, declared and disjunctive, indexed by [`TypeId`].
    pub fn types(&self) -> &[Type] {
        &self.types
    }

    /// The type `id`.
    pub fn type_(&self, id: TypeId) -> &Type {
        &self.types[id.index()]
    }

    /// Declares `type name < parent;`.
    pub fn add_type(&mut self, name: &str, parent: Option<TypeId>) -> Result<TypeId, ModelError> {
        if let Some(p) = parent {
            self.declared(p)?;
        }
        let id = TypeId::from_index(self.types.len());
        self.claim(Namespace::Type, name, id.index())?;
        self.types.push(Type {
            name: name.to_string(),
            kind: TypeKind::Declared { parent },
            fields: Vec::new(),
        });
        Ok(id)
    }

    /// The declared type named `name`.
    pub fn type_by_name(&self, name: &str) -> Option<TypeId> {
        self.lookup(Namespace::Type, name).map(TypeId::from_index)
    }

    /// The disjunctive type `(A or B ...)` of `members` (unions among them are
    /// flattened). Interned: the same set of declared types gives the same id; a
    /// single declared type is returned as itself.
    pub fn union_type(&mut self, members: &[TypeId]) -> TypeId {
        let mut flat: Vec<TypeId> = Vec::new();
        for &m in members {
            match &self.types[m.index()].kind {
                TypeKind::Declared { .. } => flat.push(m),
                TypeKind::Union { members } => flat.extend(members.iter().copied()),
            }
        }
        flat.sort();
        flat.dedup();
        if flat.len() == 1 {
            return flat[0];
        }
        if let Some(&id) = self.unions.get(&flat) {
            return id;
        }
        let name = format!(
            "({})",
            flat.iter()
                .map(|m| self.types[m.index()].name.as_str())
                .collect::<Vec<_>>()
                .join(" or ")
        );
        let id = TypeId::from_index(self.types.len());
        self.types.push(Type {
            name,
            kind: TypeKind::Union {
                members: flat.clone(),
            },
            fields: Vec::new(),
        });
        self.unions.insert(flat, id);
        id
    }

    fn declared(&self, id: TypeId) -> Result<(), ModelError> {
        match self.types[id.index()].kind {
            TypeKind::Declared { .. } => Ok(()),
            TypeKind::Union { .. } => Err(ModelError::NotDeclared(id)),
        }
    }

    /// The parent of a declared type (`None` for a root or a union).
    pub fn parent(&self, id: TypeId) -> Option<TypeId> {
        match self.types[id.index()].kind {
            TypeKind::Declared { parent } => parent,
            TypeKind::Union { .. } => None,
        }
    }

    /// Whether every instance of `sub` is an instance of `sup`: `sub` is `sup`
    /// or a descendant of it, a union all of whose members are, or a type
    /// contained in some member of the union `sup`.
    pub fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        if sub == sup {
            return true;
        }
        if let TypeKind::Union { members } = &self.types[sub.index()].kind {
            return members.iter().all(|&m| self.is_subtype(m, sup));
        }
        if let TypeKind::Union { members } = &self.types[sup.index()].kind {
            return members.iter().any(|&m| self.is_subtype(sub, m));
        }
        let mut current = self.parent(sub);
        while let Some(t) = current {
            if t == sup {
                return true;
            }
            current = self.parent(t);
        }
        false
    }

    /// The instances of `ty`, its descendants and (for a union) its members, by id.
    pub fn instances_of(&self, ty: TypeId) -> Vec<ObjectId> {
        (0..self.objects.len())
            .map(ObjectId::from_index)
            .filter(|&o| self.is_subtype(self.objects[o.index()].type_id, ty))
            .collect()
    }

    /// The field `name` of `ty`, declared on it or inherited from an ancestor;
    /// for a union, the field all members resolve to the same symbol.
    pub fn field(&self, ty: TypeId, name: &str) -> Option<Symbol> {
        match &self.types[ty.index()].kind {
            TypeKind::Union { members } => {
                let mut found = None;
                for &m in members {
                    let s = self.field(m, name)?;
                    if found.is_some_and(|f| f != s) {
                        return None;
                    }
                    found = Some(s);
                }
                found
            }
            TypeKind::Declared { .. } => {
                let mut current = Some(ty);
                while let Some(t) = current {
                    if let Some(f) = self.types[t.index()].fields.iter().find(|f| f.name == name) {
                        return Some(f.symbol);
                    }
                    current = self.parent(t);
                }
                None
            }
        }
    }

    /// Whether `value` is a value of `value_type` (integers fit bounded integer
    /// and real types when inside the bounds).
    pub fn has_type(&self, value: Value, value_type: &ValueType) -> bool {
        match (value, value_type) {
            (Value::Object(o), ValueType::Object(t)) => {
                self.is_subtype(self.objects[o.index()].type_id, *t)
            }
            (Value::Bool(_), ValueType::Boolean) => true,
            (Value::Int(i), ValueType::Integer { min, max }) => {
                min.is_none_or(|m| m <= i) && max.is_none_or(|m| i <= m)
            }
            (Value::Int(i), ValueType::Real { min, max }) => {
                let x = i as f64;
                min.is_none_or(|m| m <= x) && max.is_none_or(|m| x <= m)
            }
            _ => false,
        }
    }

    /// The finite set of values of `value_type`, sorted, or `None` if it is
    /// infinite (an unbounded integer type, a real type).
    pub fn domain(&self, value_type: &ValueType) -> Option<Vec<Value>> {
        match value_type {
            ValueType::Object(t) => Some(
                self.instances_of(*t)
                    .into_iter()
                    .map(Value::Object)
                    .collect(),
            ),
            ValueType::Boolean => Some(vec![Value::Bool(false), Value::Bool(true)]),
            ValueType::Integer {
                min: Some(lo),
                max: Some(hi),
            } => Some((*lo..=*hi).map(Value::Int).collect()),
            ValueType::Integer { .. } | ValueType::Real { .. } => None,
        }
    }

    // ----- objects -----

    /// All instances, indexed by [`ObjectId`].
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// The instance `id`.
    pub fn object(&self, id: ObjectId) -> &Object {
        &self.objects[id.index()]
    }

    /// Declares `instance type_id name;`.
    pub fn add_object(&mut self, name: &str, type_id: TypeId) -> Result<ObjectId, ModelError> {
        self.declared(type_id)?;
        let id = ObjectId::from_index(self.objects.len());
        self.claim(Namespace::Object, name, id.index())?;
        self.objects.push(Object {
            name: name.to_string(),
            type_id,
        });
        Ok(id)
    }

    /// The instance named `name`.
    pub fn object_by_name(&self, name: &str) -> Option<ObjectId> {
        self.lookup(Namespace::Object, name)
            .map(ObjectId::from_index)
    }

    // ----- functions -----

    fn owned_parameters(
        &self,
        owner: Option<TypeId>,
        name: &str,
        parameters: Vec<Parameter>,
    ) -> Result<Vec<Parameter>, ModelError> {
        match owner {
            None => Ok(parameters),
            Some(t) => {
                self.declared(t)?;
                if let Some(existing) = self.field(t, name) {
                    return Err(ModelError::RedeclaredField {
                        owner: t,
                        name: name.to_string(),
                        existing,
                    });
                }
                let mut all = vec![Parameter::new("self", ValueType::Object(t))];
                all.extend(parameters);
                Ok(all)
            }
        }
    }

    fn register(
        &mut self,
        owner: Option<TypeId>,
        name: &str,
        symbol: Symbol,
    ) -> Result<(), ModelError> {
        match owner {
            None => {
                if self.functions.contains_key(name) {
                    return Err(ModelError::Redeclared {
                        namespace: Namespace::Function,
                        name: name.to_string(),
                    });
                }
                self.functions.insert(name.to_string(), symbol);
                Ok(())
            }
            Some(t) => {
                self.types[t.index()].fields.push(Field {
                    name: name.to_string(),
                    symbol,
                });
                Ok(())
            }
        }
    }

    /// All state variables, indexed by [`StateVarId`].
    pub fn state_variables(&self) -> &[StateVariable] {
        &self.state_variables
    }

    /// The state variable `id`.
    pub fn state_variable(&self, id: StateVarId) -> &StateVariable {
        &self.state_variables[id.index()]
    }

    /// Declares a state variable. With `owner: Some(T)` it is the field `name` of
    /// `T` (`type T with { variable V name(params); }`) and the owner is
    /// prepended to `parameters` as `self: T`; without, a top-level fluent.
    pub fn add_state_variable(
        &mut self,
        name: &str,
        owner: Option<TypeId>,
        parameters: Vec<Parameter>,
        value_type: ValueType,
    ) -> Result<StateVarId, ModelError> {
        let parameters = self.owned_parameters(owner, name, parameters)?;
        let id = StateVarId::from_index(self.state_variables.len());
        self.register(owner, name, Symbol::StateVariable(id))?;
        self.state_variables.push(StateVariable {
            name: name.to_string(),
            owner,
            parameters,
            value_type,
        });
        Ok(id)
    }

    /// All constants, indexed by [`ConstantId`].
    pub fn constants(&self) -> &[Constant] {
        &self.constants
    }

    /// The constant `id`.
    pub fn constant(&self, id: ConstantId) -> &Constant {
        &self.constants[id.index()]
    }

    /// Declares a rigid relation or constant function, with an empty table. With
    /// `owner: Some(T)` it is the field `name` of `T`, the owner prepended to
    /// `parameters` as `self: T`.
    pub fn add_constant(
        &mut self,
        name: &str,
        owner: Option<TypeId>,
        parameters: Vec<Parameter>,
        value_type: ValueType,
    ) -> Result<ConstantId, ModelError> {
        let parameters = self.owned_parameters(owner, name, parameters)?;
        let id = ConstantId::from_index(self.constants.len());
        self.register(owner, name, Symbol::Constant(id))?;
        self.constants.push(Constant {
            name: name.to_string(),
            owner,
            parameters,
            value_type,
            rows: Vec::new(),
        });
        Ok(id)
    }

    /// Defines `constant(args) := value`, checking arity and types. Returns the
    /// value it replaces, if the row was defined already.
    pub fn define_constant(
        &mut self,
        constant: ConstantId,
        args: Vec<Value>,
        value: Value,
    ) -> Result<Option<Value>, ModelError> {
        let c = &self.constants[constant.index()];
        if args.len() != c.parameters.len() {
            return Err(ModelError::Arity {
                constant,
                expected: c.parameters.len(),
                found: args.len(),
            });
        }
        for (i, (a, p)) in args.iter().zip(&c.parameters).enumerate() {
            if !self.has_type(*a, &p.value_type) {
                return Err(ModelError::WrongType {
                    constant,
                    position: Some(i),
                    value: *a,
                });
            }
        }
        if !self.has_type(value, &c.value_type) {
            return Err(ModelError::WrongType {
                constant,
                position: None,
                value,
            });
        }
        let rows = &mut self.constants[constant.index()].rows;
        // Definitions usually come in order: a row past the last one is appended.
        if rows.last().is_none_or(|last| last.args < args) {
            rows.push(TableRow { args, value });
            return Ok(None);
        }
        match rows.binary_search_by(|row| row.args.cmp(&args)) {
            Ok(i) => Ok(Some(std::mem::replace(&mut rows[i].value, value))),
            Err(i) => {
                rows.insert(i, TableRow { args, value });
                Ok(None)
            }
        }
    }

    /// The top-level state variable or constant named `name` (fields are found
    /// with [`Model::field`]).
    pub fn function_by_name(&self, name: &str) -> Option<Symbol> {
        self.functions.get(name).copied()
    }

    // ----- tasks, actions, methods -----

    /// All task symbols, indexed by [`TaskId`].
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// The task `id`.
    pub fn task(&self, id: TaskId) -> &Task {
        &self.tasks[id.index()]
    }

    /// Declares a task symbol. In ANML every action declares the task of its
    /// name; each of its `:decomposition`s is a method of that task.
    pub fn add_task(
        &mut self,
        name: &str,
        parameters: Vec<Parameter>,
    ) -> Result<TaskId, ModelError> {
        let id = TaskId::from_index(self.tasks.len());
        self.claim(Namespace::Task, name, id.index())?;
        self.tasks.push(Task {
            name: name.to_string(),
            parameters,
        });
        Ok(id)
    }

    /// The task named `name`.
    pub fn task_by_name(&self, name: &str) -> Option<TaskId> {
        self.lookup(Namespace::Task, name).map(TaskId::from_index)
    }

    /// All action templates, indexed by [`ActionId`].
    pub fn actions(&self) -> &[ActionTemplate] {
        &self.actions
    }

    /// The action template `id`.
    pub fn action(&self, id: ActionId) -> &ActionTemplate {
        &self.actions[id.index()]
    }

    /// Adds an action template. Its end timepoint is made contingent if its
    /// duration is a contingent link, controllable otherwise.
    pub fn add_action(&mut self, mut action: ActionTemplate) -> Result<ActionId, ModelError> {
        let id = ActionId::from_index(self.actions.len());
        self.claim(Namespace::Action, &action.name, id.index())?;
        let end = action.chronicle.end;
        action.chronicle.timepoints[end.index()].kind = match action.duration {
            Duration::Contingent { .. } => TimepointKind::Contingent,
            Duration::Requirement { .. } => TimepointKind::Controllable,
        };
        self.actions.push(action);
        Ok(id)
    }

    /// The action template named `name`.
    pub fn action_by_name(&self, name: &str) -> Option<ActionId> {
        self.lookup(Namespace::Action, name)
            .map(ActionId::from_index)
    }

    /// The action templates that accomplish `task` directly.
    pub fn actions_of(&self, task: TaskId) -> impl Iterator<Item = ActionId> + '_ {
        (0..self.actions.len())
            .map(ActionId::from_index)
            .filter(move |a| self.actions[a.index()].task == task)
    }

    /// All methods, indexed by [`MethodId`].
    pub fn methods(&self) -> &[Method] {
        &self.methods
    }

    /// The method `id`.
    pub fn method(&self, id: MethodId) -> &Method {
        &self.methods[id.index()]
    }

    /// Adds a method (one `:decomposition` of an action). Its end timepoint
    /// is the action's end: contingent if the action's duration is.
    pub fn add_method(&mut self, mut method: Method) -> MethodId {
        let id = MethodId::from_index(self.methods.len());
        let end = method.chronicle.end;
        method.chronicle.timepoints[end.index()].kind = self.actions[method.action.index()]
            .chronicle
            .timepoint(self.actions[method.action.index()].chronicle.end)
            .kind;
        self.methods.push(method);
        id
    }

    /// The methods that refine `task`.
    pub fn methods_of(&self, task: TaskId) -> impl Iterator<Item = MethodId> + '_ {
        (0..self.methods.len())
            .map(MethodId::from_index)
            .filter(move |m| self.methods[m.index()].task == task)
    }

    /// Whether the action has no method: it is a primitive, not refined further.
    pub fn is_primitive(&self, action: ActionId) -> bool {
        !self.methods.iter().any(|m| m.action == action)
    }

    // ----- the problem -----

    /// φ0, the initial chronicle: initial state and exogenous events in
    /// `supported`, goals in `assertions`, the initial task network in `tasks`.
    /// Its `start` is time 0 (an absolute time `[10]` is `start + 10`), its
    /// `end` the end of the plan.
    pub fn problem(&self) -> &Chronicle {
        &self.problem
    }

    /// φ0, for lowering to fill.
    pub fn problem_mut(&mut self) -> &mut Chronicle {
        &mut self.problem
    }

    // ----- annotations for the executive -----

    /// The POSTNU annotations (observation conditions, dispatchable
    /// timepoints), each with the chronicle whose ids it uses.
    pub fn execution_annotations(&self) -> &[(AnnotatedChronicle, ExecutionAnnotation)] {
        &self.execution_annotations
    }

    /// Records an annotation of chronicle `owner`.
    pub fn add_execution_annotation(
        &mut self,
        owner: AnnotatedChronicle,
        annotation: ExecutionAnnotation,
    ) {
        self.execution_annotations.push((owner, annotation));
    }
}
