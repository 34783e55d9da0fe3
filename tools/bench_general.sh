#!/usr/bin/env bash
# Benchmarks of the general world (BENCHMARKS.md, "The general world"):
#
# 1. A/B, whole process: the seed paper's 45-deg hop through the general syntax
#    (scenes/paper_hopper_general.toml) against the built-in scene (scenes/paper_vertical.toml),
#    `sandhopper run --json` wall time from outside (process start to exit), the two
#    interleaved, N runs each: min and median.
# 2. Per-step cost against the number of sand bodies: a general scene of K spheres (~1000
#    facets each, `segments`) resting 5 mm deep in rft sand, run for T s at the contact step;
#    wall time per step (whole process, minimum of R runs, less the same scene run for 0 s).
#
# Usage: tools/bench_general.sh [N=10] [R=3]     (env: CARGO_TARGET_DIR)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-10}
R=${2:-3}
cd "$ROOT"
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/sandhopper
now() { date +%s%N; }
wall_ms() { local t0 t1; t0=$(now); "$@" >/dev/null 2>&1; t1=$(now); echo $(((t1 - t0) / 1000)); }
stats() { sort -n | awk '{a[NR]=$1} END {printf "min %.1f ms, median %.1f ms", a[1]/1000, a[int((NR+1)/2)]/1000}'; }

a=(); b=()
for _ in $(seq "$N"); do
    a+=("$(wall_ms "$BIN" run scenes/paper_vertical.toml --set stepper.slope_deg=45 --json)")
    b+=("$(wall_ms "$BIN" run scenes/paper_hopper_general.toml --set body.stepper.slope_deg=45 --json)")
done
echo "built-in  paper_vertical 45 deg, $N runs: $(printf '%s\n' "${a[@]}" | stats)"
echo "general   paper_hopper_general 45 deg, $N runs: $(printf '%s\n' "${b[@]}" | stats)"

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
scene() { # K T_MAX
    {
        echo '[scene]'
        echo "name = \"spheres_$1\""
        echo '[medium]'
        echo 'law = "rft"'
        echo '[solver]'
        echo 'dt_contact_s = 1e-5'
        for k in $(seq 0 $(($1 - 1))); do
            echo '[[body]]'
            echo "name = \"s$k\""
            echo 'shape = "sphere"'
            echo 'radius_m = 0.02'
            echo 'segments = 32'
            echo 'mass_kg = 0.05'
            echo "position_m = [$(awk -v k="$k" 'BEGIN{printf "%.2f, %.2f", 0.1*(k%5), 0.1*int(k/5)}'), 0.015]"
        done
        echo '[stop]'
        echo "t_max_s = $2"
    } >"$dir/s$1_$2.toml"
    echo "$dir/s$1_$2.toml"
}
echo "bodies | facets each | steps | wall per step (us) | per body per step (us)"
for K in 1 6 20; do
    s=$(scene "$K" 0.02)
    z=$(scene "$K" 0.00001)
    facets=$("$BIN" check "$s" 2>/dev/null | sed -nE 's/.* ([0-9]+) facets.*/\1/p' | head -1)
    steps=$("$BIN" run "$s" --json 2>/dev/null | awk -F: '/"steps"/ {gsub(/[ ,]/,"",$2); print $2; exit}')
    best=""; base=""
    for _ in $(seq "$R"); do
        t=$(wall_ms "$BIN" run "$s" --json); [[ -z $best || $t -lt $best ]] && best=$t
        t=$(wall_ms "$BIN" run "$z" --json); [[ -z $base || $t -lt $base ]] && base=$t
    done
    awk -v k="$K" -v n="$steps" -v t="$best" -v z="$base" -v f="$facets" 'BEGIN {
        per = (t - z) / n; printf "%d | %s | %d | %.1f | %.2f\n", k, f, n, per, per / k }'
done
