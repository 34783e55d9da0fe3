#!/usr/bin/env python3
"""The 20 deg case: rises with the start conditions that the seed paper blames.

For each scene and stepper angle it runs the baseline, a settle-before-fire start (from the
scene's 1 mm sinkage and from the surface), heaps of sand over the plate's footprint
(tools/make_heap.py) and settle plus heap, and prints a markdown table of `max_body_rise_m`
(docs/validation/twenty-degrees.md).

Usage: tools/twenty_degrees.py [--bin target/release/sandhopper] [--angles 20,25,30]
           [--scenes scenes/paper_calibrated.toml,scenes/paper_vertical.toml] [--jobs 2]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
Z0_M = 0.001  # the scenes' initial_sinkage_m


def heap_sets(tmp, height_m, slope_deg, x_min_m=None):
    out = os.path.join(tmp, f"heap_{height_m}_{slope_deg}_{x_min_m}.csv")
    cmd = [sys.executable, os.path.join(HERE, "make_heap.py"), "--height-m", str(height_m),
           "--slope-deg", str(slope_deg), "--out", out, "--sinkage-m", str(Z0_M)]
    if x_min_m is not None:
        cmd += ["--x-min-m", str(x_min_m)]
    sets = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()
    return [s for s in sets if s != "--set"]


def cases(tmp, slope_deg):
    settle = ["hopper.settle_before_fire=true"]
    yield "baseline (z0 = 1 mm)", []
    yield "settle from z0", settle
    yield "settle from the surface", settle + ["stepper.initial_sinkage_m=0"]
    for h in (0.002, 0.005, 0.010):
        yield f"heap {h * 1e3:g} mm", heap_sets(tmp, h, slope_deg)
    yield "heap 5 mm, lower half", heap_sets(tmp, 0.005, slope_deg, x_min_m=0.0)
    for h in (0.002, 0.005, 0.010):
        yield f"settle + heap {h * 1e3:g} mm", settle + heap_sets(tmp, h, slope_deg)


def run(binary, scene, slope_deg, sets):
    cmd = [binary, "run", scene, "--json", "--set", f"stepper.slope_deg={slope_deg}"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": p.stderr.strip().splitlines()[-1:] or [f"exit {p.returncode}"]}
    return json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/sandhopper"))
    ap.add_argument("--angles", default="20,25,30")
    ap.add_argument("--scenes",
                    default="scenes/paper_calibrated.toml,scenes/paper_vertical.toml")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    angles = [float(x) for x in a.angles.split(",")]
    scenes = [os.path.join(ROOT, s) if not os.path.isabs(s) else s for s in a.scenes.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        jobs = []
        for sc in scenes:
            for ang in angles:
                for name, sets in cases(tmp, ang):
                    jobs.append((sc, ang, name, sets))
        with ThreadPoolExecutor(a.jobs) as ex:
            res = list(ex.map(lambda j: run(a.bin, j[0], j[1], j[3]), jobs))
    table = {}
    for (sc, ang, name, _), r in zip(jobs, res):
        table.setdefault(os.path.basename(sc), {}).setdefault(name, {})[ang] = r
    for sc, rows in table.items():
        print(f"\n### {sc}\n")
        print("| start | " + " | ".join(f"{x:g} deg" for x in angles) + " |")
        print("|---|" + "---|" * len(angles))
        for name, by in rows.items():
            cells = []
            for ang in angles:
                r = by[ang]
                if "error" in r:
                    cells.append("error: " + " ".join(r["error"]))
                    continue
                c = f"{r['max_body_rise_m']:.3f}"
                h = r.get("settle_hold")
                if h:
                    c += f" (D* {h['depth_m'] * 1e3:.2f} mm, {h['released_s'] * 1e3:.0f} ms)"
                res_j = r["energy"]["residual_j"]
                if abs(res_j) > 0.0035:  # 0.5 % of the spring's 0.70 J
                    c += f" [books off by {res_j:.2e} J]"
                cells.append(c)
            print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
