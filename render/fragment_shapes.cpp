// SPDX-License-Identifier: BSD-3-Clause
// Four tuples' fragment shapes a step in AVX2 lanes (fragment_shapes.h); every step mirrors its
// scalar form in render/coverage.cpp, whose SSE4.1 paths it follows lane for lane.
#include "render/fragment_shapes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if ISOPLANE_MASKS_AVX2
#include <immintrin.h>
#endif

namespace isoplane {

#if ISOPLANE_MASKS_AVX2
namespace {

using v4d = __m256d;

// The 12 cell edges in crossingCentroid's order (lower vertex i rising, then the axis x, y, z):
// lower vertex, upper vertex, axis (0: x, bit 4 of a vertex; 1: y, bit 2; 2: z, bit 1).
struct Edge {
    int i, j, axis;
};
constexpr Edge kEdges[12] = {{0, 4, 0}, {0, 2, 1}, {0, 1, 2}, {1, 5, 0}, {1, 3, 1}, {2, 6, 0},
                             {2, 3, 2}, {3, 7, 0}, {4, 6, 1}, {4, 5, 2}, {5, 7, 1}, {6, 7, 2}};

// The four tuples' samples, one vertex a vector (vertex i = 4x + 2y + z, as in the tuple).
[[gnu::target("avx2")]] void loadSamples(const uint8_t* const q[4], v4d value[8]) {
    uint64_t w[4];
    for (int c = 0; c < 4; ++c) std::memcpy(&w[c], q[c], 8);
    // Byte i of tuples 0 and 1 side by side (then 2 and 3), then the four as 32-bit groups.
    const __m128i pairs = _mm_setr_epi8(0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15);
    const __m128i a = _mm_shuffle_epi8(_mm_set_epi64x(int64_t(w[1]), int64_t(w[0])), pairs);
    const __m128i b = _mm_shuffle_epi8(_mm_set_epi64x(int64_t(w[3]), int64_t(w[2])), pairs);
    const __m128i lo = _mm_unpacklo_epi16(a, b), hi = _mm_unpackhi_epi16(a, b);
    value[0] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(lo));
    value[1] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(lo, 4)));
    value[2] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(lo, 8)));
    value[3] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(lo, 12)));
    value[4] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(hi));
    value[5] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(hi, 4)));
    value[6] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(hi, 8)));
    value[7] = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(hi, 12)));
}

// crossingCentroid per lane: the crossing edges in its order (lower vertex i rising, then the
// axis x, y, z). Per edge and coordinate only one term can be non-zero (the lower vertex's
// coordinate off the edge's axis, t on it), and a zero term leaves the sum's bits, so a lane
// adds the same non-zero terms in the same order. Returns the lanes with a crossing.
[[gnu::target("avx2")]] v4d centroids(const v4d value[8], double level, v4d c[3]) {
    const v4d lv = _mm256_set1_pd(level), one = _mm256_set1_pd(1.0);
    v4d above[8];
    for (int i = 0; i < 8; ++i) above[i] = _mm256_cmp_pd(value[i], lv, _CMP_GT_OQ);
    v4d sum[3] = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()};
    v4d count = _mm256_setzero_pd();
#pragma GCC unroll 12
    for (const Edge& e : kEdges) {
        const v4d crossing = _mm256_xor_pd(above[e.i], above[e.j]);
        const v4d t = _mm256_div_pd(_mm256_sub_pd(lv, value[e.i]), _mm256_sub_pd(value[e.j], value[e.i]));
        const v4d counted = _mm256_and_pd(crossing, one);
#pragma GCC unroll 3
        for (int k = 0; k < 3; ++k) {
            if (k == e.axis) sum[k] = _mm256_add_pd(sum[k], _mm256_and_pd(crossing, t));
            else if ((e.i >> (2 - k)) & 1) sum[k] = _mm256_add_pd(sum[k], counted);
        }
        count = _mm256_add_pd(count, counted);
    }
    for (int k = 0; k < 3; ++k) c[k] = _mm256_div_pd(sum[k], count);
    return _mm256_cmp_pd(count, _mm256_setzero_pd(), _CMP_GT_OQ);
}

// setSlabs' fixed: std::clamp to +-32767 (max then min, NaN kept) and one rounding conversion.
[[gnu::target("avx2")]] __m128i fixed4(v4d x) {
    const v4d lo = _mm256_set1_pd(-32767.0), hi = _mm256_set1_pd(32767.0);
    return _mm256_cvtpd_epi32(_mm256_min_pd(hi, _mm256_max_pd(lo, x)));
}

