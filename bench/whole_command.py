#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The whole command: one image from process start to PNG written, isoplane's isorender against
the polygonal peer's process doing the same work, alternated in one run.

    /usr/bin/python3 bench/whole_command.py [--bin build/bin] [--old-bin DIR] [--tables DIR]
        [--threads 2] [--rounds 5] [--volume SPEC:ISO ...] [--work DIR] [--no-peer] [--paper]

Per volume (default: a 512^3 sphere file and the engine at 80) and round, in an order rotated
each round: `isorender SPEC --iso ISO --view 30,20 --threads T --stats -o OUT.png` of --bin
(and of --old-bin when given, e.g. the binaries before a change), and the peer,
`bench/vtk_peer.py SPEC --iso ISO --view 30,20 --threads T --runs 0 --no-warmup -o OUT.png`
(VTK's reader into vtkImageData, Flying Edges, the first render, the framebuffer read back, a PNG
written: the same pixel grid), under one Xvfb server started once (its start-up is not the peer's
work). Every process runs under /usr/bin/time; its wall time is measured here too.

The 512^3 file (`sphere512.nhdr` + raw, the built-in sphere that vtk_peer.py also computes) is
written once into --work with the build's Python module, never into the source tree. One
untimed run of each program comes first, so that the page cache holds the volume for everyone.

