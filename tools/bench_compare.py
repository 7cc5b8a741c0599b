#!/usr/bin/env python3
"""Compare Google Benchmark JSON output with a stored baseline (docs/design.md §6).

    tools/bench_compare.py BASELINE.json CURRENT.json [--time] [--time-tolerance 0.10]
                           [--counters ipm_iters,factorizations,refine_steps]

Flags every benchmark whose machine-independent counters (default: ipm_iters,
factorizations, refine_steps, scp_iters, backtracks) increased against the baseline,
and, with --time, whose real_time grew by more than the tolerance (only meaningful on
the same machine). Benchmarks missing on either side are listed. Aggregates
(mean/median/stddev of repetitions) are compared by their run_name + aggregate name.
Exit status: 0 no regression, 1 regressions found, 2 usage or input error.
"""
import argparse
import json
import sys

DEFAULT_COUNTERS = ["ipm_iters", "factorizations", "refine_steps", "scp_iters", "backtracks"]
TIME_SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def fail(msg):
    print(f"bench_compare: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"cannot read {path}: {e}")
    if "benchmarks" not in data:
        fail(f"{path}: no 'benchmarks' array (not Google Benchmark JSON?)")
    return {b["name"]: b for b in data["benchmarks"]}


def seconds(b):
    return b["real_time"] * TIME_SCALE.get(b.get("time_unit", "ns"), 1e-9)


def compare(base, cur, counters, use_time, time_tol):
    problems, notes = [], []
    for name in sorted(set(base) | set(cur)):
        if name not in cur:
            notes.append(f"missing in current: {name}")
            continue
        if name not in base:
            notes.append(f"new benchmark (no baseline): {name}")
            continue
        b, c = base[name], cur[name]
        if c.get("error_occurred"):
            problems.append(f"{name}: error in current run: {c.get('error_message', '')}")
            continue
        for k in counters:
            if k in b and k in c and c[k] > b[k]:
                problems.append(f"{name}: {k} increased {b[k]:g} -> {c[k]:g}")
            elif k in b and k not in c:
                notes.append(f"{name}: counter {k} missing in current")
        if use_time:
            tb, tc = seconds(b), seconds(c)
            if tb > 0 and tc > tb * (1 + time_tol):
                problems.append(f"{name}: real_time {tb:.4g} s -> {tc:.4g} s (+{100 * (tc / tb - 1):.1f}%)")
    return problems, notes


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("baseline")
    ap.add_argument("current")
    ap.add_argument("--time", action="store_true", help="also compare real_time (same machine only)")
    ap.add_argument("--time-tolerance", type=float, default=0.10, help="allowed relative time increase")
    ap.add_argument("--counters", default=",".join(DEFAULT_COUNTERS), help="comma-separated counter names")
    args = ap.parse_args()
    counters = [c for c in args.counters.split(",") if c]
    base, cur = load(args.baseline), load(args.current)
    problems, notes = compare(base, cur, counters, args.time, args.time_tolerance)
    for n in notes:
        print(f"note: {n}")
    for p in problems:
        print(f"REGRESSION: {p}")
    print(f"bench_compare: {len(set(base) & set(cur))} benchmarks compared, {len(problems)} regression(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
