#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""How soon Ctrl-C stops a render of the isoplane Python module: a child process renders
builtin:marschner-lobb:320 at scale 2 in a loop through one Renderer; SIGINT is sent after a
delay that differs from run to run; the child stamps the moment its KeyboardInterrupt arrives.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_interrupt.py [--runs 7] [--tables DIR]

Prints one JSON line per thread count (1 and 2) with every latency in ms and their median.
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import textwrap
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CHILD = textwrap.dedent("""
    import sys, time, isoplane
    renderer = isoplane.Renderer("builtin:marschner-lobb:320")
    tables, threads = sys.argv[1], int(sys.argv[2])
    renderer.render(None, tables=tables, threads=1)
    print("rendering", flush=True)
    try:
        for _ in range(100):
            renderer.render(None, tables=tables, scale=2, threads=threads)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
""")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--tables", default=os.path.join(os.path.dirname(HERE), "tables", "generated"))
    args = ap.parse_args()
    for threads in (1, 2):
        latencies = []
        for k in range(args.runs):
            child = subprocess.Popen([sys.executable, "-c", CHILD, args.tables, str(threads)],
                                     stdout=subprocess.PIPE, text=True)
            if child.stdout.readline().strip() != "rendering":
                raise SystemExit("the child did not start rendering")
            time.sleep(0.4 + 0.13 * k)
            sent = time.monotonic()
            child.send_signal(signal.SIGINT)
            line = child.stdout.readline().split()
            child.wait()
            if not line or line[0] != "interrupted":
                raise SystemExit("the child was not interrupted during its renders: %s" % line)
            latencies.append(1000 * (float(line[1]) - sent))
        print(json.dumps({"threads": threads, "latency_ms": [round(x, 1) for x in sorted(latencies)],
                          "median_ms": round(statistics.median(latencies), 1)}))


if __name__ == "__main__":
    main()
