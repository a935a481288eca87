#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Instructions per kept turntable frame, per function, for one or more builds (callgrind).

    bench/kept_frame_cost.py [--bin DIR ...] [--input builtin:sphere:512] [--iso 127.5] [--paper]
                             [--top 20]

A kept frame reads its cells from the surface cells collected with the first view
(docs/design/cpu-kernels.md, "A kept turntable frame"). For each build, isorender renders 2 and
then 5 views of --input (azimuths 30, 36, ... at elevation 20, one thread, PNGs written) under
callgrind; the instructions of the 5-view run less those of the 2-view run, over 3, are those
of three kept frames, the volume's generation, the collection and the cold frame subtracted.
Prints one JSON line per build with the total and the --top functions by self instructions
(the inlined stages are attributed to the function they are inlined into), each in millions.
callgrind counts are exact on a loaded machine; sphere 512 takes a few minutes per build.
"""

import argparse
import collections
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from callgrind_counts import annotated_counts  # noqa: E402

REPO = os.path.dirname(HERE)


def per_function(path):
    """Self instructions per function name of a callgrind output, and the program's total."""
    total, rows = annotated_counts(path)
    funcs = collections.Counter()
    for count, name in rows:
        name = re.sub(r" \[[^\]]*\]$", "", name)
        name = re.sub(r"^(\?\?\?|\./[^:]*):", "", name)
        funcs[name.split("(")[0]] += count
    return total, funcs


def run_views(args, bin_dir, views, work):
    views_file = os.path.join(work, f"views{views}.txt")
    with open(views_file, "w") as f:
        f.writelines(f"{30 + 6 * k},20\n" for k in range(views))
    out = os.path.join(work, f"cg-{views}.out")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", os.path.join(bin_dir, "isorender"),
           args.input, "--iso", repr(args.iso), "--views", views_file, "--threads", "1", "--frame", "box",
           "-o", os.path.join(work, "f%d.png"), "--quiet"] + (["--paper"] if args.paper else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"kept_frame_cost.py: {' '.join(cmd)} failed:\n{p.stderr[-2000:]}")
    return per_function(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", action="append", help="build's bin folder (repeatable; default build/bin)")
    ap.add_argument("--input", default="builtin:sphere:512")
    ap.add_argument("--iso", type=float, default=127.5)
    ap.add_argument("--paper", action="store_true")
    ap.add_argument("--top", type=int, default=20)
    args = ap.parse_args()
    for bin_dir in args.bin or [os.path.join(REPO, "build", "bin")]:
        with tempfile.TemporaryDirectory() as work:
            t2, f2 = run_views(args, bin_dir, 2, work)
            t5, f5 = run_views(args, bin_dir, 5, work)
        per_frame = {k: (f5[k] - f2[k]) / 3e6 for k in set(f2) | set(f5)}
        top = sorted(per_frame.items(), key=lambda kv: -abs(kv[1]))[:args.top]
        print(json.dumps(dict(bench="kept_frame_cost", bin=bin_dir, input=args.input, iso=args.iso,
                              pipeline="paper" if args.paper else "default",
                              total_m_per_frame=round((t5 - t2) / 3e6, 2),
                              functions_m_per_frame={k: round(v, 2) for k, v in top})), flush=True)


if __name__ == "__main__":
    main()
