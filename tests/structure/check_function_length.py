#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that no function of the project's C++ sources has a body longer than 80 lines.

A body's length is the line of its closing brace minus the line of its opening brace: the lines
after the opening brace, up to and including the closing one.
The scan is brace-aware: comments, string literals (raw ones too), character literals and the
second and later branches of a preprocessor conditional are blanked before braces are counted,
so a brace in a message or in a disabled alternative never opens or closes anything. A function
is a brace block opened at namespace, class or file scope after a parameter list (free
functions, members, constructors, operators, TEST_CASE-like macros, a lambda assigned to a
namespace-scope variable); lambdas and local classes inside a function count as part of it.

Usage: check_function_length.py [SOURCE_DIR] | --self-test. Prints every function over the
limit as file:line: name: N lines; exits 1 when there is one, 0 otherwise. The exemptions below
name a few functions on purpose, each with its reason; an exemption that no longer matches a
long function is reported so that it can be deleted.
--self-test runs the checker on small made-up sources, clean ones and ones that must fail.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from structure_cli import run_check, write_tree  # noqa: E402

LIMIT = 80
FOLDERS = ("common", "runtime", "formats", "tablegen", "render", "tools", "fuzz", "bench", "python",
           "examples", "tests")
SOURCE_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp")
SKIPPED_DIRS = ("corpus", "findings")

# (file, function) -> why it may be long. Keep this short: the rule is to split.
EXEMPT = {
}

IDENT = re.compile(r"[A-Za-z_]\w*")
CONTROL_PREFIX = re.compile(r"^\s*(template\s*<.*>\s*)?(namespace|class|struct|union|enum)\b", re.S)
EXTERN_BLOCK = re.compile(r"^\s*extern\s*\"\s*\"\s*$")
NOT_A_NAME = {"decltype", "alignas", "noexcept", "__attribute__", "__declspec", "sizeof", "alignof",
              "static_assert", "throw"}


def blank(text, start, end):
    """text[start:end] with every character but newlines replaced by a space."""
    return re.sub(r"[^\n]", " ", text[start:end])


def strip_code(text):
    """The source with comments, literals and alternative preprocessor branches blanked.

    Positions are kept: the result has the same length and the same newlines as text, so a
    position in it is a position in the source, and a line number is a line number.
    """
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            out.append(c)
            i += 1
            line_start = True
            continue
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":
            end = directive_end(text, i)
            out.append(blank(text, i, end))
            i = end
            continue
        line_start = False
        if text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append(blank(text, i, end))
            i = end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(blank(text, i, end))
            i = end
        elif c == '"':
            end = string_end(text, i)
            out.append('"' + blank(text, i + 1, end - 1) + '"')
            i = end
        elif c == "'" and not digit_separator(text, i):
            end = quoted_end(text, i, "'")
            out.append("'" + blank(text, i + 1, end - 1) + "'")
            i = end
        else:
            out.append(c)
            i += 1
    return drop_alternative_branches("".join(out), text)


def directive_end(text, i):
    """End of the preprocessor directive starting at i (continuation lines included)."""
    while True:
        end = text.find("\n", i)
        if end < 0:
            return len(text)
        if text[end - 1] != "\\":
            return end
        i = end + 1


def string_end(text, i):
    """End (one past the closing quote) of the string literal whose opening quote is at i."""
    prefix = re.search(r"(?:^|[^\w])(?:u8|u|U|L)?R$", text[max(0, i - 3):i])
    if prefix:
        open_paren = text.find("(", i)
        delimiter = text[i + 1:open_paren]
        close = text.find(")" + delimiter + '"', open_paren)
        return len(text) if close < 0 else close + len(delimiter) + 2
    return quoted_end(text, i, '"')


def quoted_end(text, i, quote):
    j = i + 1
    while j < len(text) and text[j] != quote and text[j] != "\n":
        j += 2 if text[j] == "\\" else 1
    return min(j + 1, len(text))


def digit_separator(text, i):
    """Whether the quote at i separates digits (1'000'000) rather than opening a character."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in "_."):
        j -= 1
    return j < i and text[j].isdigit()


def drop_alternative_branches(code, text):
    """code with the #elif/#else branches of every conditional blanked: only the first branch of a
    conditional is scanned, so alternatives that each open a brace do not open two."""
    lines = code.split("\n")
    source_lines = text.split("\n")
    depth, skipping_from = 0, None  # skipping_from: the depth whose alternative branch is skipped
    for k, src in enumerate(source_lines):
        m = re.match(r"\s*#\s*(\w+)", src)
        word = m.group(1) if m else None
        if word in ("if", "ifdef", "ifndef"):
            depth += 1
        elif word in ("elif", "else") and skipping_from is None:
            skipping_from = depth
        elif word == "endif":
            if skipping_from == depth:
                skipping_from = None
            depth -= 1
        if skipping_from is not None:
            lines[k] = " " * len(lines[k])
    return "\n".join(lines)


def matching_paren(code, i):
    """Index of the ')' closing the '(' at i."""
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "(":
            depth += 1
        elif code[j] == ")":
            depth -= 1
            if depth == 0:
                return j
    return -1


def parameter_list(header):
    """Index in header of the '(' opening the function's parameter list, or -1."""
    j = 0
    while True:
        j = header.find("(", j)
        if j < 0:
            return -1
        before = header[:j].rstrip()
        if re.search(r"\boperator\s*$", before) and header[j:j + 2] == "()":
            j += 2  # operator(): the first () is the name
            continue
        m = re.search(r"(\w+)$", before)
        if m and m.group(1) not in NOT_A_NAME or re.search(r"\boperator\s*\S+$", before):
            return j
        end = matching_paren(header, j)
        if end < 0:
            return -1
        j = end + 1


