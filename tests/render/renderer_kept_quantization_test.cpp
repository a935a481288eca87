// SPDX-License-Identifier: BSD-3-Clause
// Kept surface cells (RenderOptions::keep_surface_cells) hold quantized tuples, so they belong to
// one quantization: a renderer that keeps them, given a sequence of scale windows and clamp steps
// (each with a new view), draws every image as a renderer that keeps nothing, bit for bit
// (Marschner-Lobb: float samples in [0, 1], quantized into a copy).
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

struct Quantization {
    QuantMode mode;
    double lo, hi, step;
};

}  // namespace

TEST_CASE("kept cells follow every change of the scale window and the clamp step", "[surface_cells]") {
    const Volume ml = makeMarschnerLobbVolume(36);
    const std::vector<Quantization> sequence = {
        {QuantMode::Scale, 0, 1, 1},       {QuantMode::Scale, 0.1, 1, 1},     {QuantMode::Scale, 0.1, 0.8, 1},
        {QuantMode::Scale, 0.4, 0.6, 1},   {QuantMode::Scale, 0.4, 0.6, 1},   {QuantMode::Clamp, 0, 0, 0.05},
        {QuantMode::Clamp, 0, 0, 0.02},    {QuantMode::Clamp, 0, 0, 0.02},    {QuantMode::Scale, 0, 1, 1},
    };
    for (CompositeMode composite : {CompositeMode::Coverage, CompositeMode::Add}) {
        Renderer kept(ml);
        RenderOptions opt;
        opt.iso = kMarschnerLobbLevel;
        opt.composite = composite;
        opt.threads = 2;
        opt.view.azimuth_deg = 40, opt.view.elevation_deg = 30;
        int reused = 0;
        for (size_t k = 0; k < sequence.size(); ++k) {
            const Quantization& q = sequence[k];
            opt.quant = q.mode;
            opt.window_lo = q.lo, opt.window_hi = q.hi, opt.clamp_step = q.step;
            opt.view.azimuth_deg += 11;
            opt.keep_surface_cells = true;
            RenderStats st;
            const Image a = kept.render(testTable(), opt, &st);
            opt.keep_surface_cells = false;
            Renderer fresh(ml);
            const Image b = fresh.render(testTable(), opt);
            INFO(compositeModeName(composite) << ", step " << k);
            CHECK(sameImage(a, b));
            reused += std::string(st.surface_cells_kept) == "reused";
        }
        CHECK(reused == 2);  // the repeated windows and steps only
    }
}
