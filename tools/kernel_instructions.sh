#!/usr/bin/env bash
# The facet kernel's instructions per facet, counted by valgrind (callgrind), and the check that
# they did not grow: a measure of the kernel's cost that the machine's load does not change.
#
#   bash tools/kernel_instructions.sh            # measure, compare with tools/kernel_instructions.txt
#   bash tools/kernel_instructions.sh --update   # measure and write it as the new reference
#
# For each instruction set (portable, avx2) and motion (a translation, the same with a spin)
# the kernel (`crates/rft/examples/kernel_timing.rs`: the criterion bench's plate, 1 thread) is
# run twice under callgrind, with ITERS_A and ITERS_B calls; the difference of the two counts
# over (ITERS_B - ITERS_A) x facets is the instructions of one facet's evaluation, set-up and
# exit left out. The count is deterministic (the same binary gives the same number), so the
# tolerance (TOLERANCE, default 2 %) only absorbs what a compiler update moves. Exit 1 when a
# count grew by more than it; 0 otherwise. Needs valgrind (apt-get install valgrind).
set -euo pipefail
cd "$(dirname "$0")/.."
REF=tools/kernel_instructions.txt
FACETS=${FACETS:-100000}
ITERS_A=${ITERS_A:-2}
ITERS_B=${ITERS_B:-6}
TOLERANCE=${TOLERANCE:-0.02}
update=0
[[ "${1:-}" == "--update" ]] && update=1
command -v valgrind >/dev/null || { echo "error: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
export CARGO_INCREMENTAL=0
cargo build --release --locked -q -p sandhopper-rft --example kernel_timing
bin="${CARGO_TARGET_DIR:-target}/release/examples/kernel_timing"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

count() { # isa spin iters -> total instructions
  ISA=$1 ITERS=$3 THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" \
    "$bin" "$FACETS" "$2" >/dev/null 2>"$tmp/log"
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/log"
}

rows=()
for isa in portable avx2; do
  for spin in 0 1; do
    a=$(count "$isa" "$spin" "$ITERS_A")
    b=$(count "$isa" "$spin" "$ITERS_B")
    per=$(python3 -c "print(f'{($b - $a) / (($ITERS_B - $ITERS_A) * $FACETS):.1f}')")
    rows+=("$isa $spin $per")
  done
done
commit=$(git rev-parse --short HEAD)
if [[ $update == 1 ]]; then
  {
    echo "# isa spin instructions_per_facet (tools/kernel_instructions.sh; $(date -u +%F), $commit, $FACETS facets)"
    printf '%s\n' "${rows[@]}"
  } >"$REF"
  printf '%s\n' "${rows[@]}"
  echo "wrote $REF"
  exit 0
fi
printf '%s\n' "${rows[@]}" >"$tmp/rows"
python3 - "$REF" "$TOLERANCE" "$tmp/rows" <<'EOF'
import sys
ref_path, tol, rows = sys.argv[1], float(sys.argv[2]), sys.argv[3]
ref = {}
for line in open(ref_path):
    if line.startswith("#") or not line.strip():
        continue
    isa, spin, per = line.split()
    ref[(isa, spin)] = float(per)
worse = []
print("| isa | spin | instructions per facet | reference | change |")
print("|---|---|---|---|---|")
for line in open(rows):
    isa, spin, per = line.split()
    now, was = float(per), ref.get((isa, spin))
    change = "-" if was is None else f"{(now - was) / was * 100:+.2f} %"
    print(f"| {isa} | {spin} | {now:.1f} | {was if was is not None else '-'} | {change} |")
    if was is not None and now > was * (1 + tol):
        worse.append(f"{isa} spin {spin}: {now:.1f} > {was:.1f} (+{tol * 100:.0f} %)")
if worse:
    print("regression: " + "; ".join(worse), file=sys.stderr)
    sys.exit(1)
print(f"ok: no count grew by more than {tol * 100:.0f} %")
EOF
