"""The seed paper's Fig. 11 from Python: the measured hop heights of Table 2 against the
reduced model under both readings of the paper's sand force (Eq. 5 read literally, elastic;
and the same lumped plate as pure resistance) and against the 3-D sandbox with each law.

    python examples/python/fig11.py [--out fig11.png] [--jobs 2]

Every number comes from ``sandhopper.sweep`` (the Rust engines); this script only plots.
"""

import argparse
import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sandhopper as sh  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def measured():
    """Table 2: stepper angle (deg), mean and standard deviation of the hop height (m)."""
    rows = [r for r in csv.reader(line for line in open(ROOT / "scenes/data/sakamoto_table2_hop_height.csv")
                                  if not line.startswith("#"))]
    data = np.array(rows[1:], dtype=float)
    return data[:, 0], data[:, 1], data[:, 2]


def column(table, name):
    return np.asarray(table[name], dtype=float)


def table(angles, mean, curves):
    """The hop heights (m) by angle, one column per curve, each as wide as its whole name."""
    widths = [max(len(k), 6) for k in curves]
    lines = [f"{'phi':>5} {'measured':>9} " + " ".join(f"{k:>{w}}" for k, w in zip(curves, widths))]
    for i in np.argsort(angles):
        lines.append(f"{angles[i]:5.0f} {mean[i]:9.3f} "
                     + " ".join(f"{v[i]:{w}.3f}" for v, w in zip(curves.values(), widths)))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="fig11.png")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()

    angles, mean, sd = measured()
    scene = sh.Scene.load(ROOT / "scenes/paper_vertical.toml")
    vary = {"stepper.slope_deg": [float(x) for x in angles]}
    # Each curve: a short name (the table's column) and its label in the plot.
    curves = {}
    labels = {}
    for law, short, reading in (("paper", "elastic", "Eq. 5 read literally (elastic)"),
                                ("rft", "resistive", "resistive")):
        s = scene.with_set({"medium.law": law})
        reduced = sh.sweep(s, vary=vary, jobs=a.jobs, engine="reduced")
        sandbox = sh.sweep(s, vary=vary, jobs=a.jobs, engine="3d")
        curves[f"reduced {short}"] = column(reduced, "max_body_rise_m")
        labels[f"reduced {short}"] = f"reduced model, {reading}"
        curves[f"3-D {law}"] = column(sandbox, "max_body_rise_m")
        labels[f"3-D {law}"] = f"3-D sandbox, law `{law}`"

    order = np.argsort(angles)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.errorbar(angles[order], mean[order], yerr=sd[order], fmt="ko", capsize=3,
                label="measured (Table 2)")
    styles = ["C0-", "C0--", "C3-", "C3--"]
    for (name, y), st in zip(curves.items(), styles):
        ax.plot(angles[order], y[order], st, marker=".", label=labels[name])
    ax.set_xlabel("stepper angle phi [deg] (90 = horizontal plate)")
    ax.set_ylabel("hop height [m]")
    ax.set_title("Hop height against stepper angle (seed paper, Fig. 11)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(table(angles, mean, curves))
    for k, v in curves.items():
        rms = float(np.sqrt(np.mean((v - mean) ** 2)))
        print(f"RMS against Table 2, {labels[k]}: {rms:.4f} m")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
