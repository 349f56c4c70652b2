//! `validator::validate` on plans the planner finds for corpus problems
//! (`../shared/corpus/fape/`): the JSON plan (read once, before measuring)
//! and the same plan as IPC text (whose instances are inferred).

use std::hint::black_box;
use std::path::Path;

use anml_parser::Sources;
use criterion::{Criterion, criterion_group, criterion_main};
use planner::{Outcome, PlannerConfig};
use validator::{Options, PlanInput};

#[path = "../../../tests/support/corpus.rs"]
#[allow(dead_code)]
mod corpus;

const PROBLEMS: &[(&str, &str)] = &[
    ("rovers-p05", "rovers_ipc5/rovers_ipc5.p05.pb.anml"),
    (
        "rovers-hier-p05",
        "rovers_ipc5-hier/rovers_ipc5-hier.p05.pb.anml",
    ),
    (
        "satellite-tw-p03",
        "satellite_ipc4_timewindows/satellite_ipc4_timewindows.p03_pfile3.pb.anml",
    ),
];

fn model(path: &Path) -> chronicle::Model {
    let files = anml_parser::fileset::model_files(&[path.to_path_buf()], Path::is_file)
        .expect("the domain is beside the problem");
    let mut sources = Sources::new();
    let ids: Vec<_> = files
        .iter()
        .map(|f| {
            sources.add(
                f.display().to_string(),
                std::fs::read_to_string(f).expect("file"),
            )
        })
        .collect();
    chronicle::parse_and_lower(&sources, &ids)
        .model
        .expect("a model")
}

/// The primitive actions as IPC text.
fn ipc(plan: &PlanInput) -> String {
    plan.actions
        .iter()
        .filter(|a| a.primitive == Some(true))
        .map(|a| {
            let args: Vec<String> = a.arguments.iter().map(|v| v.to_string()).collect();
            format!(
                "{}: ({} {}) [{}]\n",
                a.start,
                a.name,
                args.join(" "),
                a.end - a.start
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let dir = corpus::corpus_dir();
    let mut group = c.benchmark_group("validate");
    for (name, problem) in PROBLEMS {
        let model = model(&dir.join(problem));
        let outcome =
            planner::plan(&model, &PlannerConfig::default(), &mut |_| {}).expect("plannable");
        assert!(matches!(outcome, Outcome::Solved(_)), "{name}: no plan");
        let json = serde_json::to_string(&outcome).expect("JSON");
        let plan = PlanInput::from_json(&json).expect("a plan");
        let options = Options::default();
        assert!(
            validator::validate(&model, &plan, &options)
                .expect("readable")
                .is_valid()
        );
        group.bench_function(format!("{name}/json"), |b| {
            b.iter(|| black_box(validator::validate(&model, &plan, &options)))
        });
        let hierarchical = !model.problem().tasks.is_empty() || !model.methods().is_empty();
        if !hierarchical {
            let text = ipc(&plan);
            let plan = PlanInput::from_ipc(&text).expect("IPC");
            group.bench_function(format!("{name}/ipc"), |b| {
                b.iter(|| black_box(validator::validate(&model, &plan, &options)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
