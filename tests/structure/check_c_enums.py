#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that the C API mirrors every C++ enum it stands for, enumerator by enumerator.

runtime/isoplane.h declares the C++ enums; runtime/isoplane_c.h their C twins, named
PREFIX + the enumerator in upper snake case (Method::EdgeCrossings -> ISOPLANE_METHOD_EDGE_CROSSINGS,
EntryFlag's kFlagHole -> ISOPLANE_FLAG_HOLE). For every enumerator of a mirrored enum this names
  - a C++ enumerator without its C twin, or a twin with another value;
  - a C enumerator of a mirrored prefix without a C++ enumerator;
  - a pair that runtime/isoplane_c.cpp does not tie with a static_assert (so the compiler checks it).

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
    return problems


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


def run_case(cpp, c, cc):
    with tempfile.TemporaryDirectory() as root:
        os.mkdir(os.path.join(root, "runtime"))
        for name, text in (("isoplane.h", cpp), ("isoplane_c.h", c), ("isoplane_c.cpp", cc)):
            with open(os.path.join(root, "runtime", name), "w", encoding="utf-8") as f:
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
    for f in failures:
        print("self-test: " + f)
    print("check_c_enums self-test: %d of %d cases right" % (1 + len(BROKEN) - len(failures), 1 + len(BROKEN)))
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    problems = check(root)
    for p in problems:
        print(p)
    print("check_c_enums: %d problem(s) in the C twins of %s" % (len(problems), ", ".join(MIRRORED)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