// The 20 int16 fields from bbox on (bbox, slab_g, slab_h, slab_g8, slab_h8, slab_width, refine,
// back_side, reserved), one vector of four lanes' int32 values each: the shapes' order.
struct ShapeFields {
    __m128i field[20];
};
constexpr int kBboxField = 0, kSlabGField = 4, kSlabHField = 7, kSlabG8Field = 10, kSlabH8Field = 13, kWidthField = 16;
static_assert(offsetof(FragmentShape, bbox) == 24 && offsetof(FragmentShape, reserved) == 62,
              "the int16 fields fill a shape's last 40 bytes");

// setSlabs per lane (its SSE4.1 form: (g, h) of an axis are the scalar products, g / 8 is
// g * 0.125 exactly). Returns eps (n.e) per lane.
[[gnu::target("avx2")]] v4d slabs(const CoverageView& view, const v4d n[3], ShapeFields& f) {
    v4d ne = _mm256_setzero_pd(), na = _mm256_setzero_pd(), nb = _mm256_setzero_pd();
    for (int k = 0; k < 3; ++k) {
        ne = _mm256_add_pd(ne, _mm256_mul_pd(n[k], _mm256_set1_pd(view.e[k])));
        na = _mm256_add_pd(na, _mm256_mul_pd(n[k], _mm256_set1_pd(view.a[k])));
        nb = _mm256_add_pd(nb, _mm256_mul_pd(n[k], _mm256_set1_pd(view.b[k])));
    }
    const double eps = view.dilation;
    const v4d Q = _mm256_set1_pd(view.fixed_scale), eighth = _mm256_set1_pd(0.125);
    for (int k = 0; k < 3; ++k) {
        const v4d ek = _mm256_set1_pd(view.e[k]);
        const v4d g = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ne, _mm256_set1_pd(view.a[k])), _mm256_mul_pd(na, ek)), Q);
        const v4d h = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ne, _mm256_set1_pd(view.b[k])), _mm256_mul_pd(nb, ek)), Q);
        f.field[kSlabGField + k] = fixed4(g), f.field[kSlabHField + k] = fixed4(h);
        f.field[kSlabG8Field + k] = fixed4(_mm256_mul_pd(g, eighth));
        f.field[kSlabH8Field + k] = fixed4(_mm256_mul_pd(h, eighth));
    }
    f.field[kWidthField] = fixed4(_mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(1 + 2 * eps), ne), Q));
    for (int k = kWidthField + 1; k < 20; ++k) f.field[k] = _mm_setzero_si128();
    return _mm256_mul_pd(_mm256_set1_pd(eps), ne);
}

// Lane c of rows[c] = lane c of the four vectors, as a 4 x 4 transpose of 32-bit values.
[[gnu::target("avx2")]] void transpose4(const __m128i in[4], __m128i rows[4]) {
    const __m128i ab_lo = _mm_unpacklo_epi32(in[0], in[1]), ab_hi = _mm_unpackhi_epi32(in[0], in[1]);
    const __m128i cd_lo = _mm_unpacklo_epi32(in[2], in[3]), cd_hi = _mm_unpackhi_epi32(in[2], in[3]);
    rows[0] = _mm_unpacklo_epi64(ab_lo, cd_lo), rows[1] = _mm_unpackhi_epi64(ab_lo, cd_lo);
    rows[2] = _mm_unpacklo_epi64(ab_hi, cd_hi), rows[3] = _mm_unpackhi_epi64(ab_hi, cd_hi);
}

// The four shapes: normal (nf as given), slab_eps, rho, alpha 0, then the int16 fields, each the
// low 16 bits of its int32 (int16_t() of it, as the scalar form converts).
[[gnu::target("avx2")]] void writeShapes(const __m128 normal[3], __m128 slab_eps, __m128 rho, const ShapeFields& f,
                                         FragmentShape* const out[4]) {
    __m128i rows[4];
    const __m128i floats[4] = {_mm_castps_si128(normal[0]), _mm_castps_si128(normal[1]), _mm_castps_si128(normal[2]),
                               _mm_castps_si128(slab_eps)};
    transpose4(floats, rows);
    alignas(16) float rho_lane[4];
    _mm_store_ps(rho_lane, rho);
    for (int c = 0; c < 4; ++c) {
        char* shape = reinterpret_cast<char*>(out[c]);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(shape), rows[c]);
        const float rho_alpha[2] = {rho_lane[c], 0.0f};
        std::memcpy(shape + offsetof(FragmentShape, rho), rho_alpha, sizeof rho_alpha);
    }
    const __m128i low_halves = _mm_setr_epi8(0, 1, 4, 5, 8, 9, 12, 13, -1, -1, -1, -1, -1, -1, -1, -1);
    for (int group = 0; group < 5; ++group) {
        transpose4(&f.field[4 * group], rows);
        for (int c = 0; c < 4; ++c)
            _mm_storel_epi64(reinterpret_cast<__m128i*>(reinterpret_cast<char*>(out[c]) + 24 + 8 * group),
                             _mm_shuffle_epi8(rows[c], low_halves));
    }
}

