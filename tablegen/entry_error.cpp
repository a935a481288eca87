// SPDX-License-Identifier: BSD-3-Clause
// Per-entry error against the trilinear isosurface (derivation in tablegen/entry_error.h).
#include "tablegen/entry_error.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "common/parallel.h"
#include "formats/table/table_writer.h"
#include "tablegen/enumerate.h"
#include "tablegen/plane_clip.h"
#include "tablegen/plane_fit.h"

namespace isoplane {
namespace {

// Kuhn's six tetrahedra of a cube: vertices 0, a, a|b, 7 for every order (a, b, c) of the axis
// bits (4 = x, 2 = y, 1 = z). They share the diagonal 0-7, so neighbouring sub-cells agree on
// their common faces.
constexpr int kAxisBits[6][3] = {{4, 2, 1}, {4, 1, 2}, {2, 4, 1}, {2, 1, 4}, {1, 4, 2}, {1, 2, 4}};

int axisOf(int bit) { return bit == 4 ? 0 : bit == 2 ? 1 : 2; }

class SurfaceWalker {
public:
    SurfaceWalker(const double v[8], double level, int s, bool want_moments, TrilinearSurface* out)
        : level_(level), inv_s_(1.0 / s), want_moments_(want_moments), out_(out) {
        std::copy(v, v + 8, v_);
    }

    void walk(int s) {
        double f[8];
        for (int c = 0; c < 8; ++c) f[c] = v_[c];
        box(0, s, 0, s, 0, s, f);
    }

private:
    double value(int i, int j, int k) const {
        const double x = i * inv_s_, y = j * inv_s_, z = k * inv_s_;
        const double c00 = v_[0] + z * (v_[1] - v_[0]), c01 = v_[2] + z * (v_[3] - v_[2]);
        const double c10 = v_[4] + z * (v_[5] - v_[4]), c11 = v_[6] + z * (v_[7] - v_[6]);
        const double c0 = c00 + y * (c01 - c00), c1 = c10 + y * (c11 - c10);
        return c0 + x * (c1 - c0);
    }

    // f: t at the 8 corners of [x0,x1]x[y0,y1]x[z0,z1] (grid units), corner c = 4x+2y+z.
    void box(int x0, int x1, int y0, int y1, int z0, int z1, const double f[8]) {
        int above = 0;
        for (int c = 0; c < 8; ++c) above += f[c] > level_;
        if (above == 0 || above == 8) return;  // the corners bound t on the box (trilinear)
        if (x1 - x0 == 1 && y1 - y0 == 1 && z1 - z0 == 1) {
            leaf(x0, y0, z0, f);
            return;
        }
        const int xs[3] = {x0, x1 - x0 > 1 ? (x0 + x1) / 2 : x1, x1};
        const int ys[3] = {y0, y1 - y0 > 1 ? (y0 + y1) / 2 : y1, y1};
        const int zs[3] = {z0, z1 - z0 > 1 ? (z0 + z1) / 2 : z1, z1};
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c) {
                    if (xs[a] == xs[a + 1] || ys[b] == ys[b + 1] || zs[c] == zs[c + 1]) continue;
                    double g[8];
                    for (int k = 0; k < 8; ++k)
                        g[k] = value(xs[a + (k >> 2 & 1)], ys[b + (k >> 1 & 1)], zs[c + (k & 1)]);
                    box(xs[a], xs[a + 1], ys[b], ys[b + 1], zs[c], zs[c + 1], g);
                }
    }

    void leaf(int x0, int y0, int z0, const double f[8]) {
        Vec3 p[8];
        for (int c = 0; c < 8; ++c)
            p[c] = {{(x0 + (c >> 2 & 1)) * inv_s_, (y0 + (c >> 1 & 1)) * inv_s_, (z0 + (c & 1)) * inv_s_}};
        for (const auto& order : kAxisBits) {
            const int ids[4] = {0, order[0], order[0] | order[1], 7};
            // The tetrahedron's linear interpolant has gradient components along the path's
            // three axis steps; only its direction is needed, to orient the pieces.
            Vec3 g{{0, 0, 0}};
            for (int e = 0; e < 3; ++e) g[axisOf(order[e])] = f[ids[e + 1]] - f[ids[e]];
            tetrahedron(ids, p, f, g);
        }
    }

