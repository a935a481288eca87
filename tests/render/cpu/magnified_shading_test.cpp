// SPDX-License-Identifier: BSD-3-Clause
// Per-pixel shading of magnified cells (render/cpu/magnified_shading.h): the sub-sample centroid
// and the plane points under a footprint's pixels against direct computations in double, which
// views count as magnified, and through the renderer: a magnified anisotropic sphere closer to
// the central-difference reference than one colour per cell allows, with kept cells, threads and
// 16-bit samples giving the same bits; the same for a translucent layer over an opaque one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"
#include "render/cell_samples.h"
#include "render/cpu/magnified_shading.h"
#include "render/cpu/second_sheets.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

CoverageView viewOf(const ViewSpec& spec, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing) {
    const Camera cam = makeCamera(spec, dims, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    return makeCoverageView(cam, spacing, footprint);
}

// The sphere of makeSphereVolume(n) stretched to spacing (2, 2, 1): cells of a coarse and a fine axis.
Volume stretchedSphere(size_t n) {
    Volume v = makeSphereVolume(n);
    v.spacing = {2.0, 2.0, 1.0};
    return v;
}

// The same samples as 16-bit integers.
Volume asInt16(const Volume& v, std::vector<int16_t>& store) {
    const auto* u8 = static_cast<const uint8_t*>(v.data);
    store.assign(u8, u8 + v.voxelCount());
    Volume out = v;
    out.type = ScalarType::Int16;
    out.data = store.data();
    out.owner.reset();
    return out;
}

RenderOptions magnifiedView(int threads) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.view.azimuth_deg = 35, o.view.elevation_deg = 20, o.view.scale = 4;
    o.threads = threads;
    return o;
}

}  // namespace

TEST_CASE("maskCentroid: the mean position of a mask's sub-samples", "[magnified]") {
    float cu = 0, cv = 0;
    maskCentroid(0xffffu, &cu, &cv);
    CHECK(cu == Approx(0.5f));
    CHECK(cv == Approx(0.5f));
    maskCentroid(1u, &cu, &cv);  // sub-sample (0, 0)
    CHECK(cu == Approx(0.125f));
    CHECK(cv == Approx(0.125f));
    maskCentroid(1u << 15, &cu, &cv);  // (3, 3)
    CHECK(cu == Approx(0.875f));
    CHECK(cv == Approx(0.875f));
    maskCentroid(0x000fu | 0x1000u, &cu, &cv);  // row 0 whole and (0, 3)
    CHECK(cu == Approx((1 + 3 + 5 + 7 + 1) / 40.0f));
    CHECK(cv == Approx((4 * 1 + 7) / 40.0f));
}

TEST_CASE("FragmentPoints: the point of the plane where each pixel's ray meets it", "[magnified]") {
    const std::array<double, 3> spacing = {3.2, 3.2, 1.5};
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), frac(0.0f, 0.999f), within(0.0f, 1.0f);
    int checked = 0;
    for (const ViewSpec& spec : {ViewSpec{-90, 0, false, {0, 0, -1}, 2.0}, ViewSpec{30, 20, false, {0, 0, -1}, 3.0}}) {
        const CoverageView view = viewOf(spec, {64, 64, 93}, spacing);
        for (int trial = 0; trial < 200; ++trial) {
            float n[3] = {unit(rng), unit(rng), unit(rng)};
            const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
            for (float& c : n) c = float(c / len);
            double ne = 0, na = 0, nb = 0;
            for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
            if (std::fabs(ne) < 0.1) continue;
            const float rho = within(rng), fu = frac(rng), fv = frac(rng);
            const FragmentPoints points(view, n, rho, fu, fv);
            const int cc = int(trial % 5), rr = int(trial % 3);
            const float cu = frac(rng), cv = frac(rng);
            const double su = cc + cu - (view.vertex0[0] + fu), sv = rr + cv - (view.vertex0[1] + fv);
            const double t = (rho - su * na - sv * nb) / ne;
            double x[3];
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
                x[k] = su * view.a[k] + sv * view.b[k] + t * view.e[k];
                inside &= x[k] >= 0 && x[k] <= 1;
            }
            float p[3];
            points.at(cc, rr, cu, cv, p);
            for (int k = 0; k < 3; ++k) {
                INFO("trial " << trial << ", axis " << k);
                CHECK(p[k] == Approx(x[k]).margin(1e-4));
            }
            checked += inside;
        }
    }
    CHECK(checked > 20);  // some points inside the cell, not only clamped ones
}

