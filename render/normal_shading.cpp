// SPDX-License-Identifier: BSD-3-Clause
// Octahedral normal codes and the per-view shading table of normal_shading.h.
#include "render/normal_shading.h"

#include <algorithm>
#include <cmath>

namespace isoplane {

uint32_t octahedralCode(float x, float y, float z) {
    const float inv = 1.0f / (std::fabs(x) + std::fabs(y) + std::fabs(z));
    float u = x * inv, v = y * inv;
    if (z < 0) {
        const float fu = (1 - std::fabs(v)) * (u >= 0 ? 1.0f : -1.0f);
        const float fv = (1 - std::fabs(u)) * (v >= 0 ? 1.0f : -1.0f);
        u = fu, v = fv;
    }
    const float side = float(kNormalCodeSide);
    const int iu = std::min(int(kNormalCodeSide) - 1, std::max(0, int((u * 0.5f + 0.5f) * side)));
    const int iv = std::min(int(kNormalCodeSide) - 1, std::max(0, int((v * 0.5f + 0.5f) * side)));
    return uint32_t(iu) + kNormalCodeSide * uint32_t(iv);
}

std::array<double, 3> octahedralDirection(uint32_t code) {
    const double side = double(kNormalCodeSide);
    double u = ((code % kNormalCodeSide) + 0.5) / side * 2 - 1;
    double v = ((code / kNormalCodeSide) + 0.5) / side * 2 - 1;
    const double z = 1 - std::fabs(u) - std::fabs(v);
    if (z < 0) {
        const double fu = (1 - std::fabs(v)) * (u >= 0 ? 1.0 : -1.0);
        const double fv = (1 - std::fabs(u)) * (v >= 0 ? 1.0 : -1.0);
        u = fu, v = fv;
    }
    const double len = std::sqrt(u * u + v * v + z * z);
    return {u / len, v / len, z / len};
}

NormalShading::NormalShading() = default;

void NormalShading::prepare(const Lighting& lighting, const std::array<double, 3>& d) {
    headlight_only_ = !lighting.lights.empty();
    for (const DirectionalLight& light : lighting.lights) headlight_only_ = headlight_only_ && light.headlight;
    if (headlight_only_) {
        dx_ = float(d[0]), dy_ = float(d[1]), dz_ = float(d[2]);
        toward_[0] = dx_, toward_[1] = dy_, toward_[2] = dz_;
        if (headlight_ready_ && sameLighting(lighting, headlight_lighting_)) return;
        if (!headlight_) headlight_.reset(new std::atomic<uint32_t>[kHeadlightBins]);
        for (int i = 0; i < kHeadlightBins; ++i) headlight_[size_t(i)].store(0, std::memory_order_relaxed);
        lighting_ = lighting;
        ready_ = false;  // the octahedral entries, if any, were shaded for another lighting
        headlight_lighting_ = lighting;
        headlight_ready_ = true;
        return;
    }
    if (ready_ && d == d_ && sameLighting(lighting, lighting_)) return;
    if (!entries_) {
        // Only lights other than headlights need this table (1 MB).
        entries_.reset(new std::atomic<uint32_t>[size_t(kNormalCodeSide) * kNormalCodeSide]);
        for (size_t i = 0; i < size_t(kNormalCodeSide) * kNormalCodeSide; ++i) entries_[i].store(0, std::memory_order_relaxed);
        epoch_ = 0;
    }
    lighting_ = lighting;
    d_ = d;
    ready_ = true;
    if (++epoch_ > 255) {
        for (size_t i = 0; i < size_t(kNormalCodeSide) * kNormalCodeSide; ++i) entries_[i].store(0, std::memory_order_relaxed);
        epoch_ = 1;
    }
}

uint32_t NormalShading::computeHeadlight(int bin) {
    // Any view will do: the colour is a function of n.(-d). Here d = -z, n in the x-z plane.
    const double c = -1 + (bin + 0.5) * 2.0 / kHeadlightBins;
    // headlight_lighting_, not lighting_: the octahedral table may have been prepared since.
    const std::array<double, 3> rgb = shade(headlight_lighting_, {std::sqrt(std::max(0.0, 1 - c * c)), 0, c}, {0, 0, -1});
    uint32_t e = kHeadlightReady;
    for (int k = 0; k < 3; ++k) e |= uint32_t(rgb[k] * 255.0 + 0.5) << (8 * k);
    headlight_[size_t(bin)].store(e, std::memory_order_relaxed);
    return e;
}

uint32_t NormalShading::shadeAlong(float x, float y, float z, const std::array<double, 3>& d) const {
    const double len = std::sqrt(double(x) * x + double(y) * y + double(z) * z);
    const std::array<double, 3> c = shade(lighting_, {x / len, y / len, z / len}, d);
    uint32_t e = 0;
    for (int k = 0; k < 3; ++k) e |= uint32_t(c[k] * 255.0 + 0.5) << (8 * k);  // c in [0, 1]
    return e;
}

uint32_t NormalShading::compute(uint32_t code) {
    const std::array<double, 3> c = shade(lighting_, octahedralDirection(code), d_);
    uint32_t e = epoch_ << 24;
    for (int k = 0; k < 3; ++k) e |= uint32_t(c[k] * 255.0 + 0.5) << (8 * k);  // c in [0, 1]
    entries_[code].store(e, std::memory_order_relaxed);
    return e;
}

}  // namespace isoplane
