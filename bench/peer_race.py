#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The race against Flying Edges (docs/results/2026-12-24-turntable-race.md): isoplane against VTK's vtkFlyingEdges3D plus an
OpenGL render of the mesh, for the same view and image size, measured in one run.

    bench/peer_race.py [--bin DIR] [--tables DIR] [--out DIR] [--quick] [--no-peer] [--max-n N]

Per scene (built-in sphere and Marschner-Lobb at 256^3 and 512^3, bonsai at 40 and heptane at 30,
view 30,20, isorender's default pixel grid):
- isoplane: render_bench --skip-only with 1 and 2 threads (the default pipeline) and with 2
  threads and --paper (the paper's pipeline): the cold image (first of a process:
  blocks built, buffers touched for the first time), warm images of the same view and warm images
  of a new view (azimuth turned by 7 degrees: every intensity entry recomputed); render_s each;
- the peer (when python3-vtk9 and xvfb-run exist): bench/vtk_peer.py with 2 threads: extraction
  time, first-render time of the new mesh, steady render time, triangles;
- both images against the reference ray cast (isoref, 4x4 rays, --front-only, analytic for the
  built-ins): PSNR, SSIM and the rest of isocompare's metrics;
- the ratio (peer extraction + first render) / (isoplane, 2 threads, warm new view).
Then the sphere scaling series N = 64 .. --max-n (render_bench --sphere-series, 2 threads).
Writes OUT/peer_race.json and OUT/peer_race.md; prints one JSON line per scene.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "speed_vs_error"))
import run as report  # noqa: E402  (run, last_json, compare, peer_available, run_peer)

REPO = report.REPO
DATA = report.DATA


def scenes(quick):
    out = [dict(name="sphere256", input="builtin:sphere:256", iso=127.5, analytic=True)]
    if not quick:
        out += [dict(name="sphere512", input="builtin:sphere:512", iso=127.5, analytic=True),
                dict(name="ml256", input="builtin:marschner-lobb:256", iso=0.5, analytic=True),
                dict(name="ml512", input="builtin:marschner-lobb:512", iso=0.5, analytic=True)]
    for name, rel, iso in [("bonsai40", "bonsai/bonsai.nhdr", 40.0), ("heptane30", "heptane/heptane.nhdr", 30.0)]:
        if quick and name != "bonsai40":
            continue
        path = os.path.join(DATA, rel)
        if os.path.exists(path):
            out.append(dict(name=name, input=path, iso=iso, analytic=False))
    for s in out:
        s["view"] = "30,20"
    return out


