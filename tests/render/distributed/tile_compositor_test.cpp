// SPDX-License-Identifier: BSD-3-Clause
// The tile compositor (render/distributed/tile_compositor.h) with N parts simulated on threads
// (thread_exchange.h): the partial images of a real render's z slabs composite to the image one
// renderer draws of the whole volume, byte for byte, whichever part holds which slab and in
// whatever order the parts' messages are taken; a wrong replay order gives another image; and a
// third operator (tests/render/ops/over_operator.h) composites through its row alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <mutex>
#include <numeric>
#include <random>
#include <vector>

#include "formats/image/image_io.h"
#include "render/distributed/slab_plan.h"
#include "render/distributed/thread_exchange.h"
#include "render/distributed/tile_compositor.h"
#include "render/ops/operator.h"
#include "render/partial_image.h"
#include "render/renderer.h"
#include "tests/render/ops/over_operator.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

// Two balls one behind the other along z, overlapping on screen, so that the slabs behind add
// changes under the front surface: 48^3 uint8, 255 inside, a ramp over 4 voxels.
const Volume& twoBalls() {
    struct Owned {
        std::vector<uint8_t> samples;
        Volume volume;
        Owned() {
            const size_t n = 48;
            samples.resize(n * n * n);
            const double balls[2][4] = {{22, 24, 13, 8}, {27, 21, 33, 10}};
            for (size_t z = 0; z < n; ++z)
                for (size_t y = 0; y < n; ++y)
                    for (size_t x = 0; x < n; ++x) {
                        double f = 0;
                        for (const double* b : balls) {
                            const double r = std::sqrt((x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1]) + (z - b[2]) * (z - b[2]));
                            f = std::fmax(f, 127.5 - (r - b[3]) * 255.0 / 4.0);
                        }
                        samples[x + n * (y + n * z)] = uint8_t(std::lround(std::fmin(255.0, std::fmax(0.0, f))));
                    }
            volume.dims = {n, n, n};
            volume.type = ScalarType::UInt8;
            volume.data = samples.data();
            volume.source = "two balls";
        }
    };
    static const Owned owned;
    return owned.volume;
}

RenderOptions options(CompositeMode mode, double dz) {
    RenderOptions opt;
    opt.iso = 127.5;
    opt.composite = mode;
    opt.normals = mode == CompositeMode::Add ? NormalSource::Table : NormalSource::Central;
    opt.view.use_direction = true;
    opt.view.direction = {0.35, -0.25, dz};
    opt.view.scale = 3;
    opt.threads = 2;
    return opt;
}

struct Part {
    Image image;
    std::vector<std::vector<PixelEvent>> events;
};

// The render of slab `slab` of `slabs` with its changes recorded, as one process of
// isorender-mpi draws it from the samples it reads.
Part renderSlab(const Volume& whole, const RenderOptions& opt, int slab, int slabs) {
    const std::array<size_t, 3> dims = whole.dims;
    const std::array<size_t, 2> cells = slabCells(dims[2] - 1, slab, slabs);
    const std::array<size_t, 2> planes = slabSamples(cells, dims[2], opt.normals == NormalSource::Central);
    Part part;
    if (cells[0] >= cells[1]) return part;
    Volume samples = whole;
    samples.dims[2] = planes[1] - planes[0];
    samples.data = static_cast<const uint8_t*>(whole.data) + planes[0] * dims[0] * dims[1];
    VolumePart where;
    where.full_dims = dims;
    where.origin = {0, 0, planes[0]};
    where.cell_lo = {0, 0, cells[0]};
    where.cell_hi = {dims[0] - 1, dims[1] - 1, cells[1]};
    Renderer renderer(samples, where);
    renderer.render(testTable(), opt, part.image, nullptr, &part.events);
    return part;
}

struct Composited {
    Image image;
    std::vector<uint8_t> png;
    uint64_t pixels_closed = 0;
    uint64_t events_sent = 0;  // over every part
};

