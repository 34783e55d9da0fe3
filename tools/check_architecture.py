#!/usr/bin/env python3
"""The mechanical claims of ARCHITECTURE.md, checked against the code (stdlib only).

Checks, each printing `ok: ...` or one `violation: ...` line per offence:

1. File length: no `.rs` file under `crates/*/src` has more lines than the limit stated in
   ARCHITECTURE.md (the sentence "no source file ... above N lines"), except the files listed
   there under "Longer files" with a reason. A listed file that is within the limit, or does
   not exist, is reported too, so the list stays true.
2. Import circles: within each crate, a graph of files (every `.rs` file under `src/`, also
   one that a macro declares as a module), one edge from a file to every file of its crate
   that it names by path (`use crate::a::b`, `super::x`, `self::x`, a child module
   `x::f` after `mod x;`, in `use` lines and in expressions alike; test code, i.e. items under
   `#[cfg(test)]`, is left out). A cycle in that graph is a violation, printed with the line
   that makes each edge, unless ARCHITECTURE.md lists its files under "Circles that remain"
   (a listed circle that is gone is reported, so the list stays true). A `pub use` of a
   module's own submodules (a facade for its callers) is no edge.
3. The layer picture and table: the crates each crate depends on (its `Cargo.toml`) are those
   the picture's `->` row and the table's "depends on" column name, no more, no fewer.
   (`tools/check_layers.sh` checks the resolved graph with `cargo tree`; this checks the text.)
4. Named files: every path in backquotes in ARCHITECTURE.md (`name.rs`, `dir/`, `tools/x.py`,
   ...) exists, in the crate of the section that names it or in the repository.

Usage: python3 tools/check_architecture.py [--root DIR]. Exits 1 on any violation.
"""

import argparse
import os
import re
import sys
from collections import defaultdict

OURS = ["rft", "scene", "paper", "sim", "sweep", "plot", "fit", "optimize", "viz", "cli", "py"]
PACKAGE_DIR = {"sandhopper": "cli"}  # package name -> crates/<dir>, when not sandhopper-<dir>

violations = []


def violation(msg):
    violations.append(msg)
    print("violation: " + msg)


def ok(msg):
    print("ok: " + msg)


# ----------------------------------------------------------------------------------------------
# A small Rust lexer: code with comments and string/char literals blanked (newlines kept, so
# line numbers survive).


def strip_rust(src):
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            i = j
            continue
        if src.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
            continue
        m = re.match(r'b?r(#*)"', src[i:i + 40])
        if m and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")):
            end = '"' + m.group(1)
            j = src.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append('""' + re.sub(r"[^\n]", " ", src[i + 2:j]))
            i = j
            continue
        if c == '"':
            j = i + 1
            while j < n and src[j] != '"':
                j += 2 if src[j] == "\\" else 1
            j += 1
            out.append('""' + re.sub(r"[^\n]", " ", src[i + 2:j]))
            i = j
            continue
        if c == "'":
            m = re.match(r"'(\\(x..|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", src[i:i + 12])
            if m:
                out.append("' '")
                out.append(" " * (m.end() - 3))
                i += m.end()
                continue
        out.append(c)
        i += 1
    return "".join(out)


def drop_test_items(code):
    """Blank every item under `#[cfg(test)]` (a `mod tests { ... }`, a `use`, a `mod x;`).
    Returns the code and the names of test-only file modules (`#[cfg(test)] mod x;`)."""
    test_mods = set()
    out = list(code)
    for m in re.finditer(r"#\s*\[\s*cfg\s*\(\s*test\s*\)\s*\]", code):
        j = m.end()
        # the item: up to its `;` or the end of its `{ ... }`
        k = j
        while k < len(code) and code[k] not in "{;":
            k += 1
        head = code[j:k]
        mm = re.search(r"\bmod\s+(\w+)\s*$", head)
        if k < len(code) and code[k] == ";":
            if mm:
                test_mods.add(mm.group(1))
            end = k + 1
        else:
            depth, end = 0, k
            while end < len(code):
                if code[end] == "{":
                    depth += 1
                elif code[end] == "}":
                    depth -= 1
                    if depth == 0:
                        end += 1
                        break
                end += 1
        for p in range(m.start(), min(end, len(code))):
            if out[p] != "\n":
                out[p] = " "
    return "".join(out), test_mods


