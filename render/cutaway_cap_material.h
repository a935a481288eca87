// SPDX-License-Identifier: BSD-3-Clause
// Whether the entry points of a cap face (render/cutaway.h) over a box of them lie in material,
// answered from a map of the face's sample layers. Internal to the renderer
// (render/cutaway_caps.cpp).
//
// Why. The caps decide material per tile, then per quadrant and per pixel where a tile is mixed:
// is every sample of the cells the box of its entry points reaches above the isovalue, or none?
// A crop face, or a clip plane along an axis, keeps its entry points within two or three sample
// layers along its axis (their rounding puts them on either side of a sample plane), so each
// box is thin along that axis and wide across it. Read sample by sample, each box costs its
// samples, and a tile's quadrants and pixels read them again. Here the layers the entry points of
// a band reach are read once: per sample position across the axis, whether all its layers are
// above the isovalue and whether none is, and a summed-area table of each flag answers a box in
// four look-ups. A box's own layers are some of the map's, so a verdict from all of them holds
// for every sample of the box's cells too: sound for every interpolant there, as the box test's.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "render/cutaway.h"
#include "render/cutaway_tiles.h"

namespace isoplane {
namespace cutaway_caps {

// The samples [*first, *last] of the cells that the index range [lo, hi] reaches along an axis
// of n >= 2 samples, the range clamped into the volume.
[[gnu::always_inline]] inline void cellSamples(double lo, double hi, size_t n, size_t* first, size_t* last) {
    // The clamped values lie in [0, n - 1]: their signed conversions are the unsigned ones.
    const double top = double(n - 1);
    *first = std::min(size_t(int64_t(std::clamp(lo, 0.0, top))), n - 2);
    *last = std::min(size_t(int64_t(std::clamp(hi, 0.0, top))), n - 2) + 1;
}

// double(v) > iso for every sample v of type T. For integer samples of up to 32 bits it is an
// integer comparison with the largest integer not above iso: v > iso exactly when v > floor(iso).
template <class T>
class AboveLevel {
public:
    explicit AboveLevel(double iso) : iso_(iso) {
        if constexpr (kInteger) {
            const double least = double(std::numeric_limits<int64_t>::min() / 2);
            const double most = double(std::numeric_limits<int64_t>::max() / 2);
            // A NaN level has no sample above it; one beyond the type's range every or none.
            threshold_ = !(iso == iso) ? std::numeric_limits<int64_t>::max()
                         : iso < least ? std::numeric_limits<int64_t>::min()
                         : iso > most  ? std::numeric_limits<int64_t>::max()
                                       : int64_t(std::floor(iso));
        }
    }
    bool operator()(T v) const {
        if constexpr (kInteger) return int64_t(v) > threshold_;
        else return double(v) > iso_;
    }

private:
    static constexpr bool kInteger = std::is_integral<T>::value && sizeof(T) <= 4;
    double iso_;
    int64_t threshold_ = 0;
};

// The material map of one face over one band.
template <class T>
class FaceMaterial {
public:
    // The most layers along the face's axis, and the most sample positions across it, mapped.
    static constexpr size_t kMaxLayers = 4;
    static constexpr size_t kMaxPositions = size_t(1) << 22;

