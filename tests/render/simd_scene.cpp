// SPDX-License-Identifier: BSD-3-Clause
// The scene of simd_scene.h. Built twice: as it is, and with ISOPLANE_TEST_SCALAR_SCENE, which
// forces the plain C++ backend. The kernels it calls live in backend-named namespaces
// (common/simd.h), so the two builds do not share them. A build with ISOPLANE_SIMD_SCALAR set
// everywhere compiles both with the plain backend.
#if defined(ISOPLANE_TEST_SCALAR_SCENE) && !defined(ISOPLANE_SIMD_SCALAR)
#define ISOPLANE_SIMD_SCALAR 1
#endif
#include "tests/render/simd_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "common/simd.h"
#include "render/cell_samples.h"
#include "render/central_gradient.h"
#include "render/composite.h"
#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "render/simd_plane_offsets.h"
#include "render/camera/projection_table.h"
#include "render/camera/camera.h"

#if defined(ISOPLANE_TEST_SCALAR_SCENE)
#define ISOPLANE_TEST_KERNEL_SCENE kernelSceneForcedScalar
#else
#define ISOPLANE_TEST_KERNEL_SCENE kernelSceneDefaultBackend
#endif

namespace isoplane_test {
namespace {

using namespace isoplane;
using simd::f32x4;

constexpr size_t kN = 34;  // samples per axis: rows of 33 cells span three 16-sample windows
constexpr double kIso = 127.5;
constexpr int kThreshold = 127;

// A ball whose values fall off from the centre, with a ripple so that gradients vary.
std::vector<uint8_t> ballVolume() {
    std::vector<uint8_t> v(kN * kN * kN);
    for (size_t z = 0; z < kN; ++z)
        for (size_t y = 0; y < kN; ++y)
            for (size_t x = 0; x < kN; ++x) {
                const double dx = double(x) - 16.3, dy = double(y) - 15.8, dz = double(z) - 16.1;
                const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
                const double value = 255 * (1 - r / 24) + 9 * std::sin(0.7 * double(x) + 0.3 * double(y * z));
                v[x + kN * (y + kN * z)] = uint8_t(std::clamp(value, 0.0, 255.0));
            }
    return v;
}

uint32_t packedColor(const float n[3]) {
    uint32_t c = 0xff000000u;
    for (int k = 0; k < 3; ++k) c |= uint32_t(std::lround(127.5f + 127.0f * n[k])) << (8 * k);
    return c;
}

// 'add' of one fragment over its footprint, four fractions per vector as the traversal does.
void addFootprint(KernelScene& out, const CellProjection& P, int fu, int fv, int sx, int sy, uint32_t color) {
    const float* frac = P.fractions(sx, sy);
    const f32x4 rgb1 = unpackColor(color), alpha = f32x4::splat(0.6f), one = f32x4::splat(1.0f);
    for (int rr = 0; rr < P.K; ++rr)
        for (int cc = 0; cc < P.K; cc += 4) {
            const f32x4 ab = simd::min(alpha * f32x4::load(frac + rr * P.K + cc), one);
            const f32x4 lanes[4] = {simd::broadcast<0>(ab), simd::broadcast<1>(ab), simd::broadcast<2>(ab),
                                    simd::broadcast<3>(ab)};
            for (int k = 0; k < 4 && cc + k < P.K; ++k) {
                const int row = fv + rr, col = fu + cc + k;
                if (row < 0 || row >= out.height || col < 0 || col >= out.width) continue;
                compositeAdd4(&out.add_rgba[(size_t(row) * size_t(out.width) + size_t(col)) * 4], rgb1, lanes[k]);
            }
        }
}

struct SceneSetUp {
    Camera cam;
    CellProjection P;
    CoverageView view;
};

// One surface cell: its gradients, its 'add' footprint and its coverage fragment.
void drawCell(KernelScene& out, const SceneSetUp& set, const std::vector<uint8_t>& data, size_t x, size_t y, size_t z) {
    const std::array<size_t, 3> dims = {kN, kN, kN};
    const size_t first = x + kN * (y + kN * z);
    float v[8], iso_rel;
    loadCellValues<uint8_t>(data.data(), first, kN, kN * kN, kIso, v, &iso_rel);
    uint8_t q[8];
    for (int i = 0; i < 8; ++i) q[i] = data[first + ((i >> 2) & 1) + kN * ((i >> 1) & 1) + kN * kN * (i & 1)];
    float g[3] = {0, 0, 0};
    if (x >= 1 && y >= 1 && z >= 1 && x + 2 < kN && y + 2 < kN && z + 2 < kN) {
        const float p0[3] = {0.5f, 0.5f, 0.5f}, p1[3] = {0.25f, 0.75f, 0.125f};
        float g1[3];
        centralDifferenceAt(data.data(), dims, x, y, z, p1, g1);
        out.normals.insert(out.normals.end(), g1, g1 + 3);
        centralDifferenceAt(data.data(), dims, x, y, z, p0, g);
        out.normals.insert(out.normals.end(), g, g + 3);
    }
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 0)) return;
    const float n[3] = {-g[0] / len, -g[1] / len, -g[2] / len};
    const CellProjection& P = set.P;
    const double mu = P.marker0[0] + double(x) * P.step[0][0] + double(y) * P.step[1][0] + double(z) * P.step[2][0];
    const double mv = P.marker0[1] + double(x) * P.step[0][1] + double(y) * P.step[1][1] + double(z) * P.step[2][1];
    const int fu = int(std::floor(mu)), fv = int(std::floor(mv));
    const float frac_u = float(mu - std::floor(mu)), frac_v = float(mv - std::floor(mv));
    const uint32_t color = packedColor(n);
    addFootprint(out, P, fu, fv, std::min(int(frac_u * float(P.n)), P.n - 1), std::min(int(frac_v * float(P.n)), P.n - 1),
                 color);
    if (!(n[0] * set.view.e[0] + n[1] * set.view.e[1] + n[2] * set.view.e[2] > 0)) return;
    FragmentShape shape;
    if (!makeFragmentShape(set.view, n, q, kIso, &shape)) return;
    // planeOffsets4 in this translation unit's backend (planeOffset is the library's): it must
    // give planeOffset's float, so the scene is the same in both.
    const FragmentShape* shapes[4] = {&shape, &shape, &shape, &shape};
    const float* values[4] = {v, v, v, v};
    const float isos[4] = {iso_rel, iso_rel, iso_rel, iso_rel};
    float rhos[4];
    planeOffsets4(shapes, values, isos, rhos);
    const float rho = rhos[0];
    const float library_rho = planeOffset(shape, v, iso_rel);
    out.offset_mismatches += std::memcmp(&rho, &library_rho, sizeof rho) != 0;
    ++out.fragments;
    const int clip[4] = {-fu, out.width - 1 - fu, -fv, out.height - 1 - fv};
    int rect[4];
    const f32x4 rgb1 = unpackColor(color);
    forFragmentMasks(set.view, shape, rho, P.K, frac_u, frac_v, clip, rect, [&](int rr, int cc, uint32_t m) {
        const size_t p = size_t(fv + rr) * size_t(out.width) + size_t(fu + cc);
        const uint32_t had = out.masks[p], added = m & ~had;
        out.masks[p] = uint16_t(had | added);
        compositeCoverageShare(&out.coverage_rgba[4 * p], rgb1, added, (had | added) == kCoverageFull);
    });
}

}  // namespace

