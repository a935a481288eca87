// SPDX-License-Identifier: BSD-3-Clause
// Sub-pixel coverage of a fragment's polygon: the slab form of the ray-plane-cell test derived in
// coverage.h, in 16-bit fixed point with 128-bit vectors (common/simd.h).
#include "render/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/simd.h"

namespace isoplane {
namespace {

double norm3(const std::array<double, 3>& x) { return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

}  // namespace

double coverageFootprintMargin(const Camera& cam, const std::array<double, 3>& spacing) {
    double extent_u = 0, extent_v = 0;
    for (int k = 0; k < 3; ++k) {
        extent_u += std::fabs(cam.u[k] * spacing[k] / cam.pixel_size);
        extent_v += std::fabs(cam.v[k] * spacing[k] / cam.pixel_size);
    }
    return kCoverageDilation * std::max(extent_u, extent_v);
}

namespace {

// The dilated corners' screen offsets and the fixed-point scale of a view with a, b, e and step set.
void finishView(CoverageView& view, int K) {
    const double lo = -view.dilation, hi = 1 + view.dilation;
    for (int i = 0; i < 8; ++i) {
        view.corner[i] = {(i & 4) ? hi : lo, (i & 2) ? hi : lo, (i & 1) ? hi : lo};
        view.corner_screen[i] = {0, 0};
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 2; ++c) view.corner_screen[i][c] += view.corner[i][k] * view.step[k][c];
    }
    // Largest slab value any sub-sample of the footprint can reach: |e rho| <= |e| (sqrt(3) +
    // kPlaneShift) (rho is a point of the cell's distance along n, moved by at most kPlaneShift),
    // eps (n.e) <= eps |e|, |G|, |H| <= 2 |a| |e|, 2 |b| |e|, and screen offsets below K + 1
    // pixels. The fixed-point scale is the largest power of two that keeps it inside int16 with
    // room for the per-pixel increments' rounding.
    const double ae = norm3(view.a) * norm3(view.e), be = norm3(view.b) * norm3(view.e);
    const double bound = norm3(view.e) * (std::sqrt(3.0) + kPlaneShift + 3 * view.dilation) + 2 * (ae + be) * (K + 2);
    int exponent = 0;
    std::frexp(30000.0 / bound, &exponent);  // 30000 / bound = m 2^exponent, m in [0.5, 1)
    view.fixed_scale = std::ldexp(1.0, exponent - 1);
}

}  // namespace

CoverageView makeCoverageView(const Camera& cam, const std::array<double, 3>& spacing, const CellProjection& P) {
    CoverageView view;
    for (int k = 0; k < 3; ++k) {
        view.a[k] = cam.u[k] * cam.pixel_size / spacing[k];
        view.b[k] = cam.v[k] * cam.pixel_size / spacing[k];
        view.e[k] = cam.d[k] / spacing[k];
        view.step[k] = P.step[k];
    }
    view.vertex0 = P.vertex0;
    finishView(view, P.K);
    return view;
}

CoverageView makeAffineCoverageView(const std::array<std::array<double, 3>, 2>& pixel_axes,
                                    const std::array<double, 3>& dir, const std::array<double, 3>& spacing,
                                    const CellProjection& P, double dilation) {
    CoverageView view;
    view.dilation = dilation;
    for (int k = 0; k < 3; ++k) {
        view.a[k] = pixel_axes[0][k] / spacing[k];
        view.b[k] = pixel_axes[1][k] / spacing[k];
        view.e[k] = dir[k] / spacing[k];
        view.step[k] = P.step[k];
    }
    view.vertex0 = P.vertex0;
    finishView(view, P.K);
    return view;
}

CoverageView makeSubcellView(const CoverageView& cell, int K) {
    CoverageView view = cell;
    for (int k = 0; k < 3; ++k) {
        view.a[k] = 2 * cell.a[k], view.b[k] = 2 * cell.b[k], view.e[k] = 2 * cell.e[k];
        view.step[k] = {cell.step[k][0] / 2, cell.step[k][1] / 2};
    }
    finishView(view, K);
    return view;
}

std::array<float, 2> subcellShift(const CoverageView& cell, int ox, int oy, int oz) {
    const int o[3] = {ox, oy, oz};
    double u = 0, v = 0;
    for (int k = 0; k < 3; ++k) u += 0.5 * o[k] * cell.step[k][0], v += 0.5 * o[k] * cell.step[k][1];
    return {float(u), float(v)};
}

namespace {

// The 12 cell edges in the order crossingCentroid sums their crossings (lower vertex i rising, then
// the axis x, y, z), each with what its crossing adds to the centroid's sums: its lower vertex's
// coordinates, and 1 on its axis for the crossing's parameter. Two lanes hold x and y, z apart.
struct CellEdge {
    uint8_t i, j;                 // lower and upper vertex (vertex i at ((i >> 2) & 1, (i >> 1) & 1, i & 1))
    double corner_xy[2], axis_xy[2];
    double corner_z, axis_z;
};

// For each above-pattern of the 8 vertices (bit i: vertex i above the level), its edges with a
// crossing, as indices into edges in their order. Scanning all 24 (vertex, axis) pairs for them
// cost about 250 instructions of each shape.
struct CrossingEdges {
    CellEdge edges[12];
    uint8_t count[256];
    uint8_t edge[256][12];
    CrossingEdges() {
        int e = 0;
        for (int i = 0; i < 8; ++i)
            for (int axis = 0; axis < 3; ++axis) {
                const int bit = 4 >> axis;
                if (i & bit) continue;
                edges[e] = CellEdge{uint8_t(i), uint8_t(i | bit), {double((i >> 2) & 1), double((i >> 1) & 1)},
                                    {axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0}, double(i & 1), axis == 2 ? 1.0 : 0.0};
                ++e;
            }
        for (int above = 0; above < 256; ++above) {
            int n = 0;
            for (int k = 0; k < 12; ++k)
                if (((above >> edges[k].i) & 1) != ((above >> edges[k].j) & 1)) edge[above][n++] = uint8_t(k);
            count[above] = uint8_t(n);
        }
    }
};
const CrossingEdges kCrossingEdges;

// Bit i set when q[i] > level. For values below 128 and a level in [0, 127), eight bytes at once:
// q > level is q > floor(level) for an integer q, and q + 127 - floor(level) reaches 128 (the byte's
// top bit, no carry into the next byte) exactly then.
int abovePattern(const uint8_t q[8], double level) {
    uint64_t word;
    std::memcpy(&word, q, 8);
    if ((word & 0x8080808080808080ull) == 0 && level >= 0 && level < 127) {
        const uint64_t bias = uint64_t(127 - int(std::floor(level))) * 0x0101010101010101ull;
        const uint64_t top = ((word + bias) >> 7) & 0x0101010101010101ull;
        return int((top * 0x0102040810204080ull) >> 56);  // byte i's bit to bit i
    }
    int above = 0;
    for (int i = 0; i < 8; ++i) above |= int(q[i] > level) << i;
    return above;
}

}  // namespace

bool crossingCentroid(const uint8_t q[8], double level, double c[3]) {
    // The centroid of the edge crossings: per crossing edge in order, its lower vertex's
    // coordinates plus the crossing's parameter t along its axis. Each coordinate's sum takes the
    // same terms in the same order as one summed edge by edge (adding a zero term keeps a sum's
    // bits, and t >= 0), so the centroid keeps its bits.
    const int above = abovePattern(q, level);
    const int crossings = kCrossingEdges.count[above];
    c[0] = c[1] = c[2] = 0;
    if (crossings == 0) return false;
    simd::f64x2 sum_xy = simd::f64x2::splat(0.0);
    double sum_z = 0;
    const uint8_t* list = kCrossingEdges.edge[above];
    for (int k = 0; k < crossings; ++k) {
        const CellEdge& e = kCrossingEdges.edges[list[k]];
        const double t = (level - q[e.i]) / (double(q[e.j]) - double(q[e.i]));
        sum_xy = sum_xy + simd::f64x2(e.corner_xy[0], e.corner_xy[1]);
        sum_xy = sum_xy + simd::f64x2::splat(t) * simd::f64x2(e.axis_xy[0], e.axis_xy[1]);
        sum_z = sum_z + e.corner_z;
        sum_z = sum_z + t * e.axis_z;
    }
    c[0] = sum_xy.lane<0>() / crossings, c[1] = sum_xy.lane<1>() / crossings, c[2] = sum_z / crossings;
    return true;
}

double offsetAlong(const float nf[3], const double c[3]) {
    const double n[3] = {nf[0], nf[1], nf[2]};
    return n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
}

bool crossingOffset(const float nf[3], const uint8_t q[8], double level, double* rho) {
    double c[3];
    if (!crossingCentroid(q, level, c)) return false;
    *rho = offsetAlong(nf, c);
    return true;
}

bool makeFragmentShape(const CoverageView& view, const float nf[3], const uint8_t q[8], double level,
                       FragmentShape* out) {
    double rho;
    if (!crossingOffset(nf, q, level, &rho)) return false;
    return fragmentShapeAt(view, nf, rho, out);
}

namespace {

// A screen box grown point by point, both coordinates in one vector: lo holds the smallest
// (u, v), hi the largest. Each lane follows std::min(lo, p) and std::max(hi, p), so the box is
// the one a scalar min and max of the same points in the same order give.
struct ScreenBox {
    simd::f64x2 lo = simd::f64x2::splat(HUGE_VAL), hi = simd::f64x2::splat(-HUGE_VAL);
    void add(simd::f64x2 p) {
#if ISOPLANE_SIMD_SSE41
        lo = _mm_min_pd(p, lo), hi = _mm_max_pd(p, hi);
#else
        lo = simd::f64x2(std::min(lo.lane<0>(), p.lane<0>()), std::min(lo.lane<1>(), p.lane<1>()));
        hi = simd::f64x2(std::max(hi.lane<0>(), p.lane<0>()), std::max(hi.lane<1>(), p.lane<1>()));
#endif
    }
};

simd::f64x2 loadPoint(const std::array<double, 2>& p) { return simd::f64x2(p[0], p[1]); }

// The slab coefficients of shape out for unit normal n (fragmentShapeAt).
void setSlabs(const CoverageView& view, const double n[3], const float nf[3], FragmentShape* out) {
    double ne = 0, na = 0, nb = 0;
    for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
    const double eps = view.dilation, Q = view.fixed_scale;
    auto fixed = [](double x) { return int16_t(simd::roundToInt32(std::clamp(x, -32767.0, 32767.0))); };
#if ISOPLANE_SIMD_SSE41
    // (g, h) per axis as one vector, clamped and rounded as `fixed` does each: max(-32767, x) and
    // min(32767, that) are std::clamp's choices (a NaN stays x and rounds to INT32_MIN, as
    // _mm_cvtsd_si32 gives), and x / 8 is x * 0.125 exactly.
    const __m128d ne2 = _mm_set1_pd(ne), nab = _mm_setr_pd(na, nb), Q2 = _mm_set1_pd(Q);
    const __m128d lo = _mm_set1_pd(-32767.0), hi = _mm_set1_pd(32767.0);
    auto fixed2 = [&](__m128d x) { return _mm_cvtpd_epi32(_mm_min_pd(hi, _mm_max_pd(lo, x))); };
    for (int k = 0; k < 3; ++k) {
        out->normal[k] = nf[k];
        const __m128d gh = _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(ne2, _mm_setr_pd(view.a[k], view.b[k])),
                                                 _mm_mul_pd(nab, _mm_set1_pd(view.e[k]))),
                                      Q2);
        const __m128i whole = fixed2(gh), eighth = fixed2(_mm_mul_pd(gh, _mm_set1_pd(0.125)));
        out->slab_g[k] = int16_t(_mm_cvtsi128_si32(whole)), out->slab_h[k] = int16_t(_mm_extract_epi32(whole, 1));
        out->slab_g8[k] = int16_t(_mm_cvtsi128_si32(eighth)), out->slab_h8[k] = int16_t(_mm_extract_epi32(eighth, 1));
    }
#else
    for (int k = 0; k < 3; ++k) {
        out->normal[k] = nf[k];
        const double g = (ne * view.a[k] - na * view.e[k]) * Q, h = (ne * view.b[k] - nb * view.e[k]) * Q;
        out->slab_g[k] = fixed(g), out->slab_h[k] = fixed(h);
        out->slab_g8[k] = fixed(g / 8), out->slab_h8[k] = fixed(h / 8);
    }
#endif
    out->slab_eps = float(eps * ne);
    out->slab_width = fixed((1 + 2 * eps) * ne * Q);
}

}  // namespace

