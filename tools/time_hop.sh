#!/usr/bin/env bash
# Wall time of one 3-D paper hop (scenes/paper_vertical.toml at slope 45 deg, rft law, the
# 880-facet plate, start to apex), as `sandhopper run` reports it, over N runs: min and median.
# On a shared machine the spread between runs is large; the minimum is the machine's own speed,
# the median what a user sees.
#
# Usage: tools/time_hop.sh [N=15] [SLOPE_DEG=45]     (env: CARGO_TARGET_DIR)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
N=${1:-15}
SLOPE=${2:-45}
cd "$ROOT"
cargo build --release -q -p sandhopper
BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/sandhopper
times=()
for _ in $(seq "$N"); do
    line=$("$BIN" run scenes/paper_vertical.toml --set "stepper.slope_deg=$SLOPE" --json 2>&1 >/dev/null | tail -1)
    times+=("$(sed -E 's/.* ([0-9.]+) s wall.*/\1/' <<<"$line")")
done
printf '%s\n' "${times[@]}" | sort -n | awk -v n="$N" -v s="$SLOPE" '{a[NR]=$1} END {
    printf "slope %s deg, %d runs: min %.3f s, median %.3f s, max %.3f s\n", s, n, a[1], a[int((NR+1)/2)], a[NR] }'