TEST_CASE("magnifiedCells: views whose cell edges project longer than two pixels", "[magnified]") {
    const std::array<double, 3> unit = {1, 1, 1}, headsq = {3.2, 3.2, 1.5};
    for (double scale : {1.0, 2.0})
        for (double az : {0.0, 30.0, -90.0})
            CHECK_FALSE(magnifiedCells(viewOf(ViewSpec{az, 20, false, {0, 0, -1}, scale}, {64, 64, 64}, unit)));
    CHECK(magnifiedCells(viewOf(ViewSpec{30, 20, false, {0, 0, -1}, 3.0}, {64, 64, 64}, unit)));
    // headsq's 3.2-unit axes at one pixel per 1.5 units: 2.13 pixels.
    CHECK(magnifiedCells(viewOf(ViewSpec{-90, 0, false, {0, 0, -1}, 1.0}, {64, 64, 93}, headsq)));
    CHECK(magnifiedCells(viewOf(ViewSpec{-90, 0, false, {0, 0, -1}, 2.0}, {64, 64, 93}, headsq)));
}

TEST_CASE("a magnified anisotropic sphere is shaded per pixel, as the reference is", "[magnified]") {
    const Volume sphere = stretchedSphere(24);
    Renderer r(sphere);
    const RenderOptions o = magnifiedView(2);
    const Image image = r.render(testTable(), o);
    ReferenceOptions ro;
    ro.iso = o.iso, ro.view = o.view, ro.threads = 2, ro.rays = 4;
    ro.front_only = true, ro.normals = ReferenceNormals::CentralDifference;
    const Image reference = renderReference(sphere, ro);
    const ImageMetrics m = compareImages(reference, image);
    // One colour per cell gives 41.7 dB here, per-pixel shading 48.4 dB.
    CHECK(m.psnr > 45.0);
}

TEST_CASE("magnified cells: kept cells, threads and 16-bit samples give the same image", "[magnified]") {
    const Volume sphere = stretchedSphere(24);
    std::vector<int16_t> store;
    const Volume wide = asInt16(sphere, store);
    RenderOptions o = magnifiedView(1);
    Renderer one(sphere);
    const Image first = one.render(testTable(), o);
    o.threads = 3;
    Renderer three(sphere);
    CHECK(sameImage(first, three.render(testTable(), o)));
    Renderer int16(wide);
    CHECK(sameImage(first, int16.render(testTable(), o)));
    o.keep_surface_cells = true;
    for (const Volume* v : {&sphere, &wide}) {
        Renderer kept(*v);
        RenderOptions turn = o;
        turn.view.azimuth_deg -= 20;
        (void)kept.render(testTable(), turn);  // collects the cells
        RenderStats st;
        const Image again = kept.render(testTable(), o, &st);
        CHECK(std::string(st.surface_cells_kept) == "reused");
        CHECK(sameImage(first, again));
    }
}

namespace {

// surfacePoints4<kSteps> against surfacePoint(..., kSteps), lane by lane, over random cells and rays.
template <int kSteps>
void checkSurfacePoints4() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> value(-100.0f, 100.0f), coord(-0.3f, 1.3f), dir(-1.0f, 1.0f);
    int found = 0, missed = 0, mixed = 0;
    for (int trial = 0; trial < 5000; ++trial) {
        float v[8], e[3], through[3][4];
        for (float& x : v) x = value(rng);
        v[0] = 0;  // relative to vertex 0, as CellWork's
        for (float& x : e) x = dir(rng);
        if (trial % 7 == 0) e[trial % 3] = 0;  // rays parallel to a face
        for (auto& axis : through)
            for (float& x : axis) x = coord(rng);
        const float iso = value(rng) * 0.5f;
        simd::f32x4 p[3];
        const int lanes = surfacePoints4<kSteps>(v, iso, simd::f32x4::load(through[0]),
                                                 simd::f32x4::load(through[1]), simd::f32x4::load(through[2]), e,
                                                 &p[0], &p[1], &p[2]);
        float got[3][4];
        for (int k = 0; k < 3; ++k) p[k].store(got[k]);
        int hits = 0;
        for (int l = 0; l < 4; ++l) {
            const float ray[3] = {through[0][l], through[1][l], through[2][l]};
            float want[3];
            const bool hit = surfacePoint(v, iso, ray, e, want, kSteps);
            INFO("steps " << kSteps << ", trial " << trial << ", lane " << l);
            REQUIRE(hit == bool(lanes >> l & 1));
            for (int k = 0; k < 3; ++k) REQUIRE(std::memcmp(&want[k], &got[k][l], sizeof(float)) == 0);
            hits += hit;
        }
        found += hits, missed += 4 - hits, mixed += hits > 0 && hits < 4;
    }
    // Both outcomes, and groups whose lanes differ (one lane's crossing must not end another's search).
    CHECK(found > 1000);
    CHECK(missed > 1000);
    CHECK(mixed > 500);
}

}  // namespace

