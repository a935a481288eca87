// SPDX-License-Identifier: BSD-3-Clause
// Axis-aligned placements applied by permuting and flipping the samples once at load, so that the
// renderer, which works in index space with per-axis spacing, needs no notion of orientation.
#include "formats/volume/orientation.h"

#include "formats/volume/sample_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace isoplane {
namespace volume_detail {

namespace {

const char* const kFileAxisNames[3] = {"i", "j", "k"};

// The world axis file axis a runs along, its sense (+1 or -1) and its step's length; fails for a
// zero, non-finite or oblique step.
struct AxisRun {
    int world = 0;
    int sense = 1;
    double length = 0;
};

AxisRun axisRun(const AxisMatrix& m, int a, const std::string& file, const std::string& field) {
    AxisRun r;
    double n2 = 0;
    for (int w = 0; w < 3; ++w) {
        if (!std::isfinite(m[w][a])) fail(file, "field '" + field + "' gives file axis " + kFileAxisNames[a] + " a non-finite step.");
        n2 += m[w][a] * m[w][a];
        if (std::fabs(m[w][a]) > std::fabs(m[r.world][a])) r.world = w;
    }
    r.length = std::sqrt(n2);
    if (!(r.length > 0)) fail(file, "field '" + field + "' gives file axis " + kFileAxisNames[a] + " a zero step.");
    if (!std::isfinite(r.length))
        fail(file, "field '" + field + "' gives file axis " + kFileAxisNames[a] + " a step too long to be a spacing.");
    r.sense = m[r.world][a] < 0 ? -1 : 1;
    const double off = std::sqrt(std::max(0.0, n2 - m[r.world][a] * m[r.world][a]));
    if (off > kObliqueTolerance * r.length) {
        const double degrees = std::atan2(off, std::fabs(m[r.world][a])) * 180.0 / M_PI;
        char angle[32];
        std::snprintf(angle, sizeof angle, "%.3g", degrees);
        fail(file, "field '" + field + "' places the grid obliquely: file axis " + kFileAxisNames[a] + " is " + angle +
                       " degrees from the nearest world axis. isoplane renders axis-aligned grids (flips and axis "
                       "permutations are applied); resample the volume onto an axis-aligned grid first.");
    }
    return r;
}

// dst[u] = src[the file index that lands on u], one pass in dst order. stride[w] is the signed
// step in src of one step along Volume axis w; base is the src index of Volume's sample 0.
template <class T>
void permuteSamples(const T* src, T* dst, const std::array<size_t, 3>& dims, const std::array<int64_t, 3>& stride,
                    int64_t base) {
    size_t out = 0;
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y) {
            int64_t in = base + int64_t(z) * stride[2] + int64_t(y) * stride[1];
            for (size_t x = 0; x < dims[0]; ++x, in += stride[0]) dst[out++] = src[in];
        }
}

void permuteBySize(const void* src, void* dst, size_t size, const std::array<size_t, 3>& dims,
                   const std::array<int64_t, 3>& stride, int64_t base) {
    switch (size) {
        case 1: return permuteSamples(static_cast<const uint8_t*>(src), static_cast<uint8_t*>(dst), dims, stride, base);
        case 2: return permuteSamples(static_cast<const uint16_t*>(src), static_cast<uint16_t*>(dst), dims, stride, base);
        case 4: return permuteSamples(static_cast<const uint32_t*>(src), static_cast<uint32_t*>(dst), dims, stride, base);
        default: return permuteSamples(static_cast<const uint64_t*>(src), static_cast<uint64_t*>(dst), dims, stride, base);
    }
}

template <class T>
void reflectSamples(const T* src, T* dst, size_t n) {
    for (size_t i = 0; i < n; ++i) {
        if constexpr (std::is_floating_point<T>::value) dst[i] = -src[i];
        else dst[i] = T(~src[i]);
    }
}

}  // namespace