// parts[rank] composited on parts.size() simulated processes in `order`; the root's image and
// 8-bit PNG samples.
Composited composite(const CompositeOperator& op, std::vector<Part> parts, const std::vector<int>& order, int width,
                     int height, uint64_t seed) {
    ThreadExchangeGroup group(int(parts.size()), seed);
    CompositeOutput output;
    output.float_rgba = true;
    output.png_bits = 8;
    Composited out;
    std::mutex mutex;
    group.run([&](PartExchange& ex) {
        Part& mine = parts[size_t(ex.rank())];
        CompositeResult r = compositeTiles(ex, op, mine.events, mine.image, order, width, height, output);
        {
            std::lock_guard<std::mutex> lock(mutex);
            out.events_sent += r.events_sent;
        }
        if (ex.rank() != 0) return;
        out.image = std::move(r.image);
        out.png.assign(r.png, r.png + size_t(width) * size_t(height) * 4);
        out.pixels_closed = r.pixels_closed;
    });
    return out;
}

std::vector<uint8_t> pngSamplesOf(const Image& image) {
    std::vector<uint8_t> png(size_t(image.width) * size_t(image.height) * 4);
    pngSamples(image.rgba.data(), size_t(image.width) * size_t(image.height), 8, nullptr, png.data());
    return png;
}

// The whole volume's image and stats from one renderer.
Image wholeImage(const RenderOptions& opt, RenderStats* st) {
    Renderer renderer(twoBalls());
    Image image;
    renderer.render(testTable(), opt, image, st);
    return image;
}

// Part rank holds slab slab_of[rank]; the order of the parts is that of their slabs.
std::vector<int> partOrder(const Camera& cam, const std::vector<int>& slab_of) {
    std::vector<int> part_of(slab_of.size());
    for (size_t r = 0; r < slab_of.size(); ++r) part_of[size_t(slab_of[r])] = int(r);
    std::vector<int> order;
    for (int slab : slabVisibilityOrder(cam, int(slab_of.size()))) order.push_back(part_of[size_t(slab)]);
    return order;
}

}  // namespace

TEST_CASE("N simulated parts composite a real render's slabs to the whole render byte for byte") {
    for (CompositeMode mode : {CompositeMode::Coverage, CompositeMode::Add}) {
        for (double dz : {1.0, -1.0}) {
            const RenderOptions opt = options(mode, dz);
            RenderStats st;
            const Image whole = wholeImage(opt, &st);
            const Camera cam = makeCamera(opt.view, twoBalls().dims, twoBalls().spacing);
            REQUIRE(whole.width == cam.width);
            const std::vector<uint8_t> whole_png = pngSamplesOf(whole);
            for (int n = 1; n <= 6; ++n) {
                INFO(compositeModeName(mode) << ", d_z " << dz << ", " << n << " parts");
                std::vector<Part> parts;
                for (int k = 0; k < n; ++k) parts.push_back(renderSlab(twoBalls(), opt, k, n));
                const Composited c = composite(compositeOperator(mode), std::move(parts), slabVisibilityOrder(cam, n),
                                               cam.width, cam.height, uint64_t(n));
                CHECK(sameImage(c.image, whole));
                CHECK(c.png == whole_png);
                CHECK(c.pixels_closed == st.pixels_closed);
                if (n >= 3) CHECK(c.events_sent > 0);  // the slabs behind change tiles of those in front
            }
        }
    }
}

TEST_CASE("the result depends neither on which part holds which slab nor on arrival order") {
    const RenderOptions opt = options(CompositeMode::Coverage, -1.0);
    const Image whole = wholeImage(opt, nullptr);
    const Camera cam = makeCamera(opt.view, twoBalls().dims, twoBalls().spacing);
    const std::vector<int> slab_of = {2, 0, 3, 1};
    for (uint64_t seed : {uint64_t(0), uint64_t(3), uint64_t(77)}) {
        INFO("seed " << seed);
        std::vector<Part> parts;
        for (int slab : slab_of) parts.push_back(renderSlab(twoBalls(), opt, slab, 4));
        const Composited c = composite(compositeOperator(opt.composite), std::move(parts), partOrder(cam, slab_of),
                                       cam.width, cam.height, seed);
        CHECK(sameImage(c.image, whole));
    }
}

