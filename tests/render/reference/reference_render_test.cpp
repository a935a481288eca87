// SPDX-License-Identifier: BSD-3-Clause
// The reference renderer (render/reference/reference.h): coverage of the sphere against the area of
// its disc, analytic against trilinear surfaces, mirrored views, non-uniform spacing and shading.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "render/camera/camera.h"
#include "runtime/isoplane.h"

using namespace isoplane;

namespace {

constexpr double kPi = 3.14159265358979323846;


// A float volume that owns its samples.
Volume floatVolume(std::array<size_t, 3> dims, std::array<double, 3> spacing, std::vector<float> samples) {
    auto buf = std::make_shared<std::vector<float>>(std::move(samples));
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.type = ScalarType::Float32;
    v.data = buf->data();
    v.owner = std::shared_ptr<const void>(buf, buf->data());
    v.source = "test volume";
    return v;
}

// Two blobs of different sizes, off centre: no mirror symmetry.
Volume blobs(size_t n, bool mirror_x) {
    std::vector<float> s(n * n * n);
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < n; ++x) {
                double px = mirror_x ? double(n - 1 - x) : double(x);
                double d1 = std::hypot(px - 0.3 * n, std::hypot(double(y) - 0.4 * n, double(z) - 0.5 * n));
                double d2 = std::hypot(px - 0.7 * n, std::hypot(double(y) - 0.6 * n, double(z) - 0.45 * n));
                s[x + n * (y + n * z)] = float(std::exp(-d1 * d1 / (0.04 * n * n)) + 0.7 * std::exp(-d2 * d2 / (0.02 * n * n)));
            }
    return floatVolume({n, n, n}, {1, 1, 1}, std::move(s));
}

// FNV-1a 64 of the image's float bytes.
uint64_t imageHash(const Image& im) {
    uint64_t h = 0xcbf29ce484222325ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(im.rgba.data());
    for (size_t i = 0; i < im.rgba.size() * sizeof(float); ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
    return h;
}

}  // namespace

TEST_CASE("sphere coverage equals the area of its disc within the sampling bound", "[reference]") {
    // With k x k sample points per pixel on a lattice of spacing h = 1/k pixel, the count of points
    // inside a disc of radius rho pixels differs from its area by at most the area of the annulus
    // of half-width h/sqrt(2) around the circle, where the point's square and the disc disagree:
    // |sum alpha - pi rho^2| <= 2 sqrt(2) pi rho / k. The trilinear sphere of the rounded uint8 samples
    // also moves its silhouette by up to 0.5 / (255/8) voxel (rounding) plus the interpolation error
    // of the distance ramp (< 1/(8 rho) voxel): 2 pi rho dr more.
    const size_t n = 48;
    Volume vol = makeSphereVolume(n);
    for (double scale : {1.0, 1.7}) {
        for (int k : {2, 4}) {
            for (ReferenceSurface surf : {ReferenceSurface::AnalyticSphere, ReferenceSurface::Trilinear}) {
                ReferenceOptions opt;
                opt.iso = kSphereLevel;
                opt.rays = k;
                opt.threads = 2;
                opt.view.scale = scale;
                opt.view.azimuth_deg = 37;
                opt.view.elevation_deg = 21;
                opt.surface = surf;
                Image img = renderReference(vol, opt, nullptr);
                const double rho = sphereRadius(n) * scale;  // radius in pixels
                double bound = 2 * std::sqrt(2.0) * kPi * rho / k;
                if (surf == ReferenceSurface::Trilinear) bound += 2 * kPi * rho * scale * (0.5 * 8 / 255 + 1 / (8 * sphereRadius(n)));
                INFO("scale " << scale << " k " << k << " surface " << int(surf));
                CHECK(std::fabs(alphaSum(img) - kPi * rho * rho) <= bound);
            }
        }
    }
}

