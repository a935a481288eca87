#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""An isoplane table reader written from the format's specification (SPEC.md beside this file)
alone, as a second implementation that checks the SPEC says enough: it shares no code with the C++
runtime. Debian's python3 with numpy and zstandard (scripts/setup.sh installs them).

    reference_reader.py TABLE [TUPLE ...]   prints the header, and the look-up of each TUPLE
                                            (8 digits, e.g. 01234567) as a JSON line

As a module: read_table(path) -> Table (validated as SPEC section 7 asks, with full verification),
Table.lookup(tuples) for an (n, 8) array of values. Section numbers below are the SPEC's.
"""
import json
import struct
import sys
import zlib

import numpy as np
import zstandard

HEADER_BYTES = 128
RECORD_BYTES = 64
MAGIC = b"ISOPLTAB"
KIND_NAMES = {1: "geometry", 2: "flags", 3: "residual", 4: "remap", 5: "scene-classes", 0x8001: "entry-errors"}
METHODS = ["all-voxels", "edge-crossings", "sans-clamped", "vector-area"]
SCHEMES = ["full", "paper", "exact48", "exact96"]
FULL, PAPER, EXACT48, EXACT96 = range(4)
REMAP_MISSING = 0xFFFFFFFF


class TableError(Exception):
    pass


# --- Section 5.1: the symmetries -------------------------------------------------------------

PERMUTATIONS = [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]


def symmetry(s):
    """(vertex map i -> g(i), signed permutation matrix M) of symmetry number s."""
    perm, mask = divmod(s, 8)
    axis = PERMUTATIONS[perm]
    flip = [(mask >> 2) & 1, (mask >> 1) & 1, mask & 1]
    vertex = []
    for i in range(8):
        p = [(i >> 2) & 1, (i >> 1) & 1, i & 1]
        q = [p[axis[k]] ^ flip[k] for k in range(3)]
        vertex.append(4 * q[0] + 2 * q[1] + q[2])
    m = np.zeros((3, 3), dtype=np.float32)
    for k in range(3):
        m[k][axis[k]] = -1.0 if flip[k] else 1.0
    return vertex, m


SYMMETRY_VERTEX = np.array([symmetry(s)[0] for s in range(48)], dtype=np.int64)   # (48, 8)
SYMMETRY_MATRIX = np.array([symmetry(s)[1] for s in range(48)], dtype=np.float32)  # (48, 3, 3)


def apply_symmetry(s, v):
    """(g.v)[g(i)] = v[i] for an (n, 8) array and one or n symmetry numbers."""
    s = np.broadcast_to(np.asarray(s), (v.shape[0],))
    out = np.empty_like(v)
    rows = np.arange(v.shape[0])
    for i in range(8):
        out[rows, SYMMETRY_VERTEX[s, i]] = v[:, i]
    return out


# --- Section 5.2: paper form -----------------------------------------------------------------

# The stable order of (w1, w2, w4), as vertex numbers (A, B, C), -> the permutation number.
ORDER_TO_PERM = {(1, 2, 4): 0, (4, 2, 1): 5, (4, 1, 2): 3, (2, 4, 1): 4, (1, 4, 2): 2, (2, 1, 4): 1}
_PERM_OF_CODE = np.full(512, -1, dtype=np.int64)  # code A + 8 B + 64 C
for _order, _perm in ORDER_TO_PERM.items():
    _PERM_OF_CODE[_order[0] + 8 * _order[1] + 64 * _order[2]] = _perm


def paper_form(v):
    """(c, matrix of g1, number of g1) for an (n, 8) int array of tuples."""
    n = v.shape[0]
    rows = np.arange(n)[:, None]
    j = np.argmin(v, axis=1)                      # numpy's argmin returns the first minimum
    w = v[rows, np.arange(8)[None, :] ^ j[:, None]]
    neighbours = np.array([1, 2, 4])
    order = np.argsort(w[:, [1, 2, 4]], axis=1, kind="stable")
    abc = neighbours[order]                       # (n, 3): A, B, C
    k = np.arange(8)[None, :]
    sigma = np.where(k & 1, abc[:, 0:1], 0) | np.where(k & 2, abc[:, 1:2], 0) | np.where(k & 4, abc[:, 2:3], 0)
    c = w[rows, sigma]
    perm = _PERM_OF_CODE[abc[:, 0] + 8 * abc[:, 1] + 64 * abc[:, 2]]
    # g1 = (8 perm) o j: matrix M_perm M_j; as a number, the symmetry whose vertex map is the
    # composition (checked below against the tuple action, so the SPEC's two descriptions agree).
    matrix = np.einsum("nij,njk->nik", SYMMETRY_MATRIX[8 * perm], SYMMETRY_MATRIX[j])
    composed = SYMMETRY_VERTEX[8 * perm][np.arange(n)[:, None], SYMMETRY_VERTEX[j]]
    number = np.full(n, -1, dtype=np.int64)
    for s in range(48):
        number[np.all(composed == SYMMETRY_VERTEX[s][None, :], axis=1)] = s
    if n and not np.array_equal(apply_symmetry(number, v), c):
        raise AssertionError("SPEC 5.1 and 5.2 disagree: g1.v is not the paper form")
    if n and not (np.all(c[:, 0] == v.min(axis=1)) and np.all(c[:, 1] <= c[:, 2]) and np.all(c[:, 2] <= c[:, 4])):
        raise AssertionError("paper form is not sorted")
    return c, matrix, number


# --- Section 5.3: entry numbering ------------------------------------------------------------

def t2(n):
    return n * (n + 1) // 2


def t3(n):
    return n * (n + 1) * (n + 2) // 6


def paper_count(r):
    return sum(t3(r - a) * (r - a) ** 4 for a in range(r))


def paper_index(c, r):
    """The formula of section 5.3 for an (n, 8) array of paper-form tuples."""
    c = c.astype(np.int64)
    a, b, cc, d = c[:, 0], c[:, 1], c[:, 2], c[:, 4]
    s = r - a
    before_a = np.array([sum(t3(r - x) * (r - x) ** 4 for x in range(a0)) for a0 in range(r)], dtype=np.int64)
    # Σ_{b'=a}^{b-1} T2(r-b') as prefix sums P2(b) - P2(a), likewise Σ_{c'=b}^{c-1} (r-c').
    p2 = np.concatenate([[0], np.cumsum([t2(r - x) for x in range(r)])]).astype(np.int64)
    p1 = np.concatenate([[0], np.cumsum([r - x for x in range(r)])]).astype(np.int64)
    inner = (p2[b] - p2[a]) + (p1[cc] - p1[b]) + (d - cc)
    rest = (((c[:, 3] - a) * s + (c[:, 5] - a)) * s + (c[:, 6] - a)) * s + (c[:, 7] - a)
    return before_a[a] + s ** 4 * inner + rest


def full_index(v, r):
    out = np.zeros(v.shape[0], dtype=np.int64)
    for i in range(8):
        out = out * r + v[:, i]
    return out


def burnside48(r):
    total = 0
    for s in range(48):
        total += r ** len(cycles(SYMMETRY_VERTEX[s]))
    return total // 48


def burnside96(r):
    total = 0
    for s in range(48):
        lengths = cycles(SYMMETRY_VERTEX[s])
        plain, complemented = r ** len(lengths), 1
        for length in lengths:
            complemented *= r if length % 2 == 0 else r % 2
        total += plain + complemented
    return total // 96


def cycles(vertex):
    seen, lengths = [False] * 8, []
    for i in range(8):
        if seen[i]:
            continue
        length, k = 0, i
        while not seen[k]:
            seen[k], k, length = True, int(vertex[k]), length + 1
        lengths.append(length)
    return lengths


def expected_entries(scheme, r):
    return [r ** 8, paper_count(r), burnside48(r), burnside96(r)][scheme]


# --- Sections 2-4 and 7: the file ------------------------------------------------------------

class Table:
    pass


def read_table(path):
    with open(path, "rb") as f:
        data = f.read()
    return parse_table(data, path)


def parse_table(data, name):
    def fail(problem):
        raise TableError(f"{name}: {problem}")

    t = Table()
    t.name = name
    if len(data) < HEADER_BYTES:
        fail(f"is truncated: {len(data)} bytes, a header needs 128")
    if data[:8] != MAGIC:
        fail("is a bare zstd stream" if data[:4] == b"\x28\xb5\x2f\xfd" else "has a bad magic")
    (major, minor, header_bytes, r, method, scheme, encoding, flags, level, entries, index_count,
     section_count, directory_crc) = struct.unpack_from("<HHIIBBBBdQQII", data, 8)
    generator = data[56:88]
    header_crc, = struct.unpack_from("<I", data, 124)
    if major != 1:
        fail(f"has major version {major}")
    if header_bytes != 128:
        fail("has a header size other than 128")
    if zlib.crc32(data[:124]) != header_crc:
        fail("has a header checksum mismatch")
    if any(data[88:124]):
        fail("has reserved header bytes set")
    if flags & ~1:
        fail("has reserved header flag bits set")
    if generator[31] != 0:
        fail("has a generator without its NUL")
    if not 2 <= r <= 10:
        fail(f"has range {r}")
    if method >= len(METHODS):
        fail(f"has method {method}")
    if scheme > 3:
        fail(f"has scheme {scheme}")
    if encoding != 1:
        fail(f"has payload encoding {encoding}")
    if not (np.isfinite(level) and 0 <= level <= r - 1):
        fail(f"has level {level}")
    if scheme == EXACT96 and (r % 2 or level != (r - 1) / 2):
        fail("is exact96 with odd r or another level than (r-1)/2")
    scene = bool(flags & 1)
    exact = scheme in (EXACT48, EXACT96)
    if scene and not exact:
        fail("is a scene subset of a scheme other than exact48/96")
    full = expected_entries(scheme, r)
    if (entries > full) if scene else (entries != full):
        fail(f"has {entries} entries, expected {full}")
    if index_count != (paper_count(r) if exact else 0):
        fail(f"has index count {index_count}")
    if not 1 <= section_count <= 16:
        fail(f"has {section_count} sections")
    directory_end = HEADER_BYTES + RECORD_BYTES * section_count
    if len(data) < directory_end:
        fail("is truncated inside its directory")
    directory = data[HEADER_BYTES:directory_end]
    if zlib.crc32(directory) != directory_crc:
        fail("has a directory checksum mismatch")

    records = []
    for i in range(section_count):
        rec = struct.unpack_from("<IHHQQQQIII12s", directory, RECORD_BYTES * i)
        records.append(dict(zip(["kind", "codec", "reserved0", "offset", "stored_bytes", "raw_bytes", "element_count",
                                 "element_bytes", "stored_crc", "raw_crc", "reserved1"], rec)))
    required = {1: (16, entries), 2: (1, entries), 3: (4, entries)}
    if exact:
        required[4] = (4, index_count)
    if scene:
        required[5] = (4, entries)
    optional_shapes = {4: (4, index_count), 5: (4, entries)}
    kinds = set()
    for rec in records:
        kname = KIND_NAMES.get(rec["kind"], f"kind {rec['kind']}")
        if rec["reserved0"] or any(rec["reserved1"]):
            fail(f"section {kname} has reserved bytes set")
        if rec["codec"] > 1:
            fail(f"section {kname} has codec {rec['codec']}")
        if rec["offset"] % 64 or rec["offset"] < directory_end:
            fail(f"section {kname} is misplaced")
        if rec["offset"] + rec["stored_bytes"] > len(data):
            fail(f"is truncated: section {kname} runs past the end")
        if rec["element_bytes"] == 0 or rec["raw_bytes"] != rec["element_count"] * rec["element_bytes"]:
            fail(f"section {kname} has inconsistent sizes")
        if rec["codec"] == 0 and rec["stored_bytes"] != rec["raw_bytes"]:
            fail(f"section {kname} is raw with differing sizes")
        if rec["kind"] in kinds:
            fail(f"has two {kname} sections")
        kinds.add(rec["kind"])
        shape = required.get(rec["kind"]) or optional_shapes.get(rec["kind"])
        if shape and (rec["element_bytes"], rec["element_count"]) != shape:
            fail(f"section {kname} has the wrong size")
        if rec["kind"] == 0x8001 and (rec["element_bytes"] != 4 or entries == 0 or rec["element_count"] % entries):
            fail("entry-errors is not whole float32 rows")
        if rec["kind"] < 0x8000 and rec["kind"] not in KIND_NAMES:
            fail(f"has an unknown required section {kname}")
    for a in records:
        for b in records:
            if a is not b and a["stored_bytes"] and b["stored_bytes"] and \
                    a["offset"] < b["offset"] + b["stored_bytes"] and b["offset"] < a["offset"] + a["stored_bytes"]:
                fail("has overlapping sections")
    for kind in required:
        if kind not in kinds:
            fail(f"lacks its {KIND_NAMES[kind]} section")

    decoded = {}
    for rec in records:
        kname = KIND_NAMES.get(rec["kind"], f"kind {rec['kind']}")
        stored = data[rec["offset"]:rec["offset"] + rec["stored_bytes"]]
        if zlib.crc32(stored) != rec["stored_crc"]:
            fail(f"section {kname} has a stored checksum mismatch")
        raw = stored
        if rec["codec"] == 1:
            try:
                params = zstandard.get_frame_parameters(stored)
                if params.content_size != rec["raw_bytes"]:
                    fail(f"section {kname} has a zstd frame of another size")
                raw = zstandard.ZstdDecompressor().decompress(stored, max_output_size=rec["raw_bytes"])
            except zstandard.ZstdError as e:
                fail(f"section {kname} does not decompress: {e}")
            if len(raw) != rec["raw_bytes"]:
                fail(f"section {kname} decompresses to a wrong size")
        if zlib.crc32(raw) != rec["raw_crc"]:
            fail(f"section {kname} has a decoded checksum mismatch")
        decoded[rec["kind"]] = raw

    t.r, t.level, t.method, t.scheme, t.entries, t.index_entries = r, level, method, scheme, entries, index_count
    t.scene_subset = scene
    t.version = (major, minor)
    t.generator = generator.split(b"\0", 1)[0].decode("utf-8", "replace")
    t.records = records
    t.geometry = np.frombuffer(decoded[1], dtype="<f4").reshape(entries, 4)
    t.flags = np.frombuffer(decoded[2], dtype=np.uint8)
    t.residual = np.frombuffer(decoded[3], dtype="<f4")
    t.remap = np.frombuffer(decoded[4], dtype="<u4") if 4 in decoded else None
    t.scene_classes = np.frombuffer(decoded[5], dtype="<u4") if 5 in decoded else None
    if 0x8001 in decoded:
        t.entry_errors = np.frombuffer(decoded[0x8001], dtype="<f4").reshape(entries, -1)
    else:
        t.entry_errors = None
    if np.any(t.flags & ~np.uint8(7)):
        fail("has reserved entry flag bits set")
    if not np.all(np.isfinite(t.geometry)) or not np.all(np.isfinite(t.residual)):
        fail("has a value that is not finite")
    if t.remap is not None:
        w = t.remap.astype(np.int64)
        ok = ((w >> 31) == 0) & ((w & 0xFFFFFF) < entries) & (((w >> 24) & 63) < 48)
        if scheme != EXACT96:
            ok &= ((w >> 30) & 1) == 0
        if scene:
            ok |= w == REMAP_MISSING
        if not np.all(ok):
            fail(f"remap word {int(np.argmin(ok))} is invalid")
    t.lookup = lambda tuples: lookup(t, tuples)
    return t


# --- Section 5.4: look-up --------------------------------------------------------------------

def lookup(t, tuples):
    """dict of numpy arrays: normal (n, 3) float32, area, residual (float32), flags (uint8, with
    8 = "missing" for a class a scene subset lacks), entry (uint32, 0xFFFFFFFF when missing)."""
    v = np.asarray(tuples, dtype=np.int64).reshape(-1, 8)
    n = v.shape[0]
    if np.any(v >= t.r) or np.any(v < 0):
        raise ValueError("tuple value outside 0..r-1")
    missing = np.zeros(n, dtype=bool)
    complement = np.zeros(n, dtype=bool)
    if t.scheme == FULL:
        entry = full_index(v, t.r)
        matrix_t = np.broadcast_to(np.eye(3, dtype=np.float32), (n, 3, 3))
    else:
        c, m1, _ = paper_form(v)
        p = paper_index(c, t.r)
        if t.scheme == PAPER:
            entry = p
            total = m1
        else:
            w = t.remap[p].astype(np.int64)
            missing = w == REMAP_MISSING
            entry = np.where(missing, 0, w & 0xFFFFFF)
            s = np.where(missing, 0, (w >> 24) & 63)
            complement = ((w >> 30) & 1).astype(bool) & ~missing
            # normal_v = M_g1^T (M_s^T n) = (M_s M_g1)^T n
            total = np.einsum("nij,njk->nik", SYMMETRY_MATRIX[s], m1)
        matrix_t = np.transpose(total, (0, 2, 1))
    g = t.geometry[entry]
    normal = np.einsum("nij,nj->ni", matrix_t, g[:, :3]).astype(np.float32)
    normal = np.where(complement[:, None], -normal, normal)
    out = {
        "normal": np.where(missing[:, None], np.float32(0), normal).astype(np.float32),
        "area": np.where(missing, np.float32(0), g[:, 3]).astype(np.float32),
        "residual": np.where(missing, np.float32(0), t.residual[entry]).astype(np.float32),
        "flags": np.where(missing, np.uint8(8), t.flags[entry]).astype(np.uint8),
        "entry": np.where(missing, 0xFFFFFFFF, entry).astype(np.uint32),
    }
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        t = read_table(argv[1])
    except (TableError, OSError) as e:
        print(f"reference_reader.py: {e}", file=sys.stderr)
        return 1
    print(json.dumps({"file": argv[1], "version": "%d.%d" % t.version, "r": t.r, "level": t.level,
                      "method": METHODS[t.method], "scheme": SCHEMES[t.scheme], "entries": t.entries,
                      "index_entries": t.index_entries, "scene_subset": t.scene_subset, "generator": t.generator}))
    for text in argv[2:]:
        v = np.array([[int(ch) for ch in text]])
        res = t.lookup(v)
        print(json.dumps({"tuple": text, "entry": int(res["entry"][0]), "area": float(res["area"][0]),
                          "normal": [float(x) for x in res["normal"][0]], "residual": float(res["residual"][0]),
                          "flags": int(res["flags"][0])}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
