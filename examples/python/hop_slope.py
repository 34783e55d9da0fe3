"""A hop controller in pure Python that climbs a hillside: the free Table 1 hopper of
``scenes/traverse_slope.toml`` (a 15 deg sandy slope, uphill +x, the attitude held in flight)
chooses each hop's lean (``hopper.launch_tilt_deg``) so as to climb as far as it can a hop, and
its direction (``hopper.launch_azimuth_deg``) so as to stay on the fall line y = 0.

Each hop is one ``sandhopper.World`` of the scene with ``traverse.hops = 1``: launch from rest
1.5 cm deep, flight, landing, settling. A plane hillside is the same everywhere up to a shift
along it, so hops are chained by adding their displacements (as ``hop_line.py`` does on flat
sand), each from the same rest state. How far a lean carries the hopper up the slope is not
monotonic in the lean (the landing decides: which edge of the plate bites first, and how far
the hopper slides back), so the controller does not fit a model: it searches. It keeps the
best lean seen so far, tries a step further in the direction that last helped, and reverses
and halves the step when a try does worse (a pattern search on the climb per hop), and keeps
the best lean once a try at a 1 deg step did worse. Against it,
the scene's fixed 15 deg lean.

    python examples/python/hop_slope.py [--hops 8] [--out hop_slope.png]
"""

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sandhopper as sh  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SLOPE_DEG = 15.0


def hop(base, tilt_deg, azimuth_deg):
    """One hop, launch to rest after landing: the body's displacement (m; its height also
    holds the spring's extension at rest), the summary."""
    scene = base.with_set({"hopper.launch_tilt_deg": tilt_deg,
                           "hopper.launch_azimuth_deg": azimuth_deg})
    w = sh.World(scene)
    start = w.state("body")["position_m"]
    while w.step(5000):
        pass
    end = w.state("body")["position_m"]
    return end - start, w.summary


class LeanSearch:
    """Pattern search on the climb per hop over the lean, within [lo, hi] deg."""

    def __init__(self, lean0=15.0, step=5.0, lo=2.0, hi=30.0, min_step=1.0):
        self.best = None  # (climb, lean)
        self.lean, self.step, self.dir = lean0, step, -1.0
        self.lo, self.hi, self.min_step = lo, hi, min_step
        self.settled = False  # a try at the smallest step did worse: keep the best lean

    def command(self):
        return self.lean

    def learn(self, lean, climb):
        if self.settled:
            return
        if self.best is None or climb > self.best[0]:
            self.best = (climb, lean)
        elif self.step <= self.min_step:
            self.settled, self.lean = True, self.best[1]
            return
        else:
            self.dir = -self.dir
            self.step = max(self.step / 2.0, self.min_step)
        nxt = self.best[1] + self.dir * self.step
        if not self.lo <= nxt <= self.hi:
            self.dir = -self.dir
            nxt = self.best[1] + self.dir * self.step
        self.lean = min(max(nxt, self.lo), self.hi)


def plot(results):
    """The climb per hop and the rest points seen from above, of each named path (rows x, y, z
    of the rest points, m)."""
    fig, (climb, top) = plt.subplots(1, 2, figsize=(10, 3.8))
    for name, p in results.items():
        climbs = np.diff(p[:, 0])
        climb.plot(np.arange(1, len(climbs) + 1), climbs, "o-", label=name)
        top.plot(p[:, 0], p[:, 1], "o-", label=name)
    climb.axhline(0.0, color="k", lw=0.8, ls=":")
    climb.set_xlabel("hop")
    climb.set_ylabel("climb along the fall line [m]")
    climb.set_title(f"Up a {SLOPE_DEG:g} deg sandy slope")
    climb.legend(fontsize=8)
    top.axhline(0.0, color="k", lw=0.8, ls=":")
    # An across range of at least a tenth of the distance covered: a path on the fall line
    # (y of round-off, 1e-18 m) is drawn as the straight line it is, not as noise.
    span = max(float(np.ptp(np.concatenate([p[:, 0] for p in results.values()]))), 0.1)
    wide = max(0.1 * span, 1.2 * max(float(np.abs(p[:, 1]).max()) for p in results.values()))
    top.set_ylim(-wide, wide)
    top.legend(fontsize=8)
    top.set_xlabel("x (uphill) [m]")
    top.set_ylabel("y (across) [m]")
    top.set_title("Rest points after each hop, from above")
    for ax in (climb, top):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hops", type=int, default=8)
    ap.add_argument("--out", default="hop_slope.png")
    a = ap.parse_args()

    base = sh.Scene.load(ROOT / "scenes/traverse_slope.toml", set={"traverse.hops": 1})
    results = {}
    for name, controlled in (("controller", True), ("fixed lean 15 deg", False)):
        search = LeanSearch()
        pos = np.zeros(3)
        path = [pos.copy()]
        for i in range(a.hops):
            lean = search.command() if controlled else 15.0
            # Back towards the fall line: aim 0.3 m ahead (the scene's lookahead).
            az = math.degrees(math.atan2(-pos[1], 0.3))
            d, summary = hop(base, lean, az)
            if summary["stop_reason"] != "hops done":
                print(f"{name:>18} hop {i + 1}: stopped ({summary['stop_reason']})")
                break
            search.learn(lean, d[0])
            pos = pos + d
            path.append(pos.copy())
            print(f"{name:>18} hop {i + 1}: lean {lean:5.2f} deg towards {az:6.2f} deg -> "
                  f"{d[0]:+.3f} m up the slope, {d[1]:+.3f} m across")
        results[name] = np.array(path)

    plot(results).savefig(a.out, dpi=120)
    for name, p in results.items():
        climbs = np.diff(p[:, 0])
        print(f"{name}: {len(climbs)} hops, {p[-1, 0]:.3f} m up the slope "
              f"({p[-1, 0] * math.tan(math.radians(SLOPE_DEG)):.3f} m higher on the hillside), "
              f"mean {climbs.mean():.3f} m a hop (last half {climbs[len(climbs) // 2:].mean():.3f}), "
              f"max |y| {np.abs(p[:, 1]).max():.4f} m")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
