// SPDX-License-Identifier: BSD-3-Clause
// The second-sheet ray test (render/cpu/second_sheets.h): which sub-samples' rays rise through the
// isovalue inside a cell, against cells whose crossings are known.
#include <catch2/catch.hpp>

#include "render/cpu/second_sheets.h"

using namespace isoplane;

namespace {

// Rays along +z through the plane z = 0.5, footprint pixel (cc, rr) covering x in [2 cc, 2 cc + 2)
// and y in [rr, rr + 1): the sub-samples of the pixel's left half lie over the cell, the right
// half's beside it.
FragmentPoints raysAlongZ() {
    FragmentPoints p;
    for (int k = 0; k < 3; ++k) p.origin[k] = 0, p.col[k] = 0, p.row[k] = 0, p.e[k] = 0;
    p.origin[2] = 0.5f, p.col[0] = 2.0f, p.row[1] = 1.0f, p.e[2] = 1.0f;
    return p;
}

// A cell whose values are low at z = 0 and high at z = 1 (rising along the rays), or the reverse.
struct Cell {
    float v[8];
    float iso = 0.5f;
};
Cell cellAlongZ(bool rising) {
    Cell s;
    for (int i = 0; i < 8; ++i) s.v[i] = ((i & 1) != 0) == rising ? 1.0f : 0.0f;  // vertex 4 x + 2 y + z
    return s;
}
uint32_t entering(const Cell& c, const FragmentPoints& rays, int cc, int rr, uint32_t bits) {
    keepSubSamplesEnteringCell(c.v, c.iso, rays, &cc, &rr, &bits, 1);
    return bits;
}

}  // namespace

TEST_CASE("second sheets: only sub-samples whose rays enter the layer in the cell count", "[cpu][over]") {
    const FragmentPoints rays = raysAlongZ();
    const Cell rising = cellAlongZ(true);
    // Columns 0 and 1 of the 4 x 4 sub-samples lie at x = 0.25, 0.75 (inside), 2 and 3 at 1.25, 1.75.
    CHECK(entering(rising, rays, 0, 0, 0xffffu) == 0x3333u);
    CHECK(entering(rising, rays, 0, 0, 0x00f0u) == 0x0030u);
    CHECK(entering(rising, rays, 0, 0, 0) == 0u);
    // The next pixel's rays pass beside the cell; a ray leaving the layer is no entry.
    CHECK(entering(rising, rays, 1, 0, 0xffffu) == 0u);
    CHECK(entering(cellAlongZ(false), rays, 0, 0, 0xffffu) == 0u);
    // A cell the isovalue does not cross.
    Cell below = rising;
    below.iso = 2.0f;
    CHECK(entering(below, rays, 0, 0, 0xffffu) == 0u);
    // Several pixels at once share the lanes: each keeps its own sub-samples.
    const int cc[3] = {0, 1, 0}, rr[3] = {0, 0, 1};
    uint32_t bits[3] = {0x0137u, 0xffffu, 0x8001u};
    keepSubSamplesEnteringCell(rising.v, rising.iso, rays, cc, rr, bits, 3);
    CHECK(bits[0] == 0x0133u);
    CHECK(bits[1] == 0u);
    CHECK(bits[2] == 0u);  // y of row 1 lies beside the cell
}