TEST_CASE("a sphere sampled with non-uniform spacing covers its disc", "[reference]") {
    // f = R - |p - c| in world units on a grid of spacing (1, 1, 2): the interpolated distance
    // ramp errs by at most h^2 / (8 R) for a sample step h (the ramp's curvature is 1/R across
    // it), so the silhouette moves by dr <= 2^2 / (8 R) and the coverage bound of the uniform case
    // grows by 2 pi rho dr.
    const std::array<size_t, 3> dims{32, 32, 16};
    const std::array<double, 3> spacing{1, 1, 2};
    const double radius = 11.0, cx = 15.5, cy = 15.5, cz = 15.0;
    std::vector<float> s(dims[0] * dims[1] * dims[2]);
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x)
                s[x + dims[0] * (y + dims[1] * z)] =
                    float(radius - std::hypot(x - cx, std::hypot(y - cy, 2.0 * z - cz)));
    Volume vol = floatVolume(dims, spacing, std::move(s));
    for (auto dir : {std::array<double, 3>{0.3, -0.5, -0.8}, std::array<double, 3>{1, 0, 0}}) {
        ReferenceOptions opt;
        opt.iso = 0.0;
        opt.rays = 4;
        opt.view.use_direction = true;
        opt.view.direction = dir;
        opt.view.scale = 1.5;
        ReferenceStats st;
        Image img = renderReference(vol, opt, &st);
        const double rho = radius * opt.view.scale;  // pixel size is min spacing / scale = 1 / 1.5
        const double bound = 2 * std::sqrt(2.0) * kPi * rho / opt.rays + 2 * kPi * rho * opt.view.scale * 4 / (8 * radius);
        INFO("direction " << dir[0] << "," << dir[1] << "," << dir[2]);
        CHECK(std::fabs(alphaSum(img) - kPi * rho * rho) <= bound);
        CHECK(st.back_hits == 0);
    }
}

TEST_CASE("the image does not depend on the number of threads", "[reference]") {
    Volume vol = blobs(20, false);
    ReferenceOptions opt;
    opt.iso = 0.3;
    opt.rays = 3;
    opt.threads = 1;
    Image one = renderReference(vol, opt);
    opt.threads = 3;
    Image three = renderReference(vol, opt);
    CHECK(one.rgba == three.rgba);
}

TEST_CASE("the analytic and the trilinear sphere give nearly the same image", "[reference]") {
    Volume vol = makeSphereVolume(64);
    ReferenceOptions opt;
    opt.iso = kSphereLevel;
    opt.rays = 3;
    opt.threads = 2;
    opt.view.azimuth_deg = 15;
    opt.view.elevation_deg = 50;
    Image tri = renderReference(vol, opt);
    opt.surface = ReferenceSurface::AnalyticSphere;
    Image ana = renderReference(vol, opt);
    ImageMetrics m = compareImages(ana, tri);
    INFO("psnr " << m.psnr << " ssim " << m.ssim);
    CHECK(m.psnr > 35.0);
    CHECK(m.ssim > 0.98);
    CHECK(m.silhouette_mismatch <= 8);
}

TEST_CASE("the centre of the sphere faces the eye under the headlight", "[reference]") {
    Volume vol = makeSphereVolume(32);
    ReferenceOptions opt;
    opt.iso = kSphereLevel;
    opt.rays = 1;
    opt.view.use_direction = true;
    opt.view.direction = {0, 0, -1};  // looking down z: the sphere's centre is at the image centre
    ReferenceStats stats;
    Image img = renderReference(vol, opt, &stats);
    CHECK(stats.back_hits == 0);
    CHECK(stats.hits > 0);
    const float* p = img.pixel(img.width / 2, img.height / 2);
    std::array<double, 3> facing = shade(opt.lighting, {0, 0, 1}, {0, 0, -1});
    REQUIRE(p[3] == 1.0f);
    for (int c = 0; c < 3; ++c) CHECK(p[c] == Approx(facing[size_t(c)]).margin(2e-3));
    // Outside the disc nothing.
    CHECK(img.pixel(0, 0)[3] == 0.0f);
}

