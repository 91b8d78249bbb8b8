//! The case language: parsing, resolving and formatting the bundled paper case, and the same
//! text repeated to see that the cost grows linearly with the file.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hst::dsl::{format::format_file, parse::parse};

const PAPER: &str = include_str!("../cases/paper-12m.hst");

fn bench_language(c: &mut Criterion) {
    let mut g = c.benchmark_group("language/paper-12m");
    g.throughput(Throughput::Bytes(PAPER.len() as u64));
    g.bench_function("parse", |b| b.iter(|| parse(black_box(PAPER)).unwrap()));
    let file = parse(PAPER).unwrap();
    g.bench_function("resolve", |b| b.iter(|| hst::case::resolve(black_box(&file)).unwrap()));
    g.bench_function("format", |b| b.iter(|| format_file(black_box(&file))));
    g.finish();

    // Many materials: parse + resolve cost against file size.
    let mut g = c.benchmark_group("language/materials");
    for n in [10usize, 100, 1000] {
        let mut text = String::from(PAPER);
        for i in 0..n {
            text.push_str(&format!(
                "material extra_{i} {{ E = 31 GPa  nu = 0.2  rho = 2500 kg/m3 }}\n"
            ));
        }
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_with_input(BenchmarkId::new("load", n), &text, |b, t| {
            b.iter(|| hst::case::load(black_box(t)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench_language);
criterion_main!(benches);
