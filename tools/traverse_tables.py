#!/usr/bin/env python3
"""README's traverse tables, measured: each row is `sandhopper run SCENE --set ... --json`, the
distance of each hop along the heading (+x: `landing_m - launch_m`), the net distance, the stop,
the cost of transport and the energy books' residual as a share of the energy put in. Prints
Markdown. (README's slope x gravity table is `sandhopper sweep`'s, the command README gives.)

  python3 tools/traverse_tables.py [--bin PATH] [--only ROW_SUBSTRING]
"""

import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ROWS = [
    ("uphill, `traverse_slope.toml`", "traverse_slope.toml", []),
    ("flat, `traverse_slope.toml --set terrain.slope_deg=0`", "traverse_slope.toml", ["terrain.slope_deg=0"]),
    ("downhill, `--set terrain.downhill_azimuth_deg=0`", "traverse_slope.toml", ["terrain.downhill_azimuth_deg=0"]),
    ("downhill, plate on the hillside, 5 deg lean (`stepper.slope_deg=75`, `hopper.launch_tilt_deg=5`)",
     "traverse_slope.toml", ["terrain.downhill_azimuth_deg=0", "stepper.slope_deg=75", "hopper.launch_tilt_deg=5"]),
    ("flat, Earth, `traverse_flat.toml` (10 deg lean)", "traverse_flat.toml", []),
    ("flat, Earth, 15 deg lean (`--set hopper.launch_tilt_deg=15`)", "traverse_flat.toml", ["hopper.launch_tilt_deg=15"]),
    ("flat, Moon, `traverse_flat.toml --set world.gravity_m_per_s2=1.62`", "traverse_flat.toml", ["world.gravity_m_per_s2=1.62"]),
    ("flat, Moon, 5 deg lean", "traverse_flat.toml", ["world.gravity_m_per_s2=1.62", "hopper.launch_tilt_deg=5"]),
    ("flat, Moon, sand not scaled (`medium.scale_with_gravity=false`, `stop.t_max_s=100`)", "traverse_flat.toml",
     ["world.gravity_m_per_s2=1.62", "medium.scale_with_gravity=false", "stop.t_max_s=100"]),
]


def run(binary, scene, sets, hops=10):
    args = [binary, "run", os.path.join(ROOT, "scenes", scene), "--json", "--set", f"traverse.hops={hops}"]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {out.returncode}\n{out.stderr}")
    return json.loads(out.stdout)


def books(s):
    e = s["energy"]
    e_in = e["spring_j"] + (e.get("actuator_in_j") or 0.0)  # Energy::energy_in_j
    return 100.0 * e["residual_j"] / e_in if e_in else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "sandhopper"))
    ap.add_argument("--only")
    a = ap.parse_args()
    print("| run | " + " | ".join(str(k) for k in range(1, 11)) + " | net (m) | stop | cost of transport | books |")
    print("|---|" + "---|" * 14)
    for label, scene, sets in ROWS:
        if a.only and a.only not in label:
            continue
        s = run(a.bin, scene, sets)
        hops = s.get("hops") or []
        along = [h["landing_m"][0] - h["launch_m"][0] for h in hops]
        cells = [f"{d:.3f}" for d in along] + [""] * (10 - len(along))
        if s.get("stuck") and not hops:
            cells[0] = "(stuck)"
        cot = s.get("cost_of_transport")
        print(f"| {label} | " + " | ".join(cells[:10])
              + f" | {s['total_distance_m']:.2f} | {s['stop_reason']} | {'' if cot is None else f'{cot:.3g}'} | {books(s):.2f} % |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
