#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""What a new isovalue costs, per stage: the instructions of an isovalue sweep (callgrind, one
thread, the renderer's own functions only) grouped into the stages of a frame, beside the frame
figures of the same sweep (--stats: surface cells, composited cells, new entries) and, at
--threads, the wall and per-thread CPU times. One JSON line per (volume, pipeline).

    /usr/bin/python3 bench/sweep_cost.py [--build build] [--steps 7] [--threads 2]
        [--volume SPEC:LO:HI ...] [--no-callgrind]

The sweep is bench/iso_sweep.py's: a warm-up isovalue, then --steps isovalues evenly inside (LO,
HI), each new to the renderer, view 30,20; the instructions per new isovalue are the sweep's less
those of its warm-up alone, over the new isovalues. Instructions are exact under load; the times are bounds
on a loaded machine. The stages (STAGES below, by function name): the straddling-block search, the
block order and plan, the volume scan (inside bits, placement, quantization, slots), the band
loop's own work, the first-seen entries (look-up, geometry, shape, colour), the composite (plane
offsets, masks, unite, 'add' shares), the real normals, and the fixed costs of a frame (clearing,
the coverage resolve, the cell quantization table, allocation).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from callgrind_counts import annotated_counts  # noqa: E402
from iso_sweep import DATA, PIPELINES, isovalues, split_volume  # noqa: E402

DEFAULT_VOLUMES = [f"{DATA}/stent/stent.nhdr:150:1200", f"{DATA}/bonsai/bonsai.nhdr:30:120"]

# First match wins: (stage, regex on callgrind's function name).
STAGES = [
    ("straddling_search", r"findStraddling"),
    ("block_order_and_plan", r"orderBlocks|planFrame|planView|planBlocks|splitBands|buildCellProjection|"
                             r"makeCoverageView|planBands|ViewPlan|visibilityOrder"),
    ("volume_scan", r"VolumeScanSource|blockAbove|makeBlockScan|makeGridScan|quantizeCell"),
    ("entries", r"crossingCentroid|fragmentShapeAt|makeFragmentShape|geometryOf|computeEntry|lookupFull|"
                r"claimShapeIndex|installLine|installPage|claimPage|clipHalfPlane|clippedArea|EntryResolver|"
                r"IntensityTable|Table::lookup|shade\b|shade\("),
    ("composite", r"Composite|PendingPlaneOffsets|crossingOffset|uniteFragment|forFragmentMasks|planeOffset"),
    ("normals", r"RealNormals|centralGradient|centralDifference|NormalShading|combineNeighbourhood"),
    ("band_loop", r"BandLoop|traverseBand|footprintFinished|rectFinished"),
    ("fixed_per_frame", r"memset|memcpy|closeCoverageCracks|buildCellQuantLut|clearedEntryBits|malloc|free|"
                        r"operator new|operator delete|mmap|munmap|pthread|clone|prepareBuffers|prepareShading|"
                        r"prepareSamples|fillTraversal|addFrameFigures|addBandCounters|runTasks|_int_"),
]


def sweep_isos(lo, hi, steps):
    isos = isovalues(lo, hi, steps)
    return [isos[0] + 0.25 * (isos[1] - isos[0])] + isos


def command(build, spec, isos, threads, pipeline, out):
    return [os.path.join(build, "bin", "isorender"), spec, "--iso", ",".join(repr(v) for v in isos), "--view", "30,20",
            "--threads", str(threads), "--quiet", "-o", out] + (["--paper"] if pipeline == "paper" else [])


def callgrind_stages(build, spec, isos, pipeline, tmp):
    """{stage: instructions} and the total, of the sweep at one thread."""
    out = os.path.join(tmp, "cg.out")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
           "--toggle-collect=isoplane::Renderer::render*"] + command(build, spec, isos, 1, pipeline,
                                                                     os.path.join(tmp, "f%d.png"))
    subprocess.run(cmd, capture_output=True, check=True)
    total, rows = annotated_counts(out)
    stages = {name: 0 for name, _ in STAGES}
    stages["other"] = 0
    functions = {}
    for count, name in rows:
        stage = next((s for s, rx in STAGES if re.search(rx, name)), "other")
        stages[stage] += count
        short = re.sub(r"\s*\[.*\]$", "", name.split(":", 1)[-1])
        functions[short[:90]] = count
    top = dict(sorted(functions.items(), key=lambda kv: -kv[1])[:12])
    return stages, total, top


def frame_figures(build, spec, isos, threads, pipeline, tmp):
    """Per new isovalue (the warm-up left out): the --stats figures a stage's cost is per."""
    lines = subprocess.run(command(build, spec, isos, threads, pipeline, os.path.join(tmp, "s%d.png")) + ["--stats"],
                           capture_output=True, text=True, check=True).stdout.split("\n")
    frames = [json.loads(l) for l in lines if l.startswith("{") and '"frame"' in l][1:]
    keys = ("surface_cells", "cells_occluded", "cells_composited", "distinct_entries")
    sums = {k: sum(f.get(k, 0) for f in frames) for k in keys}
    med = statistics.median
    times = {k: med(f[k] for f in frames) for k in ("setup_s", "traverse_s", "traverse_cpu_s", "resolve_s", "render_s")
             if k in frames[0]}
    for k in ("traverse_busy_max_s", "traverse_busy_min_s"):
        if k in frames[0]:
            times[k] = med(f[k] for f in frames)
    return sums, times


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    ap.add_argument("--steps", type=int, default=7)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--volume", action="append", help="SPEC:LO:HI (repeatable)")
    ap.add_argument("--no-callgrind", action="store_true")
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    for spec_range in a.volume or DEFAULT_VOLUMES:
        spec, lo, hi = split_volume(spec_range)
        isos = sweep_isos(lo, hi, a.steps)
        for pipeline in PIPELINES:
            with tempfile.TemporaryDirectory() as tmp:
                row = dict(bench="sweep_cost", volume=spec, pipeline=pipeline, isovalues=isos, threads=a.threads)
                sums, times = frame_figures(build, spec, isos, 1, pipeline, tmp)
                row.update(sums)
                row["one_thread"] = times
                row["wall"] = frame_figures(build, spec, isos, a.threads, pipeline, tmp)[1]
                if not a.no_callgrind:
                    # Per new isovalue: the sweep less its warm-up alone (a new view: the blocks,
                    # every entry), over the new isovalues.
                    warm, warm_total, _ = callgrind_stages(build, spec, isos[:1], pipeline, tmp)
                    stages, total, top = callgrind_stages(build, spec, isos, pipeline, tmp)
                    n = len(isos) - 1
                    row.update(instructions=total, warmup_instructions=warm_total,
                               per_new_iso=(total - warm_total) / n,
                               stages_per_new_iso={k: (v - warm[k]) / n for k, v in stages.items()},
                               top_functions_whole_sweep=top)
                print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
