// SPDX-License-Identifier: BSD-3-Clause
// Cut-aways (render/cutaway.h) in the renderer: what keeps the whole volume draws the image without
// a cut bit for bit; cut blocks are never visited; a cut fragment keeps exactly the sub-samples on
// the kept side; without a cap the inside the cut exposes is drawn, as close to the reference as
// the uncut image, and only there; caps cover the cut face where it passes through material;
// occlusion, threads and refusals; the rims where a crop face meets the surface.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/camera/camera.h"
#include "render/cutaway.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "tests/render/cut_scenes.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

constexpr size_t kN = 64;

RenderOptions sphereOptions(double az, double el) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.view.azimuth_deg = az;
    o.view.elevation_deg = el;
    o.threads = 1;
    o.composite = CompositeMode::Coverage;
    o.normals = NormalSource::Central;
    return o;
}

}  // namespace

TEST_CASE("cutaway: a crop of the whole volume and planes beyond it draw the uncut image bit for bit") {
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    const double last = double(kN - 1);
    for (auto view : {std::array<double, 2>{30, 20}, {-120, -45}}) {
        RenderOptions o = sphereOptions(view[0], view[1]);
        const Image whole = renderer.render(testTable(), o);
        RenderOptions cropped = o;
        cropped.cut = crop(0, last, 0, last, 0, last);
        cropped.cut.cap = true;
        CHECK(sameImage(renderer.render(testTable(), cropped), whole));
        RenderOptions planes = o;
        planes.cut.planes = {{1, 0, 0, last}, {0, -1, 0, 0}, {1, 1, 1, 3 * last + 1}};
        CHECK(sameImage(renderer.render(testTable(), planes), whole));
    }
}

TEST_CASE("cutaway: an octant's crop visits only that octant's blocks and draws only inside its box") {
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    // Seen from the octant's side (from below, -x, -y): its part of the sphere faces the eye.
    RenderOptions o = sphereOptions(210, -20);
    o.skip = true;
    RenderStats whole_st, oct_st;
    renderer.render(testTable(), o, &whole_st);
    const double half = double(kN) / 2;  // 32: a block boundary
    o.cut = crop(0, half, 0, half, 0, half);
    const Image im = renderer.render(testTable(), o, &oct_st);
    INFO("blocks visited " << oct_st.blocks_visited << " of " << whole_st.blocks_visited << ", cut away "
                           << oct_st.blocks_cut_away);
    CHECK(oct_st.blocks_cut_away > 0);
    // The octant's blocks and the neighbours its polygons' dilation reaches into.
    CHECK(oct_st.blocks_visited * 4 <= whole_st.blocks_visited);
    CHECK(oct_st.blocks_cut_away + oct_st.blocks_visited + oct_st.blocks_empty <= oct_st.blocks_total);
    CHECK(oct_st.cells_cut > 0);
    // Every covered pixel lies within the projection of the octant's box (a pixel to spare).
    const Camera cam = makeCamera(o.view, vol.dims, vol.spacing);
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (int i = 0; i < 8; ++i) {
        const std::array<double, 3> p{(i & 1) ? half : 0, (i & 2) ? half : 0, (i & 4) ? half : 0};
        u0 = std::min(u0, cam.px(p)), u1 = std::max(u1, cam.px(p));
        v0 = std::min(v0, cam.py(p)), v1 = std::max(v1, cam.py(p));
    }
    size_t outside = 0, covered = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            if (im.rgba[4 * (size_t(y) * im.width + x) + 3] == 0) continue;
            ++covered;
            outside += x + 1 < u0 - 1 || x > u1 + 1 || y + 1 < v0 - 1 || y > v1 + 1;
        }
    CHECK(covered > 100);
    CHECK(outside == 0);
}

