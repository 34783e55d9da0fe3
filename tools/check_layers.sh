#!/usr/bin/env bash
# The layer rule (ARCHITECTURE.md): the physics and input crates know neither rapier nor rerun,
# only the visualisation crate (and the binary and the Python bindings through it) knows rerun,
# only the bindings know Python, and no crate depends on a layer above its own.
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
deny sandhopper-scene 'rapier3d-f64|rapier3d|rerun|re_sdk'
deny sandhopper-sim 'rerun|re_sdk'
deny sandhopper-sweep 'rerun|re_sdk'
deny sandhopper-fit 'rerun|re_sdk'
deny sandhopper-optimize 'rerun|re_sdk'
deny sandhopper-validate 'rerun|re_sdk'
# Dependencies point one way (ARCHITECTURE.md): no crate depends on a layer above it.
deny sandhopper-rft 'sandhopper-(scene|paper|sim|sweep|viz|plot)'
deny sandhopper-scene 'sandhopper-(paper|sim|sweep|viz|plot)'
deny sandhopper-paper 'sandhopper-(sim|sweep|viz|plot)'
deny sandhopper-sim 'sandhopper-(paper|sweep|viz|plot)'
deny sandhopper-sweep 'sandhopper-(viz|plot)'
deny sandhopper-viz 'sandhopper-(sweep|paper|plot|fit)'
deny sandhopper-sweep 'sandhopper-(fit|optimize)'
deny sandhopper-fit 'sandhopper-optimize'
deny sandhopper-optimize 'sandhopper-(fit|viz)'
deny sandhopper-validate 'sandhopper-(optimize|viz)'
# The Python bindings sit beside the command line on top: nothing depends on either, and
# neither on the other.
for c in sandhopper-rft sandhopper-scene sandhopper-paper sandhopper-sim sandhopper-sweep \
    sandhopper-fit sandhopper-optimize sandhopper-validate sandhopper-plot sandhopper-viz sandhopper; do
  deny "$c" 'sandhopper-py'
done
deny sandhopper-py 'sandhopper'
# Only the bindings know Python.
for c in sandhopper-rft sandhopper-scene sandhopper-paper sandhopper-sim sandhopper-sweep \
    sandhopper-fit sandhopper-optimize sandhopper-plot sandhopper-viz sandhopper; do
  deny "$c" 'pyo3|numpy'
done
exit $fail
