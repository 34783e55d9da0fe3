#!/usr/bin/env bash
# Sweep throughput, memory per case and linearity in the number of cases.
#
# Runs `sandhopper sweep` on the paper's hopper (scenes/paper_vertical.toml: the 880-facet
# plate, `rft` law) at slope 45 deg, the cases differing only in `medium.zeta` (values spread
# over 1.8..2.2, so every case is a full 45-deg hop from start to apex), for 1 000 and 10 000
# cases on 2 jobs, and the seven Table 2 angles five times over (35 cases, the first row of
# BENCHMARKS.md's sweep table). For each: wall time, cases per second, peak resident memory (the whole process,
# `/usr/bin/time`), and memory per case (peak minus a one-case sweep's peak, over the cases).
# With `--engine reduced` too (the paper's reduced model, the same 1 000 zeta values).
#
# Usage: tools/sweep_bench.sh [BIN]      (BIN: a built `sandhopper`, default the release build
#                                        in CARGO_TARGET_DIR or target/)
# Env:   JOBS (default 2), CASES (default "1000 10000"), SETS (more `--set key=value` for every
#        case, space-separated; e.g. the coarse step of BENCHMARKS.md "Sweeps at the coarse step":
#        SETS="medium.law=rft3d solver.spring_at_start_pose=true solver.dt_contact_s=1.6e-4
#        solver.dt_flight_s=2e-3")
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${1:-${CARGO_TARGET_DIR:-$ROOT/target}/release/sandhopper}
JOBS=${JOBS:-2}
CASES=${CASES:-"1000 10000"}
[ -x "$BIN" ] || { echo "no binary at $BIN: cargo build --release -p sandhopper" >&2; exit 2; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sandhopper-sweepbench.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
SCENE="$ROOT/scenes/paper_vertical.toml"

# zeta values 1.8 .. 2.2 in n steps (inclusive), as a comma list
zetas() {
    # 7 significant digits (distinct down to 1e-6, far below the spacing of 1e4 values): one
    # argument must stay below the kernel's 128 kB per argument.
    python3 -c "import sys; n=int(sys.argv[1]); print(','.join(f'{1.8 + 0.4 * k / max(n - 1, 1):.7g}' for k in range(n)))" "$1"
}

run() { # label, then sweep arguments
    local label=$1; shift
    local out="$WORK/$label"
    local t0 t1
    t0=$(date +%s.%N)
    local sets=()
    for kv in ${SETS:-}; do sets+=(--set "$kv"); done
    /usr/bin/time -f "%M" -o "$WORK/$label.rss" "$BIN" sweep "$SCENE" --jobs "$JOBS" --out "$out" "${sets[@]}" "$@" >/dev/null 2>"$WORK/$label.err" || {
        cat "$WORK/$label.err" >&2; exit 1; }
    t1=$(date +%s.%N)
    local n rss
    n=$(($(wc -l <"$out/results.csv") - 1))
    rss=$(cat "$WORK/$label.rss")
    python3 - "$label" "$n" "$t0" "$t1" "$rss" "${BASE_RSS:-0}" <<'EOF'
import sys
label, n, t0, t1, rss, base = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
wall = t1 - t0
per = (rss - base) / max(n - 1, 1) if base else float("nan")
print(f"{label:<22} {n:>6} cases  {wall:8.2f} s wall  {n / wall:8.1f} cases/s  peak {rss / 1024:8.1f} MB  {per:8.2f} kB per case beyond the first")
EOF
}

echo "binary: $BIN; jobs: $JOBS; $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
BASE_RSS=0 run one-case --set stepper.slope_deg=45 --vary "medium.zeta=2.0"
BASE_RSS=$(cat "$WORK/one-case.rss")
export BASE_RSS
run table2x5 --vary "stepper.slope_deg=15,20,25,30,45,60,90" --vary "medium.zeta=1.9,1.95,2.0,2.05,2.1"
for n in $CASES; do
    run "hop45-$n" --set stepper.slope_deg=45 --vary "medium.zeta=$(zetas "$n")"
done
run "reduced-1000" --engine reduced --set stepper.slope_deg=45 --vary "medium.zeta=$(zetas 1000)"
