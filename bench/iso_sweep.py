#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Isovalue sweeps: the cost of one new isovalue, isoplane against the polygonal peer. A table
method needs no mesh, so a new isovalue costs one render from the samples; the peer extracts a
mesh (VTK Flying Edges) and renders it for the first time. One JSON line per (volume, pipeline,
isovalue), then one summary line per volume and pipeline with the medians and their ratio.

    /usr/bin/python3 bench/iso_sweep.py [--build build] [--threads 2] [--rounds 3] [--steps 9]
        [--volume SPEC:LO:HI ...] [--no-vtk] [--compare BIN_DIR ...] [--module-vs-tool]

isoplane: one `isoplane.Renderer` per volume (min-max blocks and tables kept, as the viewer keeps
them); each isovalue rendered once as a new isovalue (a first image: surface scan, entries,
composite; the kept surface cells of an earlier isovalue are of no use), in both pipelines, in
alternated rounds; per isovalue also the medians of the renderer's setup_s, traverse_s,
traverse_cpu_s and render_s (its stats). The peer: bench/vtk_peer.py under xvfb-run, extract_s + first_render_s per
isovalue, the same views, pixel grid and threads. Isovalues: --steps values evenly inside
(LO, HI), the same for both.

--module-vs-tool measures the module's path against isorender's in one run: per round and
pipeline, one isoplane.Renderer's sweep (timed around each call, as above) and one isorender
sequence of the same isovalues from the same build, in alternated order; then one
"iso_sweep_module_vs_tool" line per volume and pipeline with the medians over the isovalues of the
call's wall time, the module's own render_s and setup_s, and isorender's render_s and setup_s,
and what the call adds to its render_s (wall less render_s).

--compare BIN_DIR (repeatable; e.g. an older build's bin/ beside build/bin) measures builds
against each other instead of the Python module: per round, volume and pipeline, each build's
isorender draws one sequence (a warm-up isovalue, then every isovalue once, each new to its
renderer, the view kept), the builds in alternated order; per isovalue the medians of each build's
render_s and traverse_cpu_s (its --stats; and the traversal's busiest and least busy thread's CPU
time, traverse_busy_max_s and _min_s, from builds that report them), then one "iso_sweep_compare"
line per volume, pipeline and build with the medians over the isovalues, the ratio of the first build's time to each
build's, and VTK's per isovalue against each build when the peer runs.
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

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data"))
DEFAULT_VOLUMES = [
    "builtin:sphere:512:40:215",
    f"{DATA}/engine/engine.nhdr:50:200",
    f"{DATA}/bonsai/bonsai.nhdr:30:120",
    f"{DATA}/stent/stent.nhdr:150:1200",
]
PIPELINES = {"default": {}, "paper": {"paper": True}}
# The renderer's own split of each new isovalue's image (its --stats figures): setup_s holds the
# search for the straddling blocks and the plan, traverse_s the scan, look-ups and composite.
PHASES = ("setup_s", "traverse_s", "traverse_cpu_s", "render_s")
# The traversal's busiest and least busy thread's CPU time: whether the bands kept both busy.
BUSY = ("traverse_busy_max_s", "traverse_busy_min_s")


def emit(obj):
    print(json.dumps(obj), flush=True)


def split_volume(spec):
    path, lo, hi = spec.rsplit(":", 2)
    return path, float(lo), float(hi)


def isovalues(lo, hi, steps):
    return [lo + (hi - lo) * (i + 0.5) / steps for i in range(steps)]


def measure_isoplane(build, spec, isos, threads, rounds):
    sys.path.insert(0, os.path.join(build, "python"))
    import isoplane  # noqa: E402 (the build's module)

    t0 = time.perf_counter()
    vol = isoplane.Volume(spec)
    load_s = time.perf_counter() - t0
    times = {name: {iso: [] for iso in isos} for name in PIPELINES}
    phases = {name: {iso: {k: [] for k in PHASES} for iso in isos} for name in PIPELINES}
    for rnd in range(rounds):
        # A renderer per round and pipeline: every isovalue of the round is new to it.
        for name, kw in (PIPELINES.items() if rnd % 2 == 0 else reversed(PIPELINES.items())):
            r = isoplane.Renderer(vol)
            r.render(isos[0] + 0.25 * (isos[1] - isos[0]), view=(30, 20), threads=threads, **kw)  # blocks, tables
            for iso in isos:
                t0 = time.perf_counter()
                _, st = r.render(iso, view=(30, 20), threads=threads, stats=True, **kw)
                times[name][iso].append(time.perf_counter() - t0)
                for k in PHASES:
                    phases[name][iso][k].append(st[k])
    return load_s, times, phases


def measure_vtk(spec, isos, threads):
    if not shutil.which("xvfb-run"):
        return None, "xvfb-run absent"
    if subprocess.run(["/usr/bin/python3", "-c", "import vtk"], capture_output=True).returncode != 0:
        return None, "python3-vtk9 absent"
    with tempfile.TemporaryDirectory() as tmp:
        jobs = os.path.join(tmp, "jobs.json")
        with open(jobs, "w") as f:
            json.dump([dict(input=spec, iso=iso, view=[30, 20], threads=threads, runs=0) for iso in isos], f)
        out = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1400x24", "/usr/bin/python3",
                              os.path.join(HERE, "vtk_peer.py"), "--jobs", jobs, "--runs", "0"],
                             capture_output=True, text=True, check=True).stdout
    return {r["iso"]: r for r in map(json.loads, out.split("\n")[:-1])}, None


