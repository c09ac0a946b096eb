#!/usr/bin/env python3
"""Checks the layout of the library (docs/architecture.md): every source file lives in a stage
folder, no stage includes a later one (core <- io <- prepare <- sphere <- features <- overlay <- morph <-
report <- render), and no file includes itself through a chain of includes. Prints each violation with the
file and line and exits 1 when there is one."""
import pathlib
import re
import sys

STAGES = ["core", "io", "prepare", "sphere", "features", "overlay", "morph", "report", "render"]
RANK = {s: i for i, s in enumerate(STAGES)}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def stage_of_include(name):
    """The stage an include names ("spheremorph/sphere/x.h" or private "sphere/x.h"), or None."""
    parts = name.split("/")
    if parts[0] == "spheremorph" and len(parts) == 3 and parts[1] in RANK:
        return parts[1]
    if len(parts) == 2 and parts[0] in RANK:
        return parts[0]
    return None


def main(root):
    root = pathlib.Path(root)
    problems = []
    for f in sorted((root / "src").glob("*")):
        if f.is_file():
            problems.append(f"{f.relative_to(root)}: a file at the top of src/ (each belongs to a stage folder)")
        elif f.name not in RANK:
            problems.append(f"{f.relative_to(root)}: not a stage folder ({', '.join(STAGES)})")
    for f in sorted((root / "include" / "spheremorph").glob("*")):
        if f.is_dir() and f.name not in RANK:
            problems.append(f"{f.relative_to(root)}: not a stage folder")
    files = {}  # include name -> path, for the cycle search
    for base, prefix in ((root / "src", ""), (root / "include", "")):
        for f in base.rglob("*"):
            if f.suffix in (".h", ".cpp"):
                files[str(f.relative_to(base))] = f
    edges = {}
    for name, f in sorted(files.items()):
        parts = pathlib.Path(name).parts
        own = parts[1] if parts[0] == "spheremorph" and len(parts) == 3 else parts[0]
        if own not in RANK:
            continue  # the umbrella header spheremorph/spheremorph.h may include every stage
        edges[name] = []
        for lineno, line in enumerate(f.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            if target in files:
                edges[name].append((target, lineno))
            s = stage_of_include(target)
            if s is not None and RANK[s] > RANK[own]:
                problems.append(f"{f.relative_to(root)}:{lineno}: the {own} stage includes {target} of the later {s} stage")
    # Include cycles (depth-first search with colours).
    colour = {}

    def visit(n, path):
        colour[n] = 1
        for t, lineno in edges.get(n, []):
            if colour.get(t) == 1:
                problems.append("include cycle: " + " -> ".join(path[path.index(t):] + [t]) if t in path else f"include cycle through {t}")
            elif colour.get(t) is None:
                visit(t, path + [t])
        colour[n] = 2

    for n in sorted(edges):
        if colour.get(n) is None:
            visit(n, [n])
    for p in problems:
        print(p)
    print(f"check_layers: {len(files)} files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent))
