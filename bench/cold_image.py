#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The cold first image against the warm ones, for several renderer builds side by side.

    bench/cold_image.py [--variant LABEL=BINDIR[,FLAGS]] ... [--case SPEC:ISO] ... [--threads T]
                        [--rounds N] [--tables DIR]

Each round runs, for every variant in turn and every case, one fresh `render_bench --runs 2
--skip-only` process: a cold first image (fresh renderer: min-max blocks built, every buffer
touched for the first time), a warm image of the same view and a warm new view. Alternating the
variants inside each round spreads the noise of a shared machine over all of them, and each round
starts with the next variant, so that each follows each other one equally often. FLAGS are
render_bench options separated by spaces (e.g. `--paper`). Prints one JSON line per process
image kept ("cold" and "warm-new-view"; a stage a build does not report counts 0) and, at the end, one "cold_image_summary" line per
variant and case with the medians of render_s and of its stages over the rounds.

Default: the build in build/bin as "default" and as "paper" (`--paper`), the built-in sphere 512 at
127.5 and engine at 80 (skipped when ../shared/data is absent), 2 threads, 8 rounds.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

from variants import parse_variant

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
STAGES = ["blocks_s", "setup_s", "traverse_s", "resolve_s", "render_s"]



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variant", action="append", default=[])
    ap.add_argument("--case", action="append", default=[])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    args = ap.parse_args()
    if args.threads < 1 or args.rounds < 1:
        raise SystemExit("cold_image.py: --threads and --rounds must be at least 1")
    variants = [parse_variant(v) for v in args.variant] or [
        ("default", os.path.join(REPO, "build", "bin"), []),
        ("paper", os.path.join(REPO, "build", "bin"), ["--paper"])]
    cases = args.case
    if not cases:
        cases = ["builtin:sphere:512:127.5"]
        engine = os.path.join(REPO, "..", "shared", "data", "engine", "engine.nhdr")
        if os.path.exists(engine):
            cases.append(os.path.normpath(engine) + ":80")
    kept = {}
    for round_index in range(args.rounds):
        # Each round starts with the next variant: a cold image depends on the memory the process
        # before it freed (on this VM, memory touched again after another process freed it can
        # be much dearer or cheaper), so every variant follows every other one equally often.
        shift = round_index % len(variants)
        for label, bindir, flags in variants[shift:] + variants[:shift]:
            for case in cases:
                cmd = [os.path.join(bindir, "render_bench"), "--tables", args.tables, "--threads",
                       str(args.threads), "--runs", "2", "--skip-only", *flags, case]
                p = subprocess.run(cmd, capture_output=True, text=True)
                if p.returncode != 0:
                    raise SystemExit(f"cold_image.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
                for line in p.stdout.splitlines():
                    if not line.startswith("{"):
                        continue
                    run = json.loads(line)
                    if run.get("case") not in ("cold", "warm-new-view"):
                        continue
                    row = {"bench": "cold_image", "variant": label, "input": case, "case": run["case"],
                           "threads": args.threads, **{k: run.get(k, 0.0) for k in STAGES}}
                    print(json.dumps(row), flush=True)
                    kept.setdefault((label, case, run["case"]), []).append(row)
    for (label, case, kind), rows in kept.items():
        summary = {"bench": "cold_image_summary", "variant": label, "input": case, "case": kind,
                   "threads": args.threads, "rounds": len(rows)}
        for k in STAGES:
            summary[k + "_median"] = statistics.median(r[k] for r in rows)
        print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
