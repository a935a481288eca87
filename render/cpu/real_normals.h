// SPDX-License-Identifier: BSD-3-Clause
// A fragment's colour when it is not its entry's: the shading of the real samples' gradient
// (NormalSource Gradient: trilinear; Central: central differences) at the fragment, instead of the
// table's normal, or the real normal the kept cells hold. Used by both composite steps and by the
// surface-cell collection, which keeps the normal the bands would compute. Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "render/cell_samples.h"
#include "render/cpu/band_context.h"
#include "render/cpu/magnified_shading.h"
#include "render/cpu/magnified_shading_avx2.h"
#include "render/mask_kernel.h"

namespace isoplane {

// What fragment colours made eight at a time (render/cpu/fragment_colors_avx2.h) read, where they
// are RealNormals::fragmentColor's for front sides seen along the image's view: central
// differences of the volume's own 8-bit samples, whose normals are all finite, shaded by
// headlights only. data is nullptr where they are not.
struct CentralShading {
    const uint8_t* data = nullptr;
    std::array<size_t, 3> dims{};
    float inv_spacing[3] = {0, 0, 0};
    NormalShading* shading = nullptr;
};

template <class T>
class RealNormals {
public:
    // data: the traversed samples (Traversal::data).
    RealNormals(const Traversal& t, const T* data)
        : t_(t), data_(data), separate_(separateSamples(t.values_type)), values_(t.values), dims_(t.dims),
          shading_(t.normal_shading), source_(t.normals), kept_(t.surface_cells != nullptr),
          inv_spacing_{float(t.inv_spacing[0]), float(t.inv_spacing[1]), float(t.inv_spacing[2]), 0.0f},
          kept_samples_(t.values ? t.values : t.data),
          kept_values_(separateSamples(t.values ? t.values_type : t.type).values),
          kept_central_(separateSamples(t.values ? t.values_type : t.type).central),
          kept_neighbourhood_(separateSamples(t.values ? t.values_type : t.type).neighbourhood),
          finite_normals_(central_detail::kSmallInteger<T> && !t.values && !t.surface_cells &&
                          std::max({std::fabs(inv_spacing_[0]), std::fabs(inv_spacing_[1]),
                                    std::fabs(inv_spacing_[2])}) < 1e30f),
          wide_(ISOPLANE_MASKS_AVX2 && maskKernel() != MaskKernel::Baseline) {}

    // The fragment's packed colour: the entry's e (table normal) or the shading of the real
    // normal (realNormal; read from the surface-cell cache when it is used). shape, rho: the
    // fragment's plane in coverage mode, else nullptr.
    // along: a perspective box's view direction, else nullptr (the image's); back: the fragment
    // is its plane's back side (then the real normal is turned towards the eye).
    [[gnu::always_inline]] uint32_t fragmentColor(const CellWork& w, uint32_t e, const FragmentShape* shape, float rho,
                                                  const std::array<double, 3>* along = nullptr,
                                                  bool back = false) const {
        if (source_ == NormalSource::Table) return e;  // inline: the paper's pipeline stops here
        // Inline too: a kept normal's colour is one look-up, less than a call's own cost (a
        // perspective box shades it along the box's own direction: shadedColor).
        if (kept_ && !along && !back) return keptColor(w, e);
        return shadedColor(w, e, shape, rho, along, back);
    }

    // fragmentColor of a real normal.
    [[gnu::always_inline]] uint32_t shadedColor(const CellWork& w, uint32_t e, const FragmentShape* shape, float rho,
                                                const std::array<double, 3>* along, bool back) const {
        if (kept_) {
            if (!along && !back) return keptColor(w, e);
            if (w.shade[0] == 0 && w.shade[1] == 0 && w.shade[2] == 0) return e;
            // A back side (a perspective box, or a cut-away's exposed inside): the kept normal is
            // the front side's (realNormal reads the back side's plane as the same point).
            const float sign = back ? -1.0f : 1.0f;
            if (!along) return shading_->color(sign * w.shade[0], sign * w.shade[1], sign * w.shade[2]);
            return shading_->colorAlong(sign * w.shade[0], sign * w.shade[1], sign * w.shade[2], *along);
        }
        simd::f32x4 n;
        if (!realNormalVector(w, shape ? shape->normal : nullptr, rho, &n)) return e;
        if (back) n = simd::bitXor(n, simd::f32x4::splat(-0.0f));
        if (along) return shading_->colorAlong(n.lane<0>(), n.lane<1>(), n.lane<2>(), *along);
        return shading_->color(n);
    }

