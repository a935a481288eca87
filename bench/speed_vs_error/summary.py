# SPDX-License-Identifier: BSD-3-Clause
"""Tables (Markdown) and plots (PNG) of the speed-against-error results; used by run.py, and
runnable alone to redraw them from a results.json:  summary.py OUT/results.json"""

import json
import os
import sys

import plot_png

QUANT_COLORS = {"cell": (31, 100, 200), "scale": (30, 150, 60), "clamp": (210, 60, 40)}
METHOD_SHAPES = {"edge-crossings": "circle", "all-voxels": "square", "sans-clamped": "triangle"}
PIPELINE_NAMES = {"default": "default (coverage, central-difference normals)", "paper": "paper (--paper: add, table normals)"}
# isorender's default table: the setting the headline table shows for each pipeline.
HEADLINE = dict(r=8, method="edge-crossings", quant="cell")


def _pipeline(row):
    # Rows of runs before the pipelines existed are the paper's renderer.
    return row.get("pipeline") or "paper"


def _iso(rows, scene, pipeline=None):
    return [r for r in rows if r["scene"] == scene and r["renderer"] == "isoplane"
            and (pipeline is None or _pipeline(r) == pipeline)]


def _pipelines(rows):
    out = []
    for r in rows:
        if r["renderer"] == "isoplane" and _pipeline(r) not in out:
            out.append(_pipeline(r))
    return out


def _peer(rows, scene, label="vtk"):
    p = [r for r in rows if r["scene"] == scene and r["renderer"] == label]
    return p[0] if p else None


def _psnr(row):
    v = row.get("psnr")
    return float("inf") if v is None else v


def _fmt_psnr(v):
    return "inf" if v == float("inf") else f"{v:.2f}"


def _fmt_db(row, key):
    """A PSNR-like column: '-' when the row has no such figure (no central reference), inf for null."""
    if key not in row:
        return "-"
    return _fmt_psnr(float("inf") if row[key] is None else row[key])


def _fmt_ssim(row, key):
    return f"{row[key]:.4f}" if row.get(key) is not None else "-"


def _ms(t):
    return f"{1000 * t:.1f}" if t is not None else "-"


def best_per_r(rows, scene, pipeline=None):
    out = {}
    for row in _iso(rows, scene, pipeline):
        if row["r"] not in out or _psnr(row) > _psnr(out[row["r"]]):
            out[row["r"]] = row
    return [out[r] for r in sorted(out)]


