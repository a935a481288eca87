#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The turntable race: an N-frame turntable of one volume rendered by isoplane in one `isorender`
process against VTK re-rendering its Flying Edges mesh for the same N views, run side by side.

    bench/turntable_race.py [--bin DIR] [--tables DIR] [--input builtin:sphere:512] [--iso 127.5]
                            [--frames 360] [--view 30,20] [--threads 2] [--rounds 1] [--out DIR] [--no-peer]
                            [--pipelines default,paper]

- isoplane, for each of --pipelines (the default and `--paper`): `isorender INPUT --iso L
  --turntable N --view AZ,EL --threads T -o OUT/default%03d.png --stats --quiet`; its last --stats line gives frames_per_s (renders and PNG writes, after the
  table is open) and render_frames_per_s (renders alone); the process's wall time is measured too
  (volume load, table open, the cold first frame included), and its CPU time per frame.
- VTK (python3-vtk9 under xvfb-run, bench/vtk_peer.py's camera, lighting and material, so each
  frame has isorender's pixel grid for that azimuth): vtkFlyingEdges3D once (T SMP threads), the
  first render, then the same N azimuths three times (wall and CPU time per frame, all threads of
  the process, which holds Mesa's llvmpipe): Render() alone (the steady re-render), Render()
  and reading the framebuffer back (vtkWindowToImageFilter), and that plus vtkPNGWriter to
  OUT/vtk%03d.png (the same work as isorender's frames).
Prints one JSON line per side and round, then one per pipeline with the ratios (isoplane frames/s
over VTK frames/s; medians over rounds when --rounds > 1).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def children_cpu():
    """CPU seconds (user + system, all threads) of the finished child processes."""
    import resource
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def size_range(sizes):
    """The smallest and largest image of the turntable (the pixel grid follows the azimuth)."""
    sizes = sorted(set(sizes), key=lambda s: s[0] * s[1])
    return [f"{sizes[0][0]}x{sizes[0][1]}", f"{sizes[-1][0]}x{sizes[-1][1]}"]


def run_isoplane(args, pipeline):
    cmd = [os.path.join(args.bin, "isorender"), args.input, "--iso", repr(args.iso), "--turntable",
           str(args.frames), "--view", args.view, "--threads", str(args.threads), "--tables", args.tables,
           "-o", os.path.join(args.out, f"{pipeline}%03d.png"), "--stats", "--quiet",
           "--frame", "box"]  # the pixel grid vtk_peer.make_camera gives VTK for each azimuth
    if pipeline == "paper":
        cmd.append("--paper")
    t0, cpu0 = time.perf_counter(), children_cpu()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, children_cpu() - cpu0
    if p.returncode != 0:
        raise SystemExit(f"turntable_race.py: isorender failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr}")
    lines = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
    summary, frames = lines[-1], lines[:-1]
    if not summary.get("sequence") or len(frames) != args.frames:
        raise SystemExit(f"turntable_race.py: isorender gave {len(frames)} frame lines and no summary")
    return dict(side="isoplane", pipeline=pipeline, frames=args.frames, process_s=wall,
                process_cpu_s_per_frame=cpu / args.frames, load_s=summary["load_s"],
                table_s=summary["table_s"], frames_s=summary["frames_s"], render_s=summary["render_s"],
                write_s=summary["write_s"], frames_per_s=summary["frames_per_s"],
                render_frames_per_s=summary["render_frames_per_s"], cold_first_render_s=frames[0]["render_s"],
                median_render_s=statistics.median(f["render_s"] for f in frames[1:]) if len(frames) > 1 else None,
                image_sizes=size_range((f["width"], f["height"]) for f in frames),
                threads=frames[0]["threads"], command=" ".join(cmd))


def run_peer(args):
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", "/usr/bin/python3", os.path.abspath(__file__),
           "--peer-side", "--input", args.input, "--iso", repr(args.iso), "--frames", str(args.frames), "--view",
           args.view, "--threads", str(args.threads), "--out", args.out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"turntable_race.py: the VTK side failed ({p.returncode}):\n{p.stderr}")
    return json.loads([l for l in p.stdout.splitlines() if l.startswith("{")][-1])


def peer_side(args):
    """Runs inside Xvfb with Debian's Python: the VTK turntable."""
    sys.path.insert(0, HERE)
    import vtk  # noqa: E402
    import vtk_peer  # noqa: E402

    arr, spacing = vtk_peer.load_volume(args.input)
    dims = arr.shape[::-1]
    image = vtk_peer.to_image_data(arr, spacing)
    mesh, extract_s = vtk_peer.extract_flying_edges(image, float(args.iso), args.threads)

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetAlphaBitPlanes(1)
    renderer = vtk_peer.make_renderer(mesh, True)
    window.AddRenderer(renderer)
    az0, el = (float(x) for x in args.view.split(","))
    cams = [vtk_peer.make_camera(dims, spacing, view=(az0 + 360.0 * k / args.frames, el)) for k in range(args.frames)]

    def show(cam):
        window.SetSize(cam["width"], cam["height"])
        vtk_peer.set_vtk_camera(renderer, cam)

    show(cams[0])
    t0 = time.perf_counter()
    window.Render()
    first_render_s = time.perf_counter() - t0

    def turntable(after_render):
        times = []
        t_all, cpu_all = time.perf_counter(), time.process_time()
        for k, cam in enumerate(cams):
            t0 = time.perf_counter()
            show(cam)
            window.Render()
            after_render(k, cam)
            times.append(time.perf_counter() - t0)
        return time.perf_counter() - t_all, statistics.median(times), (time.process_time() - cpu_all) / len(cams)

    def readback(k, cam):
        w2i = vtk.vtkWindowToImageFilter()
        w2i.SetInput(window)
        w2i.SetInputBufferTypeToRGBA()
        w2i.ReadFrontBufferOff()
        w2i.ShouldRerenderOff()  # the frame was just rendered: read it, do not draw it again
        w2i.Update()
        size = w2i.GetOutput().GetDimensions()
        if (size[0], size[1]) != (cam["width"], cam["height"]):
            raise SystemExit(f"turntable_race.py: frame {k} read back {size[0]}x{size[1]}, not "
                             f"{cam['width']}x{cam['height']} (Xvfb screen too small?)")
        return w2i

    def png(k, cam):
        w2i = readback(k, cam)
        writer = vtk.vtkPNGWriter()
        writer.SetInputData(w2i.GetOutput())
        writer.SetFileName(os.path.join(args.out, f"vtk{k:03d}.png"))
        writer.Write()

    render_wall, render_median, render_cpu = turntable(lambda k, cam: None)
    readback_wall, readback_median, readback_cpu = turntable(readback)
    png_wall, png_median, png_cpu = turntable(png)
    n = args.frames
    print(json.dumps(dict(side="vtk", frames=n, triangles=mesh.GetNumberOfPolys(), extract_s=extract_s,
                          first_render_s=first_render_s, render_frames_per_s=n / render_wall,
                          median_render_s=render_median, readback_frames_per_s=n / readback_wall,
                          median_readback_s=readback_median, png_frames_per_s=n / png_wall,
                          median_png_s=png_median, render_cpu_s_per_frame=render_cpu,
                          readback_cpu_s_per_frame=readback_cpu, png_cpu_s_per_frame=png_cpu, threads=args.threads,
                          image_sizes=size_range((c["width"], c["height"]) for c in cams),
                          vtk_version=vtk.vtkVersion.GetVTKVersion(), smp_backend=vtk.vtkSMPTools.GetBackend())),
          flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--tables", default=os.path.join(REPO, "tables", "generated"))
    ap.add_argument("--input", default="builtin:sphere:512")
    ap.add_argument("--iso", type=float, default=127.5)
    ap.add_argument("--frames", type=int, default=360)
    ap.add_argument("--view", default="30,20")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "turntable_race"),
                    help="folder for the results (default: $TMPDIR/isoplane-bench/turntable_race; never the source tree)")
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--pipelines", default="default,paper",
                    help="isorender pipelines to race, comma-separated: default, paper (--paper)")
    ap.add_argument("--peer-side", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.peer_side:
        peer_side(args)
        return
    pipelines = args.pipelines.split(",")
    iso_rows, vtk_rows = {p: [] for p in pipelines}, []
    for round_index in range(args.rounds):
        for pipeline in pipelines:
            row = run_isoplane(args, pipeline)
            row["round"] = round_index
            iso_rows[pipeline].append(row)
            print(json.dumps(row), flush=True)
        if not args.no_peer:
            row = run_peer(args)
            row["round"] = round_index
            vtk_rows.append(row)
            print(json.dumps(row), flush=True)
    if vtk_rows:
        med = lambda rows, key: statistics.median(r[key] for r in rows)
        for pipeline in pipelines:
            rows = iso_rows[pipeline]
            print(json.dumps(dict(
                ratio=True, pipeline=pipeline, rounds=args.rounds,
                # The user's view: isoplane's frames with PNG writes against VTK's bare re-render.
                isoplane_frames_per_s=med(rows, "frames_per_s"), vtk_render_frames_per_s=med(vtk_rows, "render_frames_per_s"),
                isoplane_over_vtk_render=med(rows, "frames_per_s") / med(vtk_rows, "render_frames_per_s"),
                # Like for like: both write PNGs; both render alone.
                isoplane_over_vtk_png=med(rows, "frames_per_s") / med(vtk_rows, "png_frames_per_s"),
                isoplane_render_over_vtk_render=med(rows, "render_frames_per_s") / med(vtk_rows, "render_frames_per_s"),
                isoplane_over_vtk_readback=med(rows, "frames_per_s") / med(vtk_rows, "readback_frames_per_s"))),
                flush=True)

if __name__ == "__main__":
    main()