TEST_CASE("a mirrored volume seen from the mirrored direction gives the mirrored image", "[reference]") {
    // Mirroring x maps d to Md and u = d x up to -M u (the image columns flip) and v to M v (rows
    // stay); the headlight follows the eye. So the image must be the column-flip of the original.
    Volume a = blobs(24, false), b = blobs(24, true);
    ReferenceOptions opt;
    opt.iso = 0.3;
    opt.rays = 2;
    opt.threads = 2;
    opt.view.use_direction = true;
    opt.view.direction = {0.4, -0.7, -0.35};
    Image ia = renderReference(a, opt);
    opt.view.direction = {-0.4, -0.7, -0.35};
    Image ib = renderReference(b, opt);
    REQUIRE(ia.width == ib.width);
    REQUIRE(ia.height == ib.height);
    REQUIRE(alphaSum(ia) > 50);
    int differ = 0;
    for (int y = 0; y < ia.height; ++y)
        for (int x = 0; x < ia.width; ++x)
            for (int c = 0; c < 4; ++c)
                if (std::fabs(ia.pixel(x, y)[c] - ib.pixel(ia.width - 1 - x, y)[c]) > 1e-4) ++differ;
    CHECK(differ <= 2);  // a sample exactly on a silhouette may round either way
    // And the view from the opposite side is not a flip of it (the blobs are not symmetric).
    opt.view.direction = {-0.4, 0.7, 0.35};
    Image ic = renderReference(a, opt);
    ImageMetrics m = compareImages(ia, ic);
    CHECK(m.rgb_rmse > 0.01);
}

// The linear field f = w . p (p in world units) on 9 x 8 x 6 samples with spacing (1, 1, 2),
// seen at level 6 from a fixed direction under one directional light.
struct LinearField {
    std::array<size_t, 3> dims{9, 8, 6};
    std::array<double, 3> spacing{1, 1, 2};
    std::array<double, 3> w{0.3, 0.5, 0.8};
    Volume vol;
    ReferenceOptions opt;
    LinearField() {
        std::vector<float> s(dims[0] * dims[1] * dims[2]);
        for (size_t z = 0; z < dims[2]; ++z)
            for (size_t y = 0; y < dims[1]; ++y)
                for (size_t x = 0; x < dims[0]; ++x)
                    s[x + dims[0] * (y + dims[1] * z)] =
                        float(w[0] * x * spacing[0] + w[1] * y * spacing[1] + w[2] * z * spacing[2]);
        vol = floatVolume(dims, spacing, std::move(s));
        opt.iso = 6.0;
        opt.rays = 2;
        opt.view.use_direction = true;
        opt.view.direction = {0.2, 0.3, 1.0};  // looking up +z, into increasing values
        opt.lighting.lights = {DirectionalLight{{0.6, 0.0, -0.8}, {1, 1, 1}, false}};
    }
};

TEST_CASE("non-uniform spacing: a linear field renders as one flat plane", "[reference]") {
    // Trilinear interpolation reproduces a linear function exactly, so with spacing (1, 1, 2) the
    // field f = w . p (p in world units) has the single plane w . p = level with normal -w/|w|.
    LinearField field;
    const auto& dims = field.dims;
    const auto& spacing = field.spacing;
    const auto& w = field.w;
    Volume& vol = field.vol;
    ReferenceOptions& opt = field.opt;
    ReferenceStats stats;
    Image img = renderReference(vol, opt, &stats);
    Camera cam = makeCamera(opt.view, dims, spacing);
    double len = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    std::array<double, 3> n{-w[0] / len, -w[1] / len, -w[2] / len};
    std::array<double, 3> expect = shade(opt.lighting, n, cam.d);
    int full = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float* p = img.pixel(x, y);
            if (p[3] != 1.0f) continue;
            ++full;
            for (int c = 0; c < 3; ++c) CHECK(p[c] == Approx(expect[size_t(c)]).margin(1e-5));
        }
    CHECK(full > 10);
    CHECK(stats.back_hits == 0);
}

