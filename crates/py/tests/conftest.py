"""Shared fixtures: the repository, the command line and the kernel helper built from it.

``tools/python_tests.sh`` builds both and sets ``SANDHOPPER_BIN`` and ``RFT_WRENCH_JSON``;
without them the binaries are looked for in ``$CARGO_TARGET_DIR/release`` (default
``target/release``)."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
ALL_SCENES = sorted((ROOT / "scenes").glob("*.toml"))


def _is_general(path: pathlib.Path) -> bool:
    """A scene of ``[[body]]``/``[[joint]]``/``[[drive]]`` entries or a URDF ``[robot]``:
    ``sandhopper.GeneralWorld`` loads it, ``Scene.load`` points there (``test_general.py``)."""
    return any(
        line.strip() in ("[[body]]", "[[joint]]", "[[drive]]", "[robot]")
        for line in path.read_text().splitlines()
    )


def _is_testbed(path: pathlib.Path) -> bool:
    """A testbed scene (``[wheel_testbed]``): the command line runs it."""
    return any(line.strip() == "[wheel_testbed]" for line in path.read_text().splitlines())


# The shipped hopper scenes (the ones the bindings load).
SCENES = [p for p in ALL_SCENES if not _is_general(p) and not _is_testbed(p)]
GENERAL_SCENES = [p for p in ALL_SCENES if _is_general(p)]


def _binary(env: str, name: str) -> pathlib.Path:
    if os.environ.get(env):
        return pathlib.Path(os.environ[env])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for p in (target / "release" / name, target / "release" / "examples" / name):
        if p.exists():
            return p
    pytest.skip(f"{name} not built (run tools/python_tests.sh)")


@pytest.fixture(scope="session")
def cli():
    """Run ``sandhopper ARGS``; returns the completed process."""
    exe = _binary("SANDHOPPER_BIN", "sandhopper")

    def run(*args, check=True):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        if check and p.returncode != 0:
            raise AssertionError(f"sandhopper {' '.join(map(str, args))}: {p.returncode}\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def kernel():
    """The Rust kernel's wrench of a case (``examples/rft_wrench_json.rs``)."""
    exe = _binary("RFT_WRENCH_JSON", "rft_wrench_json")

    def run(case: dict) -> dict:
        p = subprocess.run([str(exe)], input=json.dumps(case), capture_output=True, text=True,
                           check=True)
        return json.loads(p.stdout)

    return run


@pytest.fixture(scope="session")
def cli_summaries(cli):
    """``sandhopper run SCENE --json`` of every shipped scene, run once per session."""
    return {p.name: json.loads(cli("run", p, "--json").stdout) for p in SCENES}
