// SPDX-License-Identifier: BSD-3-Clause
// Ambiguous cells (saddles): tuples whose fitted linear function has A = B = C = 0. The table
// must flag them with area 0 and a finite normal, and the renderer must draw nothing for them and
// never a NaN (paper section 4.1 leaves the case open).
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/hardcases/hardcase_support.h"

using namespace isoplane;
using namespace isoplane_hard;

namespace {

// The cube's checkerboard: vertex i = 4x+2y+z gets hi when x+y+z is odd. Every edge joins a lo and
// a hi vertex and the configuration is symmetric under x -> 1-x, so every fit's gradient is 0.
void checkerboard(int lo, int hi, uint8_t v[8]) {
    for (int i = 0; i < 8; ++i) v[i] = uint8_t(((((i >> 2) ^ (i >> 1) ^ i) & 1) != 0) ? hi : lo);
}

bool straddles(const uint8_t v[8], double level) {
    bool above = false, below = false;
    for (int i = 0; i < 8; ++i) (v[i] > level ? above : below) = true;
    return above && below;
}

}  // namespace

TEST_CASE("checkerboard saddles are flagged ambiguous with area 0 by every method", "[hardcases][ambiguous]") {
    for (int r : {3, 4, 6, 8, 10})
        for (Method m : kMethods) {
            const Table& t = table(r, m);
            uint8_t v[8];
            for (int flip = 0; flip < 2; ++flip) {
                checkerboard(flip ? r - 1 : 0, flip ? 0 : r - 1, v);
                const LookupResult res = t.lookupFull(v);
                INFO("r " << r << " method " << methodName(m) << " flip " << flip);
                CHECK((res.flags & kFlagAmbiguous) != 0);
                CHECK((res.flags & kFlagEmpty) == 0);
                CHECK(res.plane.area == 0.0f);
                for (float c : res.plane.normal) CHECK(std::isfinite(c));
                CHECK(std::isfinite(res.residual));
            }
        }
}

TEST_CASE("every r = 3 tuple looks up to a finite, consistent entry", "[hardcases][ambiguous]") {
    // 3^8 = 6561 tuples at the integer level 1: vertices equal to the level count as below.
    for (Method m : kMethods) {
        const Table& t = table(3, m);
        int ambiguous = 0, holes = 0, bad = 0;
        uint8_t v[8];
        for (int code = 0; code < 6561; ++code) {
            int c = code;
            for (int i = 0; i < 8; ++i, c /= 3) v[i] = uint8_t(c % 3);
            const LookupResult res = t.lookupFull(v);
            const Isoplane& p = res.plane;
            const double len = std::sqrt(double(p.normal[0]) * p.normal[0] + double(p.normal[1]) * p.normal[1] +
                                         double(p.normal[2]) * p.normal[2]);
            bool ok = std::isfinite(p.area) && std::isfinite(len) && p.area >= 0 && p.area <= std::sqrt(2.0) + 1e-5;
            const bool empty = (res.flags & kFlagEmpty) != 0;
            ok = ok && (empty == !straddles(v, 1.0));
            if (empty || (res.flags & (kFlagAmbiguous | kFlagHole))) ok = ok && p.area == 0;
            if (p.area > 0) ok = ok && std::fabs(len - 1) < 1e-5;
            ambiguous += (res.flags & kFlagAmbiguous) ? 1 : 0;
            holes += (res.flags & kFlagHole) ? 1 : 0;
            if (!ok && bad++ < 5)
                FAIL_CHECK("tuple " << int(v[0]) << int(v[1]) << int(v[2]) << int(v[3]) << int(v[4]) << int(v[5])
                                    << int(v[6]) << int(v[7]) << " method " << methodName(m) << ": area " << p.area
                                    << " |n| " << len << " flags " << flagNames(res.flags));
        }
        INFO("method " << methodName(m) << ": " << ambiguous << " ambiguous, " << holes << " holes");
        CHECK(bad == 0);
        CHECK(ambiguous >= 2);  // at least the two checkerboards
    }
}

