#!/usr/bin/env python3
"""Per-facet Resistive Force Theory in plain numpy: the peer of crates/rft/src/kernel.rs.

Written the way an RFT user writes it in Python: everything in the world frame, vectorised over
facets with numpy arrays, angles through atan2 and the trigonometric Fourier fit.

  1. transform the vertices to the world (p_w = R p_b + t); depth = surface_z - z
  2. facets fully below the surface: area, integral(depth dA) = A (d0+d1+d2)/3, centroid;
     facets crossing the surface are clipped exactly (one submerged vertex: one triangle, two:
     a quad as two triangles), depth being linear on a triangle
  3. velocity at the (submerged) centroid v = v_ref + omega x (c - p_ref); leading faces n.v > 0
  4. local frame: e_z up, e_r the horizontal direction of v, falling back to the normal's
     horizontal part (vertical motion), then to +x
  5. gamma = atan2(-v.e_z, v.e_r), beta = atan2(n.e_z, n.e_r) + pi/2
  6. Li et al. (2013) Eq. 3 with the generic coefficients, extended outside the fitted square
     (wrap to (-pi, pi]; beta has period pi; gamma beyond +-pi/2 mirrors beta and negates
     alpha_x)
  7. stress per depth = zeta * 1e6 * (-alpha_x e_r + alpha_z e_z) N/m^3 (any component along +v
     removed, as the Rust law does), force = stress * integral(depth dA), torque about p_ref
     at the facet's centre of pressure

Input: a mesh (JSON {"vertices": [[x,y,z],...], "triangles": [[i,j,k],...]} or CSV lines
"v,x,y,z" / "f,i,j,k"), or --plate to build the same subdivided box as the Rust benchmark; a
motion JSON (rotation row-major, translation_m, reference_point_m, linear_velocity_m_per_s,
angular_velocity_rad_per_s, surface_z_m, zeta) or the benchmark's motion by default.

  python3 tools/peer_kernel_numpy.py --plate 100000 --repeat 20 --json
"""

import argparse
import json
import sys
import time

import numpy as np

COEFFICIENTS = {
    # A00, A10, B11, B01, B-11, C11, C01, C-11, D10 (N/cm^3), Li, Zhang & Goldman 2013
    "generic": (0.206, 0.169, 0.212, 0.358, 0.055, -0.124, 0.253, 0.007, 0.088),
    "lp-poppy": (0.051, 0.047, 0.053, 0.083, 0.020, -0.026, 0.057, 0.000, 0.025),
    "cp-poppy": (0.094, 0.092, 0.092, 0.151, 0.035, -0.039, 0.086, 0.018, 0.046),
}
V_REG = 1e-6  # m/s, below which the stress ramps linearly to zero (as Li2013 in Rust)
VERTICAL_EPS = 1e-9


def subdivided_box(size, n):
    """The Rust TriMesh::subdivided_box: a closed box, each face split into cells, union-jack
    diagonals, outward winding (same vertex and triangle order)."""
    half = [0.5 * s for s in size]
    verts, tris = [], []
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        for s in (1.0, -1.0):
            base = len(verts)
            ni, nj = n[i], n[j]
            for b in range(nj + 1):
                for a in range(ni + 1):
                    p = [0.0, 0.0, 0.0]
                    p[k] = s * half[k]
                    p[i] = -half[i] + size[i] * a / ni
                    p[j] = -half[j] + size[j] * b / nj
                    verts.append(p)

            def idx(a, b):
                return base + b * (ni + 1) + a

            for b in range(nj):
                for a in range(ni):
                    p00, p10, p01, p11 = idx(a, b), idx(a + 1, b), idx(a, b + 1), idx(a + 1, b + 1)
                    if (a + b) % 2 == 0:
                        quad = [(p00, p10, p11), (p00, p11, p01)]
                    else:
                        quad = [(p00, p10, p01), (p10, p11, p01)]
                    for x, y, z in quad:
                        tris.append((x, y, z) if s > 0 else (x, z, y))
    return np.array(verts, dtype=float), np.array(tris, dtype=np.int64)


def plate(target):
    """The benchmark's plate: 0.1 x 0.1 x 0.002 m, about `target` facets on its two faces."""
    n = max(1, int(round((target / 4.0) ** 0.5)))
    return subdivided_box([0.1, 0.1, 0.002], [n, n, 1])


def load_mesh(path):
    if path.endswith(".json"):
        with open(path) as f:
            m = json.load(f)
        return np.array(m["vertices"], dtype=float), np.array(m["triangles"], dtype=np.int64)
    verts, tris = [], []
    with open(path) as f:
        for line in f:
            parts = [p.strip() for p in line.split(",")]
            if parts[0] == "v":
                verts.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                tris.append([int(x) for x in parts[1:4]])
    return np.array(verts, dtype=float), np.array(tris, dtype=np.int64)


