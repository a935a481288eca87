#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""isoview measured in the browser (headless Chromium through selenium): what a user sees, frames
drawn on the page's canvas, with the request, render, PNG encoding, transport and decoding all
included. One JSON line per measurement:

  drag     turning by dragging: frames shown per second while the pointer moves (fast pipeline)
  rest     from the pointer's release to the image of the state at rest on the canvas
  iso      from a new isovalue (the slider's change) to its image at rest on the canvas
  vtk_iso  VTK's Flying Edges + first render per isovalue, the same volume, isovalues and
           threads (bench/vtk_peer.py under xvfb-run; only when python3-vtk9 and xvfb are installed)

    /usr/bin/python3 bench/isoview_bench.py [--isoview build/bin/isoview] [--threads 2]
        [--drag-volume builtin:sphere:512] [--iso-volume builtin:marschner-lobb:320]
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.parse

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

HERE = os.path.dirname(os.path.abspath(__file__))


def emit(obj):
    print(json.dumps(obj), flush=True)


def start(isoview, volume, threads, extra=()):
    proc = subprocess.Popen([isoview, volume, "--threads", str(threads), "--port", "0", "--no-browser", *extra],
                            stdout=subprocess.PIPE, text=True)
    url = proc.stdout.readline().strip()
    assert urllib.parse.urlsplit(url).hostname == "127.0.0.1", url
    return proc, url


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000",
              "--force-color-profile=srgb", "--disable-dev-shm-usage"):
        o.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def wait_at_rest(d, after_seq=-1, timeout=300):
    t0 = time.time()
    while time.time() - t0 < timeout:
        r = d.execute_script(
            "const v = window.isoview; if (!v || !v.resting) return null;"
            "return v.resting.seq > arguments[0] && v.resting.seq === v.shownSeq && v.resting.key === v.restingKey()"
            " ? v.resting.seq : null;", after_seq)
        if r is not None:
            return r
        time.sleep(0.01)
    raise RuntimeError("the page did not settle")


def entry(d, seq):
    return d.execute_script("return window.isoview.log.find(e => e.seq === arguments[0])", seq)


