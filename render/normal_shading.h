// SPDX-License-Identifier: BSD-3-Clause
// Shading by a quantized normal: the colour of a unit normal looked up in a per-view table indexed
// by its octahedral code (Meyer et al., "On floating-point normal vectors", EGSR 2010), 2 x 9 bits,
// bins under 0.4 degrees wide. It lets the renderer shade each cell with a normal from its real,
// unquantized samples (the quantized tuples' table normals take only a few hundred directions on
// a sphere, which shows as rings) while the inner loop stays a look-up, as in paper section 4.2.
//
// An entry is computed on first use from the centre direction of its bin (not from the normal that
// asked), so the image does not depend on which thread got there first, and kept until the view
// or the lighting change. Entries are atomic words: several threads may compute one at once, and
// all compute the same value.
//
// With headlights only (the default lighting) the colour depends on the normal only through
// n.(-d) (Blinn-Phong with light and eye both along -d), so a table of kHeadlightBins bins of that
// cosine serves every view: no per-view recomputation and no octahedral code. Its entries too are
// computed on first use from their bin's centre, and kept until the lighting changes.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <algorithm>
#include <cmath>
#include <memory>

#include "common/simd.h"
#include "render/shading.h"
#include "render/simd_lanes.h"

namespace isoplane {

constexpr int kNormalCodeBits = 9;
constexpr int kHeadlightBins = 8192;
constexpr uint32_t kNormalCodeSide = 1u << kNormalCodeBits;

// Octahedral code of a non-zero vector n (need not be unit): u + side * v.
uint32_t octahedralCode(float x, float y, float z);
// The unit direction at the centre of a code's bin.
std::array<double, 3> octahedralDirection(uint32_t code);

class NormalShading {
public:
    NormalShading();
    // A new image: entries stay when lighting and d are those of the last image.
    void prepare(const Lighting& lighting, const std::array<double, 3>& d);
    // Packed colour R | G << 8 | B << 16 (the high byte is not colour) of the outward normal
    // (x, y, z), which need not be unit but must not be zero.
    [[gnu::always_inline]] uint32_t color(float x, float y, float z) {
        if (headlight_only_) {
            const float c = -(x * dx_ + y * dy_ + z * dz_) / std::sqrt(x * x + y * y + z * z);
            const int bin = std::min(kHeadlightBins - 1, std::max(0, int((c + 1.0f) * (0.5f * float(kHeadlightBins)))));
            const uint32_t e = headlight_[size_t(bin)].load(std::memory_order_relaxed);
            return (e & kHeadlightReady) ? e : computeHeadlight(bin);
        }
        const uint32_t code = octahedralCode(x, y, z);
        const uint32_t e = entries_[code].load(std::memory_order_relaxed);
        return (e >> 24) == epoch_ ? e : compute(code);
    }

    // Whether color() reads the headlight bins (headlights only): headlightColors4 applies.
    bool headlightOnly() const { return headlight_only_; }

    // color() of four outward normals (lanes of x, y, z), into out[l] for each lane l set in
    // lanes, whose normals must not be zero: each lane the float operations of color() for its
    // normal alone, so a colour does not depend on the normals beside it. headlightOnly() must hold.
    [[gnu::always_inline]] void headlightColors4(simd::f32x4 x, simd::f32x4 y, simd::f32x4 z, int lanes,
                                                 uint32_t out[4]) {
        using simd::f32x4;
        const f32x4 dot = (x * f32x4::splat(dx_) + y * f32x4::splat(dy_)) + z * f32x4::splat(dz_);
        const f32x4 c = simd::divide(simd::bitXor(dot, f32x4::splat(-0.0f)), simd::sqrt((x * x + y * y) + z * z));
        const f32x4 scaled = (c + f32x4::splat(1.0f)) * f32x4::splat(0.5f * float(kHeadlightBins));
        alignas(16) int32_t bins[4];
        simd::storeI32x4(simd::min(simd::i32x4::splat(kHeadlightBins - 1),
                                   simd::maxSigned(simd::i32x4::zero(), simd::truncateToInt32(scaled))),
                         bins);
        for (int l = 0; l < 4; ++l) {
            if (!(lanes >> l & 1)) continue;
            const uint32_t e = headlight_[size_t(bins[l])].load(std::memory_order_relaxed);
            out[l] = (e & kHeadlightReady) ? e : computeHeadlight(bins[l]);
        }
    }

    // color(n[0], n[1], n[2]) of the normal in lanes 0..2 of n (lane 3 is not read), the same
    // float operations in the same order: the products with the direction and with itself summed
    // left to right in lanes 0 and 2 at once.
    [[gnu::always_inline]] uint32_t color(simd::f32x4 n) {
        if (!headlight_only_) return color(n.lane<0>(), n.lane<1>(), n.lane<2>());
        using simd::f32x4;
        const f32x4 toward = n * f32x4::load(toward_), square = n * n;
        const f32x4 sums = (simd::shuffle<0, 0, 0, 0>(toward, square) + simd::shuffle<1, 1, 1, 1>(toward, square)) +
                           simd::shuffle<2, 2, 2, 2>(toward, square);
        const float c = -sums.lane<0>() / std::sqrt(sums.lane<2>());
        const int bin = std::min(kHeadlightBins - 1, std::max(0, int((c + 1.0f) * (0.5f * float(kHeadlightBins)))));
        const uint32_t e = headlight_[size_t(bin)].load(std::memory_order_relaxed);
        return (e & kHeadlightReady) ? e : computeHeadlight(bin);
    }

    // color() seen along a view direction of its own, d (unit; a perspective box's), with the
    // lighting of the last prepare(). Headlights only: the same bins; other lights: shaded now.
    uint32_t colorAlong(float x, float y, float z, const std::array<double, 3>& d) {
        if (headlight_only_) {
            const float c = -(x * float(d[0]) + y * float(d[1]) + z * float(d[2])) / std::sqrt(x * x + y * y + z * z);
            const int bin = std::min(kHeadlightBins - 1, std::max(0, int((c + 1.0f) * (0.5f * float(kHeadlightBins)))));
            const uint32_t e = headlight_[size_t(bin)].load(std::memory_order_relaxed);
            return (e & kHeadlightReady) ? e : computeHeadlight(bin);
        }
        return shadeAlong(x, y, z, d);
    }

private:
    uint32_t shadeAlong(float x, float y, float z, const std::array<double, 3>& d) const;
    uint32_t compute(uint32_t code);
    uint32_t computeHeadlight(int bin);
    static constexpr uint32_t kHeadlightReady = 1u << 31;
    bool headlight_only_ = false;
    float dx_ = 0, dy_ = 0, dz_ = 1;
    float toward_[4] = {0, 0, 1, 0};  // dx_, dy_, dz_, 0
    std::unique_ptr<std::atomic<uint32_t>[]> headlight_;  // kHeadlightBins colours by n.(-d), | ready
    Lighting headlight_lighting_;            // the lighting headlight_ was filled for
    bool headlight_ready_ = false;
    std::unique_ptr<std::atomic<uint32_t>[]> entries_;  // colour | epoch << 24
    uint32_t epoch_ = 0;
    Lighting lighting_;
    std::array<double, 3> d_{};
    bool ready_ = false;
};

}  // namespace isoplane
