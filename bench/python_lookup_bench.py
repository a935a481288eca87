# SPDX-License-Identifier: BSD-3-Clause
"""Batched table look-ups from Python against lookup_bench's batched C++ figure, side by side.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_lookup_bench.py [--bin build/bin] [--count 1000000]
        [--repeats 7] [--r 8] [--rounds 5]

Builds the uncompressed r-8 edge-crossings exact48 table that lookup_bench builds (mapped in
place, opened with verify="structure" as lookup_bench opens it), draws `count` uniform random
tuples, and times Table.lookup (all four result arrays: normal, area, flags, residual, plus the
entry) and Table.lookup_planes (Table::lookupBatch into one (n, 4) array) as the median of
`repeats` calls. Between rounds it runs lookup_bench itself and takes its exact48 uniform
ns_per_batched_lookup, so that every Python figure has a C++ figure measured next to it on this
noisy machine. Prints JSON lines: one per round and measurement, then the ratios.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import isoplane


def median_seconds(repeats, fn):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return sorted(times)[len(times) // 2]


def cpp_batched_ns(bin_dir, r, repeats):
    out = subprocess.run([os.path.join(bin_dir, "lookup_bench"), "--r", str(r), "--repeats", str(repeats)],
                         capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        row = json.loads(line)
        if row.get("bench") == "lookup" and row["tuples"] == "uniform" and row["scheme"] == "exact48":
            return row["ns_per_batched_lookup"]
    raise RuntimeError("lookup_bench printed no exact48 uniform line")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin"))
    parser.add_argument("--count", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--r", type=int, default=8)
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="python-lookup-bench-") as tmp:
        path = os.path.join(tmp, isoplane.standard_table_name(args.r))
        isoplane.generate(path, r=args.r, zstd_level=0, threads=2)
        table = isoplane.Table.open(path, verify="structure")
        tuples = np.random.default_rng(1).integers(0, args.r, size=(args.count, 8), dtype=np.uint8)
        # Warm: map the table pages these tuples touch, and let the allocator settle on reusing
        # the result arrays' pages (the first calls of a process pay their page faults).
        for _ in range(3):
            table.lookup(tuples)
            table.lookup_planes(tuples)
        rows = []
        for round_ in range(args.rounds):
            full_ns = 1e9 * median_seconds(args.repeats, lambda: table.lookup(tuples)) / args.count
            planes_ns = 1e9 * median_seconds(args.repeats, lambda: table.lookup_planes(tuples)) / args.count
            cpp_ns = cpp_batched_ns(args.bin, args.r, args.repeats)
            row = {"bench": "python_lookup", "round": round_, "r": args.r, "scheme": "exact48", "tuples": "uniform",
                   "count": args.count, "python_lookup_ns": round(full_ns, 2), "python_lookup_planes_ns": round(planes_ns, 2),
                   "cpp_batched_ns": cpp_ns, "lookup_over_cpp": round(full_ns / cpp_ns, 3),
                   "lookup_planes_over_cpp": round(planes_ns / cpp_ns, 3)}
            rows.append(row)
            print(json.dumps(row), flush=True)
        def median(key):
            values = sorted(r[key] for r in rows)
            mid = len(values) // 2
            return values[mid] if len(values) % 2 else 0.5 * (values[mid - 1] + values[mid])

        print(json.dumps({"bench": "python_lookup_summary", "rounds": len(rows),
                          "median_lookup_over_cpp": round(median("lookup_over_cpp"), 3),
                          "median_lookup_planes_over_cpp": round(median("lookup_planes_over_cpp"), 3),
                          "max_lookup_over_cpp": max(r["lookup_over_cpp"] for r in rows)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