# ----------------------------------------------------------------------------------------------
# Module tree of one crate: module path (tuple) -> file.


def crate_roots(src_dir):
    roots = []
    for name in ("lib.rs", "main.rs"):
        if os.path.exists(os.path.join(src_dir, name)):
            roots.append(os.path.join(src_dir, name))
    bin_dir = os.path.join(src_dir, "bin")
    if os.path.isdir(bin_dir):
        roots += sorted(os.path.join(bin_dir, f) for f in os.listdir(bin_dir) if f.endswith(".rs"))
    return roots


def child_dir(path):
    base = os.path.basename(path)
    d = os.path.dirname(path)
    if base in ("lib.rs", "main.rs", "mod.rs"):
        return d
    return os.path.join(d, base[:-3])


class Crate:
    def __init__(self, src_dir):
        self.src_dir = src_dir
        self.modules = {}  # module path -> file
        self.code = {}  # file -> stripped code without test items
        self.file_mod = {}  # file -> module path
        self.test_files = set()
        for root in crate_roots(src_dir):
            self.walk(root, ())
        # Every file of the crate is a node, also one that no `mod x;` line declares (a module
        # a macro declares, `$(pub mod $file;)*`): its module path is its place in the tree.
        for dirpath, _, files in os.walk(src_dir):
            for f in sorted(files):
                path = os.path.join(dirpath, f)
                if not f.endswith(".rs") or path in self.code or path in self.test_files:
                    continue
                parts = os.path.relpath(path, src_dir)[:-3].split(os.sep)
                if parts[0] == "bin" or parts[-1] in ("lib", "main"):
                    continue
                if parts[-1] == "mod":
                    parts = parts[:-1]
                modpath = tuple(parts)
                if modpath in self.modules or self.under_test(path):
                    continue
                self.walk(path, modpath)

    def walk(self, path, modpath):
        if path in self.code:
            return
        with open(path, encoding="utf-8") as f:
            src = f.read()
        code, test_mods = drop_test_items(strip_rust(src))
        self.code[path] = code
        self.file_mod[path] = modpath
        self.modules[modpath] = path
        for m in re.finditer(r"^\s*(?:pub(?:\s*\([^)]*\))?\s+)?mod\s+(\w+)\s*;", code, re.M):
            name = m.group(1)
            d = child_dir(path)
            for cand in (os.path.join(d, name + ".rs"), os.path.join(d, name, "mod.rs")):
                if os.path.exists(cand):
                    self.walk(cand, modpath + (name,))
                    break
        for name in test_mods:
            d = child_dir(path)
            for cand in (os.path.join(d, name + ".rs"), os.path.join(d, name, "mod.rs")):
                if os.path.exists(cand):
                    self.test_files.add(cand)

    def under_test(self, path):
        """Whether a file lies in the folder of a test-only module (`#[cfg(test)] mod tests;`)."""
        return any(path.startswith(child_dir(t) + os.sep) for t in self.test_files)

    def resolve(self, base, rest):
        """The file a path names: the longest file module among `base`, `base::rest[0]`, ..."""
        best = self.modules.get(tuple(base))
        for k in range(1, len(rest) + 1):
            best = self.modules.get(tuple(base) + tuple(rest[:k]), best)
        return best


