#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# package_test.sh SOURCE_DIR TABLEGEN TABLEAUDIT CC CXX VERSION (see CMakeLists.txt). Everything
# happens in a temporary folder; the consumer sees the install prefix and nothing of this tree.
# Under pipefail no reader here may stop before its writer is done (grep -q, head): a writer killed
# by SIGPIPE would fail the test at random, so output is captured first and matched afterwards.
set -euo pipefail
src=$1 tablegen=$2 tableaudit=$3 cc=$4 cxx=$5 version=$6
soversion=${version%.*}  # SONAME major.minor while the version is 0.x
work=$(mktemp -d /tmp/isoplane-package-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "package_test: $*" >&2; exit 1; }
step() { echo "== $*"; }

"$tablegen" --r 4 --method edge-crossings --out "$work/tables" >/dev/null
table=$work/tables/isoplane-r4-edge-crossings-exact48-L1.5.iptab
[ -f "$table" ] || fail "tablegen wrote no $table"
tuples=("0 0 0 0 0 0 0 3" "1 2 3 0 1 2 3 0" "3 3 3 3 3 3 3 0" "0 1 0 1 2 3 2 1" "2 2 2 2 2 2 2 2")

# The runtime-only build must not look for anything beyond zstd: the other packages are disabled.
no_deps=()
for p in Eigen3 Ceres HDF5 PNG ZLIB Catch2; do no_deps+=("-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON"); done

