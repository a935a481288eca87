// SPDX-License-Identifier: BSD-3-Clause
// The reference's pixel loop: k x k parallel rays per pixel on makeCamera's grid, rows handed to
// the workers of common/parallel.h one at a time, shading by shade() with the interpolant's own
// gradient or the interpolated central differences.
#include "render/reference/reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "common/parallel.h"
#include "render/minmax_blocks.h"
#include "render/reference/analytic_tracer.h"
#include "render/reference/central_gradient.h"
#include "render/reference/hit_shading.h"
#include "render/reference/scene_tracer.h"
#include "render/reference/trilinear_tracer.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

using Vec3 = std::array<double, 3>;

void checkReferenceInput(const Volume& volume, const ReferenceOptions& options) {
    if (options.surfaces.empty() && !std::isfinite(options.iso))
        throw Error("The reference renderer needs a finite isovalue or at least one surface layer.");
    if (!options.surfaces.empty() && !std::isnan(options.iso))
        throw Error("The reference renderer takes an isovalue or surface layers, not both.");
    for (const SurfaceLayer& l : options.surfaces) {
        if (!std::isfinite(l.iso)) throw Error("A surface layer's isovalue must be a finite number.");
        if (!(l.opacity > 0 && l.opacity <= 1)) throw Error("A surface layer's opacity must lie in (0, 1].");
        for (double c : l.color)
            if (!(c >= 0 && c <= 1)) throw Error("A surface layer's colour components must lie in 0..1.");
    }
    if (options.cut.cap && options.cut.empty()) throw Error("The reference renderer's cap needs a clip plane or a crop box.");
    if (options.rays < 1 || options.rays > kReferenceMaxRays) {
        throw Error("The reference renderer takes 1 to " + std::to_string(kReferenceMaxRays) +
                    " rays per pixel side, not " + std::to_string(options.rays) + ".");
    }
    for (int a = 0; a < 3; ++a) {
        if (volume.dims[a] < 2) throw Error("The volume '" + volume.source + "' has fewer than 2 samples on an axis.");
    }
    if (options.cut.has_crop) {
        static const char* const kAxis[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
            const double lo = options.cut.crop[size_t(a)][0], hi = options.cut.crop[size_t(a)][1];
            const double top = double(volume.dims[size_t(a)]) - 1;
            if (!(lo >= 0 && lo < hi && hi <= top))
                throw Error("The crop box's " + std::string(kAxis[a]) + " range " + json::number(lo, "%g") + ":" +
                            json::number(hi, "%g") + " does not lie in 0:" + json::number(top, "%g") + " of '" +
                            volume.source + "' with LO < HI.");
        }
    }
    const size_t n = volume.dims[0];
    if (options.surface != ReferenceSurface::Trilinear &&
        (volume.dims[1] != n || volume.dims[2] != n || volume.spacing[0] != 1 || volume.spacing[1] != 1 ||
         volume.spacing[2] != 1)) {
        throw Error("An analytic reference needs the built-in n^3 volume with spacing 1, not '" + volume.source + "'.");
    }
}

// One opaque surface seen orthographically, uncut: the single-surface tracers, whose images
// every earlier reference measurement used. Anything else goes to SceneTracer.
bool singleSurfaceScene(const ReferenceOptions& options) {
    return options.surfaces.empty() && options.cut.empty() && !options.view.perspective;
}

// The tracer of the surface options.surface names: one of the three is set.
struct SurfaceTracer {
    std::unique_ptr<MinMaxBlocks> blocks;
    std::unique_ptr<TrilinearTracer> trilinear;
    std::unique_ptr<SphereTracer> sphere;
    std::unique_ptr<MarschnerLobbTracer> ml;

    bool trace(const Vec3& o, const Vec3& dir, double t0, double t1, SurfaceHit* hit, TraceCounters* counters) const {
        return trilinear ? trilinear->trace(o, dir, t0, t1, hit, counters)
               : sphere  ? sphere->trace(o, dir, t0, t1, hit)
                         : ml->trace(o, dir, t0, t1, hit);
    }
};

SurfaceTracer makeSurfaceTracer(const Volume& volume, const ReferenceOptions& options) {
    SurfaceTracer s;
    if (options.surface == ReferenceSurface::Trilinear) {
        s.blocks = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume));
        s.trilinear = std::make_unique<TrilinearTracer>(volume, *s.blocks, volume.storedValue(options.iso),
                                                      options.front_only);
        return s;
    }
    const size_t n = volume.dims[0];
    if (options.surface == ReferenceSurface::AnalyticSphere) {
        s.sphere = std::make_unique<SphereTracer>(n, options.iso, options.front_only);
    } else {
        s.ml = std::make_unique<MarschnerLobbTracer>(n, options.iso, options.front_only);
    }
    return s;
}

// The k x k rays of each pixel, traced and shaded, for the workers of runTasks.
class PixelTracer {
public:
    PixelTracer(const Volume& volume, const ReferenceOptions& options, const Camera& cam, const SurfaceTracer& tracer)
        : volume_(volume), options_(options), cam_(cam), tracer_(tracer),
          central_(tracer.trilinear && options.normals == ReferenceNormals::CentralDifference),
          dir_{cam.d[0] / volume.spacing[0], cam.d[1] / volume.spacing[1], cam.d[2] / volume.spacing[2]} {}

