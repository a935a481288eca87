// SPDX-License-Identifier: BSD-3-Clause
// Front-to-back 'over' along each ray (Porter and Duff, "Compositing digital images", SIGGRAPH
// 1984), premultiplied: C += (1 - A) a c, A += (1 - A) a, the ray ending once A reaches 1.
#include "render/reference/scene_tracer.h"

#include <algorithm>

#include "render/reference/central_gradient.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;

std::vector<double> layerLevels(const std::vector<SurfaceLayer>& layers) {
    std::vector<double> levels;
    for (const SurfaceLayer& l : layers) levels.push_back(l.iso);
    return levels;
}

}  // namespace

std::vector<SurfaceLayer> referenceLayers(const ReferenceOptions& options) {
    if (!options.surfaces.empty()) return options.surfaces;
    SurfaceLayer only;
    only.iso = options.iso;
    only.opacity = 1;
    only.color = options.lighting.surface;
    return {only};
}

SceneTracer::SceneTracer(const Volume& volume, const ReferenceOptions& options)
    : volume_(volume), options_(options), layers_(referenceLayers(options)),
      rays_(options.view, volume.dims, volume.spacing, options.cut),
      tracer_(volume, options.surface, layerLevels(layers_), options.front_only),
      central_(options.surface == ReferenceSurface::Trilinear && options.normals == ReferenceNormals::CentralDifference) {
    for (const SurfaceLayer& l : layers_) {
        Lighting lit = options.lighting;
        lit.surface = l.color;
        lightings_.push_back(lit);
        cap_order_.push_back(int(lightings_.size()) - 1);
    }
    std::stable_sort(cap_order_.begin(), cap_order_.end(),
                     [this](int a, int b) { return layers_[size_t(a)].iso < layers_[size_t(b)].iso; });
}

void SceneTracer::traceRow(int y, Image& image, ThreadTally* tally) const {
    const int k = options_.rays;
    for (int x = 0; x < width(); ++x) {
        double sum[4] = {0, 0, 0, 0};
        for (int sy = 0; sy < k; ++sy)
            for (int sx = 0; sx < k; ++sx) {
                double rgba[4] = {0, 0, 0, 0};
                traceRay(x + (sx + 0.5) / k, y + (sy + 0.5) / k, rgba, tally);
                for (int c = 0; c < 4; ++c) sum[c] += rgba[c];
                if (rgba[3] > 0) ++tally->hits;
            }
        float* p = image.pixel(x, y);
        const double inv = 1.0 / (double(k) * k);
        for (int c = 0; c < 4; ++c) p[c] = float(sum[c] * inv);
    }
}

void SceneTracer::traceRay(double x, double y, double rgba[4], ThreadTally* tally) const {
    ++tally->rays;
    SceneRay ray;
    if (!rays_.ray(x, y, &ray)) return;
    const auto over = [rgba](const Vec3& shade, double opacity) {
        const double w = (1 - rgba[3]) * opacity;
        for (int c = 0; c < 3; ++c) rgba[c] += w * shade[size_t(c)];
        rgba[3] += w;
    };
    if (options_.cut.cap && ray.entry_cut >= 0) {
        Vec3 q;
        for (int a = 0; a < 3; ++a) q[size_t(a)] = ray.origin[size_t(a)] + ray.t0 * ray.dir[size_t(a)];
        const Vec3& n = rays_.cutNormal(ray.entry_cut);
        for (int layer : cap_order_) {
            if (rgba[3] >= 1) return;
            if (tracer_.inMaterial(q, layer))
                over(shade(lightings_[size_t(layer)], n, ray.view), layers_[size_t(layer)].opacity);
        }
    }
    if (rgba[3] >= 1) return;
    tracer_.trace(ray.origin, ray.dir, ray.t0, ray.t1, [&](const LayerCrossing& cross) {
        over(shadeCrossing(cross, ray.view, tally), layers_[size_t(cross.layer)].opacity);
        return rgba[3] < 1;
    }, &tally->counters);
}

Vec3 SceneTracer::shadeCrossing(const LayerCrossing& x, const Vec3& view, ThreadTally* tally) const {
    Vec3 n;
    if (!outwardNormal(volume_.spacing, x.hit.gradient, &n)) n = {-view[0], -view[1], -view[2]};  // face the eye
    // The side is the cell's own interpolant's, as for a single surface (reference_render.cpp).
    const bool back = n[0] * view[0] + n[1] * view[1] + n[2] * view[2] > 0;
    if (central_) {
        Vec3 smooth;
        if (outwardNormal(volume_.spacing, centralDifferenceGradient(volume_, x.hit.cell, x.hit.local), &smooth))
            n = smooth;
    }
    if (back) {
        for (double& c : n) c = -c;
        ++tally->back_hits;
    }
    return shade(lightings_[size_t(x.layer)], n, view);
}

}  // namespace isoplane
