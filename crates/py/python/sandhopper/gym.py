"""Gymnasium environments over the sandbox (``pip install "./crates/py[gym]"``).

``HopperEnv``: the seed paper's hopper (Sakamoto et al., Table 1; ``scenes/traverse_flat.toml``)
hopping on flat sand towards a goal, one action a hop. ``RobotEnv``: any general scene
(``[[body]]``, ``[[joint]]``, ``[[drive]]``) stepped through ``sandhopper.GeneralWorld``, the
action its drives' targets, held for ``control_dt_s``.

>>> from sandhopper.gym import HopperEnv
>>> env = HopperEnv()
>>> obs, info = env.reset(seed=1)
>>> obs, reward, terminated, truncated, info = env.step([10.0, 0.037])   # lean deg, precompression m

Both are deterministic given the seed (the physics is; the seed draws the goal of
``HopperEnv``). No physics is computed here: every number comes from the Rust run.
"""

from __future__ import annotations

import math
import os
import pathlib
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        "sandhopper.gym needs gymnasium: pip install \"./crates/py[gym]\" (or pip install gymnasium)"
    ) from e

try:
    import tomllib as _toml
except ImportError:  # Python < 3.11
    try:
        import tomli as _toml  # type: ignore[no-redef]
    except ImportError:  # pragma: no cover
        _toml = None

import sandhopper as _sh

__all__ = ["HopperEnv", "RobotEnv"]

PathLike = Union[str, "os.PathLike[str]"]
_ROOT = pathlib.Path(__file__).resolve().parents[4]


def _default_scene(name: str) -> pathlib.Path:
    """A shipped scene of the repository this package was installed from (editable
    installs; otherwise ``scene=`` names the file)."""
    p = _ROOT / "scenes" / name
    if not p.is_file():
        raise ValueError(f"scene: the default scenes/{name} is not beside this package "
                         f"(looked at {p}); pass scene=PATH")
    return p


def _toml_of(path: PathLike) -> Dict[str, Any]:
    if _toml is None:  # pragma: no cover
        raise ImportError("reading a scene's ranges needs tomllib (Python 3.11) or tomli")
    with open(path, "rb") as f:
        return _toml.load(f)


def _key(table: Mapping[str, Any], sets: Mapping[str, Any], dotted: str, default: Any) -> Any:
    """A scene key's value: the override if given, else the file's, else the default."""
    if dotted in sets:
        return sets[dotted]
    section, key = dotted.split(".", 1)
    return table.get(section, {}).get(key, default)


def _tilt_deg(rotation_xyzw: Sequence[float]) -> float:
    """Angle of the body's z axis from the world's vertical, deg."""
    x, y = float(rotation_xyzw[0]), float(rotation_xyzw[1])
    return math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y)))))