def bench_motion():
    """crates/rft/benches/facets.rs: world_from_body = Rz(0.3) Ry(0.5), at the origin (half
    buried), v = [0.3, 0.1, -0.8] m/s, omega = [0.5, -1.0, 2.0] rad/s, surface z = 0."""
    s, c = np.sin(0.5), np.cos(0.5)
    sy, cy = np.sin(0.3), np.cos(0.3)
    ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return {
        "rotation": (rz @ ry).tolist(),
        "translation_m": [0.0, 0.0, 0.0],
        "reference_point_m": [0.0, 0.0, 0.0],
        "linear_velocity_m_per_s": [0.3, 0.1, -0.8],
        "angular_velocity_rad_per_s": [0.5, -1.0, 2.0],
        "surface_z_m": 0.0,
        "zeta": 2.0,
        "coefficients": "generic",
    }


def wrap_pi(a):
    w = np.fmod(a, 2 * np.pi)
    w = np.where(w > np.pi, w - 2 * np.pi, w)
    return np.where(w <= -np.pi, w + 2 * np.pi, w)


def alpha(beta, gamma, coef):
    """alpha_x, alpha_z (N/cm^3) for any angles: Li et al. 2013 Eq. 3 plus the extension."""
    a00, a10, b11, b01, b_11, c11, c01, c_11, d10 = coef
    b = wrap_pi(beta)
    b = np.where(b > np.pi / 2, b - np.pi, b)
    b = np.where(b < -np.pi / 2, b + np.pi, b)
    g = wrap_pi(gamma)
    sign = np.ones_like(g)
    hi, lo = g > np.pi / 2, g < -np.pi / 2
    b = np.where(hi | lo, -b, b)
    g = np.where(hi, np.pi - g, np.where(lo, -np.pi - g, g))
    sign = np.where(hi | lo, -1.0, sign)
    az = (a00 + a10 * np.cos(2 * b) + b11 * np.sin(2 * b + g) + b01 * np.sin(g)
          + b_11 * np.sin(-2 * b + g))
    ax = c11 * np.cos(2 * b + g) + c01 * np.cos(g) + c_11 * np.cos(-2 * b + g) + d10 * np.sin(2 * b)
    return sign * ax, az


def tri_integrals(q0, q1, q2, d0, d1, d2):
    """Area, integral(r dA), integral(depth dA), integral(depth r dA) of triangles (rows)."""
    area = 0.5 * np.linalg.norm(np.cross(q1 - q0, q2 - q0), axis=1)
    sd = d0 + d1 + d2
    sq = q0 + q1 + q2
    m0 = area[:, None] * sq / 3.0
    dd = area * sd / 3.0
    m1 = (area / 12.0)[:, None] * (d0[:, None] * q0 + d1[:, None] * q1 + d2[:, None] * q2
                                   + sd[:, None] * sq)
    return area, m0, dd, m1