TEST_CASE("a surface seen from inside is lit two-sided, or dropped with front_only", "[reference]") {
    // The linear field seen looking down -z, i.e. into decreasing values: every ray meets the
    // plane leaving the material.
    const std::array<size_t, 3> dims{9, 8, 6};
    std::vector<float> s(dims[0] * dims[1] * dims[2]);
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x) s[x + dims[0] * (y + dims[1] * z)] = float(0.3 * x + 0.5 * y + 0.8 * z);
    Volume vol = floatVolume(dims, {1, 1, 1}, std::move(s));
    ReferenceOptions opt;
    opt.iso = 4.0;
    opt.rays = 2;
    opt.view.use_direction = true;
    opt.view.direction = {-0.2, -0.3, -1.0};
    ReferenceStats two, front, up;
    renderReference(vol, opt, &two);
    CHECK(two.hits > 20);
    CHECK(two.back_hits == two.hits);
    opt.front_only = true;
    Image none = renderReference(vol, opt, &front);
    CHECK(front.hits == 0);
    CHECK(alphaSum(none) == 0.0);
    opt.view.direction = {0.2, 0.3, 1.0};  // from the other side it is a front face either way
    renderReference(vol, opt, &up);
    CHECK(up.hits > 20);
    CHECK(up.back_hits == 0);
}

TEST_CASE("front_only on the sphere changes nothing seen from outside", "[reference]") {
    Volume vol = makeSphereVolume(32);
    for (ReferenceSurface surf : {ReferenceSurface::Trilinear, ReferenceSurface::AnalyticSphere}) {
        ReferenceOptions opt;
        opt.iso = kSphereLevel;
        opt.rays = 2;
        opt.surface = surf;
        Image a = renderReference(vol, opt);
        opt.front_only = true;
        Image b = renderReference(vol, opt);
        CHECK(a.rgba == b.rgba);
    }
}

TEST_CASE("the analytic Marschner-Lobb surface is close to its trilinear sampling", "[reference]") {
    Volume vol = makeMarschnerLobbVolume(41);
    ReferenceOptions opt;
    opt.iso = kMarschnerLobbLevel;
    opt.rays = 2;
    opt.threads = 2;
    opt.view.azimuth_deg = 30;
    opt.view.elevation_deg = 35;
    ReferenceStats st_tri, st_ana;
    Image tri = renderReference(vol, opt, &st_tri);
    opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
    Image ana = renderReference(vol, opt, &st_ana);
    ImageMetrics m = compareImages(ana, tri);
    INFO("psnr " << m.psnr << " ssim " << m.ssim << " mismatch " << m.silhouette_mismatch);
    // The surface fills the slab |z| < 0.16 across the box, which covers much of the image; n = 41
    // is the classic coarse sampling, whose trilinear surface is visibly aliased, hence the loose
    // bounds (measured: 6 % fewer hits, 20 dB).
    CHECK(double(st_ana.hits) > 0.25 * double(st_ana.rays));
    CHECK(std::fabs(double(st_ana.hits) - double(st_tri.hits)) < 0.10 * double(st_ana.hits));
    CHECK(m.psnr > 15.0);
    // Front faces only: the rays that met the surface from below the level first now go on.
    opt.front_only = true;
    ReferenceStats st_front;
    renderReference(vol, opt, &st_front);
    CHECK(st_front.back_hits == 0);
    CHECK(st_ana.back_hits > 0);
}

TEST_CASE("bad reference options are errors", "[reference]") {
    Volume vol = makeSphereVolume(16);
    ReferenceOptions opt;
    CHECK_THROWS_AS(renderReference(vol, opt), Error);  // no iso
    opt.iso = kSphereLevel;
    opt.rays = 0;
    CHECK_THROWS_AS(renderReference(vol, opt), Error);
    opt.rays = 65;
    CHECK_THROWS_AS(renderReference(vol, opt), Error);
    opt.rays = 2;
    opt.surface = ReferenceSurface::AnalyticSphere;
    Volume flat = floatVolume({4, 4, 1}, {1, 1, 1}, std::vector<float>(16, 0.0f));
    CHECK_THROWS_AS(renderReference(flat, opt), Error);
    Volume odd = floatVolume({4, 4, 4}, {1, 1, 2}, std::vector<float>(64, 0.0f));
    CHECK_THROWS_AS(renderReference(odd, opt), Error);
}