    void traceRow(int y, Image& image, ThreadTally* tally) const {
        const int k = options_.rays;
        for (int x = 0; x < cam_.width; ++x) {
            double rgb[3] = {0, 0, 0};
            int hits = 0;
            for (int sy = 0; sy < k; ++sy)
                for (int sx = 0; sx < k; ++sx) hits += traceRay(x, y, sx, sy, rgb, tally);
            float* p = image.pixel(x, y);
            const double inv = 1.0 / (double(k) * k);
            for (int c = 0; c < 3; ++c) p[c] = float(rgb[c] * inv);
            p[3] = float(hits * inv);
            tally->hits += uint64_t(hits);
        }
    }

private:
    // Ray (sx, sy) of pixel (x, y): adds its shade to rgb and returns 1 when it hits the surface.
    int traceRay(int x, int y, int sx, int sy, double rgb[3], ThreadTally* tally) const {
        const int k = options_.rays;
        const Camera& cam = cam_;
        const double pu = cam.origin_u + (x + (sx + 0.5) / k) * cam.pixel_size;
        const double pv = cam.origin_v + (y + (sy + 0.5) / k) * cam.pixel_size;
        Vec3 o;
        for (int a = 0; a < 3; ++a) o[a] = (pu * cam.u[a] + pv * cam.v[a]) / volume_.spacing[a];
        ++tally->rays;
        double t0, t1;
        if (!clipToVolumeBox(volume_.dims, o, dir_, &t0, &t1)) return 0;
        SurfaceHit hit;
        if (!tracer_.trace(o, dir_, t0, t1, &hit, &tally->counters)) return 0;
        Vec3 n;
        if (!outwardNormal(volume_.spacing, hit.gradient, &n)) n = {-cam.d[0], -cam.d[1], -cam.d[2]};  // face the eye
        // The side comes from the cell's own interpolant even with central normals: it is the one
        // whose sign change the ray crossed, whereas the smoothed normal may tilt past the
        // silhouette.
        const bool back = n[0] * cam.d[0] + n[1] * cam.d[1] + n[2] * cam.d[2] > 0;
        if (central_) {
            Vec3 smooth;
            if (outwardNormal(volume_.spacing, centralDifferenceGradient(volume_, hit.cell, hit.local), &smooth))
                n = smooth;
        }
        if (back) {
            for (double& c : n) c = -c;
            ++tally->back_hits;
        }
        const std::array<double, 3> s = shade(options_.lighting, n, cam.d);
        for (int c = 0; c < 3; ++c) rgb[c] += s[c];
        return 1;
    }

    const Volume& volume_;
    const ReferenceOptions& options_;
    const Camera& cam_;
    const SurfaceTracer& tracer_;
    const bool central_;
    const Vec3 dir_;
};

ReferenceStats tallyStats(int width, int height, int k, const std::vector<ThreadTally>& tallies) {
    ReferenceStats stats;
    stats.width = width;
    stats.height = height;
    stats.rays_per_pixel = k * k;
    stats.threads = int(tallies.size());
    for (const ThreadTally& t : tallies) {
        stats.rays += t.rays;
        stats.hits += t.hits;
        stats.back_hits += t.back_hits;
        stats.blocks_visited += t.counters.blocks_visited;
        stats.cells_solved += t.counters.cells_solved;
    }
    return stats;
}

// Rows handed to the workers one at a time; Pixels has traceRow(y, image, tally).
template <class Pixels>
Image traceRows(const Pixels& pixels, int width, int height, const ReferenceOptions& options,
                std::vector<ThreadTally>* tallies) {
    Image image(width, height);
    const int threads = options.threads > 0 ? options.threads : defaultThreadCount();
    tallies->assign(size_t(taskWorkers(size_t(height), threads)), ThreadTally());
    std::atomic<uint64_t> rows_done{0};
    runTasks(size_t(height), threads, [&](size_t row, int worker) {
        pixels.traceRow(int(row), image, &(*tallies)[size_t(worker)]);
        if (options.progress) options.progress(++rows_done, uint64_t(height));
    });
    return image;
}

}  // namespace

Image renderReference(const Volume& volume, const ReferenceOptions& options, ReferenceStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    checkReferenceInput(volume, options);
    std::vector<ThreadTally> tallies;
    Image image;
    if (singleSurfaceScene(options)) {
        const Camera cam = makeCamera(options.view, volume.dims, volume.spacing);
        const SurfaceTracer tracer = makeSurfaceTracer(volume, options);
        const PixelTracer pixels(volume, options, cam, tracer);
        image = traceRows(pixels, cam.width, cam.height, options, &tallies);
    } else {
        const SceneTracer scene(volume, options);
        image = traceRows(scene, scene.width(), scene.height(), options, &tallies);
    }
    if (stats) {
        *stats = tallyStats(image.width, image.height, options.rays, tallies);
        stats->render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return image;
}

std::string referenceStatsJson(const ReferenceStats& s, json::Object before) {
    before.add("width", s.width)
        .add("height", s.height)
        .add("rays_per_pixel", s.rays_per_pixel)
        .add("threads", s.threads)
        .add("rays", (unsigned long long)s.rays)
        .add("hits", (unsigned long long)s.hits)
        .add("back_hits", (unsigned long long)s.back_hits)
        .add("blocks_visited", (unsigned long long)s.blocks_visited)
        .add("cells_solved", (unsigned long long)s.cells_solved)
        .add("render_s", s.render_s, "%.6f");
    return before.text();
}

}  // namespace isoplane
