#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that the C API mirrors every C++ enum it stands for, enumerator by enumerator, and
that every registry row is the C API's and the docs' too.

runtime/isoplane.h declares the C++ enums; runtime/isoplane_c.h their C twins, named
PREFIX + the enumerator in upper snake case (Method::EdgeCrossings -> ISOPLANE_METHOD_EDGE_CROSSINGS,
EntryFlag's kFlagHole -> ISOPLANE_FLAG_HOLE). For every enumerator of a mirrored enum this names
  - a C++ enumerator without its C twin, or a twin with another value;
  - a C enumerator of a mirrored prefix without a C++ enumerator;
  - a pair that runtime/isoplane_c.cpp does not tie with a static_assert (so the compiler checks it).

The registries (docs/design/registries.md): runtime/methods.h's kMethodRows, one per Method in
enumerator order, each naming its C twin (which must hold the method's value), and the same
names in the same order in runtime/reference_reader.py's METHODS (the second reader, written
from the spec, keeps its own list);
formats/volume/registry.cpp's volume format rows and formats/volume/scalar_type.h's sample type
rows. Every method name, format name and sample type name must appear, as a whole word, in the
user docs (README.md, docs/**/*.md, formats/volume/SPEC.md, runtime/SPEC.md), since the help
texts are generated from the same rows.

Usage: check_c_enums.py [SOURCE_DIR] | --self-test. Prints each problem; exits 1 when there is
one, 0 otherwise. --self-test runs the checker on made-up headers, one clean and one per fault.
"""
import os
import re
import sys
import tempfile

# C++ enum -> (C prefix, the prefix its C++ enumerators carry, stripped before conversion).
MIRRORED = {
    "Method": ("ISOPLANE_METHOD_", ""),
    "Scheme": ("ISOPLANE_SCHEME_", ""),
    "EntryFlag": ("ISOPLANE_FLAG_", "kFlag"),
    "Verify": ("ISOPLANE_VERIFY_", ""),
    "Load": ("ISOPLANE_LOAD_", ""),
}
ENUM = re.compile(r"\benum\s+(?:class\s+)?(\w+)\s*(?::\s*[\w:]+\s*)?\{(.*?)\}", re.S)
C_ENUMERATOR = re.compile(r"\b(ISOPLANE_[A-Z0-9_]+)\s*=\s*(\d+)")


def strip_comments(text):
    return re.sub(r"/\*.*?\*/", " ", re.sub(r"//[^\n]*", " ", text), flags=re.S)


def upper_snake(name):
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name).upper()


def cpp_enumerators(text):
    """{enum name: [(enumerator, value)]} of the mirrored enums, implicit values counted on."""
    enums = {}
    for name, body in ENUM.findall(strip_comments(text)):
        if name not in MIRRORED:
            continue
        values, next_value = [], 0
        for item in [i.strip() for i in body.split(",") if i.strip()]:
            m = re.match(r"(\w+)\s*(?:=\s*(\w+))?$", item)
            if not m:
                continue
            value = int(m.group(2), 0) if m.group(2) else next_value
            values.append((m.group(1), value))
            next_value = value + 1
        enums[name] = values
    return enums


METHOD_ROW = re.compile(r'\{\s*Method::(\w+)\s*,\s*"([^"]+)"\s*,\s*"(ISOPLANE_\w+)"')
FORMAT_ROW = re.compile(r'\{\s*"([^"]+)"\s*,\s*"([^"]+)"\s*,\s*\w+\s*,')
SCALAR_ROW = re.compile(r'\bX\(\s*(\w+)\s*,\s*\w+\s*,\s*"([^"]+)"\s*,\s*"([^"]+)"\s*\)')
DOC_FILES = ("README.md", os.path.join("formats", "volume", "SPEC.md"), os.path.join("runtime", "SPEC.md"))


def read(root, relative):
    with open(os.path.join(root, relative), encoding="utf-8") as f:
        return f.read()


def user_docs(root):
    """The text of README.md, docs/**/*.md and the two SPEC.md files (those that exist)."""
    paths = [os.path.join(root, p) for p in DOC_FILES]
    for folder, _, files in os.walk(os.path.join(root, "docs")):
        paths += [os.path.join(folder, f) for f in sorted(files) if f.endswith(".md")]
    texts = []
    for path in paths:
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                texts.append(f.read())
    return "\n".join(texts)


def documented(docs, word):
    return re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(word), docs) is not None


def check_registries(root, cpp, c):
    """The registry rows: method rows against the enum and the C header, every row in the docs."""
    problems = []
    docs = user_docs(root)
    rows = METHOD_ROW.findall(strip_comments(read(root, os.path.join("runtime", "methods.h"))))
    enumerators = cpp.get("Method", [])
    if [r[0] for r in rows] != [name for name, _ in enumerators]:
        problems.append("runtime/methods.h: kMethodRows name %s, but Method's enumerators in order are %s"
                        % ([r[0] for r in rows], [name for name, _ in enumerators]))
    values = dict(enumerators)
    for enumerator, name, twin in rows:
        if twin != "ISOPLANE_METHOD_" + upper_snake(enumerator):
            problems.append("runtime/methods.h: the row of Method::%s names C twin %s, not ISOPLANE_METHOD_%s"
                            % (enumerator, twin, upper_snake(enumerator)))
        if twin not in c:
            problems.append("runtime/methods.h: the row of Method::%s names %s, which isoplane_c.h lacks" % (enumerator, twin))
        elif enumerator in values and c[twin] != values[enumerator]:
            problems.append("runtime/isoplane_c.h: %s = %d, but the row's Method::%s = %d"
                            % (twin, c[twin], enumerator, values[enumerator]))
        if not documented(docs, name):
            problems.append("runtime/methods.h: method '%s' appears in no user doc (README.md, docs/)" % name)
    reader = os.path.join(root, "runtime", "reference_reader.py")
    if os.path.isfile(reader):
        m = re.search(r"^METHODS\s*=\s*\[([^\]]*)\]", read(root, os.path.join("runtime", "reference_reader.py")), re.M)
        listed = re.findall(r'"([^"]+)"', m.group(1)) if m else []
        if listed != [r[1] for r in rows]:
            problems.append("runtime/reference_reader.py: METHODS = %s, but the method rows name %s"
                            % (listed, [r[1] for r in rows]))
    formats = FORMAT_ROW.findall(strip_comments(read(root, os.path.join("formats", "volume", "registry.cpp"))))
    if not formats:
        problems.append("formats/volume/registry.cpp: no volume format rows found")
    for name, _ in formats:
        if not documented(docs, name):
            problems.append("formats/volume/registry.cpp: volume format '%s' appears in no user doc" % name)
    scalars = SCALAR_ROW.findall(read(root, os.path.join("formats", "volume", "scalar_type.h")))
    if not scalars:
        problems.append("formats/volume/scalar_type.h: no sample type rows found")
    for _, name, _ in scalars:
        if not documented(docs, name):
            problems.append("formats/volume/scalar_type.h: sample type '%s' appears in no user doc" % name)
    return problems


def check(root):
    runtime = os.path.join(root, "runtime")
    with open(os.path.join(runtime, "isoplane.h"), encoding="utf-8") as f:
        cpp = cpp_enumerators(f.read())
    with open(os.path.join(runtime, "isoplane_c.h"), encoding="utf-8") as f:
        c = {n: int(v) for n, v in C_ENUMERATOR.findall(strip_comments(f.read()))}
    with open(os.path.join(runtime, "isoplane_c.cpp"), encoding="utf-8") as f:
        asserts = strip_comments(f.read())
    problems = []
    for enum, (c_prefix, cpp_prefix) in MIRRORED.items():
        if enum not in cpp:
            problems.append("runtime/isoplane.h: no enum %s (MIRRORED in %s names it)" % (enum, __file__))
            continue
        twins = set()
        for name, value in cpp[enum]:
            twin = c_prefix + upper_snake(name[len(cpp_prefix):] if name.startswith(cpp_prefix) else name)
            twins.add(twin)
            if twin not in c:
                problems.append("runtime/isoplane_c.h: %s::%s (= %d) has no C twin %s" % (enum, name, value, twin))
                continue
            if c[twin] != value:
                problems.append("runtime/isoplane_c.h: %s = %d, but %s::%s = %d" % (twin, c[twin], enum, name, value))
            if not re.search(r"static_assert\s*\(\s*%s\s*==[^;]*\b%s\b" % (twin, name), asserts):
                problems.append("runtime/isoplane_c.cpp: no static_assert(%s == ...%s...)" % (twin, name))
        for name in sorted(n for n in c if n.startswith(c_prefix) and n not in twins):
            problems.append("runtime/isoplane_c.h: %s has no C++ enumerator in %s" % (name, enum))
    return problems + check_registries(root, cpp, c)


CLEAN_CPP = """
enum class Method : uint8_t { AllVoxels = 0, EdgeCrossings = 1 };  // a comment, {braces}
enum class Scheme : uint8_t { Full = 0, Exact48 = 2 };
enum EntryFlag : uint8_t { kFlagEmpty = 1, kFlagHole = 4 };
enum class Verify { Full, Structure };
enum class Load { Map, Read };
enum class Other { Unmirrored };
"""
CLEAN_C = """
typedef enum isoplane_verify { ISOPLANE_VERIFY_FULL = 0, ISOPLANE_VERIFY_STRUCTURE = 1 } isoplane_verify;
typedef enum isoplane_load { ISOPLANE_LOAD_MAP = 0, ISOPLANE_LOAD_READ = 1 } isoplane_load;
enum { ISOPLANE_METHOD_ALL_VOXELS = 0, ISOPLANE_METHOD_EDGE_CROSSINGS = 1 };
enum { ISOPLANE_SCHEME_FULL = 0, ISOPLANE_SCHEME_EXACT48 = 2 };
enum { ISOPLANE_FLAG_EMPTY = 1, ISOPLANE_FLAG_HOLE = 4 };
"""
CLEAN_ASSERTS = "\n".join(
    "static_assert(%s == int(isoplane::%s), \"\");" % pair
    for pair in [("ISOPLANE_VERIFY_FULL", "Verify::Full"), ("ISOPLANE_VERIFY_STRUCTURE", "Verify::Structure"),
                 ("ISOPLANE_LOAD_MAP", "Load::Map"), ("ISOPLANE_LOAD_READ", "Load::Read"),
                 ("ISOPLANE_METHOD_ALL_VOXELS", "Method::AllVoxels"),
                 ("ISOPLANE_METHOD_EDGE_CROSSINGS", "Method::EdgeCrossings"),
                 ("ISOPLANE_SCHEME_FULL", "Scheme::Full"), ("ISOPLANE_SCHEME_EXACT48", "Scheme::Exact48"),
                 ("ISOPLANE_FLAG_EMPTY", "kFlagEmpty"), ("ISOPLANE_FLAG_HOLE", "kFlagHole")])

CLEAN_METHODS = """
constexpr MethodRow kMethodRows[] = {
    {Method::AllVoxels, "all-voxels", "ISOPLANE_METHOD_ALL_VOXELS", true, "every vertex"},
    {Method::EdgeCrossings, "edge-crossings", "ISOPLANE_METHOD_EDGE_CROSSINGS", true, "crossing edges"},
};
"""
CLEAN_FORMATS = """
    static const std::vector<VolumeFormat> rows = {
        {"NRRD", ".nhdr/.nrrd", isNrrdName, loadNrrd, nullptr, nrrdFiles, false},
        {"raw", "a headerless raw file", anySpec, loadRaw, nullptr, nullptr, false},
    };
"""
CLEAN_SCALARS = """
#define ISOPLANE_SCALAR_TYPES(X)        \\
    X(UInt8, uint8_t, "uint8", "uchar") \\
    X(Float32, float, "float32", "float")
"""
CLEAN_DOC = "Methods all-voxels and edge-crossings; NRRD or raw files of uint8 or float32 samples.\n"
CLEAN_READER = 'METHODS = ["all-voxels", "edge-crossings"]\n'
CLEAN_REGISTRIES = {"methods": CLEAN_METHODS, "formats": CLEAN_FORMATS, "scalars": CLEAN_SCALARS, "doc": CLEAN_DOC,
                    "reader": CLEAN_READER}

# (what is broken, the C++ header, the C header, the C++ source, a text the report must hold)
BROKEN = [
    ("a C++ method without its C twin", CLEAN_CPP.replace("EdgeCrossings = 1", "EdgeCrossings = 1, VectorArea = 3"),
     CLEAN_C, CLEAN_ASSERTS, "Method::VectorArea (= 3) has no C twin ISOPLANE_METHOD_VECTOR_AREA"),
    ("a twin of another value", CLEAN_CPP, CLEAN_C.replace("ISOPLANE_FLAG_HOLE = 4", "ISOPLANE_FLAG_HOLE = 8"),
     CLEAN_ASSERTS, "ISOPLANE_FLAG_HOLE = 8, but EntryFlag::kFlagHole = 4"),
    ("an implicit value moved", CLEAN_CPP.replace("{ Map, Read }", "{ Read, Map }"), CLEAN_C, CLEAN_ASSERTS,
     "ISOPLANE_LOAD_MAP = 0, but Load::Map = 1"),
    ("a C name without C++", CLEAN_CPP, CLEAN_C.replace("ISOPLANE_SCHEME_FULL = 0,", "ISOPLANE_SCHEME_FULL = 0, ISOPLANE_SCHEME_HALF = 5,"),
     CLEAN_ASSERTS, "ISOPLANE_SCHEME_HALF has no C++ enumerator in Scheme"),
    ("a pair without static_assert", CLEAN_CPP, CLEAN_C,
     CLEAN_ASSERTS.replace('static_assert(ISOPLANE_LOAD_READ == int(isoplane::Load::Read), "");', ""),
     "no static_assert(ISOPLANE_LOAD_READ == ...Read...)"),
]
# (what is broken, which registry file, its broken text, a text the report must hold)
BROKEN_REGISTRIES = [
    ("a method row without its C twin", "methods",
     CLEAN_METHODS.replace('"ISOPLANE_METHOD_EDGE_CROSSINGS"', '"ISOPLANE_METHOD_EDGES"'),
     "the row of Method::EdgeCrossings names C twin ISOPLANE_METHOD_EDGES"),
    ("method rows out of enumerator order", "methods",
     CLEAN_METHODS.replace("{Method::AllVoxels", "{Method::Tmp").replace("{Method::EdgeCrossings", "{Method::AllVoxels")
     .replace("{Method::Tmp", "{Method::EdgeCrossings"),
     "Method's enumerators in order are ['AllVoxels', 'EdgeCrossings']"),
    ("a method row missing", "methods", CLEAN_METHODS.split("    {Method::EdgeCrossings")[0] + "};",
     "kMethodRows name ['AllVoxels']"),
    ("an undocumented method", "doc", CLEAN_DOC.replace("edge-crossings", "edge crossings"),
     "method 'edge-crossings' appears in no user doc"),
    ("an undocumented volume format", "doc", CLEAN_DOC.replace("NRRD", "nrrd"),
     "volume format 'NRRD' appears in no user doc"),
    ("an undocumented sample type", "doc", CLEAN_DOC.replace("float32", "float"),
     "sample type 'float32' appears in no user doc"),
    ("no format rows", "formats", "", "no volume format rows found"),
    ("the second reader's method list out of date", "reader", 'METHODS = ["all-voxels"]\n',
     "runtime/reference_reader.py: METHODS = ['all-voxels']"),
]


def run_case(cpp, c, cc, registries=None):
    r = dict(CLEAN_REGISTRIES, **(registries or {}))
    with tempfile.TemporaryDirectory() as root:
        for folder in ("runtime", os.path.join("formats", "volume"), os.path.join("docs", "guide")):
            os.makedirs(os.path.join(root, folder))
        files = (("runtime/isoplane.h", cpp), ("runtime/isoplane_c.h", c), ("runtime/isoplane_c.cpp", cc),
                 ("runtime/methods.h", r["methods"]), ("formats/volume/registry.cpp", r["formats"]),
                 ("formats/volume/scalar_type.h", r["scalars"]), ("docs/guide/tools.md", r["doc"]),
                 ("runtime/reference_reader.py", r["reader"]))
        for name, text in files:
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        return check(root)


def self_test():
    failures = []
    clean = run_case(CLEAN_CPP, CLEAN_C, CLEAN_ASSERTS)
    if clean:
        failures.append("the clean headers gave: %s" % clean)
    for what, cpp, c, cc, expected in BROKEN:
        got = run_case(cpp, c, cc)
        if not any(expected in p for p in got):
            failures.append("%s: expected '%s', got %s" % (what, expected, got))
    for what, key, text, expected in BROKEN_REGISTRIES:
        got = run_case(CLEAN_CPP, CLEAN_C, CLEAN_ASSERTS, {key: text})
        if not any(expected in p for p in got):
            failures.append("%s: expected '%s', got %s" % (what, expected, got))
    for f in failures:
        print("self-test: " + f)
    cases = 1 + len(BROKEN) + len(BROKEN_REGISTRIES)
    print("check_c_enums self-test: %d of %d cases right" % (cases - len(failures), cases))
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    problems = check(root)
    for p in problems:
        print(p)
    print("check_c_enums: %d problem(s) in the C twins of %s and the registry rows" % (len(problems), ", ".join(MIRRORED)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
