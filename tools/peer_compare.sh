#!/usr/bin/env bash
# Per-facet RFT kernel: the Rust kernel (crates/rft, criterion bench `facets`) against a plain
# numpy implementation (tools/peer_kernel_numpy.py) on the benchmark's plate of 101120 facets:
# 0.1 x 0.1 x 0.002 m, world_from_body = Rz(0.3) Ry(0.5), half buried (surface z = 0),
# v = [0.3, 0.1, -0.8] m/s, omega = [0.5, -1.0, 2.0] rad/s, generic coefficients, zeta 2.
#
# 1. A throw-away helper crate (outside the workspace, in a temporary directory) built against
#    crates/rft writes the plate's facets as JSON and prints the Rust kernel's net force.
# 2. The numpy script reads the same facets and prints its force and its facets/s.
# 3. `cargo bench -p sandhopper-rft --bench facets` gives the Rust facets/s (1 and 2 threads).
# 4. Both forces, both rates and their ratio are printed; the script fails if the forces differ
#    by more than 1e-9 relative.
# With the Python bindings installed (`pip install ./crates/py`; PYTHON names that interpreter),
# the same plate and motion through `sandhopper.rft_wrench` (tools/peer_kernel_sandhopper.py)
# are timed too, on 1 and 2 kernel threads, against the criterion time of the Rust kernel.
#
# Usage: tools/peer_compare.sh            (env: CARGO_TARGET_DIR, PYTHON, BENCH_ARGS)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PY=${PYTHON:-python3}
BENCH_ARGS=${BENCH_ARGS:-"--warm-up-time 2 --measurement-time 5"}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sandhopper-peer.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

if ! "$PY" -c 'import numpy' 2>/dev/null; then
    echo "numpy missing: pip install numpy" >&2
    "$PY" -m pip install --quiet numpy
fi

# --- 1. the Rust force, and the facets it used --------------------------------------------
mkdir -p "$WORK/peer-force/src"
cat >"$WORK/peer-force/Cargo.toml" <<EOF
[package]
name = "peer-force"
version = "0.0.0"
edition = "2024"
publish = false

[dependencies]
sandhopper-rft = { path = "$ROOT/crates/rft" }

[workspace]
EOF
cat >"$WORK/peer-force/src/main.rs" <<'EOF'
//! Writes the benchmark plate's facets (JSON) and prints the Rust kernel's wrench (JSON).
use sandhopper_rft::Coefficients;
use sandhopper_rft::kernel::{FacetMesh, KernelScratch, integrate};
use sandhopper_rft::law::li2013::Li2013;
use sandhopper_rft::mesh::TriMesh;
use sandhopper_rft::terrain::Terrain;
use std::fmt::Write as _;

#[allow(dead_code)]
mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh_path = args.next().ok_or("usage: peer-force MESH.json [TARGET_FACETS]")?;
    let target: usize = match args.next() {
        Some(s) => s.parse()?,
        None => 100_000,
    };
    // The plate of crates/rft/benches/common (its TriMesh is written out for numpy).
    let n = ((target as f64 / 4.0).sqrt()).round().max(1.0) as usize;
    let tm = TriMesh::subdivided_box([0.1, 0.1, 0.002], [n, n, 1])?;
    let fm = FacetMesh::from_trimesh(&tm);
    // The bench's motion, from the module the bench itself uses.
    let motion = common::motion(0.3, 0.0, true);
    let mut out = String::from("{\"vertices\": [");
    for (i, v) in tm.vertices.iter().enumerate() {
        write!(out, "{}[{},{},{}]", if i > 0 { "," } else { "" }, v[0], v[1], v[2])?;
    }
    out.push_str("], \"triangles\": [");
    for (i, t) in tm.triangles.iter().enumerate() {
        write!(out, "{}[{},{},{}]", if i > 0 { "," } else { "" }, t[0], t[1], t[2])?;
    }
    out.push_str("]}\n");
    std::fs::write(&mesh_path, out)?;
    let law = Li2013::new(Coefficients::GENERIC, 2.0);
    let mut scratch = KernelScratch::default();
    let w = integrate(&law, &fm, &motion, &Terrain::flat(0.0), &mut scratch, None);
    println!(
        "{{\"facets\": {}, \"loaded_facets\": {}, \"force_n\": [{}, {}, {}], \"torque_n_m\": [{}, {}, {}], \"power_w\": {}}}",
        fm.len(),
        w.loaded_facets,
        w.force_n[0], w.force_n[1], w.force_n[2],
        w.torque_n_m[0], w.torque_n_m[1], w.torque_n_m[2],
        w.power_w
    );
    Ok(())
}
EOF
cp "$ROOT/crates/rft/benches/common/mod.rs" "$WORK/peer-force/src/common.rs"
cp "$ROOT/Cargo.lock" "$WORK/peer-force/Cargo.lock"
echo "building the Rust force helper against crates/rft ..." >&2
(cd "$WORK/peer-force" && { cargo build --release --quiet --offline 2>/dev/null || cargo build --release --quiet; })
HELPER="${CARGO_TARGET_DIR:-$WORK/peer-force/target}/release/peer-force"
"$HELPER" "$WORK/plate.json" 100000 >"$WORK/rust.json"

