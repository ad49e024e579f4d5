#!/usr/bin/env python3
"""Find import circles between the files of a crate by reading its `crate::` paths.

Usage: scripts/import-cycles.py CRATE_SRC_DIR [...]   (e.g. compare/src analytic/src)

Every `crate::a::b` path outside a comment, including grouped `use crate::{a, b::{c, d}}`
lines and `super::` paths, is an edge from the file that writes it to the file that defines
the module it names (the longest module prefix that is a file). Prints each strongly
connected component of more than one file and exits 1 when there is any, 0 when none.
"""
import os
import re
import sys


def module_files(src):
    """Map module path tuple -> file path, for every .rs file under src."""
    mods = {}
    for root, _, files in os.walk(src):
        for f in files:
            if not f.endswith(".rs"):
                continue
            full = os.path.join(root, f)
            rel = os.path.relpath(full, src)[:-3].split(os.sep)
            if rel[-1] in ("lib", "main", "mod"):
                rel = rel[:-1]
            mods[tuple(rel)] = full
    return mods


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//")[0] if "\"" not in line else re.sub(r"^\s*//.*", "", line)
                     for line in text.splitlines())


def expand(prefix, body):
    """Expand a `{a, b::{c, d}, e::f}` group into paths."""
    out, depth, cur = [], 0, ""
    for ch in body + ",":
        if ch == "," and depth == 0:
            cur = cur.strip()
            if cur:
                m = re.match(r"^([\w:]*?)(?:::)?\{(.*)\}$", cur, flags=re.S)
                if m:
                    sub = prefix + [p for p in m.group(1).split("::") if p]
                    out += expand(sub, m.group(2))
                else:
                    out.append(prefix + [p for p in cur.split(" as ")[0].split("::") if p])
            cur = ""
            continue
        depth += ch == "{"
        depth -= ch == "}"
        cur += ch
    return out


def paths_in(text, own):
    """Module paths (tuples) that the text refers to, from `crate::` and `super::`."""
    found = []
    for m in re.finditer(r"\bcrate::\{", text):
        start, depth, i = m.end(), 1, m.end()
        while depth:
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        found += expand([], text[start:i - 1])
    for m in re.finditer(r"\bcrate::((?:\w+::)*\w+)", text):
        found.append(m.group(1).split("::"))
    children = set(re.findall(r"^\s*(?:pub(?:\([\w:]+\))?\s+)?mod\s+(\w+)\s*;", text, flags=re.M))
    for m in re.finditer(r"(?<![\w:])(?:self::)?(\w+)::((?:\w+::)*\w+)", text):
        if m.group(1) in children:
            found.append(list(own) + [m.group(1)] + m.group(2).split("::"))
    for m in re.finditer(r"\b((?:super::)+)((?:\w+::)*\w+)", text):
        up = m.group(1).count("super::")
        base = list(own[:-up]) if up <= len(own) else []
        found.append(base + m.group(2).split("::"))
    return found


def cycles(src):
    mods = module_files(src)
    by_file = {f: m for m, f in mods.items()}
    edges = {f: set() for f in by_file}
    for f, own in by_file.items():
        # a mod.rs file's own module is its directory; `super` is relative to the module.
        with open(f) as fh:
            text = strip_comments(fh.read())
        for path in paths_in(text, own):
            for n in range(len(path), 0, -1):
                target = mods.get(tuple(path[:n]))
                if target:
                    break
            else:
                continue
            if target != f and not is_root(by_file[target]):
                edges[f].add(target)
    return sccs(edges), edges


def is_root(mod):
    """The crate root (`lib.rs`) re-exports and declares everything: it is the top, and a
    `mod x;` line (ownership) is not an import, so edges into the root are not counted."""
    return len(mod) == 0


def sccs(edges):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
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
                out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main():
    bad = 0
    for src in sys.argv[1:]:
        comps, edges = cycles(src)
        print(f"{src}: {len(comps)} circle(s)")
        for comp in comps:
            bad += 1
            print(f"  {len(comp)} files: " + " ".join(os.path.relpath(f, src) for f in comp))
            for f in comp:
                back = sorted(os.path.relpath(t, src) for t in edges[f] if t in comp)
                print(f"    {os.path.relpath(f, src)} -> {' '.join(back)}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
