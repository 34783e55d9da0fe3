//! Facet evaluations per second of the per-facet RFT kernel (issue: >= 1e8 /s at 1e5 facets on
//! 2 cores). A thin plate tilted and yawed, half buried, sinking and sliding while it spins, so
//! that every branch of the kernel (clipping, leading test, frame fallback) runs.
//!
//! Run: `cargo bench -p sandhopper-rft --bench facets`. Thread counts 1 and 2 via rayon pools.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{BodyMotion, FacetMesh, KernelScratch, integrate};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::mesh::TriMesh;
use std::hint::black_box;

fn plate_with_facets(target: usize) -> FacetMesh {
    // Top and bottom faces carry almost all facets: 4 n^2 ~ target.
    let n = ((target as f64 / 4.0).sqrt()).round().max(1.0) as usize;
    let tm =
        TriMesh::subdivided_box([0.1, 0.1, 0.002], [n, n, 1]).unwrap_or_else(|e| panic!("{e}"));
    FacetMesh::from_trimesh(&tm)
}

fn motion() -> BodyMotion {
    let (s, c) = 0.5f64.sin_cos();
    let (sy, cy) = 0.3f64.sin_cos();
    // world_from_body = Rz(0.3) * Ry(0.5)
    let ry = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| rz[i][k] * ry[k][j]).sum();
        }
    }
    BodyMotion {
        rotation: r,
        translation_m: [0.0, 0.0, 0.0],
        reference_point_m: [0.0, 0.0, 0.0],
        linear_velocity_m_per_s: [0.3, 0.1, -0.8],
        angular_velocity_rad_per_s: [0.5, -1.0, 2.0],
    }
}

fn bench(c: &mut Criterion) {
    let law = Li2013::new(Coefficients::GENERIC, 2.0);
    let m = motion();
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