class HopperEnv(gymnasium.Env):
    """The Table 1 hopper on flat sand, hopping towards a goal on the +x axis.

    Action ``[lean_deg, precompression_m]``: the next hop's lean of the hopper axis from the
    vertical (``hopper.launch_tilt_deg``; > 0 towards the goal, < 0 away from it) and the
    spring's precompression (``hopper.precompression_m``). The Box is ``lean_range_deg`` x
    ``precompression_range_m``, checked to lie in the ranges the scene allows (lean within
    +-89 deg, precompression in [0, ``hopper.natural_length_m``)).

    ``scene``: a hopper scene (default ``scenes/traverse_flat.toml``; ``paper_vertical.toml``
    works too: the env sets ``hopper.guide = "free"`` and ``stop.at = "settle"``). One step is
    one hop, a run of ``scene`` with ``traverse.hops = 1``: launch, flight,
    landing, settling (``stop.settle_speed_m_per_s``). Flat sand is the same everywhere, so
    each hop starts from the scene's rest state (the landed hopper set upright, as the
    traverse's re-arm does) and the hops are chained by adding the body's displacements.

    Observation (9 numbers, float64): the body's centre of mass ``x, y, z`` (m; x, y from the
    episode's start), its tilt from the vertical (deg), its velocity ``vx, vy, vz`` (m/s),
    all at the end of the hop, and the goal's offset ``gx - x, gy - y`` (m).

    Reward of a hop: ``(distance to the goal before - after) - energy_weight_per_j * E``, with
    ``E = k d^2 / 2`` the spring energy of the hop (J; ``k`` =
    ``hopper.spring_stiffness_n_per_m``, ``d`` the precompression), and ``- topple_penalty``
    when the hop ends toppled. The episode terminates at the goal (horizontal distance below
    ``goal_radius_m``) or on a topple, and is truncated after ``max_hops`` hops.

    ``reset(seed=...)`` draws the goal's distance uniformly in ``goal_distance_m``; with the
    same seed and actions the trajectory is the same, bit for bit.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scene: Optional[PathLike] = None,
        set: Optional[Mapping[str, Any]] = None,
        lean_range_deg: Tuple[float, float] = (-20.0, 20.0),
        precompression_range_m: Tuple[float, float] = (0.01, 0.05),
        goal_distance_m: Tuple[float, float] = (1.0, 2.0),
        goal_radius_m: float = 0.1,
        max_hops: int = 8,
        energy_weight_per_j: float = 0.1,
        topple_penalty: float = 1.0,
    ):
        self.scene_path = pathlib.Path(scene) if scene is not None else _default_scene("traverse_flat.toml")
        sets = dict(set or {})
        table = _toml_of(self.scene_path)
        self.spring_stiffness_n_per_m = float(
            _key(table, sets, "hopper.spring_stiffness_n_per_m", math.nan))
        natural_m = float(_key(table, sets, "hopper.natural_length_m", 0.08))
        lo, hi = (float(v) for v in lean_range_deg)
        if not -89.0 <= lo < hi <= 89.0:
            raise ValueError(f"lean_range_deg: lo < hi within [-89, 89] "
                             f"(hopper.launch_tilt_deg), got {lean_range_deg!r}")
        plo, phi = (float(v) for v in precompression_range_m)
        if not 0.0 <= plo < phi < natural_m:
            raise ValueError(f"precompression_range_m: lo < hi within [0, {natural_m}) "
                             f"(hopper.precompression_m, below hopper.natural_length_m), "
                             f"got {precompression_range_m!r}")
        if int(max_hops) < 1:
            raise ValueError(f"max_hops: at least 1, got {max_hops!r}")
        sets.update({"traverse.hops": 1, "hopper.guide": "free", "stop.at": "settle"})
        self._base = _sh.Scene.load(self.scene_path, set=sets)
        self.goal_distance_m = (float(goal_distance_m[0]), float(goal_distance_m[1]))
        self.goal_radius_m = float(goal_radius_m)
        self.max_hops = int(max_hops)
        self.energy_weight_per_j = float(energy_weight_per_j)
        self.topple_penalty = float(topple_penalty)
        self.action_space = spaces.Box(np.array([lo, plo]), np.array([hi, phi]), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(9,), dtype=np.float64)
        self._goal = np.zeros(2)
        self._pos = np.zeros(3)
        self._hops = 0
        self._obs = np.zeros(9)

    def spring_energy_j(self, precompression_m: float) -> float:
        """The spring energy of a hop at this precompression, ``k d^2 / 2`` (J)."""
        return 0.5 * self.spring_stiffness_n_per_m * float(precompression_m) ** 2

    def _observe(self, tilt_deg: float, velocity: Sequence[float]) -> np.ndarray:
        g = self._goal - self._pos[:2]
        return np.array([*self._pos, tilt_deg, *velocity, g[0], g[1]], dtype=np.float64)

    def hop(self, lean_deg: float, azimuth_deg: float, precompression_m: float):
        """One hop from the scene's rest state: the body's displacement (m), its state at the
        end (``World.state``) and the run's stop reason."""
        scene = self._base.with_set({"hopper.launch_tilt_deg": float(lean_deg),
                                     "hopper.launch_azimuth_deg": float(azimuth_deg),
                                     "hopper.precompression_m": float(precompression_m)})
        w = _sh.World(scene)
        start = np.array(w.state("body")["position_m"], dtype=np.float64)
        while w.step(1 << 20):
            pass
        end = w.state("body")
        return np.array(end["position_m"]) - start, end, w.stop_reason

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        self._goal = np.array([self.np_random.uniform(*self.goal_distance_m), 0.0])
        # The rest state upright (each hop's own start is leaned by its action).
        rest = _sh.World(self._base.with_set({"hopper.launch_tilt_deg": 0.0})).state("body")
        self._pos = np.array([0.0, 0.0, float(rest["position_m"][2])])
        self._hops = 0
        self._obs = self._observe(_tilt_deg(rest["rotation_xyzw"]), rest["velocity_m_per_s"])
        return self._obs.copy(), {"goal_m": self._goal.copy()}

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(2),
                    self.action_space.low, self.action_space.high)
        lean_deg, precompression_m = float(a[0]), float(a[1])
        to_goal = self._goal - self._pos[:2]
        before = float(np.hypot(*to_goal))
        azimuth_deg = math.degrees(math.atan2(to_goal[1], to_goal[0]))
        d, end, stop = self.hop(lean_deg, azimuth_deg, precompression_m)
        self._pos = np.array([self._pos[0] + d[0], self._pos[1] + d[1], float(end["position_m"][2])])
        self._hops += 1
        after = float(np.hypot(*(self._goal - self._pos[:2])))
        energy_j = self.spring_energy_j(precompression_m)
        toppled = stop == "toppled"
        reward = (before - after) - self.energy_weight_per_j * energy_j
        if toppled:
            reward -= self.topple_penalty
        self._obs = self._observe(_tilt_deg(end["rotation_xyzw"]), end["velocity_m_per_s"])
        terminated = toppled or after < self.goal_radius_m
        truncated = not terminated and self._hops >= self.max_hops
        info = {"progress_m": before - after, "energy_j": energy_j, "stop_reason": stop,
                "displacement_m": d, "goal_m": self._goal.copy(), "hops": self._hops}
        return self._obs.copy(), float(reward), terminated, truncated, info