    // The outward normal in world orientation of the real samples' gradient at the fragment: the
    // point of the plane plane_normal.x = rho nearest the cell's centre with a plane, else the
    // centre. Where the gradient vanishes (a saddle's centre) or is not finite (infinite samples),
    // the table's normal; false when that is 0 too (then the entry's colour is used).
    [[gnu::always_inline]] bool realNormal(const CellWork& w, const float* plane_normal, float rho, float out[3]) const {
        simd::f32x4 n;
        if (!realNormalVector(w, plane_normal, rho, &n)) return false;
        out[0] = n.lane<0>(), out[1] = n.lane<1>(), out[2] = n.lane<2>();
        return true;
    }

    // realNormal's normal in lanes 0..2 of *out (lane 3 is not defined), kept in a register from
    // the gradient to the shading table. Inlined into shadedColor: as a call of its own it saved
    // registers and stored its normal.
    [[gnu::always_inline]] bool realNormalVector(const CellWork& w, const float* plane_normal, float rho,
                                                 simd::f32x4* out) const {
        using simd::f32x4;
        f32x4 centre = f32x4::splat(0.5f);
        if (plane_normal) {
            const float* n = plane_normal;
            const float off = rho - 0.5f * (n[0] + n[1] + n[2]);
            // std::clamp(0.5f + off n_k, 0, 1) in each lane: max(0, x) is 0 where x < 0 and x
            // otherwise (a NaN and -0 included), min(1, that) is 1 where it exceeds 1.
            const f32x4 x = f32x4::splat(0.5f) + f32x4::splat(off) * f32x4(n[0], n[1], n[2], 0.0f);
            centre = simd::min(f32x4::splat(1.0f), simd::max(f32x4::zero(), x));
        }
        // Outward (towards falling values) in world orientation: -g_k / S_k, the sign flipped
        // before the product as in (-g_k) * (1 / S_k).
        const f32x4 n = simd::bitXor(gradientAt(w, centre), f32x4::splat(-0.0f)) * f32x4::load(inv_spacing_);
        const bool zero = (simd::signMask(simd::notEqual(n, f32x4::zero())) & 7) == 0;
        if (zero || (!finite_normals_ && !std::isfinite((n.lane<0>() + n.lane<1>()) + n.lane<2>()))) {
            // (Rare: one more look-up.) U = N / S, as in the entry's geometry.
            const LookupResult found = t_.table->lookupFull(w.q);
            const float* u = found.plane.normal;
            const float nx = -u[0] * inv_spacing_[0], ny = -u[1] * inv_spacing_[1], nz = -u[2] * inv_spacing_[2];
            if (nx == 0 && ny == 0 && nz == 0) return false;
            *out = f32x4(nx, ny, nz, 0.0f);
            return true;
        }
        *out = n;
        return true;
    }

    // These normals' CentralShading (data nullptr where it does not apply).
    CentralShading centralShading() const {
        CentralShading s{nullptr, dims_, {inv_spacing_[0], inv_spacing_[1], inv_spacing_[2]}, shading_};
        if constexpr (std::is_same_v<T, uint8_t> && ISOPLANE_MASKS_AVX2)
            if (source_ == NormalSource::Central && !kept_ && !values_ && finite_normals_ && shading_->headlightOnly() &&
                dims_[0] * dims_[1] < (size_t(1) << 29))  // the rows' offsets in 32 bits
                s.data = data_;
        return s;
    }

    // The shading table when the fragments' colours are their kept normals' (keptColor) shaded by
    // headlights only, along the image's view: keptColors8 makes them; else nullptr.
    NormalShading* keptHeadlights() const {
        return kept_ && source_ != NormalSource::Table && shading_->headlightOnly() ? shading_ : nullptr;
    }

    // Whether shading a point of a fragment (pointColor) is possible: central normals.
    bool shadesPoints() const { return source_ == NormalSource::Central; }

    // The samples pointColors reads for cell w's points, into *s: once per fragment, however many
    // of its pixels are shaded. shadesPoints() must hold; with kept cells w must carry its position
    // (x, y, z), else its values.
    void shadingSamples(const CellWork& w, CellShadingSamples* s) const {
        central_detail::Neighbourhood around;
        if (kept_) {
            // The values the volume scan keeps, from the same samples: the same points.
            const size_t X = dims_[0], XY = dims_[0] * dims_[1];
            kept_values_(kept_samples_, w.x + X * w.y + XY * size_t(w.z), X, XY, t_.iso, s->v, &s->iso);
            s->interior = kept_neighbourhood_(kept_samples_, dims_, w.x, w.y, w.z, around);
        } else {
            std::copy(w.value, w.value + 8, s->v);
            s->iso = w.iso;
            s->interior = values_ ? separate_.neighbourhood(values_, dims_, w.x, w.y, w.z, around)
                                  : loadCentralNeighbourhood(data_, dims_, w.x, w.y, w.z, around);
        }
        if (s->interior) s->setNeighbourhood(around);
    }

