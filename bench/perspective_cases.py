# SPDX-License-Identifier: BSD-3-Clause
"""What the perspective benches share: their scenes, cameras, the fields they take from --stats,
and the Markdown table of a pair of modes with their ratio. One place, so that the cost bench
(perspective against orthographic) and the kept bench (kept against rescanned) measure the same
scenes and print the same way."""

import os

# The perspective cameras of docs/results/2026-12-24-perspective.md (512 x 512).
PERSPECTIVE = {
    "engine": ["--size", "512x512", "--eye", "520,355,250", "--look-at", "127.5,127.5,63.5", "--fov", "40"],
    "sphere": ["--size", "512x512", "--eye", "1175,830,635", "--look-at", "255.5,255.5,255.5", "--fov", "35"],
}
FIELDS = ["render_s", "traverse_s", "traverse_cpu_s"]


def inputs(data):
    """Scene -> (volume spec, isovalue): engine at 80, the built-in sphere 512 at 0.5."""
    return {"engine": (os.path.join(data, "engine", "engine.nhdr"), "80"), "sphere": ("builtin:sphere:512", "0.5")}


def pair_table(rows, keys, first, second, instructions):
    """Markdown lines: one row per line of rows, keyed by the fields `keys`, then per field of
    FIELDS "first / second (ratio)" from line[field][first], [second], ["ratio"], and the same of
    line["instructions"] when instructions is set."""
    head = " | ".join(keys) + " | " + " | ".join(f"{f} {first} / {second} (ratio)" for f in FIELDS)
    out = ["", f"| {head}" + (f" | instructions {first} / {second} (ratio)" if instructions else "") + " |",
           "|" + "---|" * (len(keys) + len(FIELDS) + (1 if instructions else 0))]
    for line in rows:
        cells = [f"{line[f][first]:.4f} / {line[f][second]:.4f} ({line[f]['ratio']:.2f})" for f in FIELDS]
        if instructions:
            i = line["instructions"]
            cells.append(f"{i[first] / 1e6:.1f} M / {i[second] / 1e6:.1f} M ({i['ratio']:.3f})")
        out.append("| " + " | ".join(str(line[k]) for k in keys) + " | " + " | ".join(cells) + " |")
    return out