TEST_CASE("cutaway: a half-space seen from its cut side shows the inside, and the cap disc with the cap") {
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    const double c = (double(kN) - 1) / 2, R = sphereRadius(kN);
    // The eye on +x (azimuth 0, elevation 0), the half x > c cut away: the sphere's far half is seen
    // from inside, all back faces, which the cut exposes.
    RenderOptions o = sphereOptions(0, 0);
    o.cut.planes = {{1, 0, 0, c}};
    const Camera cam = makeCamera(o.view, vol.dims, vol.spacing);
    const int x = int(cam.px({c, c, c})), y = int(cam.py({c, c, c}));
    const std::array<double, 3> lit = shade(o.lighting, {1, 0, 0}, cam.d);
    const double disc = 3.14159265358979 * R * R;
    const Image open = renderer.render(testTable(), o);
    INFO("alpha without cap " << alphaSum(open) << " of a disc of " << disc);
    CHECK(std::fabs(alphaSum(open) / disc - 1) < 0.03);
    // The centre pixel is the far pole's inside, its normal turned to the eye: lit head-on.
    const float* inside = open.rgba.data() + 4 * (size_t(y) * open.width + x);
    CHECK(inside[3] == 1.0f);
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(inside[k] - lit[k]) < 0.02);
    o.cut.cap = true;
    RenderStats cap_st;
    const Image capped = renderer.render(testTable(), o, &cap_st);
    INFO("alpha with cap " << alphaSum(capped) << ", pixels capped " << cap_st.pixels_capped);
    CHECK(std::fabs(alphaSum(capped) / disc - 1) < 0.03);
    CHECK(cap_st.pixels_capped > 0);
    // The centre pixel is the cap's, lit head-on by the headlight: the face's colour, opaque.
    const float* px = capped.rgba.data() + 4 * (size_t(y) * capped.width + x);
    CHECK(px[3] == 1.0f);
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(px[k] - lit[k]) < 1.0 / 255 + 1e-6);
}

TEST_CASE("cutaway: without the cap a cut image is as close to the reference as the uncut one") {
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    const double c = (double(kN) - 1) / 2;
    auto psnrOf = [&](const Cutaway& cut) {
        RenderOptions o = sphereOptions(30, 20);
        o.cut = cut;
        ReferenceOptions ro;
        ro.iso = o.iso, ro.cut = cut, ro.view = o.view, ro.lighting = o.lighting, ro.threads = 1;
        ro.normals = ReferenceNormals::CentralDifference;
        return compareImages(renderReference(vol, ro), renderer.render(testTable(), o)).psnr;
    };
    Cutaway half;
    // The eye is on +x, +y, +z: the half and the quarter facing it cut away, the inside shows.
    half.planes = {{1, 0.5, 0.3, 1.8 * c}};
    Cutaway quarter = crop(0, c, 0, double(kN) - 1, 0, c);
    const double whole = psnrOf(Cutaway()), halved = psnrOf(half), cropped = psnrOf(quarter);
    INFO("PSNR uncut " << whole << " dB, clipped " << halved << " dB, cropped " << cropped << " dB");
    // Front faces only, the cut open halves would show the far inner wall missing: far below.
    CHECK(halved >= whole - 0.5);
    CHECK(cropped >= whole - 0.5);
}

TEST_CASE("cutaway: back sides are drawn only at sub-samples whose ray enters through a cut face") {
    // A ramp rising along x, material beyond x = 15.5: seen from +x its surface is a back face,
    // behind the volume box's face x = 31 (not drawn, as without a cut) and behind the cut face
    // y = 16 (drawn where that face is in material).
    constexpr size_t n = 32;
    std::vector<uint8_t> samples(n * n * n);
    for (size_t i = 0; i < samples.size(); ++i) samples[i] = uint8_t(4 * (i % n));
    Volume vol;
    vol.dims = {n, n, n};
    vol.data = samples.data();
    Renderer renderer(vol);
    for (double az : {25.0, -25.0}) {
        RenderOptions o = sphereOptions(az, 15);
        o.iso = 62;
        CHECK(alphaSum(renderer.render(testTable(), o)) == 0);
        o.cut.planes = {{0, az > 0 ? 1.0 : -1.0, 0, az > 0 ? 16.0 : -16.0}};
        const Image im = renderer.render(testTable(), o);
        KeptRegion region = makeKeptRegion(o.cut, vol.dims, vol.spacing);
        planEntryFaces(region, makeCamera(o.view, vol.dims, vol.spacing));
        REQUIRE(region.faces.size() == 1);
        size_t beyond = 0, covered = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                const float alpha = im.rgba[4 * (size_t(y) * im.width + x) + 3];
                covered += alpha > 0;
                beyond += alpha * 16 > float(__builtin_popcount(faceMask(region.faces[0], x, y))) + 1e-3f;
            }
        INFO("azimuth " << az << ": pixels covered " << covered << ", beyond the cut face " << beyond);
        CHECK(covered > 50);
        CHECK(beyond == 0);
    }
}

