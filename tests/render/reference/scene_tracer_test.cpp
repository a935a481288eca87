// SPDX-License-Identifier: BSD-3-Clause
// The reference's layered, cut and perspective scenes (render/reference/scene_tracer.h) on
// analytic cases: nested built-in spheres of known radii, a half-space clip of the sphere with and
// without its cap, the silhouette of a sphere seen from a finite eye, the eye inside the sphere.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "runtime/isoplane.h"

using namespace isoplane;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr size_t kN = 64;
const double kCentre = 0.5 * (kN - 1);

// The built-in sphere's level whose exact surface has radius r (analytic_tracer.h).
double levelOfRadius(double r) { return kSphereLevel - (r - sphereRadius(kN)) * 255.0 / 8.0; }

SurfaceLayer layer(double radius, double opacity, std::array<double, 3> color) {
    SurfaceLayer l;
    l.iso = levelOfRadius(radius);
    l.opacity = opacity;
    l.color = color;
    return l;
}

// Looking down -z (camera.h: u = +x, v = -y, the box's 63 x 63 pixels): with k = 1 the ray of pixel
// (31, 31) passes the sphere's centre, so its hits have normals exactly along z.
ReferenceOptions downZ(int k) {
    ReferenceOptions opt;
    opt.rays = k;
    opt.threads = 2;
    opt.surface = ReferenceSurface::AnalyticSphere;
    opt.view.use_direction = true;
    opt.view.direction = {0, 0, -1};
    return opt;
}

}  // namespace

TEST_CASE("two nested spheres composite front to back with 'over'", "[reference][layers]") {
    const Volume vol = makeSphereVolume(kN);
    const double r_out = 25.3, r_in = 15.7;
    const std::array<double, 3> c_out{0.9, 0.3, 0.2}, c_in{0.2, 0.5, 0.9};
    ReferenceOptions opt = downZ(1);
    opt.front_only = true;
    opt.surfaces = {layer(r_out, 0.5, c_out), layer(r_in, 1.0, c_in)};
    const Image img = renderReference(vol, opt);
    REQUIRE(img.width == 63);
    // The centre ray: the outer sphere's front at opacity 0.5, then the opaque inner one, both
    // with the normal +z facing the eye.
    Lighting lo = opt.lighting, li = opt.lighting;
    lo.surface = c_out;
    li.surface = c_in;
    const auto so = shade(lo, {0, 0, 1}, {0, 0, -1}), si = shade(li, {0, 0, 1}, {0, 0, -1});
    const float* p = img.pixel(31, 31);
    for (int c = 0; c < 3; ++c) CHECK(p[c] == Approx(0.5 * so[size_t(c)] + 0.5 * si[size_t(c)]).margin(1e-6));
    CHECK(p[3] == 1.0f);
    // Along the centre row: alpha 1 inside the inner disc, 0.5 in the ring, 0 outside, with the
    // radii the levels give (no pixel centre lies within 0.2 of a circle).
    for (int x = 0; x < img.width; ++x) {
        const double r = std::fabs(x + 0.5 - kCentre);  // the ray's distance from the centre
        const float want = r < r_in ? 1.0f : r < r_out ? 0.5f : 0.0f;
        INFO("x " << x << " r " << r);
        CHECK(img.pixel(x, 31)[3] == Approx(want).margin(1e-6));
    }
    // Seen from both sides, the ring is crossed twice: in, and out behind the inner sphere's
    // silhouette: 0.5 + 0.25.
    opt.front_only = false;
    const Image both = renderReference(vol, opt);
    CHECK(both.pixel(31 + 20, 31)[3] == Approx(0.75).margin(1e-6));
    CHECK(both.pixel(31, 31)[3] == 1.0f);
}

TEST_CASE("an opaque front layer ends the ray: the layers behind it do not show", "[reference][layers]") {
    const Volume vol = makeSphereVolume(kN);
    ReferenceOptions opt = downZ(2);
    opt.view.direction = {0.3, -0.4, -0.8};
    opt.surfaces = {layer(24, 1.0, {0.9, 0.86, 0.78})};
    const Image outer = renderReference(vol, opt);
    opt.surfaces.push_back(layer(12, 0.7, {0.1, 0.9, 0.1}));
    const Image both = renderReference(vol, opt);
    CHECK(outer.rgba == both.rgba);
}

