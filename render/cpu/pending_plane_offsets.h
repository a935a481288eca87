// SPDX-License-Identifier: BSD-3-Clause
// Plane offsets (render/coverage.h, planeOffset) gathered cell by cell and computed a vector of
// cells at a time: a cell's offset is a chain of three divisions, and cells taken together
// overlap theirs, which a cell followed by the work that uses its offset does not. Used by the
// coverage composite's blocks and boxes and by the surface-cell collection. Internal to the
// renderer.
#pragma once

#include "render/coverage.h"
#include "render/cpu/band_context.h"
#include "render/cpu/composite_coverage_offsets_avx2.h"
#include "render/mask_kernel.h"
#include "render/simd_plane_offsets.h"

namespace isoplane {

// The plane offsets of the cells added, computed eight at once where the AVX2 masks run
// (planeOffsets8Avx2, render/cpu/composite_coverage_offsets_avx2.h), else four at once
// (planeOffsets4), each written to where add() was told; finish() computes the last group,
// filled up with its first cell. The shapes and values must stay in place until then. Either
// way every offset is planeOffset's, bit for bit.
class PendingPlaneOffsets {
public:
    explicit PendingPlaneOffsets(bool eight) : lanes_(eight ? 8 : 4) {}
    [[gnu::always_inline]] void add(const FragmentShape& shape, const CellWork& w, float* rho) {
        shape_[n_] = &shape, value_[n_] = w.value, iso_[n_] = w.iso, out_[n_] = rho;
        if (++n_ == lanes_) flush();
    }
    void finish() {
        if (n_ == 0) return;
        for (int c = n_; c < lanes_; ++c) shape_[c] = shape_[0], value_[c] = value_[0], iso_[c] = iso_[0], out_[c] = out_[0];
        flush();
    }

private:
    [[gnu::always_inline]] void flush() {
        float rho[8];
#if ISOPLANE_MASKS_AVX2
        if (lanes_ == 8) {
            planeOffsets8Avx2(shape_, value_, iso_, rho);
            for (int c = 0; c < 8; ++c) *out_[c] = rho[c];
            n_ = 0;
            return;
        }
#endif
        planeOffsets4(shape_, value_, iso_, rho);
        for (int c = 0; c < 4; ++c) *out_[c] = rho[c];
        n_ = 0;
    }
    const FragmentShape* shape_[8];
    const float* value_[8];
    float iso_[8];
    float* out_[8];
    int n_ = 0;
    const int lanes_;
};

}  // namespace isoplane
