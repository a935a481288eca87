// SPDX-License-Identifier: BSD-3-Clause
// exposureCovered (render/cpu/cut_fragment_plan.h): a block's back sides are skipped only when
// every exposed sub-sample of its footprints' rectangle, within the image and the band, is
// covered already; one open sub-sample anywhere in that rectangle keeps them.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "render/cpu/cut_fragment_plan.h"

using namespace isoplane;

namespace {

constexpr int kW = 12, kH = 10, kK = 3;

struct Buffers {
    std::vector<uint16_t> exposed = std::vector<uint16_t>(kW * kH, 0), coverage = std::vector<uint16_t>(kW * kH, 0);
    Traversal t;
    Buffers() {
        t.exposed = exposed.data();
        t.coverage = coverage.data();
    }
    uint16_t& at(std::vector<uint16_t>& v, int col, int row) { return v[size_t(row * kW + col)]; }
};

CellWork cellAt(int fu, int fv) {
    CellWork w{};
    w.fu = fu, w.fv = fv;
    return w;
}

}  // namespace

TEST_CASE("exposureCovered holds only where no exposed sub-sample is free", "[cutaway]") {
    Buffers b;
    // Footprints at (2, 1) and (5, 4): the rectangle is columns 2..7, rows 1..6.
    const CellWork work[2] = {cellAt(2, 1), cellAt(5, 4)};
    CHECK(exposureCovered(b.t, work, 2, work[0], kK, kW, 0, kH));  // nothing exposed
    b.at(b.exposed, 7, 6) = 0x00F0;
    CHECK_FALSE(exposureCovered(b.t, work, 2, work[0], kK, kW, 0, kH));  // the rectangle's last pixel
    CHECK_FALSE(exposureCovered(b.t, work, 2, work[1], kK, kW, 0, kH));
    b.at(b.coverage, 7, 6) = 0x00F0;
    CHECK(exposureCovered(b.t, work, 2, work[0], kK, kW, 0, kH));  // covered now
    b.at(b.coverage, 7, 6) = 0x00E0;
    CHECK_FALSE(exposureCovered(b.t, work, 2, work[0], kK, kW, 0, kH));  // one sub-sample free
    // Outside the rectangle, the band or the image, an open sub-sample does not count.
    b.at(b.coverage, 7, 6) = 0xFFFF;
    b.at(b.exposed, 8, 6) = 0xFFFF, b.at(b.exposed, 2, 0) = 0xFFFF;
    CHECK(exposureCovered(b.t, work, 2, work[0], kK, kW, 0, kH));
    b.at(b.exposed, 3, 1) = 0x0001;
    CHECK_FALSE(exposureCovered(b.t, work, 2, work[1], kK, kW, 0, kH));
    CHECK(exposureCovered(b.t, work, 2, work[1], kK, kW, 2, kH));  // row 1 outside the band
    const CellWork edge[1] = {cellAt(kW - 2, kH - 2)};  // footprint past the image's corner
    b.at(b.exposed, kW - 1, kH - 1) = 0x8000;
    CHECK_FALSE(exposureCovered(b.t, edge, 1, edge[0], kK, kW, 0, kH));
    b.at(b.coverage, kW - 1, kH - 1) = 0x8000;
    CHECK(exposureCovered(b.t, edge, 1, edge[0], kK, kW, 0, kH));
}

TEST_CASE("exposureCovered is false without an exposure or without cells", "[cutaway]") {
    Buffers b;
    const CellWork work[1] = {cellAt(0, 0)};
    CHECK_FALSE(exposureCovered(b.t, work, 0, work[0], kK, kW, 0, kH));
    b.t.exposed = nullptr;
    CHECK_FALSE(exposureCovered(b.t, work, 1, work[0], kK, kW, 0, kH));
}