def isoplane_times(bin_dir, tables, scene, threads, runs, extra=()):
    out = report.run([os.path.join(bin_dir, "render_bench"), "--tables", tables, "--threads", str(threads),
                      "--skip-only", "--runs", str(runs), "--view", scene["view"], *extra,
                      f"{scene['input']}:{scene['iso']!r}"])
    rows = [json.loads(l) for l in out.splitlines() if l.startswith("{")]
    pick = lambda case: [r["render_s"] for r in rows if r.get("case") == case]
    return dict(cold_s=pick("cold")[0], warm_same_s=statistics.median(pick("warm-same-view")),
                warm_new_s=statistics.median(pick("warm-new-view")),
                surface_cells=rows[0]["surface_cells"], cells_visited=rows[0]["cells_visited"],
                width=rows[0]["width"], height=rows[0]["height"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "peer_race"),
                    help="folder for the results (default: $TMPDIR/isoplane-bench/peer_race; never the source tree)")
    ap.add_argument("--quick", action="store_true", help="sphere 256 and bonsai only")
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--max-n", type=int, default=1024)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    tools = {t: os.path.join(args.bin, t) for t in ("isorender", "isoref", "isocompare", "render_bench")}
    scene_list = scenes(args.quick)
    for s in scene_list:  # reference and isoplane image of the exact view
        s["ref"] = os.path.join(args.out, f"{s['name']}-ref.rgba")
        cmd = [tools["isoref"], s["input"], "--iso", repr(s["iso"]), "--view", s["view"], "--rays", "4",
               "--front-only", "--threads", "2", "-o", os.path.join(args.out, f"{s['name']}-ref.png"),
               "--raw-out", s["ref"]]
        report.run(cmd + (["--analytic"] if s["analytic"] else []))
        img = os.path.join(args.out, f"{s['name']}-isoplane")
        report.run([tools["isorender"], s["input"], "--iso", repr(s["iso"]), "--view", s["view"], "--threads", "2",
                    "--tables", args.tables, "-o", img + ".png", "--raw-out", img + ".rgba"])
        s["isoplane_metrics"] = report.compare(tools, s["ref"], img + ".rgba")
        # The paper's pipeline beside the default, image and 2-thread times.
        paper = os.path.join(args.out, f"{s['name']}-paper")
        report.run([tools["isorender"], s["input"], "--iso", repr(s["iso"]), "--view", s["view"], "--threads", "2",
                    "--paper", "--tables", args.tables, "-o", paper + ".png", "--raw-out", paper + ".rgba"])
        s["paper_metrics"] = report.compare(tools, s["ref"], paper + ".rgba")
        for threads in (1, 2):
            s[f"isoplane_{threads}t"] = isoplane_times(args.bin, args.tables, s, threads, args.runs)
        s["paper_2t"] = isoplane_times(args.bin, args.tables, s, 2, args.runs, ("--paper",))
    peer = {}
    if not args.no_peer and report.peer_available():
        class PeerArgs:
            threads = 2
        peer = report.run_peer(PeerArgs, scene_list, args.out, 0, "peer")
    results = []
    for s in scene_list:
        row = dict(scene=s["name"], input=s["input"], iso=s["iso"], view=s["view"],
                   isoplane_1t=s["isoplane_1t"], isoplane_2t=s["isoplane_2t"], isoplane_metrics=s["isoplane_metrics"],
                   paper_2t=s["paper_2t"], paper_metrics=s["paper_metrics"])
        p = peer.get(s["name"])
        if p:
            row["peer"] = {k: p.get(k) for k in ("extract_s", "first_render_s", "steady_render_s", "triangles",
                                                 "width", "height", "threads")}
            row["peer_metrics"] = report.compare(tools, s["ref"], os.path.join(args.out, f"{s['name']}-peer.rgba"))
            row["ratio_peer_over_isoplane"] = (p["extract_s"] + p["first_render_s"]) / s["isoplane_2t"]["warm_new_s"]
            row["ratio_peer_over_paper"] = (p["extract_s"] + p["first_render_s"]) / s["paper_2t"]["warm_new_s"]
        results.append(row)
        print(json.dumps(row), flush=True)
    series = report.run([os.path.join(args.bin, "render_bench"), "--tables", args.tables, "--sphere-series",
                         "--max-n", str(args.max_n), "--threads", "2"])
    series_rows = [json.loads(l) for l in series.splitlines() if l.startswith("{")]
    with open(os.path.join(args.out, "peer_race.json"), "w") as f:
        json.dump(dict(scenes=results, sphere_series=series_rows), f, indent=1)
    lines = ["| scene | isoplane 1 thr cold / warm same / warm new (s) | isoplane 2 thr cold / warm same / warm new (s) "
             "| --paper 2 thr cold / warm same / warm new (s) | peer extract + first render (s) | ratio (default, paper) "
             "| isoplane PSNR / SSIM | --paper PSNR / SSIM | peer PSNR / SSIM |", "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        a, b, c, m, pa = r["isoplane_1t"], r["isoplane_2t"], r["paper_2t"], r["isoplane_metrics"], r["paper_metrics"]
        p, pm = r.get("peer"), r.get("peer_metrics")
        fmt = lambda x: "—" if x is None else f"{x:.2f}"
        lines.append(f"| {r['scene']} | {a['cold_s']:.4f} / {a['warm_same_s']:.4f} / {a['warm_new_s']:.4f} | "
                     f"{b['cold_s']:.4f} / {b['warm_same_s']:.4f} / {b['warm_new_s']:.4f} | "
                     f"{c['cold_s']:.4f} / {c['warm_same_s']:.4f} / {c['warm_new_s']:.4f} | "
                     + (f"{p['extract_s']:.3f} + {p['first_render_s']:.3f} | {r['ratio_peer_over_isoplane']:.1f}x, "
                        f"{r['ratio_peer_over_paper']:.1f}x | " if p else "— | — | ")
                     + f"{fmt(m['psnr'])} / {m['ssim']:.3f} | {fmt(pa['psnr'])} / {pa['ssim']:.3f} | "
                     + (f"{fmt(pm['psnr'])} / {pm['ssim']:.3f} |" if pm else "— |"))
    lines += ["", "| N | case | render_s | cells visited | surface cells |", "|---|---|---|---|---|"]
    for r in series_rows:
        lines.append(f"| {r.get('input')} | {r.get('case')} | {r['render_s']:.4f} | {r['cells_visited']} | {r['surface_cells']} |")
    with open(os.path.join(args.out, "peer_race.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
