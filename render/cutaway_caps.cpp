// SPDX-License-Identifier: BSD-3-Clause
// The caps of a cut-away (render/cutaway.h): the cut faces drawn where they pass through material.
#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "render/composite.h"
#include "render/cutaway.h"
#include "render/cutaway_cap_material.h"
#include "render/cutaway_see_through.h"
#include "render/cutaway_tiles.h"

namespace isoplane {
using namespace cutaway_tiles;
using namespace cutaway_caps;

void shadeCaps(KeptRegion& region, const Lighting& lighting, const std::array<double, 3>& d) {
    region.cap_colors.clear();
    for (const IndexHalfSpace& h : region.cuts) {
        const std::array<double, 3> c = shade(lighting, h.normal, d);
        uint32_t e = 0;
        for (int k = 0; k < 3; ++k) e |= uint32_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0)) << (8 * k);
        region.cap_colors.push_back(e);
    }
}

namespace {

// The value of the trilinear interpolant of data at index point q (clamped into the volume).
template <class T>
double trilinearAt(const T* data, const std::array<size_t, 3>& dims, const double q[3]) {
    size_t i0[3];
    double f[3];
    for (int k = 0; k < 3; ++k) {
        const double top = double(dims[k] - 1);
        const double x = std::clamp(q[k], 0.0, top);
        // x lies in [0, top]: the signed conversions give the unsigned ones' values, in fewer
        // instructions.
        const size_t cell = dims[k] >= 2 ? std::min(size_t(int64_t(x)), dims[k] - 2) : 0;
        i0[k] = cell;
        f[k] = dims[k] >= 2 ? x - double(int64_t(cell)) : 0.0;
    }
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const size_t sx = dims[0] >= 2 ? 1 : 0, sy = dims[1] >= 2 ? X : 0, sz = dims[2] >= 2 ? XY : 0;
    const T* p = data + i0[0] + X * i0[1] + XY * i0[2];
    auto v = [&](size_t off) { return double(p[off]); };
    const double c00 = v(0) + f[0] * (v(sx) - v(0)), c10 = v(sy) + f[0] * (v(sy + sx) - v(sy));
    const double c01 = v(sz) + f[0] * (v(sz + sx) - v(sz)), c11 = v(sz + sy) + f[0] * (v(sz + sy + sx) - v(sz + sy));
    const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

// trilinearAt of a volume with at least two samples along every axis, its bounds converted once:
// the same operations on the same values, so the same bits.
template <class T>
class Interpolant {
public:
    Interpolant(const T* data, const std::array<size_t, 3>& dims)
        : data_(data), X_(dims[0]), XY_(dims[0] * dims[1]) {
        for (int k = 0; k < 3; ++k) top_[k] = double(dims[size_t(k)] - 1), last_cell_[k] = int64_t(dims[size_t(k)] - 2);
    }
    double at(const double q[3]) const {
        int64_t i0[3];
        double f[3];
        for (int k = 0; k < 3; ++k) {
            const double x = std::clamp(q[k], 0.0, top_[k]);
            i0[k] = std::min(int64_t(x), last_cell_[k]);
            f[k] = x - double(i0[k]);
        }
        const size_t X = X_, XY = XY_;
        const T* p = data_ + size_t(i0[0]) + X * size_t(i0[1]) + XY * size_t(i0[2]);
        auto v = [&](size_t off) { return double(p[off]); };
        const double c00 = v(0) + f[0] * (v(1) - v(0)), c10 = v(X) + f[0] * (v(X + 1) - v(X));
        const double c01 = v(XY) + f[0] * (v(XY + 1) - v(XY)), c11 = v(XY + X) + f[0] * (v(XY + X + 1) - v(XY + X));
        const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
        return c0 + f[2] * (c1 - c0);
    }

private:
    const T* data_;
    size_t X_, XY_;
    double top_[3];
    int64_t last_cell_[3];
};

// Pixel p's sub-samples of each cut's face composited, one colour after the other.
uint64_t coverPixel(const KeptRegion& region, const CapTarget& target, size_t p, int col, int row,
                    const uint32_t* masks, std::vector<PixelEvent>* events) {
    uint32_t had = 0;
    for (size_t k = 0; k < region.cuts.size(); ++k) {
        const uint32_t added = masks[k];
        if (!added) continue;
        const uint32_t now = had | added;
        target.coverage[p] = uint16_t(now);
        const uint32_t color = region.cap_colors[k];
        compositeCoverageShare(target.rgba + 4 * p, unpackColor(color), added, now == kCoverageFull);
        if (events) events->push_back({uint32_t(p), color, added});
        if (now == kCoverageFull && target.finished) target.finished[size_t(row) * target.finished_stride + size_t(col)] = 1;
        had = now;
    }
    return had != 0;
}

// 1 when every sample of the cells the index box [lo, hi] reaches (clamped into the volume) is
// above iso, 0 when none is, -1 when some are or the box holds more than kBoxSamples samples.
// The trilinear interpolant is a mean of its cell's samples, so the first two decide it
// everywhere in the box.
constexpr size_t kBoxSamples = 4096;
template <class T>
int boxMaterial(const T* data, const std::array<size_t, 3>& dims, double iso, const double lo[3], const double hi[3]) {
    size_t a[3], b[3], samples = 1;
    for (int k = 0; k < 3; ++k) {
        if (dims[k] < 2) return -1;
        cellSamples(lo[k], hi[k], dims[k], &a[k], &b[k]);
        samples *= b[k] - a[k] + 1;
    }
    if (samples > kBoxSamples) return -1;
    bool above = true, below = true;
    for (size_t z = a[2]; z <= b[2]; ++z)
        for (size_t y = a[1]; y <= b[1]; ++y) {
            const T* row = data + dims[0] * (y + dims[1] * z);
            if constexpr (std::is_integral<T>::value) {
                // The row's least and largest values: a loop the compiler vectorizes.
                T least = row[a[0]], most = least;
                for (size_t x = a[0] + 1; x <= b[0]; ++x) least = std::min(least, row[x]), most = std::max(most, row[x]);
                above &= double(least) > iso, below &= !(double(most) > iso);
            } else {
                // Sample by sample: a NaN sample is not above the level, as in the interpolant.
                for (size_t x = a[0]; x <= b[0]; ++x) {
                    const bool in = double(row[x]) > iso;
                    above &= in, below &= !in;
                }
            }
            if (!above && !below) return -1;
        }
    return above ? 1 : 0;
}

// The material tests of one band's caps: boxMaterial of the entry points of a face over a box,
// from the face's material map (cutaway_cap_material.h) where it has one, read at the face's
// first test, else from the samples.
template <class T>
class CapMaterial {
public:
    CapMaterial(const KeptRegion& region, const CapSamples& s, const Tile& band)
        : region_(region), s_(s), data_(static_cast<const T*>(s.data)), band_(band) {
        if (s.dims[0] >= 2 && s.dims[1] >= 2 && s.dims[2] >= 2) interpolant_.emplace(data_, s.dims);
    }

    const CapSamples& samples() const { return s_; }
    // The samples' trilinear interpolant at index point q (trilinearAt's bits).
    double interpolant(const double q[3]) const {
        return interpolant_ ? interpolant_->at(q) : trilinearAt(data_, s_.dims, q);
    }

    // Over the entry points of face i in tile t.
    int tile(size_t i, const Tile& t) {
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) t.range(region_.faces[i].entry[size_t(k)], &lo[k], &hi[k]);
        return box(i, lo, hi);
    }

    int box(size_t i, const double lo[3], const double hi[3]) {
        if (map_state_[i] == kUnplanned)
            map_state_[i] = maps_[i].plan(region_.faces[i].entry, band_, s_, data_, region_.box_lo, region_.box_hi)
                               ? kMapped
                               : kUnmapped;
        if (map_state_[i] == kMapped) {
            const int side = maps_[i].box(lo, hi);
            if (side != -2) return side;
        }
        return boxMaterial(data_, s_.dims, s_.iso, lo, hi);
    }

private:
    enum : uint8_t { kUnplanned, kMapped, kUnmapped };
    const KeptRegion& region_;
    const CapSamples& s_;
    const T* data_;
    Tile band_;  // the pixels of the band's tiles: what each map covers
    FaceMaterial<T> maps_[kMaxFaces];
    std::optional<Interpolant<T>> interpolant_;  // where every axis has two samples
    uint8_t map_state_[kMaxFaces] = {};
};

// The sub-samples in_face (not 0) of pixel (col, row) in face i whose entry point lies in
// material: decided by the cells the pixel's entry points reach where they are wholly in or out
// of material, else one interpolant per sub-sample.
template <class T>
uint32_t materialMask(const KeptRegion& region, CapMaterial<T>& material, size_t i, int col, int row,
                      uint32_t in_face) {
    const EntryFace& f = region.faces[i];
    const int side = material.tile(i, Tile{col, col, row, row});
    if (side >= 0) return side ? in_face : 0;
    const CapSamples& s = material.samples();
    uint32_t m = 0;
    for (int bit = 0; bit < 16; ++bit) {
        if (!(in_face >> bit & 1)) continue;
        const double x = col + (2 * (bit & 3) + 1) * 0.125, y = row + (2 * (bit >> 2) + 1) * 0.125;
        const double q[3] = {f.entry[0].at(x, y), f.entry[1].at(x, y), f.entry[2].at(x, y)};
        m |= uint32_t(material.interpolant(q) > s.iso) << bit;
    }
    return m;
}

// The cap masks of tile t (within the 8 x 8 tile root, masks[(row - root.r0) kTilePixels +
// col - root.c0][face]), given each face's side and material over t (material: 1 all in
// material, 0 none, -1 mixed): a face decided over t gives its mask to all of t; across a face's
// edge or a material boundary the quadrants are decided again, down to single pixels, which test
// their sub-samples as materialMask does. A pixel's side is left to faceMask, which tests the
// same bounds over it first, and its material to materialMask, for the sub-samples in the face.
template <class T>
void capTile(const KeptRegion& region, CapMaterial<T>& tests, const Tile& root, const Tile& t, const int* sides,
             const int* material, uint32_t (*masks)[kMaxFaces]) {
    const size_t faces = region.faces.size();
    bool decided = true;
    for (size_t i = 0; i < faces; ++i) decided &= sides[i] == 0 || material[i] == 0 || (sides[i] > 0 && material[i] > 0);
    if (decided || onePixel(t)) {
        for (int row = t.r0; row <= t.r1; ++row)
            for (int col = t.c0; col <= t.c1; ++col)
                for (size_t i = 0; i < faces; ++i) {
                    uint32_t m = 0;
                    if (sides[i] != 0 && material[i] != 0) {
                        const uint32_t in_face = sides[i] > 0 ? 0xFFFFu : faceMask(region.faces[i], col, row);
                        m = material[i] > 0 ? in_face : in_face ? materialMask(region, tests, i, col, row, in_face) : 0;
                    }
                    masks[(row - root.r0) * kTilePixels + (col - root.c0)][i] = m;
                }
        return;
    }
    forQuadrants(t, [&](const Tile& q) {
        int child_sides[kMaxFaces], child_material[kMaxFaces];
        const bool tile = !onePixel(q);
        for (size_t i = 0; i < faces; ++i) {
            child_sides[i] = sides[i] < 0 && tile ? tileFaceSide(region.faces[i], q) : sides[i];
            child_material[i] = child_sides[i] == 0 ? 0 : material[i] < 0 && tile ? tests.tile(i, q) : material[i];
        }
        capTile(region, tests, root, q, child_sides, child_material, masks);
    });
}

template <class T>
uint64_t drawCapsOf(const KeptRegion& region, const CapSamples& s, int row0, int row1, const CapTarget& target,
                    std::vector<PixelEvent>* events) {
    const Tile band{region.col0, region.col1, std::max(row0, region.row0), std::min(row1, region.row1 + 1) - 1};
    if (band.r0 > band.r1 || band.c0 > band.c1) return 0;
    CapMaterial<T> tests(region, s, band);
    uint64_t changed = 0;
    uint32_t masks[kMaxFaces];
    int material[kMaxFaces];
    uint32_t tile_masks[kTilePixels * kTilePixels][kMaxFaces];
    forTiles(region, row0, row1, [&](const Tile& t, const int* sides) {
        bool any_tile = false;
        for (size_t i = 0; i < region.faces.size(); ++i) {
            material[i] = sides[i] ? tests.tile(i, t) : 0;
            any_tile |= material[i] != 0;
        }
        if (!any_tile) return;
        capTile(region, tests, t, t, sides, material, tile_masks);
        // Row by row, as the pixels' events are listed.
        for (int row = t.r0; row <= t.r1; ++row)
            for (int col = t.c0; col <= t.c1; ++col) {
                const uint32_t* face_masks = tile_masks[(row - t.r0) * kTilePixels + (col - t.c0)];
                bool any = false;
                std::fill(masks, masks + region.cuts.size(), 0u);
                for (size_t i = 0; i < region.faces.size(); ++i) {
                    masks[region.faces[i].cut] = face_masks[i];
                    any |= face_masks[i] != 0;
                }
                if (any) changed += coverPixel(region, target, size_t(row) * size_t(target.width) + size_t(col), col,
                                               row, masks, events);
            }
    });
    return changed;
}

// A sub-sample's ray q(t) = q0 + t dir (index coordinates) and the interval [t0, t1] it keeps in
// the region; false when it keeps none.
struct ClippedRay {
    double q0[3], dir[3], t0 = -HUGE_VAL, t1 = HUGE_VAL;
    void at(double t, double q[3]) const {
        for (int k = 0; k < 3; ++k) q[k] = q0[k] + t * dir[k];
    }
};

bool clipRay(const KeptRegion& region, const Camera& cam, double x, double y, ClippedRay* r) {
    for (int k = 0; k < 3; ++k) {
        const double S = region.spacing[size_t(k)];
        r->q0[k] = ((cam.origin_u + x * cam.pixel_size) * cam.u[size_t(k)] +
                    (cam.origin_v + y * cam.pixel_size) * cam.v[size_t(k)]) / S;
        r->dir[k] = cam.d[size_t(k)] / S;
    }
    // m.q(t) <= d: the volume box's slabs and the cuts alike.
    auto keep = [&](const double m[3], double d) {
        double a = 0, value = -d;
        for (int k = 0; k < 3; ++k) a += m[k] * r->dir[k], value += m[k] * r->q0[k];
        if (a == 0) return value <= 0;
        const double t = -value / a;
        if (a < 0) r->t0 = std::max(r->t0, t);
        else r->t1 = std::min(r->t1, t);
        return true;
    };
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {
        double m[3] = {0, 0, 0};
        m[k] = -1;
        inside = keep(m, 0);
        m[k] = 1;
        inside = inside && keep(m, double(region.dims[size_t(k)] - 1));
    }
    for (size_t i = 0; i < region.cuts.size() && inside; ++i) inside = keep(region.cuts[i].m.data(), region.cuts[i].d);
    return inside && r->t0 <= r->t1;
}

// Whether the cell at lowest corner c (clamped into the volume) has all eight samples above
// iso (side true) or none above (side false): the interpolant then stays on that side in it.
template <class T>
bool cellOnSide(const T* data, const std::array<size_t, 3>& dims, double iso, const long c[3], bool side) {
    const size_t X = dims[0], XY = dims[0] * dims[1];
    const T* p = data + size_t(c[0]) + X * size_t(c[1]) + XY * size_t(c[2]);
    const size_t off[8] = {0, 1, X, X + 1, XY, XY + 1, XY + X, XY + X + 1};
    for (size_t o : off)
        if ((double(p[o]) > iso) != side) return false;
    return true;
}

// Whether the interpolant of data is in material at both ends of r's kept interval and changes
// sides of iso between them (true too when an end is not in material: the ray crosses a surface
// or starts outside material, and is no slit). Cell by cell along the ray (Amanatides and Woo's
// walk), a cell whose eight samples are all in material passed at once, a mixed one sampled at
// 1/16 of a cell along the ray.
template <class T>
bool crossesLevel(const T* data, const std::array<size_t, 3>& dims, double iso, const ClippedRay& r) {
    double q[3];
    r.at(r.t1, q);
    if (!(trilinearAt(data, dims, q) > iso)) return true;
    r.at(r.t0, q);
    if (!(trilinearAt(data, dims, q) > iso)) return true;
    double length = 0;
    for (double c : r.dir) length += c * c;
    const double step = 1.0 / (16.0 * std::sqrt(length));
    long cell[3], stride[3];
    double next[3], delta[3];
    for (int k = 0; k < 3; ++k) {
        const double top = double(dims[size_t(k)] - 2);
        cell[k] = long(std::clamp(r.dir[k] >= 0 ? std::floor(q[k]) : std::ceil(q[k]) - 1, 0.0, top));
        stride[k] = r.dir[k] > 0 ? 1 : -1;
        delta[k] = r.dir[k] != 0 ? std::fabs(1.0 / r.dir[k]) : HUGE_VAL;
        next[k] = r.dir[k] != 0 ? r.t0 + (double(cell[k]) + (r.dir[k] > 0 ? 1 : 0) - q[k]) / r.dir[k] : HUGE_VAL;
    }
    for (double t = r.t0; t < r.t1;) {
        const int a = next[0] <= next[1] && next[0] <= next[2] ? 0 : next[1] <= next[2] ? 1 : 2;
        const double exit = std::min(std::max(next[a], t), r.t1);
        if (!cellOnSide(data, dims, iso, cell, true))
            for (double s = t + step; s < exit; s += step) {
                r.at(s, q);
                if (!(trilinearAt(data, dims, q) > iso)) return true;
            }
        t = exit;
        next[a] += delta[a];
        const long moved = cell[a] + stride[a];
        if (moved < 0 || moved > long(dims[size_t(a)]) - 2) break;
        cell[a] = moved;
    }
    return false;
}

}  // namespace

