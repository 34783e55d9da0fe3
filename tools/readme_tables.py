#!/usr/bin/env python3
"""README's measured tables, from the commands that measure them.

Each table sits between `<!-- BEGIN name -->` and `<!-- END name -->` in README.md; this script
runs the release binary for every row and rewrites the blocks (the prose around them is left
alone). With --check it rewrites nothing: it measures the cheap rows (a few seconds in all) and
fails if README differs from them in any cell but the wall times; the expensive rows (the 3-D
fits, about 10 s each) are checked for their place and their number of columns only. The test
`crates/cli/tests/readme_tables.rs` runs --check; after a change that moves a figure, run
`python3 tools/readme_tables.py` and commit README with it.

  python3 tools/readme_tables.py [--bin PATH] [--check] [--only NAME]

| table | rows | command |
|---|---|---|
| `gravity` | the paper's hopper under four gravities (cheap) | `sandhopper run SCENE --json`, and with `--set medium.scale_with_gravity=false` |
| `fit` | zeta fitted to Table 2 without its 20 deg row: reduced (cheap), 3-D (expensive) | `sandhopper fit scenes/paper_vertical.toml --fit medium.zeta=0.5:600 --exclude 20 --json ...` |

Wall times (columns `wall`, `time`) are the machine's and never compared.
"""

import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")

# Columns whose cells are wall-clock times: regenerated, never compared.
TIMING_COLUMNS = {"wall", "time"}


class Row:
    """A table row: its cells, and whether --check measures it."""

    def __init__(self, cells, cheap):
        self.cells = cells
        self.cheap = cheap


def run_json(binary, args):
    """`sandhopper ARGS` (which must print JSON on stdout) and its wall time, s."""
    t0 = time.monotonic()
    out = subprocess.run([binary] + args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if out.returncode != 0:
        sys.exit(f"{binary} {' '.join(args)}: exit {out.returncode}\n{out.stderr}")
    return json.loads(out.stdout), wall


def spaced(n):
    """3 005, 62 137."""
    return f"{n:,}".replace(",", " ")


def metres(x):
    """0.429 m, 0.0066 m, 720 m."""
    if abs(x) >= 100:
        return f"{x:.0f} m"
    if abs(x) >= 0.01:
        return f"{x:.3f} m"
    return f"{x:.4f} m"


def wall_s(w):
    return f"{w:.1f} s"


def with_uncertainty(x, u):
    """The value to the decimals of its uncertainty given to two significant digits."""
    if u is None or not math.isfinite(u) or u <= 0:
        return f"{x:.4g}"
    decimals = max(0, 1 - math.floor(math.log10(u)))
    return f"{x:.{decimals}f} +- {u:.{decimals}f}"


# ----- gravity --------------------------------------------------------------------------------

GRAVITY_ROWS = [
    ("Earth", "paper_vertical.toml"),
    ("Mars", "mars_hop.toml"),
    ("Moon", "moon_hop.toml"),
    ("Phobos", "phobos_hop.toml"),
]


def gravity(binary, cheap_only):
    header = ["body", "g (m/s^2)", "rise", "apex time", "max sinkage", "steps", "wall",
              "rise, sand not scaled"]
    rows = []
    for body, scene in GRAVITY_ROWS:
        path = os.path.join(ROOT, "scenes", scene)
        s, w = run_json(binary, ["run", path, "--json"])
        u, _ = run_json(binary, ["run", path, "--json", "--set", "medium.scale_with_gravity=false"])
        g = read_gravity(path)
        not_scaled = metres(u["max_body_rise_m"])
        # A hop that takes long enough to be worth the wait says how long.
        if (u.get("apex_time_s") or 0.0) > 10.0:
            not_scaled += f" (apex at {u['apex_time_s']:.0f} s, {spaced(u['steps'])} steps)"
        rows.append(Row([
            body,
            g,
            metres(s["max_body_rise_m"]),
            f"{s['apex_time_s']:.3f} s",
            f"{1e3 * s['max_sinkage_m']:.1f} mm",
            spaced(s["steps"]),
            wall_s(w),
            not_scaled,
        ], cheap=True))
    return header, rows


def read_gravity(path):
    """`world.gravity_m_per_s2` as the scene file writes it (9.81 when it gives none)."""
    section = None
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].strip()
            m = re.match(r"^\[(\w+)\]$", line)
            if m:
                section = m.group(1)
                continue
            m = re.match(r"^gravity_m_per_s2\s*=\s*([-+0-9.eE]+)$", line)
            if m and section == "world":
                return m.group(1)
    return "9.81"


# ----- fit ------------------------------------------------------------------------------------

