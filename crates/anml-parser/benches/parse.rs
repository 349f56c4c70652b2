//! Parsing speed: the largest file of the FAPE corpus (2.7 MB), also read by
//! pest alone (without the fast path), and the whole corpus (692 files,
//! 74 MB), text to AST with diagnostics.
//!
//! `cargo bench -p anml-parser --bench parse`

use std::time::Duration;

use anml_parser::{FileId, ParseOptions, parse, parse_with};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

#[path = "../../../tests/support/corpus.rs"]
mod corpus;

use corpus::{anml_files, corpus_dir};

fn bench_parse(c: &mut Criterion) {
    let root = corpus_dir();
    let largest = std::fs::read_to_string(
        root.join("satellite_ipc4_timewindows/satellite_ipc4_timewindows.p33_hc_pfile13.pb.anml"),
    )
    .expect("largest corpus file");
    let texts: Vec<String> = anml_files(&root)
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("corpus file"))
        .collect();
    let total: usize = texts.iter().map(String::len).sum();

    let mut group = c.benchmark_group("parse");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    group.throughput(Throughput::Bytes(largest.len() as u64));
    group.bench_function("largest_file", |b| b.iter(|| parse(FileId(0), &largest)));
    let pest_only = ParseOptions { fast_path: false };
    group.bench_function("largest_file_pest_only", |b| {
        b.iter(|| parse_with(FileId(0), &largest, pest_only))
    });
    group.throughput(Throughput::Bytes(total as u64));
    group.measurement_time(Duration::from_secs(90));
    group.bench_function("whole_corpus", |b| {
        b.iter(|| {
            texts
                .iter()
                .map(|t| parse(FileId(0), t).document.items.len())
                .sum::<usize>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_parse);
criterion_main!(benches);
