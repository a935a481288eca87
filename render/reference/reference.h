// SPDX-License-Identifier: BSD-3-Clause
// The ground-truth renderer: a ray cast of the trilinear isosurface of the original,
// unquantized samples (or of the exact surface of a built-in volume), on the pixel grid, camera
// and lighting that isorender uses (render/camera/camera.h, render/shading.h). docs/design/reference.md describes
// what it computes.
//
// Each pixel is sampled by k x k rays at the centres of a regular k x k grid of sub-pixels, parallel
// to the view direction. A ray's colour is shade() at its first intersection with the surface, with
// the normal -grad f / |grad f| (f the interpolant: the outward normal of a bright object, facing a
// viewer who enters the object); a surface seen from its inside (the ray leaves the material first)
// is lit two-sided, with the normal flipped to face the viewer, and counted in back_hits. The
// pixel's alpha is the fraction of its rays that hit, its colour the sum of their shades over k^2,
// so it is premultiplied, and alpha is comparable with isorender's coverage.
//
// A scene with layers (surfaces), a cut-away (cut) or a perspective view (view.perspective) is
// drawn as render/scene_options.h and camera.h's ViewSpec define them: each ray from the eye (or
// parallel to d) is clipped to the kept region, every crossing of every layer's level along it is
// shaded as above in its layer's colour and composited front to back with 'over' (a ray stops at
// alpha 1), and with cut.cap the entry face through material is shaded with its outward normal;
// the pixel is the mean of its rays' premultiplied RGBA (render/reference/scene_tracer.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "common/json.h"
#include "formats/volume/volume.h"
#include "formats/image/image.h"
#include "render/shading.h"
#include "render/camera/camera.h"
#include "render/scene_options.h"

namespace isoplane {

enum class ReferenceSurface : uint8_t {
    Trilinear = 0,              // the trilinear interpolant of the volume's samples
    AnalyticSphere = 1,         // the exact sphere of makeSphereVolume(n)
    AnalyticMarschnerLobb = 2,  // the exact level set of makeMarschnerLobbVolume(n)
};

// Where the shading normal of a trilinear hit comes from; the side of the surface (front or
// back hit) is the cell's own interpolant's in both.
enum class ReferenceNormals : uint8_t {
    Trilinear = 0,          // the cell's own trilinear gradient at the hit: the per-cell model
                            // isoplane's planes approximate
    CentralDifference = 1,  // central differences at the cell's 8 corners, trilinearly interpolated
                            // at the hit (render/reference/central_gradient.h): VTK's and volume
                            // renderers' smooth normals
};

constexpr int kReferenceMaxRays = 64;  // k at most 64 (4096 rays per pixel)

struct ReferenceOptions {
    double iso = NAN;  // in physical units (Volume::value_scale/value_offset applied); NaN with surfaces
    std::vector<SurfaceLayer> surfaces;  // as RenderOptions::surfaces
    Cutaway cut;                        // as RenderOptions::cut
    ViewSpec view;
    Lighting lighting;
    int rays = 4;      // k: k x k rays per pixel
    int threads = 0;   // 0: every core
    ReferenceSurface surface = ReferenceSurface::Trilinear;
    // Only surfaces the ray crosses into the material (values rising through iso) count: the
    // faces isorender keeps after its back-face culling. Off by default: the reference shows the
    // first surface, from whichever side.
    bool front_only = false;
    // For ReferenceSurface::Trilinear only: the analytic surfaces always use their exact normals.
    ReferenceNormals normals = ReferenceNormals::Trilinear;
    // When set, called from the workers after each image row with the rows done and the total
    // (for a progress line: a large image takes minutes).
    std::function<void(uint64_t rows_done, uint64_t rows)> progress;
};

struct ReferenceStats {
    int width = 0, height = 0, rays_per_pixel = 0, threads = 0;
    uint64_t rays = 0, hits = 0, back_hits = 0;
    uint64_t blocks_visited = 0, cells_solved = 0;
    double render_s = 0;  // from the volume in memory to the finished image
};

// For the analytic surfaces the volume must be the matching built-in (n^3, spacing 1); it supplies
// the camera's box. Throws isoplane::Error for a missing iso (or an iso with surfaces), a layer
// outside its ranges, k outside 1..64, a volume with fewer than 2 samples on an axis, an analytic
// surface on a volume that does not match it, a crop box outside the volume, a cap with nothing
// cut, or a perspective view with eye == look_at, a field of view outside (0, 170) degrees or a
// near plane that is not positive.
Image renderReference(const Volume& volume, const ReferenceOptions& options, ReferenceStats* stats = nullptr);

// One line of compact JSON: the members of `before` (the caller's), then the figures.
std::string referenceStatsJson(const ReferenceStats& stats, json::Object before = json::Object(json::Spacing::Compact));

}  // namespace isoplane