TEST_CASE("cutaway: the other half seen from outside is the uncut sphere's image within the cut's pixels") {
    // The eye on -x sees the kept half x <= c from outside: its image covers the same disc.
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    const double c = (double(kN) - 1) / 2;
    RenderOptions o = sphereOptions(180, 0);
    const Image whole = renderer.render(testTable(), o);
    o.cut.planes = {{1, 0, 0, c}};
    RenderStats st;
    const Image half = renderer.render(testTable(), o, &st);
    CHECK(st.cells_cut > 0);
    REQUIRE(half.rgba.size() == whole.rgba.size());
    // The cut runs along the silhouette (the great circle x = c): only pixels near it may differ.
    const Camera cam = makeCamera(o.view, vol.dims, vol.spacing);
    const double cu = cam.px({c, c, c}), cv = cam.py({c, c, c}), R = sphereRadius(kN);
    size_t differ_near = 0, differ_far = 0;
    for (int y = 0; y < whole.height; ++y)
        for (int x = 0; x < whole.width; ++x) {
            const size_t p = 4 * (size_t(y) * whole.width + x);
            const bool same = std::memcmp(&half.rgba[p], &whole.rgba[p], 4 * sizeof(float)) == 0;
            const double r = std::hypot(x + 0.5 - cu, y + 0.5 - cv);
            (std::fabs(r - R) < 2.5 ? differ_near : differ_far) += !same;
        }
    INFO("pixels differing near the silhouette " << differ_near);
    CHECK(differ_far == 0);
}

TEST_CASE("cutaway: occlusion and the thread count do not change a cut or capped image") {
    const Volume vol = makeSphereVolume(kN);
    Renderer renderer(vol);
    RenderOptions o = sphereOptions(35, 25);
    o.cut.planes = {{0.3, 0.8, -0.5, 5.0}, {-1, 0.2, 0.1, -10}};
    o.cut.has_crop = true;
    o.cut.crop = {{{3.5, 60}, {0, 50.25}, {8, 63}}};
    for (bool cap : {false, true}) {
        o.cut.cap = cap;
        const Image base = renderer.render(testTable(), o);
        RenderOptions no_occlusion = o;
        no_occlusion.occlusion = false;
        CHECK(sameImage(renderer.render(testTable(), no_occlusion), base));
        RenderOptions no_skip = o;
        no_skip.skip = false;
        CHECK(sameImage(renderer.render(testTable(), no_skip), base));
        for (int threads : {2, 3, 7}) {
            RenderOptions many = o;
            many.threads = threads;
            CHECK(sameImage(renderer.render(testTable(), many), base));
        }
    }
}

TEST_CASE("cutaway: bad cuts and what cut-aways are not drawn with are refused") {
    const Volume vol = makeSphereVolume(16);
    Renderer renderer(vol);
    auto refused = [&](const RenderOptions& o, const char* words) {
        try {
            renderer.render(testTable(), o);
        } catch (const Error& e) {
            INFO(e.what());
            CHECK(std::string(e.what()).find(words) != std::string::npos);
            return true;
        }
        return false;
    };
    RenderOptions o = sphereOptions(30, 20);
    RenderOptions outside = o;
    outside.cut = crop(0, 15.5, 0, 4, 0, 4);
    CHECK(refused(outside, "outside the volume's samples 0:15"));
    RenderOptions many = o;
    for (int i = 0; i < 7; ++i) many.cut.planes.push_back({1, 0, 0, double(i)});
    CHECK(refused(many, "At most 6 clip planes"));
    RenderOptions zero = o;
    zero.cut.planes = {{0, 0, 0, 1}};
    CHECK(refused(zero, "not zero"));
    RenderOptions infinite = o;
    infinite.cut.planes = {{1, 0, 0, INFINITY}};
    CHECK(refused(infinite, "finite"));
    RenderOptions cap_alone = o;
    cap_alone.cut.cap = true;
    CHECK(refused(cap_alone, "needs a clip plane"));
    RenderOptions paper = o;
    paper.composite = CompositeMode::Add;
    paper.cut = crop(0, 8, 0, 8, 0, 8);
    CHECK(refused(paper, "need coverage compositing"));
}