    Vec3 crossing(const Vec3& a, double fa, const Vec3& b, double fb) const {
        const double t = (level_ - fa) / (fb - fa);
        return {{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])}};
    }

    void tetrahedron(const int ids[4], const Vec3 p[8], const double f[8], const Vec3& g) {
        int up[4], down[4], nu = 0, nd = 0;
        for (int k = 0; k < 4; ++k) (f[ids[k]] > level_ ? up[nu++] : down[nd++]) = ids[k];
        if (nu == 0 || nd == 0) return;
        if (nu == 1 || nd == 1) {
            const int lone = nu == 1 ? up[0] : down[0];
            const int* rest = nu == 1 ? down : up;
            triangle(crossing(p[lone], f[lone], p[rest[0]], f[rest[0]]),
                     crossing(p[lone], f[lone], p[rest[1]], f[rest[1]]),
                     crossing(p[lone], f[lone], p[rest[2]], f[rest[2]]), g);
            return;
        }
        // Two above, two below: the four crossed edges form the cycle a0b0, a0b1, a1b1, a1b0.
        const Vec3 q0 = crossing(p[up[0]], f[up[0]], p[down[0]], f[down[0]]);
        const Vec3 q1 = crossing(p[up[0]], f[up[0]], p[down[1]], f[down[1]]);
        const Vec3 q2 = crossing(p[up[1]], f[up[1]], p[down[1]], f[down[1]]);
        const Vec3 q3 = crossing(p[up[1]], f[up[1]], p[down[0]], f[down[0]]);
        triangle(q0, q1, q2, g);
        triangle(q0, q2, q3, g);
    }

    void triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& g) {
        const Vec3 u{{b[0] - a[0], b[1] - a[1], b[2] - a[2]}}, w{{c[0] - a[0], c[1] - a[1], c[2] - a[2]}};
        Vec3 x{{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]}};
        const double sign = x[0] * g[0] + x[1] * g[1] + x[2] * g[2] < 0 ? -0.5 : 0.5;
        for (int k = 0; k < 3; ++k) out_->vector_area[k] += sign * x[k];
        const double area = 0.5 * std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        out_->area += area;
        ++out_->triangles;
        if (want_moments_) out_->moments.addTriangle(a, b, c, area);
    }

    double v_[8];
    double level_, inv_s_;
    bool want_moments_;
    TrilinearSurface* out_;
};

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

double angleBetween(const Vec3& a, const Vec3& b) {
    const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (norm(a) * norm(b));
    return std::acos(std::max(-1.0, std::min(1.0, c)));
}

// Runs body(i) for i in [0, n) in chunks of 256 that the workers take as they finish: the cost
// per entry varies a lot (empty entries are free), so fixed chunks would idle.
template <class Body>
void dynamicParallelFor(uint64_t n, int threads, Body body) {
    constexpr uint64_t kChunk = 256;
    runTasks(size_t((n + kChunk - 1) / kChunk), threads, [&](size_t chunk) {
        const uint64_t begin = uint64_t(chunk) * kChunk;
        for (uint64_t i = begin; i < std::min(n, begin + kChunk); ++i) body(i);
    });
}

}  // namespace

TrilinearSurface trilinearSurface(const double v[8], double level, int subdivision, bool want_moments) {
    if (subdivision < 1) throw Error("the subdivision must be at least 1, not " + std::to_string(subdivision));
    TrilinearSurface out;
    SurfaceWalker(v, level, subdivision, want_moments, &out).walk(subdivision);
    return out;
}

void entryErrorRow(const uint8_t v[8], double level, const Isoplane& plane, uint8_t flags, int subdivision,
                   bool fit_plane, float row[kEntryErrorColumns]) {
    std::fill(row, row + kEntryErrorColumns, 0.0f);
    row[kColSubdivision] = float(subdivision);
    row[kColNonlinearity] = float(fitPlane(v, 0xFF).residual);
    if (flags & kFlagEmpty) return;  // neither surface exists: every error is 0
    double values[8];
    for (int i = 0; i < 8; ++i) values[i] = v[i];
    const TrilinearSurface s = trilinearSurface(values, level, subdivision, fit_plane);
    const double va = norm(s.vector_area);
    // Below this the average normal has no direction (symmetric saddles cancel exactly).
    const bool mean_defined = s.area > 0 && va > 1e-9 * s.area;
    row[kColAreaError] = float(double(plane.area) - s.area);
    row[kColTrilinearArea] = float(s.area);
    row[kColTrilinearVector] = float(va);
    const Vec3 table_normal{{plane.normal[0], plane.normal[1], plane.normal[2]}};
    double vector_error = 0;
    for (int k = 0; k < 3; ++k) {
        const double diff = double(plane.area) * table_normal[k] - s.vector_area[k];
        vector_error += diff * diff;
    }
    row[kColVectorAreaError] = float(std::sqrt(vector_error));
    const bool table_defined = !(flags & kFlagHole) && norm(table_normal) > 0;
    row[kColAngleError] = mean_defined && table_defined ? float(angleBetween(table_normal, s.vector_area)) : kNotComputed;
    row[kColFitAngle] = kNotComputed;
    row[kColFitRmsDistance] = kNotComputed;
    if (!fit_plane || s.area <= 0) return;
    const OrthogonalPlane fit = fitOrthogonalPlane(s.moments, s.vector_area, s.vector_area);
    if (mean_defined) row[kColFitAngle] = float(angleBetween(fit.normal, s.vector_area));
    row[kColFitAreaError] = float(clippedPlaneArea(fit.normal, fit.d) - s.area);
    row[kColFitRmsDistance] = float(fit.rms_distance);
}

