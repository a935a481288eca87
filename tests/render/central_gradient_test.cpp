// SPDX-License-Identifier: BSD-3-Clause
// The renderer's central-difference normals (render/central_gradient.h) against the reference ray
// caster's double-precision implementation (render/reference/central_gradient.h), written apart.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "render/central_gradient.h"
#include "render/reference/central_gradient.h"

using namespace isoplane;

TEST_CASE("central differences at any cell and point equal the reference's") {
    const std::array<size_t, 3> dims{7, 6, 5};
    std::vector<uint8_t> u8(dims[0] * dims[1] * dims[2]);
    std::vector<float> f32(u8.size());
    std::mt19937 rng(7);
    for (size_t i = 0; i < u8.size(); ++i) u8[i] = uint8_t(rng() % 256), f32[i] = float(rng() % 100000) * 0.01f;
    Volume vu, vf;
    vu.dims = vf.dims = dims;
    vu.type = ScalarType::UInt8, vu.data = u8.data();
    vf.type = ScalarType::Float32, vf.data = f32.data();
    std::uniform_real_distribution<float> unit(0, 1);
    int interior = 0, border = 0;
    for (size_t z = 0; z + 1 < dims[2]; ++z)
        for (size_t y = 0; y + 1 < dims[1]; ++y)
            for (size_t x = 0; x + 1 < dims[0]; ++x) {
                const bool inner = x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2];
                (inner ? interior : border) += 1;
                for (int k = 0; k < 4; ++k) {
                    const float p[3] = {unit(rng), unit(rng), unit(rng)};
                    float gu[3], gf[3];
                    centralDifferenceAt(u8.data(), dims, x, y, z, p, gu);
                    centralDifferenceAt(f32.data(), dims, x, y, z, p, gf);
                    const std::array<double, 3> ru = centralDifferenceGradient(vu, {x, y, z}, {p[0], p[1], p[2]});
                    const std::array<double, 3> rf = centralDifferenceGradient(vf, {x, y, z}, {p[0], p[1], p[2]});
                    for (int a = 0; a < 3; ++a) {
                        INFO("cell " << x << "," << y << "," << z << " axis " << a << (inner ? " interior" : " border"));
                        CHECK(gu[a] == Approx(ru[a]).margin(1e-3).epsilon(1e-5));
                        CHECK(gf[a] == Approx(rf[a]).margin(1e-3).epsilon(1e-5));
                    }
                }
            }
    CHECK(interior > 10);
    CHECK(border > 10);
}

namespace {

uint32_t bitsOf(float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
}

// The interior gradient written out one lane at a time in the kernel's order of operations: per
// axis a, over the other two coordinates (j, k) in the order (0,0), (0,1), (1,0), (1,1),
//   t_jk = (w_j w_k) ((1 - p_a)(s(1) - s(-1)) + p_a (s(2) - s(0))),
//   g_a = 0.5 ((t_00 + t_01) + (t_10 + t_11)),
// with s the samples less the cell's first corner, as floats.
std::array<float, 3> centralByLanes(const std::vector<int>& v, const std::array<size_t, 3>& dims, size_t x, size_t y,
                                    size_t z, const float p[3]) {
    auto s = [&](int dx, int dy, int dz) {
        const size_t at = (x + dx) + dims[0] * ((y + dy) + dims[1] * (z + dz));
        return float(v[at] - v[x + dims[0] * (y + dims[1] * z)]);
    };
    std::array<float, 3> g{};
    for (int a = 0; a < 3; ++a) {
        const int other[2] = {a == 0 ? 1 : 0, a == 2 ? 1 : 2};
        float t[4];
        for (int l = 0; l < 4; ++l) {
            const int jk[2] = {l >> 1, l & 1};
            auto at = [&](int along) {
                int o[3] = {0, 0, 0};
                o[a] = along, o[other[0]] = jk[0], o[other[1]] = jk[1];
                return s(o[0], o[1], o[2]);
            };
            const float wj = jk[0] ? p[other[0]] : 1 - p[other[0]], wk = jk[1] ? p[other[1]] : 1 - p[other[1]];
            const float d = (1 - p[a]) * (at(1) - at(-1)) + p[a] * (at(2) - at(0));
            t[l] = (wj * wk) * d;
        }
        g[size_t(a)] = 0.5f * ((t[0] + t[1]) + (t[2] + t[3]));
    }
    return g;
}

}  // namespace

