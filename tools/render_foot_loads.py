#!/usr/bin/env python3
"""Render a run's `foot_loads.ply` (written by `sandhopper run ... --set output.foot_loads=true
--out DIR`) as a PNG: the stepper in its body frame, each face coloured by a per-face value.

Usage: tools/render_foot_loads.py DIR/foot_loads.ply OUT.png [--value normal_impulse_n_s]
       [--title TEXT]
Needs numpy and matplotlib.
"""
import argparse
import sys

import numpy as np


def read_ply(path):
    with open(path) as f:
        lines = f.read().splitlines()
    nv = nf = 0
    face_props = []
    i = 0
    in_face = False
    while lines[i] != "end_header":
        t = lines[i].split()
        if t[:2] == ["element", "vertex"]:
            nv, in_face = int(t[2]), False
        elif t[:2] == ["element", "face"]:
            nf, in_face = int(t[2]), True
        elif t[0] == "property" and in_face and t[1] != "list":
            face_props.append(t[2])
        i += 1
    body = lines[i + 1:]
    verts = np.array([[float(x) for x in l.split()[:3]] for l in body[:nv]])
    faces, values = [], []
    for l in body[nv:nv + nf]:
        t = l.split()
        k = int(t[0])
        faces.append([int(x) for x in t[1:1 + k]])
        values.append([float(x) for x in t[1 + k:]])
    return verts, faces, face_props, np.array(values)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ply")
    ap.add_argument("out")
    ap.add_argument("--value", default="normal_impulse_n_s")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    verts, faces, props, values = read_ply(a.ply)
    if a.value not in props:
        sys.exit(f"{a.ply}: no face property {a.value!r}; it has {', '.join(props)}")
    v = values[:, props.index(a.value)]
    norm = matplotlib.colors.Normalize(vmin=0.0, vmax=max(v.max(), 1e-30))
    cmap = matplotlib.colormaps["viridis"]
    fig = plt.figure(figsize=(7, 5.5))
    ax = fig.add_subplot(projection="3d")
    polys = [verts[f] for f in faces]
    ax.add_collection3d(Poly3DCollection(polys, facecolors=cmap(norm(v)), edgecolors="k", linewidths=0.2))
    lo, hi = verts.min(0), verts.max(0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2
    for set_lim, k in ((ax.set_xlim, 0), (ax.set_ylim, 1), (ax.set_zlim, 2)):
        set_lim(c[k] - r, c[k] + r)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=-20, azim=-60)
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.7, label=a.value)
    ax.set_title(a.title or a.ply)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
