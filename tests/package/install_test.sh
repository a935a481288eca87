#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# install_test.sh SOURCE_DIR BUILD_DIR PYTHON ENGINE_NHDR (see CMakeLists.txt): the whole toolkit
# installed as users install it, used from a folder outside the tree with a fresh HOME:
#   1. cmake --install BUILD_DIR --prefix P: the tools in P/bin, the standard tables in
#      P/share/isoplane/tables, the Python package in P's site-packages; the table search order;
#   2. pip install --no-build-isolation of a copy of the tree into a venv (--system-site-packages,
#      for Debian's numpy and setuptools); isorender and `python3 -m isoplane` from the venv.
# Every render of the engine must give the bytes the build tree's isorender gives.
set -euo pipefail
src=$1 build=$2 python=$3 engine=$4
work=$(mktemp -d /tmp/isoplane-install-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }
step() { echo "== $*"; }
[ -f "$engine" ] || { echo "install_test: SKIPPED: no $engine (../shared/data)"; exit 77; }
engine=$(realpath "$engine")  # a path through the source tree would show in the output

# A user with nothing set: no tables variable, an empty home, a working folder outside the tree.
unset ISOPLANE_TABLES XDG_DATA_HOME PYTHONPATH
export HOME=$work/home ISOPLANE_CACHE_DIR=$work/cache PYTHONDONTWRITEBYTECODE=1
mkdir -p "$HOME" "$work/run"
cd "$work/run"
user_tables=$HOME/.local/share/isoplane/tables
r8=isoplane-r8-edge-crossings-exact48-L3.5.iptab

step "reference image from the build tree"
mkdir -p "$work/ref-tables"
"$build/bin/isorender" "$engine" --iso 80 --tables "$work/ref-tables" -o "$work/ref.png" --quiet
want=$(md5sum <"$work/ref.png")

step "cmake --install into a temporary prefix"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; fail "cmake --install failed"; }
for tool in isorender tablegen tableinfo tableaudit tableh5 volinfo isoref isocompare; do
    [ -x "$prefix/bin/$tool" ] || fail "no $prefix/bin/$tool"
done
[ -f "$prefix/share/isoplane/tables/$r8" ] || fail "no standard table $prefix/share/isoplane/tables/$r8"
count=$(find "$prefix/share/isoplane/tables" -name '*.iptab' | wc -l)
[ "$count" = 27 ] || fail "$count standard tables installed, not 27"
module=$(find "$prefix" -name '_isoplane*.so' -path '*/isoplane/*')
[ -n "$module" ] || fail "no Python module under $prefix"
site=$(dirname "$(dirname "$module")")

step "installed isorender: the installed table, nothing built, nothing from the source tree"
stats=$("$prefix/bin/isorender" "$engine" --iso 80 -o "$work/prefix.png" --stats 2>"$work/err")
[[ $stats == *"\"table\":\"$prefix/share/isoplane/tables/$r8\""* ]] || fail "isorender used another table: $stats"
[ ! -e "$user_tables" ] || fail "isorender wrote into the user's folder although the share folder has the table"
[[ $(cat "$work/err") != *"$src"* && $stats != *"$src"* ]] || fail "the installed isorender mentions the source tree"
[ "$(md5sum <"$work/prefix.png")" = "$want" ] || fail "the installed isorender's image differs from the build tree's"

step "search order: the user's folder before the share folder, \$ISOPLANE_TABLES and --tables before both"
mkdir -p "$user_tables" "$work/env-tables" "$work/opt-tables"
cp "$prefix/share/isoplane/tables/$r8" "$user_tables/"
stats=$("$prefix/bin/isorender" "$engine" --iso 80 -o "$work/x.png" --stats)
[[ $stats == *"\"table\":\"$user_tables/$r8\""* ]] || fail "the user's table was not preferred: $stats"
stats=$(ISOPLANE_TABLES=$work/env-tables "$prefix/bin/isorender" "$engine" --iso 80 -o "$work/x.png" --stats --quiet)
[ -f "$work/env-tables/$r8" ] || fail "\$ISOPLANE_TABLES: the missing table was not built there"
stats=$(ISOPLANE_TABLES=$work/env-tables "$prefix/bin/isorender" "$engine" --iso 80 --tables "$work/opt-tables" \
        -o "$work/x.png" --stats --quiet)
