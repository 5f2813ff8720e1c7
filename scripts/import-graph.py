"""The library's import graph: prints every circle between files and every arrow that closes a
circle between top-level modules (an arrow from a lower layer to a higher one: the modules have
an order only if they form no circle), and exits 1 if there is any.

    python3 scripts/import-graph.py [src]

A file imports another where it names it in a path (`use crate::a::b::X`, `super::b::X`,
`crate::a::b::f(...)` in code, unit tests left out): each path is resolved to the deepest module
file it reaches, and an item a `mod.rs` re-exports (`pub use b::X`, `pub(crate) use b::X`, through
any number of `mod.rs`) to the file behind it. The binary's `src/cli/` is not part of the library
and is left out. A `mod.rs` is not a node: it declares and re-exports (where it also holds items
its children use, as `datasets/categories/mod.rs`'s helpers, that circle is not seen); nor are
re-exports at the crate root (`crate::Error`) followed.
"""

import re
import sys
from pathlib import Path

PATH = re.compile(r"\b(crate|super)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
GROUP = re.compile(r"\b(crate|super)((?:::[a-z_][a-z0-9_]*)*)::\{([^;]*?)\}", re.S)


def module_file(src, parts):
    """The file of the deepest module that `parts` (module names from the crate root, then
    perhaps an item) reaches; an item re-exported by a `mod.rs` resolves to the file behind it."""
    best, depth = None, 0
    for n in range(1, len(parts) + 1):
        base = src.joinpath(*parts[:n])
        for candidate in (base.with_suffix(".rs"), base / "mod.rs"):
            if candidate.is_file():
                best, depth = candidate, n
    if best is not None and best.name == "mod.rs" and depth < len(parts):
        child = reexports(best).get(parts[depth])
        if child is not None:
            return module_file(src, parts[:depth] + [child] + parts[depth:])
    return best


def reexports(mod_rs):
    """Item name -> child module, for the `pub use child::{...}` lines of a `mod.rs`."""
    found = {}
    text = re.sub(r"//[^\n]*", "", mod_rs.read_text())
    for child, items in re.findall(r"pub(?:\([^)]*\))? use (?:self::)?([a-z_][a-z0-9_]*)::\{?([^;]*?)\}?;", text, re.S):
        for item in re.split(r"[,\s]+", items):
            item = item.split("::")[-1].strip()
            if item:
                found[item] = child
    return found


def module_path(src, file):
    parts = list(file.relative_to(src).with_suffix("").parts)
    if parts[-1] == "mod":
        parts.pop()
    return parts


def imports(src, file):
    text = re.sub(r"//[^\n]*", "", file.read_text())
    # Unit tests may use any layer: only the code above them counts.
    text = text.split("#[cfg(test)]\nmod tests")[0]
    here = module_path(src, file)
    # A file `a/b.rs` is module a::b; `super` is a. In `a/mod.rs` (module a), `super` is the root.
    parent = here[:-1]
    found = set()

    def resolve(root, rest):
        parts = [p for p in rest.split("::") if p]
        base = [] if root == "crate" else list(parent)
        while parts and parts[0] == "super":
            base = base[:-1]
            parts = parts[1:]
        target = module_file(src, base + parts)
        if target is not None and target != file:
            found.add(target)

    for root, rest, inner in GROUP.findall(text):
        for item in re.split(r"[,\s]+", inner):
            item = item.strip("{}")
            if item:
                resolve(root, rest + "::" + item.split("::")[0])
        resolve(root, rest)
    for root, rest in PATH.findall(text):
        resolve(root, rest)
    return found


def top(src, file):
    parts = module_path(src, file)
    return parts[0] if parts else "lib"


def circles(graph):
    """The strongly connected components of more than one node."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def main():
    src = Path(sys.argv[1] if len(sys.argv) > 1 else "src")
    files = [f for f in src.rglob("*.rs") if f.name != "mod.rs" and f.parent.name != "cli"
             and f.name not in ("lib.rs", "main.rs")]
    graph = {f: {t for t in imports(src, f) if t.name != "mod.rs"} for f in files}
    problems = 0
    for component in circles(graph):
        problems += 1
        print("circle:", " <-> ".join(str(f.relative_to(src)) for f in component))
    modules = {}
    for f, targets in graph.items():
        modules.setdefault(top(src, f), set()).update(
            top(src, t) for t in targets if top(src, t) != top(src, f))
    for component in circles(modules):
        for f, targets in sorted(graph.items()):
            for t in sorted(targets):
                a, b = top(src, f), top(src, t)
                if a != b and a in component and b in component:
                    problems += 1
                    print(f"module circle: {f.relative_to(src)} ({a}) -> {t.relative_to(src)} ({b})")
    print(f"{len(files)} files, {sum(len(t) for t in graph.values())} imports, {problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
