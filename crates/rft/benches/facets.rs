//! Facet evaluations per second of the per-facet RFT kernel (issue: >= 1e8 /s at 1e5 facets on
//! 2 cores). A thin plate tilted and yawed, half buried, sinking and sliding while it spins, so
//! that every branch of the kernel (clipping, leading test, frame fallback) runs.
//!
//! Run: `cargo bench -p sandhopper-rft --bench facets`. Thread counts 1 and 2 via rayon pools.
//! The group `facet_kernel_rft3d` runs the 3D-RFT law (`law::agarwal2023`) on the same plate
//! and motion, for the ratio of its time to that of `rft` (`law::li2013`).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{KernelScratch, Terrain, integrate};
use sandhopper_rft::law::ElementLaw;
use sandhopper_rft::law::agarwal2023::{Agarwal2023, Rft3dMedium};
use sandhopper_rft::law::li2013::Li2013;
use std::hint::black_box;

mod common;
use common::{motion, plate_with_facets};

fn bench_law<L: ElementLaw>(c: &mut Criterion, group_name: &str, law: &L) {
    let m = motion(0.3, 0.0, true);
    let mut group = c.benchmark_group(group_name);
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
                                law,
                                mesh,
                                black_box(&m),
                                &Terrain::flat(0.0),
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

fn bench(c: &mut Criterion) {
    bench_law(c, "facet_kernel", &Li2013::new(Coefficients::GENERIC, 2.0));
    // A medium of the same order of stress (rho_c 1600 kg/m^3, mu_int 0.4, mu_surf 0.3).
    let rft3d = Agarwal2023::from_medium(Rft3dMedium::new(1600.0, 0.4), 0.3)
        .unwrap_or_else(|e| panic!("{e}"));
    bench_law(c, "facet_kernel_rft3d", &rft3d);
}

criterion_group!(benches, bench);
criterion_main!(benches);
