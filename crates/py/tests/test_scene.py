"""``Scene.load`` / ``Scene.run`` against ``sandhopper run --json``, and bad input."""

import csv
import io
import math

import numpy as np
import pytest

import sandhopper as sh
from conftest import ROOT, SCENES


def columns(history):
    """The history's columns as numpy arrays (dict or DataFrame)."""
    return {k: np.asarray(history[k]) for k in history.keys()}


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_run_summary_equals_the_command_line(path, cli_summaries):
    result = sh.Scene.load(path).run()
    assert result.error is None
    assert result.summary == cli_summaries[path.name]


def test_overrides_as_a_dict_equal_set_flags(cli):
    import json
    want = json.loads(cli("run", "scenes/paper_vertical.toml", "--set", "stepper.slope_deg=45",
                          "--set", "hopper.precompression_m=0.03", "--json").stdout)
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml",
                          set={"stepper.slope_deg": 45, "hopper.precompression_m": 0.03})
    assert scene.sets == ["stepper.slope_deg=45", "hopper.precompression_m=0.03"]
    assert scene.run().summary == want


def test_history_equals_history_csv(cli, tmp_path):
    out = tmp_path / "out"
    cli("run", "scenes/oblique_hop.toml", "--out", out)
    rows = list(csv.reader(io.StringIO((out / "history.csv").read_text())))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    h = columns(sh.Scene.load(ROOT / "scenes/oblique_hop.toml").run().history)
    assert list(h) == header
    for i, name in enumerate(header):
        assert np.array_equal(h[name], values[:, i]), name


def test_history_is_a_dataframe_with_pandas():
    pd = pytest.importorskip("pandas")
    h = sh.Scene.load(ROOT / "scenes/paper_vertical.toml").run().history
    assert isinstance(h, pd.DataFrame)
    # Time runs forward, and the body rises (the hop).
    assert np.all(np.diff(h["t_s"]) > 0)
    assert h["body_z_m"].iloc[-1] > h["body_z_m"].iloc[0]


def test_rrd_is_written(tmp_path):
    rrd = tmp_path / "hop.rrd"
    sh.Scene.load(ROOT / "scenes/paper_vertical.toml").run(rrd=rrd)
    assert rrd.exists() and rrd.stat().st_size > 1000


def check_message(cli, args, exc_message):
    """The exception carries the message the command line prints (``error: MSG``, exit 2)."""
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    line = [ln for ln in p.stderr.splitlines() if ln.startswith("error: ")]
    assert line, p.stderr
    # The same message, its flags named by the Python keywords.
    assert exc_message == line[0][len("error: "):].replace("--set ", "set ")
    assert "--" not in exc_message


@pytest.mark.parametrize("sets", [
    ["stepper.slope_deg=500"],
    ["stepper.slope_degs=45"],
    ["medium.law=granite"],
    ["stepper.shape=mesh", "stepper.mesh_file=missing.stl"],
])
def test_bad_input_raises_value_error_with_the_cli_message(cli, sets):
    path = ROOT / "scenes/paper_vertical.toml"
    with pytest.raises(ValueError) as e:
        sh.Scene.load(path, set=sets)
    args = ["check", path]
    for s in sets:
        args += ["--set", s]
    check_message(cli, args, str(e.value))


