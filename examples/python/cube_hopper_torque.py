"""A cube tipped over by its flywheel, the wheel's torque set from Python every step
(``scenes/cube_hopper.toml``: a 0.1 m cube of 1 kg with a 0.2 kg flywheel on a revolute joint
about y, driven in torque).

The controller waits for the cube to settle in the sand, then spins the
wheel up by ``--torque`` N m for ``--pulse`` s; the reaction on the cube (equal and opposite)
tips it over its bottom edge when it beats the weight's moment about that edge, ``m g a / 2``
= 0.59 N m for cube and wheel. It prints the cube's roll about y and how far it moved.

    python examples/python/cube_hopper_torque.py [--torque 0.8] [--pulse 0.08] [--t 1.5]
"""

import argparse
import math
import pathlib

import numpy as np

import sandhopper as sh

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pitch_about_y(q):
    """The rotation angle about +y of a quaternion ``[x, y, z, w]`` that turns about y only."""
    return 2.0 * math.atan2(q[1], q[3])


def run(torque_n_m=0.8, pulse_s=0.08, t_s=1.5, settle_s=0.1):
    """Step the cube with the wheel's torque set each step; returns a dict of the end state
    and the time series of the cube's pitch (rad) and the wheel's speed (rad/s)."""
    w = sh.GeneralWorld(ROOT / "scenes/cube_hopper.toml")
    cube = w.bodies.index("cube")
    start = w.positions()[cube].copy()
    times, pitch, wheel = [], [], []
    while w.time < t_s:
        on = settle_s <= w.time < settle_s + pulse_s
        w.set_target("axle", torque_n_m if on else 0.0)
        w.step()
        times.append(w.time)
        pitch.append(pitch_about_y(w.rotations()[cube]))
        wheel.append(w.joint_velocities()[0])
    end = w.positions()[cube]
    return {
        "time_s": np.array(times),
        "pitch_rad": np.array(pitch),
        "wheel_rad_per_s": np.array(wheel),
        "moved_m": end - start,
        "steps": w.steps,
        "energy": w.energy(),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--torque", type=float, default=0.8, help="the wheel's torque, N m")
    ap.add_argument("--pulse", type=float, default=0.08, help="how long it is applied, s")
    ap.add_argument("--t", type=float, default=1.5, help="simulated time, s")
    a = ap.parse_args()
    r = run(a.torque, a.pulse, a.t)
    print(f"{r['steps']} steps; cube moved {np.round(r['moved_m'], 4)} m, pitched "
          f"{math.degrees(r['pitch_rad'][-1]):.1f} deg; wheel at {r['wheel_rad_per_s'][-1]:.1f} rad/s")
    e = r["energy"]
    print(f"drive work {e['drive_work_j']:.4f} J, sand work {e['sand_work_j']:.4f} J, "
          f"residual {e['residual_j']:.2e} J")


if __name__ == "__main__":
    main()
