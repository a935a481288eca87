// SPDX-License-Identifier: BSD-3-Clause
// The volume scan (render/cpu/volume_scan.h), a cell source: every surface cell of the volume
// once, in traversal order within each block, for views of every sign pattern.
#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "render/cpu/volume_scan.h"
#include "tests/render/cpu/cpu_scene.h"
#include "tests/render/straddling_cells.h"

using namespace isoplane;
using isoplane_test::CpuScene;

namespace {

std::vector<ViewSpec> signViews() {
    std::vector<ViewSpec> views;
    for (double az : {30.0, 120.0, 210.0, 300.0})
        for (double el : {25.0, -25.0}) {
            ViewSpec v;
            v.azimuth_deg = az, v.elevation_deg = el;
            views.push_back(v);
        }
    return views;
}

}  // namespace

TEST_CASE("the volume scan gives each surface cell once, in traversal order", "[cpu][volume_scan]") {
    for (const ViewSpec& view : signViews()) {
        CpuScene scene(view);
        scene.t.normals = NormalSource::Central;  // the scan keeps each cell's position
        Traversal& t = scene.t;
        BandCounters counters;
        const BandContext ctx(t, 0, t.height, scene.image, counters, nullptr);
        VolumeScanSource<uint8_t, true, AddOperator> source(ctx);
        std::vector<CellWork> work(kWorkCells);
        std::set<std::tuple<uint32_t, uint32_t, uint32_t>> seen;
        ScanCounts counts;
        size_t cells = 0;
        for (size_t visit = 0; visit < t.blocks.size(); ++visit) {
            source.advance(visit);
            const BlockScan<uint8_t> s = makeBlockScan(ctx, static_cast<const uint8_t*>(t.data),
                                                       separateSamples(t.values_type), work.data(), t.blocks[visit]);
            const int n = source.gather(s, counts);
            for (int k = 0; k < n; ++k) {
                const CellWork& w = work[size_t(k)];
                CHECK(seen.insert({w.x, w.y, w.z}).second);
                CHECK(w.x >= s.x0);
                CHECK(w.x < s.x0 + size_t(s.nx));
                if (k == 0) continue;
                // Rising along each axis whose d component is >= 0, z outermost, x innermost.
                const CellWork& p = work[size_t(k - 1)];
                auto key = [&](const CellWork& c) {
                    return std::make_tuple(t.d[2] >= 0 ? int64_t(c.z) : -int64_t(c.z),
                                           t.d[1] >= 0 ? int64_t(c.y) : -int64_t(c.y),
                                           t.d[0] >= 0 ? int64_t(c.x) : -int64_t(c.x));
                };
                CHECK(key(p) < key(w));
            }
            cells += size_t(n);
        }
        CHECK(cells == scene.surfaceCellCount());
        CHECK(counts.surface_cells == cells);
        CHECK(counts.cells_occluded == 0);
    }
}

TEST_CASE("the volume scan quantizes each cell as quantizeCellU8 does", "[cpu][volume_scan]") {
    CpuScene scene;
    scene.t.normals = NormalSource::Central;
    Traversal& t = scene.t;
    BandCounters counters;
    const BandContext ctx(t, 0, t.height, scene.image, counters, nullptr);
    VolumeScanSource<uint8_t, true, AddOperator> source(ctx);
    std::vector<CellWork> work(kWorkCells);
    ScanCounts counts;
    const uint8_t* v = static_cast<const uint8_t*>(t.data);
    const size_t X = t.dims[0], Y = t.dims[1];
    size_t checked = 0;
    for (size_t visit = 0; visit < t.blocks.size(); ++visit) {
        source.advance(visit);
        const BlockScan<uint8_t> s = makeBlockScan(ctx, v, separateSamples(t.values_type), work.data(), t.blocks[visit]);
        const int n = source.gather(s, counts);
        for (int k = 0; k < n; ++k) {
            const CellWork& w = work[size_t(k)];
            uint8_t samples[8], q[8];
            for (int i = 0; i < 8; ++i)
                samples[i] = v[(w.x + (i >> 2 & 1)) + X * ((w.y + (i >> 1 & 1)) + Y * (w.z + (i & 1)))];
            quantizeCellU8(scene.cell_lut, samples, q);
            CHECK(std::equal(q, q + 8, w.q));
            CHECK(w.slot == t.intensity->locate(q));
            // The real samples less the first one.
            CHECK(w.value[7] == float(double(samples[7]) - double(samples[0])));
            ++checked;
        }
    }
    CHECK(checked > 500);
}

TEST_CASE("the scan without a view gives the band scan's tuples", "[cpu][volume_scan]") {
    CpuScene scene;
    Traversal& t = scene.t;
    std::multiset<std::array<uint8_t, 8>> viewless, banded;
    forEachSurfaceTuple<uint8_t, true>(t, [&](const uint8_t* q) {
        std::array<uint8_t, 8> a;
        std::copy(q, q + 8, a.begin());
        viewless.insert(a);
    });
    BandCounters counters;
    const BandContext ctx(t, 0, t.height, scene.image, counters, nullptr);
    VolumeScanSource<uint8_t, true, AddOperator> source(ctx);
    std::vector<CellWork> work(kWorkCells);
    ScanCounts counts;
    for (size_t visit = 0; visit < t.blocks.size(); ++visit) {
        source.advance(visit);
        const int n = source.gather(makeBlockScan(ctx, static_cast<const uint8_t*>(t.data), separateSamples(t.values_type),
                                                  work.data(), t.blocks[visit]),
                                    counts);
        for (int k = 0; k < n; ++k) {
            std::array<uint8_t, 8> a;
            std::copy(work[size_t(k)].q, work[size_t(k)].q + 8, a.begin());
            banded.insert(a);
        }
    }
    CHECK(viewless.size() == scene.surfaceCellCount());
    CHECK(viewless == banded);
}

