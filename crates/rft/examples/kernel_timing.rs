//! Time the kernel on the criterion bench's plate and motion:
//! `THREADS=1 ISA=portable|avx2|avx512 LIFT=0 cargo run --release -p sandhopper-rft --example kernel_timing -- FACETS SPIN(0|1)`
//! (`OUTSIDE=1 RAYON_NUM_THREADS=N`: called from outside any pool, as from Python).
#![allow(clippy::unwrap_used, clippy::expect_used)]
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{KernelScratch, Terrain, integrate};
use sandhopper_rft::law::li2013::Li2013;
#[path = "../benches/common/mod.rs"]
mod common;
use common::{motion, plate_with_facets};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let target: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let spin = a.get(2).map(|s| s == "1").unwrap_or(true);
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(d)
    };
    let mesh = plate_with_facets(target);
    let m = motion(env("YAW", 0.3), env("LIFT", 0.0), spin);
    let law = Li2013::new(Coefficients::GENERIC, 2.0);
    let isa = match std::env::var("ISA").as_deref() {
        Ok("portable") => sandhopper_rft::kernel::Isa::Portable,
        Ok("avx2") => sandhopper_rft::kernel::Isa::Avx2,
        _ => sandhopper_rft::kernel::Isa::Avx512,
    };
    let mut sc = KernelScratch::with_isa(isa);
    let iters = std::env::var("ITERS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or((1e8 / mesh.len() as f64).max(3.0) as usize);
    // Inside a pool of THREADS workers (default 1), as the criterion bench runs it: a call from
    // outside a pool would also time the wake-up of the workers.
    let threads: usize = std::env::var("THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut f = 0.0;
    let t0 = std::time::Instant::now();
    let mut calls = || {
        for _ in 0..iters {
            f += integrate(&law, &mesh, &m, &Terrain::flat(0.0), &mut sc, None).force_n[2];
        }
    };
    // OUTSIDE=1: called from this (non-pool) thread with rayon's global pool
    // (RAYON_NUM_THREADS), as the Python binding calls it.
    if std::env::var("OUTSIDE").as_deref() == Ok("1") {
        calls();
    } else {
        pool.install(calls);
    }
    let dt = t0.elapsed().as_secs_f64();
    let w = integrate(&law, &mesh, &m, &Terrain::flat(0.0), &mut sc, None);
    eprintln!("loaded facets {} of {}", w.loaded_facets, mesh.len());
    println!(
        "{} facets, spin {spin}: {:.1} ns/facet, {:.3e} facets/s (check {f:.3})",
        mesh.len(),
        dt * 1e9 / (iters * mesh.len()) as f64,
        (iters * mesh.len()) as f64 / dt
    );
}
