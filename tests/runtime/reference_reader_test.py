#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The SPEC-only Python reader (runtime/reference_reader.py) against the runtime, through
the C API (runtime/isoplane_c.h, loaded with ctypes, so that no C++ tool stands between them):

- every file is accepted by both or refused by both;
- for an accepted file, every info field, and every field of the look-up (normal, area, residual,
  flags, entry) of every paper-form tuple (so every paper index, hence every entry), of 100,000
  random tuples and, for full tables, of every tuple, compare equal;
- the files named in tables/MANIFEST.tsv have its SHA-256 (they are the golden standard files);
- the test vectors of SPEC.md section 9 hold for both readers.

    reference_reader_test.py --lib LIBRARY --reader reference_reader.py --spec SPEC.md
                             --manifest MANIFEST.tsv [--require-golden N] [--also FOLDER] FILE_OR_FOLDER...
"""
import argparse
import ctypes
import glob
import hashlib
import importlib.util
import os
import re
import sys

import numpy as np

ref = None  # the reader module, loaded from --reader


class Info(ctypes.Structure):
    _fields_ = [("r", ctypes.c_int), ("level", ctypes.c_double), ("method", ctypes.c_int), ("scheme", ctypes.c_int),
                ("entries", ctypes.c_uint64), ("index_entries", ctypes.c_uint64), ("scene_subset", ctypes.c_int),
                ("method_name", ctypes.c_char_p), ("scheme_name", ctypes.c_char_p), ("generator", ctypes.c_char_p)]


RESULT = np.dtype([("normal", "<f4", 3), ("area", "<f4"), ("residual", "<f4"), ("entry", "<u4"), ("flags", "u1")],
                  align=True)


class Runtime:
    def __init__(self, path):
        lib = ctypes.CDLL(path)
        lib.isoplane_table_open.restype = ctypes.c_void_p
        lib.isoplane_table_open.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_int]
        lib.isoplane_table_close.argtypes = [ctypes.c_void_p]
        lib.isoplane_table_get_info.argtypes = [ctypes.c_void_p, ctypes.POINTER(Info)]
        lib.isoplane_table_lookup_batch.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
        lib.isoplane_last_error.restype = ctypes.c_char_p
        lib.isoplane_table_entry_errors.restype = ctypes.POINTER(ctypes.c_float)
        lib.isoplane_table_entry_errors.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_size_t)]
        self.lib = lib

    def open(self, path):
        handle = self.lib.isoplane_table_open(path.encode(), 0, 0)  # full verification, mapped
        return handle, (None if handle else self.lib.isoplane_last_error().decode())

    def info(self, handle):
        out = Info()
        assert self.lib.isoplane_table_get_info(handle, ctypes.byref(out)) == 0
        return out

    def entry_errors(self, handle, entries):
        columns = ctypes.c_size_t(0)
        rows = self.lib.isoplane_table_entry_errors(handle, ctypes.byref(columns))
        if not rows:
            return None
        return np.ctypeslib.as_array(rows, shape=(entries * columns.value,)).reshape(entries, columns.value).copy()

    def lookup(self, handle, tuples):
        tuples = np.ascontiguousarray(tuples, dtype=np.uint8)
        out = np.zeros(tuples.shape[0], dtype=RESULT)
        if self.lib.isoplane_table_lookup_batch(handle, tuples.ctypes.data, tuples.shape[0], out.ctypes.data) != 0:
            raise RuntimeError(self.lib.isoplane_last_error().decode())
        return out


def paper_form_tuples(r):
    """Every paper-form tuple in paper-index order, in blocks of one a each."""
    for a in range(r):
        s = r - a
        rest = np.stack(np.meshgrid(*[np.arange(a, r)] * 4, indexing="ij"), axis=-1).reshape(-1, 4)
        blocks = []
        for b in range(a, r):
            for c in range(b, r):
                for d in range(c, r):
                    t = np.empty((s ** 4, 8), dtype=np.uint8)
                    t[:, 0], t[:, 1], t[:, 2], t[:, 4] = a, b, c, d
                    t[:, 3], t[:, 5], t[:, 6], t[:, 7] = rest[:, 0], rest[:, 1], rest[:, 2], rest[:, 3]
                    blocks.append(t)
        yield np.concatenate(blocks)


def tuple_sets(t):
    yield "paper-form", None  # marker: handled by the caller in chunks
    rng = np.random.default_rng(12345)
    yield "random", rng.integers(0, t.r, size=(100000, 8), dtype=np.uint8)
    if t.scheme == ref.FULL and t.r ** 8 <= 1 << 20:
        digits = np.indices([t.r] * 8).reshape(8, -1).T
        yield "every tuple", digits.astype(np.uint8)


def compare(name, what, mine, theirs, problems):
    for field in ("area", "residual", "flags", "entry"):
        bad = np.nonzero(mine[field] != theirs[field])[0]
        if bad.size:
            problems.append(f"{name}: {what}: {field} differs on {bad.size} tuples, first at {bad[0]}: "
                            f"python {mine[field][bad[0]]} runtime {theirs[field][bad[0]]}")
    bad = np.nonzero(np.any(mine["normal"] != theirs["normal"], axis=1))[0]
    if bad.size:
        problems.append(f"{name}: {what}: normal differs on {bad.size} tuples, first at {bad[0]}: "
                        f"python {mine['normal'][bad[0]]} runtime {theirs['normal'][bad[0]]}")


def check_file(path, runtime, golden, problems):
    name = os.path.basename(path)
    handle, error = runtime.open(path)
    try:
        t = ref.read_table(path)
        mine_error = None
    except ref.TableError as e:
        t, mine_error = None, str(e)
    if (handle is None) != (t is None):
        problems.append(f"{name}: runtime {'refuses (' + error + ')' if error else 'accepts'}, "
                        f"python {'refuses (' + mine_error + ')' if mine_error else 'accepts'}")
        if handle:
            runtime.lib.isoplane_table_close(handle)
        return 0
    if t is None:
        print(f"{name}: refused by both")
        return 0
    try:
        info = runtime.info(handle)
        fields = [("r", t.r, info.r), ("level", t.level, info.level), ("method", t.method, info.method),
                  ("scheme", t.scheme, info.scheme), ("entries", t.entries, info.entries),
                  ("index_entries", t.index_entries, info.index_entries),
                  ("scene_subset", int(t.scene_subset), info.scene_subset),
                  ("generator", t.generator, info.generator.decode())]
        for field, mine, theirs in fields:
            if mine != theirs:
                problems.append(f"{name}: info {field}: python {mine!r} runtime {theirs!r}")
        theirs_errors = runtime.entry_errors(handle, t.entries)
        if (theirs_errors is None) != (t.entry_errors is None):
            problems.append(f"{name}: entry-errors section seen by one reader only")
        elif theirs_errors is not None and not np.array_equal(theirs_errors.view(np.uint32),
                                                              t.entry_errors.view(np.uint32)):
            problems.append(f"{name}: entry-errors rows differ")
        count = 0
        for what, tuples in tuple_sets(t):
            chunks = paper_form_tuples(t.r) if tuples is None else [tuples]
            expected_index = 0
            for chunk in chunks:
                if tuples is None and t.scheme != ref.FULL:
                    # The formula of SPEC 5.3 must number the enumeration 0, 1, 2, ...
                    p = ref.paper_index(chunk.astype(np.int64), t.r)
                    if not np.array_equal(p, np.arange(expected_index, expected_index + len(chunk))):
                        problems.append(f"{name}: the paper index formula does not number the paper forms in order")
                    expected_index += len(chunk)
                for start in range(0, len(chunk), 1 << 18):
                    part = chunk[start:start + (1 << 18)]
                    compare(name, what, t.lookup(part), runtime.lookup(handle, part), problems)
                    count += len(part)
        state = ("golden, " if name in golden else "") + ("entry errors compared, " if theirs_errors is not None else "")
        print(f"{name}: {state}{ref.SCHEMES[t.scheme]} r = {t.r}, {t.entries} entries, {count} look-ups compared")
        return count
    finally:
        runtime.lib.isoplane_table_close(handle)


def check_vectors(spec, files, runtime, problems):
    """SPEC section 9: | file | tuple | entry | area | normal | flags |"""
    text = open(spec, encoding="utf-8").read()
    section = text[text.index("## 9. Test vectors"):]
    rows = re.findall(r"^\| `([^`]+)` \| `(\d{8})` \| (\d+) \| ([-0-9.e]+) \| \(([^)]*)\) \| (\d+) \|$", section, re.M)
    by_name = {os.path.basename(f): f for f in files}
    checked = 0
    for file_name, digits, entry, area, normal, flags in rows:
        if file_name not in by_name:
            problems.append(f"SPEC test vector names {file_name}, which the test was not given")
            continue
        v = np.array([[int(ch) for ch in digits]], dtype=np.uint8)
        t = ref.read_table(by_name[file_name])
        mine = t.lookup(v)
        handle, error = runtime.open(by_name[file_name])
        theirs = runtime.lookup(handle, v)
        runtime.lib.isoplane_table_close(handle)
        want_normal = np.array([float(x) for x in normal.split(",")], dtype=np.float32)
        for who, got in (("python", mine), ("runtime", theirs)):
            ok = (int(got["entry"][0]) == int(entry) and got["area"][0] == np.float32(float(area)) and
                  np.array_equal(got["normal"][0], want_normal) and int(got["flags"][0]) == int(flags))
            if not ok:
                problems.append(f"SPEC vector {file_name} {digits}: {who} gives entry {got['entry'][0]} area "
                                f"{got['area'][0]!r} normal {got['normal'][0]} flags {got['flags'][0]}")
        checked += 1
    if checked == 0:
        problems.append("SPEC.md section 9 has no test vectors")
    print(f"SPEC test vectors: {checked} checked")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--lib", required=True)
    parser.add_argument("--reader", required=True)
    parser.add_argument("--spec", required=True)
    parser.add_argument("--manifest", required=True)
    parser.add_argument("--require-golden", type=int, default=1)
    parser.add_argument("--also", action="append", default=[],
                        help="a folder whose tables are read too when it exists (tables/generated)")
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    global ref
    spec = importlib.util.spec_from_file_location("reference_reader", args.reader)
    ref = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ref)
    runtime = Runtime(args.lib)
    golden = {}
    for line in open(args.manifest, encoding="utf-8"):
        if not line.startswith("#") and line.strip():
            cols = line.rstrip("\n").split("\t")
            golden[cols[0]] = cols[7]
    problems, golden_seen = [], 0
    files = []
    for f in args.files + [d for d in args.also if os.path.isdir(d)]:
        files += sorted(glob.glob(os.path.join(f, "*.iptab"))) if os.path.isdir(f) else [f]
    for f in files:
        name = os.path.basename(f)
        if name in golden:
            digest = hashlib.sha256(open(f, "rb").read()).hexdigest()
            if digest != golden[name]:
                problems.append(f"{name}: SHA-256 {digest} is not the manifest's {golden[name]}")
            golden_seen += 1
        check_file(f, runtime, golden, problems)
    if golden_seen < args.require_golden:
        problems.append(f"only {golden_seen} files of tables/MANIFEST.tsv were given, {args.require_golden} required")
    check_vectors(args.spec, files, runtime, problems)
    for p in problems:
        print("MISMATCH " + p)
    print(f"{len(files)} files, {golden_seen} golden, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
