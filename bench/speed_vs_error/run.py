#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The speed-against-error report (docs/results/2026-12-12-speed-vs-error.md explains the results).

For every scene (built-in sphere and Marschner-Lobb, the shared datasets at their isovalues), both
of isorender's pipelines (the default, coverage masks and central-difference normals, and --paper, the 1994
'add' compositing with table normals) and every r = 2..10 x method x quantization mode it runs
isorender --stats a few times (render_s, the median) and compares the last image with isocompare
against the references (isoref, k x k rays, --front-only): the analytic surface for the built-ins;
for the data scenes the trilinear surface twice, shaded with the cell's own gradient (the
"trilinear" reference, as the per-cell planes approximate it) and with interpolated central
differences (--normals central, the smooth normals of VTK and volume renderers). When Debian's
python3-vtk9 and xvfb-run exist, the VTK peer (bench/vtk_peer.py: vtkFlyingEdges3D + OpenGL mesh
render of the same view) is measured in the same run and compared with the same references.
Writes OUT/results.csv, OUT/results.json, OUT/summary.md (the tables of docs/results/2026-12-12-speed-vs-error.md) and
OUT/accuracy_*.png plots.

    bench/speed_vs_error/run.py [--bin DIR] [--ref-bin DIR] [--out DIR] [--quick] [--configs all|r8-only]
                                [--methods LIST] [--pipelines default,paper] [--sphere-n N] [--runs K] [--rays K]
                                [--threads N] [--no-peer] [--tables DIR]

