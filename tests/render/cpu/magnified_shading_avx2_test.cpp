// SPDX-License-Identifier: BSD-3-Clause
// The eight-lane magnified shading kernels (render/cpu/magnified_shading_avx2.h) against the
// four-lane ones they stand for, bit for bit: surfacePoints8 against surfacePoints4 over random
// cells and rays (rays parallel to a face, lanes that find a crossing beside lanes that do not),
// and interiorGradients8 against surfacePoints4 or planePoints4 followed by centralGradients4,
// for fragments of every ray count up to a footprint's, with rays.n not a multiple of eight; and
// addImagePixels8 against FragmentRays::add of the same pixels.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "render/cpu/magnified_shading_avx2.h"
#include "render/cpu/second_sheets.h"
#include "render/mask_kernel.h"

using namespace isoplane;

#if ISOPLANE_MASKS_AVX2

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// A random cell: values relative to vertex 0, a ray direction (one component 0 in every seventh),
// an isovalue.
struct RandomCell {
    float v[8], e[3], iso;
};
RandomCell randomCell(std::mt19937& rng, int trial) {
    std::uniform_real_distribution<float> value(-100.0f, 100.0f), dir(-1.0f, 1.0f);
    RandomCell c;
    for (float& x : c.v) x = value(rng);
    c.v[0] = 0;
    for (float& x : c.e) x = dir(rng);
    if (trial % 7 == 0) c.e[trial % 3] = 0;
    c.iso = value(rng) * 0.5f;
    return c;
}

template <int kSteps>
[[gnu::target("avx2")]] int surfacePoints8Into(const RandomCell& c, const float through[3][8], float got[3][8]) {
    __m256 p[3];
    const int lanes = surfacePoints8<kSteps>(c.v, c.iso, _mm256_loadu_ps(through[0]), _mm256_loadu_ps(through[1]),
                                             _mm256_loadu_ps(through[2]), c.e, &p[0], &p[1], &p[2]);
    for (int k = 0; k < 3; ++k) _mm256_storeu_ps(got[k], p[k]);
    return lanes;
}

template <int kSteps>
void checkSurfacePoints8() {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> coord(-0.3f, 1.3f);
    int found = 0, mixed = 0;
    for (int trial = 0; trial < 5000; ++trial) {
        const RandomCell c = randomCell(rng, trial);
        float through[3][8], got[3][8];
        for (auto& axis : through)
            for (float& x : axis) x = coord(rng);
        const int lanes = surfacePoints8Into<kSteps>(c, through, got);
        for (int half = 0; half < 2; ++half) {
            simd::f32x4 p[3];
            const int want = surfacePoints4<kSteps>(c.v, c.iso, simd::f32x4::load(through[0] + 4 * half),
                                                    simd::f32x4::load(through[1] + 4 * half),
                                                    simd::f32x4::load(through[2] + 4 * half), c.e, &p[0], &p[1], &p[2]);
            float ref[3][4];
            for (int k = 0; k < 3; ++k) p[k].store(ref[k]);
            INFO("steps " << kSteps << ", trial " << trial << ", half " << half);
            REQUIRE((lanes >> (4 * half) & 0xf) == want);
            for (int k = 0; k < 3; ++k)
                for (int l = 0; l < 4; ++l) REQUIRE(sameBits(ref[k][l], got[k][4 * half + l]));
        }
        found += __builtin_popcount(unsigned(lanes)), mixed += lanes != 0 && lanes != 0xff;
    }
    CHECK(found > 2000);
    CHECK(found < 32000);
    CHECK(mixed > 1000);
}

// Random interior-cell differences (CellShadingSamples' inner and outer).
CellShadingSamples randomSamples(std::mt19937& rng, const RandomCell& c) {
    std::uniform_real_distribution<float> diff(-300.0f, 300.0f);
    CellShadingSamples s;
    std::memcpy(s.v, c.v, sizeof(s.v));
    s.iso = c.iso, s.interior = true;
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 4; ++k) s.inner[a][k] = diff(rng), s.outer[a][k] = diff(rng);
    return s;
}

}  // namespace

TEST_CASE("surfacePoints8: each lane the bits of surfacePoints4's lane", "[magnified][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("skipped: this CPU does not run AVX2");
        return;
    }
    checkSurfacePoints8<kCrossingSteps>();
    checkSurfacePoints8<kSecondSheetSteps>();
}

