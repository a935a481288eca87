// SPDX-License-Identifier: BSD-3-Clause
// Many tuples' fragment shapes at once (render/fragment_shapes.h) against makeFragmentShape one
// at a time, by memcmp, with both kernels: random quantized tuples (some all on one side of the
// level, some with samples equal to it), unit normals of every sign (some along an axis), levels
// at and between the quantized values, batch sizes that leave one to three tuples over, and
// views of every sign pattern and two spacings. The renderer's images depend on every bit.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"
#include "render/fragment_shapes.h"
#include "render/mask_kernel.h"
#include "tests/render/coverage_views.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

struct Batch {
    std::vector<std::array<float, 3>> normals;
    std::vector<std::array<uint8_t, 8>> tuples;
};

Batch randomBatch(std::mt19937& rng, size_t count, int top) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> sample(0, top);
    Batch b;
    while (b.normals.size() < count) {
        std::array<float, 3> n{unit(rng), unit(rng), unit(rng)};
        const size_t k = b.normals.size();
        if (k % 7 == 0) n[k % 3] = 0, n[(k + 1) % 3] = 0;  // along an axis
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(len > 0.1f)) continue;
        for (float& x : n) x /= len;
        std::array<uint8_t, 8> q;
        for (uint8_t& v : q) v = uint8_t(sample(rng));
        if (k % 11 == 0) q.fill(uint8_t(top));  // no crossing
        b.normals.push_back(n);
        b.tuples.push_back(q);
    }
    return b;
}

// The batch's shapes by kernel, compared with makeFragmentShape's; returns the shapes compared.
int compareBatch(MaskKernel kernel, const CoverageView& view, double level, const Batch& b) {
    const size_t count = b.normals.size();
    std::vector<const float*> normal(count);
    std::vector<const uint8_t*> tuple(count);
    std::vector<FragmentShape> got(count);
    std::vector<FragmentShape*> out(count);
    std::unique_ptr<bool[]> ok(new bool[count]);
    for (size_t k = 0; k < count; ++k) {
        normal[k] = b.normals[k].data(), tuple[k] = b.tuples[k].data(), out[k] = &got[k];
        std::memset(&got[k], 0x5a, sizeof got[k]);
    }
    makeFragmentShapes(kernel, view, level, count, normal.data(), tuple.data(), out.data(), ok.get());
    int compared = 0;
    for (size_t k = 0; k < count; ++k) {
        FragmentShape want;
        const bool has = makeFragmentShape(view, normal[k], tuple[k], level, &want);
        INFO("kernel " << maskKernelName(kernel) << " level " << level << " tuple " << k << " of " << count);
        REQUIRE(ok[k] == has);
        if (!has) continue;
        REQUIRE(std::memcmp(&got[k], &want, sizeof want) == 0);
        ++compared;
    }
    return compared;
}

}  // namespace

TEST_CASE("makeFragmentShapes gives makeFragmentShape's shapes bit for bit, with either kernel") {
    std::vector<MaskKernel> kernels{MaskKernel::Baseline};
    if (maskKernelRuns(MaskKernel::Avx2)) kernels.push_back(MaskKernel::Avx2);
    else WARN("skipped: the AVX2 shapes (this CPU or build has no AVX2); the baseline is compared");
    std::mt19937 rng(25);
    int compared = 0;
    for (const double azimuth : {30.0, 145.0, 210.0, 300.0, 0.0, 90.0})
        for (const double elevation : {20.0, -35.0, 0.0, 89.0})
            for (const std::array<double, 3>& spacing : {std::array<double, 3>{1, 1, 1}, std::array<double, 3>{3.2, 3.2, 1.5}}) {
                const CoverageView view = testCoverageView(azimuth, elevation, spacing, spacing[0] > 1 ? 2.0 : 1.0);
                for (const double level : {3.5, 2.0, 4.25, 0.5, 6.0})
                    for (const size_t count : {size_t(1), size_t(2), size_t(3), size_t(4), size_t(37), size_t(64)}) {
                        const Batch b = randomBatch(rng, count, 7);
                        for (const MaskKernel kernel : kernels) compared += compareBatch(kernel, view, level, b);
                    }
            }
    CHECK(compared > 15000 * int(kernels.size()));
}

TEST_CASE("makeFragmentShapes keeps the bits for samples of the whole byte range and levels beyond them") {
    std::vector<MaskKernel> kernels{MaskKernel::Baseline};
    if (maskKernelRuns(MaskKernel::Avx2)) kernels.push_back(MaskKernel::Avx2);
    std::mt19937 rng(2512);
    const CoverageView view = testCoverageView(37, 24, {1, 1, 1}, 1);
    int compared = 0;
    for (const double level : {127.5, 200.0, 0.25, -1.0, 255.0})
        for (const MaskKernel kernel : kernels) compared += compareBatch(kernel, view, level, randomBatch(rng, 203, 255));
    CHECK(compared > 500);
}

TEST_CASE("makeFragmentShapes with nothing to do writes nothing") {
    const CoverageView view = testCoverageView(30, 20, {1, 1, 1}, 1);
    for (const MaskKernel kernel : {MaskKernel::Baseline, MaskKernel::Avx2}) {
        bool ok = true;
        makeFragmentShapes(kernel, view, 3.5, 0, nullptr, nullptr, nullptr, &ok);
        CHECK(ok);
    }
}