    // Cell w's values and isovalue as shadingSamples reads them, into v and *iso, without the
    // neighbourhood. shadesPoints() must hold, as there.
    void cellValues(const CellWork& w, float v[8], float* iso) const {
        if (kept_) {
            const size_t X = dims_[0], XY = dims_[0] * dims_[1];
            kept_values_(kept_samples_, w.x + X * w.y + XY * size_t(w.z), X, XY, t_.iso, v, iso);
        } else {
            std::copy(w.value, w.value + 8, v);
            *iso = w.iso;
        }
    }

    // The packed colours of the central-difference normals of cell w (its samples s, from
    // shadingSamples) where the rays (direction e) meet its surface (surfacePoint), into color[i]
    // for ray i, shaded[i] = 1; shaded[i] = 0 where the gradient vanishes or is not finite (then the
    // fragment's own colour stands). along and back as in fragmentColor. rays must be padded.
    // where: the point of each ray that is shaded (magnified_shading.h's PixelPoint).
    // Returns how many rays were shaded (the fragment's colour is needed only when fewer). Four
    // rays at once (an interior cell's eight on AVX2), each the float operations of one alone: the colours do not depend on which
    // pixels a fragment shades together. Out of line: the fragments' one colour (realNormal) stays
    // inlined where it was.
    [[gnu::noinline]] int pointColors(const CellShadingSamples& s, const CellWork& w, const FragmentRays& rays,
                                       const float e[3], const std::array<double, 3>* along, bool back,
                                       uint32_t* color, uint8_t* shaded,
                                       PixelPoint where = PixelPoint::FirstCrossing) const {
        using simd::f32x4;
        int count = 0;
        const bool headlights = shading_->headlightOnly();
#if ISOPLANE_MASKS_AVX2
        // An interior cell's points and gradients eight rays at a time, the same bits.
        alignas(32) float wide[3][FragmentRays::kMost];
        const bool eight = wide_ && s.interior;
        if (eight) interiorGradients8(s, rays, e, where, wide);
#else
        const bool eight = false;
        const float (*const wide)[FragmentRays::kMost] = nullptr;
#endif
        for (int i = 0; i < rays.n; i += 4) {
            f32x4 p[3], g[3];
            alignas(16) float gl[3][4];
            if (eight) {
                for (int k = 0; k < 3; ++k) g[k] = f32x4::load(wide[k] + i);
            } else {
                const f32x4 x = f32x4::load(rays.x + i), y = f32x4::load(rays.y + i), z = f32x4::load(rays.z + i);
                if (where == PixelPoint::Plane) planePoints4(x, y, z, &p[0], &p[1], &p[2]);
                else surfacePoints4(s.v, s.iso, x, y, z, e, &p[0], &p[1], &p[2]);
                if (s.interior) centralGradients4(s, p, g);
                else borderGradients4(w, p, g);
            }
            if (!along && headlights) {
                count += shadeGradients4(g, back, std::min(4, rays.n - i), color + i, shaded + i);
                continue;
            }
            for (int k = 0; k < 3; ++k) g[k].store(gl[k]);
            for (int l = 0; l < 4 && i + l < rays.n; ++l) {
                shaded[i + l] = shadeGradient(gl[0][l], gl[1][l], gl[2][l], along, back, &color[i + l]);
                count += shaded[i + l];
            }
        }
        return count;
    }

private:
    // pointColors' gradients of a cell on the volume's border at the four points p, one point at
    // a time, from the kept samples or the volume's.
    void borderGradients4(const CellWork& w, const simd::f32x4 p[3], simd::f32x4 g[3]) const {
        alignas(16) float pl[3][4], gl[3][4];
        for (int k = 0; k < 3; ++k) p[k].store(pl[k]);
        for (int l = 0; l < 4; ++l) {
            const float at[3] = {pl[0][l], pl[1][l], pl[2][l]};
            float gp[3];
            if (kept_) kept_central_(kept_samples_, dims_, w.x, w.y, w.z, at, gp);
            else centralGradient(w, at, gp);
            for (int k = 0; k < 3; ++k) gl[k][l] = gp[k];
        }
        for (int k = 0; k < 3; ++k) g[k] = simd::f32x4::load(gl[k]);
    }
    // The packed colour of the index-space gradient g into *color, as pointColors shades it; false
    // where the gradient vanishes or is not finite.
    bool shadeGradient(float gx, float gy, float gz, const std::array<double, 3>* along, bool back,
                       uint32_t* color) const {
        float nx = -gx * inv_spacing_[0], ny = -gy * inv_spacing_[1], nz = -gz * inv_spacing_[2];
        if ((nx == 0 && ny == 0 && nz == 0) || !std::isfinite(nx + ny + nz)) return false;
        if (back) nx = -nx, ny = -ny, nz = -nz;
        *color = along ? shading_->colorAlong(nx, ny, nz, *along) : shading_->color(nx, ny, nz);
        return true;
    }