TEST_CASE("the default normals give the images of the reference before central differences existed", "[reference]") {
    // Hashes of renderReference's images computed before ReferenceNormals was added: the default
    // (the cell's own gradient) must stay bit for bit what every earlier figure was measured with.
    Volume sphere = makeSphereVolume(48);
    ReferenceOptions opt;
    opt.iso = kSphereLevel;
    opt.rays = 2;
    opt.threads = 2;
    opt.view.azimuth_deg = 37;
    opt.view.elevation_deg = 21;
    CHECK(imageHash(renderReference(sphere, opt)) == 0x621adc8b12b5f6d8ull);
    Volume b = blobs(24, false);
    opt.iso = 0.3;
    opt.rays = 3;
    CHECK(imageHash(renderReference(b, opt)) == 0x223d1e72871c2ae3ull);
    opt.normals = ReferenceNormals::Trilinear;  // spelled out: the same
    CHECK(imageHash(renderReference(b, opt)) == 0x223d1e72871c2ae3ull);
    opt.normals = ReferenceNormals::CentralDifference;
    CHECK(imageHash(renderReference(b, opt)) != 0x223d1e72871c2ae3ull);
}

TEST_CASE("central normals: a linear field gives the plane's normal in both modes", "[reference]") {
    // Central and one-sided differences of a linear field are exact, so both modes see the
    // gradient w, also with non-uniform spacing and at the volume's border cells.
    LinearField field;
    Volume& vol = field.vol;
    ReferenceOptions& opt = field.opt;
    ReferenceStats st_tri, st_cen;
    Image tri = renderReference(vol, opt, &st_tri);
    opt.normals = ReferenceNormals::CentralDifference;
    Image cen = renderReference(vol, opt, &st_cen);
    REQUIRE(alphaSum(tri) > 10);
    CHECK(st_cen.hits == st_tri.hits);
    CHECK(st_cen.back_hits == 0);
    for (size_t i = 0; i < tri.rgba.size(); ++i) CHECK(cen.rgba[i] == Approx(tri.rgba[i]).margin(1e-5));
    // Seen from the other side every hit is a back hit in both modes.
    opt.view.direction = {-0.2, -0.3, -1.0};
    ReferenceStats back;
    renderReference(vol, opt, &back);
    CHECK(back.hits > 20);
    CHECK(back.back_hits == back.hits);
}

TEST_CASE("central normals on the built-in sphere are close to the exact ones", "[reference]") {
    // The same rays hit the same trilinear surface in both modes; only the shading differs, and
    // the central differences of the sphere's rounded distance ramp are within a few degrees of
    // the exact normal (tests/render/reference/central_gradient_test.cpp bounds the angle), closer than
    // the cell's own gradient, so the central-normal image is the closer one to the analytic image
    // (measured: 60.9 dB against 55.4 dB).
    Volume vol = makeSphereVolume(64);
    ReferenceOptions opt;
    opt.iso = kSphereLevel;
    opt.rays = 3;
    opt.threads = 2;
    opt.view.azimuth_deg = 15;
    opt.view.elevation_deg = 50;
    ReferenceStats st_tri, st_cen;
    Image tri = renderReference(vol, opt, &st_tri);
    opt.normals = ReferenceNormals::CentralDifference;
    Image cen = renderReference(vol, opt, &st_cen);
    opt.surface = ReferenceSurface::AnalyticSphere;
    Image ana = renderReference(vol, opt);
    CHECK(st_cen.hits == st_tri.hits);
    for (size_t i = 3; i < tri.rgba.size(); i += 4) CHECK(cen.rgba[i] == tri.rgba[i]);  // same coverage
    ImageMetrics mc = compareImages(ana, cen), mt = compareImages(ana, tri);
    INFO("central " << mc.psnr << " dB, SSIM " << mc.ssim << "; trilinear " << mt.psnr << " dB");
    CHECK(mc.psnr > 35.0);
    CHECK(mc.ssim > 0.98);
    CHECK(mc.psnr > mt.psnr);
    CHECK(compareImages(tri, cen).rgb_rmse > 0);
}

TEST_CASE("the normals option leaves the analytic surfaces alone", "[reference]") {
    Volume vol = makeSphereVolume(32);
    ReferenceOptions opt;
    opt.iso = kSphereLevel;
    opt.rays = 2;
    opt.surface = ReferenceSurface::AnalyticSphere;
    Image exact = renderReference(vol, opt);
    opt.normals = ReferenceNormals::CentralDifference;
    CHECK(renderReference(vol, opt).rgba == exact.rgba);
}
