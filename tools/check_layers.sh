#!/usr/bin/env bash
# The layer rule (ARCHITECTURE.md): the physics crates know neither rapier nor rerun, and only
# the visualisation crate (and the binary through it) knows rerun.
set -euo pipefail
cd "$(dirname "$0")/.."
fail=0
deny() { # crate, forbidden dependency pattern
  if cargo tree --locked -p "$1" -e normal --prefix none 2>/dev/null | grep -Eq "^($2) v"; then
    echo "layer violation: $1 depends on $(cargo tree --locked -p "$1" -e normal --prefix none | grep -E "^($2) v" | head -1)"
    fail=1
  else
    echo "ok: $1 does not depend on $2"
  fi
}
deny sandhopper-rft 'rapier3d-f64|rapier3d|parry3d-f64|parry3d|rerun|re_sdk'
deny sandhopper-paper 'rapier3d-f64|rapier3d|parry3d-f64|parry3d|rerun|re_sdk'
deny sandhopper-plot 'rapier3d-f64|rerun|re_sdk'
deny sandhopper-sim 'rerun|re_sdk'
exit $fail