namespace {

// The screen box of the dilated cell's part between the planes n.x = r_lo and n.x = r_hi: its
// corners between them and the planes' crossings of its 12 edges, projected (a crossing's screen
// offset interpolates its edge's ends'). A corner's distance n.x sums the products of n with the
// cell's two coordinates per axis, the same products for every corner.
ScreenBox boxBetweenPlanes(const CoverageView& view, const double n[3], double r_lo, double r_hi) {
    ScreenBox box;
    double along[3][2];
    for (int k = 0; k < 3; ++k) along[k][0] = n[k] * view.corner[0][k], along[k][1] = n[k] * view.corner[7][k];
    double dist[8];
    for (int i = 0; i < 8; ++i) {
        dist[i] = along[0][(i >> 2) & 1] + along[1][(i >> 1) & 1] + along[2][i & 1];
        if (dist[i] >= r_lo && dist[i] <= r_hi) box.add(loadPoint(view.corner_screen[i]));
    }
    const simd::f64x2 planes(r_lo, r_hi);
    for (int i = 0; i < 8; ++i)
        for (int bit : {1, 2, 4}) {
            if (i & bit) continue;
            const int j = i | bit;
            const double da = dist[i], db = dist[j];
            // Only edges that reach one of the planes: both ends beyond the same one do not.
            if ((da < r_lo && db < r_lo) || (da > r_hi && db > r_hi) || da == db) continue;
            const double inv = 1 / (db - da);
            const simd::f64x2 from = loadPoint(view.corner_screen[i]);
            const simd::f64x2 step = loadPoint(view.corner_screen[j]) - from;
            const simd::f64x2 t = (planes - simd::f64x2::splat(da)) * simd::f64x2::splat(inv);
            const double t_lo = t.lane<0>(), t_hi = t.lane<1>();
            if (t_lo >= 0 && t_lo <= 1) box.add(from + simd::f64x2::splat(t_lo) * step);
            if (t_hi >= 0 && t_hi <= 1) box.add(from + simd::f64x2::splat(t_hi) * step);
        }
    return box;
}

}  // namespace

