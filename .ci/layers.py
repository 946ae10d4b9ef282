#!/usr/bin/env python3
"""Checks the module layering of sphwave.

The library: every `crate::...` path in code (comments, doc comments and string literals
are not code: a doc link may point anywhere) under src/*.rs and src/<module>/**/*.rs is an
edge from the file's top-level module to the module the path names (`crate::ConfigError`
and the other root re-exports of src/lib.rs count as their modules; `super::` paths that
climb out of a module count as well). The script fails, listing the offending edges with
their files and lines, on

- any cycle between modules;
- any edge that goes against LAYERS (a module may use only modules of the layers above
  its own);
- a public module of src/lib.rs missing from LAYERS, or a name in LAYERS that is not one;
- a layer list in src/lib.rs's doc comment that differs from LAYERS.

The command (src/bin/sphwave/): the same edges between its files; the script fails on any
cycle and on any module that uses main.rs.

Usage: python3 .ci/layers.py [--graph] [--self-test]
  --graph      also print every edge
  --self-test  check that the checker fails on a made-up tree with a cycle and an edge
               against the order, and passes once they are removed
"""

import os
import re
import sys
import tempfile

# The library's layers, lowest first: each module may use only modules of earlier layers.
# src/lib.rs's doc comment lists the same layers in the same order (one `//! - ` line each,
# the modules as [`name`] links before the colon); the script checks that they agree.
LAYERS = [
    ["real", "reference"],
    ["dim", "error", "distributed"],
    ["kernel", "particles", "lattice", "physics", "wave"],
    ["neighbours", "integrator", "io", "spectral"],
    ["operators", "probe", "calibration"],
    ["convergence", "solver"],
    ["scene"],
    ["tank"],
]

BIN = os.path.join("bin", "sphwave")

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


def strip(text):
    """The code of a Rust file: comments removed, string and char literals emptied (lines
    kept, so that positions still give line numbers)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and not re.match(r"\w", text[i - 1 : i]):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            end = n if end < 0 else end + 1 + len(hashes)
            out.append('""' + "\n" * text.count("\n", i, end))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\(x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", text[i:])
            if m:
                out.append("' '")
                i += len(m.group(0))
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def group_heads(text, start):
    """The first names of the items of the `{...}` group at text[start] (`crate::{a, b::c}`
    gives a, b) and the position after the group."""
    depth, j, items, cur = 0, start, [], ""
    while j < len(text):
        c = text[j]
        if c == "{":
            depth += 1
            if depth > 1:
                cur += c
        elif c == "}":
            depth -= 1
            if depth == 0:
                items.append(cur)
                break
            cur += c
        elif c == "," and depth == 1:
            items.append(cur)
            cur = ""
        else:
            cur += c
        j += 1
    heads = []
    for it in items:
        m = re.match(r"\s*(" + IDENT + ")", it)
        if m:
            heads.append(m.group(1))
    return heads, j + 1


TOKEN = re.compile(
    r"\bmod\s+(?P<mod>" + IDENT + r")\s*\{"
    r"|(?P<open>\{)|(?P<close>\})"
    r"|(?:\$|\b)crate::(?P<crate>\{|" + IDENT + r")"
    r"|\b(?P<supers>(?:super::)+)(?P<after>\{|" + IDENT + r")"
)


def paths(code, file_path):
    """(line, absolute module path) for every crate-level path in `code`, the code of the file
    whose module path is `file_path` (a list of names, [] for the crate root)."""
    found = []
    inline = []  # (brace depth at which it closes, name)
    depth = 0
    pos = 0
    while True:
        m = TOKEN.search(code, pos)
        if not m:
            break
        pos = m.end()
        line = code.count("\n", 0, m.start()) + 1
        here = file_path + [name for _, name in inline]
        if m.group("mod"):
            depth += 1
            inline.append((depth, m.group("mod")))
        elif m.group("open"):
            depth += 1
        elif m.group("close"):
            if inline and inline[-1][0] == depth:
                inline.pop()
            depth -= 1
        else:
            if m.group("crate") is not None:
                base, head = [], m.group("crate")
            else:
                up = m.group("supers").count("super::")
                if up > len(here):
                    continue
                base, head = here[: len(here) - up], m.group("after")
            if head == "{":
                heads, pos = group_heads(code, m.end() - 1)
            else:
                heads = [head]
            for h in heads:
                if h not in ("self", "super", "crate"):
                    found.append((line, base + [h]))
    return found


def module_of(rel):
    """The module path of a file relative to its source root (`solver/mod.rs` -> [solver])."""
    parts = rel[:-3].split(os.sep)
    if parts[-1] == "mod":
        parts = parts[:-1]
    return parts


def root_reexports(lib_code):
    """Names that lib.rs re-exports, each mapped to the module it comes from."""
    out = {}
    for m in re.finditer(r"\bpub\s+use\s+(" + IDENT + r")::([^;]+);", lib_code):
        mod, rest = m.group(1), m.group(2)
        if rest.strip().startswith("{"):
            names = re.findall(IDENT, rest)
        else:
            names = [re.findall(IDENT, rest)[-1]]
        for name in names:
            out[name] = mod
    return out


def edges_of(files, root, top_of):
    """Edges (from, to) -> [file:line] between top-level modules, for `files` under `root`;
    `top_of(module path of a file)` names the file's node, `top_of(target path)` the target."""
    edges = {}
    for path in files:
        rel = os.path.relpath(path, root)
        me = module_of(rel)
        with open(path, encoding="utf-8") as f:
            code = strip(f.read())
        for line, target in paths(code, me):
            a, b = top_of(me), top_of(target)
            if a is None or b is None or a == b:
                continue
            edges.setdefault((a, b), []).append(f"{os.path.normpath(path)}:{line}")
    return edges


