#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Prints one line per perspective scene and thread count: the raw float image's md5 and the
# entry counters of --stats (distinct_entries, cells_composited, backfacing_cells), then the md5
# of a kept and a rescanned perspective turntable, for the build in BUILD (default build/). Run
# it on two builds and diff the outputs to show that a change keeps every perspective image and
# counts its entries as before:
#   bash scripts/perspective_md5s.sh build-old > old.txt; bash scripts/perspective_md5s.sh build > new.txt
#   diff old.txt new.txt
# The distinct-entry counts depend on the thread count (each band makes its own), not on the run.
set -euo pipefail
build=${1:-build}
data=${ISOPLANE_DATA:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
bin=$build/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ISOPLANE_TABLES=${ISOPLANE_TABLES:-$work/tables}
mkdir -p "$ISOPLANE_TABLES"
engine=$data/engine/engine.nhdr

counters() {  # the --stats line's entry counters
    /usr/bin/env python3 -c '
import json, sys
for line in sys.stdin:
    if line.startswith("{"):
        d = json.loads(line)
        print(d["distinct_entries"], d["cells_composited"], d["backfacing_cells"])'
}

scene=0
render() {  # ARGS...
    scene=$((scene + 1))
    local threads
    for threads in 1 2; do
        local stats
        stats=$("$bin/isorender" "$@" --threads "$threads" --quiet --stats -o "$work/a.png" --raw-out "$work/a.raw" | counters)
        echo "scene$scene threads$threads $(md5sum < "$work/a.raw" | cut -c1-32) $stats"
    done
}

render "$engine" --iso 80 --size 512x512 --eye 520,355,250 --look-at 127.5,127.5,63.5 --fov 40
render "$engine" --iso 80 --size 400x300 --eye 127,100,60 --look-at 200,200,60 --fov 70
render "$engine" --iso 80 --size 300x300 --eye 127,100,60 --look-at 200,200,60 --fov 70 --normals table
render "$engine" --iso 80 --size 300x300 --eye 127,100,60 --look-at 200,200,60 --fov 70 --normals gradient
render builtin:sphere:256 --iso 127.5 --size 512x512 --eye 600,420,320 --look-at 127.5,127.5,127.5 --fov 35
render builtin:sphere:256 --iso 127.5 --size 256x256 --eye 127.5,127.5,127.5 --look-at 255,200,127.5 --fov 90
render builtin:sphere:128 --iso 127.5 --size 256x256 --eye 300,200,150 --look-at 63.5,63.5,63.5 --fov 20
render "$data/bonsai/bonsai.nhdr" --iso 40 --size 400x400 --eye 300,400,350 --look-at 127.5,127.5,127.5 --fov 40
render "$data/headsq/headsq.nhdr" --iso 1150 --size 300x300 --eye 300,-200,150 --look-at 127.5,127.5,46 --fov 40

for mode in kept rescan; do
    extra=()
    [[ $mode == rescan ]] && extra=(--rescan)
    for threads in 1 2; do
        rm -rf "$work/turn" && mkdir "$work/turn"
        "$bin/isorender" "$engine" --iso 80 --size 300x300 --eye 400,300,200 --look-at 127.5,127.5,63.5 --fov 30 \
            --turntable 4 "${extra[@]}" --threads "$threads" --quiet -o "$work/turn/f%d.png" --raw-out "$work/turn/f%d.raw"
        echo "turntable-$mode threads$threads $(cat "$work/turn"/f*.raw | md5sum | cut -c1-32)"
    done
done
