//! Facet evaluations per second of the per-facet RFT kernel (issue: >= 1e8 /s at 1e5 facets on
//! 2 cores). A thin plate tilted and yawed, half buried, sinking and sliding while it spins, so
//! that every branch of the kernel (clipping, leading test, frame fallback) runs.
//!
//! Run: `cargo bench -p sandhopper-rft --bench facets`. Thread counts 1 and 2 via rayon pools.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{KernelScratch, integrate};
use sandhopper_rft::law::li2013::Li2013;
use std::hint::black_box;

mod common;
use common::{motion, plate_with_facets};

fn bench(c: &mut Criterion) {
    let law = Li2013::new(Coefficients::GENERIC, 2.0);
    let m = motion(0.3, 0.0, true);
    let mut group = c.benchmark_group("facet_kernel");
    for &target in &[1_000usize, 10_000, 100_000, 1_000_000] {
        let mesh = plate_with_facets(target);
        group.throughput(Throughput::Elements(mesh.len() as u64));
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap_or_else(|e| panic!("{e}"));
            let mut scratch = KernelScratch::default();
            group.bench_with_input(
                BenchmarkId::new(format!("{threads}thr"), mesh.len()),
                &mesh,
                |b, mesh| {
                    pool.install(|| {
                        b.iter(|| {
                            black_box(integrate(
                                &law,
                                mesh,
                                black_box(&m),
                                0.0,
                                &mut scratch,
                                None,
                            ))
                        })
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
