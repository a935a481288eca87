#!/usr/bin/env python3
"""The cost model of docs/distributed.md: isorender-mpi's time per frame and memory per node for a
sphere-like surface in an n^3 uint8 volume on N nodes. Prints one JSON line per (n, N, pipeline,
network). Every parameter is a figure measured on the 2-core machine of docs/distributed.md (one
thread per process, the machine shared with other jobs) or a stated assumption; change them here."""
import json

# Measured (docs/distributed.md, "Measured"): one thread, builtin:sphere:1024, default view.
T_BLOCK = 0.8e-9        # s per cell: min-max blocks, read every sample once (first frame of a volume)
T_SURFACE = 0.3e-6      # s per surface cell visited: quantize, look up, composite
SURFACE_1024 = 4.29e6   # surface cells of the sphere at n = 1024 (grows as n^2)
IMAGE_SIDE = (1.365, 1.406)  # default view (30, 20), scale 1: width, height per n
EVENTS_PER_PIXEL = {"coverage": 1.78, "add": 5.30}  # change records per image pixel, any N (sphere)
T_EVENT = 0.28e-6       # s per record: bucket by destination (0.13 us) + replay (0.15 us), one core
GATHER_BYTES = {"coverage": 18, "add": 18}  # per pixel to the root: float RGBA + sub-sample mask
RECORD_BYTES = 12
# Assumptions.
THREADS = 32            # render threads per node (cores)
NETWORKS = {"ib-100G": (2e-6, 10e9), "eth-10G": (20e-6, 1e9)}  # latency s, bandwidth B/s per node
IMBALANCE = 1.0         # slowest node's surface over the mean (1 for the sphere: equal area per slab)


def frame(n, N, pipeline, network):
    alpha, beta = NETWORKS[network]
    pixels = IMAGE_SIDE[0] * n * IMAGE_SIDE[1] * n
    surface = SURFACE_1024 * (n / 1024) ** 2
    cells = (n - 1) ** 3
    render_first = (T_BLOCK * cells + T_SURFACE * surface * IMBALANCE) / N / THREADS
    render_next = T_SURFACE * surface * IMBALANCE / N / THREADS
    events = EVENTS_PER_PIXEL[pipeline] * pixels
    exchange = (N - 1) * alpha + RECORD_BYTES * events / N / beta
    gather = (N - 1) * alpha + GATHER_BYTES[pipeline] * pixels / beta
    cpu = T_EVENT * events / N
    composite = exchange + gather + cpu
    slab = n * n * (n / N + 3)  # bytes: the slab's planes and its ghost planes
    image = pixels * (16 + 2 + 1) + 2 * RECORD_BYTES * events / N  # partial image, masks, map, records
    return {"n": n, "nodes": N, "pipeline": pipeline, "network": network, "pixels": round(pixels),
            "render_first_s": round(render_first, 4), "render_s": round(render_next, 4),
            "exchange_s": round(exchange, 4), "gather_s": round(gather, 4), "composite_cpu_s": round(cpu, 4),
            "composite_s": round(composite, 4), "composite_share": round(composite / (render_next + composite), 3),
            "slab_gib": round(slab / 2**30, 2), "image_buffers_gib": round(image / 2**30, 2)}


if __name__ == "__main__":
    for n in (4096, 8192):
        for N in (16, 32, 64, 128, 256):
            for pipeline in ("coverage", "add"):
                for network in NETWORKS:
                    print(json.dumps(frame(n, N, pipeline, network)))
