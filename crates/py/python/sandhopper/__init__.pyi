"""Type stub of ``sandhopper`` (the docstrings are in ``__init__.py``)."""

import os
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
SceneSets = Union[Mapping[str, Any], Iterable[str]]
Coefficients = Union[str, Sequence[float]]

class NumericalError(RuntimeError):
    """A run that went numerically wrong (the command line's exit code 3)."""

    result: "RunResult"

class Mesh:
    """A triangle mesh prepared once for the RFT kernel.

    ``vertices`` ``(n, 3)`` numbers in the body frame (m); ``triangles`` ``(m, 3)`` vertex
    indices (integers, or floats that are whole numbers), counter-clockwise seen from outside
    (outward normals). C-contiguous float64 and int64 arrays are read in place.
    """

    def __init__(self, vertices: npt.ArrayLike, triangles: npt.ArrayLike) -> None: ...
    def __len__(self) -> int: ...

def laws() -> List[Dict[str, Any]]:
    """The sand laws of the registry, in registration order: ``name``, ``description``,
    ``resistive``, ``needs_plate``."""

def alpha(
    beta_deg: npt.ArrayLike,
    gamma_deg: npt.ArrayLike,
    coefficients: Coefficients = "generic",
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``(alpha_x, alpha_z)`` in N/cm^3 before ``zeta`` (Li et al. 2013, Eq. 3), broadcast."""

def rft_wrench(
    vertices: Union[npt.ArrayLike, Mesh],
    triangles: Optional[npt.ArrayLike] = None,
    position: Sequence[float] = (0.0, 0.0, 0.0),
    rotation: Optional[npt.ArrayLike] = None,
    velocity: Sequence[float] = (0.0, 0.0, 0.0),
    angular_velocity: Sequence[float] = (0.0, 0.0, 0.0),
    law: str = "rft",
    zeta: float = 2.0,
    surface_z: float = 0.0,
    about: Optional[Sequence[float]] = None,
    per_facet: bool = False,
    coefficients: Optional[Coefficients] = None,
    medium: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The sand's force ``force_n`` and torque ``torque_n_m`` (about ``about``) on a mesh in a
    pose and motion; with ``per_facet``, ``per_facet`` holds the loaded facets' arrays."""

class RunResult:
    summary: Dict[str, Any]
    """The values of ``sandhopper run --json``."""
    history: Any
    """``history.csv`` as a dict of numpy arrays, or a pandas DataFrame."""
    error: Optional[str]
    def __init__(self, summary: Dict[str, Any], history: Any, error: Optional[str] = ...) -> None: ...

class Scene:
    @staticmethod
    def load(path: PathLike, set: Optional[SceneSets] = None) -> "Scene":
        """Load and check a scene with overrides ``{"stepper.slope_deg": 45}`` (the Python
        values as they are) or ``["key=value"]`` (read as ``--set``)."""
    @property
    def path(self) -> str: ...
    @property
    def sets(self) -> List[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def law(self) -> str: ...
    def with_set(self, set: SceneSets) -> "Scene": ...
    def run(self, rrd: Optional[PathLike] = None) -> RunResult:
        """Run to the stop condition (``sandhopper run``)."""

class World:
    """A scene's world stepped one pipeline pass at a time."""

    def __init__(self, scene: Scene, history: bool = False) -> None: ...
    def step(self, n: int = 1) -> bool:
        """Step ``n`` times; ``False`` once the run has stopped (Ctrl-C: ``KeyboardInterrupt``,
        the steps taken kept)."""
    def run(self) -> RunResult: ...
    def reset(self) -> None: ...
    def record(self, path: PathLike) -> None: ...
    def stop_recording(self) -> None: ...
    @property
    def done(self) -> bool: ...
    @property
    def stop_reason(self) -> Optional[str]: ...
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def bodies(self) -> List[str]: ...
    def state(self, body: Union[str, int] = "stepper") -> Dict[str, Any]:
        """``position_m``, ``rotation_xyzw``, ``velocity_m_per_s``,
        ``angular_velocity_rad_per_s``, ``sand_force_n``, ``sand_torque_n_m``, ``depth_m``, ..."""
    def spring(self) -> Optional[Dict[str, Any]]: ...
    def apply_wrench(
        self, body: Union[str, int], force: Sequence[float], torque: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> None: ...
    def set_spring_target(self, x0_m: float) -> None: ...
    def energy(self) -> Dict[str, float]: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    @property
    def history(self) -> Any: ...
    def result(self) -> RunResult: ...

class GeneralWorld:
    """A general scene's world (``[[body]]``, ``[[joint]]``, ``[[drive]]``) stepped, its
    drives set between steps."""

    def __init__(
        self, path: PathLike, set: Optional[Union[Mapping[str, Any], Iterable[str]]] = None
    ) -> None: ...
    @staticmethod
    def load(
        path: PathLike, set: Optional[Union[Mapping[str, Any], Iterable[str]]] = None
    ) -> "GeneralWorld": ...
    def step(self, n: int = 1, dt: Optional[float] = None) -> None: ...
    def step_size(self) -> float: ...
    def run(self, t: Optional[float] = None) -> int: ...
    def reset(self) -> None: ...
    def set_target(self, joint: Union[str, int], value: float) -> None: ...
    def body(self, body: Union[str, int]) -> Dict[str, Any]: ...
    def joint(self, joint: Union[str, int]) -> Dict[str, Any]: ...
    def positions(self) -> np.ndarray: ...
    def rotations(self) -> np.ndarray: ...
    def velocities(self) -> np.ndarray: ...
    def angular_velocities(self) -> np.ndarray: ...
    def sand_wrenches(self) -> np.ndarray: ...
    def joint_positions(self) -> np.ndarray: ...
    def joint_velocities(self) -> np.ndarray: ...
    def joint_reactions(self) -> np.ndarray: ...
    def drive_efforts(self) -> np.ndarray: ...
    def energy(self) -> Dict[str, float]: ...
    @property
    def summary(self) -> Dict[str, Any]: ...
    def record(self, path: PathLike) -> None: ...
    def stop_recording(self) -> None: ...
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def t_max(self) -> float: ...
    @property
    def bodies(self) -> List[str]: ...
    @property
    def joints(self) -> List[str]: ...
    @property
    def drives(self) -> List[str]: ...

def sweep(scene: Scene, vary: Mapping[str, Union[str, Sequence[Any]]], jobs: int = 2, engine: str = "3d") -> Any:
    """One row per case: ``case``, the varied keys, the metrics (DataFrame with pandas)."""

def fit(
    scene: Scene,
    fit: Union[Mapping[str, Tuple[float, float]], Iterable[str]],
    data: Optional[PathLike] = None,
    match: Optional[str] = None,
    measure: Optional[str] = None,
    sd: Optional[str] = None,
    unweighted: bool = False,
    exclude: Sequence[Any] = (),
    engine: str = "3d",
    method: str = "lm",
    max_evals: Optional[int] = None,
    loo: bool = True,
    jobs: int = 0,
    progress: Optional[Callable[[Dict[str, Any]], None]] = None,
) -> Dict[str, Any]:
    """The report of ``sandhopper fit --json`` as a dict."""