def kernel(V, T, motion, coef):
    """Net force (N), torque about the reference point (N m) and power (W) of the sand."""
    R = np.asarray(motion["rotation"], dtype=float)
    t = np.asarray(motion["translation_m"], dtype=float)
    p_ref = np.asarray(motion["reference_point_m"], dtype=float)
    v_ref = np.asarray(motion["linear_velocity_m_per_s"], dtype=float)
    omega = np.asarray(motion["angular_velocity_rad_per_s"], dtype=float)
    surface = float(motion["surface_z_m"])
    zeta = float(motion["zeta"])

    P = V @ R.T + t                      # vertices in the world
    depth = surface - P[:, 2]
    p0, p1, p2 = P[T[:, 0]], P[T[:, 1]], P[T[:, 2]]
    d = depth[T]                         # (F, 3)
    nn = np.cross(p1 - p0, p2 - p0)
    ln = np.linalg.norm(nn, axis=1)
    n = np.divide(nn, ln[:, None], out=np.zeros_like(nn), where=ln[:, None] > 0)

    below = d > 0
    count = below.sum(axis=1)
    F = len(T)
    area = np.zeros(F)
    m0 = np.zeros((F, 3))
    dd = np.zeros(F)
    m1 = np.zeros((F, 3))
    pts = np.stack([p0, p1, p2], axis=1)  # (F, 3, 3)

    full = np.nonzero(count == 3)[0]
    a, b_, c_, e = tri_integrals(p0[full], p1[full], p2[full], d[full, 0], d[full, 1], d[full, 2])
    area[full], m0[full], dd[full], m1[full] = a, b_, c_, e

    one = np.nonzero(count == 1)[0]      # one vertex below: a small triangle
    if len(one):
        i = np.argmax(below[one], axis=1)
        j, k = (i + 1) % 3, (i + 2) % 3
        pi, pj, pk = pts[one, i], pts[one, j], pts[one, k]
        di, dj, dk = d[one, i], d[one, j], d[one, k]
        pij = pi + (di / (di - dj))[:, None] * (pj - pi)
        pik = pi + (di / (di - dk))[:, None] * (pk - pi)
        z = np.zeros(len(one))
        area[one], m0[one], dd[one], m1[one] = tri_integrals(pi, pij, pik, di, z, z)

    two = np.nonzero(count == 2)[0]      # one vertex above: a quad, two triangles
    if len(two):
        k = np.argmin(below[two], axis=1)
        i, j = (k + 1) % 3, (k + 2) % 3
        pi, pj, pk = pts[two, i], pts[two, j], pts[two, k]
        di, dj, dk = d[two, i], d[two, j], d[two, k]
        pjk = pj + (dj / (dj - dk))[:, None] * (pk - pj)
        pik = pi + (di / (di - dk))[:, None] * (pk - pi)
        z = np.zeros(len(two))
        a1, b1, c1, e1 = tri_integrals(pi, pj, pjk, di, dj, z)
        a2, b2, c2, e2 = tri_integrals(pi, pjk, pik, di, z, z)
        area[two], m0[two], dd[two], m1[two] = a1 + a2, b1 + b2, c1 + c2, e1 + e2

    sub = np.nonzero(area > 0)[0]
    n, area, m0, dd, m1 = n[sub], area[sub], m0[sub], dd[sub], m1[sub]
    centroid = m0 / area[:, None]
    v = v_ref + np.cross(omega, centroid - p_ref)
    speed2 = (v * v).sum(axis=1)
    lead = ((n * v).sum(axis=1) > 0) & (speed2 > 0)
    n, dd, m1, v, speed2 = n[lead], dd[lead], m1[lead], v[lead], speed2[lead]

    # Local frame: e_r from the horizontal velocity, else the normal's horizontal part, else x.
    vh = v[:, :2]
    vh2 = (vh * vh).sum(axis=1)
    nh = n[:, :2]
    nh2 = (nh * nh).sum(axis=1)
    use_v = vh2 > VERTICAL_EPS**2 * speed2
    use_n = ~use_v & (nh2 > VERTICAL_EPS**2)
    er2 = np.tile([1.0, 0.0], (len(v), 1))
    er2[use_v] = vh[use_v] / np.sqrt(vh2[use_v])[:, None]
    er2[use_n] = nh[use_n] / np.sqrt(nh2[use_n])[:, None]
    er = np.column_stack([er2, np.zeros(len(v))])

    vr = (v * er).sum(axis=1)
    nr = (n * er).sum(axis=1)
    nz = n[:, 2]
    ok = nr * nr + nz * nz > 0           # a normal along e_t moves in its own plane: no stress
    gamma = np.arctan2(-v[:, 2], vr)
    beta = np.arctan2(nz, nr) + np.pi / 2
    ax, az = alpha(beta, gamma, coef)
    speed = np.sqrt(speed2)
    scale = zeta * 1e6 * np.where(speed < V_REG, speed / V_REG, 1.0)
    s = (-ax * scale)[:, None] * er
    s[:, 2] += az * scale
    s[~ok] = 0.0
    sv = (s * v).sum(axis=1)             # dissipation guard: no stress along +v
    push = sv > 0
    s[push] -= (sv[push] / speed2[push])[:, None] * v[push]

    f = s * dd[:, None]
    force = f.sum(axis=0)
    torque = np.cross(m1 - dd[:, None] * p_ref, s).sum(axis=0)
    power = float((f * v).sum())
    return force, torque, power, int(ok.sum())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", help="facet file (.json or .csv), body frame")
    ap.add_argument("--plate", type=int, metavar="FACETS",
                    help="build the benchmark plate with about FACETS facets instead")
    ap.add_argument("--motion", help="motion JSON (default: the Rust benchmark's)")
    ap.add_argument("--repeat", type=int, default=20, help="timed calls (median reported)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    if a.mesh:
        V, T = load_mesh(a.mesh)
    else:
        V, T = plate(a.plate or 100_000)
    motion = bench_motion()
    if a.motion:
        with open(a.motion) as f:
            motion.update(json.load(f))
    coef = COEFFICIENTS[motion.get("coefficients", "generic")]

    force, torque, power, loaded = kernel(V, T, motion, coef)  # warm-up and result
    times = []
    for _ in range(max(1, a.repeat)):
        t0 = time.perf_counter()
        kernel(V, T, motion, coef)
        times.append(time.perf_counter() - t0)
    med = float(np.median(times))
    out = {
        "facets": int(len(T)),
        "loaded_facets": loaded,
        "force_n": force.tolist(),
        "torque_n_m": torque.tolist(),
        "power_w": power,
        "seconds_per_call_median": med,
        "seconds_per_call_min": float(min(times)),
        "facets_per_s": len(T) / med,
        "numpy": np.__version__,
    }
    if a.json:
        print(json.dumps(out))
    else:
        print(f"facets           {out['facets']} ({loaded} loaded)")
        print(f"force N          {force[0]:.9g} {force[1]:.9g} {force[2]:.9g}")
        print(f"torque N m       {torque[0]:.9g} {torque[1]:.9g} {torque[2]:.9g}")
        print(f"time per call    {med * 1e3:.3f} ms (median of {len(times)})")
        print(f"facets/s         {out['facets_per_s']:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
