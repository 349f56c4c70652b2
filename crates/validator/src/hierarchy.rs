//! Tasks and their refinements: every task of φ0 and of every method
//! instance is refined by exactly one action of its task symbol, with the
//! task's arguments and over the task's interval (FAPE's semantics: a task
//! and its refining action share start and end); a refinement by a method is
//! an instance of that method's chronicle, whose own tasks are refined in
//! turn. The plan's hierarchy says which action refines which task; tasks it
//! does not cover (a plan in IPC text, the tasks of a method instance inserted
//! to support a condition) are matched to an unused action that fits. Also:
//! every action φ0 lists is in the plan, an action with decompositions is
//! refined by one of its methods, and every `motivated` action refines a task.

use chronicle::{Model, Printer, Value};

use crate::findings::{Findings, Origin};
use crate::ground::{Ids, Instance, Lookup, Template, call_text};
use crate::input::{PlanInput, Refinement, TaskNode};
use crate::instances::SharedTimepoints;
use crate::report::{Failure, FailureKind, Subject};

/// Which action refines which task.
pub(crate) struct Refinements {
    /// Per instance: the instance refining each task of its chronicle.
    slots: Vec<Vec<Option<usize>>>,
}

impl Refinements {
    /// The timepoints shared between a task and the action refining it.
    pub(crate) fn shared(&self, instances: &[Instance<'_>]) -> SharedTimepoints {
        let mut out = SharedTimepoints::new();
        for (i, slots) in self.slots.iter().enumerate() {
            for (k, j) in slots.iter().enumerate() {
                if let Some(j) = j {
                    let task = &instances[i].chronicle.tasks[k];
                    for t in [task.start, task.end] {
                        out.insert((i, t), instances[*j].subject.clone());
                    }
                }
            }
        }
        out
    }
}

struct Matcher<'a, 'm> {
    model: &'m Model,
    instances: &'a [Instance<'m>],
    /// The instances the plan's action ids name.
    ids: &'a Ids,
    slots: Vec<Vec<Option<usize>>>,
    /// Slots the hierarchy spoke for (matched or not).
    claimed: Vec<Vec<bool>>,
    /// The task each instance refines.
    refines: Vec<Option<(usize, usize)>>,
    findings: &'a mut Findings,
}

