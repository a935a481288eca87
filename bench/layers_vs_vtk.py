#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The layered scenes' speed against the polygonal peer: a new layered scene and turning it.

    /usr/bin/python3 bench/layers_vs_vtk.py [--bin build/bin] [--tables DIR] [--threads 2]
        [--rounds 3] [--frames 8] [--only TAG ...] [--no-peer]

Per scene (translucent skin over opaque bone on headsq from two views at scale 2; the engine's
block over its inserts), in rounds that alternate the two sides:
- isoplane, new scene: one `isorender INPUT --surface ... --view AZ,EL --scale S --threads T
  --stats -o OUT.png` process; `render_s` (the whole render: min-max blocks, plan, entries,
  traversal; not the volume load, the table open or the PNG) and the process's wall and CPU time.
- isoplane, turning: `isorender ... --turntable N --stats` (each layer's surface cells kept from
  the first frame on); the median `render_s` and `traverse_cpu_s` of frames 1 .. N-1, and the
  same turntable with `--rescan` (every frame scans the volume) for comparison.
- VTK (bench/vtk_peer.py under xvfb-run, one process a round for every scene, after its warm-up):
  `extract_s` (both layers' Flying Edges), `first_render_s` (the first depth-peeled render of the
  new meshes), `steady_render_s` (the median of 5 re-renders), back faces culled as isorender
  draws them; the same as process CPU time (every thread, llvmpipe's included): `*_cpu_s`.
One JSON line per round, side and scene, then one summary line per scene with the medians over
the rounds and the ratios: new = VTK (extract_s + first_render_s) / isoplane render_s; turning =
VTK steady_render_s / isoplane's kept-frame render_s; and on CPU time, which a loaded machine
disturbs less: VTK's phases against isoplane's whole new-scene process (volume load, table and PNG
included) and a kept frame's share of the turntable process (its PNG included).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DATA = os.path.normpath(os.path.join(REPO, "..", "shared", "data"))
HEADSQ, ENGINE = f"{DATA}/headsq/headsq.nhdr", f"{DATA}/engine/engine.nhdr"
SKIN, BONE = [500, 0.3, [0.9, 0.7, 0.6]], [1150, 1.0, [0.95, 0.93, 0.85]]
BLOCK, INSERTS = [80, 0.3, [0.9, 0.86, 0.78]], [190, 1.0, [0.3, 0.5, 0.9]]
SCENES = [
    dict(tag="headsq-90", input=HEADSQ, surfaces=[SKIN, BONE], view=[-90, 0], scale=2),
    dict(tag="headsq-30", input=HEADSQ, surfaces=[SKIN, BONE], view=[30, 20], scale=2),
    dict(tag="engine-30", input=ENGINE, surfaces=[BLOCK, INSERTS], view=[30, 20], scale=1),
]


def children_cpu():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def scene_args(scene):
    args = [scene["input"]]
    for iso, opacity, rgb in scene["surfaces"]:
        args += ["--surface", ",".join(str(x) for x in [iso, opacity, *rgb])]
    return args + ["--view", ",".join(map(str, scene["view"])), "--scale", str(scene["scale"])]


def run_isorender(args, scene, extra, out_png):
    cmd = [os.path.join(args.bin, "isorender"), *scene_args(scene), "--threads", str(args.threads), "--stats",
           "--quiet", "-o", out_png, *extra]
    env = dict(os.environ, ISOPLANE_TABLES=args.tables) if args.tables else None
    t0, cpu0 = time.perf_counter(), children_cpu()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall, cpu = time.perf_counter() - t0, children_cpu() - cpu0
    if p.returncode != 0:
        raise SystemExit(f"layers_vs_vtk.py: {' '.join(cmd)} failed: {p.stderr.strip()}")
    frames = [json.loads(line) for line in p.stdout.splitlines() if line.startswith("{")]
    frames = [f for f in frames if "frame" in f]  # not the sequence's closing line
    return frames, wall, cpu


def isoplane_new(args, scene, out_dir):
    frames, wall, cpu = run_isorender(args, scene, [], os.path.join(out_dir, scene["tag"] + ".png"))
    st = frames[0]
    return dict(side="isoplane-new", render_s=st["render_s"], setup_s=st["setup_s"], traverse_s=st["traverse_s"],
                traverse_cpu_s=st["traverse_cpu_s"], blocks_s=st["blocks_s"],
                load_s=st["load_s"], table_s=st["table_s"], write_s=st["write_s"], process_wall_s=wall,
                process_cpu_s=cpu, width=st["width"], height=st["height"])


def isoplane_turn(args, scene, out_dir, rescan):
    extra = ["--turntable", str(args.frames)] + (["--rescan"] if rescan else [])
    frames, wall, cpu = run_isorender(args, scene, extra, os.path.join(out_dir, scene["tag"] + "-turn%d.png"))
    later = [f for f in frames if f["frame"] >= 1]
    return dict(side="isoplane-rescan" if rescan else "isoplane-kept",
                first_render_s=frames[0]["render_s"], surface_cells_s=frames[0].get("surface_cells_s"),
                frame_render_s=statistics.median(f["render_s"] for f in later),
                frame_traverse_cpu_s=statistics.median(f["traverse_cpu_s"] for f in later),
                kept=sorted({f.get("surface_cells_kept") for f in later}), frames=len(frames),
                process_wall_s=wall, process_cpu_s=cpu)


def run_peer(args, out_dir):
    jobs = [dict(input=s["input"], surfaces=s["surfaces"], view=s["view"], scale=s["scale"], threads=args.threads,
                 runs=5, cull=True, tag=s["tag"]) for s in selected(args)]
    path = os.path.join(out_dir, "jobs.json")
    with open(path, "w") as f:
        json.dump(jobs, f)
    cpu0 = children_cpu()
    p = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1400x24", "/usr/bin/python3",
                        os.path.join(HERE, "vtk_peer.py"), "--jobs", path], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"layers_vs_vtk.py: vtk_peer.py failed: {p.stderr.strip()[-2000:]}")
    cpu = children_cpu() - cpu0
    out = {}
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            r = json.loads(line)
            out[r["tag"]] = dict(side="vtk", extract_s=r["extract_s"], first_render_s=r["first_render_s"],
                                 new_s=r["extract_s"] + r["first_render_s"], steady_render_s=r["steady_render_s"],
                                 new_cpu_s=r["extract_cpu_s"] + r["first_render_cpu_s"],
                                 steady_render_cpu_s=r["steady_render_cpu_s"],
                                 triangles=r["triangles"], width=r["width"], height=r["height"],
                                 depth_peeling=r.get("depth_peeling"), process_cpu_s_all_scenes=cpu)
    return out


