"""``alpha`` and ``rft_wrench`` against the Rust kernel and against closed forms."""

import math
from pathlib import Path

import numpy as np
import pytest

import sandhopper as sh

# Li et al. (2013), generic set (N/cm^3): A00 A10 B11 B01 B-11 C11 C01 C-11 D10.
GENERIC = [0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088]


def test_alpha_closed_form_on_the_axes():
    a00, a10, b11, b01, b_11, c11, c01, c_11, d10 = GENERIC
    # beta = 0, gamma = 90 deg: sin(2b) = 0, cos(2b) = 1, sin(g) = 1, cos(g) = 0 in Eq. 3.
    ax, az = sh.alpha(0.0, 90.0)
    assert az == pytest.approx(a00 + a10 + b11 + b01 + b_11, rel=1e-14)
    assert ax == pytest.approx(0.0, abs=1e-15)
    # beta = 0, gamma = 0 (horizontal drag of a horizontal plate): alpha_z = A00 + A10.
    ax, az = sh.alpha(0.0, 0.0)
    assert az == pytest.approx(a00 + a10, rel=1e-14)
    assert ax == pytest.approx(c11 + c01 + c_11, rel=1e-14)


def test_alpha_is_vectorised_and_broadcast():
    beta = np.linspace(-90, 90, 7)[:, None]
    gamma = np.linspace(-90, 90, 5)[None, :]
    ax, az = sh.alpha(beta, gamma, coefficients="lp-poppy")
    assert ax.shape == az.shape == (7, 5)
    for i in range(7):
        for j in range(5):
            sx, sz = sh.alpha(float(beta[i, 0]), float(gamma[0, j]), coefficients="lp-poppy")
            assert (ax[i, j], az[i, j]) == (float(sx), float(sz))


def test_alpha_matches_the_command_line(cli):
    import json
    for b, g in [(30.0, 60.0), (-45.0, 10.0), (120.0, -150.0)]:
        out = json.loads(cli("alpha", f"--beta-deg={b}", f"--gamma-deg={g}", "--json").stdout)
        ax, az = sh.alpha(b, g)
        assert float(ax) == out["alpha_x_n_per_cm3"]
        assert float(az) == out["alpha_z_n_per_cm3"]


def test_alpha_custom_coefficients_equal_the_named_set():
    ax, az = sh.alpha([10.0, 50.0], [20.0, -70.0], coefficients=GENERIC)
    bx, bz = sh.alpha([10.0, 50.0], [20.0, -70.0])
    assert np.array_equal(ax, bx) and np.array_equal(az, bz)


def random_body(rng, n_lat=10, n_lon=16):
    """A closed, outward-wound star-shaped mesh: a UV sphere with random radii (m)."""
    r0 = rng.uniform(0.02, 0.08)
    verts = [[0.0, 0.0, r0 * rng.uniform(0.7, 1.3)]]
    for i in range(1, n_lat):
        th = math.pi * i / n_lat
        for j in range(n_lon):
            ph = 2 * math.pi * j / n_lon
            r = r0 * rng.uniform(0.7, 1.3)
            verts.append([r * math.sin(th) * math.cos(ph), r * math.sin(th) * math.sin(ph),
                          r * math.cos(th)])
    verts.append([0.0, 0.0, -r0 * rng.uniform(0.7, 1.3)])
    bottom = len(verts) - 1
    ring = lambda i, j: 1 + (i - 1) * n_lon + (j % n_lon)  # noqa: E731
    tris = []
    for j in range(n_lon):
        tris.append([0, ring(1, j), ring(1, j + 1)])
        tris.append([bottom, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)])
    for i in range(1, n_lat - 1):
        for j in range(n_lon):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            tris += [[a, c, b], [b, c, d]]
    return np.array(verts), np.array(tris, dtype=np.int64), r0


def random_rotation(rng):
    q = rng.normal(size=4)
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


PER_FACET_LAWS = [l["name"] for l in sh.laws() if not l["needs_plate"]]


