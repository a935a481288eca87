// SPDX-License-Identifier: BSD-3-Clause
// A traversal set up by hand for the units of render/cpu/: the corner ball (ball_volume.h) in cell
// mode with the r = 8 edge-crossings table, the paper's 'add' operator and table normals, every
// block in visibility order for one view, occlusion off. Tests change fields of t before use.
#pragma once

#include <atomic>
#include <cmath>
#include <memory>
#include <vector>

#include "render/minmax_blocks.h"
#include "render/camera/projection_table.h"
#include "render/schedule.h"
#include "render/traversal.h"
#include "tests/render/ball_volume.h"
#include "tests/render/test_tables.h"

namespace isoplane_test {

struct CpuScene {
    const isoplane::Volume& volume = cornerBallVolume();
    isoplane::Camera camera;
    isoplane::CellProjection projection;
    isoplane::MinMaxBlocks blocks;
    isoplane::CellQuantLut cell_lut;
    std::unique_ptr<isoplane::IntensityTable> intensity;
    std::unique_ptr<std::atomic<uint64_t>[]> touched;
    std::vector<uint8_t> finished;
    isoplane::Traversal t;
    isoplane::Image image;

    explicit CpuScene(const isoplane::ViewSpec& view = isoplane::ViewSpec()) {
        using namespace isoplane;
        const Table& table = testTable(8);
        camera = makeCamera(view, volume.dims, volume.spacing);
        projection = buildCellProjection(camera, volume.spacing);
        blocks = buildMinMaxBlocks(volume);
        const double iso = kBallLevel;
        cell_lut = buildCellQuantLut(iso, table.level(), 8);
        intensity = std::make_unique<IntensityTable>(8, Lighting(), camera.d);
        intensity->prepare(Lighting(), camera.d, &table);
        touched.reset(new std::atomic<uint64_t>[table.info().entries / 64 + 1]());
        image = Image(camera.width, camera.height);
        t.dims = volume.dims;
        t.cell_origin = blocks.origin;
        for (int a = 0; a < 3; ++a) t.cell_end[a] = blocks.origin[a] + blocks.cells[a];
        t.data = volume.data;
        t.type = ScalarType::UInt8;
        t.cell_quant = true;
        t.cell_lut = &cell_lut;
        t.threshold_u8 = 127;  // v > 127 exactly when v > 127.5 for uint8 samples
        t.iso = iso;
        t.level = table.level();
        t.r = 8;
        t.below_max = int(std::floor(table.level()));
        t.table = &table;
        t.intensity = intensity.get();
        t.projection = &projection;
        t.width = camera.width, t.height = camera.height;
        t.d = camera.d;
        t.inv_spacing = {1, 1, 1};
        t.occlusion = false;
        t.entries_touched = touched.get();
        t.blocks = orderBlocks(blocks, projection, visibilityOrder(camera), nullptr);
    }

    // Occlusion on, with a finished-pixel map of the image's size, all open.
    void useOcclusion() {
        t.occlusion = true;
        t.finished_stride = (size_t(camera.width) + 16 + 15) / 16 * 16;
        finished.assign(t.finished_stride * size_t(camera.height), 0);
        t.finished = finished.data();
    }

    // The number of cells of the volume with samples on both sides of the isovalue, counted here
    // without the renderer's code.
    size_t surfaceCellCount() const {
        const size_t X = volume.dims[0], Y = volume.dims[1], Z = volume.dims[2];
        const uint8_t* v = static_cast<const uint8_t*>(volume.data);
        size_t n = 0;
        for (size_t z = 0; z + 1 < Z; ++z)
            for (size_t y = 0; y + 1 < Y; ++y)
                for (size_t x = 0; x + 1 < X; ++x) {
                    bool above = false, below = false;
                    for (int k = 0; k < 8; ++k) {
                        const double s = v[(x + (k >> 2 & 1)) + X * ((y + (k >> 1 & 1)) + Y * (z + (k & 1)))];
                        (s > kBallLevel ? above : below) = true;
                    }
                    n += above && below;
                }
        return n;
    }
};

}  // namespace isoplane_test
