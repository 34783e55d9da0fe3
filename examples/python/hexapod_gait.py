"""The hexapod of ``scenes/hexapod_walk.toml`` walked by a gait written in Python: every step, the
twelve position drives' targets are set from an alternating-tripod gait table computed here
(the scene's own target files are replaced), and the world is stepped.

The gait is the one ``tools/make_robots.py`` writes into the scene's tables: the legs stand
still until ``START_S - RAMP_S``, go to their first targets by ``START_S``, then each leg's
cycle of ``PERIOD_S``: stance (the hip's yaw from ``+YAW_AMP`` to ``-YAW_AMP`` at a constant
rate, the foot down), swing (the yaw back along a half cosine, the foot lifted by a half sine of
``LIFT`` rad). Tripod a (lf, rm, lb) starts mid-stance, tripod b (rf, lm, rb) mid-swing. It
prints how far the body went, its mean speed, and the share of the robot's weight the sand
carried on average.

    python examples/python/hexapod_gait.py [--t 3.5] [--yaw 0.35]
"""

import argparse
import math
import pathlib

import numpy as np

import sandhopper as sh

ROOT = pathlib.Path(__file__).resolve().parents[2]

YAW_AMP = 0.35
LIFT = 0.5
PERIOD_S = 1.0
START_S = 0.5
RAMP_S = 0.1
TRIPODS = {"a": (("lf", "rm", "lb"), 0.25), "b": (("rf", "lm", "rb"), 0.75)}
# The foot's reach from the hip's yaw axis (coxa plus leg, tools/make_robots.py), m.
REACH_M = 0.08


def gait(t, phase0, yaw_amp=YAW_AMP):
    """One leg's (yaw, lift) targets (rad) at time ``t``; ``phase0``: its phase at ``START_S``."""
    if t < START_S - RAMP_S:
        return 0.0, 0.0
    if t < START_S:
        s = (t - (START_S - RAMP_S)) / RAMP_S
        yaw, lift = gait(START_S, phase0, yaw_amp)
        return s * yaw, s * lift
    ph = (phase0 + (t - START_S) / PERIOD_S) % 1.0
    if ph < 0.5:
        return yaw_amp * (1.0 - 4.0 * ph), 0.0
    u = (ph - 0.5) / 0.5
    return -yaw_amp * math.cos(math.pi * u), LIFT * math.sin(math.pi * u)


def no_slip_m(t_s, yaw_amp=YAW_AMP):
    """How far the body goes from ``START_S`` to ``t_s`` when no foot slips: each half cycle a
    tripod's stance carries it by the chord of the foot's arc, ``2 r sin(a)``."""
    return max(t_s - START_S, 0.0) / PERIOD_S * 2.0 * 2.0 * REACH_M * math.sin(yaw_amp)


def walk(t_s=3.5, yaw_amp=YAW_AMP, dt=None):
    """Walk to ``t_s``; returns the distance (m, of the base's centre of mass along +x from
    ``START_S``), the mean speed after ``START_S`` (m/s), the sand's mean vertical force on the
    feet over the robot's weight after ``START_S``, and the steps taken."""
    sets = {} if dt is None else {"solver.dt_contact_s": dt, "solver.dt_flight_s": dt}
    w = sh.GeneralWorld(ROOT / "scenes/hexapod_walk.toml", sets)
    base = w.bodies.index("base")
    feet = [w.bodies.index(f"{leg}_leg") for legs, _ in TRIPODS.values() for leg in legs]
    mass = sum(w.body(k)["mass_kg"] for k in range(len(w.bodies)))
    legs = [(leg, phase0) for legs, phase0 in TRIPODS.values() for leg in legs]
    start, lift_dt, span = None, 0.0, 0.0
    while w.time < t_s - 1e-12:
        h = min(w.step_size(), t_s - w.time)
        t1 = w.time + h
        # The targets for the step's end, as the scene's tables are read.
        for leg, phase0 in legs:
            yaw, lift = gait(t1, phase0, yaw_amp)
            w.set_target(f"{leg}_yaw", yaw)
            w.set_target(f"{leg}_lift", lift)
        w.step(1, h)
        if start is None and w.time + 1e-12 >= START_S:
            start = w.positions()[base].copy()
        elif start is not None:
            lift_dt += w.sand_wrenches()[feet, 2].sum() * h
            span += h
    end = w.positions()[base]
    distance = float(end[0] - start[0]) if start is not None else 0.0
    return {
        "distance_m": distance,
        "mean_speed_m_per_s": distance / span if span > 0 else 0.0,
        "weight_carried": lift_dt / span / (mass * 9.81) if span > 0 else 0.0,
        "steps": w.steps,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t", type=float, default=3.5, help="simulated time, s")
    ap.add_argument("--yaw", type=float, default=YAW_AMP, help="the hip's swing each way, rad")
    a = ap.parse_args()
    r = walk(a.t, a.yaw)
    print(f"{r['steps']} steps; the body went {r['distance_m']:.4f} m "
          f"({r['distance_m'] / no_slip_m(a.t, a.yaw):.0%} of the no-slip "
          f"{no_slip_m(a.t, a.yaw):.4f} m) at {r['mean_speed_m_per_s']:.4f} m/s; "
          f"the sand carried {r['weight_carried']:.1%} of its weight")


if __name__ == "__main__":
    main()
