#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that every source file of the tree names its license with an SPDX line.

A source file (C and C++ sources and headers, Python, shell, CMake files and their .in templates,
pyproject.toml, the viewer's HTML, JavaScript and CSS) must hold `SPDX-License-Identifier: BSD-3-Clause` in one of its first
HEAD_LINES lines (after a shebang or an encoding line, in the file's comment syntax). Build
folders, .git, generated tables and the data corpora (tests/hostile/files, fuzz/corpus,
bench results) are not sources and are not checked.

Usage: check_spdx.py [SOURCE_DIR] | --self-test. Prints each file without the line; exits 1 when
there is one, 0 otherwise. --self-test runs the checker on a made-up tree.
"""
import os
import sys
import tempfile

LICENSE = "BSD-3-Clause"
TAG = "SPDX-License-Identifier:"
HEAD_LINES = 5
SOURCE_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp", ".py", ".sh", ".cmake", ".in", ".toml", ".html", ".js", ".css")
SOURCE_NAMES = ("CMakeLists.txt",)
# Folders (relative to the root) that hold no sources of the project's own.
SKIPPED = ("tests/hostile/files", "fuzz/corpus", "tables/generated")


def skipped_folder(rel):
    top = rel.split("/", 1)[0]
    if top.startswith("build") or top.startswith(".") or top == "out":
        return True
    if "/results" in "/" + rel or rel.endswith(".egg-info"):
        return True
    return any(rel == s or rel.startswith(s + "/") for s in SKIPPED)


def source_files(root):
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root).replace(os.sep, "/")
        dirs[:] = sorted(d for d in dirs if not skipped_folder(d if rel_folder == "." else rel_folder + "/" + d))
        for name in sorted(files):
            if name.endswith(SOURCE_SUFFIXES) or name in SOURCE_NAMES:
                yield os.path.normpath(os.path.join(rel_folder, name)).replace(os.sep, "/")


def license_of(path):
    """The SPDX expression of the file's head, "" when it has none."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for _, line in zip(range(HEAD_LINES), f):
            if TAG in line:
                expression = line.split(TAG, 1)[1].strip()
                for closer in ("*/", "-->"):  # the end of a C or an HTML comment
                    if expression.endswith(closer):
                        expression = expression[: -len(closer)].strip()
                return expression
    return ""


def check(root):
    problems = []
    for rel in source_files(root):
        found = license_of(os.path.join(root, rel))
        if not found:
            problems.append("%s: no '%s %s' line in its first %d lines" % (rel, TAG, LICENSE, HEAD_LINES))
        elif found != LICENSE:
            problems.append("%s: SPDX says '%s', not %s" % (rel, found, LICENSE))
    return problems


def self_test():
    tree = {
        "runtime/a.cpp": "// SPDX-License-Identifier: BSD-3-Clause\nint a;\n",
        "runtime/b.h": "/* SPDX-License-Identifier: BSD-3-Clause */\n#pragma once\n",
        "tools/t.py": "#!/usr/bin/env python3\n# SPDX-License-Identifier: BSD-3-Clause\n",
        "CMakeLists.txt": "# SPDX-License-Identifier: BSD-3-Clause\nproject(x)\n",
        "build/x.cpp": "int generated;\n",                          # a build folder: not checked
        "tests/hostile/files/case.h": "garbage\n",                  # corpus: not checked
        "docs/notes.md": "no sources here\n",                       # not a source
    }
    broken = {
        "runtime/missing.cpp": ("int b;\n", "runtime/missing.cpp: no"),
        "tools/late.sh": ("#!/bin/sh\n\n\n\n\n\n# SPDX-License-Identifier: BSD-3-Clause\n", "tools/late.sh: no"),
        "python/other.py": ("# SPDX-License-Identifier: MIT\n", "python/other.py: SPDX says 'MIT'"),
    }
    failures = []
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        for rel, text in tree.items():
            write(rel, text)
        if check(root):
            failures.append("the clean tree gave %s" % check(root))
        for rel, (text, _) in broken.items():
            write(rel, text)
        got = check(root)
        for rel, (_, expected) in broken.items():
            if not any(p.startswith(expected) for p in got):
                failures.append("expected '%s...', got %s" % (expected, got))
        if len(got) != len(broken):
            failures.append("expected %d problems, got %s" % (len(broken), got))
    for f in failures:
        print("self-test: " + f)
    print("check_spdx self-test: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    problems = check(root)
    for p in problems:
        print(p)
    print("check_spdx: %d source file(s) without their SPDX line" % len(problems))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
