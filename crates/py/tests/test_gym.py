"""``sandhopper.gym``: the Gymnasium environments pass gymnasium's checker, seed
reproducibly, and their rewards and observations are what the physics and the stated formulas
give."""

import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

from sandhopper.gym import HopperEnv, RobotEnv  # noqa: E402

FLAT = ROOT / "scenes/traverse_flat.toml"
CUBE = ROOT / "scenes/cube_hopper.toml"
K_N_PER_M = 1025.0  # hopper.spring_stiffness_n_per_m of traverse_flat.toml (Table 1)


def test_hopper_env_passes_the_checker():
    env = HopperEnv(scene=FLAT, max_hops=2)
    check_env(env, skip_render_check=True)
    assert env.action_space.shape == (2,)
    assert env.spring_stiffness_n_per_m == K_N_PER_M


def test_robot_env_passes_the_checker():
    env = RobotEnv(scene=CUBE, control_dt_s=0.01, max_steps=5)
    check_env(env, skip_render_check=True)
    # The axle's torque drive: +-max_force (1 N m in the scene).
    assert env.drives == ["axle"]
    assert env.action_space.low.tolist() == [-1.0] and env.action_space.high.tolist() == [1.0]
    # Joint position and velocity of the one joint, then 13 numbers of the base body.
    assert env.observation_space.shape == (2 + 13,)


def _trajectory(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.append(obs, r))
        if term or trunc:
            break
    return out


def test_hopper_env_seeds_reproducibly():
    env = HopperEnv(scene=FLAT, max_hops=3)
    actions = [[12.0, 0.037], [-5.0, 0.03]]
    a = _trajectory(env, 7, actions)
    b = _trajectory(env, 7, actions)
    assert len(a) == len(b) == 3
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    # The seed draws the goal (uniform in goal_distance_m): another seed, another goal.
    g7 = env.reset(seed=7)[1]["goal_m"]
    g8 = env.reset(seed=8)[1]["goal_m"]
    assert g7[0] != g8[0] and 1.0 <= g7[0] <= 2.0 and 1.0 <= g8[0] <= 2.0


def test_robot_env_seeds_reproducibly():
    env = RobotEnv(scene=CUBE, control_dt_s=0.02, max_steps=20)
    actions = [[0.0]] * 5 + [[0.8]] * 4 + [[0.0]] * 3
    a = _trajectory(env, 3, actions)
    b = _trajectory(env, 3, actions)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)


@pytest.mark.parametrize("scene", ["traverse_flat.toml", "paper_vertical.toml"])
def test_zero_lean_hops_straight_up_and_reward_is_the_stated_formula(scene):
    # paper_vertical.toml: the single hop of the paper, made a one-hop traverse by the env.
    env = HopperEnv(scene=ROOT / "scenes" / scene, max_hops=3, energy_weight_per_j=0.25)
    obs0, info0 = env.reset(seed=0)
    d = 0.037
    obs1, r, term, trunc, info = env.step([0.0, d])
    assert info["stop_reason"] == "hops done"
    # A symmetric hopper launched upright on flat sand: no horizontal travel (mirror symmetry
    # in x and y), to round-off of the 0.1 m scale.
    assert abs(obs1[0]) < 1e-9 and abs(obs1[1]) < 1e-9
    assert abs(info["displacement_m"][0]) < 1e-9 and abs(info["displacement_m"][1]) < 1e-9
    # Reward = distance gained towards the goal - weight * k d^2 / 2, the goal offsets read
    # from the observations.
    before, after = math.hypot(*obs0[7:9]), math.hypot(*obs1[7:9])
    expect = (before - after) - 0.25 * 0.5 * K_N_PER_M * d * d
    assert r == pytest.approx(expect, rel=0, abs=1e-12)
    assert not term and not trunc


