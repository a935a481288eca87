#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that the tests mirror the sources path for path.

Every tests/<dir>/<name>_test.cpp (or _test.py) must name what it tests: a source
<dir>/<stem>.{c,cc,cpp,h,hpp,py} or a folder <dir>/<stem>/, where <stem> is <name> or <name> cut at an underscore
(tests/render/renderer_golden_test.cpp tests render/renderer.h: its golden images;
tests/formats/table_format_test.cpp tests the folder formats/table/). A reader looking for the
tests of a file finds them beside its path, and a test named after nothing points at nothing.

Folders of tests that test the whole tree rather than one source are not checked: tests/e2e/
(the tools run as programs), tests/structure/, tests/hardcases/, tests/package/, tests/hostile/
and tests/python/. What does not fit yet is named in ALLOWED below, each with its reason; an
entry that no longer matches a misplaced test is reported so that it can be deleted.

Usage: check_test_mirror.py [SOURCE_DIR] | --self-test. Prints every test that names no source
as file: problem; exits 1 when there is one, 0 otherwise. --self-test runs the checker on small
made-up trees, clean ones and ones that must fail.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check, write_tree  # noqa: E402

WHOLE_TREE_FOLDERS = ("e2e", "structure", "hardcases", "package", "hostile", "python")
SOURCE_SUFFIXES = (".c", ".cc", ".cpp", ".h", ".hpp", ".py")
TEST_SUFFIXES = ("_test.cpp", "_test.py")

# Test file (relative to the root) -> why it does not mirror a source yet. Keep this short.
ALLOWED = {
    # tables/ holds data, not sources: the test checks tables/MANIFEST.tsv's golden checksums.
    "tests/tables/manifest_test.cpp": "tests the data of tables/, which has no sources",
    # One scene through cell_samples.h, central_gradient.h, fragment_masks.h and composite.h at once.
    "tests/render/simd_test.cpp": "tests four kernel headers together, in both backends of common/simd.h",
}


def test_files(root):
    """Every tests/.../*_test.{cpp,py} under a checked folder, relative to root, sorted."""
    tests = os.path.join(root, "tests")
    for folder, dirs, files in os.walk(tests):
        rel_folder = os.path.relpath(folder, tests).replace(os.sep, "/")
        if rel_folder == ".":
            dirs[:] = sorted(d for d in dirs if d not in WHOLE_TREE_FOLDERS)
        else:
            dirs.sort()
        for name in sorted(files):
            if name.endswith(TEST_SUFFIXES) and rel_folder != ".":
                yield "tests/%s/%s" % (rel_folder, name)


def stems(name):
    """name and every prefix of it ending before an underscore, longest first."""
    parts = name.split("_")
    return ["_".join(parts[:k]) for k in range(len(parts), 0, -1)]


def test_name(rel):
    """The <name> of tests/<dir>/<name>_test.{cpp,py}."""
    base = os.path.basename(rel)
    return next(base[: -len(s)] for s in TEST_SUFFIXES if base.endswith(s))


def tested_source(root, rel):
    """The source or folder that the test rel names, or None."""
    source_dir = os.path.dirname(rel)[len("tests/"):]
    name = test_name(rel)
    for stem in stems(name):
        base = os.path.join(root, source_dir, stem)
        if os.path.isdir(base):
            return "%s/%s/" % (source_dir, stem)
        for suffix in SOURCE_SUFFIXES:
            if os.path.isfile(base + suffix):
                return "%s/%s%s" % (source_dir, stem, suffix)
    return None


def check(root, allowed=None):
    """(problems, notes, number of tests seen) for the tree at root."""
    allowed = ALLOWED if allowed is None else allowed
    problems, used, count = [], set(), 0
    for rel in test_files(root):
        count += 1
        if tested_source(root, rel):
            continue
        if rel in allowed:
            used.add(rel)
            continue
        source_dir = os.path.dirname(rel)[len("tests/"):]
        name = test_name(rel)
        problems.append("%s: names no source %s/%s.{cpp,h} nor a folder %s/%s/: rename it after what it tests, "
                        "or move a test of a whole tool to tests/e2e/"
                        % (rel, source_dir, name, source_dir, name))
    notes = ["allow-list entry no longer needed, delete it: %s (%s)" % (k, allowed[k])
             for k in sorted(set(allowed) - used)]
    return problems, notes, count


def self_test():
    """The checker on small made-up trees: what must pass and what must fail."""
    import tempfile

    sources = ["render/renderer.h", "render/cpu/band.cpp", "formats/volume/nifti.cpp", "tools/isorender.cpp",
               "runtime/reference_reader.py"]
    cases = [
        ("tests beside their sources", ["tests/render/renderer_test.cpp", "tests/render/cpu/band_test.cpp",
                                        "tests/formats/volume/nifti_test.cpp"], [], None),
        ("a test of one aspect of a source, a test of a folder",
         ["tests/render/renderer_golden_test.cpp", "tests/formats/volume_errors_test.cpp"], [], None),
        ("tests of the whole tree and of tools run as programs",
         ["tests/e2e/isorender_test.cpp", "tests/hardcases/planes_test.cpp", "tests/structure/x_test.cpp"], [], None),
        ("a test named after nothing", ["tests/render/golden_test.cpp"], ["tests/render/golden_test.cpp"], None),
        ("Python tests: of a Python source, and of nothing", ["tests/runtime/reference_reader_test.py",
                                                             "tests/tools/viewer_test.py"], ["tests/tools/viewer_test.py"], None),
        ("a test in the wrong folder", ["tests/render/band_test.cpp", "tests/tools/nifti_test.cpp"],
         ["tests/render/band_test.cpp", "tests/tools/nifti_test.cpp"], None),
        ("a prefix that is a folder name elsewhere does not count", ["tests/render/volume_test.cpp"],
         ["tests/render/volume_test.cpp"], None),
        ("an allowed test", ["tests/tables/manifest_test.cpp"], [], {"tests/tables/manifest_test.cpp": "data"}),
        ("an allow-list entry no longer needed is only a note", ["tests/render/renderer_test.cpp"], [],
         {"tests/render/old_test.cpp": "gone"}),
    ]
    failures = 0
    for name, tests, expected, allowed in cases:
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, {path: "// SPDX-License-Identifier: BSD-3-Clause\n" for path in sources + tests})
            problems, _, _ = check(root, allowed or {})
            ok = len(problems) == len(expected) and all(p.startswith(e + ":") for p, e in zip(problems, expected))
            print("%s: %s (%s)" % ("ok" if ok else "WRONG", name, "; ".join(problems) or "no problem"))
            failures += not ok
    print("check_test_mirror self-test: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "test", lambda count, n: "%d tests checked, %d name no source" % (count, n))


if __name__ == "__main__":
    sys.exit(main())
