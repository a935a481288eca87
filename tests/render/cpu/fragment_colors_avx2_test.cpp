// SPDX-License-Identifier: BSD-3-Clause
// The fragment colours eight at a time (render/cpu/fragment_colors_avx2.h) against the
// one-fragment form they stand for, bit for bit: each lane's normal against the central
// difference (centralDifferenceVector) at the point of its plane nearest the cell's centre as
// RealNormals::realNormalVector finds it, negated and scaled, and each lane's colour against
// NormalShading::color of that normal; over random interior cells of random 8-bit volumes
// (flat neighbourhoods, whose normal is zero, among them) and random planes, some far off the
// cell, for every count of lanes; and the kept normals' colours (keptColors8) against keptColor's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "render/cpu/fragment_colors_avx2.h"
#include "render/mask_kernel.h"

using namespace isoplane;

#if ISOPLANE_MASKS_AVX2

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// realNormalVector's normal of cell (x, y, z) for the plane n.x = rho, lanes 0..2.
simd::f32x4 scalarNormal(const uint8_t* data, const std::array<size_t, 3>& dims, const CellWork& w, const float n[3],
                         float rho, const float inv[4]) {
    using simd::f32x4;
    const float off = rho - 0.5f * (n[0] + n[1] + n[2]);
    const f32x4 x = f32x4::splat(0.5f) + f32x4::splat(off) * f32x4(n[0], n[1], n[2], 0.0f);
    const f32x4 centre = simd::min(f32x4::splat(1.0f), simd::max(f32x4::zero(), x));
    return simd::bitXor(centralDifferenceVector(data, dims, w.x, w.y, w.z, centre), f32x4::splat(-0.0f)) *
           f32x4::load(inv);
}

[[gnu::target("avx2")]] void setLane(NormalLanes8& l, int i, const CellWork& w, const float n[3], float rho) {
    l.set(i, w, n, rho);
}

[[gnu::target("avx2")]] void lanesNormals(const NormalLanes8& l, const float inv[3], float out[3][8]) {
    __m256 n[3];
    interiorNormals8(l, inv, n);
    for (int k = 0; k < 3; ++k) _mm256_storeu_ps(out[k], n[k]);
}

}  // namespace

TEST_CASE("interiorColors8: each lane the normal and colour of the one-fragment form", "[normals][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("the CPU has no AVX2: skipped");
        return;
    }
    std::mt19937 rng(7);
    const std::array<size_t, 3> dims{13, 11, 9};
    std::vector<uint8_t> data(dims[0] * dims[1] * dims[2]);
    NormalShading shading;
    shading.prepare(Lighting{}, {0.36, -0.48, 0.8});
    REQUIRE(shading.headlightOnly());
    const float inv[4] = {1.0f, 0.5f, 1.25f, 0.0f};
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), offset(-2.0f, 2.0f);
    std::uniform_int_distribution<int> sample(0, 255), flat(0, 5);
    int compared = 0, zero = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // Every fourth volume nearly constant: many neighbourhoods without a gradient.
        const bool constant = trial % 4 == 0;
        for (uint8_t& v : data) v = uint8_t(constant ? 100 + (flat(rng) == 0) : sample(rng));
        NormalLanes8 lanes(data.data(), dims);
        const InteriorCells interior(dims);
        const int count = 1 + trial % 8;
        CellWork w[8];
        float plane[8][3];
        for (int i = 0; i < count; ++i) {
            w[i].x = uint32_t(1 + rng() % (dims[0] - 3)), w[i].y = uint32_t(1 + rng() % (dims[1] - 3));
            w[i].z = uint32_t(1 + rng() % (dims[2] - 3));
            REQUIRE(interior(w[i]));
            for (float& c : plane[i]) c = unit(rng);
            setLane(lanes, i, w[i], plane[i], offset(rng));
        }
        float got[3][8];
        lanesNormals(lanes, inv, got);
        uint32_t color[8];
        const int valid = interiorColors8(lanes, inv, shading, count, color);
        CHECK(valid >> count == 0);
        for (int i = 0; i < count; ++i) {
            alignas(16) float want[4];
            scalarNormal(data.data(), dims, w[i], plane[i], lanes.rho[i], inv).store(want);
            for (int k = 0; k < 3; ++k) CHECK(sameBits(got[k][i], want[k]));
            const bool nonzero = want[0] != 0 || want[1] != 0 || want[2] != 0;
            CHECK(bool(valid >> i & 1) == nonzero);
            if (nonzero) CHECK(color[i] == shading.color(simd::f32x4(want[0], want[1], want[2], 0.0f)));
            zero += !nonzero;
            ++compared;
        }
    }
    CHECK(compared > 1000);
    CHECK(zero > 10);
}

namespace {
[[gnu::target("avx2")]] int keptLanes(const CellWork* work, const int cells[8], int count, NormalShading& shading,
                                      uint32_t color[8]) {
    return keptColors8(work, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(cells)), count, shading, color);
}
}  // namespace

TEST_CASE("keptColors8: each lane keptColor's colour of its cell's kept normal", "[normals][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("the CPU has no AVX2: skipped");
        return;
    }
    std::mt19937 rng(11);
    NormalShading shading;
    shading.prepare(Lighting{}, {0.36, -0.48, 0.8});
    REQUIRE(shading.headlightOnly());
    std::vector<CellWork> work(kWorkCells);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    // Zero normals (the entry's colour), signed zeros, normals along an axis and of extreme size.
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-30f, -3e30f};
    for (size_t c = 0; c < work.size(); ++c) {
        for (float& v : work[c].shade) v = rng() % 4 == 0 ? special[rng() % 6] : unit(rng);
        if (c % 17 == 0) std::fill(std::begin(work[c].shade), std::end(work[c].shade), 0.0f);
    }
    int compared = 0, zero = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const int count = 1 + trial % 8;
        int cells[8];
        for (int& c : cells) c = int(rng() % work.size());
        uint32_t color[8];
        const int valid = keptLanes(work.data(), cells, count, shading, color);
        CHECK(valid >> count == 0);
        for (int i = 0; i < count; ++i) {
            const float* n = work[size_t(cells[i])].shade;
            const bool nonzero = n[0] != 0 || n[1] != 0 || n[2] != 0;
            CHECK(bool(valid >> i & 1) == nonzero);
            if (nonzero) CHECK(color[i] == shading.color(n[0], n[1], n[2]));
            zero += !nonzero;
            ++compared;
        }
    }
    CHECK(compared > 8000);
    CHECK(zero > 100);
}

#else
TEST_CASE("fragment colours eight at a time: not compiled in this build", "[normals][avx2]") { SUCCEED(); }
#endif