def expand_use_tree(text):
    """`a::{b, c::{d, e}}` -> ["a::b", "a::c::d", "a::c::e"]."""
    text = re.sub(r"\s+", "", text)

    def split_top(s):
        parts, depth, cur = [], 0, ""
        for ch in s:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
            else:
                cur += ch
        if cur:
            parts.append(cur)
        return parts

    def rec(s):
        i = s.find("{")
        if i < 0:
            return [s]
        prefix = s[:i]
        inner = s[i + 1:s.rfind("}")]
        res = []
        for part in split_top(inner):
            for tail in rec(part):
                res.append(prefix + tail)
        return res

    return [p for p in rec(text) if p]


def references(code):
    """(line, path, reexport) for every path in `use` items and in expressions; `reexport` for
    the paths of a `pub use`."""
    refs = []
    for m in re.finditer(r"(\bpub(?:\s*\([^)]*\))?\s+)?\buse\s+([^;]*);", code):
        line = code.count("\n", 0, m.start()) + 1
        for p in expand_use_tree(m.group(2)):
            refs.append((line, p, bool(m.group(1))))
    no_use = re.sub(r"\buse\s+[^;]*;", lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)
    for m in re.finditer(r"(?<![\w$:])((?:\w+\s*::\s*)+\w+)", no_use):
        line = no_use.count("\n", 0, m.start()) + 1
        refs.append((line, re.sub(r"\s+", "", m.group(1)), False))
    return refs


def crate_graph(crate):
    edges = defaultdict(dict)  # file -> {file: line}
    for path, code in crate.code.items():
        if path in crate.test_files:
            continue
        here = crate.file_mod[path]
        children = {mp[-1] for mp in crate.modules if len(mp) == len(here) + 1 and mp[:-1] == here}
        for line, p, reexport in references(code):
            segs = [s for s in p.split("::") if s]
            segs = [s.split(" as ")[0] for s in segs]
            if not segs or segs[0] == "$crate":
                continue
            base = None
            if segs[0] == "crate":
                base, rest = (), segs[1:]
            elif segs[0] in ("self", "super"):
                base = here
                rest = segs
                while rest and rest[0] in ("self", "super"):
                    if rest[0] == "super":
                        base = base[:-1]
                    rest = rest[1:]
            elif segs[0] in children:
                base, rest = here, segs
            if base is None:
                continue
            target = crate.resolve(base, rest)
            if reexport and target and crate.file_mod.get(target, ())[:len(here)] == here:
                # a facade: a module re-exporting its own submodules' items for its callers
                # (`pub use load::{load, parse}` in `scene/mod.rs`) uses nothing of them
                continue
            if target and target != path and target not in crate.test_files:
                edges[path].setdefault(target, line)
    return edges


def find_cycles(edges):
    """Strongly connected components with more than one file (Tarjan), and one cycle in each."""
    index, low, stack, on, comps = {}, {}, [], set(), []
    counter = [0]
    nodes = set(edges) | {t for e in edges.values() for t in e}

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, {})):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            strong(v)
    cycles = []
    for comp in comps:
        members = set(comp)
        start = comp[0]
        # breadth-first back to start inside the component
        prev, frontier, found = {start: None}, [start], None
        while frontier and not found:
            nxt = []
            for v in frontier:
                for w in sorted(edges.get(v, {})):
                    if w not in members:
                        continue
                    if w == start:
                        found = v
                        break
                    if w not in prev:
                        prev[w] = v
                        nxt.append(w)
                if found:
                    break
            frontier = nxt
        path = [found]
        while prev[path[-1]] is not None:
            path.append(prev[path[-1]])
        path.reverse()
        cycles.append((comp, path + [start]))
    return cycles


# ----------------------------------------------------------------------------------------------


def rel(root, p):
    return os.path.relpath(p, root)


def bullets_after(arch, header):
    """The bullet items right after the line containing `header`, each as one string: the
    bullets at the first one's indent, with their deeper-indented continuation lines."""
    lines = arch.splitlines()
    for i, line in enumerate(lines):
        if header in line:
            break
    else:
        return []
    items, indent = [], None
    for line in lines[i + 1:]:
        m = re.match(r"(\s*)\* ", line)
        if m and (indent is None or len(m.group(1)) == indent):
            indent = len(m.group(1))
            items.append(line)
        elif indent is not None and line.strip() and len(line) - len(line.lstrip()) > indent and items:
            items[-1] += "\n" + line
        else:
            break
    return items


