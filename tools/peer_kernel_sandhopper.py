#!/usr/bin/env python3
"""The Rust kernel called from Python (`sandhopper.rft_wrench`) on the benchmark's plate and
motion, timed: the Python side of `tools/peer_compare.sh` beside the numpy peer.

Two ways are timed: with a prepared `sandhopper.Mesh` (the kernel call alone, plus the binding's
argument handling) and with the raw numpy arrays (which also converts the mesh for the kernel
on every call). The number of kernel threads is rayon's: `RAYON_NUM_THREADS` (default: the
cores).

  RAYON_NUM_THREADS=1 python3 tools/peer_kernel_sandhopper.py --mesh plate.json --json
"""

import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peer_kernel_numpy import bench_motion, load_mesh, plate  # noqa: E402

import sandhopper as sh  # noqa: E402


def median_time(f, repeat, min_s=1.0):
    """Median seconds per call over batches of `repeat` calls, for at least `min_s` s."""
    f()
    times = []
    t_end = time.perf_counter() + min_s
    while len(times) < repeat or time.perf_counter() < t_end:
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), len(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", help="facet file (.json), body frame")
    ap.add_argument("--plate", type=int, metavar="FACETS", default=100000)
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    v, t = load_mesh(a.mesh) if a.mesh else plate(a.plate)
    v = np.ascontiguousarray(v, dtype=np.float64)
    t = np.ascontiguousarray(t, dtype=np.int64)
    m = bench_motion()
    args = dict(position=m["translation_m"], rotation=m["rotation"],
                velocity=m["linear_velocity_m_per_s"], angular_velocity=m["angular_velocity_rad_per_s"],
                zeta=m["zeta"], surface_z=m["surface_z_m"], about=m["reference_point_m"])
    mesh = sh.Mesh(v, t)
    w = sh.rft_wrench(mesh, **args)
    t_mesh, n_mesh = median_time(lambda: sh.rft_wrench(mesh, **args), a.repeat)
    t_arrays, n_arrays = median_time(lambda: sh.rft_wrench(v, t, **args), max(5, a.repeat // 20))
    out = {
        "facets": len(mesh),
        "threads": os.environ.get("RAYON_NUM_THREADS", "all"),
        "loaded_facets": w["loaded_facets"],
        "force_n": w["force_n"].tolist(),
        "torque_n_m": w["torque_n_m"].tolist(),
        "seconds_per_call_mesh": t_mesh,
        "calls_mesh": n_mesh,
        "seconds_per_call_arrays": t_arrays,
        "calls_arrays": n_arrays,
    }
    if a.json:
        print(json.dumps(out))
    else:
        for k, x in out.items():
            print(f"{k}: {x}")


if __name__ == "__main__":
    main()
