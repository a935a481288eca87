// SPDX-License-Identifier: BSD-3-Clause
// The caps of a cut-away (render/cutaway_caps.cpp): whatever the tiles, quadrants and material
// maps decide at once, every capped sub-sample is one in an entry face whose entry point's
// trilinear interpolant is above the level, and every such sub-sample is capped; the rows drawn
// as one band or as many give the same masks and colours.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/camera/camera.h"
#include "render/cutaway.h"
#include "tests/render/cut_scenes.h"

using namespace isoplane;

namespace {

// The interpolant of uint8 samples at index point q, clamped into the volume, in the
// operations' order of the caps' own.
double interpolant(const uint8_t* data, const std::array<size_t, 3>& dims, const double q[3]) {
    size_t i0[3];
    double f[3];
    for (int k = 0; k < 3; ++k) {
        const double x = std::clamp(q[k], 0.0, double(dims[size_t(k)] - 1));
        i0[k] = std::min(size_t(x), dims[size_t(k)] - 2);
        f[k] = x - double(i0[k]);
    }
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const uint8_t* p = data + i0[0] + X * i0[1] + XY * i0[2];
    auto v = [&](size_t off) { return double(p[off]); };
    const double c00 = v(0) + f[0] * (v(1) - v(0)), c10 = v(X) + f[0] * (v(X + 1) - v(X));
    const double c01 = v(XY) + f[0] * (v(XY + 1) - v(XY)), c11 = v(XY + X) + f[0] * (v(XY + X + 1) - v(XY + X));
    const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

// Per pixel, the sub-samples of any entry face whose entry point is in material.
std::vector<uint16_t> expectedCaps(const KeptRegion& region, const Volume& vol, const Camera& cam) {
    std::vector<uint16_t> caps(size_t(cam.width) * size_t(cam.height), 0);
    const auto* data = static_cast<const uint8_t*>(vol.data);
    for (int row = 0; row < cam.height; ++row)
        for (int col = 0; col < cam.width; ++col)
            for (const EntryFace& f : region.faces) {
                const uint32_t in_face = faceMask(f, col, row);
                for (int bit = 0; bit < 16; ++bit) {
                    if (!(in_face >> bit & 1)) continue;
                    const double x = col + (2 * (bit & 3) + 1) * 0.125, y = row + (2 * (bit >> 2) + 1) * 0.125;
                    const double q[3] = {f.entry[0].at(x, y), f.entry[1].at(x, y), f.entry[2].at(x, y)};
                    if (interpolant(data, vol.dims, q) > kSphereLevel)
                        caps[size_t(row) * size_t(cam.width) + size_t(col)] |= uint16_t(1u << bit);
                }
            }
    return caps;
}

struct Drawn {
    std::vector<float> rgba;
    std::vector<uint16_t> coverage;
};

// The caps of rows [0, height) drawn in bands of band_rows rows.
Drawn drawInBands(const KeptRegion& region, const Volume& vol, const Camera& cam, int band_rows) {
    Drawn d;
    d.rgba.assign(4 * size_t(cam.width) * size_t(cam.height), 0.0f);
    d.coverage.assign(size_t(cam.width) * size_t(cam.height), 0);
    CapSamples s;
    s.data = vol.data, s.type = vol.type, s.dims = vol.dims, s.iso = kSphereLevel;
    CapTarget target;
    target.width = cam.width, target.rgba = d.rgba.data(), target.coverage = d.coverage.data();
    for (int row = 0; row < cam.height; row += band_rows)
        drawCaps(region, s, row, std::min(cam.height, row + band_rows), target, nullptr);
    return d;
}

}  // namespace

TEST_CASE("cutaway caps: the capped sub-samples are those whose entry point is in material") {
    const Volume vol = makeSphereVolume(64);
    struct Scene {
        Cutaway cut;
        double azimuth, elevation;
    };
    // Crop faces on sample planes and between them, an axis-aligned and an oblique clip plane,
    // seen from above, below and behind.
    const std::vector<Scene> scenes = {{crop(5, 50, 10, 57.5, 0, 35), 30, 20},
                                       {crop(5, 50, 10, 57.5, 0, 35), 200, -30},
                                       {crop(10, 58, 0, 40, 0, 63), 200, -30},
                                       {crop(20, 63, 20, 63, 0, 32), 100, 60},
                                       {clip(1, 0, 0, 30), 30, 20},
                                       {clip(0.6, 0.5, 0.62, 40), 30, 20}};
    for (const Scene& sc : scenes) {
        Cutaway cut = sc.cut;
        cut.cap = true;
        KeptRegion region = makeKeptRegion(cut, vol.dims, vol.spacing);
        ViewSpec view;
        view.azimuth_deg = sc.azimuth, view.elevation_deg = sc.elevation;
        const Camera cam = makeCamera(view, vol.dims, vol.spacing);
        planEntryFaces(region, cam);
        shadeCaps(region, Lighting(), cam.d);
        const std::vector<uint16_t> expected = expectedCaps(region, vol, cam);
        const Drawn whole = drawInBands(region, vol, cam, cam.height);
        size_t capped = 0, partial = 0, differing = 0;
        for (size_t p = 0; p < expected.size(); ++p) {
            capped += expected[p] != 0, partial += expected[p] != 0 && expected[p] != 0xFFFF;
            differing += whole.coverage[p] != expected[p];
        }
        INFO("view " << sc.azimuth << "," << sc.elevation << ": " << capped << " pixels capped, " << partial
                     << " in part, " << differing << " differ");
        CHECK(capped > 100);
        CHECK(partial > 10);
        CHECK(differing == 0);
        // Bands of 5 rows: each its own tiles and material maps.
        const Drawn banded = drawInBands(region, vol, cam, 5);
        CHECK(banded.coverage == whole.coverage);
        CHECK(banded.rgba == whole.rgba);
    }
}