# --- 2. numpy -----------------------------------------------------------------------------
echo "running the numpy kernel ..." >&2
"$PY" "$ROOT/tools/peer_kernel_numpy.py" --mesh "$WORK/plate.json" --repeat 20 --json >"$WORK/numpy.json"

# --- 2b. the Rust kernel from Python (sandhopper.rft_wrench), when the bindings are installed
SH_THREADS=""
if "$PY" -c 'import sandhopper' 2>/dev/null; then
    echo "running sandhopper.rft_wrench (1 and 2 kernel threads) ..." >&2
    for thr in 1 2; do
        RAYON_NUM_THREADS=$thr "$PY" "$ROOT/tools/peer_kernel_sandhopper.py" --mesh "$WORK/plate.json" --json >"$WORK/sandhopper$thr.json"
    done
    SH_THREADS="1 2"
else
    echo "sandhopper (Python) not installed: pip install ./crates/py to time rft_wrench too" >&2
fi

# --- 3. the Rust rate (criterion) ---------------------------------------------------------
echo "cargo bench -p sandhopper-rft --bench facets (1 and 2 threads, 101120 facets) ..." >&2
# shellcheck disable=SC2086
(cd "$ROOT" && cargo bench -p sandhopper-rft --bench facets -- --noplot $BENCH_ARGS \
    'facet_kernel/[12]thr/101120') >"$WORK/bench.txt" 2>&1 || {
    cat "$WORK/bench.txt" >&2
    exit 1
}

# --- 4. report ----------------------------------------------------------------------------
"$PY" - "$WORK/rust.json" "$WORK/numpy.json" "$WORK/bench.txt" "$WORK" "$SH_THREADS" <<'EOF'
import json, os, re, sys
rust = json.load(open(sys.argv[1]))
nump = json.load(open(sys.argv[2]))
bench = open(sys.argv[3]).read()
sh = {int(t): json.load(open(os.path.join(sys.argv[4], f"sandhopper{t}.json"))) for t in sys.argv[5].split()}
unit = {"elem/s": 1.0, "Kelem/s": 1e3, "Melem/s": 1e6, "Gelem/s": 1e9}
rates = {}
for m in re.finditer(r"facet_kernel/(\d)thr/(\d+)\s+time:\s+\[[^\]]*\]\s+thrpt:\s+\[\s*\S+ \S+ (\S+) (\S+)", bench):
    rates[int(m.group(1))] = float(m.group(3)) * unit[m.group(4)]
if not rates:
    sys.exit("could not read the criterion throughput:\n" + bench[-2000:])
fr, fn = rust["force_n"], nump["force_n"]
norm = max(sum(x * x for x in fr) ** 0.5, 1e-300)
diff = sum((a - b) ** 2 for a, b in zip(fr, fn)) ** 0.5 / norm
print(f"plate: {rust['facets']} facets, {rust['loaded_facets']} loaded (numpy: {nump['loaded_facets']})")
print(f"net force, Rust  [N]: {fr[0]:.12g} {fr[1]:.12g} {fr[2]:.12g}")
print(f"net force, numpy [N]: {fn[0]:.12g} {fn[1]:.12g} {fn[2]:.12g}")
print(f"relative difference:  {diff:.2e}")
tr, tn = rust["torque_n_m"], nump["torque_n_m"]
print(f"torque, Rust  [N m]:  {tr[0]:.9g} {tr[1]:.9g} {tr[2]:.9g}")
print(f"torque, numpy [N m]:  {tn[0]:.9g} {tn[1]:.9g} {tn[2]:.9g}")
npf = nump["facets_per_s"]
print(f"numpy {nump['numpy']} (1 thread):  {npf:.4g} facets/s ({nump['seconds_per_call_median'] * 1e3:.2f} ms per call)")
for thr in sorted(rates):
    print(f"Rust, {thr} thread{'s' if thr > 1 else ' '}:        {rates[thr]:.4g} facets/s ({rust['facets'] / rates[thr] * 1e6:.1f} us per call), {rates[thr] / npf:.0f}x numpy")
for thr, r in sorted(sh.items()):
    d = sum((a - b) ** 2 for a, b in zip(fr, r["force_n"])) ** 0.5 / norm
    rust_s = rust["facets"] / rates[thr] if thr in rates else float("nan")
    print(f"sandhopper.rft_wrench, {thr} thread{'s' if thr > 1 else ' '}: {r['seconds_per_call_mesh'] * 1e6:.1f} us per call with a Mesh "
          f"({r['seconds_per_call_mesh'] / rust_s:.3f} x the Rust kernel's time), "
          f"{r['seconds_per_call_arrays'] * 1e3:.2f} ms with the raw arrays (mesh converted each call); "
          f"force differs by {d:.1e}")
    diff = max(diff, d)
if diff > 1e-9:
    sys.exit(f"the forces differ by {diff:.2e} relative (> 1e-9)")
EOF
