#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The cost model of docs/design/distributed.md: isorender-mpi's time per frame and memory per node for a
sphere-like surface in an n^3 uint8 volume on N nodes. Prints one JSON line per (n, N, pipeline,
network). Every parameter is a figure measured on the 2-core machine of docs/design/distributed.md (one
thread per process) or a stated assumption; change them here."""
import json

# Measured (docs/results/2026-12-15-distributed-rendering.md, "5. Measured"): one thread, builtin:sphere:1024, default view.
T_BLOCK = 0.8e-9        # s per cell: min-max blocks, read every sample once (first frame of a volume)
T_SURFACE = 0.3e-6      # s per surface cell visited: quantize, look up, composite
SURFACE_1024 = 4.29e6   # surface cells of the sphere at n = 1024 (grows as n^2)
IMAGE_SIDE = (1.365, 1.406)  # default view (30, 20), scale 1: width, height per n
EVENTS_PER_PIXEL = {"coverage": 1.78, "add": 5.30}  # change records per image pixel, any N (sphere)
# Compositing in tiles owned by their front-most process (docs/design/distributed.md, section 2).
TILE = 8                # pixels along a tile's side: one bit a tile in the tile maps
SHARED_1024_4 = 0.02    # records in tiles a slab in front also touches: 2.0 % at n = 1024, N = 4
T_RECORD = 6.2e-9       # s per own record: the tile count and mask pass, and the sorting pass
T_REPLAY = 20e-9        # s per record received and replayed by a tile's owner
T_PIXEL = 12.4e-9       # s per owned pixel: reopen check, half-coverage map, resolve, conversion
RECORD_BYTES = 12
PNG_BYTES = 4           # per pixel to the root: 8-bit PNG samples (16 with --raw-out)
# Assumptions.
THREADS = 32            # render threads per node (cores); compositing runs on one
NETWORKS = {"ib-100G": (2e-6, 10e9), "eth-10G": (20e-6, 1e9)}  # latency s, bandwidth B/s per node
IMBALANCE = 1.0         # slowest node's surface over the mean (1 for the sphere: equal area per slab)


def shared_fraction(n, N):
    """Records that travel: those in tiles shared with a slab in front. Shared tiles lie along the
    slab boundaries' images, so their share grows with the number of boundaries (N - 1) and shrinks
    as the image, measured in tiles, grows with n; at most every record travels (direct send)."""
    return min(1.0, SHARED_1024_4 * (N - 1) / 3 * 1024 / n)


def frame(n, N, pipeline, network):
    alpha, beta = NETWORKS[network]
    pixels = IMAGE_SIDE[0] * n * IMAGE_SIDE[1] * n
    surface = SURFACE_1024 * (n / 1024) ** 2
    cells = (n - 1) ** 3
    render_first = (T_BLOCK * cells + T_SURFACE * surface * IMBALANCE) / N / THREADS
    render_next = T_SURFACE * surface * IMBALANCE / N / THREADS
    events = EVENTS_PER_PIXEL[pipeline] * pixels
    shared = shared_fraction(n, N)
    tile_maps = (N - 1) * alpha + (N - 1) * pixels / (TILE * TILE * 8) / beta  # every node's to every node
    exchange = (N - 1) * alpha + RECORD_BYTES * shared * events / N / beta
    half_map = 2 * alpha * max(1, (N - 1).bit_length()) + 2 * pixels / 8 / beta  # allreduce, coverage only
    if pipeline != "coverage":
        half_map = 0.0
    gather = (N - 1) * alpha + PNG_BYTES * pixels / beta  # the root receives the image
    cpu = (T_RECORD * events + T_REPLAY * shared * events + T_PIXEL * pixels) / N
    composite = tile_maps + exchange + half_map + gather + cpu
    slab = n * n * (n / N + 3)  # bytes: the slab's planes and its ghost planes
    # partial image, masks and finished map of the render; the compositing's masks; records kept,
    # sent and received
    image = pixels * (16 + 2 + 1 + 2) + RECORD_BYTES * events / N * (1 + 2 * shared)
    return {"n": n, "nodes": N, "pipeline": pipeline, "network": network, "pixels": round(pixels),
            "render_first_s": round(render_first, 4), "render_s": round(render_next, 4),
            "shared_records": round(shared, 3), "tile_maps_s": round(tile_maps, 4), "exchange_s": round(exchange, 4),
            "half_map_s": round(half_map, 4), "gather_s": round(gather, 4), "composite_cpu_s": round(cpu, 4),
            "composite_s": round(composite, 4), "composite_share": round(composite / (render_next + composite), 3),
            "slab_gib": round(slab / 2**30, 2), "image_buffers_gib": round(image / 2**30, 2)}


if __name__ == "__main__":
    for n in (4096, 8192):
        for N in (16, 32, 64, 128, 256):
            for pipeline in ("coverage", "add"):
                for network in NETWORKS:
                    print(json.dumps(frame(n, N, pipeline, network)))