TEST_CASE("interior central differences: the same bits from every sample type, lane by lane") {
    // The row loads of small integer types and the sample loads of the others must feed the
    // arithmetic the same floats: the images do not depend on how a volume stores its values.
    const std::array<size_t, 3> dims{9, 7, 6};
    const size_t n = dims[0] * dims[1] * dims[2];
    std::vector<int> v(n);
    std::mt19937 rng(11);
    std::vector<uint8_t> u8(n);
    std::vector<uint16_t> u16(n);
    std::vector<int16_t> i16(n);
    std::vector<float> f32(n);
    std::vector<double> f64(n);
    std::vector<int32_t> i32(n);
    for (size_t i = 0; i < n; ++i) {
        v[i] = int(rng() % 256);
        u8[i] = uint8_t(v[i]), u16[i] = uint16_t(v[i] * 3), i16[i] = int16_t(v[i] - 128);
        f32[i] = float(v[i]), f64[i] = double(v[i]), i32[i] = v[i];
    }
    std::vector<int> v16(n), vi16(n);
    for (size_t i = 0; i < n; ++i) v16[i] = int(u16[i]), vi16[i] = int(i16[i]);
    std::uniform_real_distribution<float> unit(0, 1);
    int checked = 0;
    for (size_t z = 1; z + 2 < dims[2]; ++z)
        for (size_t y = 1; y + 2 < dims[1]; ++y)
            for (size_t x = 1; x + 2 < dims[0]; ++x)
                for (int k = 0; k < 3; ++k) {
                    const float p[3] = {unit(rng), unit(rng), unit(rng)};
                    const std::array<float, 3> want = centralByLanes(v, dims, x, y, z, p);
                    const std::array<float, 3> want16 = centralByLanes(v16, dims, x, y, z, p);
                    const std::array<float, 3> want_i16 = centralByLanes(vi16, dims, x, y, z, p);
                    float g8[3], g16[3], gi16[3], gf[3], gd[3], gi[3];
                    centralDifferenceAt(u8.data(), dims, x, y, z, p, g8);
                    centralDifferenceAt(u16.data(), dims, x, y, z, p, g16);
                    centralDifferenceAt(i16.data(), dims, x, y, z, p, gi16);
                    centralDifferenceAt(f32.data(), dims, x, y, z, p, gf);
                    centralDifferenceAt(f64.data(), dims, x, y, z, p, gd);
                    centralDifferenceAt(i32.data(), dims, x, y, z, p, gi);
                    for (int a = 0; a < 3; ++a) {
                        INFO("cell " << x << "," << y << "," << z << " axis " << a);
                        CHECK(bitsOf(g8[a]) == bitsOf(want[size_t(a)]));
                        CHECK(bitsOf(gf[a]) == bitsOf(want[size_t(a)]));
                        CHECK(bitsOf(gd[a]) == bitsOf(want[size_t(a)]));
                        CHECK(bitsOf(gi[a]) == bitsOf(want[size_t(a)]));
                        CHECK(bitsOf(g16[a]) == bitsOf(want16[size_t(a)]));
                        CHECK(bitsOf(gi16[a]) == bitsOf(want_i16[size_t(a)]));
                    }
                    ++checked;
                }
    CHECK(checked == 6 * 4 * 3 * 3);  // x in 1..6, y in 1..4, z in 1..3
}

