#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that every document the tree cites exists.

Two kinds of citation are checked: a path written as docs/<path>.md or docs/<path>.png anywhere
in a source or document of the tree (comments, help texts, Markdown), and a relative link
[text](target) or ![image](target) of a Markdown file, resolved against that file's folder (a
link with a scheme, an anchor alone, or a placeholder such as YYYY-MM-DD is not checked). A
moved or split document thus cannot leave a comment or a guide pointing at nothing.

Usage: check_doc_links.py [SOURCE_DIR] | --self-test. Prints every citation of a missing file as
file:line: problem; exits 1 when there is one, 0 otherwise. Build folders, dot folders and the
data corpora are not read, nor the structure checks' own made-up trees. --self-test runs the checker on small made-up trees, clean ones and
ones that must fail.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check, write_tree  # noqa: E402

TEXT_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp", ".py", ".sh", ".cmake", ".txt", ".md", ".in", ".toml",
                 ".cff", ".html", ".js", ".css", ".ipynb")
# Data corpora, and the structure checks, whose self-tests cite made-up documents on purpose.
SKIPPED = ("tests/hostile/files", "fuzz/corpus", "fuzz/findings", "tables/generated", "tests/structure")
DOC_PATH = re.compile(r"(?<![\w/.-])docs/[\w./-]*?\.(?:md|png)\b")
MARKDOWN_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
PLACEHOLDER = re.compile(r"YYYY|DATE|TOPIC|<[^>]*>|\*")


def skipped(rel):
    top = rel.split("/", 1)[0]
    if top.startswith("build") or top.startswith(".") or top == "out" or rel.endswith(".egg-info"):
        return True
    return any(rel == s or rel.startswith(s + "/") for s in SKIPPED)


def text_files(root):
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root).replace(os.sep, "/")
        rel_folder = "" if rel_folder == "." else rel_folder + "/"
        dirs[:] = sorted(d for d in dirs if not skipped(rel_folder + d))
        for name in sorted(files):
            if name.endswith(TEXT_SUFFIXES) or name in ("CMakeLists.txt",):
                yield rel_folder + name


def citations(root, rel):
    """(line number, cited path relative to root, as written) of every citation in the file rel."""
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        lines = f.read().split("\n")
    for number, line in enumerate(lines, 1):
        for m in DOC_PATH.finditer(line):
            if not PLACEHOLDER.search(m.group(0)):
                yield number, m.group(0), m.group(0)
        if not rel.endswith(".md"):
            continue
        for m in MARKDOWN_LINK.finditer(line):
            target = m.group(1).split("#", 1)[0]
            if not target or re.match(r"^[a-z][a-z0-9+.-]*:", target) or PLACEHOLDER.search(target):
                continue
            resolved = os.path.normpath(os.path.join(os.path.dirname(rel), target)).replace(os.sep, "/")
            yield number, resolved, target


def check(root):
    """(problems, number of citations seen) for the tree at root."""
    problems, count = [], 0
    for rel in text_files(root):
        for number, path, written in citations(root, rel):
            count += 1
            if not os.path.exists(os.path.join(root, path)):
                what = written if written == path else "%s (%s)" % (written, path)
                problems.append("%s:%d: cites %s, which does not exist" % (rel, number, what))
    return problems, count


def self_test():
    """The checker on small made-up trees: what must pass and what must fail."""
    import tempfile

    docs = {"docs/design/renderer.md": "# The renderer\n![grid](../images/grid.png)\n[tools](../guide/tools.md#json)\n",
            "docs/guide/tools.md": "# Tools\nSee docs/design/renderer.md and [the web](https://example.org/x.md).\n",
            "docs/images/grid.png": "png"}
    cases = [
        ("a clean tree", {"render/a.cpp": "// Why: docs/design/renderer.md, \"Pipeline\".\n",
                          "CONTRIBUTING.md": "Results go to docs/results/YYYY-MM-DD-TOPIC.md.\n"}, []),
        ("a comment citing a moved document", {"render/a.cpp": "int x;\n// see docs/renderer.md\n"},
         ["render/a.cpp:2:"]),
        ("a help text and a Python docstring", {"tools/t.cpp": 'const char* h = "(docs/tools.md)";\n',
                                                "python/p.py": '"""docs/python.md"""\n'},
         ["python/p.py:1:", "tools/t.cpp:1:"]),
        ("a broken relative link and image in a guide",
         {"docs/guide/python.md": "# Python\n[design](renderer.md)\n![x](images/x.png)\n"},
         ["docs/guide/python.md:2:", "docs/guide/python.md:3:"]),
        ("a missing image cited by path", {"README.md": "![a](docs/images/missing.png)\n"},
         ["README.md:1:", "README.md:1:"]),
        ("build folders and corpora are not read", {"build/x.cpp": "// docs/gone.md\n",
                                                    "fuzz/corpus/t/seed.txt": "docs/gone.md\n"}, []),
    ]
    failures = 0
    for name, files, expected in cases:
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, {**docs, **files})
            problems, _ = check(root)
            ok = len(problems) == len(expected) and all(p.startswith(e) for p, e in zip(problems, expected))
            print("%s: %s (%s)" % ("ok" if ok else "WRONG", name, "; ".join(problems) or "no problem"))
            failures += not ok
    print("check_doc_links self-test: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "citation of docs/", lambda count, n: "%d citations of documents checked, %d of a missing file" % (count, n))


if __name__ == "__main__":
    sys.exit(main())
