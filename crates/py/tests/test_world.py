"""``World``: stepped to the end it is ``run``; its state, its drive, reset, errors."""

import numpy as np
import pytest

import sandhopper as sh
from conftest import ROOT, SCENES

G = 9.81


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_world_stepped_to_the_end_equals_run(path, cli_summaries):
    w = sh.World(sh.Scene.load(path))
    # Uneven chunks: the pipeline does not care how the steps are grouped.
    n = 1
    while w.step(n):
        n = n % 97 + 13
    assert w.done and w.stop_reason == cli_summaries[path.name]["stop_reason"]
    assert w.summary == cli_summaries[path.name]
    assert w.steps == cli_summaries[path.name]["steps"]


def test_history_of_a_world_equals_that_of_run():
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    r = scene.run()
    w = sh.World(scene, history=True)
    rw = w.run()
    assert rw.summary == r.summary
    for k in r.history.keys():
        assert np.array_equal(np.asarray(rw.history[k]), np.asarray(r.history[k])), k


def test_reset_starts_again():
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    w = sh.World(scene)
    s0 = w.state("body")
    w.step(500)
    assert w.time > 0
    w.apply_wrench("body", [0, 0, 1.0])
    w.reset()
    assert w.time == 0 and w.steps == 0
    s1 = w.state("body")
    assert all(np.array_equal(s0[k], s1[k]) for k in ("position_m", "velocity_m_per_s"))
    assert s1["external_force_n"].tolist() == [0, 0, 0]
    assert w.run().summary == scene.run().summary


def test_state_is_physical_at_rest():
    """The resting stepper: at rest, its weight carried by the sand, 5 mm deep as the scene
    says (``initial_sinkage_m``)."""
    scene = sh.Scene.load(ROOT / "scenes/resting_stepper.toml")
    w = sh.World(scene)
    w.step(50)
    s = w.state("stepper")
    assert w.bodies == ["stepper"]
    assert s["sand_force_n"][2] == pytest.approx(s["mass_kg"] * G, rel=1e-6)
    assert np.abs(s["velocity_m_per_s"]).max() < 1e-9
    assert s["depth_m"] > 0 and s["in_sand"]
    assert w.spring() is None


def test_external_force_equal_to_the_weight_unloads_the_sand():
    """Holding the stepper up with exactly its weight leaves the sand nothing to carry; the
    stepper stays at rest and the drive does no work."""
    w = sh.World(sh.Scene.load(ROOT / "scenes/resting_stepper.toml"))
    w.step(10)
    m = w.state("stepper")["mass_kg"]
    w.apply_wrench("stepper", [0, 0, m * G])
    w.step(200)
    s = w.state("stepper")
    assert abs(s["sand_force_n"][2]) < 1e-6 * m * G
    assert np.abs(s["velocity_m_per_s"]).max() < 1e-9
    assert w.energy()["drive_work_j"] == pytest.approx(0.0, abs=1e-12)


def test_external_lift_is_booked():
    """A pull of 20 N (far above the weight, 0.16 N, and above the sand's resistance to
    extraction at 1-5 mm, ~10 N) pulls the stepper out of the sand: once clear it accelerates
    at F/m - g, and the drive's work closes the energy books (the guard keeps watching)."""
    w = sh.World(sh.Scene.load(ROOT / "scenes/resting_stepper.toml",
                               set={"stop.t_max_s": 0.05}))
    m = w.state("stepper")["mass_kg"]
    f = 20.0
    w.apply_wrench("stepper", [0, 0, f])
    while w.state("stepper")["in_sand"]:
        assert w.step(10)
    w.step(20)
    v0, t0 = w.state("stepper")["velocity_m_per_s"][2], w.time
    w.step(100)
    v1, t1 = w.state("stepper")["velocity_m_per_s"][2], w.time
    a = f / m - G
    assert 0 < (v1 - v0) / (t1 - t0) <= a * (1 + 1e-9)
    e = w.energy()
    assert e["drive_work_j"] > 0
    # Closed up to symplectic Euler's lag m a v dt (dt at most 0.2 ms).
    assert abs(e["residual_j"]) < m * a * v1 * 2e-4


def test_spring_target_moves_the_rest_length():
    """Moving the spring's target to its deflection at t = 0 leaves the compressed spring
    holding nothing: the drive took its ``ks d^2 / 2``, and the hopper does not release."""
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml", set={"stop.t_max_s": 0.05,
                                                                    "stop.at": "time"})
    w = sh.World(scene)
    sp = w.spring()
    x = sp["deflection_m"]
    k = sp["stiffness_n_per_m"]
    assert x < 0 and sp["target_m"] == 0 and not sp["locked"]
    w.set_spring_target(x)
    assert w.energy()["drive_work_j"] == pytest.approx(-0.5 * k * x * x, rel=1e-12)
    w.run()
    s = w.summary
    assert s["release_time_s"] is None
    # The body only settles on the spring by its weight: m g / ks of extra compression.
    assert abs(w.spring()["deflection_m"] - x) < 2 * 0.074 * G / k
    assert s["complete"]


def test_drive_errors():
    w = sh.World(sh.Scene.load(ROOT / "scenes/resting_stepper.toml"))
    with pytest.raises(ValueError, match="allowed: stepper"):
        w.apply_wrench("body", [0, 0, 1])
    with pytest.raises(ValueError, match="allowed: 0 to 0"):
        w.apply_wrench(3, [0, 0, 1])
    with pytest.raises(ValueError, match="finite"):
        w.apply_wrench("stepper", [0, 0, float("inf")])
    with pytest.raises(ValueError, match="no spring"):
        w.set_spring_target(-0.01)
    with pytest.raises(RuntimeError, match="not stopped"):
        w.summary
    drag = sh.World(sh.Scene.load(ROOT / "scenes/lateral_drag.toml"))
    with pytest.raises(ValueError, match="prescribed"):
        drag.apply_wrench("stepper", [1, 0, 0])


def test_record(tmp_path):
    w = sh.World(sh.Scene.load(ROOT / "scenes/paper_vertical.toml"))
    w.step(100)
    rrd = tmp_path / "w.rrd"
    w.record(rrd)
    w.run()
    assert rrd.exists() and rrd.stat().st_size > 1000


def test_a_world_steps_from_another_thread():
    """A World made on one thread steps on another (one at a time), to the same state as on
    its own thread: no PanicException."""
    import threading
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    here, there = sh.World(scene), sh.World(scene)
    here.step(300)
    errors = []

    def work():
        try:
            there.step(300)
        except BaseException as e:  # noqa: BLE001 (reported below)
            errors.append(e)

    t = threading.Thread(target=work)
    t.start()
    t.join()
    assert not errors, errors
    assert there.steps == here.steps == 300
    a, b = here.state("body"), there.state("body")
    assert a["position_m"].tolist() == b["position_m"].tolist()
    # And back on this thread.
    assert there.step(10) and there.steps == 310


def test_step_counts_are_whole_numbers():
    w = sh.World(sh.Scene.load(ROOT / "scenes/resting_stepper.toml"))
    with pytest.raises(TypeError, match="whole number"):
        w.step(2.5)
    with pytest.raises(ValueError, match=">= 0"):
        w.step(-1)
    assert w.steps == 0
    assert w.step(np.int64(3)) and w.steps == 3
