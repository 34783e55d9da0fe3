"""A hop controller in pure Python: a free hopper (``scenes/oblique_hop.toml``) pushed
sideways by a steady wind keeps to the straight line y = 0 while it hops along +x, by choosing
each hop's lean (``hopper.launch_tilt_deg``) and its direction (``hopper.launch_azimuth_deg``).

Each hop is one ``sandhopper.World`` from launch to landing (flat sand is the same everywhere,
so hops are chained by adding their displacements). The wind is an external force on the body,
held through ``World.apply_wrench``; the controller does not know it. It learns, from the hops
it has made, (a) how far one degree of lean carries the hopper and (b) the drift the wind adds,
and aims the next hop at the point one step ahead on the line.

    python examples/python/hop_line.py [--hops 8] [--wind 0.04] [--out hop_line.png]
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


def hop(base, tilt_deg, azimuth_deg, wind_n):
    """One hop, launch to landing: the body's horizontal displacement (m) and the steps."""
    scene = base.with_set({"hopper.launch_tilt_deg": tilt_deg,
                           "hopper.launch_azimuth_deg": azimuth_deg,
                           "stop.at": "landing"})
    w = sh.World(scene)
    start = w.state("body")["position_m"]
    w.apply_wrench("body", [0.0, wind_n, 0.0])
    while w.step(2000):
        pass
    end = w.state("body")["position_m"]
    return (end - start)[:2], w.summary


class LineController:
    """Aim each hop at the point `step_m` ahead on y = 0, from a model of the hop learned
    online: displacement = gain * tilt * (cos az, sin az) + drift."""

    def __init__(self, step_m, tilt0_deg=8.0, max_tilt_deg=25.0):
        self.step_m = step_m
        self.gain = None  # m per degree of lean
        self.drift = np.zeros(2)
        self.tilt0 = tilt0_deg
        self.max_tilt = max_tilt_deg
        self.seen = []

    def command(self, pos):
        target = np.array([pos[0] + self.step_m, 0.0])
        if self.gain is None:
            return self.tilt0, 0.0
        want = target - pos - self.drift
        tilt = min(np.hypot(*want) / self.gain, self.max_tilt)
        return tilt, math.degrees(math.atan2(want[1], want[0]))

    def learn(self, tilt, az_deg, d):
        self.seen.append((tilt, az_deg, d))
        # Least squares over the hops so far: d = gain * tilt * u(az) + drift.
        rows, rhs = [], []
        for t, a, dd in self.seen:
            u = np.array([math.cos(math.radians(a)), math.sin(math.radians(a))])
            for k in range(2):
                rows.append([t * u[k], 1.0 if k == 0 else 0.0, 1.0 if k == 1 else 0.0])
                rhs.append(dd[k])
        if len(self.seen) == 1:
            # One hop: the along-line part is the gain, the cross part the drift.
            self.gain = max(d[0] / tilt, 1e-4)
            self.drift = np.array([0.0, d[1]])
            return
        sol, *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
        self.gain = max(sol[0], 1e-4)
        self.drift = sol[1:]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hops", type=int, default=8)
    ap.add_argument("--wind", type=float, default=0.04, help="sideways force on the body, N")
    ap.add_argument("--step", type=float, default=0.15, help="wanted progress per hop, m")
    ap.add_argument("--out", default="hop_line.png")
    a = ap.parse_args()

    base = sh.Scene.load(ROOT / "scenes/oblique_hop.toml")
    results = {}
    for name, controlled in (("controller", True), ("fixed lean, no control", False)):
        ctl = LineController(a.step)
        pos = np.zeros(2)
        path = [pos.copy()]
        for i in range(a.hops):
            tilt, az = ctl.command(pos) if controlled else (ctl.tilt0, 0.0)
            d, summary = hop(base, tilt, az, a.wind)
            ctl.learn(tilt, az, d)
            pos = pos + d
            path.append(pos.copy())
            print(f"{name:>24} hop {i + 1}: lean {tilt:5.2f} deg towards {az:7.2f} deg -> "
                  f"({pos[0]:+.3f}, {pos[1]:+.3f}) m, {summary['steps']} steps")
        results[name] = np.array(path)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name, p in results.items():
        ax.plot(p[:, 0], p[:, 1], "o-", label=name)
    ax.axhline(0.0, color="k", lw=0.8, ls=":")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Landing points, wind {a.wind} N along +y")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    y = results["controller"][1:, 1]
    print(f"controller: max |y| over the last half of the hops {np.abs(y[len(y) // 2:]).max():.4f} m; "
          f"uncontrolled: final |y| {abs(results['fixed lean, no control'][-1, 1]):.4f} m")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