def function_name(header, original, scopes):
    """Readable name of the function whose header (blanked, and original text) is given."""
    j = parameter_list(header)
    before = header[:j].rstrip()
    m = re.search(r"((?:[A-Za-z_]\w*\s*(?:<[^<>;{}]*>)?\s*::\s*)*(?:~\s*)?"
                  r"(?:operator\s*(?:\(\s*\)|[^\s(]+)|[A-Za-z_]\w*))$", before)
    name = re.sub(r"\s+", "", m.group(1)) if m else before.split()[-1] if before.split() else "?"
    if re.fullmatch(r"[A-Z][A-Z0-9_]*", name):  # a macro such as TEST_CASE: its arguments name it
        end = matching_paren(header, j)
        arguments = " ".join(original[j + 1:end].split())
        name = "%s(%s)" % (name, arguments if len(arguments) <= 70 else arguments[:67] + "...")
    classes = [s[1] for s in scopes if s[0] == "class" and s[1]]
    return "::".join(classes + [name])


def classify(header):
    """What a brace at namespace or class scope opens: ('function', None), ('function', name) for
    a lambda assigned to a variable, ('class', name), ('namespace', None) or ('other', None) (an
    enum, an aggregate initializer, a default member initializer)."""
    if EXTERN_BLOCK.match(header):
        return "namespace", None
    m = CONTROL_PREFIX.match(header)
    if m:
        if m.group(2) == "namespace":
            return "namespace", None
        if m.group(2) == "enum":
            return "other", None
        rest = re.sub(r"(alignas|__attribute__|__declspec)\s*\(.*?\)+|\[\[.*?\]\]", " ", header[m.end():])
        names = IDENT.findall(rest.split(":")[0])
        names = [x for x in names if x not in ("final",)]
        return "class", names[-1] if names else None
    masked = re.sub(r"\boperator\s*[^\s(]+", "operator", header)
    lambda_assignment = re.search(r"=\s*\[[^\]]*\]\s*(\([^)]*\))?[^=;]*$", masked)
    if lambda_assignment:
        variable = IDENT.findall(masked[:lambda_assignment.start()])
        return "function", variable[-1] if variable else "lambda"
    if "=" in re.sub(r"[=!<>]=|<=>", "", masked):
        return "other", None
    if "(" in header and parameter_list(header) >= 0:
        return "function", None
    return "other", None


def in_initializer_list(header):
    """Whether header ends inside a constructor's member initializer list (after ') :'), where a
    brace after a name initializes a member instead of opening the body."""
    m = re.search(r"\)\s*(?:noexcept\s*(?:\([^)]*\))?\s*)?:(?!:)", header)
    return m is not None and re.search(r"[\w>]\s*$", header) is not None


def functions(text):
    """(first line, last line, name) of every function body of the C++ source text."""
    code = strip_code(text)
    scopes = [("namespace", None)]  # kind, name, start position, header start
    header_start = 0
    found = []
    i = 0
    while i < len(code):
        c = code[i]
        kind = scopes[-1][0]
        declaring = kind in ("namespace", "class")
        if c == "{":
            if declaring:
                header = code[header_start:i]
                if in_initializer_list(header):
                    scopes.append(("init", None, i, header_start))
                else:
                    what, name = classify(header)
                    if what == "function" and name is None:
                        name = function_name(header, text[header_start:i], scopes)
                    scopes.append((what, name, i, header_start))
                    header_start = i + 1
            else:
                scopes.append(("inner", None, i, None))
        elif c == "}" and len(scopes) > 1:
            closed = scopes.pop()
            if closed[0] == "function":
                first = code.count("\n", 0, closed[2]) + 1
                last = code.count("\n", 0, i) + 1
                found.append((first, last, closed[1]))
            if closed[0] != "init" and scopes[-1][0] in ("namespace", "class"):
                header_start = i + 1
        elif c == ";" and declaring:
            header_start = i + 1
        elif c == ":" and kind == "class" and re.search(r"\b(public|private|protected)\s*$", code[header_start:i]):
            header_start = i + 1
        i += 1
    return found


def source_files(root):
    for top in FOLDERS:
        for folder, dirs, files in os.walk(os.path.join(root, top)):
            dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS)
            for name in sorted(files):
                if name.endswith(SOURCE_SUFFIXES):
                    path = os.path.join(folder, name)
                    yield os.path.relpath(path, root), path