def check_lengths(root, arch):
    m = re.search(r"no source file under `crates/\*/src` is above (\d+) lines", arch, re.I)
    if not m:
        violation("ARCHITECTURE.md states no line limit ('no source file under `crates/*/src` is above N lines')")
        return
    limit = int(m.group(1))
    listed = {}
    for item in bullets_after(arch, "Longer files:"):
        mm = re.match(r"\s*\*\s*`([^`]+\.rs)`", item)
        if mm:
            listed[mm.group(1)] = True
    found = False
    over = {}
    for d in sorted(os.listdir(os.path.join(root, "crates"))):
        src = os.path.join(root, "crates", d, "src")
        for dirpath, _, files in os.walk(src):
            for f in sorted(files):
                if f.endswith(".rs"):
                    p = os.path.join(dirpath, f)
                    with open(p, encoding="utf-8") as fh:
                        over[rel(root, p)] = sum(1 for _ in fh)
    for p, n in sorted(over.items()):
        if n > limit and p not in listed:
            violation(f"{p} has {n} lines, above the {limit} of ARCHITECTURE.md, and is not listed under 'Longer files'")
            found = True
    for p in sorted(listed):
        if p not in over:
            violation(f"{p} is listed under 'Longer files' in ARCHITECTURE.md but does not exist")
            found = True
        elif over[p] <= limit:
            violation(f"{p} is listed under 'Longer files' but has {over[p]} lines, within the {limit}: drop it from the list")
            found = True
    if not found:
        ok(f"no source file under crates/*/src above {limit} lines but the {len(listed)} listed")


def listed_circles(arch):
    """The circles ARCHITECTURE.md lists under "Circles that remain": one set of files each."""
    items = bullets_after(arch, "Circles that remain")
    return [set(re.findall(r"`(crates/[\w/]+\.rs)`", it)) for it in items if "`crates/" in it]


def check_cycles(root, arch):
    any_cycle = False
    nfiles = 0
    listed = listed_circles(arch)
    seen = [False] * len(listed)
    accepted = 0
    for d in sorted(os.listdir(os.path.join(root, "crates"))):
        src = os.path.join(root, "crates", d, "src")
        if not os.path.isdir(src):
            continue
        crate = Crate(src)
        nfiles += len(crate.code)
        edges = crate_graph(crate)
        for comp, cyc in find_cycles(edges):
            names = {rel(root, c) for c in comp}
            known = [i for i, s in enumerate(listed) if names <= s]
            if known:
                for i in known:
                    seen[i] = True
                accepted += 1
                print("listed: import circle " + ", ".join(sorted(names)))
                continue
            any_cycle = True
            steps = []
            for a, b in zip(cyc, cyc[1:]):
                steps.append(f"{rel(root, a)}:{edges[a][b]} -> {rel(root, b)}")
            extra = f" (a knot of {len(comp)} files: {', '.join(rel(root, c) for c in comp)})" if len(comp) > len(cyc) - 1 else ""
            violation("import circle: " + "; ".join(steps) + extra)
    for i, s in enumerate(listed):
        if not seen[i]:
            any_cycle = True
            violation("ARCHITECTURE.md lists the circle " + ", ".join(sorted(s)) + " under 'Circles that remain', but it is gone: drop it from the list")
    if not any_cycle:
        ok(f"no import circle between the files of a crate ({nfiles} files, test code left out) but the {accepted} listed")


