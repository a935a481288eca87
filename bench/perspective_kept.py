#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""A perspective turntable's frames drawn from the kept surface cells against the same frames
scanned afresh (--rescan), alternated (docs/results/2026-12-24-perspective-kept.md).

    bench/perspective_kept.py [--bin DIR] [--rounds N] [--frames F] [--threads T] [--instructions]
                              [--data DIR]

Cases: engine at 80 and the built-in sphere 512 at 0.5 with the perspective cameras of
bench/perspective_cost.py (512 x 512), each an isorender --turntable F (the eye orbiting the
look-at point). Each round runs both modes of every case, the order reversed every other round.
Per case and mode: the medians over all rounds of frames 1..F-1 (frame 0 collects the cells) of
render_s (the whole frame), traverse_s and traverse_cpu_s, and the ratio kept / rescanned; the
kept first frame's surface_cells_s. --instructions adds callgrind's counts per frame of a
turntable of 3 (--threads 1, instructions inside Renderer::render*, frame 0 collecting the kept
cells) and the mean of frames 1 and 2, exact on a loaded machine. Prints one JSON line per case, then a Markdown table.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile

from perspective_cases import FIELDS, PERSPECTIVE as CAMERAS, inputs, pair_table

HERE = os.path.dirname(os.path.abspath(__file__))


def turntable(bin_dir, spec, iso, camera, frames, threads, rescan, env):
    with tempfile.TemporaryDirectory() as work:
        cmd = ["nice", os.path.join(bin_dir, "isorender"), spec, "--iso", iso, "--threads", str(threads),
               "--turntable", str(frames), "--stats", "-o", os.path.join(work, "f%d.png")] + camera
        if rescan:
            cmd.append("--rescan")
        out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    lines = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return [d for d in lines if "frame" in d]  # the frames', not the sequence's summary


def instructions(bin_dir, spec, iso, camera, frames, rescan, env):
    """Per frame of the turntable, callgrind's instructions inside Renderer::render* (one profile
    part dumped after each frame's render)."""
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out,
               "--toggle-collect=isoplane::Renderer::render*",
               "--dump-after=isoplane::Renderer::render(isoplane::Table const&, isoplane::RenderOptions const&, "
               "isoplane::Image&, isoplane::RenderStats*, std*",
               os.path.join(bin_dir, "isorender"), spec, "--iso", iso, "--threads", "1", "--quiet",
               "--turntable", str(frames), "-o", os.path.join(work, "f%d.png")] + camera
        if rescan:
            cmd.append("--rescan")
        subprocess.run(cmd, capture_output=True, env=env, check=True)
        counts = []
        for k in range(1, frames + 1):
            text = subprocess.run(["callgrind_annotate", f"{out}.{k}"], capture_output=True, text=True).stdout
            line = next(x for x in text.splitlines() if "PROGRAM TOTALS" in x)
            counts.append(int(line.split()[0].replace(",", "")))
    return counts


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=os.path.join(HERE, "..", "build", "bin"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=8)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--instructions", action="store_true")
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    args = parser.parse_args()
    env = dict(os.environ)
    env.setdefault("ISOPLANE_TABLES", os.path.join(HERE, "..", "tables", "generated"))
    cases = inputs(args.data)
    runs, collect = {}, {}
    for r in range(args.rounds):
        for scene, (spec, iso) in cases.items():
            for rescan in ((False, True) if r % 2 == 0 else (True, False)):
                frames = turntable(args.bin, spec, iso, CAMERAS[scene], args.frames, args.threads, rescan, env)
                mode = "rescanned" if rescan else "kept"
                if not rescan:
                    assert frames[0]["surface_cells_kept"] == "built", frames[0]["surface_cells_kept"]
                    assert all(f["surface_cells_kept"] == "reused" for f in frames[1:])
                    collect.setdefault(scene, []).append(frames[0]["surface_cells_s"])
                runs.setdefault((scene, mode), []).extend(frames[1:])
    rows = []
    for scene, (spec, iso) in cases.items():
        line = {"bench": "perspective_kept", "scene": scene, "threads": args.threads,
                "frames_per_mode": len(runs[(scene, "kept")]),
                "kept_collect_s": round(statistics.median(collect[scene]), 4)}
        for field in FIELDS:
            k = statistics.median(d[field] for d in runs[(scene, "kept")])
            s = statistics.median(d[field] for d in runs[(scene, "rescanned")])
            line[field] = {"kept": round(k, 4), "rescanned": round(s, 4), "ratio": round(k / s, 3)}
        if args.instructions:
            k = instructions(args.bin, spec, iso, CAMERAS[scene], 3, False, env)
            s = instructions(args.bin, spec, iso, CAMERAS[scene], 3, True, env)
            line["instructions"] = {"kept": sum(k[1:]) // 2, "rescanned": sum(s[1:]) // 2,
                                    "ratio": round(sum(k[1:]) / sum(s[1:]), 3), "kept_per_frame": k,
                                    "rescanned_per_frame": s}
        print(json.dumps(line), flush=True)
        rows.append(line)
    print("\n".join(pair_table(rows, ["scene"], "kept", "rescanned", args.instructions)))


if __name__ == "__main__":
    main()