bool fragmentShapeAt(const CoverageView& view, const float nf[3], double rho, FragmentShape* out) {
    const double n[3] = {nf[0], nf[1], nf[2]};
    setSlabs(view, n, nf, out);
    out->rho = float(rho);
    out->alpha = 0;
    out->refine = 0;
    out->back_side = 0, out->reserved = 0;
    const ScreenBox box = boxBetweenPlanes(view, n, rho - kPlaneShift, rho + kPlaneShift);
    if (!(box.lo.lane<0>() <= box.hi.lane<0>())) return false;  // cannot happen: the centroid lies in the cell
#if ISOPLANE_SIMD_SSE41
    // (u, v) at once: floor of the minima and ceiling of the maxima in 1/256 pixel, clamped as
    // std::clamp does a finite value; the results are integers, so truncation converts them.
    const __m128d scale = _mm_set1_pd(256.0), lo = _mm_set1_pd(-32768.0), hi = _mm_set1_pd(32767.0);
    auto units = [&](__m128d x) { return _mm_cvttpd_epi32(_mm_min_pd(hi, _mm_max_pd(lo, x))); };
    const __m128i low = units(_mm_floor_pd(_mm_mul_pd(box.lo.v, scale)));
    const __m128i high = units(_mm_ceil_pd(_mm_mul_pd(box.hi.v, scale)));
    out->bbox[0] = int16_t(_mm_cvtsi128_si32(low)), out->bbox[1] = int16_t(_mm_cvtsi128_si32(high));
    out->bbox[2] = int16_t(_mm_extract_epi32(low, 1)), out->bbox[3] = int16_t(_mm_extract_epi32(high, 1));
#else
    const double bounds[4] = {box.lo.lane<0>(), box.hi.lane<0>(), box.lo.lane<1>(), box.hi.lane<1>()};
    for (int k = 0; k < 4; ++k) {
        const double units = (k % 2 == 0 ? std::floor(bounds[k] * 256) : std::ceil(bounds[k] * 256));
        out->bbox[k] = int16_t(std::clamp(units, -32768.0, 32767.0));
    }
#endif
    return true;
}