namespace {

// quantizeCellIntLanes against quantizeCell on cells that straddle iso: values near iso (a few,
// tens or thousands of units away) and anywhere in the type's range.
template <class I>
void checkCellLanes(std::mt19937& rng, double iso, double level, int r, int spread) {
    forStraddlingCells<I>(rng, iso, spread, 2000, [&](const I* x, const double* xd) {
        uint8_t a[8], b[8];
        quantizeCellIntLanes(x, iso, level, r, int(std::floor(level)), a);
        quantizeCell(xd, iso, level, r, int(std::floor(level)), b);
        INFO("iso " << iso << " level " << level << " r " << r);
        for (int k = 0; k < 8; ++k) REQUIRE(int(a[k]) == int(b[k]));
    });
}

}  // namespace

TEST_CASE("the scan's integer cells quantize in lanes exactly as quantizeCell does", "[cpu][volume_scan]") {
    std::mt19937 rng(24);
    for (double iso : {225.0, 224.5, 0.0, -0.25, 0.5, 32766.5, -32768.0, 100.000001, 65534.75, -127.5})
        for (double level : {3.5, 0.0, 3.0, 8.25})
            for (int r : {8, 10}) {
                if (!(level < r - 1)) continue;
                for (int spread : {1, 3, 40, 3000}) {
                    checkCellLanes<int16_t>(rng, iso, level, r, spread);
                    checkCellLanes<uint16_t>(rng, iso, level, r, spread);
                    checkCellLanes<int8_t>(rng, iso, level, r, spread);
                }
            }
}

#if ISOPLANE_SIMD_SSE41
namespace {

// cellLanes16 against the cell's eight samples read one by one, in the vertex order the scalar
// scan uses, over every cell of random rows (the full range of the type: sign and zero extension).
template <class T>
void checkCellLanes16(std::mt19937& rng) {
    constexpr int kRow = 12;
    std::vector<T> rows_data(4 * kRow);
    for (T& v : rows_data) v = T(rng());
    Rows<T> rows{rows_data.data(), rows_data.data() + kRow, rows_data.data() + 2 * kRow, rows_data.data() + 3 * kRow};
    for (int i = 0; i + 1 < kRow; ++i) {
        __m128i x03, x47;
        cellLanes16(rows, i, x03, x47);
        int32_t got[8];
        _mm_storeu_si128(reinterpret_cast<__m128i*>(got), x03);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(got + 4), x47);
        const T want[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                           rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
        for (int k = 0; k < 8; ++k) REQUIRE(got[k] == int32_t(want[k]));
    }
}

}  // namespace

TEST_CASE("a 16-bit cell's samples load as lanes in the cell's vertex order", "[cpu][volume_scan]") {
    std::mt19937 rng(25);
    for (int round = 0; round < 50; ++round) {
        checkCellLanes16<int16_t>(rng);
        checkCellLanes16<uint16_t>(rng);
    }
}
#endif

#if ISOPLANE_SIMD_SSE41
TEST_CASE("a uint8 cell's lanes give quantizeCellU8's tuple and the samples in vertex order", "[cpu][volume_scan]") {
    std::mt19937 rng(26);
    constexpr int kRow = 12;
    for (double iso : {0.5, 37.25, 127.5, 200.0, 254.5})
        for (double level : {3.5, 0.0, 6.25}) {
            const CellQuantLut lut = buildCellQuantLut(iso, level, 8);
            for (int round = 0; round < 40; ++round) {
                std::vector<uint8_t> data(4 * kRow);
                const int spread = round % 2 ? 255 : 6;
                for (uint8_t& v : data)
                    v = uint8_t(std::clamp(int(iso) - spread + int(rng() % uint32_t(2 * spread + 1)), 0, 255));
                const Rows<uint8_t> rows{data.data(), data.data() + kRow, data.data() + 2 * kRow, data.data() + 3 * kRow};
                for (int i = 0; i + 1 < kRow; ++i) {
                    const uint8_t x[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                                          rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
                    alignas(8) uint8_t lanes[8];
                    _mm_storel_epi64(reinterpret_cast<__m128i*>(lanes), cellLanes8(rows, i));
                    for (int k = 0; k < 8; ++k) REQUIRE(int(lanes[k]) == int(x[k]));
                    int above = 0;
                    for (uint8_t v : x) above += double(v) > iso;
                    if (above == 0 || above == 8) continue;  // the scan quantizes surface cells only
                    uint8_t a[8], b[8];
                    quantizeCellU8Lanes(lut, cellLanes8(rows, i), a);
                    quantizeCellU8(lut, x, b);
                    INFO("iso " << iso << " level " << level);
                    for (int k = 0; k < 8; ++k) REQUIRE(int(a[k]) == int(b[k]));
                }
            }
        }
}
#endif
