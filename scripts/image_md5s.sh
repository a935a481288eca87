#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Prints one line "NAME MD5" for every image of a fixed set of scenes, rendered by the build in
# BUILD (default build/): the float RGBA raw outputs, so any change of any pixel shows. Run it on
# two builds and diff the outputs to show that a change keeps every image:
#   bash scripts/image_md5s.sh build-old > old.txt; bash scripts/image_md5s.sh build > new.txt
#   diff old.txt new.txt
# Scenes: the 512^3 sphere turntable in both pipelines, the engine with --refine, the bonsai with
# each normal source and quantization mode, isorender-mpi on 1 to 4 processes (when mpirun is
# there), and the Python module (when it was built).
set -euo pipefail
build=${1:-build}
data=${ISOPLANE_DATA:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
bin=$build/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ISOPLANE_TABLES=$work/tables
mkdir -p "$ISOPLANE_TABLES"

sums() {  # NAME-PREFIX FILES...
    local prefix=$1; shift
    local f
    for f in "$@"; do
        local line
        line=$(md5sum "$f")
        echo "$prefix$(basename "$f" .raw) ${line%% *}"
    done
}

render() {  # NAME ARGS...
    local name=$1; shift
    "$bin/isorender" "$@" --quiet --threads 2 -o "$work/$name.png" --raw-out "$work/$name.raw"
    sums "" "$work/$name.raw"
}

# The sphere turntable (kept surface cells across views), both pipelines.
for pipeline in default paper; do
    extra=()
    [[ $pipeline == paper ]] && extra=(--paper)
    "$bin/isorender" builtin:sphere:512 --iso 0.5 --turntable 8 "${extra[@]}" --quiet --threads 2 \
        -o "$work/sphere-$pipeline-%d.png" --raw-out "$work/sphere-$pipeline-%d.raw"
    sums "" "$work"/sphere-$pipeline-?.raw
done

# The engine with refinement: a table with the entry-errors section.
"$bin/tableerror" "$(dirname "$0")/../tables/generated/isoplane-r8-edge-crossings-exact48-L3.5.iptab" \
    --samples 64 --write "$work/r8-errors.iptab" --quiet > /dev/null
render engine-refine "$data/engine/engine.nhdr" --iso 80 --table "$work/r8-errors.iptab" --refine 0.02
render engine-refine-paper "$data/engine/engine.nhdr" --iso 80 --table "$work/r8-errors.iptab" --refine 0.02 \
    --composite coverage --normals table

# The bonsai with each normal source and quantization mode, and the paper's pipeline.
for normals in table gradient central; do
    render "bonsai-$normals" "$data/bonsai/bonsai.nhdr" --iso 40 --normals "$normals" --view 40,25
done
for quant in clamp scale; do
    render "bonsai-$quant" "$data/bonsai/bonsai.nhdr" --iso 40 --quant "$quant" --view 40,25
done
render bonsai-paper "$data/bonsai/bonsai.nhdr" --iso 40 --paper --view 40,25 --r 5
render headsq-scale "$data/headsq/headsq.nhdr" --iso 1150 --scale 3 --light 1,1,-1,0.9,0.8,0.7 --light -1,0,0,0.2,0.3,0.5

# MPI on 1 to 4 processes.
if command -v mpirun > /dev/null && [[ -x $bin/isorender-mpi ]]; then
    [[ $(id -u) == 0 ]] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    for n in 1 2 3 4; do
        for pipeline in default paper; do
            extra=()
            [[ $pipeline == paper ]] && extra=(--paper)
            mpirun --oversubscribe -np "$n" "$bin/isorender-mpi" "$data/engine/engine.nhdr" --iso 80 "${extra[@]}" \
                --quiet --threads 1 -o "$work/mpi-$n-$pipeline.png" --raw-out "$work/mpi-$n-$pipeline.raw" \
                > /dev/null 2>&1
            sums "" "$work/mpi-$n-$pipeline.raw"
        done
    done
fi

# The Python module.
if [[ -d $build/python/isoplane ]]; then
    PYTHONPATH=$build/python /usr/bin/python3 - "$data" <<'EOF'
import hashlib, sys
import isoplane
data = sys.argv[1]
import numpy
vol = isoplane.Volume(f"{data}/engine/engine.nhdr")
for name, kw in [("python-engine", {}), ("python-engine-paper", {"paper": True})]:
    img = isoplane.render(vol, 80, view=(30, 20), threads=2, **kw)
    print(name, hashlib.md5(numpy.ascontiguousarray(img).tobytes()).hexdigest())
EOF
fi