def selected(args):
    return [s for s in SCENES if not args.only or s["tag"] in args.only]


def median_of(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None]
    return statistics.median(values) if values else None


def summary(tag, rows):
    by = {side: [r for r in rows if r["side"] == side] for side in
          ("isoplane-new", "isoplane-kept", "isoplane-rescan", "vtk")}
    s = dict(summary=tag, rounds=len(by["isoplane-new"]),
             isoplane_new_render_s=median_of(by["isoplane-new"], "render_s"),
             isoplane_new_traverse_cpu_s=median_of(by["isoplane-new"], "traverse_cpu_s"),
             isoplane_new_process_wall_s=median_of(by["isoplane-new"], "process_wall_s"),
             isoplane_new_process_cpu_s=median_of(by["isoplane-new"], "process_cpu_s"),
             isoplane_kept_frame_render_s=median_of(by["isoplane-kept"], "frame_render_s"),
             isoplane_kept_frame_traverse_cpu_s=median_of(by["isoplane-kept"], "frame_traverse_cpu_s"),
             isoplane_rescan_frame_render_s=median_of(by["isoplane-rescan"], "frame_render_s"),
             isoplane_rescan_frame_traverse_cpu_s=median_of(by["isoplane-rescan"], "frame_traverse_cpu_s"))
    # A kept frame's CPU (PNG write included): the turntable's process less the new scene's, per frame.
    kept_cpu, new_cpu = median_of(by["isoplane-kept"], "process_cpu_s"), s["isoplane_new_process_cpu_s"]
    frames = median_of(by["isoplane-kept"], "frames")
    if kept_cpu is not None and new_cpu is not None and frames and frames > 1:
        s["isoplane_kept_frame_cpu_s_with_png"] = (kept_cpu - new_cpu) / (frames - 1)
    if by["vtk"]:
        s.update(vtk_new_s=median_of(by["vtk"], "new_s"), vtk_extract_s=median_of(by["vtk"], "extract_s"),
                 vtk_first_render_s=median_of(by["vtk"], "first_render_s"),
                 vtk_steady_render_s=median_of(by["vtk"], "steady_render_s"),
                 vtk_new_cpu_s=median_of(by["vtk"], "new_cpu_s"),
                 vtk_steady_render_cpu_s=median_of(by["vtk"], "steady_render_cpu_s"))
        s["new_ratio"] = s["vtk_new_s"] / s["isoplane_new_render_s"]
        s["turning_ratio"] = s["vtk_steady_render_s"] / s["isoplane_kept_frame_render_s"]
        s["new_cpu_ratio_whole_process"] = s["vtk_new_cpu_s"] / new_cpu
        if "isoplane_kept_frame_cpu_s_with_png" in s:
            s["turning_cpu_ratio_with_png"] = s["vtk_steady_render_cpu_s"] / s["isoplane_kept_frame_cpu_s_with_png"]
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=8, help="turntable frames (the first collects the cells)")
    ap.add_argument("--only", nargs="*", help="scene tags (" + ", ".join(s["tag"] for s in SCENES) + ")")
    ap.add_argument("--no-peer", action="store_true", help="isoplane only")
    args = ap.parse_args()
    rows = {s["tag"]: [] for s in selected(args)}
    with tempfile.TemporaryDirectory() as out_dir:
        for rnd in range(1, args.rounds + 1):
            # Alternated: the peer first in odd rounds, isoplane first in even ones.
            order = ["peer", "isoplane"] if rnd % 2 else ["isoplane", "peer"]
            for side in order:
                if side == "peer" and not args.no_peer:
                    for tag, r in run_peer(args, out_dir).items():
                        r.update(round=rnd, scene=tag)
                        rows[tag].append(r)
                        print(json.dumps(r), flush=True)
                elif side == "isoplane":
                    for scene in selected(args):
                        for r in (isoplane_new(args, scene, out_dir), isoplane_turn(args, scene, out_dir, False),
                                  isoplane_turn(args, scene, out_dir, True)):
                            r.update(round=rnd, scene=scene["tag"])
                            rows[scene["tag"]].append(r)
                            print(json.dumps(r), flush=True)
    for tag, r in rows.items():
        print(json.dumps(summary(tag, r)), flush=True)


if __name__ == "__main__":
    sys.exit(main())