TEST_CASE("one opaque --surface in the --color is the --iso image bit for bit", "[reference][layers]") {
    for (ReferenceSurface surf : {ReferenceSurface::Trilinear, ReferenceSurface::AnalyticSphere}) {
        const Volume vol = makeSphereVolume(40);
        ReferenceOptions opt;
        opt.rays = 3;
        opt.surface = surf;
        opt.view.azimuth_deg = 23;
        opt.view.elevation_deg = 41;
        opt.iso = 100;
        const Image iso = renderReference(vol, opt);
        SurfaceLayer l;
        l.iso = 100;
        l.color = opt.lighting.surface;
        opt.iso = NAN;
        opt.surfaces = {l};
        const Image surface = renderReference(vol, opt);
        CHECK(iso.rgba == surface.rgba);
    }
}

TEST_CASE("layered images do not depend on the number of threads", "[reference][layers]") {
    const Volume vol = makeSphereVolume(48);
    ReferenceOptions opt;
    opt.rays = 2;
    opt.surfaces = {SurfaceLayer{90, 0.3, {0.9, 0.8, 0.7}}, SurfaceLayer{170, 1.0, {0.8, 0.8, 0.9}}};
    opt.cut.planes = {{0.2, 1, 0.1, 26}};
    opt.cut.cap = true;
    opt.threads = 1;
    const Image one = renderReference(vol, opt);
    opt.threads = 3;
    const Image three = renderReference(vol, opt);
    CHECK(one.rgba == three.rgba);
}

TEST_CASE("a half-space clip of the sphere, open and capped", "[reference][cut]") {
    const Volume vol = makeSphereVolume(kN);
    const double r = sphereRadius(kN);
    ReferenceOptions opt;
    opt.rays = 2;
    opt.threads = 2;
    opt.iso = kSphereLevel;
    opt.surface = ReferenceSurface::AnalyticSphere;
    opt.view.use_direction = true;
    opt.view.direction = {-1, 0, 0};  // the eye on +x, the cut-away side of x <= centre
    opt.cut.planes = {{1, 0, 0, kCentre}};
    ReferenceStats open_stats;
    const Image open = renderReference(vol, opt, &open_stats);
    // Open: the rays start inside the ball and see its far half from inside, lit two-sided.
    const double disc = kPi * r * r, bound = 2 * std::sqrt(2.0) * kPi * r / opt.rays;
    CHECK(std::fabs(alphaSum(open) - disc) <= bound);
    CHECK(open_stats.back_hits == open_stats.hits);
    // Capped: the same disc, every covered ray on the cut face, shaded with its normal +x.
    opt.cut.cap = true;
    ReferenceStats cap_stats;
    const Image capped = renderReference(vol, opt, &cap_stats);
    CHECK(std::fabs(alphaSum(capped) - disc) <= bound);
    CHECK(cap_stats.back_hits == 0);
    const auto face = shade(opt.lighting, {1, 0, 0}, {-1, 0, 0});
    int inner = 0;
    for (int y = 0; y < capped.height; ++y)
        for (int x = 0; x < capped.width; ++x) {
            if (std::hypot(x + 0.5 - 0.5 * capped.width, y + 0.5 - 0.5 * capped.height) > r - 1.5) continue;
            ++inner;
            for (int c = 0; c < 3; ++c) REQUIRE(capped.pixel(x, y)[c] == Approx(face[size_t(c)]).margin(1e-6));
        }
    CHECK(inner > 2000);
    // The crop box's face x = centre cuts the same half: the same image, capped or not.
    opt.cut.planes.clear();
    opt.cut.has_crop = true;
    opt.cut.crop = {{{0, kCentre}, {0, kN - 1.0}, {0, kN - 1.0}}};
    CHECK(renderReference(vol, opt).rgba == capped.rgba);
}

TEST_CASE("cuts that keep everything change nothing", "[reference][cut]") {
    const Volume vol = makeSphereVolume(40);
    ReferenceOptions opt;
    opt.rays = 2;
    opt.iso = 120;
    opt.view.azimuth_deg = 70;
    opt.view.elevation_deg = -25;
    const Image plain = renderReference(vol, opt);
    opt.cut.has_crop = true;
    opt.cut.crop = {{{0, 39}, {0, 39}, {0, 39}}};
    opt.cut.planes = {{1, 1, 1, 1000}};
    opt.cut.cap = true;  // the crop's faces are the volume's: nothing is cut, nothing capped
    CHECK(renderReference(vol, opt).rgba == plain.rgba);
}

