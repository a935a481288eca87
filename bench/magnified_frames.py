#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Two builds' frames of magnified headsq scenes, alternated: the traversal CPU of each frame kind.

    /usr/bin/python3 bench/magnified_frames.py --old DIR --new DIR [--tables DIR] [--rounds 5]
        [--frames 8] [--threads 2] [--scale 2]

Scenes (headsq at --scale, where its 3.2-unit cells project to more than 2 pixels and each pixel
of a fragment is shaded on its own): skin 500 at opacity 0.3 over bone 1150 from -90,0 and 30,20,
and the bone alone from -90,0. Per round, scene and build (old, then new, so load drifts hit
both): `isorender INPUT ... --turntable N --stats` with kept surface cells and with `--rescan`.
Per scene, frame kind (kept: frames 1 .. N-1 of the kept turntable; rescan: the same of the
rescanned one; first: frame 0 of the kept one, which also collects the cells) and build, the
median over rounds and frames of `traverse_cpu_s` (CPU time of the traversal over all threads,
which a loaded machine disturbs less than wall time) and of `render_s`, and old / new.
One JSON line per scene and frame kind.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
HEADSQ = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data", "headsq", "headsq.nhdr"))
LAYERS = ["--surface", "500,0.3,0.9,0.7,0.6", "--surface", "1150,1,0.95,0.93,0.85"]
SCENES = {
    "layers-90": LAYERS + ["--view=-90,0"],
    "layers-30": LAYERS + ["--view=30,20"],
    "bone-90": ["--iso", "1150", "--view=-90,0"],
}


def frames_of(args, bin_dir, scene, rescan, out_dir):
    cmd = [os.path.join(bin_dir, "isorender"), args.input, *SCENES[scene], "--scale", str(args.scale),
           "--threads", str(args.threads), "--turntable", str(args.frames), "--stats", "--quiet",
           "-o", os.path.join(out_dir, "frame%d.png")] + (["--rescan"] if rescan else [])
    env = dict(os.environ, ISOPLANE_TABLES=args.tables) if args.tables else None
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise SystemExit(f"magnified_frames.py: {' '.join(cmd)} failed: {p.stderr.strip()}")
    frames = [json.loads(line) for line in p.stdout.splitlines() if line.startswith("{")]
    return [f for f in frames if "frame" in f]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES"))
    ap.add_argument("--input", default=HEADSQ)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--scale", type=float, default=2)
    args = ap.parse_args()
    got = {}
    with tempfile.TemporaryDirectory() as out_dir:
        for _ in range(args.rounds):
            for scene in SCENES:
                for build in ("old", "new"):
                    for rescan in (False, True):
                        frames = frames_of(args, getattr(args, build), scene, rescan, out_dir)
                        kinds = [("rescan" if rescan else "kept", frames[1:])]
                        if not rescan:
                            kinds.append(("first", frames[:1]))
                        for kind, fs in kinds:
                            entry = got.setdefault((scene, kind, build), {"cpu": [], "render": []})
                            entry["cpu"] += [f["traverse_cpu_s"] for f in fs]
                            entry["render"] += [f["render_s"] for f in fs]
    for scene in SCENES:
        for kind in ("first", "kept", "rescan"):
            line = {"scene": scene, "kind": kind, "rounds": args.rounds}
            for measure in ("cpu", "render"):
                old = statistics.median(got[(scene, kind, "old")][measure]) * 1e3
                new = statistics.median(got[(scene, kind, "new")][measure]) * 1e3
                name = "traverse_cpu_ms" if measure == "cpu" else "render_ms"
                line.update({f"{name}_old": round(old, 2), f"{name}_new": round(new, 2),
                             f"{name}_ratio": round(old / new, 3)})
            print(json.dumps(line))


if __name__ == "__main__":
    main()
