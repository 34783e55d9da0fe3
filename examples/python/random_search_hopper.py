"""A random-search policy on ``sandhopper.gym.HopperEnv``: the Table 1 hopper hopping on flat
sand towards a goal 1-2 m away, each hop's lean and precompression chosen by a linear policy of
the distance left, ``[lean_deg, precompression_m] = clip(b + w * distance_m)``.

Random search (basic random search, Mania, Guy & Recht 2018, without the step-size rule): from
the best parameters so far, try a Gaussian perturbation; keep it when its return (the sum of
the rewards: metres gained towards the goal minus 0.1 m per joule of spring energy, minus 1
for a topple) over the same few goals is higher. Needs ``pip install "./crates/py[gym]"``.

    python examples/python/random_search_hopper.py [--iterations 10] [--goals 1] [--max-hops 5]
"""

import argparse
import pathlib
import time

import numpy as np

from sandhopper.gym import HopperEnv

ROOT = pathlib.Path(__file__).resolve().parents[2]


def act(theta, obs, env):
    """The policy: ``theta = [b_lean, w_lean, b_pre, w_pre]``, of the goal's distance."""
    dist = float(np.hypot(obs[7], obs[8]))
    a = np.array([theta[0] + theta[1] * dist, theta[2] + theta[3] * dist])
    return np.clip(a, env.action_space.low, env.action_space.high)


def episode_return(env, theta, seed):
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        obs, r, terminated, truncated, _ = env.step(act(theta, obs, env))
        total += r
        done = terminated or truncated
    return total


def search(iterations=10, goals=1, max_hops=5, seed=0, log=print):
    """Random search over the policy's four parameters; returns (best return, parameters,
    returns of every try)."""
    env = HopperEnv(scene=ROOT / "scenes/traverse_flat.toml", max_hops=max_hops)
    rng = np.random.default_rng(seed)
    seeds = [seed + i for i in range(goals)]

    def score(theta):
        return float(np.mean([episode_return(env, theta, s) for s in seeds]))

    # Start: the scene's own hop (10 deg, 37 mm) whatever the distance.
    best = np.array([10.0, 0.0, 0.037, 0.0])
    best_r = score(best)
    tries = [best_r]
    log(f"start: return {best_r:+.3f} (lean 10 deg, precompression 37 mm)")
    scale = np.array([4.0, 2.0, 0.006, 0.004])
    for i in range(iterations):
        theta = best + scale * rng.standard_normal(4)
        r = score(theta)
        tries.append(r)
        if r > best_r:
            best, best_r = theta, r
        log(f"try {i + 1:2d}: return {r:+.3f}  best {best_r:+.3f}")
    return best_r, best, tries


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--iterations", type=int, default=10, help="perturbations tried")
    ap.add_argument("--goals", type=int, default=1, help="goals (seeds) each try is scored on")
    ap.add_argument("--max-hops", type=int, default=5, help="hops an episode may take")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    t0 = time.perf_counter()
    best_r, theta, _ = search(a.iterations, a.goals, a.max_hops, a.seed)
    print(f"best return {best_r:.4f} with lean = {theta[0]:.2f} + {theta[1]:.2f} * distance deg, "
          f"precompression = {theta[2] * 1e3:.1f} + {theta[3] * 1e3:.1f} * distance mm "
          f"({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