[[ $stats == *"\"table\":\"$work/opt-tables/$r8\""* ]] || fail "--tables did not win over \$ISOPLANE_TABLES: $stats"
# A table in neither folder is built in the user's folder, never in the (read-only) share folder.
"$prefix/bin/isorender" "$engine" --iso 80 --r 3 --method vector-area -o "$work/x.png" --quiet
[ -f "$user_tables/isoplane-r3-vector-area-exact48-L1.iptab" ] || fail "a missing table was not built in $user_tables"
ls "$prefix/share/isoplane/tables" >"$work/share-list"
[[ $(cat "$work/share-list") != *vector-area* ]] || fail "a table was built in the share folder"
rm -rf "$user_tables"

step "the installed Python package, imported outside the tree"
PYTHONPATH=$site "$python" - "$engine" "$work/py.png" "$prefix" "$src" <<'PY'
import os, sys
import isoplane
engine, out, prefix, src = sys.argv[1:]
assert isoplane.__file__.startswith(prefix), isoplane.__file__
assert not isoplane.__file__.startswith(src), isoplane.__file__
from isoplane import _paths
assert _paths.tools_dir() == os.path.join(prefix, "bin"), _paths.tools_dir()
assert _paths.installed_tables() == os.path.join(prefix, "share", "isoplane", "tables"), _paths.installed_tables()
isoplane.write_png(out, isoplane.render(engine, 80))
print("isoplane", isoplane.__version__, "from", os.path.dirname(isoplane.__file__))
PY
[ "$(md5sum <"$work/py.png")" = "$want" ] || fail "the installed module's image differs from isorender's"
[ ! -e "$user_tables" ] || fail "the installed module built a table although the share folder has it"
PYTHONPATH=$site "$python" -m isoplane render "$engine" --iso 80 -o "$work/m.png" --quiet
[ "$(md5sum <"$work/m.png")" = "$want" ] || fail "python3 -m isoplane render's image differs"
listing=$(PYTHONPATH=$site "$python" -m isoplane --help)
[[ $listing == *"render   isorender"* ]] || fail "python3 -m isoplane --help: $listing"
if PYTHONPATH=$site "$python" -m isoplane no-such-tool 2>"$work/err"; then fail "an unknown command succeeded"; fi
[[ $(cat "$work/err") == *"'no-such-tool' is not an isoplane command"* ]] || fail "unknown command: $(cat "$work/err")"

step "pip install --no-build-isolation of a copy of the tree into a venv"
mkdir -p "$work/src"
tar -C "$src" --exclude='./build*' --exclude=./tables/generated --exclude=./.git -cf - . | tar -C "$work/src" -xf -
"$python" -m venv --system-site-packages "$work/venv"
# Repeated runs of this test hit ccache: paths under $work are hashed relative to it.
CCACHE_BASEDIR=$work ISOPLANE_BUILD_JOBS=${ISOPLANE_BUILD_JOBS:-2} \
    "$work/venv/bin/python" -m pip install --no-build-isolation --no-index "$work/src" >"$work/pip.log" 2>&1 ||
    { tail -50 "$work/pip.log"; fail "pip install failed"; }
rm -rf "$work/src"
[ -x "$work/venv/bin/isorender" ] || fail "pip put no isorender into the venv's bin/"
"$work/venv/bin/isorender" "$engine" --iso 80 -o "$work/pip.png" --quiet
[ "$(md5sum <"$work/pip.png")" = "$want" ] || fail "the venv's isorender image differs"
"$work/venv/bin/python" - "$engine" "$work/pip-py.png" "$work/venv" <<'PY'
import os, sys
import isoplane
engine, out, venv = sys.argv[1:]
assert isoplane.__file__.startswith(venv), isoplane.__file__
isoplane.write_png(out, isoplane.render(engine, 80))
PY
[ "$(md5sum <"$work/pip-py.png")" = "$want" ] || fail "the venv's module image differs"
"$work/venv/bin/python" -m isoplane render "$engine" --iso 80 -o "$work/pip-m.png" --quiet
[ "$(md5sum <"$work/pip-m.png")" = "$want" ] || fail "the venv's python -m isoplane render image differs"
[ -f "$user_tables/$r8" ] || fail "the pip install (no tables shipped) did not build its table in the user's folder"
echo "install_test: cmake --install and pip install work from outside the tree ($want)"
