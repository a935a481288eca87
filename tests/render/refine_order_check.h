// SPDX-License-Identifier: BSD-3-Clause
// The check of refinement's sub-cell order shared by renderer_refine_order_test.cpp and
// renderer_refine_order_spacing_test.cpp: a volume of one cell, refined, is rendered with its pixel
// changes recorded; the sub-cells' fragments are then made again from their definition (the
// trilinear lattice of the cell, each sub-cell quantized with its own range, looked up, its plane
// offset, its marker shifted by subcellShift) and united in visibility order (for each axis the
// half nearer the eye first, z outermost, x innermost): every pixel must see the same sequence of
// newly covered sub-samples as the render recorded.
#pragma once

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "formats/volume/volume.h"
#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "render/partial_image.h"
#include "render/camera/projection_table.h"
#include "render/quantize.h"
#include "render/renderer.h"
#include "runtime/table_reader.h"
#include "tablegen/entry_error.h"
#include "tablegen/generate.h"

namespace isoplane {
namespace refine_order_check {

// The r = 4 exact48 table with its entry-error section, generated once.
inline const Table& tableWithErrors() {
    static std::unique_ptr<Table> table;
    if (!table) {
        const std::string dir = "render-refine-order-" + std::to_string(::getpid());
        ::mkdir(dir.c_str(), 0755);
        const std::string path = dir + "/t.iptab", with_errors = dir + "/t.errors.iptab";
        generateTableFile(path, Scheme::Exact48, 4, Method::EdgeCrossings, 1.5, 0, 2);
        {
            const OpenedTableFile opened = openTableFile(path, Verify::Full);
            TableErrorOptions options;
            options.subdivision = 8;
            options.plane_fit_sample = 0;
            options.threads = 2;
            writeTableWithErrors(opened, computeTableErrors(opened, options), kEntryErrorColumns, with_errors, 0);
        }
        table = std::make_unique<Table>(Table::open(with_errors));
        ::unlink(path.c_str()), ::unlink(with_errors.c_str()), ::rmdir(dir.c_str());
    }
    return *table;
}

using PixelSequences = std::map<uint32_t, std::vector<uint32_t>>;  // pixel -> added masks in order

// The sub-cells' fragments of the cell with samples s (vertex i = 4x + 2y + z), united in
// visibility order, as per-pixel sequences of newly covered sub-samples.
inline PixelSequences expectedSequences(const uint8_t s[8], double iso, const Table& table, const Camera& cam,
                                 const std::array<double, 3>& spacing, int* drawn) {
    const CellProjection P = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    const CoverageView cell_view = makeCoverageView(cam, spacing, P), view = makeSubcellView(cell_view, P.K);
    const double fu_d = std::floor(P.marker0[0]), fv_d = std::floor(P.marker0[1]);
    const int fu = int(fu_d), fv = int(fv_d);
    const float frac_u = float(P.marker0[0] - fu_d), frac_v = float(P.marker0[1] - fv_d);
    float v[8];
    for (int i = 0; i < 8; ++i) v[i] = float(s[i]) - float(s[0]);
    const float iso_rel = float(iso - double(s[0]));
    float lattice[3][3][3];
    for (int ix = 0; ix < 3; ++ix)
        for (int iy = 0; iy < 3; ++iy)
            for (int iz = 0; iz < 3; ++iz) {
                const float x = 0.5f * ix, y = 0.5f * iy, z = 0.5f * iz;
                const float c00 = v[0] + (v[4] - v[0]) * x, c01 = v[1] + (v[5] - v[1]) * x;
                const float c10 = v[2] + (v[6] - v[2]) * x, c11 = v[3] + (v[7] - v[3]) * x;
                const float c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
                lattice[ix][iy][iz] = c0 + (c1 - c0) * z;
            }
    std::vector<uint16_t> had(size_t(cam.width) * size_t(cam.height), 0);
    PixelSequences out;
    *drawn = 0;
    const int clip[4] = {-fu, cam.width - 1 - fu, -fv, cam.height - 1 - fv};
    for (int zi = 0; zi < 2; ++zi)
        for (int yi = 0; yi < 2; ++yi)
            for (int xi = 0; xi < 2; ++xi) {
                // The half nearer the eye first: the eye looks along d.
                const int o[3] = {cam.d[0] >= 0 ? xi : 1 - xi, cam.d[1] >= 0 ? yi : 1 - yi, cam.d[2] >= 0 ? zi : 1 - zi};
                float sv[8], rel[8];
                double sd[8];
                bool above = false, below = false;
                for (int i = 0; i < 8; ++i) {
                    sv[i] = lattice[o[0] + ((i >> 2) & 1)][o[1] + ((i >> 1) & 1)][o[2] + (i & 1)];
                    sd[i] = sv[i];
                    above |= sv[i] > iso_rel, below |= !(sv[i] > iso_rel);
                }
                if (!(above && below)) continue;
                uint8_t q[8];
                quantizeCell(sd, iso_rel, table.level(), table.range(), int(std::floor(table.level())), q);
                const LookupResult found = table.lookupFull(q);
                const float* n = found.plane.normal;
                if ((found.flags & kFlagMissing) || !(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f)) continue;
                if (!(n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2] > 0)) continue;
                FragmentShape shape;
                if (!makeFragmentShape(view, n, q, table.level(), &shape)) continue;
                for (int i = 0; i < 8; ++i) rel[i] = sv[i] - sv[0];
                const float rho = planeOffset(shape, rel, iso_rel - sv[0]);
                const std::array<float, 2> shift = subcellShift(cell_view, o[0], o[1], o[2]);
                int rect[4];
                ++*drawn;
                forFragmentMasks(view, shape, rho, P.K, frac_u + shift[0], frac_v + shift[1], clip, rect,
                                 [&](int rr, int cc, uint32_t m) {
                                     const uint32_t p = uint32_t((fv + rr) * cam.width + (fu + cc));
                                     const uint32_t added = m & ~uint32_t(had[p]);
                                     if (!added) return;
                                     had[p] = uint16_t(had[p] | added);
                                     out[p].push_back(added);
                                 });
            }
    return out;
}

// Random one-cell volumes of this spacing, seen from random azimuths at elevation `elevation`, or
// with axis-aligned views (a zero component of the view direction) when `axis_aligned`.
inline void checkOrder(double elevation, const std::array<double, 3>& spacing = {1, 1, 1}, bool axis_aligned = false) {
    const Table& table = tableWithErrors();
    std::mt19937 rng(13);
    std::uniform_int_distribution<int> sample(0, 255);
    int cells_checked = 0, multi = 0, nonempty = 0;
    for (int trial = 0; trial < 200 && cells_checked < 40; ++trial) {
        uint8_t s[8];  // vertex i = 4x + 2y + z
        for (uint8_t& x : s) x = uint8_t(sample(rng));
        std::vector<uint8_t> samples(8);
        for (int i = 0; i < 8; ++i) samples[size_t(((i >> 2) & 1) + 2 * ((i >> 1) & 1) + 4 * (i & 1))] = s[i];
        Volume vol;
        vol.dims = {2, 2, 2};
        vol.spacing = spacing;
        vol.type = ScalarType::UInt8;
        auto owner = std::make_shared<std::vector<uint8_t>>(samples);
        vol.data = owner->data();
        vol.owner = owner;
        RenderOptions opt;
        opt.iso = 127.5;
        opt.refine = 0;
        opt.threads = 1;
        opt.view.azimuth_deg = axis_aligned ? 90.0 * (trial % 4) : 360.0 * trial / 23.0;
        opt.view.elevation_deg = axis_aligned ? (trial % 8 < 4 ? elevation : 0) : trial % 2 ? elevation : elevation / 3;
        opt.view.scale = 6.0 / std::max(spacing[0], std::max(spacing[1], spacing[2]));
        Renderer renderer(vol);
        Image image;
        RenderStats st;
        std::vector<std::vector<PixelEvent>> events;
        renderer.render(table, opt, image, &st, &events);
        if (st.cells_refined == 0) continue;
        PixelSequences got;
        for (const auto& band : events)
            for (const PixelEvent& e : band) got[e.pixel].push_back(e.amount);
        int drawn = 0;
        const Camera cam = makeCamera(opt.view, vol.dims, vol.spacing);
        REQUIRE(cam.width == image.width);
        const PixelSequences want = expectedSequences(s, opt.iso, table, cam, vol.spacing, &drawn);
        INFO("trial " << trial << ", sub-cells drawn " << drawn);
        CHECK(got == want);
        nonempty += !want.empty();
        ++cells_checked;
        multi += drawn >= 2;
    }
    CHECK(cells_checked >= 20);
    CHECK(multi >= 10);
    CHECK(nonempty >= 20);
}

}  // namespace refine_order_check
}  // namespace isoplane
