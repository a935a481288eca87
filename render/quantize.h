// SPDX-License-Identifier: BSD-3-Clause
// Quantization of voxel values to the table's range 0..r-1 around the isovalue (paper sections 3
// and 5.1). Every mode is one linear map around the isovalue,
//     t = level' + (x - iso) * s,   q = clamp(roundHalfDown(t), 0, r-1),
// followed by a topology guard: q > level' exactly when x > iso (a voxel "inside" the quantized
// data iff it was inside the original), so quantization never adds or removes surface cells
// (section 2, "Data can be quantized"). The modes differ only in s:
// - clamp: s = 1 / step (step in data units, default 1): values within about (r-1)/2 steps of iso
//   keep their differences, the rest clamp to 0 or r-1;
// - scale: a data window [lo, hi] with lo <= iso < hi (default: the data's min..max) is mapped with
//   the largest s for which both ends stay inside 0..r-1: s = min(level'/(iso-lo),
//   (r-1-level')/(hi-iso)); iso lands on level' and the map stays linear (no kink at iso);
// - cell: the same formula with [lo, hi] = the cell's own 8 values, applied per surface cell during
//   the traversal (section 5.1).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "formats/volume/volume.h"

namespace isoplane {

enum class QuantMode : uint8_t { Clamp, Scale, Cell };

const char* quantModeName(QuantMode mode);                 // "clamp", "scale", "cell"
bool parseQuantMode(const char* name, QuantMode* out);

struct QuantMap {
    double iso = 0;    // data value that maps onto the level
    double level = 0;  // the table's level l' (0 <= level < r-1)
    double scale = 1;  // s: quantized units per data unit
    int r = 8;
    int below_max = 0;  // largest q that counts as outside: floor(level)
};

// Throws isoplane::Error unless 2 <= r <= 10, 0 <= level < r-1 and iso is finite.
QuantMap makeClampMap(double iso, double level, int r, double step);
// Throws isoplane::Error unless lo <= iso < hi (all finite).
QuantMap makeScaleMap(double iso, double level, int r, double lo, double hi);

// s of the scale formula for a window; requires lo <= iso < hi.
inline double windowScale(double iso, double level, int r, double lo, double hi) {
    // A side with no room (level 0, or no data below iso) does not limit s.
    double up = (double(r - 1) - level) / (hi - iso);
    if (!(iso > lo && level > 0)) return up;
    const double down = level / (iso - lo);
    return down < up ? down : up;
}

// The comparisons are the quiet ones (std::isless and friends), so a NaN sample, which counts as
// outside, raises no floating-point exception (debug test builds trap them).
inline uint8_t quantizeValue(double x, double iso, double level, double scale, int r, int below_max) {
    if (std::isnan(x)) return 0;
    double t = level + (x - iso) * scale;
    // An infinite sample in a cell's range makes the scale 0 and t = inf * 0: its side decides.
    if (std::isnan(t)) t = std::isgreater(x, iso) ? double(r) : -1.0;
    // Far-off values clamp first, so the conversion below stays in range.
    if (std::isless(t, -1.0)) t = -1.0;
    if (std::isgreater(t, double(r))) t = double(r);
    // Round half down, q = ceil(t - 0.5), with one truncation of a positive number (16.5 - t > 0):
    // x == iso with a half-integer level stays at or below the level.
    int qi = 16 - int(16.5 - t);
    qi = qi < 0 ? 0 : (qi > r - 1 ? r - 1 : qi);
    // The guard makes the topology exact even where t rounds (e.g. x - iso below the ulp of t).
    if (std::isgreater(x, iso)) return uint8_t(qi > below_max ? qi : below_max + 1);
    return uint8_t(qi <= below_max ? qi : below_max);
}

inline uint8_t quantize(const QuantMap& m, double x) {
    return quantizeValue(x, m.iso, m.level, m.scale, m.r, m.below_max);
}

// The 256-entry table q(v) for uint8 volumes: applied on the fly, so no copy of the volume exists.
std::array<uint8_t, 256> buildQuantLut(const QuantMap& map);

// A quantized uint8 copy of a volume of any type (clamp and scale modes for non-uint8 data).
std::vector<uint8_t> quantizeVolume(const Volume& volume, const QuantMap& map);

// Quantizes one cell's values with its own range (cell mode, section 5.1). Requires the cell to
// straddle iso (some value > iso, some <= iso).
inline void quantizeCell(const double x[8], double iso, double level, int r, int below_max,
                         uint8_t q[8]) {
    // Ternaries, not fmin/fmax (library calls here); quiet comparisons skip NaN samples.
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < 8; ++i) {
        lo = std::isless(x[i], lo) ? x[i] : lo;
        hi = std::isgreater(x[i], hi) ? x[i] : hi;
    }
    const double s = windowScale(iso, level, r, lo, hi);
    for (int i = 0; i < 8; ++i) q[i] = quantizeValue(x[i], iso, level, s, r, below_max);
}