TEST_CASE("a replay out of visibility order gives another image") {
    for (CompositeMode mode : {CompositeMode::Coverage, CompositeMode::Add}) {
        INFO(compositeModeName(mode));
        const RenderOptions opt = options(mode, 1.0);
        const Image whole = wholeImage(opt, nullptr);
        const Camera cam = makeCamera(opt.view, twoBalls().dims, twoBalls().spacing);
        std::vector<int> order = slabVisibilityOrder(cam, 3);
        std::reverse(order.begin(), order.end());
        std::vector<Part> parts;
        for (int k = 0; k < 3; ++k) parts.push_back(renderSlab(twoBalls(), opt, k, 3));
        const Composited c = composite(compositeOperator(mode), std::move(parts), order, cam.width, cam.height, 1);
        CHECK(!sameImage(c.image, whole));
    }
}

namespace {

// Random translucent changes of each part, a part's own image being their replay onto empty
// pixels (as a renderer of that operator would draw it).
std::vector<Part> randomOverParts(int n, int width, int height, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> alpha(0.05f, 0.5f);
    std::vector<Part> parts(static_cast<size_t>(n));
    const size_t pixels = size_t(width) * size_t(height);
    for (Part& part : parts) {
        part.image = Image(width, height);
        part.events.resize(2);
        for (std::vector<PixelEvent>& band : part.events) {
            for (int k = 0; k < 300; ++k) {
                const uint32_t p = uint32_t(rng() % (pixels / 3));  // a corner all parts crowd into
                band.push_back({p, uint32_t(rng()) & 0xffffffu, floatBits(alpha(rng))});
            }
            replayEvents(isoplane_test::overOperatorRow(), band.data(), band.size(), 0, pixels, part.image.rgba.data(),
                         nullptr);
        }
    }
    return parts;
}

}  // namespace

TEST_CASE("a third operator composites through its row: the replay of all changes in order") {
    const CompositeOperator& over = isoplane_test::overOperatorRow();
    const int width = 37, height = 29;
    for (int n = 1; n <= 5; ++n) {
        INFO(n << " parts");
        const std::vector<Part> parts = randomOverParts(n, width, height, uint32_t(40 + n));
        std::vector<int> order(static_cast<size_t>(n));
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), std::mt19937(uint32_t(n)));
        Image expected(width, height);
        for (int k : order)
            for (const std::vector<PixelEvent>& band : parts[size_t(k)].events)
                replayEvents(over, band.data(), band.size(), 0, size_t(width) * size_t(height), expected.rgba.data(),
                             nullptr);
        const Composited c = composite(over, parts, order, width, height, uint64_t(n));
        CHECK(sameImage(c.image, expected));
        if (n < 2) continue;
        std::vector<int> wrong = order;
        std::swap(wrong.front(), wrong.back());
        CHECK(!sameImage(composite(over, parts, wrong, width, height, 0).image, expected));
    }
}

TEST_CASE("a part failing in the compositor stops every part instead of leaving them waiting") {
    ThreadExchangeGroup group(3, 0);
    CompositeOutput output;
    output.float_rgba = true;
    CHECK_THROWS_AS(group.run([&](PartExchange& ex) {
                        std::vector<std::vector<PixelEvent>> events(1);
                        Image own;
                        if (ex.rank() == 1) {  // changes but an image of the wrong size
                            events[0].push_back({0, 0, floatBits(0.5f)});
                            own = Image(3, 3);
                        }
                        compositeTiles(ex, compositeOperator(CompositeMode::Add), events, own, {0, 1, 2}, 8, 8, output);
                    }),
                    Error);
}
