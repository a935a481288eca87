"""Tables (Markdown) and plots (PNG) of the speed-against-error results; used by run.py, and
runnable alone to redraw them from a results.json:  summary.py OUT/results.json"""

import json
import os
import sys

import plot_png

QUANT_COLORS = {"cell": (31, 100, 200), "scale": (30, 150, 60), "clamp": (210, 60, 40)}
METHOD_SHAPES = {"edge-crossings": "circle", "all-voxels": "square", "sans-clamped": "triangle"}


def _iso(rows, scene):
    return [r for r in rows if r["scene"] == scene and r["renderer"] == "isoplane"]


def _peer(rows, scene, label="vtk"):
    p = [r for r in rows if r["scene"] == scene and r["renderer"] == label]
    return p[0] if p else None


def _psnr(row):
    v = row.get("psnr")
    return float("inf") if v is None else v


def _fmt_psnr(v):
    return "inf" if v == float("inf") else f"{v:.2f}"


def _ms(t):
    return f"{1000 * t:.1f}" if t is not None else "-"


def best_per_r(rows, scene):
    out = {}
    for row in _iso(rows, scene):
        if row["r"] not in out or _psnr(row) > _psnr(out[row["r"]]):
            out[row["r"]] = row
    return [out[r] for r in sorted(out)]


def markdown(meta, rows):
    scenes = []
    for row in rows:
        if row["scene"] not in scenes:
            scenes.append(row["scene"])
    lines = [f"Run: `{meta['command']}`, {meta['date']}, {meta['seconds']:.0f} s; isorender runs per "
             f"configuration: {meta['runs']} (median render_s); reference rays {meta['rays']}x{meta['rays']}, "
             f"--front-only; threads {meta['threads']}; peer: {meta['peer']}.", ""]

    lines += ["### Best PSNR at each r (best method and mode of the 9)", ""]
    for scene in scenes:
        best = best_per_r(rows, scene)
        if not best:
            continue
        lines += [f"**{scene}**", "", "| r | method | quant | PSNR dB | SSIM | holes | silhouette | render ms |",
                  "|---|---|---|---|---|---|---|---|"]
        for b in best:
            lines.append(f"| {b['r']} | {b['method']} | {b['quant']} | {_fmt_psnr(_psnr(b))} | {b['ssim']:.4f} | "
                         f"{b['hole_pixels']} | {b['silhouette_mismatch']} | {_ms(b['time_s'])} |")
        for label, name in (("vtk", "VTK"), ("vtk-msaa8", "VTK 8x MSAA")):
            p = _peer(rows, scene, label)
            if p:
                lines.append(f"| {name} | flying edges + mesh | - | {_fmt_psnr(_psnr(p))} | {p['ssim']:.4f} | "
                             f"{p['hole_pixels']} | {p['silhouette_mismatch']} | {_ms(p['time_s'])} "
                             f"(extract {_ms(p['extract_s'])} + first render {_ms(p['first_render_s'])}; "
                             f"{p['triangles']:,} triangles) |")
        lines.append("")

    lines += ["### PSNR (dB) per method and mode against r", ""]
    for scene in scenes:
        iso = _iso(rows, scene)
        if not iso:
            continue
        radii = sorted({r["r"] for r in iso})
        lines += [f"**{scene}** (PSNR dB / render ms)", "",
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
              "| scene | isoplane best (r, method, quant) | PSNR | SSIM | ms | fastest within 1 dB of it | PSNR | ms | "
              "VTK PSNR | VTK SSIM | VTK ms (extract + first render) | VTK 8x MSAA PSNR | SSIM | ms |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for scene in scenes:
        iso = _iso(rows, scene)
        if not iso:
            continue
        best = max(iso, key=_psnr)
        near = min((x for x in iso if _psnr(x) >= _psnr(best) - 1.0), key=lambda x: x["time_s"])
        peer_cells = " | ".join(
            (f"{_fmt_psnr(_psnr(p))} | {p['ssim']:.4f} | {_ms(p['time_s'])}" if p else "- | - | -")
            for p in (_peer(rows, scene), _peer(rows, scene, "vtk-msaa8")))
        lines.append(f"| {scene} | r={best['r']} {best['method']} {best['quant']} | {_fmt_psnr(_psnr(best))} | "
                     f"{best['ssim']:.4f} | {_ms(best['time_s'])} | r={near['r']} {near['method']} {near['quant']} | "
                     f"{_fmt_psnr(_psnr(near))} | {_ms(near['time_s'])} | {peer_cells} |")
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
    for method, shape in METHOD_SHAPES.items():
        for quant, color in QUANT_COLORS.items():
            s = sorted((x for x in iso if x["method"] == method and x["quant"] == quant), key=lambda x: x["r"])
            panels[0].series([(1000 * x["time_s"], _psnr(x)) for x in s], color, shape)
            panels[1].series([(1000 * x["time_s"], x["ssim"]) for x in s], color, shape)
            # r labels at the ends of the edge-crossings series
            if method == "edge-crossings" and s:
                for x in (s[0], s[-1]):
                    c.text(int(panels[0].px(1000 * x["time_s"])) + 6,
                           int(min(max(panels[0].py(_psnr(x)), 62), 392)) - 3, f"r{x['r']}", color)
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
    c.save(path)


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        d = json.load(f)
    out = os.path.dirname(os.path.abspath(sys.argv[1]))
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(markdown(d["meta"], d["rows"]))
    for s in sorted({r["scene"] for r in d["rows"]}):
        plot(d["rows"], s, os.path.join(out, f"accuracy_{s}.png"))
