#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The perspective frame's cost against the orthographic new view, one or two builds, alternated
(docs/results/2026-12-24-perspective-cost.md).

    bench/perspective_cost.py [--new-bin DIR] [--old-bin DIR] [--rounds N] [--runs K] [--threads T]
                              [--instructions] [--data DIR]

Cases: engine at 80 and the built-in sphere 512 at 0.5, each with the orthographic camera at
--view 30,20 (render_bench's warm new view: azimuth turned by 7 degrees per image, every intensity
entry computed again) and with the perspective camera of docs/results/2026-12-24-perspective.md
(512 x 512). Each round runs every build and case in turn, the builds' order reversed every other
round, so that a change of the machine's load falls on both. Per build, case and camera: the
medians over all rounds of the warm-new-view runs' render_s (the whole frame: plan and
traversal), traverse_s and traverse_cpu_s (CPU time of the traversal, all threads), and the ratio
perspective / orthographic of each. --instructions adds callgrind's count of one isorender frame
(--threads 1, instructions in Renderer::render* less buildMinMaxBlocks, which the kept renderer
of a warm frame does not repeat), exact on a loaded machine. Prints one JSON line per build and
scene, then a Markdown table.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import tempfile

from perspective_cases import FIELDS, PERSPECTIVE, inputs, pair_table

HERE = os.path.dirname(os.path.abspath(__file__))
CAMERAS = {scene: {"ortho": ["--view", "30,20"], "persp": camera} for scene, camera in PERSPECTIVE.items()}


def bench_runs(bin_dir, spec, iso, camera, args, env):
    cmd = ["nice", os.path.join(bin_dir, "render_bench"), "--runs", str(args.runs), "--threads", str(args.threads),
           "--skip-only"] + camera + [spec + ":" + iso]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    lines = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return [d for d in lines if d.get("case") == "warm-new-view"]


def instructions(bin_dir, spec, iso, camera, env):
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out,
               "--toggle-collect=isoplane::Renderer::render*", os.path.join(bin_dir, "isorender"), spec, "--iso", iso,
               "--threads", "1", "--quiet", "-o", os.path.join(work, "image.png")] + camera
        subprocess.run(cmd, capture_output=True, env=env, check=True)
        text = subprocess.run(["callgrind_annotate", "--inclusive=yes", out], capture_output=True, text=True).stdout

    def count(pattern):
        for line in text.splitlines():
            if re.search(pattern, line):
                return int(line.split()[0].replace(",", ""))
        return 0
    return {"frame": count(r"PROGRAM TOTALS") - count(r"buildMinMaxBlocks\(isoplane::Volume const&, int\)"),
            "plan": count(r"isoplane::planFrame\(")}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--new-bin", default=os.path.join(HERE, "..", "build", "bin"))
    parser.add_argument("--old-bin", default=None)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--instructions", action="store_true")
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    args = parser.parse_args()
    env = dict(os.environ)
    env.setdefault("ISOPLANE_TABLES", os.path.join(HERE, "..", "tables", "generated"))
    builds = [("new", args.new_bin)] + ([("old", args.old_bin)] if args.old_bin else [])
    cases = inputs(args.data)
    runs = {}
    for r in range(args.rounds):
        for name, bin_dir in (builds if r % 2 == 0 else builds[::-1]):
            for scene, (spec, iso) in cases.items():
                for cam, camera in CAMERAS[scene].items():
                    runs.setdefault((name, scene, cam), []).extend(bench_runs(bin_dir, spec, iso, camera, args, env))
    rows = []
    for name, bin_dir in builds:
        for scene, (spec, iso) in cases.items():
            line = {"bench": "perspective_cost", "build": name, "scene": scene, "threads": args.threads,
                    "warm_new_view_runs": len(runs[(name, scene, "ortho")])}
            for field in FIELDS:
                o = statistics.median(d[field] for d in runs[(name, scene, "ortho")])
                p = statistics.median(d[field] for d in runs[(name, scene, "persp")])
                line[field] = {"ortho": round(o, 4), "persp": round(p, 4), "ratio": round(p / o, 3)}
            if args.instructions:
                o = instructions(bin_dir, spec, iso, CAMERAS[scene]["ortho"], env)
                p = instructions(bin_dir, spec, iso, CAMERAS[scene]["persp"], env)
                line["instructions"] = {"ortho": o["frame"], "persp": p["frame"], "persp_plan": p["plan"],
                                        "ratio": round(p["frame"] / o["frame"], 3)}
            print(json.dumps(line), flush=True)
            rows.append(line)
    print("\n".join(pair_table(rows, ["build", "scene"], "ortho", "persp", args.instructions)))


if __name__ == "__main__":
    main()
