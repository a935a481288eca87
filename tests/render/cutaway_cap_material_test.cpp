// SPDX-License-Identifier: BSD-3-Clause
// A cap face's material map (render/cutaway_cap_material.h): the level test of integer samples
// is the double comparison's, and a box's verdict is the sample-by-sample one over the box's
// cells across the face's axis and the map's layers along it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "render/cutaway_cap_material.h"

using namespace isoplane;
using namespace isoplane::cutaway_caps;
using cutaway_tiles::Tile;

namespace {

template <class T>
void checkLevels(const std::vector<T>& values, const std::vector<double>& levels) {
    for (double iso : levels) {
        const AboveLevel<T> above(iso);
        for (T v : values) {
            INFO("value " << double(v) << " level " << iso);
            CHECK(above(v) == (double(v) > iso));
        }
    }
}

const std::vector<double> kLevels = {80,    80.5,    -0.5, -1, 0, 0.25, 127.999, 255, 1e30, -1e30,
                                     2.5e9, -2.5e9, std::numeric_limits<double>::quiet_NaN()};

// Blobs of material in a volume of dims samples: a few balls' union, so that a face's layers
// hold solid parts, empty ones and boundaries between them.
std::vector<uint8_t> blobs(const std::array<size_t, 3>& dims, std::mt19937& rng) {
    std::uniform_real_distribution<double> at(0, double(dims[0])), radius(3, 9);
    std::vector<std::array<double, 4>> balls(16);
    for (auto& b : balls) b = {at(rng), at(rng), at(rng), radius(rng)};
    std::vector<uint8_t> v(dims[0] * dims[1] * dims[2]);
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x) {
                double best = 0;
                for (const auto& b : balls) {
                    const double d = std::hypot(double(x) - b[0], double(y) - b[1], double(z) - b[2]);
                    best = std::max(best, 255 * (1 - d / (2 * b[3])));
                }
                v[x + dims[0] * (y + dims[1] * z)] = uint8_t(std::clamp(best, 0.0, 255.0));
            }
    return v;
}

// The verdict read sample by sample: the samples of the box's cells along the axes across the
// face, and the layers [layer0, layer1] along its axis.
int expectedBox(const std::vector<uint8_t>& v, const std::array<size_t, 3>& dims, double iso, int axis,
                size_t layer0, size_t layer1, const double lo[3], const double hi[3]) {
    size_t a[3], b[3];
    for (int k = 0; k < 3; ++k) cellSamples(lo[k], hi[k], dims[size_t(k)], &a[k], &b[k]);
    a[axis] = layer0, b[axis] = layer1;
    bool all = true, none = true;
    for (size_t z = a[2]; z <= b[2]; ++z)
        for (size_t y = a[1]; y <= b[1]; ++y)
            for (size_t x = a[0]; x <= b[0]; ++x) {
                const bool in = double(v[x + dims[0] * (y + dims[1] * z)]) > iso;
                all &= in, none &= !in;
            }
    return all ? 1 : none ? 0 : -1;
}

const std::array<double, 3> kWholeLo{0, 0, 0};

}  // namespace

TEST_CASE("cutaway caps: the level test of integer samples is the double comparison") {
    std::vector<uint8_t> u8;
    std::vector<int8_t> i8;
    for (int v = 0; v < 256; ++v) u8.push_back(uint8_t(v)), i8.push_back(int8_t(v - 128));
    checkLevels(u8, kLevels);
    checkLevels(i8, kLevels);
    checkLevels(std::vector<int32_t>{std::numeric_limits<int32_t>::min(), -2, -1, 0, 1, 80, 81,
                                     std::numeric_limits<int32_t>::max()},
                kLevels);
    checkLevels(std::vector<uint32_t>{0, 1, 80, 81, 2500000000u, std::numeric_limits<uint32_t>::max()}, kLevels);
    checkLevels(std::vector<float>{-1.0f, 0.0f, 80.0f, 80.5f, std::numeric_limits<float>::quiet_NaN(),
                                   std::numeric_limits<float>::infinity()},
                kLevels);
}