    // Reads the samples of the cells the entry points over the pixel rectangle area reach, when
    // along some axis they span at most kMaxLayers samples; false (and no map) otherwise, or where
    // an axis holds fewer than two samples. Across that axis only the cells of the index box
    // [box_lo, box_hi] (the kept box, where the face lies) and their neighbours are mapped: the
    // entry points over the whole rectangle reach far beyond the face, and a box beyond the map
    // has no verdict from it.
    bool plan(const std::array<ImageAffine, 3>& entry, const cutaway_tiles::Tile& area, const CapSamples& s,
              const T* data, const std::array<double, 3>& box_lo, const std::array<double, 3>& box_hi) {
        dims_ = s.dims;
        size_t box_first[3], box_last[3];
        for (int k = 0; k < 3; ++k) {
            if (s.dims[size_t(k)] < 2) return false;
            double lo, hi;
            area.range(entry[size_t(k)], &lo, &hi);
            cellSamples(lo, hi, s.dims[size_t(k)], &first_[k], &last_[k]);
            cellSamples(box_lo[size_t(k)] - 1, box_hi[size_t(k)] + 1, s.dims[size_t(k)], &box_first[k], &box_last[k]);
        }
        axis_ = 0;
        for (int k = 1; k < 3; ++k)
            if (last_[k] - first_[k] < last_[axis_] - first_[axis_]) axis_ = k;
        const size_t layers = last_[axis_] - first_[axis_] + 1;
        u_ = (axis_ + 1) % 3, v_ = (axis_ + 2) % 3;
        for (int k : {u_, v_}) {
            first_[k] = std::max(first_[k], box_first[k]), last_[k] = std::min(last_[k], box_last[k]);
            if (first_[k] > last_[k]) return false;
        }
        width_ = last_[u_] - first_[u_] + 2;
        const size_t height = last_[v_] - first_[v_] + 2;
        if (layers > kMaxLayers || (width_ - 1) * (height - 1) > kMaxPositions) return false;
        const size_t stride[3] = {1, s.dims[0], s.dims[0] * s.dims[1]};
        const size_t across = stride[u_], along = stride[axis_];
        const AboveLevel<T> above(s.iso);
        counts_.assign(width_ * height, 0);
        for (size_t j = 1; j < height; ++j) {
            const T* row = data + first_[axis_] * along + (first_[v_] + j - 1) * stride[v_] + first_[u_] * across;
            const uint64_t* previous = counts_.data() + (j - 1) * width_;
            uint64_t* counts = counts_.data() + j * width_;
            uint64_t run = 0;
            for (size_t i = 1; i < width_; ++i, row += across) {
                unsigned in = 0;
                for (size_t l = 0; l < layers; ++l) in += above(row[l * along]);
                run += uint64_t(in == layers) | uint64_t(in == 0) << 32;
                counts[i] = previous[i] + run;
            }
        }
        return true;
    }

    // For the index box [lo, hi] of entry points: 1 when every sample of the cells it reaches
    // (clamped into the volume) is above iso, 0 when none is, -1 when some are, -2 when those
    // cells reach beyond the map (then it has no verdict).
    int box(const double lo[3], const double hi[3]) const {
        size_t first[3], last[3];
        for (int k = 0; k < 3; ++k) {
            cellSamples(lo[k], hi[k], dims_[size_t(k)], &first[k], &last[k]);
            if (first[k] < first_[k] || last[k] > last_[k]) return -2;
        }
        const size_t i0 = first[u_] - first_[u_], i1 = last[u_] - first_[u_] + 1;
        const size_t j0 = first[v_] - first_[v_], j1 = last[v_] - first_[v_] + 1;
        const uint64_t positions = (i1 - i0) * (j1 - j0);
        const uint64_t* t = counts_.data();
        const uint64_t both = t[j1 * width_ + i1] - t[j0 * width_ + i1] - t[j1 * width_ + i0] + t[j0 * width_ + i0];
        if ((both & 0xFFFFFFFFu) == positions) return 1;
        if (both >> 32 == positions) return 0;
        return -1;
    }

private:
    std::array<size_t, 3> dims_{};
    size_t first_[3] = {0, 0, 0}, last_[3] = {0, 0, 0};  // the samples mapped per axis
    int axis_ = 0, u_ = 1, v_ = 2;                       // the thin axis; the two across it
    size_t width_ = 0;                                   // the tables' row length: positions along u + 1
    // The summed-area tables (a zero row and column first) of the positions whose layers are all
    // above iso (the low 32 bits) and of those whose layers none is (the high 32 bits): both
    // counts stay below kMaxPositions, so one sum carries both.
    std::vector<uint64_t> counts_;
};

}  // namespace cutaway_caps
}  // namespace isoplane