// ScreenBox per lane, u and v apart: a point joins the lanes of `take` as std::min(lo, p) and
// std::max(hi, p) (_mm_min_pd(p, lo), _mm_max_pd(p, hi)) do.
struct BoxLanes {
    v4d lo[2], hi[2];
    [[gnu::target("avx2")]] BoxLanes() {
        for (int c = 0; c < 2; ++c) lo[c] = _mm256_set1_pd(HUGE_VAL), hi[c] = _mm256_set1_pd(-HUGE_VAL);
    }
    [[gnu::target("avx2")]] void add(v4d take, v4d u, v4d v) {
        const v4d p[2] = {u, v};
        for (int c = 0; c < 2; ++c) {
            lo[c] = _mm256_blendv_pd(lo[c], _mm256_min_pd(p[c], lo[c]), take);
            hi[c] = _mm256_blendv_pd(hi[c], _mm256_max_pd(p[c], hi[c]), take);
        }
    }
};

// boxBetweenPlanes per lane: the dilated corners between the planes and the planes' crossings
// of the 12 edges, each test the scalar one as a mask.
[[gnu::target("avx2")]] BoxLanes boxes(const CoverageView& view, const v4d n[3], v4d r_lo, v4d r_hi) {
    BoxLanes box;
    v4d along[3][2];
    for (int k = 0; k < 3; ++k)
        for (int s = 0; s < 2; ++s) along[k][s] = _mm256_mul_pd(n[k], _mm256_set1_pd(view.corner[s ? 7 : 0][k]));
    v4d dist[8];
    for (int i = 0; i < 8; ++i) {
        dist[i] = _mm256_add_pd(_mm256_add_pd(along[0][(i >> 2) & 1], along[1][(i >> 1) & 1]), along[2][i & 1]);
        const v4d between = _mm256_and_pd(_mm256_cmp_pd(dist[i], r_lo, _CMP_GE_OQ), _mm256_cmp_pd(dist[i], r_hi, _CMP_LE_OQ));
        box.add(between, _mm256_set1_pd(view.corner_screen[i][0]), _mm256_set1_pd(view.corner_screen[i][1]));
    }
    const v4d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
#pragma GCC unroll 12
    for (const Edge& e : kEdges) {
            const int i = e.i, j = e.j;
            const v4d da = dist[i], db = dist[j];
            const v4d below = _mm256_and_pd(_mm256_cmp_pd(da, r_lo, _CMP_LT_OQ), _mm256_cmp_pd(db, r_lo, _CMP_LT_OQ));
            const v4d beyond = _mm256_and_pd(_mm256_cmp_pd(da, r_hi, _CMP_GT_OQ), _mm256_cmp_pd(db, r_hi, _CMP_GT_OQ));
            const v4d skip = _mm256_or_pd(_mm256_or_pd(below, beyond), _mm256_cmp_pd(da, db, _CMP_EQ_OQ));
            if (_mm256_movemask_pd(skip) == 0xf) continue;
            const v4d inv = _mm256_div_pd(one, _mm256_sub_pd(db, da));
            const v4d t_lo = _mm256_mul_pd(_mm256_sub_pd(r_lo, da), inv);
            const v4d t_hi = _mm256_mul_pd(_mm256_sub_pd(r_hi, da), inv);
            const double from[2] = {view.corner_screen[i][0], view.corner_screen[i][1]};
            const double step[2] = {view.corner_screen[j][0] - from[0], view.corner_screen[j][1] - from[1]};
            const v4d fu = _mm256_set1_pd(from[0]), fv = _mm256_set1_pd(from[1]);
            const v4d su = _mm256_set1_pd(step[0]), sv = _mm256_set1_pd(step[1]);
            const v4d t2[2] = {t_lo, t_hi};
#pragma GCC unroll 2
            for (const v4d t : t2) {
                const v4d inside = _mm256_and_pd(_mm256_cmp_pd(t, zero, _CMP_GE_OQ), _mm256_cmp_pd(t, one, _CMP_LE_OQ));
                box.add(_mm256_andnot_pd(skip, inside), _mm256_add_pd(fu, _mm256_mul_pd(t, su)),
                        _mm256_add_pd(fv, _mm256_mul_pd(t, sv)));
            }
    }
    return box;
}

