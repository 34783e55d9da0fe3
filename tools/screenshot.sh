#!/usr/bin/env bash
# Renders a screenshot of a sandhopper recording with the real Rerun viewer (headless).
#
#   tools/screenshot.sh FILE.rrd OUT.png [STEP] [WIDTHxHEIGHT]
#
# The viewer opens the recording at its last time. With STEP, the recording is first cut at
# that integrator step (`rerun rrd split --timeline step`; static data and the layout are kept),
# so the picture shows the last frame before STEP, e.g. the stepper in the sand with its stress
# arrows. WIDTHxHEIGHT is the window size in logical points (default 1600x900; the PNG is twice
# that on a HiDPI scale of 2).
#
# Not part of CI. Needs:
#   * the viewer, whose version must match the SDK (0.36.x):
#       pip install rerun-sdk==0.36.*        # provides the `rerun` binary
#       rerun analytics disable              # optional: no usage data
#   * a Vulkan driver; on a machine without a GPU, Mesa's software one (lavapipe, Debian's
#     package mesa-vulkan-drivers; without it the viewer panics "Failed to get render context"):
#       apt-get update && apt-get install -y mesa-vulkan-drivers
#     (the viewer warns "Software rasterizer detected"; that is expected and harmless here).
# Also handy: `rerun rrd verify FILE.rrd` checks that a recording loads.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 4 ]]; then
    echo "usage: $0 FILE.rrd OUT.png [STEP] [WIDTHxHEIGHT]" >&2
    exit 2
fi
rrd=$1
out=$2
step=${3:-}
size=${4:-1600x900}

if ! command -v rerun >/dev/null 2>&1; then
    echo "error: the Rerun viewer \`rerun\` is not on PATH." >&2
    echo "       Install it with: pip install rerun-sdk==0.36.*" >&2
    echo "       (and, without a GPU, Mesa's Vulkan driver: apt-get install -y mesa-vulkan-drivers)" >&2
    exit 127
fi
if [[ ! -f $rrd ]]; then
    echo "error: no such recording: $rrd" >&2
    exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

input=$rrd
if [[ -n $step ]]; then
    if ! [[ $step =~ ^[0-9]+$ ]]; then
        echo "error: STEP must be a non-negative integer, got '$step'" >&2
        exit 2
    fi
    rerun rrd split --output-dir "$work" --timeline step --time "$step" "$rrd" >"$work/split.log" 2>&1 || {
        cat "$work/split.log" >&2
        exit 1
    }
    # Parts are named <name>_<first>__<last>.rrd; the one with the smallest <first> covers
    # (-inf, STEP).
    input=""
    best=""
    for part in "$work"/*.rrd; do
        [[ -e $part ]] || continue
        first=$(basename "$part" | sed -E 's/.*_(-?[0-9]+)__-?[0-9]+\.rrd$/\1/')
        [[ $first =~ ^-?[0-9]+$ ]] || continue
        if [[ -z $best ]] || ((first < best)); then
            best=$first
            input=$part
        fi
    done
    if [[ -z $input ]]; then
        echo "error: \`rerun rrd split\` wrote no part before step $step" >&2
        exit 1
    fi
    # The part lists each layout's activation before the layout itself, and a viewer that
    # activates an empty layout shows no view; `rrd merge` writes each layout whole, then its
    # activation.
    if ! rerun rrd merge "$input" -o "$work/before_step.rrd" >"$work/merge.log" 2>&1; then
        cat "$work/merge.log" >&2
        exit 1
    fi
    input=$work/before_step.rrd
fi

# XDG_RUNTIME_DIR silences a warning of the windowing layer on headless machines. The viewer's
# own state (a blueprint the user changed and the viewer saved for the application id) lives in
# a fresh folder, so the picture always shows the layout the recording carries, whatever a
# viewer did on this machine before.
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$work}
export XDG_DATA_HOME=$work/data XDG_CONFIG_HOME=$work/config XDG_CACHE_HOME=$work/cache
mkdir -p "$XDG_DATA_HOME" "$XDG_CONFIG_HOME" "$XDG_CACHE_HOME"
# The listing goes to a file, not into `grep -q`: grep would stop reading at the first match and
# `rerun` die of the broken pipe (exit 102), which `pipefail` turns into a failure.
if [[ -n $step ]]; then
    if ! rerun rrd print "$input" >"$work/print.txt" 2>"$work/print.log"; then
        echo "error: \`rerun rrd print\` could not read the part of $rrd before step $step; its log:" >&2
        cat "$work/print.log" >&2
        exit 1
    fi
    if ! grep -q "Blueprint" "$work/print.txt"; then
        echo "error: the part of $rrd before step $step lost the recording's layout (blueprint)" >&2
        exit 1
    fi
fi
# `--port auto`: a viewer already listening on the default port must not take the file instead.
if ! rerun --headless --port auto "$input" --screenshot-to "$out" --window-size "$size" >"$work/viewer.log" 2>&1; then
    if grep -q "Failed to get render context" "$work/viewer.log"; then
        # No Vulkan driver: wgpu found no adapter it can render with.
        echo "error: the viewer found no Vulkan driver (\"Failed to get render context\")." >&2
        echo "       On a machine without a GPU, install Mesa's software Vulkan driver (lavapipe):" >&2
        echo "           apt-get update && apt-get install -y mesa-vulkan-drivers" >&2
        echo "       (Debian/Ubuntu; it puts lvp_icd.*.json in /usr/share/vulkan/icd.d)." >&2
        exit 1
    fi
    echo "error: the viewer failed; its log:" >&2
    cat "$work/viewer.log" >&2
    exit 1
fi
# A layout that fails to load leaves an empty viewer that still takes a picture: refuse it.
if grep -Eiq "failed to load|error" "$work/viewer.log"; then
    echo "error: the viewer reported a problem loading $input; its log:" >&2
    cat "$work/viewer.log" >&2
    exit 1
fi
if [[ ! -s $out ]]; then
    echo "error: the viewer wrote no screenshot; its log:" >&2
    cat "$work/viewer.log" >&2
    exit 1
fi
echo "wrote $out"