TEST_CASE("interiorGradients8: each ray's gradient the bits of the four-lane kernels'", "[magnified][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("skipped: this CPU does not run AVX2");
        return;
    }
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> coord(-0.3f, 1.3f);
    for (int trial = 0; trial < 600; ++trial) {
        const RandomCell c = randomCell(rng, trial);
        const CellShadingSamples s = randomSamples(rng, c);
        FragmentRays rays;
        rays.n = 1 + trial % 40;
        for (int i = 0; i < rays.n; ++i) rays.x[i] = coord(rng), rays.y[i] = coord(rng), rays.z[i] = coord(rng);
        rays.pad();
        for (PixelPoint where : {PixelPoint::FirstCrossing, PixelPoint::Plane}) {
            alignas(32) float got[3][FragmentRays::kMost];
            interiorGradients8(s, rays, c.e, where, got);
            for (int i = 0; i < rays.n; i += 4) {
                const simd::f32x4 x = simd::f32x4::load(rays.x + i), y = simd::f32x4::load(rays.y + i),
                                  z = simd::f32x4::load(rays.z + i);
                simd::f32x4 p[3], g[3];
                if (where == PixelPoint::Plane) planePoints4(x, y, z, &p[0], &p[1], &p[2]);
                else surfacePoints4(s.v, s.iso, x, y, z, c.e, &p[0], &p[1], &p[2]);
                centralGradients4(s, p, g);
                float want[3][4];
                for (int k = 0; k < 3; ++k) g[k].store(want[k]);
                INFO("trial " << trial << ", rays " << rays.n << ", ray " << i);
                for (int k = 0; k < 3; ++k)
                    for (int l = 0; l < 4 && i + l < rays.n; ++l) REQUIRE(sameBits(want[k][l], got[k][i + l]));
            }
        }
    }
}

TEST_CASE("addImagePixels8: the rays FragmentRays::add places, bit for bit", "[magnified][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("skipped: this CPU does not run AVX2");
        return;
    }
    std::mt19937 rng(53);
    std::uniform_real_distribution<float> step(-0.7f, 0.7f);
    std::uniform_int_distribution<uint32_t> mask(1, 0xffffu);
    const int W = 1013, fu = 500, fv = 300;
    for (int trial = 0; trial < 400; ++trial) {
        FragmentPoints points;
        for (int k = 0; k < 3; ++k)
            points.origin[k] = step(rng), points.col[k] = step(rng), points.row[k] = step(rng), points.e[k] = step(rng);
        const int n = 1 + trial % FragmentRays::kMost;
        uint32_t pixel[FragmentRays::kMost] = {}, own[FragmentRays::kMost] = {};
        for (int i = 0; i < n; ++i) {
            const int cc = i % 16, rr = i / 16;  // a footprint's pixels, rows and columns from (fu, fv)
            pixel[i] = uint32_t((fv + rr) * W + fu + cc), own[i] = trial % 3 == 0 ? 0xffffu : mask(rng);
        }
        FragmentRays want, got;
        for (int i = 0; i < n; ++i) want.add(points, i % 16, i / 16, own[i]);
        want.pad();
        addImagePixels8(got, points, pixel, own, n, W, fu, fv);
        INFO("trial " << trial << ", pixels " << n);
        REQUIRE(got.n == want.n);
        for (int i = 0; i < (n + 7) / 8 * 8; ++i) {
            REQUIRE(sameBits(got.x[i], want.x[i]));
            REQUIRE(sameBits(got.y[i], want.y[i]));
            REQUIRE(sameBits(got.z[i], want.z[i]));
        }
    }
}

TEST_CASE("FragmentRays::pad fills the last group of eight", "[magnified]") {
    FragmentRays rays;
    rays.n = 3;
    for (int i = 0; i < 3; ++i) rays.x[i] = float(i), rays.y[i] = float(10 + i), rays.z[i] = float(20 + i);
    rays.pad();
    for (int i = 3; i < 8; ++i) {
        CHECK(rays.x[i] == 2.0f);
        CHECK(rays.y[i] == 12.0f);
        CHECK(rays.z[i] == 22.0f);
    }
}

#else

TEST_CASE("magnified shading AVX2 kernels: not compiled in this build", "[magnified][avx2]") {
    SUCCEED("no AVX2 target attribute or no SSE4.1 backend");
}

#endif
