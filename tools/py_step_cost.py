#!/usr/bin/env python3
"""The cost of stepping the sandbox from Python (`sandhopper.World`) against stepping in Rust.

The paper hop at 45 deg (scenes/paper_vertical.toml, start to apex) three ways, best of 5:
one `step` call for the whole run (the Rust loop), one `step(1)` call per step (a controller
that only steps), and `step(1)` plus `state("stepper")` per step (a controller that reads the
stepper's pose, velocity and sand wrench every step). Then `Scene.run` (warm), the same as
`sandhopper run`.

  python3 tools/py_step_cost.py        (the bindings installed: pip install ./crates/py)
"""

import os
import time

import sandhopper as sh

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    scene = sh.Scene.load(os.path.join(ROOT, "scenes", "paper_vertical.toml"),
                          set={"stepper.slope_deg": 45})

    def one_call(w):
        while w.step(1 << 20):
            pass

    def step1(w):
        while w.step(1):
            pass

    def step1_state(w):
        while w.step(1):
            w.state("stepper")

    base = None
    for name, f in [("one step() call (Rust loop)", one_call), ("step(1) per step", step1),
                    ("step(1) + state() per step", step1_state)]:
        best, n = None, 0
        for _ in range(5):
            w = sh.World(scene)
            t0 = time.perf_counter()
            f(w)
            t = time.perf_counter() - t0
            n = w.steps
            best = t if best is None else min(best, t)
        per = best / n * 1e6
        base = base or per
        print(f"{name:30} {n} steps {best * 1e3:8.1f} ms {per:7.2f} us/step (+{per - base:5.2f})")
    scene.run()  # the first run imports pandas for the history
    t0 = time.perf_counter()
    r = scene.run()
    print(f"{'Scene.run (warm)':30} {r.summary['steps']} steps {(time.perf_counter() - t0) * 1e3:8.1f} ms")


if __name__ == "__main__":
    main()
