#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Warm renders through isoplane.Renderer for several builds of the Python module side by side:
the wall time of one render() call as Python sees it (the call's own cost included: argument
checks, the watched render thread, the image array) and the renderer's render_s.

    /usr/bin/python3 bench/python_render_loop.py --variant LABEL=PYTHONPATH_DIR [...] [--input builtin:sphere:256]
                                [--iso 127.5] [--frames 24] [--threads 2] [--rounds 5]
                                [--tables DIR]

Each round runs, for every variant in turn (each round starting with the next, so that each
variant follows each other one equally often), one process that renders --frames views of a
turntable (azimuth 360/frames degrees apart) after one cold image. Prints one JSON line per
process with the medians over its frames and, at the end, one "python_render_loop_summary" line
per variant with the medians over the rounds.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)

CHILD = r"""
import json, statistics, sys, time
import isoplane
source, iso, frames, threads, tables = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
renderer = isoplane.Renderer(source)
renderer.render(iso, threads=threads, tables=tables)
wall, render = [], []
for k in range(frames):
    t0 = time.perf_counter()
    image, stats = renderer.render(iso, view=(30 + 360.0 * k / frames, 20), threads=threads, tables=tables, stats=True)
    wall.append(time.perf_counter() - t0)
    render.append(stats["render_s"])
print(json.dumps({"call_ms": 1000 * statistics.median(wall), "render_ms": 1000 * statistics.median(render)}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", action="append", default=[], help="LABEL=PYTHONPATH_DIR")
    ap.add_argument("--input", default="builtin:sphere:256")
    ap.add_argument("--iso", type=float, default=127.5)
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    args = ap.parse_args()
    variants = [v.partition("=")[::2] for v in args.variant] or [("default", os.path.join(REPO, "build", "python"))]
    results = {label: [] for label, _ in variants}
    for round_index in range(args.rounds):
        for k in range(len(variants)):
            label, path = variants[(round_index + k) % len(variants)]
            env = dict(os.environ, PYTHONPATH=path)
            out = subprocess.run([sys.executable, "-c", CHILD, args.input, repr(args.iso), str(args.frames),
                                  str(args.threads), args.tables], env=env, capture_output=True, text=True, check=True)
            line = json.loads(out.stdout.strip().splitlines()[-1])
            line.update(variant=label, round=round_index)
            print(json.dumps(line), flush=True)
            results[label].append(line)
    for label, lines in results.items():
        print(json.dumps({"python_render_loop_summary": True, "variant": label, "rounds": len(lines),
                          "frames": args.frames,
                          "call_ms": round(statistics.median(l["call_ms"] for l in lines), 3),
                          "render_ms": round(statistics.median(l["render_ms"] for l in lines), 3)}))


if __name__ == "__main__":
    main()
