#!/usr/bin/env python3
"""Write a heightfield CSV with a heap of sand over a plate stepper's footprint.

The heap is flat at height H over the horizontal footprint of the tilted plate (its whole
projection on the bed, plus a margin), and falls to the flat bed (0) over a smooth cosine edge
of a few mm. Depth in the sandbox is vertical under the local surface (docs/physics/terrain.md),
so every facet under the heap gets H more sand above it: the seed paper's Fig. 12 (sand lying
over part of the stepper), with no new physics.

The plate (`stepper.shape = "plate"`) has its height along x, its width along y and its
thickness along z in its own frame; `slope_deg` = phi tilts it about y by beta = 90 - phi with
the lower edge towards +x, centred on the origin. Its footprint is |x| <= h/2 cos(beta) +
t/2 sin(beta), |y| <= w/2.

On a heightfield the sandbox places the stepper with its deepest vertex `initial_sinkage_m`
below the LOCAL surface. Every vertex lies under the flat top of the heap, so to keep the plate
where it is on the flat bed (z0 below z = 0) and add H of sand over it, run with
`stepper.initial_sinkage_m = z0 + H`; the tool prints the `--set` arguments that do that.

Usage:
  tools/make_heap.py --height-m 0.005 --slope-deg 20 --out heap.csv [--sinkage-m 0.001]
      [--width-m 0.08] [--plate-height-m 0.06] [--thickness-m 0.004]
      [--margin-m 0.002] [--edge-m 0.003] [--cell-m 0.001] [--half-extent-m 0.12]
"""

import argparse
import math
import sys


def footprint_half_m(plate_height_m, width_m, thickness_m, slope_deg):
    """Half sizes (x, y) of the tilted plate's horizontal projection, m."""
    beta = math.radians(90.0 - slope_deg)
    hx = 0.5 * plate_height_m * math.cos(beta) + 0.5 * thickness_m * math.sin(beta)
    return hx, 0.5 * width_m


def heap_height_m(x, y, box, height_m, edge_m):
    """H inside the box `(x_lo, x_hi, y_half)`, a cosine fall to 0 over `edge_m` outside it."""
    dx = max(x - box[1], box[0] - x, 0.0)
    dy = max(abs(y) - box[2], 0.0)
    d = math.hypot(dx, dy)
    if d <= 0.0:
        return height_m
    if d >= edge_m:
        return 0.0
    return height_m * 0.5 * (1.0 + math.cos(math.pi * d / edge_m))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--height-m", type=float, required=True, help="heap height H, m (>= 0)")
    p.add_argument("--slope-deg", type=float, required=True, help="stepper.slope_deg (phi)")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--sinkage-m", type=float, default=0.001, help="z0 on the flat bed, m")
    p.add_argument("--width-m", type=float, default=0.08)
    p.add_argument("--plate-height-m", type=float, default=0.06)
    p.add_argument("--thickness-m", type=float, default=0.004)
    p.add_argument("--margin-m", type=float, default=0.002, help="flat top beyond the footprint")
    p.add_argument("--edge-m", type=float, default=0.003, help="width of the cosine edge")
    p.add_argument("--cell-m", type=float, default=0.001, help="node spacing")
    p.add_argument("--x-min-m", type=float, default=None,
                   help="heap only from this x on (e.g. 0: over the lower half of the plate, "
                        "whose lower edge is at +x); default: the whole footprint")
    p.add_argument("--half-extent-m", type=float, default=0.12, help="grid half size")
    a = p.parse_args()
    if not (a.height_m >= 0.0 and 0.0 < a.slope_deg <= 90.0 and a.cell_m > 0.0
            and a.edge_m > 0.0 and a.margin_m >= 0.0 and a.half_extent_m > 0.0):
        print("make_heap: need --height-m >= 0, 0 < --slope-deg <= 90, positive --cell-m, "
              "--edge-m, --half-extent-m and --margin-m >= 0", file=sys.stderr)
        sys.exit(2)
    hx, hy = footprint_half_m(a.plate_height_m, a.width_m, a.thickness_m, a.slope_deg)
    x_lo = -hx - a.margin_m if a.x_min_m is None else a.x_min_m
    box = (x_lo, hx + a.margin_m, hy + a.margin_m)
    if not box[0] < box[1]:
        print("make_heap: --x-min-m must lie below the footprint's +x end", file=sys.stderr)
        sys.exit(2)
    if max(-box[0], box[1], box[2]) + a.edge_m >= a.half_extent_m:
        print("make_heap: the heap does not fit in --half-extent-m", file=sys.stderr)
        sys.exit(2)
    n = 2 * int(round(a.half_extent_m / a.cell_m)) + 1  # odd: a node at (0, 0)
    x0 = -(n - 1) / 2 * a.cell_m
    lines = [
        f"# heap H = {a.height_m} m over the footprint of a plate at phi = {a.slope_deg} deg",
        f"# footprint half sizes {hx:.6f} x {hy:.6f} m, margin {a.margin_m} m, edge {a.edge_m} m",
        f"# heap top over x in [{box[0]:.6f}, {box[1]:.6f}] m, |y| <= {box[2]:.6f} m",
        f"# {n} x {n} nodes, cell {a.cell_m} m, centred on (0, 0)",
    ]
    for j in range(n):
        y = x0 + j * a.cell_m
        row = (heap_height_m(x0 + i * a.cell_m, y, box, a.height_m, a.edge_m) for i in range(n))
        lines.append(",".join(f"{v:.9g}" for v in row))
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    import os
    os.replace(tmp, a.out)
    print(f"--set terrain.heightfield_file={os.path.abspath(a.out)} "
          f"--set terrain.cell_size_m={a.cell_m} "
          f"--set stepper.initial_sinkage_m={a.sinkage_m + a.height_m:.9g}")


if __name__ == "__main__":
    main()
