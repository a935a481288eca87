// SPDX-License-Identifier: BSD-3-Clause
// The interpolated central-difference gradient (render/reference/central_gradient.h): exact on
// linear and, away from the border, quadratic fields; one-sided on the border; the same for every
// sample type; and close to the exact normal on the built-in sphere.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/reference/central_gradient.h"
#include "render/reference/trilinear_cell.h"
#include "runtime/isoplane.h"

using namespace isoplane;

namespace {

constexpr double kPi = 3.14159265358979323846;

template <class T>
Volume ownedVolume(std::array<size_t, 3> dims, ScalarType type, std::vector<T> samples) {
    auto buf = std::make_shared<std::vector<T>>(std::move(samples));
    Volume v;
    v.dims = dims;
    v.spacing = {1, 1, 1};
    v.type = type;
    v.data = buf->data();
    v.owner = std::shared_ptr<const void>(buf, buf->data());
    v.source = "test volume";
    return v;
}

template <class T, class F>
Volume fieldVolume(std::array<size_t, 3> dims, ScalarType type, F f) {
    std::vector<T> s(dims[0] * dims[1] * dims[2]);
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x) s[x + dims[0] * (y + dims[1] * z)] = T(f(double(x), double(y), double(z)));
    return ownedVolume(dims, type, std::move(s));
}

double angleDeg(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    double dot = 0, la = 0, lb = 0;
    for (size_t i = 0; i < 3; ++i) {
        dot += a[i] * b[i];
        la += a[i] * a[i];
        lb += b[i] * b[i];
    }
    return std::acos(std::max(-1.0, std::min(1.0, dot / std::sqrt(la * lb)))) * 180 / kPi;
}

}  // namespace

TEST_CASE("a linear field's central gradient is its slope in every cell, the border's too", "[reference][central]") {
    const std::array<size_t, 3> dims{5, 4, 3};
    Volume vol = fieldVolume<int16_t>(dims, ScalarType::Int16, [](double x, double y, double z) { return 3 * x - 2 * y + 7 * z; });
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (size_t cz = 0; cz + 1 < dims[2]; ++cz)
        for (size_t cy = 0; cy + 1 < dims[1]; ++cy)
            for (size_t cx = 0; cx + 1 < dims[0]; ++cx) {
                const std::array<double, 3> p{u(rng), u(rng), u(rng)};
                const std::array<double, 3> g = centralDifferenceGradient(vol, {cx, cy, cz}, p);
                INFO("cell " << cx << "," << cy << "," << cz);
                CHECK(g[0] == Approx(3.0).margin(1e-12));
                CHECK(g[1] == Approx(-2.0).margin(1e-12));
                CHECK(g[2] == Approx(7.0).margin(1e-12));
            }
}

TEST_CASE("a quadratic field: exact inside, one-sided differences on the border", "[reference][central]") {
    // The central difference of x^2 at x is 2x exactly, so inside the volume the interpolated
    // gradient is 2 (cell + p); at x = 0 the one-sided difference is 1 - 0 = 1 instead of 0, and at
    // x = n - 1 it is (n-1)^2 - (n-2)^2 = 2n - 3 instead of 2n - 2.
    const size_t n = 6;
    Volume vol = fieldVolume<float>({n, n, n}, ScalarType::Float32, [](double x, double y, double z) { return x * x + 2 * y * y + z; });
    const std::array<double, 3> p{0.25, 0.5, 0.75};
    std::array<double, 3> g = centralDifferenceGradient(vol, {2, 1, 3}, p);
    CHECK(g[0] == Approx(2 * 2.25).margin(1e-9));
    CHECK(g[1] == Approx(4 * 1.5).margin(1e-9));
    CHECK(g[2] == Approx(1.0).margin(1e-9));
    g = centralDifferenceGradient(vol, {0, 0, 0}, {0.5, 0.0, 0.0});
    CHECK(g[0] == Approx(0.5 * 1 + 0.5 * 2).margin(1e-9));  // corner 0 one-sided (1), corner 1 central (2)
    CHECK(g[1] == Approx(2.0).margin(1e-9));                // y = 0: one-sided 2 (1 - 0)
    g = centralDifferenceGradient(vol, {n - 2, 2, 2}, {1.0, 0.0, 0.0});
    CHECK(g[0] == Approx(2.0 * n - 3).margin(1e-9));
    // The cell's own trilinear gradient differs: it is the chord slope inside the cell.
    double v[8];
    for (int i = 0; i < 8; ++i) {
        const double x = 2 + ((i >> 2) & 1), y = 1 + ((i >> 1) & 1), z = 3 + (i & 1);
        v[i] = x * x + 2 * y * y + z;
    }
    CHECK(trilinearGradient(v, p)[0] == Approx(5.0));  // 3^2 - 2^2, whatever p
}