def cycles(nodes, edges):
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    succ = {v: sorted({b for (a, b) in edges if a == v}) for v in nodes}
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in succ.get(v, []):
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

    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def rust_files(top):
    for dirpath, dirnames, filenames in os.walk(top):
        dirnames.sort()
        for f in sorted(filenames):
            if f.endswith(".rs"):
                yield os.path.join(dirpath, f)


def report_cycles(what, nodes, edges, problems):
    for comp in cycles(nodes, edges):
        lines = [f"{what}: cycle between {', '.join(comp)}:"]
        for (a, b), locs in sorted(edges.items()):
            if a in comp and b in comp:
                lines.append(f"  {a} -> {b}: {', '.join(locs)}")
        problems.append("\n".join(lines))


def doc_layers(lib_text):
    """The layer list of lib.rs's doc comment: the names linked before the colon of each
    `//! - ` item (an item may continue on `//!   ` lines)."""
    layers = []
    for line in lib_text.splitlines():
        m = re.match(r"//! - (.*)", line)
        if m:
            head = m.group(1).split(":", 1)[0]
            layers.append(re.findall(r"\[`(" + IDENT + r")`\]", head))
    return layers


def check_lib(src, layers):
    problems = []
    lib = os.path.join(src, "lib.rs")
    with open(lib, encoding="utf-8") as f:
        lib_text = f.read()
    lib_code = strip(lib_text)
    modules = set(re.findall(r"\bpub\s+mod\s+(" + IDENT + r")\s*;", lib_code))
    private = set(re.findall(r"(?<!pub )\bmod\s+(" + IDENT + r")\s*;", lib_code))
    reexports = root_reexports(lib_code)
    layer_of = {}
    for k, layer in enumerate(layers):
        for m in layer:
            if m in layer_of:
                problems.append(f"library: {m} is in two layers of LAYERS")
            layer_of[m] = k
    for m in sorted(modules - set(layer_of)):
        problems.append(f"library: public module {m} is in no layer of LAYERS")
    for m in sorted(set(layer_of) - modules):
        problems.append(f"library: {m} in LAYERS is not a public module of src/lib.rs")
    if doc_layers(lib_text) != layers:
        problems.append(
            "library: the layer list of src/lib.rs's doc comment differs from LAYERS in "
            ".ci/layers.py:\n  lib.rs:    "
            + " | ".join(", ".join(x) for x in doc_layers(lib_text))
            + "\n  LAYERS:    "
            + " | ".join(", ".join(x) for x in layers)
        )

    known = modules | private

    def top_of(path):
        if not path:
            return None
        head = path[0]
        head = reexports.get(head, head)
        return head if head in known else None

    files = [
        p
        for p in rust_files(src)
        if os.path.relpath(p, src) != "lib.rs"
        and not os.path.relpath(p, src).startswith("bin" + os.sep)
    ]
    edges = edges_of(files, src, top_of)
    report_cycles("library", known, edges, problems)
    for (a, b), locs in sorted(edges.items()):
        if a in layer_of and b in layer_of and layer_of[b] >= layer_of[a]:
            problems.append(
                f"library: {a} (layer {layer_of[a] + 1}) uses {b} (layer {layer_of[b] + 1}), "
                f"not a layer above it: {', '.join(locs)}"
            )
    return problems, edges


