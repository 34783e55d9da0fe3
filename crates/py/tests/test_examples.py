"""``examples/python``: what they need is the ``examples`` extra; their table and figure show
what they computed (needs matplotlib: ``pip install "./crates/py[examples]"``)."""

import ast
import importlib.util
import sys

import numpy as np
import pytest

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples/python").glob("*.py"))


def load(name):
    spec = importlib.util.spec_from_file_location(f"example_{name}", ROOT / "examples/python" / f"{name}.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_the_examples_extra_has_what_the_examples_import():
    tomllib = pytest.importorskip("tomllib")
    project = tomllib.loads((ROOT / "crates/py/pyproject.toml").read_text())["project"]
    have = {d.split(">")[0].split("=")[0].split("<")[0].strip()
            for d in project["dependencies"] + project["optional-dependencies"]["examples"]}
    have |= {"sandhopper"}
    for path in EXAMPLES:
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0
                     else [])
            for n in names:
                top = n.split(".")[0]
                if top not in sys.stdlib_module_names:
                    assert top in have, f"{path.name} imports {top}, not in the examples extra"
    readme = (ROOT / "README.md").read_text()
    assert 'pip install "./crates/py[examples]"' in readme


def test_fig11_table_headers_are_whole():
    pytest.importorskip("matplotlib")
    fig11 = load("fig11")
    curves = {"reduced elastic": np.array([0.4, 0.5]), "a name longer than twenty-two": np.array([0.1, 0.2])}
    header, *rows = fig11.table(np.array([90.0, 20.0]), np.array([0.6, 0.4]), curves).splitlines()
    assert header.split()[:2] == ["phi", "measured"]
    for name in curves:
        assert name in header
    # Each value sits under its column's name (right-aligned to it).
    for name, v in curves.items():
        end = header.index(name) + len(name)
        assert rows[0][:end].endswith(f"{v[1]:.3f}")


def test_hop_slope_top_view_is_on_the_scale_of_the_path():
    pytest.importorskip("matplotlib")
    hop_slope = load("hop_slope")
    x = np.linspace(0.0, 1.8, 9)
    on_line = np.stack([x, 1e-18 * np.sin(7 * x), np.zeros_like(x)], axis=1)
    fig = hop_slope.plot({"controller": on_line, "fixed": on_line * [-0.2, 1, 1]})
    top = fig.axes[1]
    lo, hi = top.get_ylim()
    # Round-off across a 2 m path is drawn on a scale of the path (a tenth of it), not 1e-18.
    assert hi - lo >= 0.2 * 1.8


def test_hexapod_gait_from_python_walks_forward_on_the_sand():
    gait = load("hexapod_gait")
    t = gait.START_S + 0.5  # one stance of each tripod
    stride = gait.no_slip_m(t)
    r = gait.walk(t)
    # Forward by more than a quarter of the no-slip stride and not beyond it (10 % for the
    # body's sway), as the scene's own tables walk it (crates/sim/tests/hexapod_walk.rs).
    assert 0.25 * stride < r["distance_m"] < 1.1 * stride, (r, stride)
    # The feet stand in the sand: on average the sand carries the robot's weight (the body's
    # vertical momentum over half a cycle is a few per cent of m g t).
    assert 0.9 < r["weight_carried"] < 1.1, r
    # The same world with the hips' swing at zero marks time: it drifts by an order less.
    still = gait.walk(t, yaw_amp=0.0)
    assert abs(still["distance_m"]) < 0.1 * stride, still