TEST_CASE("the central gradient reads every sample type alike", "[reference][central]") {
    auto f = [](double x, double y, double z) { return std::fmod(37 * x + 11 * y * y + 5 * z * x, 200.0); };
    const std::array<size_t, 3> dims{7, 6, 5};
    const Volume a = fieldVolume<uint8_t>(dims, ScalarType::UInt8, f);
    const Volume b = fieldVolume<double>(dims, ScalarType::Float64, [&](double x, double y, double z) { return double(uint8_t(f(x, y, z))); });
    for (const std::array<size_t, 3>& cell : {std::array<size_t, 3>{0, 0, 0}, {3, 2, 1}, {5, 4, 3}}) {
        const std::array<double, 3> ga = centralDifferenceGradient(a, cell, {0.3, 0.6, 0.1});
        const std::array<double, 3> gb = centralDifferenceGradient(b, cell, {0.3, 0.6, 0.1});
        CHECK(ga == gb);
    }
}

TEST_CASE("on the built-in sphere the central normals are within 2 degrees of the exact ones", "[reference][central]") {
    // Points of the exact sphere (radius 0.47 n about the centre), the normal -grad / |grad| against
    // (p - c) / R. The samples are a distance ramp of 255/8 per voxel rounded to integers, so each
    // difference errs by up to 1 / (2 * 255/8) voxel of slope 1: about 1 degree, plus the ramp's
    // curvature across the cell. Measured: 0.81 degrees at most (n = 64) with central differences,
    // 2.65 with the cell's own gradient, whose kinks at the cell faces it does not have.
    const size_t n = 64;
    const Volume vol = makeSphereVolume(n);
    const double c = 0.5 * double(n - 1), radius = sphereRadius(n);
    const uint8_t* data = vol.as<uint8_t>();
    std::mt19937 rng(11);
    std::normal_distribution<double> gauss;
    double worst_central = 0, worst_cell = 0;
    for (int k = 0; k < 4000; ++k) {
        std::array<double, 3> dir{gauss(rng), gauss(rng), gauss(rng)};
        const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        std::array<size_t, 3> cell;
        std::array<double, 3> local;
        for (size_t a = 0; a < 3; ++a) {
            dir[a] /= len;
            const double q = c + radius * dir[a];
            cell[a] = size_t(std::floor(q));
            local[a] = q - double(cell[a]);
        }
        const std::array<double, 3> g = centralDifferenceGradient(vol, cell, local);
        worst_central = std::max(worst_central, angleDeg({-g[0], -g[1], -g[2]}, dir));
        double v[8];
        for (int i = 0; i < 8; ++i)
            v[i] = data[(cell[0] + ((i >> 2) & 1)) + n * ((cell[1] + ((i >> 1) & 1)) + n * (cell[2] + (i & 1)))];
        const std::array<double, 3> t = trilinearGradient(v, local);
        worst_cell = std::max(worst_cell, angleDeg({-t[0], -t[1], -t[2]}, dir));
    }
    INFO("worst angle: central " << worst_central << " degrees, cell's own gradient " << worst_cell);
    CHECK(worst_central < 2.0);
    CHECK(worst_central < worst_cell);
}

TEST_CASE("a cell outside the volume is an error naming the volume", "[reference][central]") {
    const Volume vol = makeSphereVolume(8);
    CHECK_THROWS_AS(centralDifferenceGradient(vol, {7, 0, 0}, {0, 0, 0}), Error);
    try {
        centralDifferenceGradient(vol, {0, 0, 9}, {0, 0, 0});
    } catch (const Error& e) {
        CHECK(std::string(e.what()).find("builtin:sphere") != std::string::npos);
    }
}