def test_a_lean_towards_the_goal_gains_distance_and_the_mirror_lean_loses_it():
    env = HopperEnv(scene=FLAT, max_hops=3, energy_weight_per_j=0.0)
    env.reset(seed=0)
    _, r_fwd, *_, fwd = env.step([10.0, 0.037])
    env.reset(seed=0)
    _, r_back, *_, back = env.step([-10.0, 0.037])
    assert fwd["stop_reason"] == back["stop_reason"] == "hops done"
    assert fwd["displacement_m"][0] > 0.05
    # Mirror symmetry x -> -x of the hopper and the flat sand: the same hop backwards.
    assert back["displacement_m"][0] == pytest.approx(-fwd["displacement_m"][0], abs=1e-6)
    assert r_fwd == pytest.approx(fwd["displacement_m"][0], abs=1e-9)


def test_hopper_env_truncates_after_max_hops_and_refuses_ranges_the_scene_does_not_allow():
    env = HopperEnv(scene=FLAT, max_hops=1)
    env.reset(seed=0)
    *_, term, trunc, info = env.step([0.0, 0.02])
    assert trunc and not term and info["hops"] == 1
    with pytest.raises(ValueError, match="precompression_range_m"):
        HopperEnv(scene=FLAT, precompression_range_m=(0.01, 0.08))  # natural length 0.08 m
    with pytest.raises(ValueError, match="lean_range_deg"):
        HopperEnv(scene=FLAT, lean_range_deg=(-95.0, 10.0))


def test_robot_env_progress_and_energy_are_the_books():
    # The cube tipped over its bottom edge by the wheel's reaction (cube_hopper.toml): it
    # moves along -x, so forward progress is negative; the drive's work is booked.
    env = RobotEnv(scene=CUBE, control_dt_s=0.02, energy_weight_per_j=0.5, max_steps=75)
    obs, _ = env.reset(seed=0)
    x0 = obs[2]
    total_progress, total_energy, total_reward = 0.0, 0.0, 0.0
    for k in range(75):
        t = env.world.time
        obs, r, term, trunc, info = env.step([0.8 if 0.1 <= t < 0.18 else 0.0])
        assert r == pytest.approx(info["progress_m"] - 0.5 * info["energy_j"], abs=1e-15)
        assert info["energy_j"] >= 0.0
        total_progress += info["progress_m"]
        total_energy += info["energy_j"]
        total_reward += r
        if term or trunc:
            break
    assert trunc and k == 74
    assert total_progress == pytest.approx(obs[2] - x0, abs=1e-12)
    # One side length (0.1 m) along -x, as the scene's own pulse does.
    assert total_progress == pytest.approx(-0.1, abs=0.02)
    # The wheel was spun up by a torque along its spin (positive work) and then left alone
    # (none): the per-period |work| adds up to the drive's work in the books.
    assert total_energy > 0.0
    assert total_energy == pytest.approx(env.world.energy()["drive_work_j"], rel=1e-12)


def test_robot_env_custom_reward_and_bounds():
    env = RobotEnv(scene=CUBE, action_bounds={"axle": (-0.5, 0.25)},
                   reward_fn=lambda e, info: 2.0 * info["time_s"], max_steps=2)
    assert env.action_space.low.tolist() == [-0.5] and env.action_space.high.tolist() == [0.25]
    env.reset()
    _, r, *_ , info = env.step([0.0])
    assert r == 2.0 * info["time_s"]
    with pytest.raises(ValueError, match="not driven joints"):
        RobotEnv(scene=CUBE, action_bounds={"nope": (0.0, 1.0)})


def test_random_search_example_runs_and_prints_its_best_return():
    p = subprocess.run(
        [sys.executable, str(ROOT / "examples/python/random_search_hopper.py"),
         "--iterations", "2", "--max-hops", "2"],
        capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert p.returncode == 0, p.stderr
    last = p.stdout.strip().splitlines()[-1]
    assert last.startswith("best return ")
    best = float(last.split()[2])
    tries = [float(line.split("return ")[1].split()[0]) for line in p.stdout.splitlines()
             if line.startswith(("start:", "try"))]
    assert len(tries) == 3 and best == pytest.approx(max(tries), abs=1e-3)
