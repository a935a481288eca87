#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""isoview's scene states measured in the browser (headless Chromium through selenium), as
bench/isoview_bench.py measures the plain surface: for each scene (the plain surface, whose moving
frames are --paper's, then translucent layers, a capped clip plane, a crop box and the perspective
camera, whose moving frames are their own pipeline's at a reduced size), the frames shown per
second while dragging and the time from the release to the image at rest. The scenes alternate
round by round, one isoview process each, so that the machine's load falls on all alike. One
JSON line per measurement, with "scene" added to bench/isoview_bench.py's lines.

    /usr/bin/python3 bench/isoview_scene_bench.py [--isoview build/bin/isoview] [--threads 2]
        [--volume ../shared/data/engine/engine.nhdr] [--iso 80] [--seconds 3] [--rounds 3]

With --startup N: no browser; from isoview's start to its /info answering ready, N runs of each
--isoview given (give it twice or more: old and new), alternated run by run ("startup" lines).
"""
import argparse
import json
import os
import statistics
import sys
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import isoview_bench as bench  # noqa: E402


def scenes(iso, dims):
    x, y, z = (n - 1 for n in dims)
    centre = "%g,%g,%g" % (x / 2, y / 2, z / 2)
    lower = "%g" % (0.6 * float(iso))
    return {
        "plain": ["--iso", iso],
        "layers": ["--surface", lower + ",0.3,0.95,0.75,0.6", "--surface", iso],
        "clip": ["--iso", iso, "--clip", "1,0,0,%g" % (x / 2), "--cap"],
        "crop": ["--iso", iso, "--crop", "0:%g,0:%g,0:%g" % (x / 2, y / 2, z / 2)],
        "perspective": ["--iso", iso, "--eye", "%g,%g,%g" % (2.2 * x, -0.9 * y, 2.5 * z), "--look-at", centre],
    }


def startup_seconds(isoview, volume, threads):
    """From the process's start to /info saying ready."""
    t0 = time.monotonic()
    proc, url = bench.start(isoview, volume, threads)
    try:
        info = url.replace("/?token=", "/info?token=")
        while True:
            with urllib.request.urlopen(info, timeout=30) as r:
                if json.loads(r.read()).get("ready"):
                    return time.monotonic() - t0
            time.sleep(0.002)
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def measure_startup(isoviews, volume, threads, runs):
    times = {v: [] for v in isoviews}
    for k in range(runs):
        for v in isoviews:
            times[v].append(startup_seconds(v, volume, threads))
            bench.emit({"bench": "isoview", "measure": "startup", "isoview": v, "volume": volume, "run": k,
                        "ready_s": round(times[v][-1], 4)})
    for v in isoviews:
        bench.emit({"bench": "isoview", "measure": "startup_median", "isoview": v, "volume": volume, "runs": runs,
                    "median_ready_s": round(statistics.median(times[v]), 4)})


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--isoview", action="append", help="isoview to run (default build/bin/isoview); "
                    "with --startup, repeat it to alternate several")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--volume", default=os.path.join(here, "..", "..", "shared", "data", "engine", "engine.nhdr"))
    ap.add_argument("--dims", default="256,256,128", help="the volume's dims, to place the cuts and the eye")
    ap.add_argument("--iso", default="80")
    ap.add_argument("--seconds", type=float, default=3)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--startup", type=int, default=0, metavar="N", help="measure the start-up, N runs each")
    a = ap.parse_args()
    isoviews = a.isoview or [os.path.join(here, "..", "build", "bin", "isoview")]
    if a.startup:
        measure_startup(isoviews, a.volume, a.threads, a.startup)
        return 0
    dims = [int(v) for v in a.dims.split(",")]
    emit = bench.emit
    for k in range(a.rounds):
        for name, args in scenes(a.iso, dims).items():
            proc, url = bench.start(isoviews[0], a.volume, a.threads, args)
            d = bench.browser()
            try:
                d.get(url)
                bench.emit = lambda obj, name=name, k=k: emit(dict(obj, scene=name, round=k))
                bench.measure_drag(d, a.volume, a.seconds, 1)
            finally:
                bench.emit = emit
                d.quit()
                proc.terminate()
                proc.wait(timeout=30)
    return 0


if __name__ == "__main__":
    sys.exit(main())