--configs r8-only runs r = 8, edge-crossings, cell (isorender's default table) for each pipeline:
all ten scenes with both references and the peer in a few minutes.

Python 3 standard library only; the plots are drawn by plot_png.py next to this file.
"""

import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import plot_png  # noqa: E402
import summary  # noqa: E402

DATA = os.path.join(os.path.dirname(REPO), "shared", "data")
METHODS = ["edge-crossings", "all-voxels", "sans-clamped"]
QUANTS = ["cell", "scale", "clamp"]
# isorender's switches per pipeline: the default adds nothing, so that it follows isorender's own.
PIPELINES = {"default": [], "paper": ["--paper"]}
METRIC_KEYS = ["rgb_rmse", "psnr", "rgb_rmse_covered", "psnr_covered", "covered_any", "ssim", "alpha_rmse",
               "silhouette_mismatch", "hole_pixels", "covered_reference", "covered_test"]
# Against the central-difference reference only the headline figures are kept, prefixed.
CENTRAL_KEYS = ["psnr", "psnr_covered", "ssim", "rgb_rmse", "rgb_rmse_covered"]


def scenes(args):
    """(name, input, iso, view, analytic, clamp_step). clamp_step 1 is isorender's default (one
    data unit per quantization step); for the float Marschner-Lobb data (range 0..1) the step is
    1/255, as if the data were stored in 8 bits."""
    n = args.sphere_n
    out = [dict(name=f"sphere{n}", input=f"builtin:sphere:{n}", iso=127.5, view="30,20", analytic=True)]
    if args.quick:
        names = [("engine", "engine.nhdr", 80, "30,20")]
    else:
        out.append(dict(name="ml128", input="builtin:marschner-lobb:128", iso=0.5, view="30,20",
                        analytic=True, clamp_step=1 / 255))
        names = [("engine", "engine.nhdr", 80, "30,20"), ("engine", "engine.nhdr", 80, "-60,60"),
                 ("engine", "engine.nhdr", 190, "30,20"), ("bonsai", "bonsai.nhdr", 40, "30,20"),
                 ("bonsai", "bonsai.nhdr", 100, "120,10"), ("heptane", "heptane.nhdr", 30, "30,20"),
                 ("stent", "stent.nhdr", 800, "30,20"), ("headsq", "headsq.nhdr", 1150, "30,20")]
    for folder, header, iso, view in names:
        path = os.path.join(DATA, folder, header)
        if not os.path.exists(path):
            print(f"run.py: {path} is absent; skipping {folder}", file=sys.stderr)
            continue
        tag = f"{folder}{iso}" + ("" if view == "30,20" else "-v" + view.replace(",", "_"))
        out.append(dict(name=tag, input=path, iso=float(iso), view=view, analytic=False))
    return out


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        raise SystemExit(f"run.py: command failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    return p.stdout


def last_json(text):
    for line in reversed(text.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            return json.loads(line)
    raise SystemExit(f"run.py: no JSON in the output:\n{text}")


def compare(tools, ref, img):
    m = last_json(run([tools["isocompare"], ref, img, "--json"]))
    return {k: m.get(k) for k in METRIC_KEYS}


def compare_all(tools, scene, img):
    """The metrics against the scene's main reference, and the central_* ones against its
    central-difference reference when it has one."""
    row = compare(tools, scene["ref"], img)
    if scene.get("ref_central"):
        c = compare(tools, scene["ref_central"], img)
        row.update({f"central_{k}": c[k] for k in CENTRAL_KEYS})
    return row


def find_bin(explicit, ref_bin):
    for d in ([explicit] if explicit else []) + [os.environ.get("ISOPLANE_BIN", ""),
                                                   os.path.join(os.path.dirname(REPO), "build-report", "bin"),
                                                   os.path.join(REPO, "build", "bin")]:
        if d and all(os.access(os.path.join(d, t), os.X_OK) for t in ("isorender", "isoref", "isocompare")):
            tools = {t: os.path.join(d, t) for t in ("isorender", "isoref", "isocompare", "tablegen")}
            break
    else:
        raise SystemExit("run.py: isorender, isoref and isocompare not found; build them and pass --bin DIR")
    if ref_bin:
        for t in ("isoref", "isocompare"):
            tools[t] = os.path.join(ref_bin, t)
            if not os.access(tools[t], os.X_OK):
                raise SystemExit(f"run.py: --ref-bin {ref_bin} has no executable {t}")
    # An isoref or isocompare older than the second reference would fail in the middle of the run.
    if "--normals" not in run([tools["isoref"], "--help"]):
        raise SystemExit(f"run.py: {tools['isoref']} has no --normals (the central-difference reference); "
                         "rebuild it or pass --ref-bin DIR with a newer one")
    if "psnr_covered" not in run([tools["isocompare"], "--help"]):
        raise SystemExit(f"run.py: {tools['isocompare']} does not report psnr_covered; rebuild it or pass "
                         "--ref-bin DIR with a newer one")
    return tools


def peer_available():
    if not shutil.which("xvfb-run") or not os.path.exists("/usr/bin/python3"):
        return False
    p = subprocess.run(["/usr/bin/python3", "-c", "import vtk, numpy"], capture_output=True)
    return p.returncode == 0


def render_config(tools, args, scene, work, pipeline, r, method, quant):
    base = [tools["isorender"], scene["input"], "--iso", repr(scene["iso"]), "--r", str(r), "--method", method,
            "--quant", quant, "--view", scene["view"], "--threads", str(args.threads), "--stats",
            "--tables", args.tables] + PIPELINES[pipeline]
    if quant == "clamp" and "clamp_step" in scene:
        base += ["--clamp-step", repr(scene["clamp_step"])]
    stem = os.path.join(work, f"{scene['name']}-{pipeline}-r{r}-{method}-{quant}")
    times, stats = [], None
    for k in range(args.runs):
        # Only the last run keeps its image; the others write to a scratch file.
        if k == args.runs - 1:
            extra = ["-o", stem + ".png", "--raw-out", stem + ".rgba"]
        else:
            extra = ["-o", os.path.join(work, "scratch.png")]
        stats = last_json(run(base + extra))
        times.append(stats["render_s"])
    row = dict(scene=scene["name"], renderer="isoplane", pipeline=pipeline, r=r, method=method, quant=quant,
               time_s=statistics.median(times), time_min_s=min(times),
               traverse_s=stats.get("traverse_s"), surface_cells=stats.get("surface_cells"),
               distinct_entries=stats.get("distinct_entries"), width=stats.get("width"),
               height=stats.get("height"), image=stem + ".png")
    row.update(compare_all(tools, scene, stem + ".rgba"))
    return row


def run_peer(args, scene_list, work, multisamples, suffix):
    jobs = []
    for s in scene_list:
        az, el = (float(x) for x in s["view"].split(","))
        jobs.append(dict(tag=s["name"], input=s["input"], iso=s["iso"], view=[az, el], threads=args.threads,
                         runs=3, png=os.path.join(work, f"{s['name']}-{suffix}.png"),
                         raw=os.path.join(work, f"{s['name']}-{suffix}.rgba")))
    jobs_path = os.path.join(work, f"peer-jobs-{suffix}.json")
    with open(jobs_path, "w") as f:
        json.dump(jobs, f)
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", "/usr/bin/python3",
           os.path.join(REPO, "bench", "vtk_peer.py"), "--jobs", jobs_path, "--multisamples", str(multisamples)]
    out = run(cmd)
    results = {}
    for line in out.splitlines():
        if line.startswith("{"):
            j = json.loads(line)
            results[j["tag"]] = j
    return results


def main():
    ap = argparse.ArgumentParser(description="isoplane speed-against-error report (docs/results/2026-12-12-speed-vs-error.md)")
    ap.add_argument("--bin", help="folder with isorender, isoref, isocompare, tablegen")
    ap.add_argument("--ref-bin", help="folder with the isoref and isocompare to use instead of --bin's")
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "speed_vs_error"),
                    help="folder for the results (default: $TMPDIR/isoplane-bench/speed_vs_error; never the source tree)")
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES") or os.path.join(REPO, "tables", "generated"))
    ap.add_argument("--quick", action="store_true", help="sphere:128 and engine 80, r = 2, 5, 8, 10")
    ap.add_argument("--configs", choices=["all", "r8-only"], default="all",
                    help="all: r x method x quant; r8-only: r = 8, edge-crossings, cell")
    ap.add_argument("--methods", default=None,
                    help="comma-separated table methods, replacing the --configs choice (e.g. edge-crossings,vector-area)")
    ap.add_argument("--pipelines", default="default,paper",
                    help="comma-separated isorender pipelines: default (coverage, central-difference normals), paper")
    ap.add_argument("--sphere-n", type=int, default=None, help="sphere size (default 256, --quick 128)")
    ap.add_argument("--runs", type=int, default=5, help="isorender runs per configuration (median)")
    ap.add_argument("--rays", type=int, default=4, help="reference rays per pixel side (k)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-peer", action="store_true")
    args = ap.parse_args()
    if args.sphere_n is None:
        args.sphere_n = 128 if args.quick else 256
    pipelines = [p for p in args.pipelines.split(",") if p]
    for p in pipelines:
        if p not in PIPELINES:
            raise SystemExit(f"run.py: --pipelines: unknown pipeline '{p}' (known: {', '.join(PIPELINES)})")
    tools = find_bin(args.bin, args.ref_bin)
    work = os.path.join(args.out, "images")
    os.makedirs(work, exist_ok=True)
    os.makedirs(args.tables, exist_ok=True)
    if args.configs == "r8-only":
        radii, methods, quants = [8], ["edge-crossings"], ["cell"]
    else:
        radii, methods, quants = ([2, 5, 8, 10] if args.quick else list(range(2, 11))), METHODS, QUANTS
    if args.methods:
        methods = [m for m in args.methods.split(",") if m]
    t_start = time.time()

    # The tables first (a missing one is built by isorender's tablegen), so that building them
    # stays out of the timed runs and the log shows what it cost.
    t0 = time.time()
    for r in radii:
        for method in methods:
            run([tools["isorender"], "builtin:sphere:8", "--iso", "127.5", "--r", str(r), "--method", method,
                 "--tables", args.tables, "-o", os.path.join(work, "scratch.png")])
    print(f"tables ready in {time.time() - t0:.1f} s", file=sys.stderr)

    scene_list = scenes(args)
    rows = []
    for s in scene_list:
        refs = [("ref", "trilinear" if not s["analytic"] else "analytic", [])]
        if not s["analytic"]:
            refs.append(("ref_central", "central", ["--normals", "central"]))
        for key, label, extra in refs:
            stem = os.path.join(work, f"{s['name']}-{key.replace('_', '-')}")
            s[key] = stem + ".rgba"
            cmd = [tools["isoref"], s["input"], "--iso", repr(s["iso"]), "--view", s["view"], "--rays",
                   str(args.rays), "--front-only", "--threads", str(args.threads), "--stats", "-o", stem + ".png",
                   "--raw-out", s[key]] + extra
            if s["analytic"]:
                cmd.append("--analytic")
            st = last_json(run(cmd))
            rows.append(dict(scene=s["name"], renderer="reference", reference=label, time_s=st.get("render_s"),
                             width=st.get("width"), height=st.get("height"), image=stem + ".png"))
        t0 = time.time()
        count = 0
        for pipeline in pipelines:
            for r in radii:
                for method in methods:
                    for quant in quants:
                        rows.append(render_config(tools, args, s, work, pipeline, r, method, quant))
                        count += 1
        print(f"{s['name']}: references {', '.join(r[1] for r in refs)}, {count} configurations in "
              f"{time.time() - t0:.0f} s", file=sys.stderr)

    peer_note = "not run (--no-peer)" if args.no_peer else None
    if not args.no_peer:
        if peer_available():
            t0 = time.time()
            # Without anti-aliasing (VTK's usual off-screen set-up) and with 8x MSAA, since the
            # reference and isoplane's coverage both anti-alias the silhouettes.
            for multisamples, label in ((0, "vtk"), (8, "vtk-msaa8")):
                peer = run_peer(args, scene_list, work, multisamples, label)
                for s in scene_list:
                    p = peer.get(s["name"])
                    if not p:
                        continue
                    row = dict(scene=s["name"], renderer=label, method="flying-edges",
                               time_s=p["extract_s"] + p["first_render_s"], extract_s=p["extract_s"],
                               first_render_s=p["first_render_s"], steady_render_s=p["steady_render_s"],
                               triangles=p["triangles"], width=p["width"], height=p["height"],
                               image=os.path.join(work, f"{s['name']}-{label}.png"))
                    row.update(compare_all(tools, s, os.path.join(work, f"{s['name']}-{label}.rgba")))
                    rows.append(row)
            peer_note = f"VTK {next(iter(peer.values()))['vtk_version']} measured in {time.time() - t0:.0f} s" if peer else "no result"
        else:
            peer_note = "not run: python3-vtk9 or xvfb-run is not installed"
        print(f"peer: {peer_note}", file=sys.stderr)

    meta = dict(command=" ".join(sys.argv), date=time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
                seconds=round(time.time() - t_start, 1), runs=args.runs, rays=args.rays, threads=args.threads,
                radii=radii, methods=methods, quants=quants, pipelines=pipelines, configs=args.configs,
                peer=peer_note,
                scenes=[{k: v for k, v in s.items() if k not in ("ref", "ref_central")} for s in scene_list])
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(dict(meta=meta, rows=rows), f, indent=1)
    keys = ["scene", "renderer", "pipeline", "reference", "r", "method", "quant", "time_s", "time_min_s", "traverse_s", "extract_s",
            "first_render_s", "steady_render_s", "triangles", "surface_cells", "distinct_entries", "width",
            "height"] + METRIC_KEYS + [f"central_{k}" for k in CENTRAL_KEYS] + ["image"]
    with open(os.path.join(args.out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow(row)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(summary.markdown(meta, rows))
    for s in scene_list:
        summary.plot(rows, s["name"], os.path.join(args.out, f"accuracy_{s['name']}.png"))
    print(f"wrote {args.out}/results.csv, results.json, summary.md and the plots in {meta['seconds']:.0f} s",
          file=sys.stderr)


if __name__ == "__main__":
    main()