def markdown(meta, rows):
    scenes = []
    for row in rows:
        if row["scene"] not in scenes:
            scenes.append(row["scene"])
    pipelines = _pipelines(rows)
    lines = [f"Run: `{meta['command']}`, {meta['date']}, {meta['seconds']:.0f} s; isorender runs per "
             f"configuration: {meta['runs']} (median render_s); reference rays {meta['rays']}x{meta['rays']}, "
             f"--front-only; threads {meta['threads']}; pipelines: {', '.join(pipelines)}; "
             f"configurations: {meta.get('configs', 'all')}; peer: {meta['peer']}.", ""]

    lines += ["### Both pipelines against both references", "",
              "r = 8, edge-crossings, cell (isorender's default table) for each pipeline. \"trilinear ref.\": "
              "normals from the cell's own interpolant (the analytic surface for the built-ins); \"central "
              "ref.\": interpolated central differences (isoref --normals central; none for the built-ins). "
              "\"cov.\": PSNR over the pixels where either image has alpha > 0.", ""]
    for scene in scenes:
        iso = _iso(rows, scene)
        if not iso:
            continue
        lines += [f"**{scene}**", "",
                  "| renderer | PSNR dB | SSIM | cov. PSNR dB | central ref. PSNR dB | SSIM | cov. PSNR dB | render ms |",
                  "|---|---|---|---|---|---|---|---|"]
        for pipeline in pipelines:
            pick = [x for x in _iso(rows, scene, pipeline) if all(x.get(k) == v for k, v in HEADLINE.items())]
            if not pick:
                continue
            x = pick[0]
            lines.append(f"| isoplane {PIPELINE_NAMES.get(pipeline, pipeline)} | {_fmt_db(x, 'psnr')} | "
                         f"{_fmt_ssim(x, 'ssim')} | {_fmt_db(x, 'psnr_covered')} | {_fmt_db(x, 'central_psnr')} | "
                         f"{_fmt_ssim(x, 'central_ssim')} | {_fmt_db(x, 'central_psnr_covered')} | {_ms(x['time_s'])} |")
        for label, name in (("vtk", "VTK Flying Edges + mesh"), ("vtk-msaa8", "VTK, 8x MSAA")):
            p = _peer(rows, scene, label)
            if p:
                lines.append(f"| {name} | {_fmt_db(p, 'psnr')} | {_fmt_ssim(p, 'ssim')} | "
                             f"{_fmt_db(p, 'psnr_covered')} | {_fmt_db(p, 'central_psnr')} | "
                             f"{_fmt_ssim(p, 'central_ssim')} | {_fmt_db(p, 'central_psnr_covered')} | "
                             f"{_ms(p['time_s'])} (extract {_ms(p['extract_s'])} + first render "
                             f"{_ms(p['first_render_s'])}) |")
        lines.append("")

    if len({(x["r"], x["method"], x["quant"]) for x in rows if x["renderer"] == "isoplane"}) <= 1:
        return "\n".join(lines)

    lines += ["### Best PSNR at each r (best method and mode of the 9)", ""]
    for scene in scenes:
        for pipeline in pipelines:
            best = best_per_r(rows, scene, pipeline)
            if not best:
                continue
            lines += [f"**{scene}, {pipeline}**", "",
                      "| r | method | quant | PSNR dB | SSIM | cov. PSNR dB | central PSNR dB | holes | silhouette | render ms |",
                      "|---|---|---|---|---|---|---|---|---|---|"]
            for b in best:
                lines.append(f"| {b['r']} | {b['method']} | {b['quant']} | {_fmt_psnr(_psnr(b))} | {b['ssim']:.4f} | "
                             f"{_fmt_db(b, 'psnr_covered')} | {_fmt_db(b, 'central_psnr')} | "
                             f"{b['hole_pixels']} | {b['silhouette_mismatch']} | {_ms(b['time_s'])} |")
            for label, name in (("vtk", "VTK"), ("vtk-msaa8", "VTK 8x MSAA")):
                p = _peer(rows, scene, label)
                if p:
                    lines.append(f"| {name} | flying edges + mesh | - | {_fmt_psnr(_psnr(p))} | {p['ssim']:.4f} | "
                                 f"{_fmt_db(p, 'psnr_covered')} | {_fmt_db(p, 'central_psnr')} | "
                                 f"{p['hole_pixels']} | {p['silhouette_mismatch']} | {_ms(p['time_s'])} "
                                 f"(extract {_ms(p['extract_s'])} + first render {_ms(p['first_render_s'])}; "
                                 f"{p['triangles']:,} triangles) |")
            lines.append("")

    lines += ["### PSNR (dB) per method and mode against r", ""]
    for scene in scenes:
        for pipeline in pipelines:
            iso = _iso(rows, scene, pipeline)
            if not iso:
                continue
            radii = sorted({r["r"] for r in iso})
            lines += [f"**{scene}, {pipeline}** (PSNR dB / render ms)", "",
                      "| method | quant | " + " | ".join(f"r={r}" for r in radii) + " |",
                      "|---|---|" + "---|" * len(radii)]
            for method in METHOD_SHAPES:
                for quant in QUANT_COLORS:
                    cells = []
                    for r in radii:
                        m = [x for x in iso if x["r"] == r and x["method"] == method and x["quant"] == quant]
                        cells.append(f"{_fmt_psnr(_psnr(m[0]))} / {_ms(m[0]['time_s'])}" if m else "-")
                    lines.append(f"| {method} | {quant} | " + " | ".join(cells) + " |")
            lines.append("")

    lines += ["### Best isoplane image against the peer", "",
              "| scene | pipeline | isoplane best (r, method, quant) | PSNR | SSIM | ms | fastest within 1 dB of it | PSNR | ms | "
              "VTK PSNR | VTK SSIM | VTK ms (extract + first render) | VTK 8x MSAA PSNR | SSIM | ms |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for scene in scenes:
        for pipeline in pipelines:
            iso = _iso(rows, scene, pipeline)
            if not iso:
                continue
            best = max(iso, key=_psnr)
            near = min((x for x in iso if _psnr(x) >= _psnr(best) - 1.0), key=lambda x: x["time_s"])
            peer_cells = " | ".join(
                (f"{_fmt_psnr(_psnr(p))} | {p['ssim']:.4f} | {_ms(p['time_s'])}" if p else "- | - | -")
                for p in (_peer(rows, scene), _peer(rows, scene, "vtk-msaa8")))
            lines.append(f"| {scene} | {pipeline} | r={best['r']} {best['method']} {best['quant']} | "
                         f"{_fmt_psnr(_psnr(best))} | {best['ssim']:.4f} | {_ms(best['time_s'])} | "
                         f"r={near['r']} {near['method']} {near['quant']} | {_fmt_psnr(_psnr(near))} | "
                         f"{_ms(near['time_s'])} | {peer_cells} |")
    lines.append("")
    return "\n".join(lines)


def plot(rows, scene, path):
    iso = _iso(rows, scene)
    if not iso:
        return
    peer = _peer(rows, scene)
    msaa = _peer(rows, scene, "vtk-msaa8")
    pts = iso + [p for p in (peer, msaa) if p]
    times = [1000 * r["time_s"] for r in pts]
    tmin, tmax = min(times) / 1.3, max(times) * 1.3
    finite = [_psnr(r) for r in pts if _psnr(r) != float("inf")]
    plo, phi = min(finite) - 1, max(finite) + 1
    slo = min(r["ssim"] for r in pts)
    slo = max(0.0, slo - 0.02 * (1 - slo) - 0.005)
    c = plot_png.Canvas(1100, 470)
    c.text(550, 8, f"{scene}: error against render time (ms, log scale)", scale=2, anchor="center")
    panels = [
        plot_png.Panel(c, 70, 60, 520, 400, (tmin, tmax), (plo, phi), "PSNR (DB) VS TIME", "RENDER TIME MS", "PSNR DB",
                       log_x=True),
        plot_png.Panel(c, 610, 60, 1060, 400, (tmin, tmax), (slo, 1.0), "SSIM VS TIME", "RENDER TIME MS", "SSIM",
                       log_x=True),
    ]
    for pipeline in _pipelines(rows):
        for method, shape in METHOD_SHAPES.items():
            for quant, full in QUANT_COLORS.items():
                # The paper's pipeline in the same hue, paled, so that each pair reads as one setting.
                color = full if pipeline == "default" else tuple(int(v + 0.6 * (255 - v)) for v in full)
                s = sorted((x for x in iso if _pipeline(x) == pipeline and x["method"] == method and x["quant"] == quant),
                           key=lambda x: x["r"])
                panels[0].series([(1000 * x["time_s"], _psnr(x)) for x in s], color, shape)
                panels[1].series([(1000 * x["time_s"], x["ssim"]) for x in s], color, shape)
                # r labels at the ends of the edge-crossings series
                if method == "edge-crossings" and s:
                    for x in (s[0], s[-1]):
                        label = f"r{x['r']}" + ("" if pipeline == "default" else " paper")
                        c.text(int(panels[0].px(1000 * x["time_s"])) + 6,
                               int(min(max(panels[0].py(_psnr(x)), 62), 392)) - 3, label, color)
    for p, name in ((peer, "VTK"), (msaa, "VTK MSAA")):
        if not p:
            continue
        for panel, y in ((panels[0], _psnr(p)), (panels[1], p["ssim"])):
            panel.series([(1000 * p["time_s"], y)], (0, 0, 0), "star", line=False)
            c.text(int(panel.px(1000 * p["time_s"])) + 8, int(panel.py(y)) - 3, name, (0, 0, 0))
    # legend
    x = 70
    for quant, color in QUANT_COLORS.items():
        c.rect(x, 440, x + 14, 450, color)
        c.text(x + 20, 442, quant)
        x += 90
    for method, shape in METHOD_SHAPES.items():
        c.marker(x + 5, 445, shape, (80, 80, 80))
        c.text(x + 16, 442, method)
        x += 120 + 6 * len(method)
    c.marker(x + 5, 445, "star", (0, 0, 0))
    c.text(x + 16, 442, "VTK FLYING EDGES + MESH")
    c.text(70, 456, "PALE: THE PAPER PIPELINE (--PAPER); FULL COLOUR: THE DEFAULT (COVERAGE, CENTRAL NORMALS)",
           (90, 90, 90))
    c.save(path)


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        d = json.load(f)
    out = os.path.dirname(os.path.abspath(sys.argv[1]))
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(markdown(d["meta"], d["rows"]))
    for s in sorted({r["scene"] for r in d["rows"]}):
        plot(d["rows"], s, os.path.join(out, f"accuracy_{s}.png"))
