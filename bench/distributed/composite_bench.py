#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Render and compositing times of isorender-mpi builds side by side (docs/design/distributed.md).

    bench/distributed/composite_bench.py --variant LABEL=EXE [--variant ...] [--case NP:INPUT[:FLAGS]] ...
                                         [--rounds N] [--tables DIR]

Each round runs every case once with every variant in turn, so that the noise of a shared machine
falls on all of them alike; each run is one `mpirun --oversubscribe -np NP EXE INPUT --threads 1
--stats -o OUT.png FLAGS` (FLAGS: isorender-mpi options separated by spaces, after the first
':--', e.g. '4:builtin:sphere:1024:--view-dir 0,0,-1'). Prints one JSON line per run and at
the end one "composite_bench_summary" line per variant and case: medians over the rounds of
render_s_max, composite_s_max, their ratio, each compositing part's slowest process, bytes sent
(all processes, and the most any one process sent) and the root's write_s, with the 1-minute load
average before the rounds and after them. A build whose root also resolved and converted the whole
image after compositing (the direct-send build) reports its resolve_s; composite_plus_resolve_s
adds it, so that builds that resolve in the compositing compare like with like. Every run's PNG
must equal the first variant's (cmp), or the bench stops.

Example (what docs/design/distributed.md reports):
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 bench/distributed/composite_bench.py \\
        --variant old=/tmp/old/isorender-mpi --variant new=build/bin/isorender-mpi \\
        --case '4:builtin:sphere:1024:--view-dir 0,0,-1' --case 4:builtin:sphere:1024 --rounds 5
"""

import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PARTS = ["bucket_s", "classify_s", "replay_s", "exchange_s", "resolve_s", "convert_s", "gather_s"]


def parse_variant(text):
    label, _, exe = text.partition("=")
    if not label or not exe:
        raise SystemExit(f"composite_bench.py: --variant expects LABEL=EXE, got '{text}'")
    return label, exe


def parse_case(text):
    np_text, _, rest = text.partition(":")
    # INPUT may hold colons (builtin:sphere:1024); flags start at the first ':--'.
    cut = rest.find(":--")
    spec, flags = (rest, "") if cut < 0 else (rest[:cut], rest[cut + 1:])
    if not np_text.isdigit() or not spec:
        raise SystemExit(f"composite_bench.py: --case expects NP:INPUT[:FLAGS], got '{text}'")
    return int(np_text), spec, flags.split()


def load_average():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def run_once(exe, processes, spec, flags, tables, png):
    command = ["mpirun", "--oversubscribe", "-np", str(processes), exe, spec, "--threads", "1", "--tables", tables,
               "--stats", "-o", png] + flags
    out = subprocess.run(command, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"composite_bench.py: {' '.join(command)} failed: {out.stderr.strip()}")
    stats = json.loads(out.stdout)
    ranks = stats["ranks"]
    figures = {"render_s_max": stats["render_s_max"], "composite_s_max": stats["composite_s_max"],
               "write_s": stats["write_s"], "bytes_sent": stats["bytes_sent"],
               "bytes_sent_max": max(r["bytes_sent"] for r in ranks), "bytes_per_pixel": stats["bytes_per_pixel"],
               "width": stats["width"], "height": stats["height"]}
    for part in PARTS:
        if part in ranks[0]:
            figures[part + "_max"] = max(r[part] for r in ranks)
    figures["root_resolve_s"] = stats.get("resolve_s", 0.0)  # the direct-send build's resolve at the root
    figures["composite_plus_resolve_s"] = stats["composite_s_max"] + figures["root_resolve_s"]
    figures["ratio"] = figures["composite_plus_resolve_s"] / stats["render_s_max"]
    return figures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variant", action="append", default=[])
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    args = ap.parse_args()
    if not args.variant or args.rounds < 1:
        raise SystemExit("composite_bench.py: give at least one --variant and --rounds >= 1")
    variants = [parse_variant(v) for v in args.variant]
    cases = [parse_case(c) for c in (args.case or ["4:builtin:sphere:1024:--view-dir 0,0,-1"])]
    kept = {}
    load_before = load_average()
    with tempfile.TemporaryDirectory() as tmp:
        for round_index in range(args.rounds):
            for case_index, (processes, spec, flags) in enumerate(cases):
                first_png = None
                for label, exe in variants:
                    png = os.path.join(tmp, f"{label}-{case_index}.png")
                    load = load_average()
                    figures = run_once(exe, processes, spec, flags, args.tables, png)
                    if first_png is None:
                        first_png = png
                    elif not filecmp.cmp(first_png, png, shallow=False):
                        raise SystemExit(f"composite_bench.py: {label}'s image of case {case_index} differs")
                    line = {"variant": label, "processes": processes, "input": spec, "flags": " ".join(flags),
                            "round": round_index, "load": load, **figures}
                    print(json.dumps(line), flush=True)
                    kept.setdefault((label, case_index), []).append(figures)
    load_after = load_average()
    for (label, case_index), runs in kept.items():
        processes, spec, flags = cases[case_index]
        summary = {"composite_bench_summary": True, "variant": label, "processes": processes, "input": spec,
                   "flags": " ".join(flags), "rounds": len(runs), "load_before": load_before, "load_after": load_after}
        for key in runs[0]:
            summary[key] = round(statistics.median(r[key] for r in runs), 6)
        print(json.dumps(summary), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