def test_laws_are_the_registry_and_the_scene_schema():
    """Python's list of laws is the Rust registry's: the same names, in the same order, as the
    scene schema's ``medium.law`` (its README row, generated from the registry)."""
    names = [l["name"] for l in sh.laws()]
    readme = (Path(__file__).resolve().parents[3] / "scenes" / "README.md").read_text()
    row = next(line for line in readme.splitlines() if line.startswith("| `law` |"))
    allowed = row.split("|")[4].strip()
    assert allowed == ", ".join(f"`{n}`" for n in names)
    for l in sh.laws():
        assert f"`{l['name']}`: {l['description']}" in row
    assert PER_FACET_LAWS == ["rft", "dynamic-rft", "rft3d"]
    with pytest.raises(ValueError, match="allowed here"):
        sh.rft_wrench(np.eye(3), np.array([[0, 1, 2]]), law="paper")


@pytest.mark.parametrize("law", PER_FACET_LAWS)
@pytest.mark.parametrize("seed", range(4))
def test_rft_wrench_equals_the_rust_kernel(kernel, law, seed):
    rng = np.random.default_rng(1000 * seed + len(law))
    v, t, r0 = random_body(rng)
    rot = random_rotation(rng)
    pos = [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.8, 0.6) * r0]
    vel = list(rng.normal(size=3))
    om = list(rng.normal(size=3) * (0 if seed == 0 else 3))  # seed 0: pure translation
    about = None if seed % 2 else [pos[0] + 0.01, pos[1], pos[2] - 0.02]
    medium = {"density_kg_per_m3": 1500.0, "lambda": 0.8, "surface_friction": 0.35}
    case = dict(vertices=v.tolist(), triangles=t.tolist(), position=pos, rotation=rot.tolist(),
                velocity=vel, angular_velocity=om, about=about, law=law, zeta=2.5, surface_z=0.01,
                coefficients="generic", **medium)
    want = kernel(case)
    got = sh.rft_wrench(v, t, pos, rot, vel, om, law=law, zeta=2.5, surface_z=0.01, about=about,
                        per_facet=True, medium=medium)
    # The same kernel on the same numbers (to the last bits: serde_json's default float parser
    # may round the JSON inputs of the helper one unit in the last place off).
    def close(x, y, scale):
        assert np.allclose(np.asarray(x, dtype=float), np.asarray(y, dtype=float), rtol=0,
                           atol=1e-12 * scale), (x, y)

    fscale = np.abs(got["per_facet"]["force_n"]).sum()
    close(got["force_n"], want["force_n"], fscale)
    close(got["torque_n_m"], want["torque_n_m"], fscale * (r0 + np.abs(pos).max() + 0.03))
    for k in ("loaded_area_m2", "submerged_area_m2", "max_depth_m"):
        assert got[k] == pytest.approx(want[k], rel=1e-12, abs=1e-15), k
    close(got["power_w"], want["power_w"], fscale * (np.abs(vel).sum() + np.abs(om).sum() * r0 * 2))
    assert got["loaded_facets"] == want["loaded_facets"]
    assert got["per_facet"]["facet"].tolist() == want["facets"]
    assert want["loaded_facets"] > 0
    # The per-facet loads add up to the force (to round-off), and a prepared Mesh gives the
    # same wrench as the arrays.
    pf = got["per_facet"]["force_n"].sum(axis=0)
    scale = np.abs(got["per_facet"]["force_n"]).sum()
    assert np.allclose(pf, got["force_n"], rtol=0, atol=1e-12 * scale)
    m = sh.Mesh(v, t)
    again = sh.rft_wrench(m, None, pos, rot, vel, om, law=law, zeta=2.5, surface_z=0.01,
                          about=about, medium=medium)
    assert again["force_n"].tolist() == got["force_n"].tolist()
    assert "per_facet" not in again