def _drive_bounds(kind: str, mode: str, max_force: Optional[float],
                  limits: Optional[Sequence[float]]) -> Tuple[float, float]:
    """A drive's action range when none is given: a torque drive +-``max_force`` (else +-1 N
    or N m); a position drive the joint's ``limits`` (else +-pi rad, +-0.1 m); a velocity
    drive +-10 rad/s or +-1 m/s."""
    prismatic = kind == "prismatic"
    if mode == "torque":
        f = float(max_force) if max_force is not None else 1.0
        return -f, f
    if mode == "position":
        if limits is not None:
            return float(limits[0]), float(limits[1])
        return (-0.1, 0.1) if prismatic else (-math.pi, math.pi)
    return (-1.0, 1.0) if prismatic else (-10.0, 10.0)


class RobotEnv(gymnasium.Env):
    """Any general scene stepped through ``sandhopper.GeneralWorld``.

    Action: one target a drive (the scene's ``[[drive]]`` order, ``self.drives``), set with
    ``GeneralWorld.set_target`` and held for ``control_dt_s`` (the world takes its own steps to
    there: several a control period). The Box of each drive is ``action_bounds[joint]`` if
    given, else from the scene: a torque drive +-``max_force`` (+-1 N or N m without one), a
    position drive the joint's ``limits`` (+-pi rad or +-0.1 m without them), a velocity drive
    +-10 rad/s or +-1 m/s. Out-of-range actions are clipped.

    Observation (float64): every joint's position and velocity, then the base body's centre of
    mass (3, m), rotation ``[x, y, z, w]`` (4), velocity (3, m/s) and angular velocity (3,
    rad/s).

    Reward: ``reward_fn(env, info)`` if given, else ``info["progress_m"] - energy_weight_per_j
    * info["energy_j"]``: ``progress_m`` the displacement of ``progress_body`` (default the base)
    along ``forward`` over the control period, ``energy_j`` the drives' work over it in absolute
    value (``|drive_work_j|`` of the energy books, after - before). The episode is truncated at
    ``max_steps`` control periods (default: to the scene's ``stop.t_max_s``) and terminated by
    ``terminate_fn(env, info)`` if given, or by a numerical failure.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scene: Optional[PathLike] = None,
        set: Optional[Mapping[str, Any]] = None,
        control_dt_s: float = 0.01,
        base_body: Union[str, int, None] = None,
        progress_body: Union[str, int, None] = None,
        forward: Sequence[float] = (1.0, 0.0, 0.0),
        energy_weight_per_j: float = 0.1,
        action_bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
        max_steps: Optional[int] = None,
        reward_fn: Optional[Callable[["RobotEnv", Dict[str, Any]], float]] = None,
        terminate_fn: Optional[Callable[["RobotEnv", Dict[str, Any]], bool]] = None,
    ):
        self.scene_path = pathlib.Path(scene) if scene is not None else _default_scene("cube_hopper.toml")
        sets = dict(set or {})
        self.world = _sh.GeneralWorld(self.scene_path, set=sets)
        if not self.world.drives:
            raise ValueError(f"{self.scene_path}: no [[drive]]; a RobotEnv acts through drives")
        if not control_dt_s > 0.0 or not math.isfinite(control_dt_s):
            raise ValueError(f"control_dt_s: a time > 0 (s), got {control_dt_s!r}")
        self.control_dt_s = float(control_dt_s)
        self.drives = self.world.drives
        bodies = self.world.bodies
        self.base_body = bodies.index(base_body) if isinstance(base_body, str) else int(base_body or 0)
        pb = self.base_body if progress_body is None else progress_body
        self.progress_body = bodies.index(pb) if isinstance(pb, str) else int(pb)
        f = np.asarray(forward, dtype=np.float64).reshape(3)
        self.forward = f / np.linalg.norm(f)
        self.energy_weight_per_j = float(energy_weight_per_j)
        self.reward_fn, self.terminate_fn = reward_fn, terminate_fn
        self.max_steps = (int(max_steps) if max_steps is not None
                          else max(1, int(round(self.world.t_max / self.control_dt_s))))

        table = _toml_of(self.scene_path)
        joints = {j.get("name"): j for j in table.get("joint", [])}
        drives = {d.get("joint"): d for d in table.get("drive", [])}
        given = dict(action_bounds or {})
        unknown = sorted(j for j in given if j not in self.drives)
        if unknown:
            raise ValueError(f"action_bounds: {unknown} are not driven joints; drives: {self.drives}")
        lo, hi = [], []
        for name in self.drives:
            if name in given:
                a, b = (float(v) for v in given[name])
            else:
                d, j = drives.get(name, {}), joints.get(name, {})
                a, b = _drive_bounds(
                    str(sets.get(f"joint.{name}.kind", j.get("kind", "revolute"))),
                    str(sets.get(f"drive.{name}.mode", d.get("mode", "torque"))),
                    sets.get(f"drive.{name}.max_force", d.get("max_force")),
                    sets.get(f"joint.{name}.limits", j.get("limits")))
            if not a < b:
                raise ValueError(f"action bounds of drive {name!r}: lo < hi, got ({a}, {b})")
            lo.append(a)
            hi.append(b)
        self.action_space = spaces.Box(np.array(lo), np.array(hi), dtype=np.float64)
        n = 2 * len(self.world.joints) + 13
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
        self._steps = 0

    def _observe(self) -> np.ndarray:
        w, b = self.world, self.base_body
        return np.concatenate([w.joint_positions(), w.joint_velocities(), w.positions()[b],
                               w.rotations()[b], w.velocities()[b],
                               w.angular_velocities()[b]]).astype(np.float64)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        self.world.reset()
        self._steps = 0
        return self._observe(), {"time_s": self.world.time}

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64).reshape(len(self.drives)),
                    self.action_space.low, self.action_space.high)
        w = self.world
        for name, target in zip(self.drives, a):
            w.set_target(name, float(target))
        p0 = w.positions()[self.progress_body].copy()
        work0 = w.energy().get("drive_work_j", 0.0)
        failed = None
        try:
            w.run(w.time + self.control_dt_s)
        except (RuntimeError, _sh.NumericalError) as e:
            failed = str(e)
        self._steps += 1
        info = {
            "progress_m": float(np.dot(w.positions()[self.progress_body] - p0, self.forward)),
            "energy_j": abs(w.energy().get("drive_work_j", 0.0) - work0),
            "time_s": w.time,
            "failure": failed,
        }
        reward = (self.reward_fn(self, info) if self.reward_fn is not None
                  else info["progress_m"] - self.energy_weight_per_j * info["energy_j"])
        terminated = failed is not None or bool(self.terminate_fn and self.terminate_fn(self, info))
        truncated = not terminated and self._steps >= self.max_steps
        return self._observe(), float(reward), terminated, truncated, info


gymnasium.register(id="sandhopper/Hopper-v0", entry_point="sandhopper.gym:HopperEnv")
gymnasium.register(id="sandhopper/Robot-v0", entry_point="sandhopper.gym:RobotEnv")