FIT_ROWS = [
    # engine, law label, extra arguments, cheap
    ("reduced", "`paper`", ["--engine", "reduced", "--set", "medium.law=paper"], True),
    ("reduced", "`rft` (resistive)", ["--engine", "reduced", "--set", "medium.law=rft"], True),
    ("3-D", "`paper`", ["--engine", "3d", "--set", "medium.law=paper"], False),
    ("3-D", "`rft`", ["--engine", "3d", "--set", "medium.law=rft"], False),
]


def fit(binary, cheap_only):
    header = ["engine", "law", "zeta", "rms (6 rows)", "max abs", "rms (all 7)",
              "leave-one-out rms", "evaluations", "time"]
    rows = []
    scene = os.path.join(ROOT, "scenes", "paper_vertical.toml")
    for engine, law, extra, cheap in FIT_ROWS:
        if cheap_only and not cheap:
            rows.append(Row([engine, law], cheap=False))
            continue
        r, w = run_json(binary, ["fit", scene, "--fit", "medium.zeta=0.5:600", "--exclude", "20",
                                 "--json"] + extra)
        loo = r.get("loo_rms_m")
        rows.append(Row([
            engine,
            law,
            with_uncertainty(r["parameters"]["medium.zeta"], r["uncertainty"].get("medium.zeta")),
            f"{r['rms_m']:.3f} m",
            f"{r['max_abs_difference_m']:.3f} m",
            f"{r['rms_all_m']:.3f} m",
            "-" if loo is None else f"{loo:.3f} m",
            str(r["evaluations"]),
            wall_s(w) if w >= 0.1 else f"{w:.2f} s",
        ], cheap=cheap))
    return header, rows


TABLES = {"gravity": gravity, "fit": fit}


# ----- README blocks --------------------------------------------------------------------------

def block_range(text, name):
    """(start, end) of the lines between the markers of `name`."""
    begin = f"<!-- BEGIN {name} -->\n"
    end = f"<!-- END {name} -->"
    i = text.find(begin)
    j = text.find(end, i + 1) if i >= 0 else -1
    if i < 0 or j < 0:
        sys.exit(f"README.md has no `<!-- BEGIN {name} -->` ... `<!-- END {name} -->` block")
    return i + len(begin), j


def markdown(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r.cells) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def parse(block):
    """The rows of a Markdown table as lists of cells (header and rule included)."""
    return [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in block.splitlines() if line.strip()]


def check(name, header, rows, block):
    """What differs between README's block and the measured rows (empty: nothing)."""
    have = parse(block)
    problems = []
    if not have or have[0] != header:
        return [f"{name}: the header is {have[:1]}, expected {header}"]
    body = have[2:]
    if len(body) != len(rows):
        return [f"{name}: {len(body)} rows, expected {len(rows)}"]
    for got, want in zip(body, rows):
        if len(got) != len(header):
            problems.append(f"{name}: row {got[:2]} has {len(got)} cells, expected {len(header)}")
            continue
        if not want.cheap:
            # Not measured: only its place (the cells that name it) and its width.
            if got[:len(want.cells)] != want.cells:
                problems.append(f"{name}: row {got[:2]}, expected the row of {want.cells}")
            continue
        for col, g, w in zip(header, got, want.cells):
            if col in TIMING_COLUMNS:
                continue
            if g != w:
                problems.append(f"{name}: row `{' '.join(want.cells[:2])}`, column `{col}`: README says `{g}`, "
                                f"the command gives `{w}`")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    ap.add_argument("--bin", default=os.path.join(target, "release", "sandhopper"))
    ap.add_argument("--check", action="store_true",
                    help="compare the cheap rows with README, rewrite nothing; exit 1 on a difference")
    ap.add_argument("--only", choices=sorted(TABLES))
    a = ap.parse_args()
    if not os.access(a.bin, os.X_OK):
        sys.exit(f"no sandhopper binary at {a.bin}: build it (cargo build --release) or pass --bin")
    with open(README) as f:
        text = f.read()
    problems = []
    for name, table in TABLES.items():
        if a.only and name != a.only:
            continue
        header, rows = table(a.bin, a.check)
        start, end = block_range(text, name)
        if a.check:
            problems += check(name, header, rows, text[start:end])
        else:
            text = text[:start] + markdown(header, rows) + text[end:]
            print(f"{name}: {len(rows)} rows", file=sys.stderr)
    if a.check:
        if problems:
            print("README.md's tables differ from what the commands print "
                  "(regenerate: python3 tools/readme_tables.py):", file=sys.stderr)
            for p in problems:
                print("  " + p, file=sys.stderr)
            sys.exit(1)
        print("README tables agree with the commands")
        return
    with open(README + ".partial", "w") as f:
        f.write(text)
    os.replace(README + ".partial", README)


if __name__ == "__main__":
    main()
