// Builds the min-max blocks of minmax_blocks.h in one pass over the volume, slice by slice: each
// row is cut into block-wide segments (one shared voxel of overlap), and a segment's min and max
// update the one or two blocks per axis that contain its row.
#include "render/minmax_blocks.h"

#include <algorithm>
#include <cmath>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

// Blocks along one axis that contain sample s: s belongs to block s / B, and also to the
// previous block when it is that block's last (shared) sample.
inline int blocksOfSample(size_t s, size_t nblocks, size_t out[2]) {
    size_t b = s / kBlockCells;
    int n = 0;
    if (b < nblocks) out[n++] = b;
    if (s % kBlockCells == 0 && b > 0) out[n++] = b - 1;
    return n;
}

template <class T>
void fillBlocks(const T* data, const std::array<size_t, 3>& dims, MinMaxBlocks& mb) {
    const size_t X = dims[0], Y = dims[1], Z = dims[2];
    const size_t nbx = mb.blocks[0];
    std::vector<double> seg_min(nbx), seg_max(nbx);
    double gmin = HUGE_VAL, gmax = -HUGE_VAL;
    for (size_t z = 0; z < Z; ++z) {
        size_t bzs[2];
        int nbz = blocksOfSample(z, mb.blocks[2], bzs);
        for (size_t y = 0; y < Y; ++y) {
            size_t bys[2];
            int nby = blocksOfSample(y, mb.blocks[1], bys);
            const T* row = data + X * (y + Y * z);
            for (size_t bx = 0; bx < nbx; ++bx) {
                size_t x0 = bx * kBlockCells, x1 = std::min(x0 + kBlockCells, X - 1);
                T lo = row[x0], hi = row[x0];
                for (size_t x = x0 + 1; x <= x1; ++x) {
                    lo = row[x] < lo ? row[x] : lo;
                    hi = row[x] > hi ? row[x] : hi;
                }
                seg_min[bx] = double(lo);
                seg_max[bx] = double(hi);
            }
            for (int iz = 0; iz < nbz; ++iz)
                for (int iy = 0; iy < nby; ++iy) {
                    size_t base = mb.index(0, bys[iy], bzs[iz]);
                    for (size_t bx = 0; bx < nbx; ++bx) {
                        mb.min[base + bx] = std::min(mb.min[base + bx], seg_min[bx]);
                        mb.max[base + bx] = std::max(mb.max[base + bx], seg_max[bx]);
                    }
                }
            for (size_t bx = 0; bx < nbx; ++bx) {
                gmin = std::min(gmin, seg_min[bx]);
                gmax = std::max(gmax, seg_max[bx]);
            }
        }
    }
    mb.data_min = gmin;
    mb.data_max = gmax;
}

}  // namespace

MinMaxBlocks buildMinMaxBlocks(const Volume& volume) {
    if (volume.voxelCount() == 0 || volume.data == nullptr)
        throw Error("The volume '" + volume.source + "' has no samples to render.");
    MinMaxBlocks mb;
    for (int a = 0; a < 3; ++a) {
        mb.cells[a] = volume.dims[a] >= 2 ? volume.dims[a] - 1 : 0;
        mb.blocks[a] = (mb.cells[a] + kBlockCells - 1) / kBlockCells;
    }
    // A volume with a single-sample axis has no cells; its data range is still useful.
    std::array<size_t, 3> blocks_for_fill = mb.blocks;
    for (int a = 0; a < 3; ++a) mb.blocks[a] = std::max<size_t>(mb.blocks[a], 1);
    mb.min.assign(mb.count(), HUGE_VAL);
    mb.max.assign(mb.count(), -HUGE_VAL);
    switch (volume.type) {
        case ScalarType::Int8: fillBlocks(volume.as<int8_t>(), volume.dims, mb); break;
        case ScalarType::UInt8: fillBlocks(volume.as<uint8_t>(), volume.dims, mb); break;
        case ScalarType::Int16: fillBlocks(volume.as<int16_t>(), volume.dims, mb); break;
        case ScalarType::UInt16: fillBlocks(volume.as<uint16_t>(), volume.dims, mb); break;
        case ScalarType::Int32: fillBlocks(volume.as<int32_t>(), volume.dims, mb); break;
        case ScalarType::UInt32: fillBlocks(volume.as<uint32_t>(), volume.dims, mb); break;
        case ScalarType::Float32: fillBlocks(volume.as<float>(), volume.dims, mb); break;
        case ScalarType::Float64: fillBlocks(volume.as<double>(), volume.dims, mb); break;
    }
    if (blocks_for_fill != mb.blocks) {
        mb.blocks = blocks_for_fill;
        mb.min.clear();
        mb.max.clear();
    }
    return mb;
}

}  // namespace isoplane
