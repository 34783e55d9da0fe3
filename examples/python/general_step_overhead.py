"""What stepping a general world from Python costs: the same scene and the same steps taken
one Python call per step (``GeneralWorld.step``), with a drive target set before each step
(``set_target`` + ``step``: the scene's own target file's values, interpolated once), and
by the Rust loop (``GeneralWorld.run``, one call). Process CPU time (``time.process_time``: a
loaded machine's waits left out), the best of ``--repeat`` rounds, the three interleaved.

    python examples/python/general_step_overhead.py [--scene scenes/cube_hopper.toml] [--repeat 5]
"""

import argparse
import pathlib
import time

import numpy as np

import sandhopper as sh

ROOT = pathlib.Path(__file__).resolve().parents[2]


def timed(f):
    t0 = time.process_time()
    steps = f()
    return time.process_time() - t0, steps


def target_file(scene_path, joint):
    """The ``(t, value)`` rows of a drive's ``target_file`` (``None`` without one)."""
    import tomllib

    scene = tomllib.loads(pathlib.Path(scene_path).read_text())
    for d in scene.get("drive", []):
        if d["joint"] == joint and "target_file" in d:
            text = (pathlib.Path(scene_path).parent / d["target_file"]).read_text()
            rows = [[float(x) for x in line.split(",")] for line in text.splitlines()
                    if line.strip() and line.strip()[0] in "0123456789.-+"]
            rows = np.array(rows)
            return rows[:, 0], rows[:, 1]
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(ROOT / "scenes/cube_hopper.toml"))
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    w = sh.GeneralWorld(a.scene)
    t_end = w.t_max
    # The steps of the Rust loop, but for the last (the Python loops take full steps).
    w.run(t_end)
    n = w.steps - 1

    def rust():
        w.reset()
        w.run(t_end)
        return w.steps

    def python():
        w.reset()
        step = w.step
        for _ in range(n):
            step()
        return w.steps

    drive = w.drives[0] if w.drives else None
    table = target_file(a.scene, drive) if drive else None

    targets = []
    if table is not None:
        # The target of each step (the file's value at the step's start), computed once.
        w.reset()
        starts = []
        for _ in range(n):
            starts.append(w.time)
            w.step()
        targets = np.interp(np.array(starts), *table).tolist()

    def python_drive():
        w.reset()
        step, set_target = w.step, w.set_target
        for v in targets:
            set_target(drive, v)
            step()
        return w.steps

    rounds = {"rust": [], "python": [], "drive": []}
    for _ in range(a.repeat):
        rounds["rust"].append(timed(rust))
        rounds["python"].append(timed(python))
        if table is not None:
            rounds["drive"].append(timed(python_drive))
    t_rust, s_rust = min(rounds["rust"])
    t_py, s_py = min(rounds["python"])
    print(f"scene {pathlib.Path(a.scene).name}: {s_rust} steps")
    print(f"Rust loop (run):          {t_rust:.4f} s, {1e6 * t_rust / s_rust:.2f} us/step")
    print(f"Python, step() per step:  {t_py:.4f} s, {1e6 * t_py / s_py:.2f} us/step, "
          f"{100 * (t_py / s_py / (t_rust / s_rust) - 1):+.1f} %")
    if rounds["drive"]:
        t_d, s_d = min(rounds["drive"])
        print(f"Python, set_target()+step(): {t_d:.4f} s, {1e6 * t_d / s_d:.2f} us/step, "
              f"{100 * (t_d / s_d / (t_rust / s_rust) - 1):+.1f} %")


if __name__ == "__main__":
    main()