namespace {

// For each above-pattern of the 8 vertices, the vertices that end an edge with a crossing.
struct CrossingMarks {
    uint8_t marks[256];
    CrossingMarks() {
        for (int above = 0; above < 256; ++above) {
            uint8_t m = 0;
            for (int i = 0; i < 8; ++i)
                for (int bit : {1, 2, 4})
                    if (((above >> i) & 1) != ((above >> (i ^ bit)) & 1)) m |= uint8_t(1u << i);
            marks[above] = m;
        }
    }
};
const CrossingMarks kCrossingMarks;

}  // namespace

float planeOffset(const FragmentShape& s, const float v[8], float iso) {
    using simd::f32x4;
    using simd::i32x4;
    const f32x4 n0 = f32x4::splat(s.normal[0]), n1 = f32x4::splat(s.normal[1]), n2 = f32x4::splat(s.normal[2]);
    // n.p_i for vertex i = 4x + 2y + z: (0, n2, n1, n1 + n2) and n0 plus those.
    const f32x4 d_lo = n1 * f32x4(0, 0, 1, 1) + n2 * f32x4(0, 1, 0, 1);
    const f32x4 d_hi = d_lo + n0;
    const f32x4 v_lo = f32x4::load(v), v_hi = f32x4::load(v + 4), iso4 = f32x4::splat(iso);
    const int above = simd::signMask(simd::greater(v_lo, iso4)) | simd::signMask(simd::greater(v_hi, iso4)) << 4;
    const int marks = kCrossingMarks.marks[above];
    auto marked = [marks](i32x4 bits) {
        const i32x4 set = simd::greater(i32x4::splat(marks) & bits, i32x4::zero());
        return simd::bitsToFloat(set) & f32x4::splat(1.0f);
    };
    const f32x4 m_lo = marked(i32x4(1, 2, 4, 8)), m_hi = marked(i32x4(16, 32, 64, 128));
    // Sums over the marked vertices of 1, d, d^2, v and d v, four lanes each.
    const f32x4 md_lo = m_lo * d_lo, md_hi = m_hi * d_hi;
    const float w = simd::horizontalSum(m_lo + m_hi);
    const float sd = simd::horizontalSum(md_lo + md_hi);
    const float sdd = simd::horizontalSum(md_lo * d_lo + md_hi * d_hi);
    const float sv = simd::horizontalSum(m_lo * v_lo + m_hi * v_hi);
    const float sdv = simd::horizontalSum(md_lo * v_lo + md_hi * v_hi);
    const float det = w * sdd - sd * sd;
    if (!(det > 1e-6f * w * w)) return s.rho;
    const float slope = (w * sdv - sd * sv) / det;
    if (!(slope != 0)) return s.rho;
    const float rho = (iso - (sv - slope * sd) / w) / slope;
    if (!std::isfinite(rho)) return s.rho;  // infinite samples
    return std::clamp(rho, s.rho - float(kPlaneShift), s.rho + float(kPlaneShift));
}