TEST_CASE("interior central differences of uint8 at the extremes: the bits of the lane-by-lane order") {
    // The uint8 differences are subtracted as integers: samples 0 and 255 side by side give the
    // largest differences of either sign, and points on the cell's faces give weights 0 and 1.
    const std::array<size_t, 3> dims{6, 6, 6};
    const size_t n = dims[0] * dims[1] * dims[2];
    std::mt19937 rng(5);
    std::vector<int> v(n);
    std::vector<uint8_t> u8(n);
    std::vector<double> f64(n);
    for (size_t i = 0; i < n; ++i) {
        v[i] = (rng() % 3 == 0) ? 255 : (rng() % 2 == 0 ? 0 : int(rng() % 256));
        u8[i] = uint8_t(v[i]), f64[i] = double(v[i]);
    }
    const float faces[] = {0.0f, 1.0f, 0.5f, 0.25f, 0.999f};
    int checked = 0, nonzero = 0;
    for (size_t z = 1; z + 2 < dims[2]; ++z)
        for (size_t y = 1; y + 2 < dims[1]; ++y)
            for (size_t x = 1; x + 2 < dims[0]; ++x)
                for (float a : faces)
                    for (float b : faces) {
                        const float p[3] = {a, b, faces[size_t(checked) % 5]};
                        const std::array<float, 3> want = centralByLanes(v, dims, x, y, z, p);
                        float g8[3], gd[3];
                        centralDifferenceAt(u8.data(), dims, x, y, z, p, g8);
                        centralDifferenceAt(f64.data(), dims, x, y, z, p, gd);
                        for (int k = 0; k < 3; ++k) {
                            INFO("cell " << x << "," << y << "," << z << " axis " << k);
                            CHECK(bitsOf(g8[k]) == bitsOf(want[size_t(k)]));
                            CHECK(bitsOf(gd[k]) == bitsOf(want[size_t(k)]));
                            nonzero += std::fabs(g8[k]) > 100;
                        }
                        ++checked;
                    }
    CHECK(checked == 27 * 25);
    CHECK(nonzero > 100);  // the extremes were met
}

TEST_CASE("central differences as a vector: the lanes of centralDifferenceAt, whatever the point's fourth lane") {
    // The renderer keeps the gradient in a register from the point to the shading table: lanes
    // 0..2 must be centralDifferenceAt's bits and lane 3 zero, also with a NaN in the point's lane 3.
    const std::array<size_t, 3> dims{8, 6, 5};
    const size_t n = dims[0] * dims[1] * dims[2];
    std::mt19937 rng(13);
    std::vector<uint8_t> u8(n);
    std::vector<int16_t> i16(n);
    std::vector<float> f32(n);
    for (size_t i = 0; i < n; ++i) u8[i] = uint8_t(rng() % 256), i16[i] = int16_t(int(rng() % 2000) - 1000),
                                   f32[i] = float(rng() % 5000) * 0.25f;
    std::uniform_real_distribution<float> unit(0, 1);
    int interior = 0, checked = 0;
    auto check = [&](const auto* data, size_t x, size_t y, size_t z, const float p[3]) {
        float want[3];
        centralDifferenceAt(data, dims, x, y, z, p, want);
        alignas(16) float got[4];
        centralDifferenceVector(data, dims, x, y, z, simd::f32x4(p[0], p[1], p[2], std::nanf(""))).store(got);
        for (int a = 0; a < 3; ++a) CHECK(bitsOf(got[a]) == bitsOf(want[a]));
        CHECK(bitsOf(got[3]) == 0u);
        ++checked;
    };
    for (size_t z = 0; z + 1 < dims[2]; ++z)
        for (size_t y = 0; y + 1 < dims[1]; ++y)
            for (size_t x = 0; x + 1 < dims[0]; ++x) {
                interior += x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2];
                const float p[3] = {unit(rng), unit(rng), unit(rng)};
                INFO("cell " << x << "," << y << "," << z);
                check(u8.data(), x, y, z, p);
                check(i16.data(), x, y, z, p);
                check(f32.data(), x, y, z, p);
            }
    CHECK(interior == 5 * 3 * 2);
    CHECK(checked == 3 * 7 * 5 * 4);
}

