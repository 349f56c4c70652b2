//! The failures found so far, each with the template element it comes from,
//! so that source spans can be added at the end.

use chronicle::Model;

use crate::ground::Template;
use crate::report::Failure;
use crate::source::SourceMap;

/// The template element a failure is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Origin {
    /// The template as a whole.
    Template(Template),
    /// Assertion `k` (in `all_assertions()` order) of the template's chronicle.
    Assertion(Template, usize),
    /// Task `k` of the template's chronicle.
    Task(Template, usize),
    /// Constraint `k` of the template's chronicle.
    Constraint(Template, usize),
    /// The duration of the template's action.
    Duration(Template),
}

/// Failures in the order found.
#[derive(Debug, Default)]
pub(crate) struct Findings {
    found: Vec<(Failure, Option<Origin>)>,
}

impl Findings {
    pub(crate) fn push(&mut self, failure: Failure, origin: Option<Origin>) {
        self.found.push((failure, origin));
    }

    /// The failures, with the span of their origin when `sources` knows it.
    pub(crate) fn finish(self, model: &Model, sources: Option<&SourceMap>) -> Vec<Failure> {
        self.found
            .into_iter()
            .map(|(mut failure, origin)| {
                if let (Some(map), Some(origin)) = (sources, origin) {
                    failure.span = match origin {
                        Origin::Template(t) => map.template(model, t),
                        Origin::Assertion(t, k) => map.assertion(model, t, t.chronicle(model), k),
                        Origin::Task(t, k) => map.task(model, t, t.chronicle(model), k),
                        Origin::Constraint(t, k) => map.constraint(model, t, t.chronicle(model), k),
                        Origin::Duration(t) => map.duration(model, t),
                    };
                }
                failure
            })
            .collect()
    }
}
