#!/usr/bin/env python3
"""README's "How far to trust it" table, from a validation report.

Reads `report.json` (from `sandhopper validate --out DIR`; default the committed
`validation/report/report.json`) and writes the table between `<!-- BEGIN validation -->` and
`<!-- END validation -->` in README.md: one row per headline error a user needs (every case's
comparison with a measurement; the footpad's peak force and penetration per law, not its
time-series RMS; not the bookkeeping rows), beside the published anchor's error and the
case's tolerance. With --check it rewrites nothing and fails if README differs.

  python3 tools/validation_table.py [--report PATH] [--check]
"""

import argparse
import json
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")
DEFAULT_REPORT = os.path.join(ROOT, "validation", "report", "report.json")

# Headlines left out of the front page (they are in report.md).
SKIP = [
    re.compile(r"calibration_file"),
    re.compile(r"alpha_x\(90|alpha_z\(90"),
]
FOOTPAD_KEEP = re.compile(r"peak_force_n|penetration_90ms_m")


def num(x):
    if x is None:
        return "-"
    a = abs(x)
    if a != 0 and (a < 1e-3 or a >= 1e5):
        return f"{x:.2e}"
    if a >= 100:
        return f"{x:.0f}"
    if a >= 1:
        return f"{x:.2f}"
    return f"{x:.3f}"


def rows(report):
    out = []
    for c in report["cases"]:
        r = c.get("result")
        if r is None:
            out.append(f"| `{c['name']}` | (failed: {c.get('error')}) | | | | | | |")
            continue
        for h in r["headlines"]:
            q = h["quantity"]
            if any(p.search(q) for p in SKIP[:2]):
                continue
            if c["name"] == "footpad" and not FOOTPAD_KEEP.search(q):
                continue
            tol = h.get("tolerance")
            ok = "yes" if tol is None or h["rms"] <= tol else "**no**"
            if tol is None:
                ok = "reported"
            corr = h.get("correlation")
            out.append(
                f"| `{c['name']}` | {q} | {h['unit']} | {num(h['rms'])} | {num(h['bias'])} | "
                f"{num(corr)} | {num(h.get('anchor_rms'))} | {num(tol)} | {ok} |"
            )
    return out


def table(report):
    head = [
        "| case | quantity | unit | RMS error | bias | correlation | anchor's RMS | tolerance | within |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    return "\n".join(head + rows(report))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", default=DEFAULT_REPORT)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    with open(a.report) as f:
        report = json.load(f)
    with open(README) as f:
        text = f.read()
    block = re.compile(r"(<!-- BEGIN validation -->\n)(.*?)(<!-- END validation -->)", re.S)
    if not block.search(text):
        sys.exit("README.md: no <!-- BEGIN validation --> ... <!-- END validation --> block")
    new = block.sub(lambda m: m.group(1) + table(report) + "\n" + m.group(3), text)
    if a.check:
        if new != text:
            sys.exit("README.md's validation table differs from " + a.report +
                     "; run python3 tools/validation_table.py")
        return
    with open(README, "w") as f:
        f.write(new)


if __name__ == "__main__":
    main()