def check(root, exempt=None):
    """(problems, notes, number of functions seen) for the tree at root."""
    exempt = EXEMPT if exempt is None else exempt
    problems, notes, count, used = [], [], 0, set()
    for rel, path in source_files(root):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for first, last, name in functions(text):
            count += 1
            lines = last - first
            if lines <= LIMIT:
                continue
            if (rel, name) in exempt:
                used.add((rel, name))
                continue
            problems.append("%s:%d: %s: %d lines (limit %d): split it into named stages"
                            % (rel, first, name, lines, LIMIT))
    for key in sorted(set(exempt) - used):
        notes.append("exemption no longer needed, delete it: %s: %s (%s)" % (key[0], key[1], exempt[key]))
    return problems, notes, count


def self_test():
    """The checker on small made-up sources: what must pass and what must fail."""
    import tempfile

    def body(n, inner=""):
        """A brace block n lines long."""
        return "{\n" + "".join("  x += %d;%s\n" % (k, inner) for k in range(n - 1)) + "}\n"

    long_body = body(LIMIT + 1)
    cases = [
        ("a function of exactly the limit", {"render/a.cpp": "int f(int x) " + body(LIMIT)}, [], None),
        ("a function one line over", {"render/a.cpp": "int f(int x) " + long_body}, ["render/a.cpp:1: f"], None),
        ("a long member defined out of line",
         {"render/a.cpp": "namespace n {\nvoid Renderer::render(const View& v) const " + long_body + "}\n"},
         ["render/a.cpp:2: Renderer::render"], None),
        ("a long member defined in its class, after a short one",
         {"formats/a.h": "struct S : B {\n int g() { return 1; }\n public:\n S() : a_{1}, b_(2) " + long_body
          + "};\n"}, ["formats/a.h:4: S::S"], None),
        ("many short functions, a table, an enum and a class",
         {"tools/a.cpp": "enum class E { a, b };\nconst int t[] = {\n" + "{1},\n" * 100 + "};\n"
          + "struct T { int x{3}; };\n" + "int g() { return 1; }\n" * 100}, [], None),
        ("braces in comments, strings, raw strings and characters",
         {"runtime/a.cpp": "int f() {\n  // }\n  /* } */ const char* s = \"}\"; char c = '}';\n"
          "  auto r = R\"x(})x\";\n  int m = 1'000;\n}\n" + "int g() " + long_body}, ["runtime/a.cpp:7: g"], None),
        ("an alternative preprocessor branch opening a second brace",
         {"common/a.cpp": "#if A\nint f() {\n#else\nint f(int) {\n#endif\n  return 0;\n}\nint g() " + long_body},
         ["common/a.cpp:8: g"], None),
        ("a long lambda inside a short function makes it long",
         {"python/a.cpp": "void bind(M& m) {\n  m.def(\"x\", [](int y) " + body(LIMIT, " {}") + ");\n}\n"},
         ["python/a.cpp:1: bind"], None),
        ("a long test case", {"tests/a_test.cpp": "TEST_CASE(\"it works\", \"[a]\") " + long_body},
         ["tests/a_test.cpp:1: TEST_CASE(\"it works\", \"[a]\")"], None),
        ("an exempted long function", {"tests/a_test.cpp": "void data() " + long_body}, [],
         {("tests/a_test.cpp", "data"): "a table"}),
        ("an exemption no longer needed is only a note", {"tests/a_test.cpp": "void data() " + body(3)}, [],
         {("tests/a_test.cpp", "data"): "a table"}),
        ("a long operator() and a long lambda at namespace scope",
         {"bench/a.cpp": "struct F {\n  bool operator()(int a) const " + long_body + "};\n"
          "const auto g = [](int a) " + long_body + ";\n"}, ["bench/a.cpp:2: F::operator()", "bench/a.cpp:85: g"], None),
        ("a long function inside extern \"C\" and a namespace",
         {"fuzz/a.cpp": "extern \"C\" {\nnamespace n {\nint LLVMFuzzerTestOneInput(const uint8_t* d, size_t n) "
          + long_body + "}\n}\n"}, ["fuzz/a.cpp:3: LLVMFuzzerTestOneInput"], None),
    ]
    failures = 0
    for name, files, expected, exempt in cases:
        with tempfile.TemporaryDirectory() as root:
            write_tree(root, files)
            problems, _, _ = check(root, exempt or {})
            got = [p.split(": %d lines" % (LIMIT + 1))[0].split(": ", 1) for p in problems]
            got = [": ".join(g) for g in got]
            ok = len(got) == len(expected) and all(g.startswith(e) for g, e in zip(got, expected))
            print("%s: %s (%s)" % ("ok" if ok else "WRONG", name, "; ".join(problems) or "no problem"))
            failures += not ok
    return 1 if failures else 0


def main():
    return run_check(check, self_test, "function", lambda count, n: "%d functions checked, %d over %d lines" % (count, n, LIMIT))


if __name__ == "__main__":
    sys.exit(main())