def measure_drag(d, volume, seconds, rounds):
    """Drags for `seconds` (about 60 pointer moves a second); frames shown per second while moving."""
    stage = d.find_element(By.ID, "stage")
    for k in range(rounds):
        rest = wait_at_rest(d)
        t_start = d.execute_script("return performance.now()")
        chain = ActionChains(d, duration=16).move_to_element(stage).click_and_hold()
        for i in range(int(seconds * 60)):
            chain.move_by_offset(3 if (i // 40) % 2 == 0 else -3, 0)
        chain.release().perform()
        release = d.execute_script("return window.isoview.lastInput")
        rest = wait_at_rest(d, rest)
        log = d.execute_script("return window.isoview.log.filter(e => e.shown > arguments[0])", t_start)
        fast = [e for e in log if e["fast"] and e["shown"] <= release + 1]
        shown = [e["shown"] for e in fast]
        span = (shown[-1] - shown[0]) / 1000 if len(shown) > 1 else float("nan")
        gaps = [b - a for a, b in zip(shown, shown[1:])]
        last = entry(d, rest)
        emit({"bench": "isoview", "measure": "drag", "volume": volume, "round": k, "frames": len(fast),
              "span_s": round(span, 3), "frames_per_s": round((len(fast) - 1) / span, 2) if span == span and span > 0 else None,
              "median_gap_ms": round(statistics.median(gaps), 1) if gaps else None,
              "median_render_ms": round(statistics.median(e["render_ms"] for e in fast), 1) if fast else None,
              "median_encode_ms": round(statistics.median(e["encode_ms"] for e in fast), 1) if fast else None,
              "median_request_to_screen_ms": round(statistics.median(e["shown"] - e["sent"] for e in fast), 1) if fast else None,
              "fast_width": fast[-1]["width"] if fast else None, "rest_width": last["width"],
              "fast_kept": sorted({e["kept"] for e in fast}),
              "median_cpu_ms": round(statistics.median(e.get("traverse_cpu_ms", 0) for e in fast), 1) if fast else None})
        emit({"bench": "isoview", "measure": "rest", "volume": volume, "round": k,
              "release_to_screen_ms": round(last["shown"] - release, 1), "render_ms": round(last["render_ms"], 1),
              "surface_cells_kept": last["kept"],
              "encode_ms": round(last["encode_ms"], 1), "png_bytes": last["bytes"],
              "transport_decode_ms": round(last["shown"] - last["sent"] - last["render_ms"] - last["encode_ms"], 1)})


def measure_iso(d, volume, isovalues):
    """Sets each isovalue as the slider's change would; from that input to its image on the canvas."""
    rest = wait_at_rest(d)
    for iso in isovalues:
        d.execute_script("const s = document.getElementById('iso-slider'); s.value = arguments[0];"
                         "s.dispatchEvent(new Event('change'));", str(iso))
        t_input = d.execute_script("return window.isoview.lastInput")
        rest = wait_at_rest(d, rest)
        e = entry(d, rest)
        emit({"bench": "isoview", "measure": "iso", "volume": volume, "iso": iso,
              "input_to_screen_ms": round(e["shown"] - t_input, 1), "render_ms": round(e["render_ms"], 1),
              "encode_ms": round(e["encode_ms"], 1), "png_bytes": e["bytes"], "surface_cells": e["surface_cells"],
              "transport_decode_ms": round(e["shown"] - e["sent"] - e["render_ms"] - e["encode_ms"], 1)})


def measure_isorender(isorender, volume, threads, args, what):
    """isorender alone in the same run, for comparison: the median render of a sequence's frames."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([isorender, volume, "--threads", str(threads), *args, "-o", os.path.join(tmp, "f%d.png"),
                              "--stats", "--quiet"], capture_output=True, text=True, check=True).stdout
    frames = [json.loads(l) for l in out.splitlines() if '"frame"' in l]
    renders = [f["render_s"] * 1000 for f in frames[1:]]  # the first collects the surface cells
    emit({"bench": "isoview", "measure": "isorender_" + what, "volume": volume, "args": " ".join(args),
          "frames": len(frames), "median_render_ms": round(statistics.median(renders), 1),
          "width": frames[-1]["width"], "kept": frames[-1]["surface_cells_kept"]})


def measure_vtk(volume, isovalues, threads):
    if not shutil.which("xvfb-run"):
        emit({"bench": "isoview", "measure": "vtk_iso", "skipped": "xvfb-run absent"})
        return
    try:
        subprocess.run(["/usr/bin/python3", "-c", "import vtk"], check=True, capture_output=True)
    except subprocess.CalledProcessError:
        emit({"bench": "isoview", "measure": "vtk_iso", "skipped": "python3-vtk9 absent"})
        return
    with tempfile.TemporaryDirectory() as tmp:
        jobs = os.path.join(tmp, "jobs.json")
        with open(jobs, "w") as f:
            json.dump([{"input": volume, "iso": iso, "view": [30, 20], "threads": threads} for iso in isovalues], f)
        out = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "/usr/bin/python3",
                              os.path.join(HERE, "vtk_peer.py"), "--jobs", jobs, "--runs", "1"],
                             capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        r = json.loads(line)
        emit({"bench": "isoview", "measure": "vtk_iso", "volume": volume, "iso": r.get("iso"), "threads": threads,
              "extract_s": r["extract_s"], "first_render_s": r["first_render_s"],
              "per_isovalue_s": round(r["extract_s"] + r["first_render_s"], 4), "triangles": r["triangles"]})


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--isoview", default=os.path.join(HERE, "..", "build", "bin", "isoview"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--drag-volume", default="builtin:sphere:512")
    ap.add_argument("--iso-volume", default="builtin:marschner-lobb:320")
    ap.add_argument("--isovalues", default="0.3,0.35,0.4,0.45,0.5,0.55,0.6,0.65,0.7")
    ap.add_argument("--drag-seconds", type=float, default=3)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--no-vtk", action="store_true")
    a = ap.parse_args()
    isovalues = [float(x) for x in a.isovalues.split(",")]
    for volume, job in ((a.drag_volume, "drag"), (a.iso_volume, "iso")):
        proc, url = start(a.isoview, volume, a.threads)
        d = browser()
        try:
            d.get(url)
            wait_at_rest(d)
            if job == "drag":
                measure_drag(d, volume, a.drag_seconds, a.rounds)
            else:
                measure_iso(d, volume, isovalues)
        finally:
            d.quit()
            proc.terminate()
            proc.wait(timeout=30)
    isorender = os.path.join(os.path.dirname(a.isoview), "isorender")
    for scale in ("0.35", "0.5", "1"):
        measure_isorender(isorender, a.drag_volume, a.threads, ["--paper", "--scale", scale, "--turntable", "24"], "turn_paper")
    measure_isorender(isorender, a.drag_volume, a.threads, ["--turntable", "8"], "turn_default")
    measure_isorender(isorender, a.iso_volume, a.threads, ["--iso", a.isovalues], "iso_default")
    if not a.no_vtk:
        measure_vtk(a.iso_volume, isovalues, a.threads)


if __name__ == "__main__":
    sys.exit(main())
