// SPDX-License-Identifier: BSD-3-Clause
// Quantization (render/quantize.h): the maps' formulas and the inside/outside guarantee.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <algorithm>
#include <random>

#include "formats/volume/volume.h"
#include "render/quantize.h"
#include "runtime/isoplane.h"
#include "tests/render/straddling_cells.h"

using namespace isoplane;

namespace {

bool inside(const QuantMap& m, uint8_t q) { return q > m.level; }

}  // namespace

TEST_CASE("clamp mode keeps unit steps around the isovalue and clamps the rest") {
    const QuantMap m = makeClampMap(80, 3.5, 8, 1.0);
    // r = 8, level 3.5: the data values 77..84 keep their own level, the rest clamp.
    const int expect[] = {0, 0, 1, 2, 3, 4, 5, 6, 7, 7};
    for (int k = 0; k < 10; ++k) CHECK(int(quantize(m, 76 + k)) == expect[k]);
    CHECK(int(quantize(m, -1e9)) == 0);
    CHECK(int(quantize(m, 1e9)) == 7);
    const QuantMap wide = makeClampMap(100, 3.5, 8, 10.0);
    CHECK(int(quantize(wide, 111)) == 5);  // t = 3.5 + 1.1 = 4.6 -> 5
    CHECK(int(quantize(wide, 95)) == 3);   // t = 3.0
}

TEST_CASE("scale mode maps the larger half of the window onto its half of the range") {
    // iso 80 in [0, 255]: the upper half (175 units) limits s = 3.5 / 175.
    const QuantMap m = makeScaleMap(80, 3.5, 8, 0, 255);
    CHECK(m.scale == Approx(3.5 / 175));
    CHECK(int(quantize(m, 255)) == 7);
    CHECK(int(quantize(m, 0)) == 2);  // t = 3.5 - 80 * 0.02 = 1.9 -> 2
    const QuantMap sym = makeScaleMap(127.5, 3.5, 8, 0, 255);
    CHECK(int(quantize(sym, 0)) == 0);
    CHECK(int(quantize(sym, 255)) == 7);
    CHECK_THROWS_AS(makeScaleMap(300, 3.5, 8, 0, 255), Error);
    CHECK_THROWS_AS(makeScaleMap(255, 3.5, 8, 0, 255), Error);  // nothing above iso
    CHECK_THROWS_AS(makeClampMap(1, 7, 8, 1), Error);          // level must be < r-1
    CHECK_THROWS_AS(makeClampMap(1, 3.5, 11, 1), Error);
}

TEST_CASE("every mode preserves inside and outside (q > level' iff x > iso)") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double tiny = std::numeric_limits<double>::denorm_min();
    for (int r = kMinRange; r <= kMaxRange; ++r) {
        for (double level : {0.5 * (r - 1), 0.0, double(r - 2), 0.5, (r - 1) * 0.3}) {
            if (!(level < r - 1)) continue;
            for (double iso : {0.0, 80.0, -3.25, 1e6}) {
                const QuantMap maps[] = {makeClampMap(iso, level, r, 1.0), makeClampMap(iso, level, r, 1e-3),
                                         makeScaleMap(iso, level, r, iso - 100, iso + 7)};
                for (const QuantMap& m : maps) {
                    std::vector<double> xs = {iso, std::nextafter(iso, 1e300), std::nextafter(iso, -1e300),
                                              iso + tiny, iso - tiny, iso + 0.5, iso - 0.5, 1e300, -1e300};
                    for (int i = 0; i < 2000; ++i) xs.push_back(iso + u(rng) * std::pow(10.0, u(rng) * 6));
                    for (double x : xs) {
                        const uint8_t q = quantize(m, x);
                        REQUIRE(int(q) < r);
                        REQUIRE(inside(m, q) == (x > iso));
                    }
                }
                // Cell mode: random straddling cells.
                for (int i = 0; i < 2000; ++i) {
                    double x[8];
                    for (double& v : x) v = iso + u(rng) * 50;
                    x[i % 8] = iso + std::fabs(x[i % 8] - iso) + tiny;  // one above
                    x[(i + 3) % 8] = iso - std::fabs(u(rng));          // one at or below
                    if (i % 5 == 0) x[(i + 5) % 8] = iso;
                    uint8_t q[8];
                    quantizeCell(x, iso, level, r, int(std::floor(level)), q);
                    for (int k = 0; k < 8; ++k) {
                        REQUIRE(int(q[k]) < r);
                        REQUIRE((q[k] > level) == (x[k] > iso));
                    }
                }
            }
        }
    }
}

TEST_CASE("NaN samples count as outside") {
    const QuantMap m = makeClampMap(0, 3.5, 8, 1);
    CHECK(int(quantize(m, std::nan(""))) <= 3);
}

TEST_CASE("cell mode uses the cell's own range") {
    // Values 0..64 around iso 32 (the paper's ramp: 255 over 8 voxels): full use of 0..7.
    const double x[8] = {0, 16, 24, 31, 33, 40, 48, 64};
    uint8_t q[8];
    quantizeCell(x, 32, 3.5, 8, 3, q);
    CHECK(int(q[0]) == 0);
    CHECK(int(q[7]) == 7);
    CHECK(int(q[3]) == 3);
    CHECK(int(q[4]) == 4);
}