for kind in static shared; do
    shared=OFF
    [ "$kind" = shared ] && shared=ON
    build=$work/$kind/build prefix=$work/$kind/prefix examples=$work/$kind/examples
    step "$kind: configure, build and install a runtime-only isoplane"
    cmake -S "$src" -B "$build" -DISOPLANE_RUNTIME_ONLY=ON -DBUILD_SHARED_LIBS=$shared \
        -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
        -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" "${no_deps[@]}" >"$work/$kind-configure.log" 2>&1 ||
        { cat "$work/$kind-configure.log"; fail "$kind: the runtime-only configuration failed"; }
    cmake --build "$build" -j2 >"$work/$kind-build.log" 2>&1 || { cat "$work/$kind-build.log"; fail "$kind: build failed"; }
    cmake --install "$build" >/dev/null
    for h in isoplane.h isoplane_c.h isoplane_export.h isoplane_version.h; do
        [ -f "$prefix/include/isoplane/$h" ] || fail "$kind: include/isoplane/$h not installed"
    done

    if [ $kind = shared ]; then
        lib=$prefix/lib/libisoplane.so.$version
        [ -f "$lib" ] || fail "no $lib"
        soname=$(readelf -d "$lib" | sed -n 's/.*SONAME.*\[\(.*\)\].*/\1/p')
        [ "$soname" = "libisoplane.so.$soversion" ] || fail "SONAME is '$soname', not libisoplane.so.$soversion"
        # Hidden visibility: the internals stay inside the library.
        exported=$(nm -DC --defined-only "$lib")
        internal=$(grep -cE ' isoplane::(PaperIndexer|openTableFile|crc32|TableImpl|symmetr)' <<<"$exported" || true)
        [ "$internal" = 0 ] || fail "the shared library exports $internal internal symbols"
        grep -q 'isoplane_table_lookup_batch' <<<"$exported" || fail "the C API is not exported"
    else
        [ -f "$prefix/lib/libisoplane.a" ] || fail "no libisoplane.a"
    fi

    step "$kind: build examples/ against the prefix with find_package(isoplane $soversion)"
    cmake -S "$src/examples" -B "$examples" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
        >"$work/$kind-examples.log" 2>&1 || { cat "$work/$kind-examples.log"; fail "$kind: examples configure failed"; }
    cmake --build "$examples" -j2 >>"$work/$kind-examples.log" 2>&1 ||
        { cat "$work/$kind-examples.log"; fail "$kind: examples build failed"; }

    step "$kind: examples/c_only, a project(... LANGUAGES C) with no C++ compiler, links isoplane::runtime"
    c_only=$work/$kind/c_only
    cmake -S "$src/examples/c_only" -B "$c_only" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER=/nonexistent/c++ \
        >"$work/$kind-c-only.log" 2>&1 || { cat "$work/$kind-c-only.log"; fail "$kind: the C-only project's configure failed"; }
    cmake --build "$c_only" --verbose >>"$work/$kind-c-only.log" 2>&1 ||
        { cat "$work/$kind-c-only.log"; fail "$kind: the C-only project does not link isoplane::runtime"; }
    c_link=$(grep -E -- "-o lookup_c_only( |$)" "$work/$kind-c-only.log" || true)
    [[ $c_link == "$cc "* ]] || fail "$kind: lookup_c_only was not linked by the C compiler $cc: $c_link"

    step "$kind: pkg-config --cflags --libs isoplane builds the C example"
    pc_flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs isoplane)
    [ "$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --modversion isoplane)" = "$version" ] || fail "pkg-config version"
    # shellcheck disable=SC2086
    "$cc" -std=c99 -Wall -Wextra -Werror "$src/examples/lookup.c" -o "$work/$kind/lookup_pkgconfig" $pc_flags \
        -Wl,-rpath,"$prefix/lib" || fail "$kind: the C example does not build with pkg-config's flags ($pc_flags)"

    step "$kind: the examples agree with each other and with tableaudit"
    for t in "${tuples[@]}"; do
        # shellcheck disable=SC2086
        a=$("$examples/lookup_cpp" "$table" $t) || fail "$kind: lookup_cpp failed on $t"
        # shellcheck disable=SC2086
        b=$("$examples/lookup_c" "$table" $t) || fail "$kind: lookup_c failed on $t"
        # shellcheck disable=SC2086
        c=$("$work/$kind/lookup_pkgconfig" "$table" $t) || fail "$kind: the pkg-config build failed on $t"
        # shellcheck disable=SC2086
        d=$("$c_only/lookup_c_only" "$table" $t) || fail "$kind: lookup_c_only failed on $t"
        [ "$a" = "$b" ] && [ "$a" = "$c" ] && [ "$a" = "$d" ] ||
            fail "$kind: the examples disagree on $t:"$'\n'"$a"$'\n'"$b"$'\n'"$c"$'\n'"$d"
        first_line=${a%%$'\n'*}
        [[ $first_line == "isoplane $version r 4 level 1.5 edge-crossings exact48"* ]] || fail "$kind: info line: $a"
        got=$(sed -n 2p <<<"$a" | awk '{print $4, $6, $7, $8}')
        want=$(echo "$t" | "$tableaudit" lookup "$table" | awk '{print $1, $2, $3, $4}')
        [ "$got" = "$want" ] || fail "$kind: $t gives '$got', tableaudit '$want'"
    done
    # An error crosses the library boundary as isoplane::Error (C++) and as text (C).
    if "$examples/lookup_cpp" "$work/missing.iptab" 0 0 0 0 0 0 0 0 2>"$work/err"; then fail "opened a missing file"; fi
    grep -q "missing.iptab" "$work/err" || fail "$kind: C++ error message: $(cat "$work/err")"
    if "$examples/lookup_c" "$work/missing.iptab" 0 0 0 0 0 0 0 0 2>"$work/err"; then fail "opened a missing file"; fi
    grep -q "missing.iptab" "$work/err" || fail "$kind: C error message: $(cat "$work/err")"
    if [ $kind = shared ]; then
        needed=$(readelf -d "$examples/lookup_c")
        grep -q "NEEDED.*libisoplane.so.$soversion" <<<"$needed" || fail "lookup_c does not use the shared library"
        needed=$(readelf -d "$c_only/lookup_c_only")
        grep -q "NEEDED.*libisoplane.so.$soversion" <<<"$needed" || fail "lookup_c_only does not use the shared library"
    fi
done
echo "package_test: static and shared packages work, from C++, C and a C-only project"
