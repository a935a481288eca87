// SPDX-License-Identifier: BSD-3-Clause
// The Renderer's names, construction, blocks and statistics; one render itself (building the
// frame plan and running the traversal) is in render/plan/render_frame.cpp.
#include "render/renderer.h"

#include <array>
#include <cstdio>
#include <memory>
#include <string>

// The kept state's types, complete for the destructor.
#include "render/schedule.h"
#include "render/surface_cells.h"

namespace isoplane {

RenderOptions inStoredUnits(const Volume& volume, const RenderOptions& opt) {
    if (!volume.scaled()) return opt;
    RenderOptions s = opt;
    s.iso = volume.storedValue(opt.iso);
    s.window_lo = volume.storedValue(opt.window_lo);
    s.window_hi = volume.storedValue(opt.window_hi);
    s.clamp_step = opt.clamp_step / volume.value_scale;
    return s;
}

const char* normalSourceName(NormalSource n) {
    return n == NormalSource::Table ? "table" : n == NormalSource::Gradient ? "gradient" : "central";
}
bool parseNormalSource(const std::string& name, NormalSource* out) {
    for (NormalSource n : {NormalSource::Table, NormalSource::Gradient, NormalSource::Central})
        if (name == normalSourceName(n)) return *out = n, true;
    return false;
}

Renderer::Renderer(const Volume& volume) : volume_(volume) {}
Renderer::Renderer(const Volume& volume, const VolumePart& part) : volume_(volume), has_part_(true), part_(part) {
    for (int a = 0; a < 3; ++a) {
        const size_t lo = part.cell_lo[a], hi = part.cell_hi[a], o = part.origin[a];
        if (!(lo < hi && hi < part.full_dims[a] && o <= lo && hi < o + volume.dims[a] &&
              o + volume.dims[a] <= part.full_dims[a]))
            throw Error("The part of '" + volume.source + "' to render does not fit its samples or the whole volume.");
        if (lo % kBlockCells != 0)
            throw Error("The part of '" + volume.source + "' to render does not start on a block boundary.");
    }
}
Renderer::~Renderer() = default;

const MinMaxBlocks& Renderer::blocks(int threads) {
    if (!blocks_) {
        if (has_part_) {
            std::array<size_t, 3> first, cells;
            for (int a = 0; a < 3; ++a)
                first[a] = part_.cell_lo[a] - part_.origin[a], cells[a] = part_.cell_hi[a] - part_.cell_lo[a];
            blocks_ = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume_, first, cells, threads));
        } else {
            blocks_ = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume_, threads));
        }
    }
    return *blocks_;
}

Image Renderer::render(const Table& table, const RenderOptions& opt, RenderStats* stats_out) {
    Image image;
    render(table, opt, image, stats_out);
    return image;
}

}  // namespace isoplane
