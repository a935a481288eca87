#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The warm frames of an isorender sequence (a turntable) for several builds or settings side by
side: CPU and wall time per frame, which a shared machine's load moves less when compared within
one run.

    bench/sequence_frames.py [--variant LABEL=BINDIR[,FLAGS]] ... [--input builtin:sphere:512]
                             [--iso 127.5] [--frames 48] [--threads 2] [--rounds 3] [--tables DIR]
                             [--out DIR]

Each round runs, for every variant in turn (each round starting with the next, so that each
variant follows each other one equally often), one `isorender INPUT --iso L --turntable N
--threads T -o OUT/LABEL%03d.png --stats --quiet FLAGS` process. From its --stats lines, frames 1
to N-1 (the first frame is the cold one, and collects the kept surface cells) give the median of
traverse_cpu_s (the process's CPU time during the traversal, every thread, the PNG writer's
included) and of render_s. Prints one JSON line per process and, at the end, one
"sequence_frames_summary" line per variant with the medians over the rounds and the
frames_per_s and render_frames_per_s of isorender's last line.

Default: build/bin as "default", "paper" (`--paper`), "default-rescan" (`--rescan`) and
"paper-rescan" (`--paper --rescan`): the kept surface cells against scanning the volume per frame.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

from variants import parse_variant

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)



def run_variant(args, label, bindir, flags):
    cmd = [os.path.join(bindir, "isorender"), args.input, "--iso", repr(args.iso), "--turntable",
           str(args.frames), "--threads", str(args.threads), "--tables", args.tables,
           "-o", os.path.join(args.out, f"{label}%03d.png"), "--stats", "--quiet"] + flags
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"sequence_frames.py: isorender failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    lines = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    summary, frames = lines[-1], lines[1:-1]
    return dict(variant=label, frames=len(lines) - 1,
                traverse_cpu_ms=1e3 * statistics.median(f["traverse_cpu_s"] for f in frames),
                render_ms=1e3 * statistics.median(f["render_s"] for f in frames),
                frames_per_s=summary["frames_per_s"], render_frames_per_s=summary["render_frames_per_s"],
                surface_cells_kept=frames[0].get("surface_cells_kept", "off"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--variant", action="append", default=[])
    ap.add_argument("--input", default="builtin:sphere:512")
    ap.add_argument("--iso", type=float, default=127.5)
    ap.add_argument("--frames", type=int, default=48)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "sequence_frames"),
                    help="folder for the results (default: $TMPDIR/isoplane-bench/sequence_frames; never the source tree)")
    args = ap.parse_args()
    if args.frames < 3:
        raise SystemExit("sequence_frames.py: --frames must be at least 3 (the first frame is left out)")
    bindir = os.path.join(REPO, "build", "bin")
    texts = args.variant or [f"default={bindir}", f"paper={bindir},--paper", f"default-rescan={bindir},--rescan",
                             f"paper-rescan={bindir},--paper --rescan"]
    variants = [parse_variant(t) for t in texts]
    os.makedirs(args.out, exist_ok=True)
    rows = {label: [] for label, _, _ in variants}
    for r in range(args.rounds):
        for k in range(len(variants)):
            label, bindir, flags = variants[(r + k) % len(variants)]
            row = run_variant(args, label, bindir, flags)
            row["round"] = r
            rows[label].append(row)
            print(json.dumps(row), flush=True)
    for label, _, _ in variants:
        med = lambda key: statistics.median(row[key] for row in rows[label])
        print(json.dumps(dict(sequence_frames_summary=True, variant=label, rounds=args.rounds, frames=args.frames,
                              traverse_cpu_ms=med("traverse_cpu_ms"), render_ms=med("render_ms"),
                              frames_per_s=med("frames_per_s"), render_frames_per_s=med("render_frames_per_s"))),
              flush=True)


if __name__ == "__main__":
    sys.exit(main())
