#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The scene features against the polygonal peer: translucent layers, cut-aways and the
perspective camera, each drawn by the reference ray caster (isoref) and by VTK (bench/vtk_peer.py:
Flying Edges meshes, depth peeling, clipping planes, a perspective vtkCamera) on the same pixel
grid, scored with isocompare against the reference. One JSON line per scene: the peer's PSNR and
SSIM against the reference (colour and alpha), its timings (extract_s: every layer's Flying Edges;
first_render_s: the first, depth-peeled render of the new meshes; steady_render_s: a re-render),
medians over --rounds processes, and the reference's own time.

    /usr/bin/python3 bench/features_vs_vtk.py [--build build] [--threads 2] [--rounds 3]
        [--rays 4] [--max-peels 4] [--only TAG ...] [--keep DIR]

The reference uses central-difference normals (VTK's normals; docs/design/reference.md). A peer
that culls back faces is scored against `isoref --front-only`; one that draws both sides (as
ParaView does for translucent surfaces) against the default reference, which composites every
crossing. --keep DIR keeps both images of each scene (TAG-ref.png, TAG-vtk.png).
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data"))
ENGINE, HEADSQ = f"{DATA}/engine/engine.nhdr", f"{DATA}/headsq/headsq.nhdr"

# Each scene: the volume, the scene's keys (vtk_peer.py's job keys) and whether the peer culls.
SKIN, BONE = [500, 0.3, [0.9, 0.7, 0.6]], [1150, 1.0, [0.95, 0.93, 0.85]]
BLOCK, INSERTS = [80, 0.3, [0.9, 0.86, 0.78]], [190, 1.0, [0.3, 0.5, 0.9]]
SCENES = [
    dict(tag="headsq-skin-bone", input=HEADSQ, surfaces=[SKIN, BONE], view=[30, 20], scale=2, cull=False),
    dict(tag="headsq-skin-bone-culled", input=HEADSQ, surfaces=[SKIN, BONE], view=[30, 20], scale=2, cull=True),
    dict(tag="engine-layers", input=ENGINE, surfaces=[BLOCK, INSERTS], view=[30, 20], cull=False),
    dict(tag="engine-clip", input=ENGINE, iso=80, clip=[[1, 0, 0, 128]], view=[20, 25], cull=True),
    dict(tag="engine-crop-eighth", input=ENGINE, iso=80, crop=[[0, 127], [0, 127], [0, 63]], view=[30, 20], cull=True),
    dict(tag="engine-perspective", input=ENGINE, iso=80, eye=[330, -160, 220], look_at=[128, 128, 64], fov=40,
         size=[512, 512], cull=True),
    dict(tag="sphere256-perspective", input="builtin:sphere:256", iso=127.5, eye=[480, 330, 300],
         look_at=[127.5, 127.5, 127.5], fov=40, size=[512, 512], cull=True),
    # The orthographic views along the perspective views' axes, for their figures side by side.
    dict(tag="engine-orthographic", input=ENGINE, iso=80, view_dir=[-202, 288, -156], cull=True),
    dict(tag="sphere256-orthographic", input="builtin:sphere:256", iso=127.5, view_dir=[-352.5, -202.5, -172.5],
         cull=True),
    dict(tag="sphere256-eye-inside", input="builtin:sphere:256", iso=127.5, eye=[150, 120, 135],
         look_at=[0, 40, 127.5], fov=90, size=[512, 512], cull=False),
]


def isoref_args(scene):
    args = []
    for iso, opacity, rgb in scene.get("surfaces", []):
        args += ["--surface", ",".join(str(x) for x in [iso, opacity, *rgb])]
    if "iso" in scene:
        args += ["--iso", str(scene["iso"])]
    for plane in scene.get("clip", []):
        args += ["--clip", ",".join(str(x) for x in plane)]
    if "crop" in scene:
        args += ["--crop", ",".join(f"{lo}:{hi}" for lo, hi in scene["crop"])]
    if "eye" in scene:
        args += ["--eye", ",".join(map(str, scene["eye"])), "--look-at", ",".join(map(str, scene["look_at"])),
                 "--fov", str(scene["fov"]), "--size", "x".join(map(str, scene["size"]))]
    elif "view_dir" in scene:
        args += ["--view-dir", ",".join(map(str, scene["view_dir"]))]
    else:
        args += ["--view", ",".join(map(str, scene["view"])), "--scale", str(scene.get("scale", 1))]
    return args + ([] if not scene["cull"] else ["--front-only"])


def run_reference(build, scene, rays, threads, out_dir):
    raw, png = os.path.join(out_dir, scene["tag"] + "-ref.rgba"), os.path.join(out_dir, scene["tag"] + "-ref.png")
    cmd = [os.path.join(build, "bin", "isoref"), scene["input"], *isoref_args(scene), "--normals", "central",
           "--rays", str(rays), "--threads", str(threads), "--raw-out", raw, "-o", png, "--stats"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return raw, json.loads(out.stdout.strip().splitlines()[-1])["render_s"]


def run_peer(scenes, threads, rounds, out_dir, max_peels):
    """Per tag: the peer's result lines of each round (one process per round, scenes in turn)."""
    results = {s["tag"]: [] for s in scenes}
    for rnd in range(rounds):
        jobs = []
        for s in scenes:
            job = {k: v for k, v in s.items() if k != "tag"}
            job.update(threads=threads, runs=3, tag=s["tag"], max_peels=max_peels)
            if rnd == 0:
                job.update(raw=os.path.join(out_dir, s["tag"] + "-vtk.rgba"), png=os.path.join(out_dir, s["tag"] + "-vtk.png"))
            jobs.append(job)
        path = os.path.join(out_dir, "jobs.json")
        with open(path, "w") as f:
            json.dump(jobs, f)
        out = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1400x24", "/usr/bin/python3",
                              os.path.join(HERE, "vtk_peer.py"), "--jobs", path], capture_output=True, text=True,
                             check=True)
        for line in out.stdout.splitlines():
            r = json.loads(line)
            results[r["tag"]].append(r)
    return results


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rays", type=int, default=4)
    ap.add_argument("--max-peels", type=int, default=4, help="VTK's depth peels (default 4, ParaView's; 0: no limit)")
    ap.add_argument("--only", nargs="*", help="scene tags to run (default: all)")
    ap.add_argument("--keep", help="a folder for the images")
    args = ap.parse_args()
    if not shutil.which("xvfb-run"):
        raise SystemExit("features_vs_vtk.py: xvfb-run is not installed (the peer needs it).")
    scenes = [s for s in SCENES if not args.only or s["tag"] in args.only]
    out_dir = args.keep or tempfile.mkdtemp()
    os.makedirs(out_dir, exist_ok=True)
    peer = run_peer(scenes, args.threads, args.rounds, out_dir, args.max_peels)
    for s in scenes:
        ref_raw, ref_s = run_reference(args.build, s, args.rays, args.threads, out_dir)
        cmp = subprocess.run([os.path.join(args.build, "bin", "isocompare"), ref_raw,
                              os.path.join(out_dir, s["tag"] + "-vtk.rgba"), "--json", "--by-alpha"],
                             capture_output=True, text=True, check=True)
        m = json.loads(cmp.stdout)
        runs = peer[s["tag"]]
        med = {k: statistics.median(r[k] for r in runs) for k in ("extract_s", "first_render_s", "steady_render_s")}
        print(json.dumps(dict(tag=s["tag"], psnr=m["psnr"], psnr_covered=m["psnr_covered"], ssim=m["ssim"],
                              alpha_rmse=m["alpha_rmse"], silhouette_mismatch=m["silhouette_mismatch"],
                              vtk_extract_s=med["extract_s"], vtk_first_render_s=med["first_render_s"],
                              vtk_new_scene_s=med["extract_s"] + med["first_render_s"],
                              vtk_steady_render_s=med["steady_render_s"], triangles=runs[0]["triangles"],
                              width=runs[0]["width"], height=runs[0]["height"], peer_culls=s["cull"],
                              reference_s=ref_s, rays=args.rays, rounds=len(runs), max_peels=args.max_peels,
                              by_alpha=m.get("by_alpha"))), flush=True)


if __name__ == "__main__":
    main()
