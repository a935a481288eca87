#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The renderer's cost model and roofline (docs/design/cost-model.md): per composited cell and per
pixel, the cycles each stage of a warm new view takes, for the default pipeline and `--paper`,
beside the lower bound that the frame's compulsory memory traffic sets at the machine's measured
bandwidth.

    bench/cost_model.py [--bin DIR] [--tables DIR] [--runs 7] [--rounds 3] [--scenes a,b] [--quick]

Everything runs on one thread with skipping and occlusion on, at view 30,20 turned by 7 degrees per
image (render_bench's warm-new-view images; warm-same-view keeps the intensity entries), and every
time is the traversal's CPU time (traverse_cpu_s: on a shared machine the wall time counts other
jobs). Cycles = CPU seconds x the clock memory_bench measures. The stages come from render_bench
variants that remove or replace one stage, alternated within each round (order reversed every
other round), medians over rounds:
  scan         the cells of the entered blocks read and classified: --no-skip at an isovalue above
               the data (every cell scanned, none a surface cell), per cell, times cells_visited;
  look-up      the distinct tuples' entries (table geometry, back-face test, colour or coverage
               shape): warm-new-view minus warm-same-view of the same pipeline;
  masks        coverage masks with the plane offset that places each cell's polygon: --composite
               coverage --normals table minus --paper (both warm-same-view, beyond the scan, per
               composited cell: the variants composite different numbers of cells);
  normal       central-difference gradient and the per-fragment colour from it: --composite add
               --normals central minus --paper, per composited cell;
  write        what --paper does beyond the scan, per composited cell: tuple, slot, occlusion
               tests and the 'add' of the cell's footprint;
  (the per-cell stages are scaled by the pipeline's own cells_composited)
  interaction  the default's time minus the sum of its stages (negative when the stages overlap).
Bound: bytes read (the entered blocks' samples, the min-max blocks, the touched table entries'
16-byte geometry, the intensity slots) over the read bandwidth plus bytes written (the float RGBA
image, the slots) over the write bandwidth, both at one thread. Prints one JSON line per scene
and pipeline and a Markdown table. --instructions adds callgrind's count of the traversal's
instructions per warm frame and per composited cell, and the instructions per cycle.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DATA = os.path.join(os.path.dirname(REPO), "shared", "data")

# name: input, isovalue, an isovalue above every sample (no surface cell), bytes per sample.
SCENES = {
    "sphere512": ("builtin:sphere:512", 127.5, 255.5, 1),
    "engine80": (os.path.join(DATA, "engine", "engine.nhdr"), 80.0, 255.5, 1),
    "bonsai40": (os.path.join(DATA, "bonsai", "bonsai.nhdr"), 40.0, 255.5, 1),
}
VARIANTS = {
    "default": [],
    "paper": ["--paper"],
    "coverage_table": ["--composite", "coverage", "--normals", "table"],
    "add_central": ["--composite", "add", "--normals", "central"],
}
BLOCK_CELLS = 8 ** 3          # render/minmax_blocks.h kBlockCells^3
MINMAX_BYTES = 16             # a block's min and max (two doubles)
TABLE_ENTRY_BYTES = 16        # the table's geometry record (runtime/SPEC.md: f32 nx, ny, nz, area)
SLOT_BYTES = 8                # an intensity slot (render/intensity_table.h: entry and payload words)
PIXEL_BYTES = 16              # float RGBA (formats/image/image.h)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"cost_model.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]


def machine(bin_dir):
    """Clock and one-thread bandwidths from memory_bench (--bin's, else this tree's build: a build
    from before memory_bench existed can still be measured)."""
    tool = os.path.join(bin_dir, "memory_bench")
    if not os.path.exists(tool):
        tool = os.path.join(REPO, "build", "bin", "memory_bench")
    rows = run([tool, "--threads", "1", "--mib", "256", "--repeats", "5"])
    return rows[0]


def render_runs(args, scene, variant, no_skip_empty=False):
    """Median figures of one render_bench process: CPU seconds of the warm kinds and the counters
    of the warm new views."""
    spec, iso, empty_iso, _ = SCENES[scene]
    cmd = [os.path.join(args.bin, "render_bench"), "--tables", args.tables, "--threads", "1",
           "--runs", str(args.runs), "--view", "30,20"] + VARIANTS[variant]
    cmd += ["--no-skip-only", f"{spec}:{empty_iso!r}"] if no_skip_empty else ["--skip-only", f"{spec}:{iso!r}"]
    rows = [r for r in run(cmd) if r.get("bench") == "render"]
    pick = lambda case, key: statistics.median(r[key] for r in rows if r["case"] == case)
    out = dict(same_cpu_s=pick("warm-same-view", "traverse_cpu_s"), new_cpu_s=pick("warm-new-view", "traverse_cpu_s"))
    for key in ("cells_visited", "cells_composited", "surface_cells", "distinct_entries", "table_entries_touched",
                "blocks_visited", "blocks_total", "width", "height", "projected_area"):
        out[key] = pick("warm-new-view", key)
    return out


def measure(args, scenes):
    """rounds x (scene x variant, alternated): per scene and variant a list of render_runs()."""
    jobs = [(s, v, False) for s in scenes for v in VARIANTS] + [(s, "paper", True) for s in scenes]
    results = {}
    for k in range(args.rounds):
        for scene, variant, empty in (jobs if k % 2 == 0 else jobs[::-1]):
            key = (scene, "scan" if empty else variant)
            results.setdefault(key, []).append(render_runs(args, scene, variant, empty))
    return {key: {f: statistics.median(r[f] for r in rows) for f in rows[0]} for key, rows in results.items()}


def bound(frame, sample_bytes, bw):
    """Seconds the frame's compulsory traffic takes at the measured bandwidths, and its bytes."""
    read = (frame["blocks_visited"] * BLOCK_CELLS * sample_bytes + frame["blocks_total"] * MINMAX_BYTES
            + frame["table_entries_touched"] * TABLE_ENTRY_BYTES + frame["distinct_entries"] * SLOT_BYTES)
    written = frame["width"] * frame["height"] * PIXEL_BYTES + frame["distinct_entries"] * SLOT_BYTES
    return read / (bw["read_gb_s"] * 1e9) + written / (bw["write_gb_s"] * 1e9), read, written


def stages(m, scene, pipeline):
    """Seconds per stage of one pipeline's warm new view (see the module's docstring). The
    variants composite different numbers of cells (coverage culls more tightly than 'add'), so
    their per-cell stages are compared per composited cell and scaled by this pipeline's count."""
    scan_per_cell = m[(scene, "scan")]["same_cpu_s"] / m[(scene, "scan")]["cells_visited"]

    def per_composited(variant):  # CPU s per composited cell beyond the scan, entries kept
        v = m[(scene, variant)]
        return (v["same_cpu_s"] - scan_per_cell * v["cells_visited"]) / v["cells_composited"]

    own = m[(scene, pipeline)]
    cells = own["cells_composited"]
    out = dict(scan=scan_per_cell * own["cells_visited"], lookup=own["new_cpu_s"] - own["same_cpu_s"])
    write = per_composited("paper")
    if pipeline == "paper":
        out["write"] = write * cells
        return out
    out["masks"] = (per_composited("coverage_table") - write) * cells
    out["normal"] = (per_composited("add_central") - write) * cells
    out["write"] = write * cells
    out["interaction"] = own["new_cpu_s"] - sum(out.values())
    return out


def report(m, scenes, mach):
    ghz = mach["clock_ghz"]
    lines = []
    for scene in scenes:
        for pipeline in ("default", "paper"):
            frame = m[(scene, pipeline)]
            st = stages(m, scene, pipeline)
            t_bound, read, written = bound(frame, SCENES[scene][3], mach)
            pixels = frame["width"] * frame["height"]
            cyc = lambda s: s * ghz * 1e9
            row = dict(bench="cost_model", scene=scene, pipeline=pipeline, clock_ghz=ghz,
                       read_gb_s=mach["read_gb_s"], write_gb_s=mach["write_gb_s"],
                       measured_cpu_s=frame["new_cpu_s"], same_view_cpu_s=frame["same_cpu_s"],
                       bound_s=t_bound, bytes_read=read, bytes_written=written,
                       ratio_to_bound=frame["new_cpu_s"] / t_bound,
                       cells_visited=frame["cells_visited"], cells_composited=frame["cells_composited"],
                       distinct_entries=frame["distinct_entries"], pixels=pixels,
                       cycles_per_composited_cell=cyc(frame["new_cpu_s"]) / frame["cells_composited"],
                       cycles_per_pixel=cyc(frame["new_cpu_s"]) / pixels,
                       stage_s=st,
                       stage_cycles_per_composited_cell={k: cyc(v) / frame["cells_composited"] for k, v in st.items()},
                       stage_cycles_per_pixel={k: cyc(v) / pixels for k, v in st.items()})
            lines.append(row)
            print(json.dumps(row), flush=True)
    return lines


def markdown(rows):
    names = ["scan", "lookup", "masks", "normal", "write", "interaction"]
    out = ["| scene | pipeline | CPU ms | cycles/cell | cycles/pixel | " + " | ".join(names)
           + " | bound ms | measured / bound |",
           "|---|---|---|---|---|" + "---|" * len(names) + "---|---|"]
    for r in rows:
        per = r["stage_cycles_per_composited_cell"]
        cells = " | ".join(f"{per[n]:.0f}" if n in per else "-" for n in names)
        out.append(f"| {r['scene']} | {r['pipeline']} | {1e3 * r['measured_cpu_s']:.2f} | "
                   f"{r['cycles_per_composited_cell']:.0f} | {r['cycles_per_pixel']:.1f} | {cells} | "
                   f"{1e3 * r['bound_s']:.3f} | {r['ratio_to_bound']:.0f} |")
    return "\n".join(out)


def traversal_instructions(args, scene, variant, runs, empty=False):
    """Instructions callgrind counts inside traverseBand for render_bench --runs `runs` (one cold
    image, then runs - 1 of the same view and runs - 1 of new views); empty: --no-skip at the
    level above every sample (the scan alone)."""
    spec, iso, empty_iso, _ = SCENES[scene]
    case = ["--no-skip-only", f"{spec}:{empty_iso!r}"] if empty else ["--skip-only", f"{spec}:{iso!r}"]
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", "--toggle-collect=isoplane::traverseBand*",
           os.path.join(args.bin, "render_bench"), "--tables", args.tables, "--threads", "1", "--runs", str(runs),
           "--view", "30,20", *VARIANTS[variant], *case]
    p = subprocess.run(cmd, capture_output=True, text=True)
    found = [l for l in p.stderr.splitlines() if "Collected :" in l]
    if p.returncode != 0 or not found:
        raise SystemExit(f"cost_model.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return int(found[-1].split(":")[-1].strip().replace(",", ""))


def instructions(args, scenes, m, mach):
    """Per scene and pipeline: instructions per warm frame (the difference between --runs 3 and
    --runs 2 is one same-view and one new-view image: its half), per composited cell, per stage,
    and the instructions per cycle against the measured CPU time of the same two images. callgrind
    counts are exact and do not depend on the machine's load, unlike every time here. The stages
    are stages() on the counts; look-up is not split off (both images of a pair are counted
    together), so each variant's per-cell figures include its own look-ups."""
    for scene in scenes:
        counts = {}
        for variant in VARIANTS:
            pair = traversal_instructions(args, scene, variant, 3) - traversal_instructions(args, scene, variant, 2)
            counts[(scene, variant)] = dict(m[(scene, variant)], same_cpu_s=pair / 2, new_cpu_s=pair / 2)
        pair = (traversal_instructions(args, scene, "paper", 3, True)
                - traversal_instructions(args, scene, "paper", 2, True))
        counts[(scene, "scan")] = dict(m[(scene, "scan")], same_cpu_s=pair / 2, new_cpu_s=pair / 2)
        for pipeline in ("default", "paper"):
            f, per_frame = m[(scene, pipeline)], counts[(scene, pipeline)]["new_cpu_s"]
            cycles = (f["same_cpu_s"] + f["new_cpu_s"]) * mach["clock_ghz"] * 1e9
            st = stages(counts, scene, pipeline)
            st.pop("lookup")
            row = dict(bench="cost_model_instructions", scene=scene, pipeline=pipeline,
                       instructions_per_frame=per_frame,
                       instructions_per_composited_cell=per_frame / f["cells_composited"],
                       instructions_per_cycle=2 * per_frame / cycles,
                       stage_instructions_per_composited_cell={k: v / f["cells_composited"] for k, v in st.items()})
            print(json.dumps(row), flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES", os.path.join(REPO, "tables", "generated")))
    ap.add_argument("--runs", type=int, default=7, help="render_bench --runs (warm images per kind + 1)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--quick", action="store_true", help="--runs 4 --rounds 1")
    ap.add_argument("--instructions", action="store_true",
                    help="also count the traversal's instructions with callgrind (valgrind; minutes per scene)")
    args = ap.parse_args()
    if args.quick:
        args.runs, args.rounds = 4, 1
    scenes = [s for s in args.scenes.split(",") if s]
    for s in scenes:
        if s not in SCENES:
            raise SystemExit(f"cost_model.py: unknown scene '{s}' (known: {', '.join(SCENES)})")
        if not SCENES[s][0].startswith("builtin:") and not os.path.exists(SCENES[s][0]):
            raise SystemExit(f"cost_model.py: {SCENES[s][0]}: no such volume")
    mach = machine(args.bin)
    mach["load_average"] = os.getloadavg()  # other jobs inflate even CPU times (shared caches and memory bus)
    print(json.dumps(mach), flush=True)
    m = measure(args, scenes)
    rows = report(m, scenes, mach)
    print(json.dumps(dict(bench="cost_model_machine", at="end", load_average=os.getloadavg())), flush=True)
    print(markdown(rows))
    if args.instructions:
        if not shutil.which("valgrind"):
            raise SystemExit("cost_model.py: --instructions needs valgrind (apt-get install valgrind)")
        instructions(args, scenes, m, mach)


if __name__ == "__main__":
    sys.exit(main())
