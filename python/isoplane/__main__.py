# SPDX-License-Identifier: BSD-3-Clause
"""python3 -m isoplane COMMAND [ARGS...]: the command-line tools installed with this module.

COMMAND is a tool's name (isorender, tablegen, ...) or its short form (render, gen, ...); the
tool runs with ARGS as if called directly, and its exit status is this command's.
`python3 -m isoplane` alone lists the commands; `python3 -m isoplane version` prints the versions.
"""
import os
import sys

from . import _paths

# Short name -> tool, with the one-line purpose shown by the listing.
COMMANDS = {
    "render": ("isorender", "render an isosurface of a volume to a PNG (docs/design/renderer.md)"),
    "ref": ("isoref", "the reference ray caster (docs/design/reference.md)"),
    "compare": ("isocompare", "compare two images: RMSE, PSNR, SSIM (docs/design/reference.md)"),
    "volinfo": ("volinfo", "describe a volume file: dimensions, spacing, range"),
    "gen": ("tablegen", "write isoplane tables: the standard set or a scene's (docs/design/tables.md)"),
    "info": ("tableinfo", "describe a table file"),
    "audit": ("tableaudit", "check a table file against its generator"),
    "h5": ("tableh5", "export a table to HDF5 and back"),
    "error": ("tableerror", "per-entry error of a table (docs/design/table-error.md)"),
    "mpi": ("isorender-mpi", "isorender on MPI (docs/design/distributed.md)"),
}


def tool_path(name):
    """The installed tool `name` (or its short form), or None when this copy has no such tool."""
    tool = COMMANDS[name][0] if name in COMMANDS else name
    if tool not in {t for t, _ in COMMANDS.values()}:
        return None
    path = os.path.join(_paths.tools_dir(), tool)
    return path if os.access(path, os.X_OK) else None


def usage(out):
    out.write("usage: python3 -m isoplane COMMAND [ARGS...]   (tools in %s)\n" % (_paths.tools_dir() or "?"))
    for short, (tool, purpose) in COMMANDS.items():
        mark = "" if tool_path(tool) else "  (not installed)"
        out.write("  %-8s %-14s %s%s\n" % (short, tool, purpose, mark))
    out.write("  version                 the module's and the tools' version\n")


def main(argv):
    if not argv or argv[0] in ("-h", "--help", "help"):
        usage(sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    if argv[0] in ("version", "--version"):
        from . import __version__
        print("isoplane %s (module %s)" % (__version__, os.path.dirname(os.path.abspath(__file__))))
        return 0
    path = tool_path(argv[0])
    if path is None:
        known = argv[0] in COMMANDS or argv[0] in {t for t, _ in COMMANDS.values()}
        why = "is not installed with this module" if known else "is not an isoplane command"
        sys.stderr.write("python3 -m isoplane: '%s' %s (python3 -m isoplane --help lists them)\n" % (argv[0], why))
        return 2
    sys.stdout.flush()
    os.execv(path, [path] + argv[1:])
    return 1  # not reached: execv replaces this process or raises


def _run(tool):
    return lambda: main([tool] + sys.argv[1:])


# The console scripts of a pip installation (pyproject.toml): `isorender ...` on PATH runs the tool
# installed inside the package, as `python3 -m isoplane isorender ...` does.
isorender = _run("isorender")
isoref = _run("isoref")
isocompare = _run("isocompare")
volinfo = _run("volinfo")
tablegen = _run("tablegen")
tableinfo = _run("tableinfo")
tableaudit = _run("tableaudit")
tableh5 = _run("tableh5")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