def check_bin(bin_dir):
    problems = []
    files = list(rust_files(bin_dir))
    nodes = {module_of(os.path.relpath(p, bin_dir))[0] for p in files}

    def top_of(path):
        return path[0] if path and path[0] in nodes else None

    edges = edges_of(files, bin_dir, top_of)
    # Paths into main.rs are crate-root names: anything not a module of the command.
    for p in files:
        me = module_of(os.path.relpath(p, bin_dir))
        if me == ["main"]:
            continue
        with open(p, encoding="utf-8") as f:
            code = strip(f.read())
        for line, target in paths(code, me):
            if len(target) == 1 and target[0] not in nodes:
                edges.setdefault((me[0], "main"), []).append(f"{os.path.normpath(p)}:{line}")
    for (a, b), locs in sorted(edges.items()):
        if b == "main":
            problems.append(f"command: {a} uses main.rs: {', '.join(locs)}")
    report_cycles("command", nodes, edges, problems)
    return problems, edges


def run(root, layers, graph=False):
    src = os.path.join(root, "src")
    problems, lib_edges = check_lib(src, layers)
    bin_edges = {}
    bin_dir = os.path.join(src, BIN)
    if os.path.isdir(bin_dir):
        more, bin_edges = check_bin(bin_dir)
        problems += more
    if graph:
        for what, edges in (("library", lib_edges), ("command", bin_edges)):
            for a, b in sorted(edges):
                print(f"{what}: {a} -> {b}")
    return problems


def self_test():
    """The checker must fail on a cycle and on an edge against the order, and pass without."""
    files = {
        "lib.rs": "//! - [`low`]: the bottom\n//! - [`high`]: the top\npub mod low;\npub mod high;\n",
        "low.rs": "/// [`crate::high::B`] is only a doc link.\npub struct A;\n",
        "high/mod.rs": "mod inner;\nuse crate::{low::A, low};\npub struct B;\n",
        "high/inner.rs": "use super::super::low::A;\nconst S: &str = \"crate::high\";\n",
        "bin/sphwave/main.rs": "mod a;\nmod b;\npub struct Cli;\nfn main() {}\n",
        "bin/sphwave/a.rs": "use crate::b::X;\n",
        "bin/sphwave/b.rs": "pub struct X;\n",
    }
    bad = {
        "low.rs": "use crate::high::B;\npub struct A;\n",
        "bin/sphwave/b.rs": "use crate::a;\nuse crate::Cli;\npub struct X;\n",
    }
    layers = [["low"], ["high"]]
    with tempfile.TemporaryDirectory() as d:
        for name, text in files.items():
            p = os.path.join(d, "src", name)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        good = run(d, layers)
        if good:
            print("self-test: the clean tree fails:\n" + "\n".join(good))
            return 1
        for name, text in bad.items():
            with open(os.path.join(d, "src", name), "w", encoding="utf-8") as f:
                f.write(text)
        found = run(d, layers)
        want = [
            "library: cycle between high, low",
            "library: low (layer 1) uses high (layer 2)",
            "command: cycle between a, b",
            "command: b uses main.rs",
        ]
        missing = [w for w in want if not any(p.startswith(w) for p in found)]
        if missing:
            print("self-test: not reported:\n  " + "\n  ".join(missing))
            print("reported:\n" + "\n".join(found))
            return 1
    print("layers self-test: ok")
    return 0


def main():
    args = sys.argv[1:]
    if "--self-test" in args:
        return self_test()
    os.chdir(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    problems = run(".", LAYERS, graph="--graph" in args)
    if problems:
        print("\n".join(problems))
        print(f"layers: {len(problems)} problem(s)")
        return 1
    print("layers: no cycles, every library edge goes up the layers of src/lib.rs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
