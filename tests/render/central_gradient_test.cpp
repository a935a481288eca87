// SPDX-License-Identifier: BSD-3-Clause
// The renderer's central-difference normals (render/central_gradient.h) against the reference ray
// caster's double-precision implementation (render/reference/central_gradient.h), written apart.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "render/central_gradient.h"
#include "render/reference/central_gradient.h"

using namespace isoplane;

TEST_CASE("central differences at any cell and point equal the reference's") {
    const std::array<size_t, 3> dims{7, 6, 5};
    std::vector<uint8_t> u8(dims[0] * dims[1] * dims[2]);
    std::vector<float> f32(u8.size());
    std::mt19937 rng(7);
    for (size_t i = 0; i < u8.size(); ++i) u8[i] = uint8_t(rng() % 256), f32[i] = float(rng() % 100000) * 0.01f;
    Volume vu, vf;
    vu.dims = vf.dims = dims;
    vu.type = ScalarType::UInt8, vu.data = u8.data();
    vf.type = ScalarType::Float32, vf.data = f32.data();
    std::uniform_real_distribution<float> unit(0, 1);
    int interior = 0, border = 0;
    for (size_t z = 0; z + 1 < dims[2]; ++z)
        for (size_t y = 0; y + 1 < dims[1]; ++y)
            for (size_t x = 0; x + 1 < dims[0]; ++x) {
                const bool inner = x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2];
                (inner ? interior : border) += 1;
                for (int k = 0; k < 4; ++k) {
                    const float p[3] = {unit(rng), unit(rng), unit(rng)};
                    float gu[3], gf[3];
                    centralDifferenceAt(u8.data(), dims, x, y, z, p, gu);
                    centralDifferenceAt(f32.data(), dims, x, y, z, p, gf);
                    const std::array<double, 3> ru = centralDifferenceGradient(vu, {x, y, z}, {p[0], p[1], p[2]});
                    const std::array<double, 3> rf = centralDifferenceGradient(vf, {x, y, z}, {p[0], p[1], p[2]});
                    for (int a = 0; a < 3; ++a) {
                        INFO("cell " << x << "," << y << "," << z << " axis " << a << (inner ? " interior" : " border"));
                        CHECK(gu[a] == Approx(ru[a]).margin(1e-3).epsilon(1e-5));
                        CHECK(gf[a] == Approx(rf[a]).margin(1e-3).epsilon(1e-5));
                    }
                }
            }
    CHECK(interior > 10);
    CHECK(border > 10);
}
