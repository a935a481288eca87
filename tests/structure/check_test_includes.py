#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that nothing outside tests/ includes a file of tests/.

The tests may use every layer, but no library, tool, benchmark, fuzz target, example or the
Python module may depend on them: code that both need (test volumes, byte builders) lives in a
source folder, and tests/ includes it from there. An #include names a file of tests/ when its
path starts with tests/ or, resolved against the including file's folder, lands in tests/.

Usage: check_test_includes.py [SOURCE_DIR] | --self-test. Prints every offending #include as
file:line; exits 1 when there is one, 0 otherwise. Build folders, dot folders and tests/ itself
are not checked. --self-test runs the checker on small made-up trees, clean ones and ones that
must fail.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check, write_tree  # noqa: E402

INCLUDE = re.compile(r'^\s*#\s*include\s*["<]([^">]+)[">]')
SOURCE_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp", ".inl")


def skipped(rel):
    top = rel.split("/", 1)[0]
    return top == "tests" or top.startswith("build") or top.startswith(".") or top == "out"


def includes(root):
    """(file, line number, included path) of every #include of a C/C++ source outside tests/."""
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root).replace(os.sep, "/")
        rel_folder = "" if rel_folder == "." else rel_folder + "/"
        dirs[:] = sorted(d for d in dirs if not skipped(rel_folder + d))
        for name in sorted(files):
            if not name.endswith(SOURCE_SUFFIXES):
                continue
            rel = rel_folder + name
            with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
                for number, line in enumerate(f, 1):
                    m = INCLUDE.match(line)
                    if m:
                        yield rel, number, m.group(1)


def names_tests(rel, target):
    if target.startswith("tests/"):
        return True
    beside = os.path.normpath(os.path.join(os.path.dirname(rel), target)).replace(os.sep, "/")
    return beside.startswith("tests/")


def check(root):
    """(problems, number of #include lines seen) for the tree at root."""
    problems, count = [], 0
    for rel, number, target in includes(root):
        count += 1
        if names_tests(rel, target):
            problems.append("%s:%d: #include \"%s\": only tests/ may include tests/; move the shared code "
                            "into a source folder that both include" % (rel, number, target))
    return problems, count


def self_test():
    """The checker on small made-up trees: what must pass and what must fail."""
    import tempfile

    cases = [
        ("a clean tree", {"fuzz/a.cpp": '#include "formats/volume/volume.h"\n#include <vector>\n',
                          "tests/formats/b_test.cpp": '#include "tests/formats/util.h"\n#include "fuzz/bytes.h"\n'},
         []),
        ("a fuzz target including a test helper", {"fuzz/a.cpp": '#include "tests/formats/util.h"\n'},
         ["fuzz/a.cpp:1:"]),
        ("a tool reaching tests/ by a relative path",
         {"tools/a.cpp": '#include <cstdio>\n#include "../tests/test_util.h"\n'}, ["tools/a.cpp:2:"]),
        ("an angle-bracket include of tests/ in a benchmark header", {"bench/a.h": '#include <tests/skip.h>\n'},
         ["bench/a.h:1:"]),
        ("a folder named like tests elsewhere is fine", {"render/a.cpp": '#include "render/tests_view.h"\n'}, []),
        ("build folders are not checked", {"build/a.cpp": '#include "tests/test_util.h"\n',
                                           "render/a.cpp": '#include <cmath>\n'}, []),
    ]
    failures = 0
    for name, files, expected in cases:
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, files)
            problems, _ = check(root)
            ok = len(problems) == len(expected) and all(p.startswith(e) for p, e in zip(problems, expected))
            print("%s: %s (%s)" % ("ok" if ok else "WRONG", name, "; ".join(problems) or "no problem"))
            failures += not ok
    print("check_test_includes self-test: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "#include line", lambda count, n: "%d #include lines outside tests/ checked, %d include tests/" % (count, n))


if __name__ == "__main__":
    sys.exit(main())