TEST_CASE("a sphere seen from a finite eye subtends asin(R / L)", "[reference][perspective]") {
    const Volume vol = makeSphereVolume(kN);
    const double r = 20, dist = 75;
    for (std::array<double, 3> axis : {std::array<double, 3>{1, 0, 0}, std::array<double, 3>{0.48, -0.6, 0.64}}) {
        ReferenceOptions opt;
        opt.rays = 4;
        opt.threads = 2;
        opt.surface = ReferenceSurface::AnalyticSphere;
        opt.iso = levelOfRadius(r);
        opt.view.perspective = true;
        opt.view.width = 160;
        opt.view.height = 120;
        opt.view.fov_deg = 50;
        for (int a = 0; a < 3; ++a) opt.view.eye[size_t(a)] = kCentre + dist * axis[size_t(a)];
        opt.view.look_at = {kCentre, kCentre, kCentre};
        const Image img = renderReference(vol, opt);
        REQUIRE(img.width == 160);
        // The silhouette is the cone of half-angle asin(R / L): in the image a disc of radius
        // tan(asin(R / L)) / s pixels around the image centre, s = 2 tan(fov / 2) / H.
        const double s = 2 * std::tan(50 * kPi / 360) / 120, rho = std::tan(std::asin(r / dist)) / s;
        const double bound = 2 * std::sqrt(2.0) * kPi * rho / opt.rays;
        INFO("rho " << rho << " sum " << alphaSum(img));
        CHECK(std::fabs(alphaSum(img) - kPi * rho * rho) <= bound);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                const double d = std::hypot(x + 0.5 - 80, y + 0.5 - 60);
                if (d < rho - 1) REQUIRE(img.pixel(x, y)[3] == 1.0f);
                if (d > rho + 1) REQUIRE(img.pixel(x, y)[3] == 0.0f);
            }
    }
}

TEST_CASE("the eye inside the sphere sees its inside in every pixel", "[reference][perspective]") {
    for (ReferenceSurface surf : {ReferenceSurface::AnalyticSphere, ReferenceSurface::Trilinear}) {
        const Volume vol = makeSphereVolume(kN);
        ReferenceOptions opt;
        opt.rays = 2;
        opt.surface = surf;
        opt.iso = kSphereLevel;
        opt.view.perspective = true;
        opt.view.width = 64;
        opt.view.height = 48;
        opt.view.fov_deg = 100;
        opt.view.eye = {kCentre + 3, kCentre - 2, kCentre + 1};
        opt.view.look_at = {0, 10, 20};
        ReferenceStats st;
        const Image img = renderReference(vol, opt, &st);
        INFO("surface " << int(surf));
        CHECK(alphaSum(img) == Approx(64.0 * 48));
        CHECK(st.back_hits == st.rays);
    }
}

TEST_CASE("a far eye with a narrow field of view approaches the orthographic image", "[reference][perspective]") {
    const Volume vol = makeSphereVolume(kN);
    ReferenceOptions opt;
    opt.rays = 2;
    opt.iso = kSphereLevel;
    opt.surface = ReferenceSurface::AnalyticSphere;
    opt.view.use_direction = true;
    opt.view.direction = {0, 0, -1};
    const Image ortho = renderReference(vol, opt);  // 63 x 63 pixels of 1 voxel
    // At distance L the image's height H = 63 pixels spans 2 L tan(fov / 2) = 63 voxels at the
    // centre's depth.
    const double dist = 20000;
    opt.view.perspective = true;
    opt.view.width = 63;
    opt.view.height = 63;
    opt.view.fov_deg = 2 * std::atan(63 / (2 * dist)) * 180 / kPi;
    opt.view.eye = {kCentre, kCentre, kCentre + dist};
    opt.view.look_at = {kCentre, kCentre, kCentre};
    const Image persp = renderReference(vol, opt);
    const ImageMetrics m = compareImages(ortho, persp);
    INFO("psnr " << m.psnr);
    CHECK(m.psnr > 40);
    CHECK(m.silhouette_mismatch <= 4);
}

TEST_CASE("scene refusals name the problem", "[reference]") {
    const Volume vol = makeSphereVolume(16);
    ReferenceOptions opt;
    opt.iso = 100;
    opt.surfaces = {SurfaceLayer{}};
    CHECK_THROWS_WITH(renderReference(vol, opt), Catch::Contains("not both"));
    opt.surfaces.clear();
    opt.cut.has_crop = true;
    opt.cut.crop = {{{0, 15.5}, {0, 15}, {0, 15}}};
    CHECK_THROWS_WITH(renderReference(vol, opt), Catch::Contains("crop box's x range"));
    opt.cut = Cutaway();
    opt.view.perspective = true;
    opt.view.eye = {1, 2, 3};
    opt.view.look_at = {1, 2, 3};
    CHECK_THROWS_WITH(renderReference(vol, opt), Catch::Contains("must differ"));
}
