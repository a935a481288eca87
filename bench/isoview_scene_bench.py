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

With --stages N: no browser; N moving frames of each scene requested over HTTP as the page
requests them while dragging (the view turned 3 degrees a frame, --scale 0.5, perspective at half
its 512 x 512 size), the scenes alternated, and per scene the medians of each stage the server
reports (render_s and its parts, encode_s) and of the rest of the request ("stages" lines).

With --startup N: no browser; from isoview's start to its /info answering ready, N runs of each
--isoview given (give it twice or more: old and new), alternated run by run ("startup" lines).
"""
import argparse
import json
import math
import os
import statistics
import sys
import time
import urllib.parse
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


def page_query(args):
    """isorender arguments as the page's query keys (tools/isoview_session.cpp pageKeys)."""
    q, k = [], 0
    while k < len(args):
        key = args[k][2:].replace("-", "_")
        if key == "cap":
            q.append((key, "1"))
            k += 1
        else:
            q.append((key, args[k + 1]))
            k += 2
    return q


def moving_query(name, args, dims, frame, factor):
    """The page's query of moving frame `frame` of a scene: its keys, the view turned, the size reduced."""
    q = [kv for kv in page_query(args) if kv[0] not in ("eye", "look_at")]
    az = (30 + 3 * frame) % 360
    if name == "perspective":
        centre = [(n - 1) / 2 for n in dims]
        eye = dict(page_query(args))["eye"].split(",")
        dist = math.dist([float(v) for v in eye], centre)
        a, e = math.radians(az - 30 - 22.2), math.radians(28)
        p = [centre[0] + dist * math.cos(e) * math.cos(a), centre[1] + dist * math.cos(e) * math.sin(a),
             centre[2] + dist * math.sin(e)]
        q += [("eye", ",".join("%.3f" % v for v in p)), ("look_at", ",".join("%g" % v for v in centre)),
              ("size", "%dx%d" % (round(512 * factor), round(512 * factor)))]
    else:
        q += [("view", "%d,20" % az), ("scale", "%g" % factor)]
        if name == "plain":
            q.append(("paper", "1"))
    return q


def frame_stages(url, query, seq):
    base, token = url.split("/?token=")
    full = [("token", token), ("client", "stages"), ("seq", str(seq)), ("moving", "1")] + query
    t0 = time.monotonic()
    with urllib.request.urlopen(base + "/frame?" + urllib.parse.urlencode(full), timeout=120) as r:
        body = r.read()
        stats = json.loads(r.headers["X-Isoview-Stats"])
    wall = time.monotonic() - t0
    stats["request_s"] = wall
    stats["rest_of_request_s"] = wall - stats["render_s"] - stats["encode_s"]
    stats["received_bytes"] = len(body)
    return stats


STAGES = ("request_s", "render_s", "setup_s", "quantize_s", "surface_cells_s", "traverse_s", "traverse_cpu_s", "resolve_s", "encode_s",
          "rest_of_request_s")


def measure_stages(isoviews, volume, threads, dims, iso, frames, rounds):
    """The scenes and the isoviews alternated, round by round; medians per isoview and scene."""
    seq = 0
    per = {}
    for k in range(rounds):
        for name, args in scenes(iso, dims).items():
            for isoview in isoviews:
                proc, url = bench.start(isoview, volume, threads)
                try:
                    while not json.loads(urllib.request.urlopen(url.replace("/?token=", "/info?token=")).read())["ready"]:
                        time.sleep(0.01)
                    for f in range(frames):
                        seq += 1
                        st = frame_stages(url, moving_query(name, args, dims, f, 0.5), seq)
                        if f >= 2:  # the first frames collect the kept cells and the tables
                            per.setdefault((isoview, name), []).append(st)
                finally:
                    proc.terminate()
                    proc.wait(timeout=30)
    for (isoview, name), rows in per.items():
        out = {"bench": "isoview", "measure": "stages", "scene": name, "isoview": isoview, "frames": len(rows)}
        for key in STAGES:
            out["median_" + key[:-2] + "_ms"] = round(1000 * statistics.median(r.get(key, 0) for r in rows), 2)
        out["frames_per_s_server"] = round(1 / statistics.median(r["request_s"] for r in rows), 2)
        out["kept"] = sorted({r.get("surface_cells_kept", "") for r in rows})
        out["coarse"] = sorted({bool(r.get("coarse", False)) for r in rows})
        out["width"] = rows[-1]["width"]
        out["png_bytes"] = int(statistics.median(r["png_bytes"] for r in rows))
        bench.emit(out)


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
                    "repeat it to alternate several (old and new), scene by scene")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--volume", default=os.path.join(here, "..", "..", "shared", "data", "engine", "engine.nhdr"))
    ap.add_argument("--dims", default="256,256,128", help="the volume's dims, to place the cuts and the eye")
    ap.add_argument("--iso", default="80")
    ap.add_argument("--seconds", type=float, default=3)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--startup", type=int, default=0, metavar="N", help="measure the start-up, N runs each")
    ap.add_argument("--stages", type=int, default=0, metavar="N", help="measure N moving frames' stages per scene")
    a = ap.parse_args()
    isoviews = a.isoview or [os.path.join(here, "..", "build", "bin", "isoview")]
    if a.stages:
        measure_stages(isoviews, a.volume, a.threads, [int(x) for x in a.dims.split(",")], a.iso, a.stages, a.rounds)
        return 0
    if a.startup:
        measure_startup(isoviews, a.volume, a.threads, a.startup)
        return 0
    dims = [int(v) for v in a.dims.split(",")]
    emit = bench.emit
    for k in range(a.rounds):
        for (name, args), isoview in ((s, v) for s in scenes(a.iso, dims).items() for v in isoviews):
            proc, url = bench.start(isoview, a.volume, a.threads, args)
            d = bench.browser()
            try:
                d.get(url)
                bench.emit = lambda obj, name=name, k=k, v=isoview: emit(dict(obj, scene=name, round=k, isoview=v))
                bench.measure_drag(d, a.volume, a.seconds, 1)
            finally:
                bench.emit = emit
                d.quit()
                proc.terminate()
                proc.wait(timeout=30)
    return 0


if __name__ == "__main__":
    sys.exit(main())
