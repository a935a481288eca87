// SPDX-License-Identifier: BSD-3-Clause
// Sort-last compositing by replay (render/partial_image.h), with N simulated parts in one process:
// the volume is cut into z slabs (VolumePart), each rendered from an empty image with its pixel
// changes recorded; replaying the parts' records onto empty pixels in the slabs' visibility order
// (front to back along the view), then the coverage resolve, gives the whole volume's image bit
// for bit, for both operators, 1 to 4 parts and both signs of the view's z. Replayed in the
// reverse order, a part behind takes the pixels first and the image differs.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/coverage.h"
#include "render/minmax_blocks.h"
#include "render/ops/operator.h"
#include "render/partial_image.h"
#include "render/renderer.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

struct Partial {
    std::vector<std::vector<PixelEvent>> events;  // one list per band
};

// The records of the part z in [z_lo, z_hi) cells of the whole volume.
Partial renderPart(const Volume& volume, const RenderOptions& opt, size_t z_lo, size_t z_hi) {
    VolumePart part;
    part.full_dims = volume.dims;
    part.cell_lo = {0, 0, z_lo};
    part.cell_hi = {volume.dims[0] - 1, volume.dims[1] - 1, z_hi};
    Renderer renderer(volume, part);
    Partial p;
    Image image;
    renderer.render(testTable(), opt, image, nullptr, &p.events);
    return p;
}

// The parts' records replayed in the order given onto empty pixels, then resolved.
std::vector<float> replay(const std::vector<Partial>& parts, const std::vector<int>& order, CompositeMode mode,
                          int width, int height) {
    const size_t pixels = size_t(width) * size_t(height);
    std::vector<float> rgba(4 * pixels, 0.0f);
    std::vector<uint16_t> masks(pixels, 0);
    for (int k : order)
        for (const std::vector<PixelEvent>& band : parts[size_t(k)].events)
            replayEvents(mode, band.data(), band.size(), 0, pixels, rgba.data(), masks.data());
    if (mode == CompositeMode::Coverage) closeCoverageCracks(masks.data(), width, height, 0, height, rgba.data());
    return rgba;
}

bool sameFloats(const std::vector<float>& a, const float* b) { return std::memcmp(a.data(), b, a.size() * sizeof(float)) == 0; }

// z slab boundaries (cells) for n parts of a volume of `cells` cells along z, on block boundaries.
std::vector<size_t> slabCuts(size_t cells, int n) {
    const size_t blocks = (cells + kBlockCells - 1) / kBlockCells;
    std::vector<size_t> cuts;
    for (int k = 0; k <= n; ++k) cuts.push_back(std::min(cells, blocks * size_t(k) / size_t(n) * kBlockCells));
    return cuts;
}

}  // namespace

TEST_CASE("parts replayed in visibility order give the whole volume's image, for 1 to 4 parts", "[partial_image]") {
    const Volume sphere = makeSphereVolume(40);
    const size_t cells_z = sphere.dims[2] - 1;
    for (CompositeMode mode : {CompositeMode::Coverage, CompositeMode::Add}) {
        for (double elevation : {35.0, -35.0}) {
            RenderOptions opt;
            opt.iso = kSphereLevel;
            opt.composite = mode;
            opt.normals = mode == CompositeMode::Add ? NormalSource::Table : NormalSource::Central;
            opt.threads = 2;
            opt.view.azimuth_deg = 20, opt.view.elevation_deg = elevation;
            Renderer whole_renderer(sphere);
            const Image whole = whole_renderer.render(testTable(), opt);
            const Camera cam = makeCamera(opt.view, sphere.dims, sphere.spacing);
            for (int n = 1; n <= 4; ++n) {
                const std::vector<size_t> cuts = slabCuts(cells_z, n);
                std::vector<Partial> parts;
                for (int k = 0; k < n; ++k) parts.push_back(renderPart(sphere, opt, cuts[size_t(k)], cuts[size_t(k) + 1]));
                // Front to back: increasing z when the view looks towards +z.
                std::vector<int> order;
                for (int k = 0; k < n; ++k) order.push_back(cam.d[2] >= 0 ? k : n - 1 - k);
                INFO(compositeModeName(mode) << ", elevation " << elevation << ", " << n << " parts");
                const std::vector<float> got = replay(parts, order, mode, whole.width, whole.height);
                REQUIRE(got.size() == whole.rgba.size());
                CHECK(sameFloats(got, whole.rgba.data()));
                if (n >= 2) {
                    const std::vector<int> reversed(order.rbegin(), order.rend());
                    CHECK_FALSE(sameFloats(replay(parts, reversed, mode, whole.width, whole.height), whole.rgba.data()));
                }
            }
        }
    }
}

TEST_CASE("replay: a sub-sample a part in front covered keeps the front's colour", "[partial_image]") {
    // Two coverage records of one pixel: the second covers half the sub-samples again.
    const uint32_t red = 0xff0000ffu, blue = 0xffff0000u;  // byte 0 red
    const PixelEvent events[2] = {{0, red, 0x00ffu}, {0, blue, 0x0ff0u}};
    std::vector<float> rgba(4, 0.0f);
    std::vector<uint16_t> masks(1, 0);
    replayEvents(CompositeMode::Coverage, events, 2, 0, 1, rgba.data(), masks.data());
    CHECK(masks[0] == 0x0fff);
    CHECK(rgba[0] == 0.5f);   // 8 red sub-samples
    CHECK(rgba[1] == 0.0f);
    CHECK(rgba[2] == 0.25f);  // 4 blue ones newly covered
    CHECK(rgba[3] == 0.75f);
    // A full pixel takes nothing more.
    const PixelEvent fill[2] = {{0, red, 0xf000u}, {0, blue, 0xffffu}};
    replayEvents(CompositeMode::Coverage, fill, 2, 0, 1, rgba.data(), masks.data());
    CHECK(masks[0] == 0xffff);
    CHECK(rgba[0] == 0.75f);
    CHECK(rgba[2] == 0.25f);
    CHECK(rgba[3] == 1.0f);
}
