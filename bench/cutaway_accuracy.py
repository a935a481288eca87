#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Cut-away images against the reference, for an old and a new build, each scene beside the uncut
image of the same volume and view: the target "clip/crop images at least as good as unclipped".
One JSON line per scene (old and new PSNR, SSIM and hole pixels, the uncut PSNR of its view), then
one summary line (how many rose, fell, stayed; how many stay below their uncut figure, and which).

    /usr/bin/python3 bench/cutaway_accuracy.py [--old DIR] [--new DIR] [--reference DIR]
        [--table] [--random N] [--seed S] [--threads 2] [--keep DIR]
    /usr/bin/python3 bench/cutaway_accuracy.py --summarize OUT.jsonl

Per scene, with BIN/isorender of each build and the reference build's isoref and isocompare:

    isorender IN --iso ISO CUT --threads T -o iso.png
    isoref IN --iso ISO CUT --normals central --threads T -o ref.png
    isocompare --json --quiet ref.png iso.png

--table: the 20 scenes of docs/results/2026-12-25-cutaway-rims-2.md and the crop-corner slit of
its wider sweep. --random N: N scenes drawn with --seed from the spheres of 64 and 256, the
engine and the bonsai: random views, crops (bounds on and between sample planes), oblique clip
planes through the volume's middle part, a crop and a clip together, each with or without --cap.
"""
import argparse
import json
import os
import random
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data"))
ENGINE = (f"{DATA}/engine/engine.nhdr", "80", (256, 256, 128))
BONSAI = (f"{DATA}/bonsai/bonsai.nhdr", "40", (256, 256, 256))
SPHERE64 = ("builtin:sphere:64", "127.5", (64, 64, 64))
SPHERE128 = ("builtin:sphere:128", "127.5", (128, 128, 128))
SPHERE256 = ("builtin:sphere:256", "127.5", (256, 256, 256))

# (volume, view or None for the default, cut arguments)
TABLE = [
    (ENGINE, None, "--clip 1,0,0,128"),
    (ENGINE, None, "--clip 1,0,0,128 --cap"),
    (ENGINE, None, "--clip 0.6,0.5,0.62,150"),
    (ENGINE, None, "--clip 0.6,0.5,0.62,150 --cap"),
    (ENGINE, None, "--crop 0:127,0:127,0:63"),
    (ENGINE, None, "--crop 127:255,127:255,63:127"),
    (ENGINE, None, "--crop 0:127,0:127,0:63 --cap"),
    (SPHERE256, None, "--clip 1,0,0,127.5"),
    (SPHERE256, None, "--crop 20:200,40:230.5,0:140"),
    (SPHERE256, None, "--crop 20:200,40:230.5,0:140 --cap"),
    (SPHERE256, "100,60", "--crop 20:200,40:230.5,0:140"),
    (BONSAI, None, "--crop 0:127,0:127,0:127"),
    (SPHERE128, None, "--crop 10:100,20:115.25,0:70"),
    (SPHERE64, None, "--crop 5:50,10:57.5,0:35"),
    (SPHERE256, "200,-30", "--crop 20:200,40:230.5,0:140"),
    (SPHERE256, None, "--crop 30:180,50:210,20:150"),
    (ENGINE, None, "--crop 0:127,127:255,0:63"),
    (BONSAI, None, "--crop 127:255,0:127,127:255"),
    (SPHERE64, "200,-30", "--crop 10:58,0:40,0:63"),
]


def emit(obj):
    print(json.dumps(obj), flush=True)


def view_args(view):
    return ["--view", view] if view else []


def bound(rng, lo, hi):
    """A crop bound in [lo, hi]: on a sample plane, or a quarter or a half between two."""
    return rng.randint(lo, hi) + rng.choice([0, 0, 0.25, 0.5])


def fmt(x):
    return f"{x:g}"


def random_cut(rng, dims):
    kind = rng.choice(["crop", "crop", "clip", "both"])
    parts = []
    if kind in ("crop", "both"):
        ranges = []
        for n in dims:
            top = n - 1
            lo = min(bound(rng, 0, int(0.4 * top)), top - 1)
            hi = min(bound(rng, int(0.6 * top), top), top)
            ranges.append(f"{fmt(lo)}:{fmt(hi)}")
        parts.append("--crop " + ",".join(ranges))
    if kind in ("clip", "both"):
        n = [rng.uniform(-1, 1) for _ in range(3)]
        length = sum(c * c for c in n) ** 0.5 or 1.0
        n = [round(c / length, 3) for c in n]
        centre = [(d - 1) / 2 for d in dims]
        reach = 0.25 * sum(abs(c) * (d - 1) / 2 for c, d in zip(n, dims))
        d = sum(c * x for c, x in zip(n, centre)) + rng.uniform(-reach, reach)
        parts.append(f"--clip {','.join(fmt(c) for c in n)},{d:.2f}")
    if rng.random() < 0.3:
        parts.append("--cap")
    return " ".join(parts)


def random_scenes(count, seed):
    rng = random.Random(seed)
    volumes = [SPHERE64] * 7 + [SPHERE256] * 5 + [ENGINE] * 4 + [BONSAI] * 4
    out = []
    for _ in range(count):
        vol = rng.choice(volumes)
        view = f"{rng.randrange(0, 360, 5)},{rng.randrange(-60, 65, 5)}"
        out.append((vol, view, random_cut(rng, vol[2])))
    return out


class Runner:
    def __init__(self, args, tmp):
        self.args, self.tmp, self.uncut = args, tmp, {}

    def run(self, argv):
        env = dict(os.environ, ISOPLANE_TABLES=self.args.tables)
        subprocess.run(argv, check=True, capture_output=True, env=env)

    def compare(self, ref, img):
        out = subprocess.run([os.path.join(self.args.reference, "isocompare"), "--json", "--quiet", ref, img],
                             check=True, capture_output=True, text=True).stdout
        return json.loads(out)

    def images(self, vol, view, cut, tag):
        spec = [vol[0], "--iso", vol[1]] + view_args(view) + cut.split() + ["--threads", str(self.args.threads)]
        ref = os.path.join(self.tmp, f"{tag}-ref.png")
        self.run([os.path.join(self.args.reference, "isoref")] + spec + ["--normals", "central", "-o", ref])
        figures = {}
        for build in ("old", "new"):
            img = os.path.join(self.tmp, f"{tag}-{build}.png")
            self.run([os.path.join(getattr(self.args, build), "isorender")] + spec + ["-o", img])
            figures[build] = self.compare(ref, img)
        return figures

    def uncut_psnr(self, vol, view):
        key = (vol[0], view)
        if key not in self.uncut:
            self.uncut[key] = self.images(vol, view, "", "uncut")["new"]["psnr"]
        return self.uncut[key]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--old", default="/work/base29/bin")
    p.add_argument("--new", default=os.path.normpath(os.path.join(HERE, "..", "build", "bin")))
    p.add_argument("--reference", default=None, help="the bin folder of isoref and isocompare (default --old)")
    p.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES", "/work/main/tables/generated"))
    p.add_argument("--table", action="store_true")
    p.add_argument("--random", type=int, default=0)
    p.add_argument("--seed", type=int, default=25)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--keep", default=None, help="keep the images in this folder")
    p.add_argument("--summarize", default=None, metavar="FILE",
                   help="print the summary line of the scene lines of FILE (an earlier run's output) only")
    args = p.parse_args()
    if args.summarize:
        with open(args.summarize) as f:
            emit(summary([json.loads(line) for line in f if '"summary"' not in line]))
        return
    args.reference = args.reference or args.old
    scenes = [("table", s) for s in TABLE] if args.table else []
    scenes += [("random", s) for s in random_scenes(args.random, args.seed)]
    tmp_owner = None if args.keep else tempfile.TemporaryDirectory()
    tmp = args.keep or tmp_owner.name
    os.makedirs(tmp, exist_ok=True)
    runner = Runner(args, tmp)
    rows = []
    for i, (source, (vol, view, cut)) in enumerate(scenes):
        f = runner.images(vol, view, cut, f"s{i}")
        row = {"scene": i, "source": source, "volume": vol[0].replace(DATA + "/", ""), "iso": vol[1],
               "view": view or "30,20", "cut": cut, "uncut_psnr": round(runner.uncut_psnr(vol, view), 3)}
        for build in ("old", "new"):
            for k in ("psnr", "ssim", "hole_pixels", "silhouette_mismatch"):
                v = f[build][k]
                row[f"{build}_{k}"] = round(v, 4) if isinstance(v, float) else v
        rows.append(row)
        emit(row)
    emit(summary(rows))


def summary(rows):
    """The summary line of the scenes' rows; a PSNR of null (identical colour) counts as infinite."""
    def db(r, key):
        return float("inf") if r[key] is None else r[key]
    below = [r for r in rows if db(r, "new_psnr") < db(r, "uncut_psnr")]
    return {"summary": True, "scenes": len(rows),
            "rose": sum(db(r, "new_psnr") > db(r, "old_psnr") for r in rows),
            "fell": sum(db(r, "new_psnr") < db(r, "old_psnr") for r in rows),
            "same": sum(db(r, "new_psnr") == db(r, "old_psnr") for r in rows),
            "below_uncut_old": sum(db(r, "old_psnr") < db(r, "uncut_psnr") for r in rows),
            "below_uncut_new": len(below), "below": [r["scene"] for r in below]}


if __name__ == "__main__":
    main()