def measure_builds(bins, spec, isos, threads, rounds, frame_keys=("render_s", "traverse_cpu_s") + BUSY,
                   pipelines=None):
    """{(pipeline, bin): {iso: {"render_s": [...], "traverse_cpu_s": [...]}}} from isorender sequences."""
    warm = isos[0] + 0.25 * (isos[1] - isos[0])  # the blocks and tables, as the module's first render
    pipelines = pipelines or list(PIPELINES)
    out = {(name, b): {iso: {k: [] for k in frame_keys if k not in BUSY} for iso in isos}
           for name in pipelines for b in bins}
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(rounds):
            for name in (pipelines if rnd % 2 == 0 else list(reversed(pipelines))):
                for b in (bins if rnd % 2 == 0 else list(reversed(bins))):
                    cmd = [os.path.join(b, "isorender"), spec, "--iso", ",".join(repr(v) for v in [warm] + isos),
                           "--view", "30,20", "--threads", str(threads), "--stats", "--quiet",
                           "-o", os.path.join(tmp, "f-%d.png")] + (["--paper"] if name == "paper" else [])
                    lines = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.split("\n")
                    frames = [json.loads(l) for l in lines if l.startswith("{") and '"frame"' in l]
                    for f in frames[1:]:
                        for k in frame_keys:
                            if k in f:  # the busy times: builds that report them
                                out[(name, b)][isos[f["iso_index"] - 1]].setdefault(k, []).append(f[k])
    return out


def module_vs_tool(a, spec, isos):
    """The module's sweep and isorender's sequence of the same build, alternated per round."""
    sys.path.insert(0, os.path.join(os.path.abspath(a.build), "python"))
    import isoplane  # noqa: E402 (the build's module)

    vol = isoplane.Volume(spec)
    tool = [os.path.join(os.path.abspath(a.build), "bin")]
    keys = ("wall_s", "render_s", "setup_s")
    warm = isos[0] + 0.25 * (isos[1] - isos[0])
    med = statistics.median
    for name, kw in PIPELINES.items():
        mod = {iso: {k: [] for k in keys} for iso in isos}
        cli = {iso: {"render_s": [], "setup_s": []} for iso in isos}
        for rnd in range(a.rounds):
            for part in (("module", "tool") if rnd % 2 == 0 else ("tool", "module")):
                if part == "module":
                    r = isoplane.Renderer(vol)
                    r.render(warm, view=(30, 20), threads=a.threads, **kw)
                    for iso in isos:
                        t0 = time.perf_counter()
                        _, st = r.render(iso, view=(30, 20), threads=a.threads, stats=True, **kw)
                        mod[iso]["wall_s"].append(time.perf_counter() - t0)
                        mod[iso]["render_s"].append(st["render_s"])
                        mod[iso]["setup_s"].append(st["setup_s"])
                    del r, _
                else:
                    runs = measure_builds(tool, spec, isos, a.threads, 1, frame_keys=("render_s", "setup_s"),
                                          pipelines=[name])
                    for iso in isos:
                        for k in ("render_s", "setup_s"):
                            cli[iso][k] += runs[(name, tool[0])][iso][k]
        per = {iso: {**{f"module_{k}": med(v) for k, v in mod[iso].items()},
                     **{f"isorender_{k}": med(v) for k, v in cli[iso].items()}} for iso in isos}
        row = dict(bench="iso_sweep_module_vs_tool", volume=spec, pipeline=name, rounds=a.rounds, threads=a.threads,
                   isovalues=len(isos))
        for k in per[isos[0]]:
            row[k[:-2] + "_median_s"] = med(p[k] for p in per.values())
        row["call_less_render_median_s"] = med(p["module_wall_s"] - p["module_render_s"] for p in per.values())
        emit(row)