KernelScene ISOPLANE_TEST_KERNEL_SCENE() {
    KernelScene out;
    out.backend = simd::backendName();
    const std::vector<uint8_t> data = ballVolume();
    const std::array<double, 3> spacing = {1.0, 1.0, 1.0};
    SceneSetUp set;
    set.cam = makeCamera(ViewSpec{35, 25, false, {0, 0, -1}, 1.5}, {kN, kN, kN}, spacing);
    set.P = buildCellProjection(set.cam, spacing, kMarkerSteps, coverageFootprintMargin(set.cam, spacing));
    set.view = makeCoverageView(set.cam, spacing, set.P);
    out.width = set.cam.width, out.height = set.cam.height;
    const size_t pixels = size_t(out.width) * size_t(out.height);
    out.add_rgba.assign(4 * pixels, 0.0f);
    out.coverage_rgba.assign(4 * pixels, 0.0f);
    out.masks.assign(pixels, 0);
    const uint8_t* end = data.data() + data.size();
    for (size_t z = 0; z + 1 < kN; ++z)
        for (size_t y = 0; y + 1 < kN; ++y) {
            const uint8_t* row[4] = {&data[kN * (y + kN * z)], &data[kN * (y + kN * (z + 1))],
                                     &data[kN * (y + 1 + kN * z)], &data[kN * (y + 1 + kN * (z + 1))]};
            for (size_t x0 = 0; x0 + 1 < kN; x0 += 15) {
                const int count = int(std::min<size_t>(16, kN - x0));
                uint32_t a[4];
                for (int k = 0; k < 4; ++k) a[k] = aboveBits(row[k] + x0, count, kThreshold, end);
                out.above.insert(out.above.end(), a, a + 4);
                uint32_t mask = cellMask(a[0], a[1], a[2], a[3], count - 1);
                while (mask) drawCell(out, set, data, x0 + size_t(takeNextCell(mask, true)), y, z);
            }
        }
    return out;
}

}  // namespace isoplane_test