TEST_CASE("cutaway: boxes against the kept region") {
    Cutaway cut;
    cut.planes = {{1, 0, 0, 10}};  // keep x <= 10 (world), spacing 2 along x: index x <= 5
    const KeptRegion r = makeKeptRegion(cut, {32, 32, 32}, {2, 1, 1});
    REQUIRE(r.cuts.size() == 1);
    const double in_lo[3] = {0, 0, 0}, in_hi[3] = {5, 3, 3};
    const double cut_lo[3] = {4, 0, 0}, cut_hi[3] = {6, 1, 1};
    const double out_lo[3] = {5.01, 0, 0}, out_hi[3] = {9, 1, 1};
    CHECK(boxSide(r, in_lo, in_hi) == BoxSide::Inside);
    CHECK(boxSide(r, cut_lo, cut_hi) == BoxSide::Cut);
    CHECK(boxSide(r, out_lo, out_hi) == BoxSide::Outside);
    // A plane keeping the whole box is dropped.
    Cutaway beyond;
    beyond.planes = {{1, 0, 0, 62}};
    CHECK(makeKeptRegion(beyond, {32, 32, 32}, {2, 1, 1}).empty());
}

TEST_CASE("cutaway: a block's cell layers give every cell the side cellRangeSide gives it") {
    Cutaway cut = crop(3, 20.5, 7.9375, 40, 0, 33);
    cut.planes = {{1, 0, 0, 30}, {0.6, -0.5, 0.62, 9}};  // one along an axis, one oblique
    const KeptRegion r = makeKeptRegion(cut, {48, 48, 48}, {1, 1.5, 0.75});
    REQUIRE(r.cuts.size() == 7);
    int sides_seen[3] = {0, 0, 0};
    for (size_t bz = 0; bz < 48; bz += 8)
        for (size_t by = 0; by < 48; by += 8)
            for (size_t bx = 0; bx < 48; bx += 8) {
                const size_t first[3] = {bx, by, bz};
                const int count[3] = {8, 8, 7};
                const BlockCellSides s = blockCellSides(r, first, count);
                CHECK(s.oblique);
                for (int z = 0; z < count[2]; ++z)
                    for (int y = 0; y < count[1]; ++y)
                        for (int x = 0; x < count[0]; ++x) {
                            const size_t cell[3] = {bx + size_t(x), by + size_t(y), bz + size_t(z)};
                            const int one[3] = {1, 1, 1};
                            const BoxSide want = cellRangeSide(r, cell, one);
                            const bool out = (s.outside[0] >> x | s.outside[1] >> y | s.outside[2] >> z) & 1;
                            const bool crossed = (s.cut[0] >> x | s.cut[1] >> y | s.cut[2] >> z) & 1;
                            const BoxSide oblique = obliqueCellSide(r, cell);
                            const BoxSide got = out || oblique == BoxSide::Outside ? BoxSide::Outside
                                                : crossed || oblique == BoxSide::Cut ? BoxSide::Cut
                                                                                     : BoxSide::Inside;
                            REQUIRE(got == want);
                            ++sides_seen[int(want)];
                        }
            }
    CHECK(sides_seen[0] > 0);
    CHECK(sides_seen[1] > 0);
    CHECK(sides_seen[2] > 0);
}