def compare_builds(a, spec, isos):
    runs = measure_builds(a.compare, spec, isos, a.threads, a.rounds)
    vtk, skipped = (None, "--no-vtk") if a.no_vtk else measure_vtk(spec, isos, a.threads)
    peer = {}
    if vtk:
        for iso in isos:
            v = vtk[min(vtk, key=lambda k: abs(k - iso))]
            peer[iso] = v["extract_s"] + v["first_render_s"]
    med = statistics.median
    for name in PIPELINES:
        first = None
        for b in a.compare:
            per_iso = {iso: {k: med(x) for k, x in r.items()} for iso, r in runs[(name, b)].items()}
            for iso, r in per_iso.items():
                emit(dict(bench="iso_sweep", volume=spec, pipeline=name, build=b, iso=iso, threads=a.threads,
                          **r, **({"vtk_s": peer[iso]} if peer else {})))
            row = dict(bench="iso_sweep_compare", volume=spec, pipeline=name, build=b, rounds=a.rounds,
                       threads=a.threads, isovalues=len(isos),
                       render_median_s=med(r["render_s"] for r in per_iso.values()),
                       traverse_cpu_median_s=med(r["traverse_cpu_s"] for r in per_iso.values()))
            for k in BUSY:
                if all(k in r for r in per_iso.values()):
                    row[k.replace("_s", "_median_s")] = med(r[k] for r in per_iso.values())
            if first is None:
                first = per_iso
            else:
                row["first_over_this"] = med(first[i]["render_s"] / per_iso[i]["render_s"] for i in isos)
                row["first_over_this_cpu"] = med(first[i]["traverse_cpu_s"] / per_iso[i]["traverse_cpu_s"] for i in isos)
            if peer:
                row["vtk_median_s"] = med(peer.values())
                row["vs_vtk"] = med(peer[i] / per_iso[i]["render_s"] for i in isos)
            else:
                row["vtk_skipped"] = skipped
            emit(row)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=9)
    ap.add_argument("--volume", action="append", help="SPEC:LO:HI (repeatable)")
    ap.add_argument("--no-vtk", action="store_true")
    ap.add_argument("--compare", action="append", metavar="BIN_DIR",
                    help="a build's bin/ (repeatable): isorender sequences of each, alternated")
    ap.add_argument("--module-vs-tool", action="store_true",
                    help="the module's calls against the same build's isorender, alternated, no VTK")
    a = ap.parse_args()
    for spec_range in a.volume or DEFAULT_VOLUMES:
        spec, lo, hi = split_volume(spec_range)
        isos = isovalues(lo, hi, a.steps)
        if a.module_vs_tool:
            module_vs_tool(a, spec, isos)
            continue
        if a.compare:
            compare_builds(a, spec, isos)
            continue
        load_s, times, phases = measure_isoplane(os.path.abspath(a.build), spec, isos, a.threads, a.rounds)
        vtk, skipped = (None, "--no-vtk") if a.no_vtk else measure_vtk(spec, isos, a.threads)
        peer = {}
        for iso in isos:
            row = dict(bench="iso_sweep", volume=spec, iso=iso, threads=a.threads)
            for name in PIPELINES:
                row[f"{name}_s"] = statistics.median(times[name][iso])
                for k in PHASES:
                    row[f"{name}_{k}"] = statistics.median(phases[name][iso][k])
            if vtk:
                v = vtk[min(vtk, key=lambda k: abs(k - iso))]
                peer[iso] = v["extract_s"] + v["first_render_s"]
                row.update(vtk_extract_s=v["extract_s"], vtk_first_render_s=v["first_render_s"],
                           vtk_s=peer[iso], triangles=v["triangles"])
            emit(row)
        summary = dict(bench="iso_sweep", volume=spec, summary=True, isovalues=len(isos), rounds=a.rounds,
                       threads=a.threads, load_s=load_s)
        for name in PIPELINES:
            med = statistics.median(statistics.median(times[name][iso]) for iso in isos)
            summary[f"{name}_median_s"] = med
            if peer:
                summary[f"{name}_vs_vtk"] = statistics.median(peer[iso] / statistics.median(times[name][iso])
                                                              for iso in isos)
        if peer:
            summary["vtk_median_s"] = statistics.median(peer.values())
        else:
            summary["vtk_skipped"] = skipped
        emit(summary)


if __name__ == "__main__":
    main()