/// Checks the refinements; returns them for the other checks.
pub(crate) fn check(
    model: &Model,
    plan: &PlanInput,
    instances: &[Instance<'_>],
    ids: &Ids,
    findings: &mut Findings,
) -> Refinements {
    let mut m = Matcher {
        model,
        instances,
        ids,
        slots: instances
            .iter()
            .map(|i| vec![None; i.chronicle.tasks.len()])
            .collect(),
        claimed: instances
            .iter()
            .map(|i| vec![false; i.chronicle.tasks.len()])
            .collect(),
        refines: vec![None; instances.len()],
        findings,
    };
    let problem = instances
        .iter()
        .position(|i| i.template == Template::Problem);
    let listed = m.problem_actions(problem);
    for (j, inst) in instances.iter().enumerate() {
        if let (Some(a), Template::Action(_)) = (inst.action, inst.template)
            && !model.is_primitive(a)
            && !listed[j]
        {
            m.findings.push(
                Failure::new(
                    FailureKind::UnknownMethod,
                    inst.subject.clone(),
                    format!(
                        "{}: `{}` has decompositions, but the plan refines it by none",
                        inst.subject,
                        model.action(a).name
                    ),
                ),
                Some(Origin::Template(inst.template)),
            );
        }
    }
    if let (Some(p), Some(nodes)) = (problem, &plan.hierarchy) {
        let (roots, inserted): (Vec<TaskNode>, Vec<TaskNode>) =
            nodes.iter().cloned().partition(|n| !n.inserted);
        m.walk(p, &roots);
        for node in &inserted {
            m.inserted(node);
        }
    }
    for (i, inst) in instances.iter().enumerate() {
        for k in 0..inst.chronicle.tasks.len() {
            if m.slots[i][k].is_none() && !m.claimed[i][k] {
                m.search(i, k);
            }
        }
    }
    for (j, inst) in instances.iter().enumerate() {
        if let Some(a) = inst.action
            && model.action(a).motivated
            && m.refines[j].is_none()
        {
            m.findings.push(
                Failure::new(
                    FailureKind::Unmotivated,
                    inst.subject.clone(),
                    format!(
                        "{}: `{}` is `motivated` but refines no task",
                        inst.subject,
                        model.action(a).name
                    ),
                )
                .time(inst.start())
                .expected("a task it refines")
                .found("none"),
                Some(Origin::Template(inst.template)),
            );
        }
    }
    Refinements { slots: m.slots }
}

impl Matcher<'_, '_> {
    fn task_args(&self, i: usize, k: usize) -> Vec<Value> {
        let inst = &self.instances[i];
        inst.chronicle.tasks[k]
            .args
            .iter()
            .map(|&t| inst.term(t))
            .collect()
    }

    fn task_text(&self, i: usize, k: usize) -> (String, String) {
        let inst = &self.instances[i];
        let task = &inst.chronicle.tasks[k];
        let printer = Printer::new(self.model, inst.chronicle);
        let name = &self.model.task(task.task).name;
        let args: Vec<String> = task.args.iter().map(|&t| printer.term(t)).collect();
        let written = format!("{name}({})", args.join(", "));
        let ground = format!(
            "[{}, {}] {}",
            inst.at(task.start),
            inst.at(task.end),
            call_text(self.model, name, &self.task_args(i, k))
        );
        (written, ground)
    }

    /// Matches the actions φ0 lists; which instances they are.
    fn problem_actions(&mut self, problem: Option<usize>) -> Vec<bool> {
        let mut listed = vec![false; self.instances.len()];
        let Some(p) = problem else {
            return listed;
        };
        let root = &self.instances[p];
        for qa in &root.chronicle.actions {
            let args: Vec<Value> = qa.args.iter().map(|&t| root.term(t)).collect();
            let (s, e) = (root.at(qa.start), root.at(qa.end));
            let found = (0..self.instances.len()).find(|&j| {
                let inst = &self.instances[j];
                !listed[j]
                    && inst.action == Some(qa.action)
                    && inst.arguments() == args
                    && inst.start() == s
                    && inst.end() == e
            });
            match found {
                Some(j) => listed[j] = true,
                None => {
                    let name = &self.model.action(qa.action).name;
                    self.findings.push(
                        Failure::new(
                            FailureKind::MissingProblemAction,
                            Subject::Problem,
                            format!("φ0's action `{name}` is not in the plan"),
                        )
                        .ground(format!("[{s}, {e}] {}", call_text(self.model, name, &args)))
                        .time(s)
                        .expected("this action in the plan")
                        .found("none"),
                        Some(Origin::Template(Template::Problem)),
                    );
                }
            }
        }
        listed
    }

    /// Follows the plan's hierarchy for the tasks of instance `i`.
    fn walk(&mut self, i: usize, nodes: &[TaskNode]) {
        let instances = self.instances;
        let tasks = &instances[i].chronicle.tasks;
        let owner = instances[i].subject.clone();
        let template = instances[i].template;
        if nodes.len() != tasks.len() {
            self.findings.push(
                Failure::new(
                    FailureKind::InconsistentPlan,
                    owner.clone(),
                    format!(
                        "the hierarchy lists {} tasks for {owner}, its template has {}",
                        nodes.len(),
                        tasks.len()
                    ),
                )
                .expected(tasks.len().to_string())
                .found(nodes.len().to_string()),
                Some(Origin::Template(template)),
            );
        }
        for (k, node) in nodes.iter().enumerate().take(tasks.len()) {
            self.claimed[i][k] = true;
            let name = &self.model.task(tasks[k].task).name;
            if &node.task != name {
                self.findings.push(
                    Failure::new(
                        FailureKind::InconsistentPlan,
                        owner.clone(),
                        format!(
                            "the hierarchy's task {} of {owner} is `{}`, its template's is `{name}`",
                            k + 1,
                            node.task
                        ),
                    )
                    .expected(name.clone())
                    .found(node.task.clone()),
                    Some(Origin::Task(template, k)),
                );
                continue;
            }
            let id = refining(node);
            let j = match self.ids.lookup(id) {
                Lookup::Instance(j) => j,
                Lookup::Ungrounded => continue,
                Lookup::Missing(missing) => {
                    let (written, ground) = self.task_text(i, k);
                    self.findings.push(
                    Failure::new(
                        FailureKind::UnrefinedTask,
                        missing,
                        format!(
                            "task `{written}` of {owner} is refined by action {id}, which is not in the plan"
                        ),
                    )
                    .related(owner.clone())
                    .element(written)
                    .ground(ground)
                    .time(instances[i].at(tasks[k].start)),
                    Some(Origin::Task(template, k)),
                );
                    continue;
                }
            };
            let inst = &instances[j];
            let kind_fits = match &node.refinement {
                Refinement::Action { .. } => matches!(inst.template, Template::Action(_)),
                Refinement::Method { method, .. } => match inst.template {
                    Template::Method(m) => &self.model.method(m).name == method,
                    _ => false,
                },
            };
            if !kind_fits {
                let said = match &node.refinement {
                    Refinement::Action { .. } => "the action's own chronicle".to_string(),
                    Refinement::Method { method, .. } => format!("method `{method}`"),
                };
                self.findings.push(
                    Failure::new(
                        FailureKind::InconsistentPlan,
                        inst.subject.clone(),
                        format!(
                            "{}: the hierarchy refines it by {said}, its instance is another",
                            inst.subject
                        ),
                    )
                    .related(owner.clone()),
                    Some(Origin::Task(template, k)),
                );
            }
            self.fit(i, k, j);
            if kind_fits {
                self.walk(j, subtasks(node));
            }
        }
    }

    /// Follows the hierarchy below an inserted action (a root that is no
    /// task of φ0).
    fn inserted(&mut self, node: &TaskNode) {
        let id = refining(node);
        match self.ids.lookup(id) {
            Lookup::Instance(j) => self.walk(j, subtasks(node)),
            Lookup::Ungrounded => {}
            Lookup::Missing(missing) => self.findings.push(
                Failure::new(
                    FailureKind::InconsistentPlan,
                    missing.clone(),
                    format!("the hierarchy lists {missing} as an inserted action"),
                ),
                None,
            ),
        }
    }

    /// Whether action instance `j` may refine task `k` of instance `i`.
    fn fits(&self, i: usize, k: usize, j: usize) -> bool {
        let task = &self.instances[i].chronicle.tasks[k];
        let inst = &self.instances[j];
        inst.action
            .is_some_and(|a| self.model.action(a).task == task.task)
            && inst.arguments() == self.task_args(i, k)
            && inst.start() == self.instances[i].at(task.start)
            && inst.end() == self.instances[i].at(task.end)
    }

    /// Records that `j` refines task `k` of `i`, reporting what does not fit.
    fn fit(&mut self, i: usize, k: usize, j: usize) {
        let instances = self.instances;
        let task = &instances[i].chronicle.tasks[k];
        let owner = instances[i].subject.clone();
        let template = instances[i].template;
        let inst = &instances[j];
        let (written, ground) = self.task_text(i, k);
        let failure = |what: String| {
            Failure::new(
                FailureKind::Refinement,
                inst.subject.clone(),
                format!(
                    "{}: it cannot refine task `{written}` of {owner}: {what}",
                    inst.subject
                ),
            )
            .related(owner.clone())
            .element(written.clone())
            .ground(ground.clone())
        };
        let Some(action) = inst.action else {
            return;
        };
        if self.model.action(action).task != task.task {
            let f = failure(format!(
                "it is an action of task `{}`",
                self.model.task(self.model.action(action).task).name
            ));
            self.findings.push(f, Some(Origin::Task(template, k)));
            return;
        }
        let args = self.task_args(i, k);
        if inst.arguments() != args {
            let text = |vs: &[Value]| call_text(self.model, &self.model.task(task.task).name, vs);
            let f = failure("other arguments".into())
                .expected(text(&args))
                .found(text(&inst.arguments()));
            self.findings.push(f, Some(Origin::Task(template, k)));
        }
        let (s, e) = (instances[i].at(task.start), instances[i].at(task.end));
        if (inst.start(), inst.end()) != (s, e) {
            let f = failure("another interval".into())
                .time(inst.start())
                .expected(format!("[{s}, {e}]"))
                .found(format!("[{}, {}]", inst.start(), inst.end()));
            self.findings.push(f, Some(Origin::Task(template, k)));
        }
        if let Some((oi, ok)) = self.refines[j] {
            let (other, _) = self.task_text(oi, ok);
            let f = Failure::new(
                FailureKind::RefinesTwice,
                inst.subject.clone(),
                format!(
                    "{}: it refines both `{other}` of {} and `{written}` of {owner}",
                    inst.subject, instances[oi].subject
                ),
            )
            .related(owner.clone())
            .related(instances[oi].subject.clone());
            self.findings.push(f, Some(Origin::Task(template, k)));
            return;
        }
        self.refines[j] = Some((i, k));
        self.slots[i][k] = Some(j);
    }

    /// Finds an unused action fitting task `k` of `i`, or reports the task unrefined.
    fn search(&mut self, i: usize, k: usize) {
        let found =
            (0..self.instances.len()).find(|&j| self.refines[j].is_none() && self.fits(i, k, j));
        match found {
            Some(j) => {
                self.refines[j] = Some((i, k));
                self.slots[i][k] = Some(j);
            }
            None => {
                let (written, ground) = self.task_text(i, k);
                let instances = self.instances;
                let inst = &instances[i];
                let task = &inst.chronicle.tasks[k];
                self.findings.push(
                    Failure::new(
                        FailureKind::UnrefinedTask,
                        inst.subject.clone(),
                        format!("{}: no action refines its task `{written}`", inst.subject),
                    )
                    .element(written)
                    .ground(ground)
                    .time(inst.at(task.start))
                    .expected(format!(
                        "an action `{}` over [{}, {}]",
                        self.model.task(task.task).name,
                        inst.at(task.start),
                        inst.at(task.end)
                    ))
                    .found("none"),
                    Some(Origin::Task(inst.template, k)),
                );
            }
        }
    }
}

/// The id of the action refining a node.
fn refining(node: &TaskNode) -> usize {
    match &node.refinement {
        Refinement::Action { action, .. } | Refinement::Method { action, .. } => *action,
    }
}

/// The nodes of the refining chronicle's tasks.
fn subtasks(node: &TaskNode) -> &[TaskNode] {
    match &node.refinement {
        Refinement::Action { subtasks, .. } | Refinement::Method { subtasks, .. } => subtasks,
    }
}
