#!/usr/bin/env python3
# tier: smoke
"""The layers of src/deltaplus (docs/architecture.md): each folder includes only the folders
below it, so the physics never sees the driver, the case reader, the files or the integrator.
Fails naming the file, the line and the include that crosses a layer; also fails on a folder
the table does not know (a new folder must take its place in the layers first).
"""
import argparse
import os
import re
import sys

BELOW = {}
# Bottom to top; each entry: the folders it may include besides itself.
LAYERS = [
    ("core", []),
    ("geometry", ["core"]),
    ("neighbors", ["core", "geometry"]),
    ("model", ["core", "geometry", "neighbors"]),
    ("fluid", ["core", "geometry", "neighbors", "model"]),
    ("boundary", ["core", "geometry", "neighbors", "model", "fluid"]),
    ("bodies", ["core", "geometry", "neighbors", "model", "fluid"]),
    ("refinement", ["core", "geometry", "neighbors", "model", "fluid", "boundary", "bodies"]),
    ("time", ["core", "geometry", "neighbors", "model", "fluid", "boundary", "bodies", "refinement"]),
    ("io", ["core", "geometry", "neighbors", "model"]),
    ("case", ["core", "geometry", "neighbors", "model", "fluid", "boundary", "bodies", "refinement", "io"]),
    ("sim", ["core", "geometry", "neighbors", "model", "fluid", "boundary", "bodies", "refinement", "time", "io", "case"]),
]
for name, below in LAYERS:
    BELOW[name] = set(below) | {name}

INCLUDE = re.compile(r'^\s*#\s*include\s+"deltaplus/([A-Za-z_]+)/')


def check(source_dir):
    root = os.path.join(source_dir, "src", "deltaplus")
    problems = []
    for folder in sorted(os.listdir(root)):
        path = os.path.join(root, folder)
        if not os.path.isdir(path):
            continue
        if folder not in BELOW:
            problems.append(f"src/deltaplus/{folder}/: a folder the layers do not place (tests/scripts/test_layers.py)")
            continue
        for name in sorted(os.listdir(path)):
            if not name.endswith((".hpp", ".cpp")):
                continue
            with open(os.path.join(path, name), encoding="utf-8") as f:
                for k, line in enumerate(f, start=1):
                    m = INCLUDE.match(line)
                    if m and m.group(1) not in BELOW[folder]:
                        problems.append(f"src/deltaplus/{folder}/{name}:{k}: {folder}/ includes {m.group(1)}/ "
                                        f"({line.strip()}); {folder}/ may include {', '.join(sorted(BELOW[folder]))}")
    return problems


def self_test():
    # The table is a partial order: nothing includes a folder that may include it back.
    for a, below in BELOW.items():
        for b in below - {a}:
            assert a not in BELOW[b], f"{a} and {b} may include each other"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source-dir", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    ap.add_argument("--deltaplus", help="ignored")
    args = ap.parse_args()
    self_test()
    problems = check(args.source_dir)
    for p in problems:
        print(p)
    print(f"{0 if problems else 1} passed, {1 if problems else 0} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