std::string axisDirections(const AxisMatrix& axes, bool anatomical) {
    static const char* const positive = "RAS";
    static const char* const negative = "LPI";
    std::string out;
    for (int a = 0; a < 3; ++a) {
        int w = 0;
        for (int c = 1; c < 3; ++c)
            if (std::fabs(axes[c][a]) > std::fabs(axes[w][a])) w = c;
        const bool neg = axes[w][a] < 0;
        if (anatomical) out += neg ? negative[w] : positive[w];
        else out += std::string(neg ? "-" : "+") + char('x' + w);
    }
    return out;
}

void placeVolume(Volume* v, const Placement& placement, const std::string& field) {
    const std::string& file = v->source;
    std::array<AxisRun, 3> run;
    std::array<int, 3> file_axis_of{-1, -1, -1};  // world axis w <- file axis
    for (int a = 0; a < 3; ++a) {
        run[a] = axisRun(placement.axes, a, file, field);
        if (file_axis_of[run[a].world] >= 0)
            fail(file, "field '" + field + "' runs file axes " + kFileAxisNames[file_axis_of[run[a].world]] + " and " +
                           kFileAxisNames[a] + " along the same world axis: the grid is degenerate.");
        file_axis_of[run[a].world] = a;
    }
    VolumeOrientation& o = v->orientation;
    o.source = placement.source;
    o.frame = placement.frame;
    o.file_axes = axisDirections(placement.axes, placement.frame == "RAS");
    o.origin = placement.origin;
    bool identity = true;
    for (int a = 0; a < 3; ++a) identity &= run[a].world == a && run[a].sense > 0;
    const std::array<size_t, 3> file_dims = v->dims;
    const std::array<int64_t, 3> file_stride{1, int64_t(file_dims[0]), int64_t(file_dims[0] * file_dims[1])};
    std::array<int64_t, 3> stride{};
    int64_t base = 0;
    for (int w = 0; w < 3; ++w) {
        const int a = file_axis_of[w];
        v->dims[w] = file_dims[a];
        v->spacing[w] = run[a].length;
        stride[w] = run[a].sense * file_stride[a];
        if (run[a].sense < 0) {
            base += int64_t(file_dims[a] - 1) * file_stride[a];
            for (int c = 0; c < 3; ++c) o.origin[c] += placement.axes[c][a] * double(file_dims[a] - 1);
        }
    }
    if (identity || !v->data) return;
    std::shared_ptr<uint8_t> buffer = allocateSamples(v->byteCount(), file);
    permuteBySize(v->data, buffer.get(), scalarSize(v->type), v->dims, stride, base);
    v->data = buffer.get();
    v->owner = buffer;
    v->mapped = false;
    o.reoriented = true;
}

void applyValueScaling(Volume* v, double slope, double intercept) {
    if (slope > 0) {
        v->value_scale = slope;
        v->value_offset = intercept;
        return;
    }
    // stored' = C - stored with C = -1 for signed integers (~v), the type's maximum for unsigned
    // ones (~v) and 0 for floats (-v): physical = slope * (C - stored') + intercept.
    const double c = visitScalar(v->type, [](auto tag) {
        using T = typename decltype(tag)::type;
        if (std::is_floating_point<T>::value) return 0.0;
        return std::is_signed<T>::value ? -1.0 : double(std::numeric_limits<T>::max());
    });
    v->value_scale = -slope;
    v->value_offset = slope * c + intercept;
    if (!v->data) return;
    std::shared_ptr<uint8_t> buffer = allocateSamples(v->byteCount(), v->source);
    const size_t n = v->voxelCount();
    visitScalar(v->type, [&](auto tag) {
        using T = typename decltype(tag)::type;
        reflectSamples(v->as<T>(), reinterpret_cast<T*>(buffer.get()), n);
    });
    v->data = buffer.get();
    v->owner = buffer;
    v->mapped = false;
}

}  // namespace volume_detail
}  // namespace isoplane
