#!/usr/bin/env python3
"""The folders of src/ are layers, lowest first (the order below, which the
top-level CMakeLists.txt also lists). A file may include only the headers of
its own folder and of the folders below it: a public header
include/microga/X.h belongs to the folder that holds X.c, a private header to
the folder it sits in. Prints every include that runs upward; exit 1 if any.
Calls run one way too: no two modules (.c files) call each other's mg
functions, directly or round a longer loop. And the README's source layout
names every folder and module (README at most 250 lines).
usage: layers.py SOURCE_DIR"""
import os, re, sys

LAYERS = ["base", "model", "sim", "search", "io", "run", "cli"]
root = sys.argv[1]
src = os.path.join(root, "src")
inc = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

owner = {}  # module basename -> layer
for layer in LAYERS:
    for f in os.listdir(os.path.join(src, layer)):
        if f.endswith((".c", ".h")):
            owner[os.path.splitext(f)[0]] = layer
strays = [f for f in os.listdir(src) if f.endswith((".c", ".h"))]
unknown = sorted(set(os.listdir(src)) - set(LAYERS) - set(strays))

def layer_of(target, here):
    """the layer a quoted include names, or None for a non-project header"""
    parts = target.split("/")
    if parts[0] == "microga":
        return owner.get(os.path.splitext(parts[-1])[0], "?")
    if parts[0] in LAYERS:
        return parts[0]
    return here if os.path.exists(os.path.join(src, here, target)) else None

bad = [f"src/{f}: a file outside the layer folders" for f in strays]
bad += [f"src/{d}: a folder that is not a layer" for d in unknown]
for pub in os.listdir(os.path.join(root, "include", "microga")):
    if os.path.splitext(pub)[0] not in owner:
        bad.append(f"include/microga/{pub}: no module in src/ owns it")
files = [(layer, os.path.join(src, layer, f)) for layer in LAYERS
         for f in sorted(os.listdir(os.path.join(src, layer))) if f.endswith((".c", ".h"))]
files += [(owner.get(os.path.splitext(f)[0], "?"), os.path.join(root, "include", "microga", f))
          for f in sorted(os.listdir(os.path.join(root, "include", "microga")))]
for layer, path in files:
    for target in inc.findall(open(path, errors="replace").read()):
        to = layer_of(target, layer)
        if to is None:
            continue
        if to == "?" or layer == "?" or LAYERS.index(to) > LAYERS.index(layer):
            bad.append(f"{os.path.relpath(path, root)} ({layer}) includes {target} ({to})")

# module call graph: who defines each non-static mg function, who calls it
define = re.compile(r"^(?!static\b)[A-Za-z_][\w \*]*?\b(mg[A-Za-z0-9_]+)\([^;]*$", re.M)
call = re.compile(r"\b(mg[A-Za-z0-9_]+)\s*\(")
sources = [p for _, p in files if p.endswith(".c")]
text = {p: open(p, errors="replace").read() for p in sources}
definer = {}
for p in sources:
    for name in define.findall(text[p]):
        definer.setdefault(name, p)
edges = {p: sorted({definer[n] for n in call.findall(text[p]) if definer.get(n, p) != p})
         for p in sources}
# strongly connected components (Tarjan): any of more than one module is a loop
index, low, stack, on, loops = {}, {}, [], set(), []
def visit(v):
    index[v] = low[v] = len(index)
    stack.append(v)
    on.add(v)
    for w in edges[v]:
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
            loops.append(sorted(os.path.relpath(c, root) for c in comp))
sys.setrecursionlimit(10000)
for v in sources:
    if v not in index:
        visit(v)
bad += ["modules that call each other: " + ", ".join(c) for c in loops]

# the README's source layout: a line "  <folder>/  modules..." for every
# layer, naming each of its modules (a{b,c} reads as ab, ac), and the README
# at most 250 lines
readme = open(os.path.join(root, "README.md")).read()
if readme.count("\n") > 250:
    bad.append(f"README.md: {readme.count(chr(10))} lines, more than 250")
def expand(line):
    return set(re.findall(r"[A-Za-z0-9_]+", re.sub(
        r"([A-Za-z0-9_]*)\{([^}]*)\}",
        lambda m: " ".join(m.group(1) + part.strip() for part in m.group(2).split(",")), line)))
for layer in LAYERS:
    rows = [l for l in readme.splitlines() if l.startswith(f"  {layer}/ ")]
    if len(rows) != 1:
        bad.append(f"README.md: source layout has {len(rows)} lines for src/{layer}/, not 1")
        continue
    named = expand(rows[0].split("/", 1)[1])
    for f in sorted(os.listdir(os.path.join(src, layer))):
        if f.endswith(".c") and f[:-2] not in named:
            bad.append(f"README.md: source layout does not name src/{layer}/{f}")
for line in bad:
    print(line)
print(f"{len(files)} files checked, {len(bad)} upward includes, call loops or layout gaps" if bad
      else f"{len(files)} files checked, layers hold, calls run one way")
sys.exit(1 if bad else 0)