// A clamp to int16 and a truncation (the value is an integer already).
[[gnu::target("avx2")]] __m128i units(v4d x) {
    return _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_set1_pd(32767.0), _mm256_max_pd(_mm256_set1_pd(-32768.0), x)));
}

// fragmentShapeAt's bounds: floor of the minima, ceiling of the maxima in 1/256 pixel, clamped
// and truncated. Returns the lanes whose box is not empty.
[[gnu::target("avx2")]] v4d boxFields(const BoxLanes& box, ShapeFields& f) {
    const v4d scale = _mm256_set1_pd(256.0);
    for (int c = 0; c < 2; ++c) {
        f.field[kBboxField + 2 * c] = units(_mm256_floor_pd(_mm256_mul_pd(box.lo[c], scale)));
        f.field[kBboxField + 2 * c + 1] = units(_mm256_ceil_pd(_mm256_mul_pd(box.hi[c], scale)));
    }
    return _mm256_cmp_pd(box.lo[0], box.hi[0], _CMP_LE_OQ);
}

// Four shapes (fragment_shapes.h), lanes at nf[c], q[c], out[c] (every lane's written; those
// without a crossing or a box hold values of no meaning).
[[gnu::target("avx2")]] void makeFragmentShapes4(const CoverageView& view, double level, const float* const nf[4],
                                                 const uint8_t* const q[4], FragmentShape* const out[4], bool ok[4]) {
    v4d value[8], c[3];
    loadSamples(q, value);
    const int crossing = _mm256_movemask_pd(centroids(value, level, c));
    __m128 normal_f[3];
    v4d n[3];
    for (int k = 0; k < 3; ++k) {
        normal_f[k] = _mm_setr_ps(nf[0][k], nf[1][k], nf[2][k], nf[3][k]);
        n[k] = _mm256_cvtps_pd(normal_f[k]);
    }
    // offsetAlong: n0 c0 + n1 c1 + n2 c2, left to right.
    const v4d rho = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(n[0], c[0]), _mm256_mul_pd(n[1], c[1])),
                                  _mm256_mul_pd(n[2], c[2]));
    ShapeFields f;
    const v4d slab_eps = slabs(view, n, f);
    const v4d shift = _mm256_set1_pd(kPlaneShift);
    const BoxLanes box = boxes(view, n, _mm256_sub_pd(rho, shift), _mm256_add_pd(rho, shift));
    const int filled = _mm256_movemask_pd(boxFields(box, f));
    writeShapes(normal_f, _mm256_cvtpd_ps(slab_eps), _mm256_cvtpd_ps(rho), f, out);
    for (int k = 0; k < 4; ++k) ok[k] = ((crossing & filled) >> k) & 1;
}

}  // namespace
#endif

void makeFragmentShapes(MaskKernel kernel, const CoverageView& view, double level, size_t count,
                        const float* const normal[], const uint8_t* const tuple[], FragmentShape* const out[], bool ok[]) {
    size_t k = 0;
#if ISOPLANE_MASKS_AVX2
    if (kernel != MaskKernel::Baseline && maskKernelRuns(MaskKernel::Avx2) && count > 0) {
        for (; k + 4 <= count; k += 4) makeFragmentShapes4(view, level, normal + k, tuple + k, out + k, ok + k);
        if (k == count) return;
        // The last one to three, their lanes filled with the last tuple again into a spare shape.
        const float* n4[4];
        const uint8_t* q4[4];
        FragmentShape spare[3];
        FragmentShape* out4[4];
        bool ok4[4];
        const size_t base = k;
        for (size_t c = 0; c < 4; ++c) {
            const size_t from = std::min(k + c, count - 1);
            n4[c] = normal[from], q4[c] = tuple[from];
            out4[c] = k + c < count ? out[k + c] : &spare[c - (count - k)];
        }
        makeFragmentShapes4(view, level, n4, q4, out4, ok4);
        for (; k < count; ++k) ok[k] = ok4[k - base];
        return;
    }
#else
    (void)kernel;
#endif
    for (; k < count; ++k) ok[k] = makeFragmentShape(view, normal[k], tuple[k], level, out[k]);
}

}  // namespace isoplane
