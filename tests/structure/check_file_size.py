#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that no source file is longer than 600 lines and no class or struct longer than 300.

A file's length is its number of lines. A class's length is measured as a function body's is in
check_function_length.py: the line of its closing brace minus the line of its opening brace,
found by the same brace-aware scan (comments, literals and alternative preprocessor branches
blanked). Every class or struct opened at namespace or class scope counts, nested ones on their
own as well as inside their parent; a local class inside a function counts towards the function.
Python classes are measured from their `class` line to their last line (the ast module's
end_lineno).

C and C++ sources and headers are checked under the source folders of check_function_length.py,
Python sources under the whole tree but build folders, dot folders and the data corpora.

Usage: check_file_size.py [SOURCE_DIR] | --self-test. Prints every file or class over its limit
as file:line: what: N lines; exits 1 when there is one, 0 otherwise. The exemptions below name a
few on purpose, each with its reason; an exemption that no longer matches is reported so that it
can be deleted. --self-test runs the checker on small made-up trees, clean ones and ones that
must fail.
"""
import ast
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check, write_tree  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_function_length as functions_check  # noqa: E402  (the shared brace-aware scan)

FILE_LIMIT = 600
CLASS_LIMIT = 300
CPP_FOLDERS = functions_check.FOLDERS
CPP_SUFFIXES = functions_check.SOURCE_SUFFIXES
# Folders (relative to the root) that hold data, not the project's sources.
SKIPPED = ("tests/hostile/files", "fuzz/corpus", "fuzz/findings", "tables/generated")

# (file, class or "" for the file itself) -> why it may be long. Keep this short: the rule is to split.
EXEMPT = {
}


def skipped(rel):
    top = rel.split("/", 1)[0]
    if top.startswith("build") or top.startswith(".") or top == "out" or rel.endswith(".egg-info"):
        return True
    return any(rel == s or rel.startswith(s + "/") for s in SKIPPED)


def source_files(root):
    """(path relative to root, 'cpp' or 'py') of every checked source, sorted."""
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root).replace(os.sep, "/")
        rel_folder = "" if rel_folder == "." else rel_folder + "/"
        dirs[:] = sorted(d for d in dirs if not skipped(rel_folder + d))
        for name in sorted(files):
            rel = rel_folder + name
            if name.endswith(".py"):
                yield rel, "py"
            elif name.endswith(CPP_SUFFIXES) and rel.split("/", 1)[0] in CPP_FOLDERS:
                yield rel, "cpp"


def cpp_classes(text):
    """(first line, last line, name) of every class, struct or union body of the C++ text."""
    code = functions_check.strip_code(text)
    scopes = [("namespace", None, 0)]
    header_start, found = 0, []
    for i, c in enumerate(code):
        declaring = scopes[-1][0] in ("namespace", "class")
        if c == "{":
            if not declaring:
                scopes.append(("inner", None, i))
                continue
            header = code[header_start:i]
            if functions_check.in_initializer_list(header):
                scopes.append(("init", None, i))
                continue
            what, name = functions_check.classify(header)
            outer = [s[1] for s in scopes if s[0] == "class" and s[1]]
            scopes.append((what, "::".join(outer + [name or "(anonymous)"]) if what == "class" else None, i))
            header_start = i + 1
        elif c == "}" and len(scopes) > 1:
            closed = scopes.pop()
            if closed[0] == "class":
                found.append((code.count("\n", 0, closed[2]) + 1, code.count("\n", 0, i) + 1, closed[1]))
            if closed[0] != "init" and scopes[-1][0] in ("namespace", "class"):
                header_start = i + 1
        elif c == ";" and declaring:
            header_start = i + 1
        elif c == ":" and scopes[-1][0] == "class" and code[header_start:i].strip() in ("public", "private",
                                                                                        "protected"):
            header_start = i + 1
    return found


def python_classes(text, rel):
    """(first line, last line, name) of every class of the Python text, nested ones qualified."""
    found = []

    def visit(node, outer):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef):
                name = ".".join(outer + [child.name])
                found.append((child.lineno, child.end_lineno, name))
                visit(child, outer + [child.name])
            else:
                visit(child, outer)

    visit(ast.parse(text, filename=rel), [])
    return found


def check(root, exempt=None):
    """(problems, notes, number of files seen) for the tree at root."""
    exempt = EXEMPT if exempt is None else exempt
    problems, used, count = [], set(), 0

    def report(key, message):
        if key in exempt:
            used.add(key)
        else:
            problems.append(message)

    for rel, language in source_files(root):
        count += 1
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
        if lines > FILE_LIMIT:
            report((rel, ""), "%s:1: the file: %d lines (limit %d): split it into files of one topic each"
                   % (rel, lines, FILE_LIMIT))
        try:
            classes = cpp_classes(text) if language == "cpp" else python_classes(text, rel)
        except SyntaxError as e:
            problems.append("%s:%s: cannot parse it as Python: %s" % (rel, e.lineno, e.msg))
            continue
        for first, last, name in sorted(classes):
            if last - first > CLASS_LIMIT:
                report((rel, name), "%s:%d: class %s: %d lines (limit %d): split its jobs into types of their own"
                       % (rel, first, name, last - first, CLASS_LIMIT))
    notes = ["exemption no longer needed, delete it: %s: %s (%s)" % (k[0], k[1] or "the file", exempt[k])
             for k in sorted(set(exempt) - used)]
    return problems, notes, count


def self_test():
    """The checker on small made-up trees: what must pass and what must fail."""
    import tempfile

    def cpp_class(keyword, name, n):
        """A class body n lines long."""
        return "%s %s {\n" % (keyword, name) + "".join("  int m%d;\n" % k for k in range(n - 1)) + "};\n"

    def py_class(name, n):
        return "class %s:\n" % name + "".join("    m%d = %d\n" % (k, k) for k in range(n)) + "\n"

    short_lines = "int x;\n" * FILE_LIMIT
    cases = [
        ("a file of exactly the limit and a class of exactly the limit",
         {"render/a.cpp": short_lines, "render/b.h": cpp_class("struct", "S", CLASS_LIMIT),
          "tools/c.py": py_class("C", CLASS_LIMIT)}, [], None),
        ("a C++ file one line over", {"runtime/a.cpp": short_lines + "int y;\n"}, ["runtime/a.cpp:1: the file"], None),
        ("a Python file one line over", {"bench/a.py": "x = 1\n" * (FILE_LIMIT + 1)}, ["bench/a.py:1: the file"], None),
        ("a struct one line over, after a short class",
         {"render/a.h": "namespace n {\nclass A { int a; };\n" + cpp_class("struct", "Big", CLASS_LIMIT + 1) + "}\n"},
         ["render/a.h:3: class Big"], None),
        ("a long class template with a base, braces in its strings",
         {"formats/a.h": "template <class T>\nclass Reader final : public Base<T> {\n const char* s = \"{\";\n"
          + "".join("  int m%d;\n" % k for k in range(CLASS_LIMIT)) + "};\n"}, ["formats/a.h:2: class Reader"], None),
        ("a long nested class is reported with its parent",
         {"render/a.h": "struct Outer {\n" + cpp_class("struct", "Inner", CLASS_LIMIT + 1) + "};\n"},
         ["render/a.h:1: class Outer", "render/a.h:2: class Outer::Inner"], None),
        ("a long local class counts towards its function, not as a class",
         {"render/a.cpp": "void f() {\n" + cpp_class("struct", "Local", CLASS_LIMIT + 1) + "}\n"}, [], None),
        ("a long Python class and a nested one",
         {"python/isoplane/a.py": "class Top:\n" + "".join("    m%d = 1\n" % k for k in range(CLASS_LIMIT))
          + "    class Nested:\n        x = 1\n"}, ["python/isoplane/a.py:1: class Top"], None),
        ("files outside the source folders and corpora are not checked",
         {"build/a.cpp": short_lines * 2, "fuzz/corpus/x/a.py": "x = 1\n" * 700, "docs/a.cpp": short_lines * 2,
          "render/ok.cpp": "int z;\n"}, [], None),
        ("an exempted long file", {"render/a.cpp": short_lines * 2}, [], {("render/a.cpp", ""): "a table"}),
    ]
    failures = 0
    for name, files, expected, exempt in cases:
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, files)
            problems, _, _ = check(root, exempt or {})
            ok = len(problems) == len(expected) and all(p.startswith(e) for p, e in zip(problems, expected))
            print("%s: %s (%s)" % ("ok" if ok else "WRONG", name, "; ".join(problems) or "no problem"))
            failures += not ok
    print("check_file_size self-test: %s" % ("failed" if failures else "passed"))
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "source file", lambda count, n: "%d files checked, %d over a limit (file %d lines, class %d lines)" % (count, n, FILE_LIMIT, CLASS_LIMIT))


if __name__ == "__main__":
    sys.exit(main())
