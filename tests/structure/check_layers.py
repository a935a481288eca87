#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that the source folders' #include lines point one way, down the layers of README.md:

    common -> runtime -> formats -> tablegen / render -> tools -> bench / python

A file may include files of its own layer and of the layers before it. tablegen and render are
one layer but neither may include the other (they are separate uses of the table format); so
are bench and python (the Python module); fuzz/ (fuzz targets, beside tools) may include
anything below bench. Within a layer, no two folders may include each other, directly or
through a longer cycle (folder = a file's directory, e.g. formats/table, render/reference).

Library code (common, runtime, formats, tablegen, render) must not print: only the tools,
benchmarks, fuzz targets and the Python module talk to a user.

Usage: check_layers.py [SOURCE_DIR] | --self-test. Prints every offending line as file:line with
the rule it breaks; exits 1 when there is one, 0 otherwise. tests/, examples/ and build folders
are not checked: tests may include every layer, examples see only installed headers.
--self-test runs the checker on small made-up trees, one clean and one breaking each rule.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check  # noqa: E402

# Layer rank of each top-level source folder; peers share a rank and must not include each other.
RANKS = {"common": 0, "runtime": 1, "formats": 2, "tablegen": 3, "render": 3, "tools": 4, "fuzz": 4, "bench": 5, "python": 5}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
# Library layers report through isoplane::Error and statistics, never by printing: only tools,
# benchmarks, fuzz targets and the Python module talk to a user.
LIBRARY_FOLDERS = ("common", "runtime", "formats", "tablegen", "render")
PRINTING = re.compile(r'\b(std::cout|std::cerr|std::clog|fprintf\s*\(\s*std(out|err)|(?<![sn])printf\s*\(|puts\s*\(|perror\s*\()')
SOURCE_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp")


def source_lines(root, tops):
    """(path relative to root, line number, line) of every C/C++ source under the folders tops."""
    for top in tops:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs.sort()
            for name in sorted(files):
                if not name.endswith(SOURCE_SUFFIXES):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        yield rel, number, line


def project_includes(root):
    """(file, line number, included path) for every quoted #include of a checked folder."""
    for rel, number, line in source_lines(root, sorted(RANKS)):
        m = INCLUDE.match(line)
        if m:
            yield rel, number, m.group(1)


def printing_lines(root):
    """(file, line number, text) of every line of library code that writes to the terminal."""
    for rel, number, line in source_lines(root, LIBRARY_FOLDERS):
        code = line.split("//", 1)[0]
        if PRINTING.search(code):
            yield rel, number, line.strip()


def top_folder(rel):
    return rel.split("/", 1)[0]


def layer_violation(source, target):
    """Why source may not include target, or None."""
    a, b = top_folder(source), top_folder(target)
    if a == b or b not in RANKS:
        return None
    if RANKS[b] > RANKS[a]:
        return "%s/ (layer %d) includes %s/ (layer %d), a higher layer" % (a, RANKS[a], b, RANKS[b])
    if RANKS[b] == RANKS[a]:
        return "%s/ and %s/ are peers and must not include each other" % (a, b)
    return None


def folder_cycles(edges):
    """Strongly connected components (of two or more folders) of the folder include graph."""
    graph = {}
    for (a, b) in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index, low, stack, on_stack, components = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def check(root):
    """(problems, number of #include lines seen) for the tree at root."""
    problems = []
    edges = {}  # (folder, folder) -> the first (file, line, include) making that edge
    count = 0
    for source, number, target in project_includes(root):
        count += 1
        if not os.path.exists(os.path.join(root, target)):
            continue  # a header beside the file or a system header in quotes: not a project path
        why = layer_violation(source, target)
        if why:
            problems.append("%s:%d: #include \"%s\": %s" % (source, number, target, why))
        a, b = os.path.dirname(source), os.path.dirname(target)
        if a != b:
            edges.setdefault((a, b), (source, number, target))
    for source, number, text in printing_lines(root):
        problems.append("%s:%d: library code prints (%s): report through isoplane::Error or return the "
                        "text to the tool" % (source, number, text[:60]))
    for component in folder_cycles(edges):
        members = set(component)
        inside = [(e, first) for e, first in sorted(edges.items()) if e[0] in members and e[1] in members]
        # Where an include goes up the layers, that include is the one to remove; among folders
        # of one layer every include of the cycle is a candidate.
        upward = [(e, first) for e, first in inside if layer_violation(first[0], first[2])]
        lines = ["folders include each other: " + " <-> ".join(component)]
        for _, (source, number, target) in upward or inside:
            lines.append("  %s:%d: #include \"%s\"" % (source, number, target))
        problems.append("\n".join(lines))
    return problems, count


def self_test():
    """The checker on small made-up trees: one that passes and one per rule that must fail."""
    import tempfile

    cases = [
        ("a clean tree", {"common/p.h": [], "runtime/r.h": ["common/p.h"], "formats/image/i.h": ["runtime/r.h"],
                          "render/v.h": ["formats/image/i.h"], "tools/t.cpp": ["render/v.h"]}, 0),
        ("a format including the renderer", {"render/image.h": [], "formats/image/io.h": ["render/image.h"]}, 1),
        ("peers including each other", {"tablegen/g.h": [], "render/l.cpp": ["tablegen/g.h"]}, 1),
        ("a library printing as a tool", {"render/noisy.cpp": [], "tools/t.cpp": []}, 1),
        ("two folders of a layer including each other",
         {"render/a.h": ["render/reference/b.h"], "render/reference/b.h": ["render/a.h"]}, 1),
    ]
    failures = 0
    for name, files, expected in cases:
        with tempfile.TemporaryDirectory() as root:
            for path, includes in files.items():
                os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
                with open(os.path.join(root, path), "w") as f:
                    f.write("".join('#include "%s"\n' % i for i in includes) or "#include <cstddef>\n")
                    if path == "render/noisy.cpp":
                        f.write('void f() { std::fprintf(stderr, "isorender: building\\n"); }\n')
            problems, _ = check(root)
            got = 1 if problems else 0
            print("%s: %s (%d problem%s)" % ("ok" if got == expected else "WRONG", name, len(problems),
                                             "" if len(problems) == 1 else "s"))
            failures += got != expected
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "#include line", lambda count, n: "%d #include lines checked, %d problem%s" % (count, n, "" if n == 1 else "s"))


if __name__ == "__main__":
    sys.exit(main())
