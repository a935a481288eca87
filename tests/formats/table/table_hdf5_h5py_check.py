#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Reads an HDF5 table export with h5py as a Python user would, checks it against the layout of
formats/table/HDF5.md, and compares its arrays with the runtime's table, dumped by
table_hdf5_test.cpp as raw little-endian arrays in the order normal (f32 n x 3), area (f32 n),
flags (u8 n), residual (f32 n), remap (u32 index_count; exact schemes only).

    table_hdf5_h5py_check.py FILE.h5 DUMP

Prints "ok" and exits 0, or prints what differs and exits 1.
"""

import sys

import h5py
import numpy as np


def fail(message):
    print(f"table_hdf5_h5py_check: {message}")
    sys.exit(1)


def main():
    h5_path, dump_path = sys.argv[1], sys.argv[2]
    with h5py.File(h5_path, "r") as f:
        attrs = f.attrs
        for name in ("format", "format_version", "method", "scheme", "generator", "description", "vertex_order"):
            if not isinstance(attrs[name], str):
                fail(f"attribute {name} is {type(attrs[name]).__name__}, not str")
        if attrs["format"] != "isoplane-table" or attrs["format_version"] != "1.1":
            fail(f"format {attrs['format']!r} version {attrs['format_version']!r}")
        r, n, index_count = int(attrs["r"]), int(attrs["entry_count"]), int(attrs["index_count"])

        expected = {"normal": (np.float32, (n, 3)), "area": (np.float32, (n,)), "flags": (np.uint8, (n,)),
                    "residual": (np.float32, (n,)), "representative": (np.uint8, (n, 8))}
        if index_count:
            expected["remap"] = (np.uint32, (index_count,))
        for name, (dtype, shape) in expected.items():
            d = f[name]
            if d.dtype != dtype or d.shape != shape:
                fail(f"/{name} is {d.dtype} {d.shape}, expected {np.dtype(dtype)} {shape}")
            if n and (d.chunks is None or d.compression != "gzip"):
                fail(f"/{name} is not chunked and deflated (chunks {d.chunks}, compression {d.compression})")
            for a in ("description", "units"):
                if not isinstance(d.attrs[a], str):
                    fail(f"/{name} attribute {a} is not str")
        if list(f["flags"].attrs["flag_names"]) != ["empty", "ambiguous", "hole"]:
            fail(f"/flags flag_names {f['flags'].attrs['flag_names']!r}")
        if list(f["flags"].attrs["flag_values"]) != [1, 2, 4]:
            fail(f"/flags flag_values {f['flags'].attrs['flag_values']!r}")

        dump = open(dump_path, "rb").read()
        offset = 0

        def take(dtype, count):
            nonlocal offset
            a = np.frombuffer(dump, dtype=np.dtype(dtype).newbyteorder("<"), count=count, offset=offset)
            offset += a.nbytes
            return a

        runtime = {"normal": take(np.float32, 3 * n).reshape(n, 3), "area": take(np.float32, n),
                   "flags": take(np.uint8, n), "residual": take(np.float32, n)}
        if index_count:
            runtime["remap"] = take(np.uint32, index_count)
        if offset != len(dump):
            fail(f"the dump has {len(dump)} bytes, expected {offset}")
        for name, a in runtime.items():
            if not np.array_equal(f[name][...], a):
                fail(f"/{name} differs from the runtime's table at {np.count_nonzero(f[name][...] != a)} values")

        rep = f["representative"][...]
        if n and rep.max() >= r:
            fail(f"/representative holds {rep.max()}, not below r = {r}")

        # The symmetry table: each matrix is the signed permutation its axis and flip rows name,
        # and the vertex permutation is where that map sends each unit-cell vertex.
        sym = f["symmetry"]
        vertex, axis, flip, matrix = (sym[k][...] for k in ("vertex", "axis", "flip", "matrix"))
        if vertex.shape != (48, 8) or axis.shape != (48, 3) or flip.shape != (48, 3) or matrix.shape != (48, 3, 3):
            fail("/symmetry has the wrong shapes")
        corners = np.array([[(i >> 2) & 1, (i >> 1) & 1, i & 1] for i in range(8)])
        for g in range(48):
            m = np.zeros((3, 3), dtype=np.int8)
            for k in range(3):
                m[k, axis[g, k]] = -1 if flip[g, k] else 1
            if not np.array_equal(m, matrix[g]):
                fail(f"/symmetry/matrix[{g}] is not the map of axis and flip")
            q = np.where(flip[g] == 1, 1 - corners[:, axis[g]], corners[:, axis[g]])
            moved = q[:, 0] << 2 | q[:, 1] << 1 | q[:, 2]
            if not np.array_equal(moved, vertex[g]):
                fail(f"/symmetry/vertex[{g}] is not where the map sends the vertices")
        if len({tuple(v) for v in vertex}) != 48:
            fail("/symmetry/vertex has repeated permutations")
    print("ok")


if __name__ == "__main__":
    main()