def test_rft_wrench_of_a_buried_box_pushed_down():
    """A horizontal plate pushed straight down, fully below the surface: every facet of the
    bottom loaded, F_z = zeta * 1e6 * alpha_z(0, 90) / alpha_z(0, 90)... i.e. the seed paper's
    `zeta * depth * area` (N/cm^3 -> N/m^3: 1e6) for the bottom face, the top face trailing."""
    size = [0.1, 0.08, 0.004]
    # A box: 8 corners, 12 outward triangles.
    hx, hy, hz = (s / 2 for s in size)
    v = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    idx = lambda sx, sy, sz: (sx > 0) * 4 + (sy > 0) * 2 + (sz > 0)  # noqa: E731
    faces = []
    for axis in range(3):
        for s in (-1, 1):
            c = []
            for a in (-1, 1):
                for b in (-1, 1):
                    p = [0, 0, 0]
                    p[axis] = s
                    p[(axis + 1) % 3] = a
                    p[(axis + 2) % 3] = b
                    c.append(idx(*p))
            q = [c[0], c[1], c[3], c[2]]
            if s > 0:  # counter-clockwise seen from outside
                q = q[::-1]
            faces += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
    t = np.array(faces, dtype=np.int64)
    depth = 0.05
    w = sh.rft_wrench(v, t, [0, 0, -depth], np.eye(3), [0, 0, -0.01], [0, 0, 0], zeta=2.0)
    a = size[0] * size[1]
    # rft (Li et al.): the stress on a leading horizontal facet moving down is
    # zeta * 1e6 * depth (the definition of zeta); the bottom face is at depth + hz.
    assert w["force_n"][2] == pytest.approx(2.0e6 * (depth + hz) * a, rel=1e-9)
    assert abs(w["force_n"][0]) < 1e-9 and abs(w["force_n"][1]) < 1e-9


def test_rft_wrench_alternating_laws_each_give_their_own_force():
    # The binding keeps the laws it resolved; calls alternating between laws must each get
    # theirs. rft's stress is proportional to zeta (Li et al. 2013, Eq. 3 times zeta), so the
    # forces of zeta 1, 2 and 3 are in ratio 1 : 2 : 3 on the same motion.
    v, t, r0 = random_body(np.random.default_rng(3))
    mesh = sh.Mesh(v, t)
    kw = dict(position=[0, 0, -0.5 * r0], velocity=[0.1, 0.0, -0.3], angular_velocity=[0, 0, 1.0])
    f = {}
    for z in [1.0, 2.0, 3.0, 2.0, 1.0, 3.0]:
        fz = sh.rft_wrench(mesh, zeta=z, **kw)["force_n"]
        if z in f:
            assert np.array_equal(f[z], fz)
        f[z] = fz
    assert np.linalg.norm(f[1.0]) > 0
    np.testing.assert_allclose(f[2.0], 2 * f[1.0], rtol=1e-13)
    np.testing.assert_allclose(f[3.0], 3 * f[1.0], rtol=1e-13)
    # Another law in between, and a bad one reported on every call (never kept).
    d = sh.rft_wrench(mesh, law="dynamic-rft", zeta=2.0, **kw)["force_n"]
    assert not np.array_equal(d, f[2.0])
    for _ in range(2):
        with pytest.raises(ValueError, match="medium.zeta"):
            sh.rft_wrench(mesh, zeta=-2.0, **kw)
    assert np.array_equal(sh.rft_wrench(mesh, zeta=2.0, **kw)["force_n"], f[2.0])


def test_rft_wrench_bad_input_raises_value_error():
    v, t, _ = random_body(np.random.default_rng(0))
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        sh.rft_wrench(v[:, :2], t)
    bad = t.copy()
    bad[0, 0] = len(v)
    with pytest.raises(ValueError, match="refers to a vertex beyond"):
        sh.rft_wrench(v, bad)
    with pytest.raises(ValueError, match="medium.law"):
        sh.rft_wrench(v, t, law="granite")
    with pytest.raises(ValueError, match="not a per-facet law"):
        sh.rft_wrench(v, t, law="paper")
    with pytest.raises(ValueError, match="medium.zeta"):
        sh.rft_wrench(v, t, zeta=-1.0)
    with pytest.raises(ValueError, match="coefficient"):
        sh.rft_wrench(v, t, coefficients="sugar")
    with pytest.raises(ValueError, match="finite"):
        sh.rft_wrench(v, t, velocity=[float("nan"), 0, 0])
    with pytest.raises(ValueError, match="3 x 3"):
        sh.rft_wrench(v, t, rotation=np.eye(2))
    with pytest.raises(ValueError, match="3 x 3"):
        sh.rft_wrench(v, t, rotation=[1.0, 0.0, 0.0])
    with pytest.raises(ValueError):
        sh.alpha(np.zeros(3), np.zeros(4))