def cargo_deps(root, d):
    """sandhopper-* crates in [dependencies] (and, with dev, [dev-dependencies]) of crates/<d>."""
    path = os.path.join(root, "tests" if d == "tests" else os.path.join("crates", d), "Cargo.toml")
    deps, dev, section = set(), set(), None
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if s.startswith("["):
                section = s
                continue
            m = re.match(r"(sandhopper(?:-[a-z]+)?)\s*[.=]", s)
            if m:
                name = m.group(1)
                short = PACKAGE_DIR.get(name, name[len("sandhopper-"):] if name != "sandhopper" else "cli")
                if section == "[dependencies]":
                    deps.add(short)
                elif section == "[dev-dependencies]":
                    dev.add(short)
    return deps, dev


def names_in(text):
    return {w for w in re.findall(r"[a-z]+", text) if w in OURS}


def check_layers_text(root, arch):
    found = False
    pic = re.search(r"```\n(.*?)```", arch, re.S)
    rows = 0
    if pic:
        for line in pic.group(1).splitlines():
            m = re.match(r"\s*(\w+)\s.*->\s*(.*)$", line)
            if not m or m.group(1) not in OURS:
                continue
            rows += 1
            d, claimed = m.group(1), names_in(m.group(2))
            actual, _ = cargo_deps(root, d)
            if claimed != actual:
                violation(f"ARCHITECTURE.md's picture: {d} -> {', '.join(sorted(claimed)) or 'nothing'}, but crates/{d}/Cargo.toml has {', '.join(sorted(actual)) or 'nothing'}")
                found = True
    table = re.findall(r"^\| `(crates/\w+|tests/)` \| `[^`]+` \| ([^|]*) \|", arch, re.M)
    above = []
    for cell_path, cell in table:
        d = "tests" if cell_path == "tests/" else cell_path.split("/")[1]
        deps, dev = cargo_deps(root, d)
        if "all of the above" in cell:
            claimed = set(above)
        else:
            claimed = names_in(cell)
        actual = deps | dev if d == "tests" else deps
        if claimed != actual:
            violation(f"ARCHITECTURE.md's table: {cell_path} depends on {', '.join(sorted(claimed)) or 'none of ours'}, but its Cargo.toml has {', '.join(sorted(actual)) or 'none of ours'}")
            found = True
        if d != "tests":
            above.append(d)
    if not found:
        ok(f"the layer picture ({rows} rows) and table ({len(table)} rows) name each crate's dependencies of ours as its Cargo.toml does")


def check_named_files(root, arch):
    all_paths = set()
    for dirpath, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith(".") and x not in ("target", "node_modules")]
        r = rel(root, dirpath)
        if r != ".":
            all_paths.add(r + "/")
        for f in files:
            all_paths.add(os.path.normpath(os.path.join(r, f)))
    crate = None
    missing = []
    count = 0
    for line in arch.splitlines():
        h = re.match(r"#+ .*\(`sandhopper-(\w+)`\)", line)
        if h:
            crate = h.group(1)
        elif line.startswith("#"):
            crate = None
        for m in re.finditer(r"`([\w./-]+(?:\.(?:rs|py|sh|md|toml)|/))`", line):
            name = m.group(1)
            if name.startswith(".") or "*" in name:
                continue
            count += 1
            scope = f"crates/{crate}/src/" if crate else ""
            hit = any(p.startswith(scope) and (p == scope + name or p.endswith("/" + name))
                      for p in all_paths) if scope else False
            hit = hit or name in all_paths or any(p.endswith("/" + name) for p in all_paths)
            if not hit:
                missing.append(f"`{name}`" + (f" (section of crates/{crate})" if crate else ""))
    for m in missing:
        violation(f"ARCHITECTURE.md names {m}, which is no file of the repository")
    if not missing:
        ok(f"the {count} files and folders ARCHITECTURE.md names exist")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    args = ap.parse_args()
    root = os.path.abspath(args.root)
    with open(os.path.join(root, "ARCHITECTURE.md"), encoding="utf-8") as f:
        arch = f.read()
    check_lengths(root, arch)
    check_cycles(root, arch)
    check_layers_text(root, arch)
    check_named_files(root, arch)
    if violations:
        print(f"{len(violations)} violation(s) of ARCHITECTURE.md")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