One JSON line per run: wall_s (this script's clock around the process), time_wall_s,
user_s, sys_s, max_rss_kb (/usr/bin/time), and for isorender the phases of its --stats line
(load_s, table_s, blocks_s, setup_s, traverse_s, resolve_s, render_s, write_s) and outside_s =
wall_s minus them (process start, exit, option parsing); for the peer extract_s and
first_render_s. Then one summary line per volume: the medians per program and phase and the
ratios peer / isoplane of the whole process.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
DATA = os.path.normpath(os.path.join(REPO, "..", "shared", "data"))
PHASES = ("load_s", "table_s", "blocks_s", "setup_s", "traverse_s", "resolve_s", "render_s", "write_s")
TIME_FORMAT = "%e %U %S %M"


def emit(obj):
    print(json.dumps(obj), flush=True)


def sphere_file(build_dir, work, n=512):
    """The built-in sphere of n^3 saved as a detached NRRD in work (once)."""
    nhdr = os.path.join(work, f"sphere{n}.nhdr")
    raw = os.path.join(work, f"sphere{n}.raw")
    if os.path.exists(nhdr) and os.path.getsize(raw) == n ** 3:
        return nhdr
    sys.path.insert(0, os.path.join(build_dir, "python"))
    import isoplane  # noqa: E402 (the build's module)
    isoplane.Volume(f"builtin:sphere:{n}").array().tofile(raw + ".tmp")
    os.replace(raw + ".tmp", raw)
    with open(nhdr + ".tmp", "w") as f:
        f.write(f"NRRD0004\ntype: uint8\ndimension: 3\nsizes: {n} {n} {n}\nspacings: 1 1 1\n"
                f"encoding: raw\nendian: little\ndata file: {os.path.basename(raw)}\n")
    os.replace(nhdr + ".tmp", nhdr)
    return nhdr


def timed(cmd, work, env=None):
    """Runs cmd under /usr/bin/time: (stdout, figures of the process)."""
    time_out = os.path.join(work, "time.txt")
    t0 = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-o", time_out, "-f", TIME_FORMAT, *cmd], capture_output=True, text=True,
                       env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"whole_command.py: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    with open(time_out) as f:
        e, u, s, m = f.read().split()[-4:]
    return p.stdout, dict(wall_s=wall, time_wall_s=float(e), user_s=float(u), sys_s=float(s), max_rss_kb=int(m))


def run_isorender(bin_dir, spec, iso, a, out):
    cmd = [os.path.join(bin_dir, "isorender"), spec, "--iso", repr(iso), "--view", "30,20", "--threads",
           str(a.threads), "--stats", "--quiet", "-o", out]
    if a.tables:
        cmd += ["--tables", a.tables]
    if a.paper:
        cmd.append("--paper")
    stdout, row = timed(cmd, a.work)
    stats = json.loads(stdout.splitlines()[-1])
    for k in PHASES:
        row[k] = stats.get(k, 0.0)
    # render_s holds blocks_s, setup_s, traverse_s and resolve_s.
    row["outside_s"] = row["wall_s"] - row["load_s"] - row["table_s"] - row["render_s"] - row["write_s"]
    row["surface_cells"] = stats.get("surface_cells")
    return row


def run_peer(spec, iso, a, out, display):
    env = dict(os.environ, DISPLAY=display)
    cmd = ["/usr/bin/python3", os.path.join(HERE, "vtk_peer.py"), spec, "--iso", repr(iso), "--view", "30,20",
           "--threads", str(a.threads), "--runs", "0", "--no-warmup", "-o", out]
    stdout, row = timed(cmd, a.work, env)
    peer = json.loads(stdout.splitlines()[-1])
    row.update(extract_s=peer["extract_s"], first_render_s=peer["first_render_s"], triangles=peer["triangles"])
    return row


def start_xvfb():
    """An Xvfb server on a free display: (process, display), or (None, reason)."""
    if not shutil.which("Xvfb"):
        return None, "Xvfb absent"
    if subprocess.run(["/usr/bin/python3", "-c", "import vtk"], capture_output=True).returncode != 0:
        return None, "python3-vtk9 absent"
    r, w = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1600x1400x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        return None, "Xvfb did not start"
    return proc, ":" + number


def programs(a, display):
    out = [("isoplane", lambda spec, iso, png: run_isorender(a.bin, spec, iso, a, png))]
    if a.old_bin:
        out.append(("isoplane_old", lambda spec, iso, png: run_isorender(a.old_bin, spec, iso, a, png)))
    if display:
        out.append(("peer", lambda spec, iso, png: run_peer(spec, iso, a, png, display)))
    return out


def summarize(spec, iso, rows, a):
    summary = dict(bench="whole_command", volume=spec, iso=iso, summary=True, rounds=a.rounds, threads=a.threads)
    for name in sorted({r["program"] for r in rows}):
        mine = [r for r in rows if r["program"] == name]
        keys = [k for k in mine[0] if k.endswith("_s") or k == "max_rss_kb"]
        summary[name] = {k: statistics.median(r[k] for r in mine) for k in keys}
    for name in ("isoplane", "isoplane_old"):
        if "peer" in summary and name in summary:
            summary[f"peer_over_{name}"] = summary["peer"]["wall_s"] / summary[name]["wall_s"]
    if "isoplane_old" in summary:
        summary["old_over_new"] = summary["isoplane_old"]["wall_s"] / summary["isoplane"]["wall_s"]
    emit(summary)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--old-bin", help="a second isorender's folder, measured alongside (e.g. before a change)")
    ap.add_argument("--tables", default=os.environ.get("ISOPLANE_TABLES"),
                    help="table folder for every isorender (default: $ISOPLANE_TABLES, else isorender's own)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--volume", action="append", help="SPEC:ISO (repeatable); default the 512^3 sphere file and the engine")
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "isoplane-bench", "whole_command"),
                    help="folder for the 512^3 file and the images (never the source tree)")
    ap.add_argument("--no-peer", action="store_true")
    ap.add_argument("--paper", action="store_true", help="isorender --paper")
    a = ap.parse_args()
    a.bin = os.path.abspath(a.bin)
    os.makedirs(a.work, exist_ok=True)
    volumes = [v.rsplit(":", 1) for v in a.volume] if a.volume else [
        (sphere_file(os.path.dirname(a.bin), a.work), "127.5"), (os.path.join(DATA, "engine", "engine.nhdr"), "80")]
    xvfb, display = (None, "--no-peer") if a.no_peer else start_xvfb()
    if not xvfb:
        emit(dict(bench="whole_command", peer_skipped=display))
        display = None
    try:
        for spec, iso_text in volumes:
            iso = float(iso_text)
            progs = programs(a, display)
            for name, run in progs:  # page cache, shader caches: untimed
                run(spec, iso, os.path.join(a.work, f"{name}.png"))
            rows = []
            for rnd in range(a.rounds):
                for name, run in progs[rnd % len(progs):] + progs[:rnd % len(progs)]:
                    row = dict(bench="whole_command", volume=spec, iso=iso, round=rnd, program=name, threads=a.threads)
                    row.update(run(spec, iso, os.path.join(a.work, f"{name}.png")))
                    rows.append(row)
                    emit(row)
            summarize(spec, iso, rows, a)
    finally:
        if xvfb:
            xvfb.terminate()
            xvfb.wait()


if __name__ == "__main__":
    main()