TEST_CASE("cutaway caps: a face's material map gives every box the verdict of its samples") {
    const std::array<size_t, 3> dims{48, 40, 36};
    std::mt19937 rng(7);
    const std::vector<uint8_t> v = blobs(dims, rng);
    CapSamples s;
    s.data = v.data(), s.type = ScalarType::UInt8, s.dims = dims, s.iso = 80;
    const std::array<double, 3> whole_hi{double(dims[0] - 1), double(dims[1] - 1), double(dims[2] - 1)};
    // Faces along each axis on a sample plane and between two, their entry points rounded to
    // either side of the plane, seen at a slant across it.
    for (int axis = 0; axis < 3; ++axis)
        for (double plane : {20.0, 20.0 - 1e-13, 20.0 + 1e-13, 17.4}) {
            std::array<ImageAffine, 3> entry;
            entry[size_t(axis)] = {plane, 1e-17, -2e-17};
            entry[size_t((axis + 1) % 3)] = {1.5, 0.61, 0.13};
            entry[size_t((axis + 2) % 3)] = {-2.0, -0.07, 0.57};
            const Tile area{0, 63, 0, 59};
            FaceMaterial<uint8_t> map;
            REQUIRE(map.plan(entry, area, s, v.data(), kWholeLo, whole_hi));
            double area_lo, area_hi;
            area.range(entry[size_t(axis)], &area_lo, &area_hi);
            size_t layer0, layer1;
            cellSamples(area_lo, area_hi, dims[size_t(axis)], &layer0, &layer1);
            std::uniform_int_distribution<int> col(0, 63), row(0, 59), size(0, 9);
            int decided = 0, mixed = 0;
            for (int n = 0; n < 2000; ++n) {
                const int c0 = col(rng), r0 = row(rng);
                const Tile t{c0, std::min(63, c0 + size(rng)), r0, std::min(59, r0 + size(rng))};
                double lo[3], hi[3];
                for (int k = 0; k < 3; ++k) t.range(entry[size_t(k)], &lo[k], &hi[k]);
                const int got = map.box(lo, hi);
                INFO("axis " << axis << " plane " << plane << " tile " << t.c0 << ".." << t.c1 << ", " << t.r0
                             << ".." << t.r1);
                REQUIRE(got == expectedBox(v, dims, s.iso, axis, layer0, layer1, lo, hi));
                (got >= 0 ? decided : mixed) += 1;
            }
            CHECK(decided > 0);
            CHECK(mixed > 0);
            // A box beyond the mapped layers has no verdict from the map.
            double lo[3], hi[3];
            for (int k = 0; k < 3; ++k) Tile{0, 0, 0, 0}.range(entry[size_t(k)], &lo[k], &hi[k]);
            lo[axis] = hi[axis] = plane + 3;
            CHECK(map.box(lo, hi) == -2);
            // Mapped across the axis over a kept box and a sample around it only: a box beyond
            // that has no verdict from the map, one within it the same as before.
            std::array<double, 3> kept_lo{10, 10, 10}, kept_hi{30, 30, 30};
            kept_lo[size_t(axis)] = 0, kept_hi[size_t(axis)] = whole_hi[size_t(axis)];
            FaceMaterial<uint8_t> kept;
            REQUIRE(kept.plan(entry, area, s, v.data(), kept_lo, kept_hi));
            for (int k = 0; k < 3; ++k) lo[k] = hi[k] = entry[size_t(k)].c;
            for (int k : {(axis + 1) % 3, (axis + 2) % 3}) lo[k] = 20, hi[k] = 21;
            CHECK(kept.box(lo, hi) == map.box(lo, hi));
            lo[(axis + 1) % 3] = 5;
            CHECK(kept.box(lo, hi) == -2);
        }
}

TEST_CASE("cutaway caps: no material map for an oblique face or a flat volume") {
    const std::array<size_t, 3> dims{16, 16, 16};
    std::vector<uint8_t> v(dims[0] * dims[1] * dims[2], 200);
    CapSamples s;
    s.data = v.data(), s.type = ScalarType::UInt8, s.dims = dims, s.iso = 80;
    std::array<ImageAffine, 3> oblique{{{2, 0.3, 0.1}, {1, 0.1, 0.3}, {3, 0.2, 0.2}}};
    FaceMaterial<uint8_t> map;
    CHECK_FALSE(map.plan(oblique, Tile{0, 40, 0, 40}, s, v.data(), kWholeLo, {15, 15, 15}));
    s.dims = {16, 16, 1};
    std::array<ImageAffine, 3> flat{{{2, 0.3, 0.1}, {1, 0.1, 0.3}, {0, 0, 0}}};
    CHECK_FALSE(map.plan(flat, Tile{0, 40, 0, 40}, s, v.data(), kWholeLo, {15, 15, 0}));
}
