// SPDX-License-Identifier: BSD-3-Clause
// Quantization maps (paper sections 3 and 5.1); the formulas and the topology guard are derived in
// quantize.h.
#include "render/quantize.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

QuantMap baseMap(double iso, double level, int r) {
    if (r < kMinRange || r > kMaxRange)
        throw Error("The quantization range r = " + std::to_string(r) + " is outside 2..10.");
    if (!(level >= 0 && level < r - 1))
        throw Error("The table level " + std::to_string(level) + " is outside 0 <= level < r-1 = " +
                    std::to_string(r - 1) + ", so quantization cannot keep inside and outside apart.");
    if (!std::isfinite(iso)) throw Error("The isovalue must be a finite number.");
    QuantMap m;
    m.iso = iso;
    m.level = level;
    m.r = r;
    m.below_max = int(std::floor(level));
    return m;
}

template <class T>
void quantizeTyped(const T* src, size_t n, const QuantMap& m, uint8_t* dst) {
    for (size_t i = 0; i < n; ++i) dst[i] = quantize(m, double(src[i]));
}

}  // namespace

const char* quantModeName(QuantMode mode) {
    switch (mode) {
        case QuantMode::Clamp: return "clamp";
        case QuantMode::Scale: return "scale";
        case QuantMode::Cell: return "cell";
    }
    return "?";
}

bool parseQuantMode(const char* name, QuantMode* out) {
    for (QuantMode m : {QuantMode::Clamp, QuantMode::Scale, QuantMode::Cell})
        if (std::strcmp(name, quantModeName(m)) == 0) {
            *out = m;
            return true;
        }
    return false;
}

QuantMap makeClampMap(double iso, double level, int r, double step) {
    QuantMap m = baseMap(iso, level, r);
    if (!(std::isfinite(step) && step > 0)) throw Error("The clamp step must be a finite number greater than 0.");
    m.scale = 1.0 / step;
    return m;
}

QuantMap makeScaleMap(double iso, double level, int r, double lo, double hi) {
    QuantMap m = baseMap(iso, level, r);
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= iso && iso < hi))
        throw Error("The scale window [" + std::to_string(lo) + ", " + std::to_string(hi) +
                    "] must contain the isovalue " + std::to_string(iso) + " with values above it.");
    m.scale = windowScale(iso, level, r, lo, hi);
    return m;
}

std::array<uint8_t, 256> buildQuantLut(const QuantMap& map) {
    std::array<uint8_t, 256> lut{};
    for (int v = 0; v < 256; ++v) lut[v] = quantize(map, double(v));
    return lut;
}

namespace {

// row[x] = quantizeValue(x) with scale s for x in [first, last]. With s fixed, q is non-decreasing
// in x (each floating-point step is monotone, and so are the clamps, the rounding and the guard,
// whose sides meet at iso: q <= below_max at or below it, q > below_max above), so from iso
// downward the first 0 holds for every smaller x and upward the first r - 1 for every larger one:
// a row is computed only where it changes (a few tens of its 256 values), every value the same.
void fillCellQuantRow(const CellQuantLut& lut, double s, int first, int last, uint8_t* row) {
    auto q = [&](int x) { return quantizeValue(double(x), lut.iso, lut.level, s, lut.r, lut.below_max); };
    const int split = std::clamp(int(std::floor(lut.iso)), first - 1, last);  // x <= split: at or below iso
    for (int x = split; x >= first; --x)
        if ((row[x] = q(x)) == 0) break;  // the rest of the row below stays 0
    const uint8_t top = uint8_t(lut.r - 1);
    for (int x = split + 1; x <= last; ++x)
        if ((row[x] = q(x)) == top) {
            std::fill(row + x + 1, row + last + 1, top);
            break;
        }
}

}  // namespace

CellQuantLut buildCellQuantLut(double iso, double level, int r) {
    CellQuantLut lut;
    lut.iso = iso;
    lut.level = level;
    lut.r = r;
    lut.below_max = int(std::floor(level));
    for (int v = 0; v < 256; ++v) {
        // Mirrors windowScale: the lower side limits s only when it has room and data below iso.
        lut.down[v] = (iso > v && level > 0) ? level / (iso - v) : HUGE_VAL;
        lut.up[v] = v > iso ? (double(r - 1) - level) / (double(v) - iso) : HUGE_VAL;
    }
    // Only rows with a finite s can be chosen (a straddling cell has hi > iso, so up[hi] is finite
    // and an infinite down never wins); the other rows stay 0 and are never read. Of a chosen row
    // only the cell's own values are read: x >= lo in row lo of q_down, x <= hi in row hi of q_up.
    lut.q_down.assign(256 * 256, 0);
    lut.q_up.assign(256 * 256, 0);
    for (int e = 0; e < 256; ++e) {
        if (lut.down[e] != HUGE_VAL) fillCellQuantRow(lut, lut.down[e], e, 255, &lut.q_down[size_t(e) * 256]);
        if (lut.up[e] != HUGE_VAL) fillCellQuantRow(lut, lut.up[e], 0, e, &lut.q_up[size_t(e) * 256]);
    }
    return lut;
}

std::vector<uint8_t> quantizeVolume(const Volume& volume, const QuantMap& map) {
    std::vector<uint8_t> out(volume.voxelCount());
    const size_t n = out.size();
    visitScalar(volume.type, [&](auto tag) {
        quantizeTyped(volume.as<typename decltype(tag)::type>(), n, map, out.data());
    });
    return out;
}

}  // namespace isoplane