namespace {

// Whether each of the four masks from p on is empty or full (neither is closed): every bit of a
// 16-bit lane equals the bit below it, the lowest bit of each lane left out.
bool fourEmptyOrFull(const uint16_t* p) {
    uint64_t word;
    std::memcpy(&word, p, 8);
    return ((word ^ (word << 1)) & 0xfffefffefffefffeull) == 0;
}

}  // namespace

uint64_t closeCoverageCracks(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba) {
    return closeCoverageCracks(masks, width, height, row0, row1, rgba, nullptr);
}

uint64_t closeCoverageCracks(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba,
                             const OpenSamples* open) {
    uint64_t closed = 0;
    auto half = [&](size_t p) { return simd::popcount(masks[p]) >= kCloseMinSamples; };
    for (int y = std::max(row0, 1); y < std::min(row1, height - 1); ++y)
        for (int x = 1; x < width - 1; ++x) {
            const size_t p = size_t(y) * size_t(width) + size_t(x);
            // Most pixels are background or inside: skip them four at a time.
            if (x + 4 <= width - 1 && fourEmptyOrFull(masks + p)) {
                x += 3;
                continue;
            }
            const uint32_t m = masks[p];
            if (m == kCoverageFull || simd::popcount(m) < kCloseMinSamples) continue;
            bool inside = true;
            for (int dy = -1; dy <= 1 && inside; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (!half(p + size_t(dy * width) + size_t(dx))) {
                        inside = false;
                        break;
                    }
            if (!inside) continue;
            const uint32_t kept_open = open ? open->open(x, y, ~m & kCoverageFull) & ~m & kCoverageFull : 0;
            const int covered = 16 - simd::popcount(kept_open);
            if (covered == simd::popcount(m)) continue;
            float* px = rgba + 4 * p;
            const float scale = float(covered) / float(simd::popcount(m));
            px[0] *= scale, px[1] *= scale, px[2] *= scale;
            px[3] = kept_open ? float(covered) / 16.0f : 1.0f;
            ++closed;
        }
    return closed;
}

}  // namespace isoplane
