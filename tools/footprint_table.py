#!/usr/bin/env python3
"""docs/physics/terrain.md section 5's table, measured: each scene's 5 hops with
`terrain.footprints` off and on (5 mm cells), per hop the rise (m), horizontal distance (m),
maximum sinkage below the local surface (mm) and crater depth (mm), then the total distances.
Prints Markdown.

  python3 tools/footprint_table.py [--bin PATH]
"""

import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROWS = [
    ("vertical, flat", "traverse_flat.toml", ["hopper.launch_tilt_deg=0"]),
    ("`traverse_flat` (10 deg lean)", "traverse_flat.toml", []),
    ("`traverse_slope` (15 deg uphill)", "traverse_slope.toml", []),
]


def run(binary, scene, sets):
    args = [binary, "run", os.path.join(ROOT, "scenes", scene), "--json", "--set", "traverse.hops=5"]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {out.returncode}\n{out.stderr}")
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "sandhopper"))
    a = ap.parse_args()
    print("| scene | hop | rise off | rise on | distance off | distance on | sinkage off | sinkage on | crater |")
    print("|---|---|---|---|---|---|---|---|---|")
    totals = []
    for label, scene, sets in ROWS:
        off = run(a.bin, scene, sets)
        on = run(a.bin, scene, sets + ["terrain.footprints=true"])
        for k in range(max(len(off["hops"]), len(on["hops"]))):
            ho = off["hops"][k] if k < len(off["hops"]) else None
            hn = on["hops"][k] if k < len(on["hops"]) else None
            f = lambda h, key, s=1.0, d=3: "" if h is None else f"{s * h[key]:.{d}f}"
            crater = "" if hn is None or hn.get("crater_depth_m") is None else f"{1e3 * hn['crater_depth_m']:.1f}"
            print(f"| {label if k == 0 else ''} | {k + 1} | {f(ho, 'rise_m')} | {f(hn, 'rise_m')} | {f(ho, 'distance_m')} | "
                  f"{f(hn, 'distance_m')} | {f(ho, 'max_sinkage_m', 1e3, 1)} | {f(hn, 'max_sinkage_m', 1e3, 1)} | {crater} |")
        totals.append((label, off["total_distance_m"], on["total_distance_m"]))
        sys.stdout.flush()
    print()
    for label, o, n in totals:
        change = f"{100 * (n - o) / o:+.0f} %" if abs(o) > 1e-6 else "no distance without footprints"
        print(f"total distance over 5 hops, {label}: {o:.2f} m off, {n:.2f} m on ({change})")


if __name__ == "__main__":
    main()