std::vector<float> computeTableErrors(const OpenedTableFile& f, const TableErrorOptions& o) {
    const TableFileHeader& h = f.header;
    if (o.subdivision < 1 || o.subdivision > 1024)
        throw Error("the subdivision must lie in 1..1024, not " + std::to_string(o.subdivision));
    const int r = int(h.range);
    const bool scene = h.flags & kHeaderFlagSceneSubset;
    const SchemeEnumeration e = enumerateScheme(Scheme(h.scheme), r, std::max(1, o.threads));
    const uint64_t n = h.entry_count;
    const uint64_t sample = std::min(o.plane_fit_sample, n);
    if (n > e.entries) throw Error(f.path + ": holds more entries than its scheme has classes");
    for (uint64_t i = 0; scene && i < n; ++i)
        if (f.sections.scene_classes[i] >= e.entries)
            throw Error(f.path + ": entry " + std::to_string(i) + " names class " +
                        std::to_string(f.sections.scene_classes[i]) + ", beyond the scheme's " +
                        std::to_string(e.entries));
    std::vector<float> rows(n * kEntryErrorColumns);
    std::atomic<uint64_t> done{0};
    dynamicParallelFor(n, std::max(1, o.threads), [&](uint64_t i) {
        if (o.progress && (++done & 1023) == 0) o.progress(done, n);
        uint8_t t[8];
        e.entryTuple(scene ? f.sections.scene_classes[i] : i, t);
        // Evenly spaced sample: entry i is fitted when floor(i * sample / n) steps at i.
        const bool fit = sample == n || (i + 1) * sample / n > i * sample / n;
        entryErrorRow(t, h.level, f.sections.geometry[i], f.sections.flags[i], o.subdivision, fit,
                      &rows[i * kEntryErrorColumns]);
    });
    return rows;
}

void writeTableWithErrors(const OpenedTableFile& f, const std::vector<float>& errors, size_t stride,
                          const std::string& out_path, int zstd_level) {
    const TableFileHeader& h = f.header;
    if (stride == 0 || errors.size() != h.entry_count * stride)
        throw Error(out_path + ": the error rows (" + std::to_string(errors.size()) + " floats) are not " +
                    std::to_string(stride) + " per entry of the " + std::to_string(h.entry_count) + " entries");
    const uint8_t* base = static_cast<const uint8_t*>(f.mapping.get());
    std::vector<SectionPayload> sections;
    for (const SectionRecord& rec : f.records) {
        if (rec.kind == uint32_t(SectionKind::EntryErrors)) continue;  // replaced below
        SectionPayload s;
        s.kind = SectionKind(rec.kind);
        s.element_bytes = rec.element_bytes;
        s.element_count = rec.element_count;
        s.codec = SectionCodec(rec.codec);
        s.stored_crc = rec.stored_crc;
        s.raw_crc = rec.raw_crc;
        s.is_encoded = true;  // keep the stored bytes as they are
        if (s.codec == SectionCodec::None) s.data = base + rec.offset;
        else s.encoded.assign(base + rec.offset, base + rec.offset + rec.stored_bytes);
        sections.push_back(std::move(s));
    }
    SectionPayload s;
    s.kind = SectionKind::EntryErrors;
    s.element_bytes = 4;
    s.element_count = errors.size();
    s.data = errors.data();
    encodeSection(s, zstd_level);
    sections.push_back(std::move(s));
    TableParameters p;
    p.r = int(h.range);
    p.level = h.level;
    p.method = Method(h.method);
    p.scheme = Scheme(h.scheme);
    p.entry_count = h.entry_count;
    p.index_count = h.index_count;
    p.scene_subset = h.flags & kHeaderFlagSceneSubset;
    writeTableFile(out_path, p, sections, zstd_level);
}

}  // namespace isoplane
