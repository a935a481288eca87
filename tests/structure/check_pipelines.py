#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Flags shell pipelines that fail at random under pipefail: a writer piped into a reader that may
stop reading before the writer is done.

`head`, `grep -q`, `grep -m N`, `grep -l`, `sed ...q` and `awk '... exit ...'` close their input
as soon as they have what they need. A writer still writing then dies of SIGPIPE (exit 141), and
`set -o pipefail` turns that into the pipeline's failure even though the reader succeeded: a test
that passes or fails by scheduling. Capture the writer's output first and match it afterwards
(`out=$(writer); grep -q PATTERN <<<"$out"`, or `${out%%$'\\n'*}` for the first line).

Checked: every shell script of the tree (a .sh file, or a file under .ci/ or scripts/ that starts
with a bash or sh shebang) that sets pipefail, and every Python script under tests/, bench/ and
scripts/ whose string literal sets pipefail for a shell command it builds.

Usage: check_pipelines.py [SOURCE_DIR] | --self-test. Prints each such pipeline as
file:line: text; exits 1 when there is one, 0 otherwise.
--self-test runs the checker on small made-up scripts, clean ones and ones that must fail.
"""
import os
import re
import sys
import tempfile

SKIPPED_DIRS = {".git", "build", "corpus", "findings", "node_modules"}
PIPEFAIL = re.compile(r"\bset\s+(-[a-zA-Z]*o\s+pipefail|-o\s+pipefail|-[a-zA-Z]+\s+-o\s+pipefail)|"
                      r"\bbash\s+(-[a-zA-Z]*\s+)*-o\s+pipefail")
# Readers whose options stand outside quotes (matched on the line with quoted text blanked) and
# readers whose stopping command stands inside them (sed's q, awk's exit: matched on the text).
EARLY_BY_OPTION = [
    re.compile(r"^\s*head\b"),
    re.compile(r"^\s*grep\b.*\s(-[a-zA-Z]*[qlm][a-zA-Z0-9]*|--quiet|--silent|--max-count\b|--files-with-matches)"),
]
EARLY_BY_SCRIPT = [
    re.compile(r"^\s*sed\b.*['\"\s;}][0-9$/]*q\b"),
    re.compile(r"^\s*awk\b.*\bexit\b"),
]


def blank_quotes(line):
    """line with what stands between quotes replaced by spaces (the quotes kept), and a trailing
    comment removed, so that a | inside a pattern or a message is not a pipe."""
    out, quote = [], None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
                out.append(c)
            elif c == "\\" and quote == '"':
                out.append(" ")
            else:
                out.append(" ")
        elif c in "'\"":
            quote = c
            out.append(c)
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            break
        else:
            out.append(c)
    return "".join(out)


def logical_lines(text):
    """(first line number, joined text) for each line, backslash continuations joined."""
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        start, parts = i + 1, [lines[i]]
        while parts[-1].endswith("\\") and i + 1 < len(lines):
            parts[-1] = parts[-1][:-1]
            i += 1
            parts.append(lines[i])
        yield start, " ".join(parts)
        i += 1


def early_reader_stage(blanked, original):
    """The stage after the first of a pipeline that may stop reading early, or None. blanked is
    the line with quoted text blanked (blank_quotes), original the same span of the line itself."""
    cuts = [m.start() for m in re.finditer(r"(?<!\|)\|(?![|&])", blanked)]
    for a, b in zip(cuts, cuts[1:] + [len(blanked)]):
        command = re.split(r"&&|\|\||;", blanked[a + 1:b])[0]
        text = original[a + 1:a + 1 + len(command)]
        if any(r.search(command) for r in EARLY_BY_OPTION) or any(r.search(text) for r in EARLY_BY_SCRIPT):
            return text.strip()
    return None


def check_shell_text(text):
    """Line numbers and texts of the early-closing pipelines of a script that sets pipefail."""
    if not any(PIPEFAIL.search(l) for l in text.split("\n") if not l.lstrip().startswith("#")):
        return []
    found = []
    for number, line in logical_lines(text):
        if line.lstrip().startswith("#"):
            continue
        blanked = blank_quotes(line)
        if early_reader_stage(blanked, line[:len(blanked)]):
            found.append((number, line.strip()))
    return found


def check_python_text(text):
    """The same for shell commands that a Python script writes as string literals with pipefail."""
    found = []
    for m in re.finditer(r"(['\"])(?:(?!\1).)*pipefail(?:(?!\1).)*\1", text):
        command = m.group(0)[1:-1]
        # The command usually hands a quoted script to bash -c: its quotes hold the pipes.
        if early_reader_stage(command, command):
            found.append((text.count("\n", 0, m.start()) + 1, command.strip()))
    return found


def is_shell_script(path):
    if path.endswith(".sh"):
        return True
    parts = path.replace("\\", "/").split("/")
    if ".ci" in parts or "scripts" in parts:
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                first = f.readline()
        except OSError:
            return False
        return first.startswith("#!") and re.search(r"\b(ba)?sh\b", first) is not None
    return False


def scripts(root):
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("build"))
        rel = os.path.relpath(folder, root)
        for name in sorted(files):
            path = os.path.join(folder, name)
            if is_shell_script(path):
                yield path, check_shell_text
            elif name.endswith(".py") and rel.split(os.sep)[0] in ("tests", "bench", "scripts"):
                yield path, check_python_text


def check(root):
    problems = []
    for path, checker in scripts(root):
        if os.path.abspath(path) == os.path.abspath(__file__):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for number, line in checker(text):
            problems.append(f"{os.path.relpath(path, root)}:{number}: {line}")
    return problems


def self_test():
    bad = {
        "head": 'echo "$a" | head -1 | grep -q "^x" || fail',
        "grep -q": "nm -D lib | grep -q 'sym' || fail",
        "grep -m": 'ls | grep -m1 x',
        "grep -qE": 'readelf -d x | grep -qE "NEEDED"',
        "sed q": "cat f | sed -n '1p;1q'",
        "sed 1q": "cat f | sed 1q",
        "awk exit": "cat f | awk '{print; exit}'",
        "continued": 'nm -D lib \\\n  | grep -q sym',
    }
    good = {
        "here-string": 'grep -q "^x" <<<"$a" || fail',
        "captured": 'out=$(nm -D lib); grep -q sym <<<"$out"',
        "or-or": 'test -f x || grep -q y file',
        "quoted pipe": 'grep -E "a|b" file',
        "full reader": "cat f | awk '{print $1}'",
        "sed p": "echo \"$a\" | sed -n 2p",
        "comment": '# echo "$a" | head -1',
        "grep count": "nm lib | grep -c sym || true",
    }
    failures = []
    for name, line in bad.items():
        if not check_shell_text("set -euo pipefail\n" + line + "\n"):
            failures.append(f"missed: {name}: {line}")
        if check_shell_text("set -eu\n" + line + "\n"):
            failures.append(f"flagged without pipefail: {name}")
    for name, line in good.items():
        if check_shell_text("set -euo pipefail\n" + line + "\n"):
            failures.append(f"flagged a clean line: {name}: {line}")
    if not check_python_text('run("bash -o pipefail -c \'ls | head -1\'")\n'):
        failures.append("missed: a Python string with pipefail and head")
    if check_python_text('run("ls | head -1")\n'):
        failures.append("flagged a Python string without pipefail")
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "tests", "x"))
        with open(os.path.join(root, "tests", "x", "t.sh"), "w") as f:
            f.write("#!/usr/bin/env bash\nset -o pipefail\nnm x | grep -q y\n")
        problems = check(root)
        if len(problems) != 1 or not problems[0].startswith(os.path.join("tests", "x", "t.sh") + ":3:"):
            failures.append(f"tree check: {problems}")
    for f in failures:
        print("self-test:", f)
    print("self-test:", "failed" if failures else "passed")
    return 1 if failures else 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} pipeline(s) can die of SIGPIPE under pipefail: capture the writer's output first")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
