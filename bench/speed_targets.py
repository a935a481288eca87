#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Every speed target of the renderer in one alternated run, both pipelines, one or two builds
(docs/results/2026-12-24-speed-targets.md).

    bench/speed_targets.py [--new-bin DIR] [--old-bin DIR] [--tables DIR] [--quick] [--rounds N]
                           [--runs K] [--frames N] [--turntable-rounds N] [--no-peer] [--out DIR]
    bench/speed_targets.py --summarize OUTPUT   (the report again from an earlier run's lines)

The targets (medians over rounds; each round runs the builds in turn, the order reversed every
other round, so that a change of the machine's load falls on both):
- ratio:      default / --paper render_s of a warm new view, within a round (render_bench --skip-only --threads 2
              --view 30,20, azimuth turned by 7 degrees per image) on sphere 512 at 127.5, engine
              at 80, bonsai at 40; target <= 1.25;
- vs_fe:      sphere 512, 2 threads: (VTK vtkFlyingEdges3D + first render of the new mesh, 2 SMP
              threads, the median of three in one process) / isoplane's warm new view render_s;
              target >= 20 (both pipelines shown, the default judged);
- turntable:  isorender --turntable N of sphere 512 with PNGs, 2 threads (bench/turntable_race.py's
              command: frames_per_s) / VTK's steady re-render of its Flying Edges mesh over
              azimuths spread over the same turn (Render() alone; --peer-turntable-frames of them,
              120 by default) in the same round; target >= 8 for the default;
- cells:      engine at 80, one thread, --no-skip: surface cells per CPU second of the traversal
              (render_bench's surface_cells_per_cpu_s, warm new view; per wall second beside it);
              target >= 20 M.
The peer (python3-vtk9 under xvfb-run, bench/vtk_peer.py's camera, lighting and material) runs
once per round and is the same for both builds; without it (or with --no-peer) vs_fe and
turntable are reported without a ratio. --instructions adds callgrind's count of engine 80's
traversal instructions per warm frame (bench/cost_model.py), per build and pipeline: exact, so
it compares two builds on a loaded machine where no time can. The ratios to the peer are medians over rounds of the
ratio within a round, since the load of a shared machine changes between rounds. Prints one
JSON line per measurement, one per target and build, then a Markdown table. --quick: 2 rounds, 5 images per kind, one 60-frame turntable
per build and pipeline, VTK's re-render over 30 azimuths. The run time follows the machine's
load: docs/results/2026-12-24-speed-targets.md gives it measured.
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
REPO = os.path.dirname(HERE)
DATA = os.path.join(os.path.dirname(REPO), "shared", "data")
sys.path.insert(0, HERE)
import cost_model  # noqa: E402  (traversal_instructions: callgrind's count)
import turntable_race  # noqa: E402  (run_isoplane: the turntable command and its figures)

SPHERE = ("builtin:sphere:512", 127.5)
RATIO_SCENES = {
    "sphere512": SPHERE,
    "engine80": (os.path.join(DATA, "engine", "engine.nhdr"), 80.0),
    "bonsai40": (os.path.join(DATA, "bonsai", "bonsai.nhdr"), 40.0),
}
PIPELINES = {"default": [], "paper": ["--paper"]}
VIEW = "30,20"
TARGETS = dict(ratio=("<=", 1.25), vs_fe=(">=", 20.0), turntable=(">=", 8.0), cells=(">=", 20e6),
               instructions=None)  # a figure to compare builds by, without a goal


def run_json(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"speed_targets.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]


def warm_new_view(args, bin_dir, spec, iso, pipeline, threads, skip):
    """render_bench's warm new views of one process: medians of render_s, traverse_cpu_s and the
    surface cell rates."""
    cmd = [os.path.join(bin_dir, "render_bench"), "--tables", args.tables, "--threads", str(threads),
           "--runs", str(args.runs), "--view", VIEW, "--skip-only" if skip else "--no-skip-only",
           *PIPELINES[pipeline], f"{spec}:{iso!r}"]
    rows = [r for r in run_json(cmd) if r.get("bench") == "render" and r.get("case") == "warm-new-view"]
    med = lambda key: statistics.median(r[key] for r in rows)
    return dict(render_s=med("render_s"), traverse_cpu_s=med("traverse_cpu_s"),
                surface_cells_per_s=med("surface_cells_per_s"), surface_cells_per_cpu_s=med("surface_cells_per_cpu_s"),
                surface_cells=med("surface_cells"), command=" ".join(cmd))


def turntable(args, bin_dir, pipeline):
    ns = argparse.Namespace(bin=bin_dir, tables=args.tables, input=SPHERE[0], iso=SPHERE[1], frames=args.frames,
                            view=VIEW, threads=2, out=args.out)
    row = turntable_race.run_isoplane(ns, pipeline)
    return dict(frames_per_s=row["frames_per_s"], render_frames_per_s=row["render_frames_per_s"],
                process_s=row["process_s"], command=row["command"])


def peer_available():
    if not shutil.which("xvfb-run") or not os.path.exists("/usr/bin/python3"):
        return False
    return subprocess.run(["/usr/bin/python3", "-c", "import vtk, numpy"], capture_output=True).returncode == 0


def run_peer(args, frames):
    """The VTK side in its own Xvfb; frames 0: no turntable."""
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", "/usr/bin/python3", os.path.abspath(__file__),
           "--peer-side", "--peer-frames", str(frames), "--out", args.out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"speed_targets.py: the VTK side failed ({p.returncode}):\n{p.stderr}")
    return json.loads([l for l in p.stdout.splitlines() if l.startswith("{")][-1])


def peer_side(args):
    """Inside Xvfb with Debian's Python: three Flying Edges + first renders of sphere 512, then
    (--peer-frames > 0) the steady re-render of a mesh over the turntable's azimuths."""
    import vtk  # noqa: E402
    import vtk_peer  # noqa: E402

    peer = vtk_peer.Peer(0)
    races = [peer.run(dict(input=SPHERE[0], iso=SPHERE[1], view=[30.0, 20.0], threads=2, runs=0)) for _ in range(3)]
    fe_first = [r["extract_s"] + r["first_render_s"] for r in races]
    result = dict(side="vtk", fe_first_render_s=statistics.median(fe_first), fe_first_render_all_s=fe_first,
                  extract_s=statistics.median(r["extract_s"] for r in races),
                  first_render_s=statistics.median(r["first_render_s"] for r in races),
                  triangles=races[-1]["triangles"], frames=args.peer_frames, steady_render_frames_per_s=None,
                  threads=2, vtk_version=vtk.vtkVersion.GetVTKVersion())
    if args.peer_frames > 0:
        result["steady_render_frames_per_s"] = peer_turntable(peer, args.peer_frames)
    print(json.dumps(result), flush=True)


def peer_turntable(peer, frames):
    """Frames per second of VTK re-rendering one mesh of sphere 512 for `frames` azimuths."""
    import vtk_peer  # noqa: E402

    image, dims, spacing = peer.volume(SPHERE[0])
    mesh, _ = vtk_peer.extract_flying_edges(image, SPHERE[1], 2)
    renderer = vtk_peer.make_renderer(mesh, True)
    peer.window.AddRenderer(renderer)
    az0, el = (float(x) for x in VIEW.split(","))
    cams = [vtk_peer.make_camera(dims, spacing, view=(az0 + 360.0 * k / frames, el)) for k in range(frames)]

    def show(cam):
        peer.window.SetSize(cam["width"], cam["height"])
        vtk_peer.set_vtk_camera(renderer, cam)

    show(cams[0])
    peer.window.Render()  # the mesh's upload, not part of the steady re-render
    t0 = time.perf_counter()
    for cam in cams:
        show(cam)
        peer.window.Render()
    return frames / (time.perf_counter() - t0)


def measure_build(args, build, bin_dir, round_index):
    """One round of one build: every isoplane measurement, each printed as it finishes."""
    rows = []

    def emit(kind, **row):
        row = dict(bench="speed_targets", round=round_index, build=build, kind=kind, **row)
        print(json.dumps(row), flush=True)
        rows.append(row)

    for scene, (spec, iso) in RATIO_SCENES.items():
        for pipeline in PIPELINES:
            emit("warm_new_view", scene=scene, pipeline=pipeline, threads=2,
                 **warm_new_view(args, bin_dir, spec, iso, pipeline, 2, True))
    for pipeline in PIPELINES:
        emit("engine_no_skip", scene="engine80", pipeline=pipeline, threads=1,
             **warm_new_view(args, bin_dir, *RATIO_SCENES["engine80"], pipeline, 1, False))
    if round_index < args.turntable_rounds:
        for pipeline in PIPELINES:
            emit("turntable", scene="sphere512", pipeline=pipeline, threads=2, frames=args.frames,
                 **turntable(args, bin_dir, pipeline))
    return rows


def median_of(rows, kind, key, **match):
    vals = [r[key] for r in rows if r["kind"] == kind and all(r.get(k) == v for k, v in match.items())]
    return statistics.median(vals) if vals else None


def paired_ratio(rows, peers, peer_key, kind, key, invert, **match):
    """The median over rounds of VTK's figure over isoplane's measured in the same round (the
    machine's load changes between rounds, and the peer runs right after the builds of a round);
    invert: isoplane's figure over VTK's (rates rather than times)."""
    ratios = []
    for peer in peers:
        if peer.get(peer_key) is None:
            continue
        mine = median_of(rows, kind, key, round=peer["round"], **match)
        if mine:
            ratios.append(mine / peer[peer_key] if invert else peer[peer_key] / mine)
    return statistics.median(ratios) if ratios else None


def targets(rows, peers, builds):
    """One line per target, build and pipeline: the figure, the target and whether it is met."""
    out = []

    def vtk(key):
        vals = [p[key] for p in peers if p.get(key) is not None]
        return statistics.median(vals) if vals else None

    for build in builds:
        m = lambda kind, key, **k: median_of(rows, kind, key, build=build, **k)
        for scene in RATIO_SCENES:
            d, p = m("warm_new_view", "render_s", scene=scene, pipeline="default"), \
                m("warm_new_view", "render_s", scene=scene, pipeline="paper")
            rounds = sorted({r["round"] for r in rows if r["build"] == build})
            per_round = [m("warm_new_view", "render_s", scene=scene, pipeline="default", round=k)
                         / m("warm_new_view", "render_s", scene=scene, pipeline="paper", round=k) for k in rounds]
            out.append(dict(target="ratio", build=build, scene=scene, pipeline="default/paper",
                            value=statistics.median(per_round), default_ms=1e3 * d, paper_ms=1e3 * p))
        for pipeline in PIPELINES:
            t, fe = m("warm_new_view", "render_s", scene="sphere512", pipeline=pipeline), vtk("fe_first_render_s")
            value = paired_ratio(rows, peers, "fe_first_render_s", "warm_new_view", "render_s", False,
                                 build=build, scene="sphere512", pipeline=pipeline)
            out.append(dict(target="vs_fe", build=build, scene="sphere512", pipeline=pipeline, value=value,
                            isoplane_ms=1e3 * t, vtk_fe_first_render_ms=fe and 1e3 * fe))
        for pipeline in PIPELINES:
            f, v = m("turntable", "frames_per_s", pipeline=pipeline), vtk("steady_render_frames_per_s")
            value = paired_ratio(rows, peers, "steady_render_frames_per_s", "turntable", "frames_per_s", True,
                                 build=build, pipeline=pipeline)
            out.append(dict(target="turntable", build=build, scene="sphere512", pipeline=pipeline, value=value,
                            isoplane_frames_per_s=f, vtk_steady_frames_per_s=v))
        for pipeline in PIPELINES:
            out.append(dict(target="cells", build=build, scene="engine80", pipeline=pipeline,
                            value=m("engine_no_skip", "surface_cells_per_cpu_s", pipeline=pipeline),
                            surface_cells_per_wall_s=m("engine_no_skip", "surface_cells_per_s", pipeline=pipeline)))
        for pipeline in PIPELINES:
            n = m("instructions", "instructions_per_frame", pipeline=pipeline)
            if n is not None:
                out.append(dict(target="instructions", build=build, scene="engine80", pipeline=pipeline, value=n))
    for row in out:
        if TARGETS[row["target"]] is None:
            row["goal"], row["met"] = "-", None
            continue
        op, goal = TARGETS[row["target"]]
        row["goal"] = f"{op} {goal:g}"
        row["met"] = None if row["value"] is None else (row["value"] <= goal if op == "<=" else row["value"] >= goal)
    return out


def count_instructions(args, builds):
    """callgrind's instructions per warm frame of engine 80 (one thread, skipping), per build and
    pipeline: exact, so one count per build, and the one figure a loaded machine does not move."""
    rows = []
    for build, bin_dir in builds:
        ns = argparse.Namespace(bin=bin_dir, tables=args.tables)
        for pipeline in PIPELINES:
            pair = (cost_model.traversal_instructions(ns, "engine80", pipeline, 3)
                    - cost_model.traversal_instructions(ns, "engine80", pipeline, 2))
            row = dict(bench="speed_targets", round=0, build=build, kind="instructions", scene="engine80",
                       pipeline=pipeline, instructions_per_frame=pair / 2)
            print(json.dumps(row), flush=True)
            rows.append(row)
    return rows


def fmt(v):
    if v is None:
        return "-"
    return f"{v / 1e6:.2f} M" if abs(v) >= 1e5 else f"{v:.3g}"


def markdown(lines):
    out = ["| target | scene | pipeline | build | value | goal | met | detail |", "|---|---|---|---|---|---|---|---|"]
    skip = {"target", "scene", "pipeline", "build", "value", "goal", "met"}
    for r in lines:
        detail = ", ".join(f"{k} {fmt(v)}" for k, v in r.items() if k not in skip)
        met = "-" if r["met"] is None else ("yes" if r["met"] else "no")
        out.append(f"| {r['target']} | {r['scene']} | {r['pipeline']} | {r['build']} | {fmt(r['value'])} | "
                   f"{r['goal']} | {met} | {detail} |")
    return "\n".join(out)


def report(rows, peers, builds):
    lines = targets(rows, peers, builds)
    for line in lines:
        print(json.dumps(dict(bench="speed_target", **line)), flush=True)
    print(markdown(lines))


def summarize(path):
    """The report of an earlier run from its output's measurement and peer lines."""
    rows, peers = [], []
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                if not line.startswith("{"):
                    continue
                try:
                    j = json.loads(line)
                except ValueError as e:
                    raise SystemExit(f"speed_targets.py: {path}:{n}: not a JSON line ({e})")
                if j.get("bench") == "speed_targets":
                    rows.append(j)
                elif j.get("side") == "vtk":
                    peers.append(j)
    except OSError as e:
        raise SystemExit(f"speed_targets.py: {path}: {e.strerror}")
    if not rows:
        raise SystemExit(f"speed_targets.py: {path}: no measurement lines (\"bench\": \"speed_targets\")")
    builds = list(dict.fromkeys(r["build"] for r in rows))
    report(rows, peers, builds)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--new-bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--old-bin", help="a second build to alternate with --new-bin")
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES", os.path.join(REPO, "tables", "generated")))
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--runs", type=int, default=9, help="render_bench --runs (warm images per kind + 1)")
    ap.add_argument("--frames", type=int, default=360, help="turntable frames")
    ap.add_argument("--turntable-rounds", type=int, default=2, help="the first N rounds also run the turntables")
    ap.add_argument("--peer-turntable-frames", type=int, default=120,
                    help="VTK's steady re-render is timed over this many azimuths spread over the whole turn "
                         "(at most --frames): its rate per frame does not depend on the count, its run time does")
    ap.add_argument("--quick", action="store_true",
                    help="--rounds 2 --runs 5 --frames 60 --turntable-rounds 1 --peer-turntable-frames 30")
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--instructions", action="store_true",
                    help="also count engine 80's instructions per warm frame per build with callgrind (valgrind)")
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "speed_targets"),
                    help="folder for the turntables' PNGs (default: $TMPDIR/isoplane-bench/speed_targets)")
    ap.add_argument("--summarize", metavar="FILE",
                    help="measure nothing: the targets and the table from the JSON lines of an earlier run's output")
    ap.add_argument("--peer-side", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--peer-frames", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.quick:
        args.rounds, args.runs, args.frames, args.turntable_rounds = 2, 5, 60, 1
        args.peer_turntable_frames = min(args.peer_turntable_frames, 30)
    for name in ("rounds", "runs", "frames", "peer_turntable_frames"):
        if getattr(args, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1")
    return args


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.peer_side:
        peer_side(args)
        return
    if args.summarize:
        summarize(args.summarize)
        return
    builds = [("new", args.new_bin)] + ([("old", args.old_bin)] if args.old_bin else [])
    for name, d in builds:
        for tool in ("render_bench", "isorender"):
            if not os.access(os.path.join(d, tool), os.X_OK):
                raise SystemExit(f"speed_targets.py: {os.path.join(d, tool)}: no such program ({name} build)")
    for scene, (spec, _) in RATIO_SCENES.items():
        if not spec.startswith("builtin:") and not os.path.exists(spec):
            raise SystemExit(f"speed_targets.py: {spec}: no such volume (scene {scene})")
    use_peer = not args.no_peer and peer_available()
    rows, peers, t0 = [], [], time.perf_counter()
    # The machine's load decides how far wall times can be trusted: recorded at both ends.
    print(json.dumps(dict(bench="speed_targets_machine", at="start", load_average=os.getloadavg(),
                          cpus=os.cpu_count())), flush=True)
    for k in range(args.rounds):
        for name, d in (builds if k % 2 == 0 else builds[::-1]):
            rows += measure_build(args, name, d, k)
        if use_peer:
            peer = run_peer(args, min(args.frames, args.peer_turntable_frames) if k < args.turntable_rounds else 0)
            peer["round"] = k
            print(json.dumps(peer), flush=True)
            peers.append(peer)
    if args.instructions:
        if not shutil.which("valgrind"):
            raise SystemExit("speed_targets.py: --instructions needs valgrind (apt-get install valgrind)")
        rows += count_instructions(args, builds)
    print(json.dumps(dict(bench="speed_targets_machine", at="end", load_average=os.getloadavg(),
                          seconds=time.perf_counter() - t0)), flush=True)
    report(rows, peers, [b[0] for b in builds])
    print(f"\n{args.rounds} rounds, {time.perf_counter() - t0:.0f} s; peer: {'yes' if peers else 'no'}")


if __name__ == "__main__":
    main()
