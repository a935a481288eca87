#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Tests bench/cost_model.py's arithmetic (stages by subtraction, the memory bound) on figures
made up so that every stage has a known value, and bench/memory_bench's JSON line on a small
buffer. Also bench/speed_targets.py's judging of targets, which shares nothing but must not
invert a goal. No renderer and no VTK run, so it takes about a second.

Usage: cost_model_test.py MEMORY_BENCH
"""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "bench"))
import cost_model  # noqa: E402
import speed_targets  # noqa: E402

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print(f"FAILED: {what}")


def frame(same, new, visited, composited=1000):
    return dict(same_cpu_s=same, new_cpu_s=new, cells_visited=visited, cells_composited=composited,
                surface_cells=2000, distinct_entries=100, table_entries_touched=10, blocks_visited=4,
                blocks_total=64, width=10, height=20, projected_area=500.0)


def test_stages():
    # scan: 1e-9 s per cell over 1e6 visited cells = 1 ms in every variant. Beyond it, per
    # composited cell: paper 4 us (1000 cells), coverage+table 6 us (500 cells), add+central
    # 7 us (1000 cells). The default composites 500 cells: write 2 ms, masks 1 ms, normal 1.5 ms;
    # its look-up 1.5 ms; its new view 8 ms -> interaction 1 ms.
    m = {("s", "scan"): frame(0.010, 0.010, 10_000_000),
         ("s", "paper"): frame(0.005, 0.006, 1_000_000),
         ("s", "coverage_table"): frame(0.004, 0.005, 1_000_000, composited=500),
         ("s", "add_central"): frame(0.008, 0.009, 1_000_000),
         ("s", "default"): frame(0.0065, 0.008, 1_000_000, composited=500)}
    paper = cost_model.stages(m, "s", "paper")
    check(math.isclose(paper["scan"], 0.001), f"paper scan {paper['scan']}")
    check(math.isclose(paper["lookup"], 0.001), f"paper lookup {paper['lookup']}")
    check(math.isclose(paper["write"], 0.004), f"paper write {paper['write']}")
    check(set(paper) == {"scan", "lookup", "write"}, f"paper stages {sorted(paper)}")
    d = cost_model.stages(m, "s", "default")
    want = dict(scan=0.001, lookup=0.0015, masks=0.001, normal=0.0015, write=0.002, interaction=0.001)
    for k, v in want.items():
        check(math.isclose(d[k], v, abs_tol=1e-12), f"default {k} {d[k]} != {v}")
    check(math.isclose(sum(d.values()), 0.008), "the default's stages add up to its time")


def test_bound():
    bw = dict(read_gb_s=1.0, write_gb_s=2.0)
    f = frame(0, 0, 0)
    seconds, read, written = cost_model.bound(f, 2, bw)
    want_read = 4 * 512 * 2 + 64 * 16 + 10 * 16 + 100 * 8
    want_written = 10 * 20 * 16 + 100 * 8
    check(read == want_read, f"bytes read {read} != {want_read}")
    check(written == want_written, f"bytes written {written} != {want_written}")
    check(math.isclose(seconds, want_read / 1e9 + want_written / 2e9), f"bound {seconds}")


def test_targets():
    # Round 1 runs at half the speed of round 0 for both sides: the paired ratios stay 20 and 10.
    rows = []
    for k, slow in ((0, 1.0), (1, 2.0)):
        for pipeline, render_s, cells in (("default", 0.030, 25e6), ("paper", 0.020, 30e6)):
            for scene in speed_targets.RATIO_SCENES:
                rows.append(dict(kind="warm_new_view", build="new", round=k, scene=scene, pipeline=pipeline,
                                 render_s=render_s * slow))
            rows.append(dict(kind="engine_no_skip", build="new", round=k, scene="engine80", pipeline=pipeline,
                             surface_cells_per_cpu_s=cells, surface_cells_per_s=cells / 2))
            rows.append(dict(kind="turntable", build="new", round=k, pipeline=pipeline, frames_per_s=1 / (render_s * slow)))
    rows.append(dict(kind="instructions", build="new", round=0, scene="engine80", pipeline="default",
                     instructions_per_frame=2e8))
    peers = [dict(round=0, fe_first_render_s=0.6, steady_render_frames_per_s=5.0),
             dict(round=1, fe_first_render_s=1.2, steady_render_frames_per_s=2.5)]
    lines = speed_targets.targets(rows, peers, ["new"])
    by = {(l["target"], l["scene"], l["pipeline"]): l for l in lines}
    ratio = by[("ratio", "engine80", "default/paper")]
    check(math.isclose(ratio["value"], 1.5) and ratio["met"] is False, f"ratio line {ratio}")
    fe = by[("vs_fe", "sphere512", "default")]
    check(math.isclose(fe["value"], 20.0) and fe["met"] is True, f"vs_fe line {fe}")
    tt = by[("turntable", "sphere512", "paper")]
    check(math.isclose(tt["value"], 10.0) and tt["met"] is True, f"turntable line {tt}")
    peers[1]["steady_render_frames_per_s"] = None  # a round without the peer's turntable
    tt = {(l["target"], l["pipeline"]): l for l in speed_targets.targets(rows, peers, ["new"])}[("turntable", "paper")]
    check(math.isclose(tt["value"], 10.0), f"a round without the peer's turntable is left out: {tt}")
    cells = by[("cells", "engine80", "default")]
    check(math.isclose(cells["value"], 25e6) and cells["met"] is True, f"cells line {cells}")
    ins = by[("instructions", "engine80", "default")]
    check(ins["value"] == 2e8 and ins["met"] is None and ins["goal"] == "-", f"instructions line {ins}")
    check(("instructions", "engine80", "paper") not in by, "no instructions line where none was counted")
    alone = speed_targets.targets(rows, [], ["new"])
    check(all(l["met"] is None for l in alone if l["target"] in ("vs_fe", "turntable")), "no peer: no verdict")
    check("| ratio | engine80 |" in speed_targets.markdown(lines), "the table has a row per target")


def test_memory_bench(tool):
    p = subprocess.run([tool, "--threads", "2", "--mib", "4", "--repeats", "1"], capture_output=True, text=True)
    check(p.returncode == 0, f"memory_bench exit {p.returncode}: {p.stderr}")
    rows = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    check([r.get("threads") for r in rows] == [1, 2], f"one line per thread count: {rows}")
    for r in rows:
        for key in ("clock_ghz", "copy_gb_s", "read_gb_s", "write_gb_s"):
            check(isinstance(r.get(key), float) and 0.05 < r[key] < 1e4, f"{key} = {r.get(key)} is implausible")
    bad = subprocess.run([tool, "--mib", "0"], capture_output=True, text=True)
    check(bad.returncode != 0 and "--mib" in bad.stderr, f"--mib 0 refused by name: {bad.returncode} {bad.stderr}")


def main():
    if len(sys.argv) != 2:
        raise SystemExit("usage: cost_model_test.py MEMORY_BENCH")
    test_stages()
    test_bound()
    test_targets()
    test_memory_bench(sys.argv[1])
    print(f"{len(FAILURES)} failures")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
