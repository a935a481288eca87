// SPDX-License-Identifier: BSD-3-Clause
// A fragment's colour when it is not its entry's: the shading of the real samples' gradient
// (NormalSource Gradient: trilinear; Central: central differences) at the fragment, instead of the
// table's normal, or the real normal the kept cells hold. Used by both composite steps and by the
// surface-cell collection, which keeps the normal the bands would compute. Internal to the renderer.
#pragma once

#include <algorithm>
#include <cmath>

#include "render/cell_samples.h"
#include "render/cpu/band_context.h"

namespace isoplane {

template <class T>
class RealNormals {
public:
    // data: the traversed samples (Traversal::data).
    RealNormals(const Traversal& t, const T* data) : t_(t), data_(data), separate_(separateSamples(t.values_type)) {}

    // The fragment's packed colour: the entry's e (table normal) or the shading of the real
    // normal (realNormal; read from the surface-cell cache when it is used). shape, rho: the
    // fragment's plane in coverage mode, else nullptr.
    // along: a perspective box's view direction, else nullptr (the image's); back: the fragment
    // is its plane's back side (then the real normal is turned towards the eye).
    uint32_t fragmentColor(const CellWork& w, uint32_t e, const FragmentShape* shape, float rho,
                           const std::array<double, 3>* along = nullptr, bool back = false) const {
        if (t_.normals == NormalSource::Table) return e;
        if (t_.surface_cells) {
            if (w.shade[0] == 0 && w.shade[1] == 0 && w.shade[2] == 0) return e;
            return t_.normal_shading->color(w.shade[0], w.shade[1], w.shade[2]);
        }
        float n[3];
        if (!realNormal(w, shape ? shape->normal : nullptr, rho, n)) return e;
        if (back) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];
        if (along) return t_.normal_shading->colorAlong(n[0], n[1], n[2], *along);
        return t_.normal_shading->color(n[0], n[1], n[2]);
    }

    // The outward normal in world orientation of the real samples' gradient at the fragment: the
    // point of the plane plane_normal.x = rho nearest the cell's centre with a plane, else the
    // centre. Where the gradient vanishes (a saddle's centre) or is not finite (infinite samples),
    // the table's normal; false when that is 0 too (then the entry's colour is used).
    bool realNormal(const CellWork& w, const float* plane_normal, float rho, float out[3]) const {
        float centre[3] = {0.5f, 0.5f, 0.5f}, g[3];
        if (plane_normal) {
            const float* n = plane_normal;
            const float off = rho - 0.5f * (n[0] + n[1] + n[2]);
            for (int k = 0; k < 3; ++k) centre[k] = std::clamp(0.5f + off * n[k], 0.0f, 1.0f);
        }
        if (t_.normals == NormalSource::Central) centralGradient(w, centre, g);
        else trilinearGradient(w.value, centre, g);
        // Outward (towards falling values) in world orientation.
        float nx = -g[0] * float(t_.inv_spacing[0]), ny = -g[1] * float(t_.inv_spacing[1]),
              nz = -g[2] * float(t_.inv_spacing[2]);
        if ((nx == 0 && ny == 0 && nz == 0) || !std::isfinite(nx + ny + nz)) {
            // (Rare: one more look-up.) U = N / S, as in the entry's geometry.
            const LookupResult found = t_.table->lookupFull(w.q);
            const float* n = found.plane.normal;
            nx = -n[0] * float(t_.inv_spacing[0]), ny = -n[1] * float(t_.inv_spacing[1]), nz = -n[2] * float(t_.inv_spacing[2]);
            if (nx == 0 && ny == 0 && nz == 0) return false;
        }
        out[0] = nx, out[1] = ny, out[2] = nz;
        return true;
    }

private:
    // Central differences of the real samples (the volume's, also beside a quantized copy).
    void centralGradient(const CellWork& w, const float p[3], float g[3]) const {
        if (t_.values) separate_.central(t_.values, t_.dims, w.x, w.y, w.z, p, g);
        else centralDifferenceAt(data_, t_.dims, w.x, w.y, w.z, p, g);
    }

    const Traversal& t_;
    const T* const data_;
    const SeparateSamples separate_;
};

}  // namespace isoplane
