#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The cost of a crop to one octant of the volume against the whole frame, with and without the
cap, for one or two builds in alternated rounds. One JSON line per (round, build, volume, case)
with the medians of its warm runs, then one summary line per (build, volume, case) with the
medians over rounds and their ratios to the same build's whole frame.

    /usr/bin/python3 bench/cutaway_octants.py [--build DIR ...] [--rounds 3] [--runs 7]
        [--threads 1] [--volume SPEC:ISO ...] [--instructions]

Each case is one `render_bench --skip-only` process (--runs R: a cold frame, then warm ones;
its "warm-same-view" frames, where the renderer keeps its blocks and entries, are the ones
counted). Octant k crops axis a to its upper half (samples dims_a / 2 - 1 to dims_a - 1) when bit
a of k is set, else to its lower half (0 to dims_a / 2 - 1). Within a round every build runs every
case of a volume before the next volume, so that builds see the same load.

With --instructions each case is one `valgrind --tool=callgrind` run of `render_bench --runs 2`
instead, and its figure is the instruction count of the first warm-same-view frame's render call
(exact under load; one round): the target of a crop to an eighth is judged by it.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data"))
DEFAULT_VOLUMES = [f"{DATA}/engine/engine.nhdr:80", f"{DATA}/bonsai/bonsai.nhdr:40"]
FIGURES = ("render_s", "traverse_s", "traverse_cpu_s", "blocks_visited", "pixels_capped")


def emit(obj):
    print(json.dumps(obj), flush=True)


def volume_dims(build, path):
    out = subprocess.run([os.path.join(build, "bin", "volinfo"), path], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[0])["dims"]


def octant_crop(dims, k):
    ranges = []
    for a in range(3):
        half = dims[a] // 2
        ranges.append(f"{half - 1}:{dims[a] - 1}" if (k >> a) & 1 else f"0:{half - 1}")
    return ",".join(ranges)


def cases(dims):
    out = [("whole", [])]
    for cap in (False, True):
        for k in range(8):
            args = ["--crop", octant_crop(dims, k)] + (["--cap"] if cap else [])
            out.append((f"octant{k}" + ("-cap" if cap else ""), args))
    return out


def run_case(build, spec, args, runs, threads):
    cmd = [os.path.join(build, "bin", "render_bench"), "--runs", str(runs), "--skip-only", "--threads",
           str(threads)] + args + [spec]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    warm = [json.loads(line) for line in out.splitlines() if '"warm-same-view"' in line]
    return {f: statistics.median(r[f] for r in warm) for f in FIGURES}


def run_case_instructions(build, spec, args, threads):
    """The instructions of the warm-same-view frame's render call (callgrind's part 3: a part is
    dumped before each frame's plan, and render_bench --runs 2 runs a cold frame, then the
    warm-same-view one)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
               "--toggle-collect=isoplane::Renderer::render*", "--dump-before=*planFrame*",
               os.path.join(build, "bin", "render_bench"), "--runs", "2", "--skip-only", "--threads",
               str(threads)] + args + [spec]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        with open(out + ".3") as f:
            for line in f:
                if line.startswith("totals:"):
                    return int(line.split()[1])
    raise RuntimeError(f"no totals in callgrind's part 3 of {' '.join(cmd)}")


def main_instructions(builds, volumes, threads):
    for spec in volumes:
        dims = volume_dims(builds[0], spec.rsplit(":", 1)[0])
        for build in builds:
            whole = None
            for name, args in cases(dims):
                ir = run_case_instructions(build, spec, args, threads)
                whole = whole or ir
                emit({"bench": "cutaway_octant_instructions", "build": build, "input": spec, "case": name,
                      "args": " ".join(args), "instructions": ir, "ratio": ir / whole})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", action="append", help="a build folder (repeatable; default build)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--volume", action="append", help="SPEC:ISO (repeatable)")
    ap.add_argument("--instructions", action="store_true", help="count instructions under callgrind instead")
    a = ap.parse_args()
    builds = a.build or ["build"]
    volumes = a.volume or DEFAULT_VOLUMES
    if a.instructions:
        return main_instructions(builds, volumes, a.threads)
    results = {}
    for rnd in range(1, a.rounds + 1):
        for spec in volumes:
            dims = volume_dims(builds[0], spec.rsplit(":", 1)[0])
            for build in builds:
                for name, args in cases(dims):
                    r = run_case(build, spec, args, a.runs, a.threads)
                    emit({"bench": "cutaway_octant", "round": rnd, "build": build, "input": spec, "case": name,
                          "args": " ".join(args), **r})
                    results.setdefault((build, spec, name), []).append(r)
    for (build, spec, name), rs in results.items():
        med = {f: statistics.median(r[f] for r in rs) for f in FIGURES}
        whole = {f: statistics.median(r[f] for r in results[(build, spec, "whole")]) for f in FIGURES}
        emit({"bench": "cutaway_octant_summary", "build": build, "input": spec, "case": name, **med,
              "render_ratio": med["render_s"] / whole["render_s"],
              "traverse_cpu_ratio": med["traverse_cpu_s"] / whole["traverse_cpu_s"],
              "blocks_ratio": med["blocks_visited"] / whole["blocks_visited"]})


if __name__ == "__main__":
    main()
