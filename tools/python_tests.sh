#!/usr/bin/env bash
# The Python bindings' tests (crates/py): a virtual environment in a cache folder outside the
# clone (created once, reused), maturin, numpy, pandas, pytest and gymnasium (pinned: the
# `sandhopper.gym` environments) from PyPI, the extension built
# with the shared CARGO_TARGET_DIR (the same features as `cargo build --release` and
# `cargo test --release --workspace`, so rapier and rerun are not compiled again; checked
# below), then pytest on crates/py/tests.
#
# Usage: tools/python_tests.sh [PYTEST_ARGS...]
# Env: CARGO_TARGET_DIR (default: .ci/run's), SANDHOPPER_VENV (default
#      ~/.cache/sandhopper/venv), PYTHON (default python3).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${SANDHOPPER_TARGET_DIR:-$HOME/.cache/sandhopper/target}}"
VENV="${SANDHOPPER_VENV:-$HOME/.cache/sandhopper/venv}"
PY=${PYTHON:-python3}

t0=$(date +%s)
if [ ! -x "$VENV/bin/python" ]; then
    echo "== creating $VENV"
    "$PY" -m venv "$VENV"
fi
# Installed once; pip is quick when everything is already there.
if ! "$VENV/bin/python" -c 'import maturin, numpy, pandas, pytest' 2>/dev/null \
    && ! { "$VENV/bin/python" -c 'import numpy, pandas, pytest' 2>/dev/null && [ -x "$VENV/bin/maturin" ]; }; then
    echo "== pip install maturin numpy pandas pytest"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
    "$VENV/bin/python" -m pip install --quiet "maturin>=1.9,<2" numpy pandas pytest
fi
GYMNASIUM=1.4.0
if ! "$VENV/bin/python" -c "import gymnasium, sys; sys.exit(gymnasium.__version__ != '$GYMNASIUM')" 2>/dev/null; then
    echo "== pip install gymnasium==$GYMNASIUM"
    "$VENV/bin/python" -m pip install --quiet "gymnasium==$GYMNASIUM"
fi

rapier_rlibs() { ls "$CARGO_TARGET_DIR/release/deps" 2>/dev/null | grep -c '^librapier3d_f64-.*\.rlib$' || true; }
before=$(rapier_rlibs)

echo "== cargo build --release -p sandhopper -p sandhopper-py --example rft_wrench_json"
# The command line (compared against) and the kernel helper; both are in the CI build already.
cargo build --release --locked -p sandhopper
cargo build --release --locked -p sandhopper-py --example rft_wrench_json

echo "== maturin develop --release (the extension, into $VENV)"
t1=$(date +%s)
(cd crates/py && VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" develop --release --locked --quiet 2>&1 | grep -v '^📦\|^🔗\|^🐍' || true)
"$VENV/bin/python" -c 'import sandhopper' || { echo "the extension did not install" >&2; exit 1; }
t2=$(date +%s)
after=$(rapier_rlibs)
echo "extension built in $((t2 - t1)) s; rapier rlibs in the target dir: $before before, $after after"
if [ "$after" -gt "$before" ] && [ "$before" -gt 0 ]; then
    echo "building the extension compiled rapier again: its features differ from the CI build" >&2
    exit 1
fi

echo "== pytest crates/py/tests"
SANDHOPPER_BIN="$CARGO_TARGET_DIR/release/sandhopper" \
RFT_WRENCH_JSON="$CARGO_TARGET_DIR/release/examples/rft_wrench_json" \
    "$VENV/bin/python" -m pytest -q crates/py/tests "$@"
echo "python tests: $(( $(date +%s) - t0 )) s in all"
