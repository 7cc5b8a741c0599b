#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets from tests/data (run here to regenerate).
Each seed is a file of tests/data (good and bad) with the target's selector byte in front
(see the fuzz_*.cpp headers): corpus/mesh/ OBJ, OFF, PLY; corpus/side_files/ cone, per-face
bound and metric files; corpus/cbf/ CBF problems. Inputs the fuzzers found that once
crashed are kept in corpus/*/found-* and never overwritten by this script."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")


def files(*subdirs):
    for sub in subdirs:
        d = os.path.join(DATA, sub)
        for name in sorted(os.listdir(d)):
            p = os.path.join(d, name)
            if os.path.isfile(p):
                yield sub, name, p


def put(target, name, selector, payload):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    prefix = b"" if selector is None else bytes([selector])
    with open(os.path.join(d, name), "wb") as f:
        f.write(prefix + payload)


def main():
    ext_selector = {".obj": 0, ".off": 1, ".ply": 2}
    for sub, name, p in files(".", "bad"):
        data = open(p, "rb").read()
        ext = os.path.splitext(name)[1].lower()
        tag = ("bad-" if sub == "bad" else "") + name
        if ext in ext_selector and len(data) <= 65536:
            put("mesh", tag, ext_selector[ext], data)
        elif name.startswith(("cones_", "bounds_", "metric_")) or name.endswith("_Th_hat"):
            kind = 1 if name.startswith("bounds_") else 2 if name.startswith("metric_") else 0
            put("side_files", tag, kind, data)
        elif ext == ".cbf":
            put("cbf", tag, None, data)
    for _sub, name, p in files("cbf"):
        if name.endswith(".cbf") and os.path.getsize(p) <= 65536:
            put("cbf", name, None, open(p, "rb").read())
    # valid side files for the fuzzers' fixed 5x5 grid disk (25 vertices, 32 faces)
    put("side_files", "cones-sparse", 0, b"# interior cones summing to 0\n6 5.5\n18 7.0663706143591725\n")
    put("side_files", "cones-sparse-opts", 0 | 16 | 32 | 64, b"7 0.5\n19 -0.5\n")
    put("side_files", "bounds-ok", 1, b"# face max_sigma min_sigma max_k\n0 2 - -\n31 - 0.5 3\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