TEST_CASE("the uint8 LUT and the quantized copy agree with the map") {
    const QuantMap m = makeScaleMap(40.5, 3.5, 8, 0, 255);
    const auto lut = buildQuantLut(m);
    std::vector<uint8_t> samples(256);
    for (int v = 0; v < 256; ++v) samples[v] = uint8_t(v);
    Volume vol;
    vol.dims = {16, 16, 1};
    vol.type = ScalarType::UInt8;
    vol.data = samples.data();
    const std::vector<uint8_t> copy = quantizeVolume(vol, m);
    for (int v = 0; v < 256; ++v) {
        CHECK(lut[v] == quantize(m, v));
        CHECK(copy[v] == lut[v]);
        CHECK((lut[v] > 3.5) == (v > 40.5));
    }
    std::vector<int16_t> s16 = {-300, 0, 40, 41, 500, 32767};
    Volume v16;
    v16.dims = {6, 1, 1};
    v16.type = ScalarType::Int16;
    v16.data = s16.data();
    const std::vector<uint8_t> c16 = quantizeVolume(v16, m);
    for (size_t i = 0; i < s16.size(); ++i) CHECK((c16[i] > 3.5) == (s16[i] > 40.5));
}

TEST_CASE("the uint8 cell-mode tables give exactly quantizeCell's result") {
    std::mt19937 rng(11);
    for (double iso : {80.0, 79.5, 0.0, 254.5, 127.5}) {
        for (double level : {3.5, 0.0, 3.0}) {
            const CellQuantLut lut = buildCellQuantLut(iso, level, 8);
            for (int i = 0; i < 20000; ++i) {
                uint8_t x[8];
                double xd[8];
                int above = 0;
                for (int k = 0; k < 8; ++k) {
                    x[k] = uint8_t(i % 3 == 0 ? rng() % 256 : std::clamp<int>(int(iso) - 20 + int(rng() % 41), 0, 255));
                    xd[k] = x[k];
                    above += x[k] > iso;
                }
                if (above == 0 || above == 8) continue;  // cell mode quantizes surface cells only
                uint8_t a[8], b[8];
                quantizeCellU8(lut, x, a);
                quantizeCell(xd, iso, level, 8, int(std::floor(level)), b);
                for (int k = 0; k < 8; ++k) REQUIRE(a[k] == b[k]);
            }
        }
    }
}

template <class I>
void checkIntegerCells(std::mt19937& rng, double iso, double level, int r, int spread) {
    forStraddlingCells<I>(rng, iso, spread, 3000, [&](const I* x, const double* xd) {
        uint8_t a[8], b[8];
        quantizeCellInt(x, iso, level, r, int(std::floor(level)), a);
        quantizeCell(xd, iso, level, r, int(std::floor(level)), b);
        for (int k = 0; k < 8; ++k) REQUIRE(a[k] == b[k]);
    });
}

TEST_CASE("integer cells of 8 and 16 bits quantize exactly as quantizeCell does") {
    std::mt19937 rng(12);
    for (double iso : {225.0, 224.5, 0.0, -0.25, 0.5, 32766.5, -32768.0, 100.000001}) {
        for (double level : {3.5, 0.0, 3.0, 8.25}) {
            for (int r : {8, 10}) {
                if (!(level < r - 1)) continue;
                for (int spread : {3, 40, 3000}) {
                    checkIntegerCells<int16_t>(rng, iso, level, r, spread);
                    checkIntegerCells<uint16_t>(rng, iso, level, r, spread);
                    checkIntegerCells<int8_t>(rng, iso, level, r, spread);
                }
            }
        }
    }
}

TEST_CASE("every cell-mode table value a cell can read is quantizeValue's") {
    for (double iso : {80.0, 79.5, 0.0, 0.25, 254.5, 127.5, 255.0, -3.0, 300.0, 1.0 / 3.0})
        for (double level : {3.5, 0.0, 3.0, 8.25})
            for (int r : {8, 10}) {
                if (!(level < r - 1)) continue;
                const CellQuantLut lut = buildCellQuantLut(iso, level, r);
                const int below_max = int(std::floor(level));
                size_t checked = 0;
                for (int e = 0; e < 256; ++e) {
                    // Row lo = e of the lower side holds x >= lo; row hi = e of the upper side x <= hi.
                    if (lut.down[e] != HUGE_VAL)
                        for (int x = e; x < 256; ++x, ++checked)
                            REQUIRE(int(lut.q_down[size_t(e) * 256 + size_t(x)]) ==
                                    int(quantizeValue(double(x), iso, level, lut.down[e], r, below_max)));
                    if (lut.up[e] != HUGE_VAL)
                        for (int x = 0; x <= e; ++x, ++checked)
                            REQUIRE(int(lut.q_up[size_t(e) * 256 + size_t(x)]) ==
                                    int(quantizeValue(double(x), iso, level, lut.up[e], r, below_max)));
                }
                INFO("iso " << iso << " level " << level << " r " << r);
                CHECK((checked > 0 || (level == 0 && iso >= 255)));
            }
}
