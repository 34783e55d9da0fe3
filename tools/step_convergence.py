#!/usr/bin/env python3
"""Convergence of the paper hop against the contact step.

For each configuration (the `rft`, `rft3d` and `paper` laws on scenes/paper_vertical.toml, and
scenes/paper_calibrated.toml) and each Table 2 angle it runs `sandhopper run --json` at each
`solver.dt_contact_s` of --dts and prints markdown tables: the rise and the max sinkage against
their dt -> 0 limit (first-order Richardson `2 R(h/2) - R(h)` from the two finest steps), the
books' residual relative to the energy put in, the steps, and the observed order
`log2((R(4h) - R(2h)) / (R(2h) - R(h)))` of the three finest. `--set` adds a scene override to
every run. BENCHMARKS.md, "Convergence against the step, every law".

Usage: tools/step_convergence.py [--bin BIN] [--dts 1.6e-4,...] [--jobs 2] [--set KEY=V ...]
           [--configs rft,...] [--angles 90,...] [--raw OUT.json] [--from OUT.json]
"""

import argparse
import json
import math
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
ANGLES = [90, 75, 60, 45, 30, 25, 20]
CONFIGS = {
    "rft": ("scenes/paper_vertical.toml", ["medium.law=rft"]),
    "rft3d": ("scenes/paper_vertical.toml", ["medium.law=rft3d"]),
    "paper": ("scenes/paper_vertical.toml", ["medium.law=paper"]),
    "calibrated": ("scenes/paper_calibrated.toml", []),
}


def run(binary, scene, sets):
    cmd = [binary, "run", os.path.join(ROOT, scene), "--json"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    s = json.loads(out)
    e = s["energy"]
    return {
        "rise": s["max_body_rise_m"],
        "sink": s["max_sinkage_m"],
        "books": e["residual_j"] / e["spring_j"],
        "steps": s["steps"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(
        os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "sandhopper"))
    ap.add_argument("--dts", default="1.6e-4,8e-5,4e-5,2e-5,1e-5,5e-6,2.5e-6,1.25e-6")
    ap.add_argument("--set", dest="sets", action="append", default=[])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--configs", default=",".join(CONFIGS))
    ap.add_argument("--angles", default=",".join(map(str, ANGLES)))
    ap.add_argument("--raw")
    ap.add_argument("--from", dest="src")
    a = ap.parse_args()
    dts = [float(x) for x in a.dts.split(",") if x]
    configs = a.configs.split(",")
    angles = [int(x) for x in a.angles.split(",")]
    jobs = []
    for c in configs:
        scene, sets = CONFIGS[c]
        for ang in angles:
            base = sets + [f"stepper.slope_deg={ang}"]
            for dt in dts:
                jobs.append(((c, ang, "dt", dt), scene, base + a.sets + [f"solver.dt_contact_s={dt}"]))
    if a.src:
        with open(a.src) as f:
            res = {tuple(k): v for k, v in json.load(f)}
    else:
        with ThreadPoolExecutor(a.jobs) as ex:
            outs = list(ex.map(lambda j: run(a.bin, j[1], j[2]), jobs))
        res = {j[0]: o for j, o in zip(jobs, outs)}
    if a.raw:
        with open(a.raw, "w") as f:
            json.dump([[list(k), v] for k, v in res.items()], f)
    for c in configs:
        print(f"\n#### `{c}`: rise / sinkage against the limit, books' residual, all in %, (steps)\n")
        hdr = "| angle | limit rise (m) | order rise | limit sinkage (m) | order sinkage |"
        hdr += "".join(f" {dt:g} |" for dt in dts)
        print(hdr)
        print("|---" * (5 + len(dts)) + "|")
        for ang in angles:
            r = [res[(c, ang, "dt", dt)] for dt in dts]
            lim = {q: 2 * r[-1][q] - r[-2][q] for q in ("rise", "sink")}

            def order(q):
                d1, d2 = r[-3][q] - r[-2][q], r[-2][q] - r[-1][q]
                return math.log2(d1 / d2) if d1 * d2 > 0 else float("nan")

            cells = "".join(
                f" {100 * (x['rise'] / lim['rise'] - 1):+.3f} / {100 * (x['sink'] / lim['sink'] - 1):+.3f} / {100 * x['books']:+.4f} ({x['steps']}) |"
                for x in r)
            print(f"| {ang} | {lim['rise']:.6f} | {order('rise'):.2f} | {lim['sink']:.6f} | {order('sink'):.2f} |{cells}")


if __name__ == "__main__":
    main()