def plate_below(depth=0.05):
    """A horizontal 0.1 x 0.08 m square (two triangles, normal down) at `depth` under the
    surface, pushed down: rft's stress on it is zeta * 1e6 * depth (the definition of zeta)."""
    v = np.array([[-0.05, -0.04, 0.0], [0.05, -0.04, 0.0], [0.05, 0.04, 0.0], [-0.05, 0.04, 0.0]])
    t = np.array([[0, 2, 1], [0, 3, 2]], dtype=np.int64)  # clockwise from above: normal -z
    return v, t, dict(position=[0, 0, -depth], velocity=[0, 0, -0.01], zeta=2.0)


def test_rotation_that_is_not_a_rotation_is_refused():
    v, t, kw = plate_below()
    # The stress on the plate, zeta * 1e6 * depth * area: 2e6 * 0.05 * 0.008 = 800 N.
    f = sh.rft_wrench(v, t, rotation=np.eye(3), **kw)["force_n"][2]
    assert f == pytest.approx(2.0e6 * 0.05 * 0.1 * 0.08, rel=1e-9)
    # 2 I scales the plate (4x the area, deeper): not a pose. A reflection turns the plate
    # inside out. Both are refused with what a rotation must be.
    for bad in (2 * np.eye(3), np.diag([1.0, 1.0, -1.0]), np.eye(3) + 1e-6):
        with pytest.raises(ValueError, match=r"rotation: a rotation matrix .*R\^T R - I"):
            sh.rft_wrench(v, t, rotation=bad, **kw)
    # A rotation of float64 round-off (1e-15 off orthonormal) is one.
    c, s = math.cos(0.3), math.sin(0.3)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    got = sh.rft_wrench(v, t, rotation=rz @ rz @ rz.T, **kw)["force_n"][2]
    assert got == pytest.approx(f, rel=1e-9)


def test_triangle_indices_must_be_whole_numbers():
    v, t, kw = plate_below()
    want = sh.rft_wrench(v, t, **kw)["force_n"]
    # Whole numbers in any numeric dtype, or as lists, are the same mesh.
    for tt in (t.astype(np.int32), t.astype(np.uint16), t.astype(float), t.tolist()):
        assert sh.rft_wrench(v, tt, **kw)["force_n"].tolist() == want.tolist()
        assert len(sh.Mesh(v, tt)) == 2
    half = t.astype(float)
    half[1, 2] = 2.5
    with pytest.raises(ValueError, match=r"whole numbers, triangle 1"):
        sh.rft_wrench(v, half, **kw)
    with pytest.raises(ValueError, match="whole numbers"):
        sh.Mesh(v, half)
    with pytest.raises(ValueError, match="whole numbers"):
        sh.rft_wrench(v, np.where(t == 0, np.nan, t), **kw)
    with pytest.raises(ValueError, match="integer array"):
        sh.rft_wrench(v, t.astype(bool), **kw)
    with pytest.raises(ValueError, match="integer array"):
        sh.rft_wrench(v, [["a", "b", "c"]], **kw)


def test_rft_wrench_values_are_python_values():
    v, t, kw = plate_below()
    kw.pop("zeta")
    with pytest.raises(ValueError, match=r"zeta: NaN is not a value; `medium.zeta` allows"):
        sh.rft_wrench(v, t, zeta=float("nan"), **kw)
    with pytest.raises(ValueError, match=r"`medium.surface_friction` allows"):
        sh.rft_wrench(v, t, medium={"surface_friction": float("nan")}, **kw)
    # The medium's numbers as numpy scalars are their values.
    a = sh.rft_wrench(v, t, medium={"surface_friction": 0.25}, **kw)["force_n"]
    b = sh.rft_wrench(v, t, medium={"surface_friction": np.float32(0.25)}, **kw)["force_n"]
    assert a.tolist() == b.tolist()