TEST_CASE("central differences of volumes two and three samples thin: every cell on the border") {
    // The interior test is one unsigned compare per axis (x - 1 < dims - 3): with 2 or 3 samples
    // along an axis it must send every cell to the one-sided differences.
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> unit(0, 1);
    for (const std::array<size_t, 3> dims : {std::array<size_t, 3>{2, 6, 6}, std::array<size_t, 3>{6, 3, 6},
                                             std::array<size_t, 3>{6, 6, 2}, std::array<size_t, 3>{3, 3, 3}}) {
        std::vector<uint8_t> u8(dims[0] * dims[1] * dims[2]);
        for (uint8_t& s : u8) s = uint8_t(rng() % 256);
        Volume v;
        v.dims = dims, v.type = ScalarType::UInt8, v.data = u8.data();
        for (size_t z = 0; z + 1 < dims[2]; ++z)
            for (size_t y = 0; y + 1 < dims[1]; ++y)
                for (size_t x = 0; x + 1 < dims[0]; ++x) {
                    const float p[3] = {unit(rng), unit(rng), unit(rng)};
                    float g[3];
                    centralDifferenceAt(u8.data(), dims, x, y, z, p, g);
                    const std::array<double, 3> r = centralDifferenceGradient(v, {x, y, z}, {p[0], p[1], p[2]});
                    for (int a = 0; a < 3; ++a) {
                        INFO("dims " << dims[0] << "x" << dims[1] << "x" << dims[2] << " cell " << x << "," << y
                                     << "," << z << " axis " << a);
                        CHECK(g[a] == Approx(r[size_t(a)]).margin(1e-3).epsilon(1e-5));
                    }
                }
    }
}

namespace {

// The border's one-sided differences written out in double in the kernel's order: per corner i
// (x bit 4, y bit 2, z bit 1) in turn, each axis's term weight (hi - lo) / (1 or 2) added.
template <class S>
std::array<float, 3> borderByCorners(const std::vector<S>& v, const std::array<size_t, 3>& dims, size_t x, size_t y,
                                     size_t z, const float p[3]) {
    const size_t stride[3] = {1, dims[0], dims[0] * dims[1]};
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const size_t c[3] = {x + ((i >> 2) & 1), y + ((i >> 1) & 1), z + (i & 1)};
        const size_t at = c[0] + stride[1] * c[1] + stride[2] * c[2];
        const float w[3] = {(i >> 2) & 1 ? p[0] : 1 - p[0], (i >> 1) & 1 ? p[1] : 1 - p[1], i & 1 ? p[2] : 1 - p[2]};
        const double weight = double(w[0]) * w[1] * w[2];
        for (int a = 0; a < 3; ++a) {
            const bool first = c[a] == 0, last = c[a] + 1 == dims[a];
            const double hi = double(v[last ? at : at + stride[a]]), lo = double(v[first ? at : at - stride[a]]);
            sum[a] += weight * (hi - lo) / (first || last ? 1.0 : 2.0);
        }
    }
    return {float(sum[0]), float(sum[1]), float(sum[2])};
}

}  // namespace

TEST_CASE("border central differences: the bits of the corner-by-corner order in double") {
    const std::array<size_t, 3> dims{6, 5, 4};
    const size_t n = dims[0] * dims[1] * dims[2];
    std::mt19937 rng(19);
    std::vector<uint8_t> u8(n);
    std::vector<double> f64(n);
    for (size_t i = 0; i < n; ++i) u8[i] = uint8_t(rng() % 256), f64[i] = double(rng() % 100000) * 1e-3 - 40.0;
    std::uniform_real_distribution<float> unit(0, 1);
    int border = 0;
    for (size_t z = 0; z + 1 < dims[2]; ++z)
        for (size_t y = 0; y + 1 < dims[1]; ++y)
            for (size_t x = 0; x + 1 < dims[0]; ++x) {
                if (x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2]) continue;
                ++border;
                for (int k = 0; k < 4; ++k) {
                    const float p[3] = {unit(rng), unit(rng), k == 0 ? 0.0f : unit(rng)};
                    const std::array<float, 3> want8 = borderByCorners(u8, dims, x, y, z, p);
                    const std::array<float, 3> want64 = borderByCorners(f64, dims, x, y, z, p);
                    float g8[3], g64[3];
                    centralDifferenceAt(u8.data(), dims, x, y, z, p, g8);
                    centralDifferenceAt(f64.data(), dims, x, y, z, p, g64);
                    for (int a = 0; a < 3; ++a) {
                        INFO("cell " << x << "," << y << "," << z << " axis " << a);
                        CHECK(bitsOf(g8[a]) == bitsOf(want8[size_t(a)]));
                        CHECK(bitsOf(g64[a]) == bitsOf(want64[size_t(a)]));
                    }
                }
            }
    CHECK(border == 5 * 4 * 3 - 3 * 2 * 1);
}
