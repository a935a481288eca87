# SPDX-License-Identifier: BSD-3-Clause
"""The command line every structure check shares, and the made-up trees of their self-tests.

    check_X.py [SOURCE_DIR] | --self-test

A check prints every problem as file:line with the rule it breaks, then a one-line summary, and
exits 1 when there is a problem. A check that finds nothing to check at all exits 1 too: a wrong
SOURCE_DIR must not pass as a clean tree.
"""
import os
import sys


def run_check(check, self_test, nothing, summary):
    """check(root) gives (problems, count) or (problems, notes, count); nothing names what a check
    reads ("#include line"); summary(count, problems) is the closing line."""
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    result = check(root)
    problems, count = result[0], result[-1]
    notes = result[1] if len(result) == 3 else []
    for p in problems + notes:
        print(p)
    if count == 0:
        print("no %s found under %s: wrong source folder?" % (nothing, root))
        return 1
    print(summary(count, len(problems)))
    return 1 if problems else 0


def write_tree(root, files):
    """Writes files ({relative path: text}) under root, making their folders."""
    for path, text in files.items():
        os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(root, path), "w") as f:
            f.write(text)