def test_missing_scene_file(cli, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(ValueError) as e:
        sh.Scene.load(missing)
    check_message(cli, ["check", missing], str(e.value))


def test_bad_value_type_is_refused():
    with pytest.raises(ValueError):
        sh.Scene.load(ROOT / "scenes/paper_vertical.toml", set={"stepper.slope_deg": {"a": 1}})


def test_sweep_equals_the_command_line(cli, tmp_path):
    import json
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    t1 = sh.sweep(scene, vary={"stepper.slope_deg": [45, 90], "hopper.precompression_m": "0.03:0.037:0.007"},
                  jobs=1)
    t2 = sh.sweep(scene, vary={"stepper.slope_deg": [45, 90], "hopper.precompression_m": "0.03:0.037:0.007"},
                  jobs=2)
    c1, c2 = columns(t1), columns(t2)
    assert list(c1["case"]) == [0, 1, 2, 3]
    assert np.array_equal(c1["max_body_rise_m"], c2["max_body_rise_m"])
    p = cli("sweep", "scenes/paper_vertical.toml", "--vary", "stepper.slope_deg=45,90",
            "--vary", "hopper.precompression_m=0.03:0.037:0.007", "--json", "-j", "2",
            "--out", tmp_path / "sweep")
    rows = json.loads(p.stdout)["cases"]
    assert [r["max_body_rise_m"] for r in rows] == list(c1["max_body_rise_m"])


def test_reduced_sweep_and_its_errors():
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    t = columns(sh.sweep(scene, vary={"stepper.slope_deg": [20, 90]}, engine="reduced"))
    # The steeper plate sinks deeper and hops lower (the seed paper's Table 2 trend).
    assert t["max_body_rise_m"][1] > t["max_body_rise_m"][0] > 0
    with pytest.raises(ValueError, match="allowed: 3d, reduced"):
        sh.sweep(scene, vary={"stepper.slope_deg": [20]}, engine="4d")
    with pytest.raises(ValueError):
        sh.sweep(scene, vary={"stepper.no_such_key": [1]})


def test_fit_equals_the_command_line(cli):
    import json
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    got = sh.fit(scene, {"medium.zeta": (0.5, 20)}, engine="reduced", loo=False, max_evals=30)
    want = json.loads(cli("fit", "scenes/paper_vertical.toml", "--fit", "medium.zeta=0.5:20",
                          "--engine", "reduced", "--no-loo", "--max-evals", "30", "--json").stdout)
    assert got["parameters"] == want["parameters"]
    assert got["rms_m"] == want["rms_m"]
    assert math.isfinite(got["rms_m"])
    with pytest.raises(ValueError):
        sh.fit(scene, ["medium.zeta=5:1"], engine="reduced")


def test_python_values_are_the_scene_values():
    """A str stays that text (not TOML to be read again), a float keeps its bits, numpy
    scalars are their values."""
    path = ROOT / "scenes/paper_vertical.toml"
    for text in ['"abc"', "0x2d", "'q'", "a = b", "[1, 2]", "true", " padded "]:
        assert sh.Scene.load(path, set={"scene.name": text}).name == text
    x = 0.1 + 0.2  # 0.30000000000000004: a short decimal would drop its last bit
    s = sh.Scene.load(path, set={"stepper.slope_deg": x, "solver.iterations": np.int64(1),
                                 "hopper.precompression_m": np.float32(0.03)})
    assert s.sets == ["stepper.slope_deg=" + repr(x), "solver.iterations=1",
                      "hopper.precompression_m=" + repr(float(np.float32(0.03)))]
    # A path for a path key.
    assert sh.Scene.load(path, set={"scene.name": ROOT / "x"}).name == str(ROOT / "x")


@pytest.mark.parametrize("value, words", [
    (float("nan"), r"set medium.zeta=nan: NaN is not a value; `medium.zeta` allows"),
    ([1.0, float("nan")], r"NaN is not a value"),
    ({"a": 1}, r"set medium.zeta: a number, a bool, a string \(or a path\) or a list"),
    (None, r"set medium.zeta: a number, a bool, a string"),
    (2 ** 70, r"does not fit a 64-bit integer"),
    ("2.0", r"set medium.zeta=\"2.0\": .*`medium.zeta` allows"),
])
def test_bad_python_values_name_the_key(value, words):
    with pytest.raises(ValueError, match=words):
        sh.Scene.load(ROOT / "scenes/paper_vertical.toml", set={"medium.zeta": value})


def test_a_number_for_a_text_key_is_refused():
    with pytest.raises(ValueError, match=r"`scene.name` takes text, got integer 5"):
        sh.Scene.load(ROOT / "scenes/paper_vertical.toml", set={"scene.name": 5})


def test_a_key_both_set_and_varied_is_refused_in_python_words():
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml", set={"stepper.slope_deg": 45})
    with pytest.raises(ValueError) as e:
        sh.sweep(scene, vary={"stepper.slope_deg": [30, 60]}, engine="reduced")
    msg = str(e.value)
    assert msg.startswith("vary stepper.slope_deg: the scene was loaded with set "
                          "stepper.slope_deg=45"), msg
    assert "--" not in msg
    with pytest.raises(ValueError, match=r"^vary stepper.slope: unknown key"):
        sh.sweep(scene, vary={"stepper.slope": [30]}, engine="reduced")


def test_sweep_values_are_python_values():
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    t = columns(sh.sweep(scene, vary={"stepper.slope_deg": np.array([45.0, 90.0])},
                         engine="reduced"))
    assert t["stepper.slope_deg"].tolist() == [45.0, 90.0]
    r = columns(sh.sweep(scene, vary={"stepper.slope_deg": "45:90:45"}, engine="reduced"))
    assert r["max_body_rise_m"].tolist() == t["max_body_rise_m"].tolist()
    with pytest.raises(ValueError, match=r"NaN is not a value"):
        sh.sweep(scene, vary={"stepper.slope_deg": [45.0, float("nan")]}, engine="reduced")