TEST_CASE("surfacePoints4: each lane the bits of surfacePoint for its ray", "[magnified]") {
    checkSurfacePoints4<kCrossingSteps>();
    // The second-sheet test's shorter search (render/cpu/second_sheets.h).
    checkSurfacePoints4<kSecondSheetSteps>();
}

TEST_CASE("centralGradients4: each lane the bits of centralDifferenceAt at its point", "[magnified]") {
    const std::array<size_t, 3> dims = {6, 5, 7};
    std::vector<int16_t> samples(dims[0] * dims[1] * dims[2]);
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> value(-2000, 2000);
    for (int16_t& s : samples) s = int16_t(value(rng));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int interior = 0;
    for (size_t z = 0; z + 1 < dims[2]; ++z)
        for (size_t y = 0; y + 1 < dims[1]; ++y)
            for (size_t x = 0; x + 1 < dims[0]; ++x) {
                central_detail::Neighbourhood n;
                CellShadingSamples s;
                s.interior = loadCentralNeighbourhood(samples.data(), dims, x, y, z, n);
                const bool inside = x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2];
                REQUIRE(s.interior == inside);
                if (!s.interior) continue;
                ++interior;
                s.setNeighbourhood(n);
                float p[3][4];
                for (auto& axis : p)
                    for (float& c : axis) c = unit(rng);
                p[0][3] = 0, p[1][3] = 1, p[2][3] = 0;  // a corner
                const simd::f32x4 pv[3] = {simd::f32x4::load(p[0]), simd::f32x4::load(p[1]), simd::f32x4::load(p[2])};
                simd::f32x4 g[3];
                centralGradients4(s, pv, g);
                float got[3][4];
                for (int k = 0; k < 3; ++k) g[k].store(got[k]);
                for (int l = 0; l < 4; ++l) {
                    const float at[3] = {p[0][l], p[1][l], p[2][l]};
                    float want[3];
                    centralDifferenceAt(samples.data(), dims, x, y, z, at, want);
                    for (int k = 0; k < 3; ++k) REQUIRE(std::memcmp(&want[k], &got[k][l], sizeof(float)) == 0);
                }
            }
    CHECK(interior == 3 * 2 * 4);
}

TEST_CASE("maskCentroid: every mask's centroid as the mean of its sub-sample positions", "[magnified]") {
    for (uint32_t mask = 1; mask < 0x10000u; ++mask) {
        int su = 0, sv = 0, count = 0;
        for (int bit = 0; bit < 16; ++bit)
            if (mask >> bit & 1) su += 2 * (bit & 3) + 1, sv += 2 * (bit >> 2) + 1, ++count;
        const float scale = 1.0f / (8.0f * float(count));
        float cu = 0, cv = 0;
        maskCentroid(mask, &cu, &cv);
        INFO("mask " << mask);
        REQUIRE(cu == float(su) * scale);
        REQUIRE(cv == float(sv) * scale);
    }
}

TEST_CASE("magnified layers: plane-shaded translucent pixels stay close to the reference", "[cpu][over]") {
    // The nested spheres stretched to spacing (2, 2, 1) at scale 2: cell edges of four pixels, so
    // each pixel is shaded on its own, the translucent outer layer where its rays meet the
    // fragments' planes and the opaque inner one at its rays' first crossings.
    const Volume vol = stretchedSphere(48);
    RenderOptions o;
    o.view.azimuth_deg = 30, o.view.elevation_deg = 20, o.view.scale = 2;
    o.threads = 1;
    SurfaceLayer outer, inner;
    outer.iso = 60, outer.opacity = 0.3, outer.color = {0.9, 0.3, 0.2};
    inner.iso = 127.5, inner.opacity = 1;
    o.surfaces = {inner, outer};
    Renderer r(vol);
    const Image image = r.render(testTable(), o);
    ReferenceOptions ro;
    ro.surfaces = o.surfaces, ro.view = o.view, ro.threads = 2, ro.rays = 4;
    ro.front_only = true, ro.normals = ReferenceNormals::CentralDifference;
    const ImageMetrics m = compareImages(renderReference(vol, ro), image);
    INFO("psnr " << m.psnr << ", ssim " << m.ssim);
    CHECK(m.psnr > 48.0);  // 49.63 dB, SSIM 0.9974
    CHECK(m.ssim > 0.995);
    // Threads and kept cells draw the same bits.
    for (int threads : {2, 3}) {
        RenderOptions t = o;
        t.threads = threads;
        CHECK(sameImage(image, r.render(testTable(), t)));
    }
    RenderOptions kept = o;
    kept.keep_surface_cells = true;
    Renderer turning(vol);
    RenderOptions before = kept;
    before.view.azimuth_deg -= 20;
    (void)turning.render(testTable(), before);  // collects the cells
    CHECK(sameImage(image, turning.render(testTable(), kept)));
}