// quantizeCell for integer samples of at most 16 bits (exact in double, never NaN), bit for bit
// its result (tests/render/quantize_test.cpp) with the cell's range found in integers rather than
// in quiet double comparisons, and no NaN test of a sample. iso must be finite.
template <class I>
inline void quantizeCellInt(const I x[8], double iso, double level, int r, int below_max, uint8_t q[8]) {
    static_assert(std::is_integral<I>::value && sizeof(I) <= 2, "samples exact in double");
    int lo = x[0], hi = x[0];
    for (int i = 1; i < 8; ++i) {
        lo = x[i] < lo ? int(x[i]) : lo;
        hi = x[i] > hi ? int(x[i]) : hi;
    }
    const double s = windowScale(iso, level, r, double(lo), double(hi));
    for (int i = 0; i < 8; ++i) {
        const double xi = double(x[i]);
        double t = level + (xi - iso) * s;
        if (std::isnan(t)) t = xi > iso ? double(r) : -1.0;  // quantizeValue's case of an infinite s
        t = t < -1.0 ? -1.0 : t;
        t = t > double(r) ? double(r) : t;
        int qi = 16 - int(16.5 - t);
        qi = qi < 0 ? 0 : (qi > r - 1 ? r - 1 : qi);
        q[i] = uint8_t(xi > iso ? (qi > below_max ? qi : below_max + 1) : (qi <= below_max ? qi : below_max));
    }
}

// Cell mode for uint8 samples. s = min(down(lo), up(hi)) is decided by one end of the cell's
// range alone, so q(x) is a function of (x, lo) or of (x, hi): two 256 x 256 tables of results,
// built once per isovalue, turn the quantization of a cell into a compare and 8 byte loads. Bit for
// bit the result of quantizeCell (tests/render/quantize_test.cpp).
struct CellQuantLut {
    double down[256];  // level / (iso - lo), or +inf where the lower side does not limit s
    double up[256];    // (r-1-level) / (hi - iso) for hi > iso, +inf otherwise
    std::vector<uint8_t> q_down;  // [lo * 256 + x]: q(x) with s = down[lo] (rows with finite s)
    std::vector<uint8_t> q_up;    // [hi * 256 + x]: q(x) with s = up[hi]
    double iso = 0, level = 0;
    int r = 8, below_max = 0;
};
CellQuantLut buildCellQuantLut(double iso, double level, int r);

// x: the cell's 8 samples, which must straddle iso (some above, some at or below).
inline void quantizeCellU8(const CellQuantLut& lut, const uint8_t x[8], uint8_t q[8]) {
    int lo = x[0], hi = x[0];
    for (int i = 1; i < 8; ++i) {
        lo = x[i] < lo ? x[i] : lo;
        hi = x[i] > hi ? x[i] : hi;
    }
    // Ties take up, as windowScale does.
    const uint8_t* row = lut.down[lo] < lut.up[hi] ? &lut.q_down[size_t(lo) << 8] : &lut.q_up[size_t(hi) << 8];
    for (int i = 0; i < 8; ++i) q[i] = row[x[i]];
}

}  // namespace isoplane