TEST_CASE("a volume of saddle cells renders an empty, finite image in every mode", "[hardcases][ambiguous]") {
    // A 3-D checkerboard of 0 and 2 around iso 1: every cell is a surface cell and a saddle, in
    // every quantization mode (clamp step 1 and the scale and cell windows all map 0, 2 to the
    // range's ends or to level -+ 1, which is again a checkerboard).
    OwnedVolume vol = makeVolume<uint8_t>({17, 15, 13}, [](size_t x, size_t y, size_t z) {
        return ((x + y + z) & 1) ? 2.0 : 0.0;
    }, ScalarType::UInt8);
    Renderer renderer(vol.volume);
    for (int r : {3, 8})
        for (Method m : kMethods)
            for (QuantMode q : kQuantModes) {
                RenderStats st;
                const Image im = renderer.render(table(r, m), renderOptions(1.0, q), &st);
                INFO("r " << r << " " << methodName(m) << " " << quantModeName(q));
                checkImage(im, "saddles");
                CHECK(st.surface_cells == 16u * 14u * 12u);
                CHECK(alphaSum(im) == 0.0);
                CHECK(st.projected_area == 0.0);
            }
}

TEST_CASE("saddles embedded in a sphere leave the rest of the image untouched", "[hardcases][ambiguous]") {
    // The 48^3 sphere with an 8^3 checkerboard of 0/255 in one empty corner: the corner's interior
    // cells are saddles (nothing drawn), its border cells are ordinary surface cells. Pixels whose
    // rays miss the corner's box show the sphere exactly as without the checkerboard.
    const size_t n = 48;
    auto sphere = [n](size_t x, size_t y, size_t z) {
        const double c = (n - 1) / 2.0, d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
        return std::fmin(255.0, std::fmax(0.0, std::round(127.5 - (d - 0.3 * n) * 255.0 / 8.0)));
    };
    OwnedVolume plain = makeVolume<uint8_t>({n, n, n}, sphere, ScalarType::UInt8);
    OwnedVolume mixed = makeVolume<uint8_t>({n, n, n}, [&](size_t x, size_t y, size_t z) {
        if (x < 8 && y < 8 && z >= n - 8) return ((x + y + z) & 1) ? 255.0 : 0.0;
        return sphere(x, y, z);
    }, ScalarType::UInt8);
    Renderer a(plain.volume), b(mixed.volume);
    for (QuantMode q : kQuantModes) {
        RenderOptions o = renderOptions(127.5, q, 30, 20);
        const Image ia = a.render(table(8, Method::EdgeCrossings), o);
        const Image ib = b.render(table(8, Method::EdgeCrossings), o);
        INFO(quantModeName(q));
        checkImage(ia, "sphere");
        checkImage(ib, "sphere with saddles");
        REQUIRE(ia.width == ib.width);
        const Camera cam = makeCamera(o.view, plain.volume.dims, plain.volume.spacing);
        // The corner box's pixel rectangle, one pixel wider for the footprints.
        double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
        for (int i = 0; i < 8; ++i) {
            const std::array<double, 3> p{(i & 4) ? 8.0 : 0.0, (i & 2) ? 8.0 : 0.0, (i & 1) ? double(n - 1) : n - 9.0};
            x0 = std::fmin(x0, cam.px(p)), x1 = std::fmax(x1, cam.px(p));
            y0 = std::fmin(y0, cam.py(p)), y1 = std::fmax(y1, cam.py(p));
        }
        size_t differ = 0, outside = 0;
        for (int y = 0; y < ia.height; ++y)
            for (int x = 0; x < ia.width; ++x) {
                if (x >= x0 - 2 && x <= x1 + 2 && y >= y0 - 2 && y <= y1 + 2) continue;
                ++outside;
                for (int c = 0; c < 4; ++c) differ += ia.pixel(x, y)[c] != ib.pixel(x, y)[c] ? 1 : 0;
            }
        CHECK(outside > size_t(ia.width * ia.height) / 2);
        CHECK(differ == 0);
    }
}