    // shadeGradient of four index-space gradients (lanes of g) seen along the image's view with
    // headlights only (NormalShading::headlightOnly), for lanes [0, lanes): the same colours into
    // color[l] and shaded[l], four at a time. Returns how many were shaded.
    [[gnu::always_inline]] int shadeGradients4(const simd::f32x4 g[3], bool back, int lanes, uint32_t* color,
                                               uint8_t* shaded) const {
        using simd::f32x4;
        const f32x4 sign = f32x4::splat(-0.0f), zero = f32x4::zero();
        f32x4 n[3];
        for (int k = 0; k < 3; ++k) n[k] = simd::bitXor(g[k], sign) * f32x4::splat(inv_spacing_[k]);
        // Not all zero, and finite: a finite sum times zero is a zero, an infinite or NaN one NaN.
        const int nonzero = simd::signMask(
            simd::bitOr(simd::bitOr(simd::notEqual(n[0], zero), simd::notEqual(n[1], zero)), simd::notEqual(n[2], zero)));
        const int infinite = simd::signMask(simd::notEqual(((n[0] + n[1]) + n[2]) * zero, zero));
        const int valid = nonzero & ~infinite & ((1 << lanes) - 1);
        if (back)
            for (int k = 0; k < 3; ++k) n[k] = simd::bitXor(n[k], sign);
        uint32_t out[4];
        shading_->headlightColors4(n[0], n[1], n[2], valid, out);
        for (int l = 0; l < lanes; ++l) {
            shaded[l] = uint8_t(valid >> l & 1);
            if (valid >> l & 1) color[l] = out[l];
        }
        return simd::popcount(uint32_t(valid));
    }

    // The colour of the normal the collection kept for cell w (surface_collection.h), e where it
    // kept none.
    [[gnu::always_inline]] uint32_t keptColor(const CellWork& w, uint32_t e) const {
        if (w.shade[0] == 0 && w.shade[1] == 0 && w.shade[2] == 0) return e;
        return shading_->color(w.shade[0], w.shade[1], w.shade[2]);
    }

    // The gradient of the real samples at the point p (lanes 0..2) of cell w, in lanes 0..2.
    [[gnu::always_inline]] simd::f32x4 gradientAt(const CellWork& w, simd::f32x4 p) const {
        if (source_ == NormalSource::Central && !values_)
            return centralDifferenceVector(data_, dims_, w.x, w.y, w.z, p);
        alignas(16) float at[4];
        p.store(at);
        float g[3];
        if (source_ == NormalSource::Central) centralGradient(w, at, g);
        else trilinearGradient(w.value, at, g);
        return simd::f32x4(g[0], g[1], g[2], 0.0f);
    }

    // Central differences of the real samples (the volume's, also beside a quantized copy).
    // Inlined: as a call per shaded fragment it passed its arguments and saved registers.
    [[gnu::always_inline]] void centralGradient(const CellWork& w, const float p[3], float g[3]) const {
        if (values_) separate_.central(values_, dims_, w.x, w.y, w.z, p, g);
        else centralDifferenceAt(data_, dims_, w.x, w.y, w.z, p, g);
    }

    const Traversal& t_;
    const T* const data_;
    const SeparateSamples separate_;
    // The traversal's fields read per fragment, in members: the composite steps' stores into
    // pixels may alias anything, and a field read through t_ would be reloaded after each.
    const void* const values_;
    const std::array<size_t, 3> dims_;
    NormalShading* const shading_;
    const NormalSource source_;
    const bool kept_;
    const float inv_spacing_[4];  // float(Traversal::inv_spacing), as the normal's scale; lane 3: 0
    // The real samples as the kept cells' points read them (the kept cells' loop is not typed by
    // the volume's sample type).
    const void* const kept_samples_;
    void (*const kept_values_)(const void*, size_t, size_t, size_t, double, float*, float*);
    void (*const kept_central_)(const void*, const std::array<size_t, 3>&, size_t, size_t, size_t, const float*,
                                float*);
    bool (*const kept_neighbourhood_)(const void*, const std::array<size_t, 3>&, size_t, size_t, size_t,
                                      central_detail::Neighbourhood&);
    // Whether every real normal is finite, so realNormal need not test it: samples of 8 or 16
    // bits (no separate real samples) give gradients below 2^16 in magnitude, times a scale
    // below 1e30.
    const bool finite_normals_;
    // pointColors' interior cells on the AVX2 kernels (render/cpu/magnified_shading_avx2.h): the
    // same bits; chosen with the masks' kernel (render/mask_kernel.h), once per band.
    const bool wide_;
};

}  // namespace isoplane