uint32_t seeThroughSamples(const KeptRegion& region, const CapSamples& samples, const Camera& cam, int col, int row,
                           uint32_t candidates) {
    for (size_t k : samples.dims)
        if (k < 2) return 0;
    return visitScalar(samples.type, [&](auto tag) {
        using T = typename decltype(tag)::type;
        const T* data = static_cast<const T*>(samples.data);
        uint32_t open = 0;
        for (int bit = 0; bit < 16; ++bit) {
            if (!(candidates >> bit & 1)) continue;
            ClippedRay r;
            const double x = col + (2 * (bit & 3) + 1) * 0.125, y = row + (2 * (bit >> 2) + 1) * 0.125;
            if (!clipRay(region, cam, x, y, &r) || !crossesLevel(data, samples.dims, samples.iso, r))
                open |= 1u << bit;
        }
        return open;
    });
}

uint64_t drawCaps(const KeptRegion& region, const CapSamples& samples, int row0, int row1, const CapTarget& target,
                  std::vector<PixelEvent>* events) {
    if (!region.cap || region.cuts.empty() || row0 >= row1) return 0;
    return visitScalar(samples.type, [&](auto tag) {
        using T = typename decltype(tag)::type;
        return drawCapsOf<T>(region, samples, row0, row1, target, events);
    });
}

}  // namespace isoplane