TEST_CASE("cutaway: a fragment's cut over its footprint keeps the sub-samples each half-space's test keeps") {
    Cutaway cut = crop(10, 20, 10, 20, 10, 20);
    cut.planes = {{0.3, 0.9, -0.2, 12}};
    const KeptRegion r = makeKeptRegion(cut, {32, 32, 32}, {1, 1, 1});
    CoverageView view;
    view.a = {0.8, 0.25, -0.3};
    view.b = {-0.2, 0.7, 0.45};
    view.e = {0.35, -0.4, 0.85};
    view.vertex0 = {0.6, 1.3};
    int dropped = 0, none = 0, tested = 0;
    for (int k = 0; k < 400; ++k) {
        const float n[3] = {float(std::sin(0.7 * k)), float(std::cos(1.3 * k)), 0.9f + 0.1f * float(k % 3)};
        const float rho = 0.2f + 0.003f * float(k);
        const std::array<size_t, 3> cell{size_t(8 + k % 15), size_t(9 + k % 13), size_t(8 + k % 14)};
        const float fu = 0.1f * float(k % 10), fv = 0.05f * float(k % 20);
        for (int K : {2, 3, 5}) {
            const FragmentCut fit = fragmentCut(r, view, n, rho, cell, fu, fv, K);
            // A footprint too large to hold anything wholly: every half-space the cell crosses kept.
            const FragmentCut all = fragmentCut(r, view, n, rho, cell, fu, fv, 1 << 20);
            dropped += fit.count < all.count;
            none += fit.none && !all.none;
            for (int row = 0; row < K; ++row)
                for (int col = 0; col < K; ++col) {
                    // The reference: every sub-sample's own float test.
                    uint32_t want = 0;
                    for (int bit = 0; bit < 16 && !all.none; ++bit) {
                        const float su = float(col) - all.ou + float(2 * (bit & 3) + 1) * 0.125f;
                        const float sv = float(row) - all.ov + float(2 * (bit >> 2) + 1) * 0.125f;
                        bool keep = true;
                        for (int h = 0; h < all.count; ++h) keep &= all.base[h] + all.du[h] * su + all.dv[h] * sv <= 0.0f;
                        want |= uint32_t(keep) << bit;
                    }
                    REQUIRE(all.mask(row, col) == want);
                    REQUIRE(fit.mask(row, col) == want);
                    ++tested;
                }
        }
    }
    CHECK(tested > 0);
    CHECK(dropped > 0);  // the footprint's bounds leave half-spaces out...
    CHECK(none > 0);     // ...and find fragments with nothing kept
}

TEST_CASE("cutaway: a cell on or beyond a cut face is beyond it, one inside is not") {
    const KeptRegion r = makeKeptRegion(crop(20, 40, 0, 30.5, 5, 47), {48, 48, 48}, {1, 1, 1});
    auto beyond = [&](size_t x, size_t y, size_t z) { return cellBeyondCut(r, {x, y, z}); };
    CHECK(beyond(19, 10, 10));  // touches x = 20 from outside
    CHECK(beyond(18, 10, 10));
    CHECK_FALSE(beyond(20, 10, 10));
    CHECK_FALSE(beyond(39, 10, 10));
    CHECK(beyond(40, 10, 10));  // touches x = 40 from outside
    CHECK_FALSE(beyond(25, 30, 10));  // crossed by y = 30.5
    CHECK(beyond(25, 31, 10));
    CHECK(beyond(25, 10, 4));
    Cutaway plane;
    plane.planes = {{1, 1, 0, 30}};  // keep x + y <= 30
    const KeptRegion p = makeKeptRegion(plane, {48, 48, 48}, {1, 1, 1});
    CHECK(cellBeyondCut(p, {15, 15, 3}));  // its lowest corner is on the plane
    CHECK_FALSE(cellBeyondCut(p, {14, 15, 3}));
}

TEST_CASE("cutaway: the rims where crop faces on sample planes meet the sphere follow the reference") {
    // The back sides of the cells just beyond a face reached a sub-sample or more past the
    // reference's rim (48.0 dB); without them 51.2 dB, against 52.5 dB uncut.
    const Volume vol = makeSphereVolume(128);
    Renderer renderer(vol);
    RenderOptions o = sphereOptions(30, 20);
    o.threads = 2;
    o.cut = crop(10, 100, 20, 115.25, 0, 70);
    ReferenceOptions ro;
    ro.iso = o.iso, ro.cut = o.cut, ro.view = o.view, ro.lighting = o.lighting, ro.threads = 2;
    ro.normals = ReferenceNormals::CentralDifference;
    const double psnr = compareImages(renderReference(vol, ro), renderer.render(testTable(), o)).psnr;
    INFO("PSNR " << psnr << " dB");
    CHECK(psnr > 50.0);
}
