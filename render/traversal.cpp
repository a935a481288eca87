// Front-to-back traversal of paper sections 3-4 with block skipping and occlusion (issue 5): the
// per-cell steps are the empty-cell test, quantization, isoplane look-up, back-face test, the
// non-uniform transform of section 5.2, the intensity table (4.2), the cell projection table (4.3)
// and the 'add' operator (4.4). The order and the skipping rules are argued in traversal.h.
#include "render/traversal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <smmintrin.h>

#include "render/composite.h"

namespace isoplane {
namespace {

// Bit i set when sample i of p[0..count) is inside (above the level); count <= 16.
inline uint32_t aboveBits(const uint8_t* p, int count, int threshold, const uint8_t* end) {
    const uint32_t keep = (1u << count) - 1;
    if (threshold < 0) return keep;
    if (end - p >= 16) {
        // SSE2 has only signed byte compares: flip the sign bit of both sides.
        const __m128i bias = _mm_set1_epi8(char(0x80));
        __m128i v = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), bias);
        __m128i t = _mm_set1_epi8(char(threshold ^ 0x80));
        return uint32_t(_mm_movemask_epi8(_mm_cmpgt_epi8(v, t))) & keep;
    }
    uint32_t bits = 0;
    for (int i = 0; i < count; ++i) bits |= uint32_t(p[i] > threshold) << i;
    return bits;
}

template <class T>
inline uint32_t aboveBits(const T* p, int count, double iso) {
    uint32_t bits = 0;
    for (int i = 0; i < count; ++i) bits |= uint32_t(std::isgreater(double(p[i]), iso)) << i;  // NaN: outside
    return bits;
}

template <class T>
struct Rows {
    const T *p00, *p01, *p10, *p11;  // rows (y, z), (y, z+1), (y+1, z), (y+1, z+1)
};

// Bit i set when sample i of the row p[0..samples) is above the level.
template <class T>
inline uint32_t rowAbove(const Traversal& t, const T* p, int samples, const T* end) {
    if constexpr (std::is_same<T, uint8_t>::value) return aboveBits(p, samples, t.threshold_u8, end);
    else return aboveBits(p, samples, t.iso);
}

// Bit i set when cell i of a row has vertices on both sides, from the above-bits of its four
// sample rows.
inline uint32_t cellMask(uint32_t a00, uint32_t a01, uint32_t a10, uint32_t a11, int cells) {
    const uint32_t any = a00 | a01 | a10 | a11, all = a00 & a01 & a10 & a11;
    return ((any | (any >> 1)) & ~(all & (all >> 1))) & ((1u << cells) - 1);
}

// Whether every pixel of rows r0..r1 and columns c0..c1 (inclusive, within the band) is finished,
// from the finished-pixel map (traversal.h), sixteen pixels per compare.
bool opaque(const uint8_t* finished, size_t stride, int r0, int r1, int c0, int c1) {
    const __m128i zero = _mm_setzero_si128();
    for (int row = r0; row <= r1; ++row) {
        const uint8_t* p = finished + size_t(row) * stride;
        for (int col = c0; col <= c1; col += 16) {
            const int left = c1 - col + 1;
            const uint32_t keep = left >= 16 ? 0xffffu : (1u << left) - 1;
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + col));
            if (uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero))) & keep) return false;
        }
    }
    return true;
}

// A surface cell found in a block, waiting to be composited.
struct CellWork {
    IntensityTable::Slot* slot;  // the tuple's intensity slot (prefetched)
    uint8_t q[8];
    int fu, fv;      // footprint's first pixel
    uint8_t sx, sy;  // marker's sub-pixel position
    bool own;        // counted by this band
    bool inside;     // footprint inside the image and the band
};

// Composites one fragment over a K x K footprint that lies inside the band (kK: K known at
// compile time, else 0 and k given); with kTrack, records in fin (the finished-pixel map at the
// footprint's first pixel) which pixels are finished afterwards.
template <int kK, bool kTrack>
inline void compositeFootprint(float* line, size_t stride, const float* frac, __m128 rgb1, float alpha,
                               uint8_t* fin, size_t fin_stride, int k = kK) {
    // No test of f > 0: a zero fraction gives alpha_b = 0, which compositeAdd4 leaves unchanged.
    if constexpr (kK == 3) {
        // A row's three fragment alphas min(alpha f, 1) in one multiply (the fourth lane is
        // unused; the fraction table is padded for it), the same values as one at a time.
        const __m128 a4 = _mm_set1_ps(alpha), one = _mm_set1_ps(1.0f);
        for (int rr = 0; rr < 3; ++rr, line += stride, frac += 3, fin += fin_stride) {
            const __m128 ab = _mm_min_ps(_mm_mul_ps(a4, _mm_loadu_ps(frac)), one);
            const int d0 = compositeAdd4(line, rgb1, _mm_shuffle_ps(ab, ab, _MM_SHUFFLE(0, 0, 0, 0)));
            const int d1 = compositeAdd4(line + 4, rgb1, _mm_shuffle_ps(ab, ab, _MM_SHUFFLE(1, 1, 1, 1)));
            const int d2 = compositeAdd4(line + 8, rgb1, _mm_shuffle_ps(ab, ab, _MM_SHUFFLE(2, 2, 2, 2)));
            if constexpr (kTrack) fin[0] = uint8_t(d0), fin[1] = uint8_t(d1), fin[2] = uint8_t(d2);
        }
    } else {
        const int K = kK ? kK : k;
        for (int rr = 0; rr < K; ++rr, line += stride, frac += K, fin += fin_stride)
            for (int cc = 0; cc < K; ++cc) {
                const int done = compositeAdd4(line + 4 * cc, rgb1, std::min(alpha * frac[cc], 1.0f));
                if constexpr (kTrack) fin[cc] = uint8_t(done);
            }
    }
}

template <class T, bool kCellQuant>
void runBand(Traversal& t, int row0, int row1, Image& image, BandCounters& c) {
    const T* data = static_cast<const T*>(t.data);
    const size_t X = t.dims[0], Y = t.dims[1], Z = t.dims[2], XY = X * Y;
    const T* end = data + X * Y * Z;
    const CellProjection& P = *t.projection;
    const int K = P.K, n = P.n, W = t.width, H = t.height;
    const int band_lo = std::max(row0, 0), band_hi = std::min(row1, H);  // rows [lo, hi)
    const bool fwd_x = t.d[0] >= 0, fwd_y = t.d[1] >= 0, fwd_z = t.d[2] >= 0;
    const double dx = t.d[0], dy = t.d[1], dz = t.d[2];
    const double isx = t.inv_spacing[0], isy = t.inv_spacing[1], isz = t.inv_spacing[2];
    const bool occlusion = t.occlusion && t.finished != nullptr;
    const bool audit = t.audit_occlusion;
    const bool batch_stale = t.batch_stale_entries;
    uint8_t* const fin_map = occlusion ? t.finished : nullptr;
    const size_t fs = t.finished_stride;
    // Locals, not members: the byte stores of the tuples may alias any object, so values read
    // through t, P or c inside the cell loop would be reloaded after each of them.
    const __m128d step_uv = _mm_setr_pd(P.step[0][0], P.step[0][1]);
    const __m128d n_pd = _mm_set1_pd(double(n));
    const __m128i n_max = _mm_set1_epi32(n - 1);
    const CellQuantLut* const cell_lut = t.cell_lut;
    IntensityTable* const intensity = t.intensity;
    uint64_t surface_cells = 0, cells_occluded = 0;
    const size_t stride = size_t(W) * 4;
    float* const pixels = image.rgba.data();
    std::vector<CellWork> work(size_t(kBlockCells) * kBlockCells * kBlockCells);
    // A block's cells whose intensity entries are stale in this image (a new view), looked up
    // together before they are drawn (Table::lookupFullBatch overlaps the look-ups' misses).
    std::vector<uint8_t> stale_tuples(8 * work.size());
    std::vector<int> stale_cells(work.size());
    std::vector<LookupResult> stale_found(work.size());

    // Section 5.2: U = N / S; the fragment faces the eye when U.d > 0 and its projected area is
    // A (Sx Sy Sz) |U| (N'.d) = A (Sx Sy Sz) (U.d). Computed once per distinct tuple, then cached
    // beside its colour (intensity_table.h).
    auto geometryOf = [&](const LookupResult& found, const uint8_t* tuple) {
        FragmentGeometry g;
        if (found.flags & kFlagMissing) {
            if (!t.missing.exchange(true)) {
                std::lock_guard<std::mutex> lock(t.missing_mutex);
                std::copy(tuple, tuple + 8, t.missing_tuple.begin());
            }
            g.flags = kIntensityNoArea;
            return g;
        }
        // Which stored entries this image uses (issue 3, item 9).
        const uint64_t bit = uint64_t(1) << (found.entry & 63);
        if (!(t.entries_touched[found.entry >> 6].fetch_or(bit, std::memory_order_relaxed) & bit))
            ++c.table_entries;
        const Isoplane& plane = found.plane;
        if (!(plane.area > 0)) {  // hole or ambiguous cell: nothing to draw
            g.flags = kIntensityNoArea;
            return g;
        }
        const double ux = plane.normal[0] * isx, uy = plane.normal[1] * isy, uz = plane.normal[2] * isz;
        const double ud = ux * dx + uy * dy + uz * dz;
        if (!(ud > 0)) {
            g.flags = kIntensityBackfacing;
            return g;
        }
        const double ulen = std::sqrt(ux * ux + uy * uy + uz * uz);
        g.normal[0] = ux / ulen, g.normal[1] = uy / ulen, g.normal[2] = uz / ulen;
        g.alpha = float(plane.area * t.area_factor * ud);
        return g;
    };
    auto geometry = [&](const uint8_t* tuple) { return geometryOf(t.table->lookupFull(tuple), tuple); };

    for (const BlockVisit& b : t.blocks) {
        const int r0 = std::max(b.row0, band_lo), r1 = std::min(b.row1, band_hi - 1);
        const int c0 = std::max(b.col0, 0), c1 = std::min(b.col1, W - 1);
        if (r0 > r1 || c0 > c1) continue;
        const int owner_row = std::clamp(b.row0, 0, H - 1);
        const bool owner = owner_row >= band_lo && owner_row < band_hi;
        if (occlusion && opaque(fin_map, fs, r0, r1, c0, c1)) {
            c.blocks_occluded += owner;
            continue;
        }
        const size_t x0 = size_t(b.bx) * kBlockCells, y0 = size_t(b.by) * kBlockCells,
                     z0 = size_t(b.bz) * kBlockCells;
        const int nx = int(std::min<size_t>(kBlockCells, X - 1 - x0));
        const int ny = int(std::min<size_t>(kBlockCells, Y - 1 - y0));
        const int nz = int(std::min<size_t>(kBlockCells, Z - 1 - z0));
        if (owner) {
            c.cells_visited += uint64_t(nx) * ny * nz;
            ++c.blocks_visited;
        }
        // Every footprint of the block inside the image and the band, with a pixel to spare
        // against rounding between the rectangle and the markers: no per-cell tests needed.
        const bool block_inside = b.col0 >= 1 && b.col1 <= W - 2 && b.row0 >= band_lo + 1 && b.row1 <= band_hi - 2;
        // The above-bits of the block's (ny + 1) x (nz + 1) sample rows, each read once: a cell
        // row's four sample rows are shared with its neighbours'.
        uint32_t above[kBlockCells + 1][kBlockCells + 1];  // [z - z0][y - y0]
        for (int lz = 0; lz <= nz; ++lz)
            for (int ly = 0; ly <= ny; ++ly)
                above[lz][ly] = rowAbove(t, data + x0 + X * ((y0 + ly) + Y * (z0 + lz)), nx + 1, end);
        int count = 0;
        for (int zi = 0; zi < nz; ++zi) {
            const int lz = fwd_z ? zi : nz - 1 - zi;
            const size_t z = z0 + lz;
            for (int yi = 0; yi < ny; ++yi) {
                const int ly = fwd_y ? yi : ny - 1 - yi;
                const size_t y = y0 + ly;
                uint32_t mask = cellMask(above[lz][ly], above[lz + 1][ly], above[lz][ly + 1], above[lz + 1][ly + 1], nx);
                if (mask == 0) continue;
                Rows<T> rows;
                rows.p00 = data + x0 + X * (y + Y * z);
                rows.p01 = rows.p00 + XY;
                rows.p10 = rows.p00 + X;
                rows.p11 = rows.p10 + XY;
                const double mu = P.marker0[0] + double(y) * P.step[1][0] + double(z) * P.step[2][0] +
                                  double(x0) * P.step[0][0];
                const double mv = P.marker0[1] + double(y) * P.step[1][1] + double(z) * P.step[2][1] +
                                  double(x0) * P.step[0][1];
                const __m128d m_uv = _mm_setr_pd(mu, mv);
                while (mask) {
                    int i;
                    if (fwd_x) {
                        i = __builtin_ctz(mask);
                        mask &= mask - 1;
                    } else {
                        i = 31 - __builtin_clz(mask);
                        mask &= ~(1u << i);
                    }
                    // The marker (cu, cv) = (mu, mv) + i (step_u, step_v), its pixel and sub-pixel
                    // position, for u and v at once; the same operations as in scalar form.
                    const __m128d c_uv = _mm_add_pd(m_uv, _mm_mul_pd(_mm_set1_pd(double(i)), step_uv));
                    const __m128d f_uv = _mm_floor_pd(c_uv);
                    const __m128i fi = _mm_cvttpd_epi32(f_uv);
                    const __m128i si = _mm_min_epi32(_mm_cvttpd_epi32(_mm_mul_pd(_mm_sub_pd(c_uv, f_uv), n_pd)), n_max);
                    const int fu = _mm_cvtsi128_si32(fi), fv = _mm_extract_epi32(fi, 1);
                    bool own = true, inside = true;
                    if (!block_inside) {
                        if (fv + K <= band_lo || fv >= band_hi) continue;  // footprint outside the band
                        const int own_row = std::clamp(fv, 0, H - 1);
                        own = own_row >= band_lo && own_row < band_hi;
                        // Whether the footprint lies within the image and the band: only then may
                        // pixels be read and written without checks.
                        inside = fu >= 0 && fu + K <= W && fv >= band_lo && fv + K <= band_hi;
                    }
                    surface_cells += own;

                    CellWork& w = work[count];
                    w.fu = fu, w.fv = fv, w.own = own;
                    w.sx = uint8_t(_mm_cvtsi128_si32(si));
                    w.sy = uint8_t(_mm_extract_epi32(si, 1));
                    w.inside = inside;
                    // The centre pixel first: when it is open (the common case on a surface
                    // seen for the first time) the cell is drawn without reading the others.
                    if (occlusion && w.inside && fin_map[size_t(fv + K / 2) * fs + size_t(fu + K / 2)]) {
                        // Cell-level occlusion: every pixel the cell covers is finished already,
                        // so it cannot change the image (composite.h); nor will it later, since
                        // alpha only grows. Saves the quantization and the table look-up.
                        const uint8_t* f = fin_map + size_t(fv) * fs + size_t(fu);
                        bool open = false;
                        if (K <= 4) {
                            // Four map bytes per row against the footprint row's cover mask.
                            const uint32_t* cov = P.covers(w.sx, w.sy);
                            uint32_t missing = 0;
                            for (int rr = 0; rr < K; ++rr, f += fs) {
                                uint32_t done;
                                std::memcpy(&done, f, 4);
                                missing |= cov[rr] & ~done;
                            }
                            open = missing != 0;
                        } else {
                            const float* frac = P.fractions(w.sx, w.sy);
                            for (int rr = 0; rr < K; ++rr, f += fs, frac += K)
                                for (int cc = 0; cc < K; ++cc) open |= (frac[cc] > 0) & (f[cc] == 0);
                        }
                        if (!open) {
                            cells_occluded += own;
                            continue;
                        }
                    }
                    ++count;
                    uint8_t* q = w.q;
                    if constexpr (kCellQuant && std::is_same<T, uint8_t>::value) {
                        const uint8_t v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                                              rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
                        quantizeCellU8(*cell_lut, v, q);
                    } else if constexpr (kCellQuant) {
                        const double v[8] = {double(rows.p00[i]),     double(rows.p01[i]),
                                             double(rows.p10[i]),     double(rows.p11[i]),
                                             double(rows.p00[i + 1]), double(rows.p01[i + 1]),
                                             double(rows.p10[i + 1]), double(rows.p11[i + 1])};
                        quantizeCell(v, t.iso, t.level, t.r, t.below_max, q);
                    } else {
                        q[0] = t.lut[rows.p00[i]], q[1] = t.lut[rows.p01[i]];
                        q[2] = t.lut[rows.p10[i]], q[3] = t.lut[rows.p11[i]];
                        q[4] = t.lut[rows.p00[i + 1]], q[5] = t.lut[rows.p01[i + 1]];
                        q[6] = t.lut[rows.p10[i + 1]], q[7] = t.lut[rows.p11[i + 1]];
                    }
                    w.slot = intensity->locate(q);
                }
            }
        }
        int stale = 0;
        for (int k = 0; batch_stale && k < count; ++k) {
            if (intensity->isCurrent(work[k].slot)) continue;
            std::memcpy(&stale_tuples[8 * size_t(stale)], work[k].q, 8);
            stale_cells[stale++] = k;
        }
        if (stale > 0) {
            t.table->lookupFullBatch(stale_tuples.data(), size_t(stale), stale_found.data());
            for (int m = 0; m < stale; ++m) {
                const CellWork& w = work[stale_cells[m]];
                float alpha_unused;
                bool computed = false;
                // A tuple met twice in the block is computed once: entryAt() computes only a
                // stale entry.
                intensity->entryAt(w.slot, w.q, &alpha_unused,
                                   [&](const uint8_t* tuple) { return geometryOf(stale_found[m], tuple); }, &computed);
                c.distinct_entries += computed;
            }
        }
        // Composite the block's surface cells in traversal order; their table slots were
        // prefetched above, so the misses of one block overlap instead of queueing.
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work[k];
            const int fu = w.fu, fv = w.fv;
            float alpha_total = 0;
            bool computed = false;
            const uint32_t e = t.intensity->entryAt(w.slot, w.q, &alpha_total, geometry, &computed);
            c.distinct_entries += computed;
            if (e & kIntensityInvisible) {
                c.backfacing_cells += w.own && (e & kIntensityBackfacing);
                continue;
            }
            if (w.own) {
                c.projected_area += alpha_total;
                ++c.cells_composited;
            }
            if (audit) {  // before drawing: does one covered pixel still take light?
                const float* frac_audit = P.fractions(w.sx, w.sy);
                bool open = false;
                for (int rr = 0; rr < K; ++rr)
                    for (int cc = 0; cc < K; ++cc) {
                        const int row = fv + rr, col = fu + cc;
                        if (row < band_lo || row >= band_hi || col < 0 || col >= W || !(frac_audit[rr * K + cc] > 0)) continue;
                        open |= pixels[(size_t(row) * W + size_t(col)) * 4 + 3] < kFinishedAlpha;
                    }
                c.cells_changing += open;
            }
            // (R, G, B) / 255 and 1: the entry's bytes widened, converted and scaled at once.
            const __m128 rgb1 = _mm_blend_ps(
                _mm_mul_ps(_mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(int(e)))), _mm_set1_ps(1.0f / 255.0f)),
                _mm_set1_ps(1.0f), 0x8);
            const float* frac = P.fractions(w.sx, w.sy);
            if (w.inside) {
                float* line = pixels + size_t(fv) * stride + size_t(fu) * 4;
                uint8_t* fin = fin_map ? fin_map + size_t(fv) * fs + size_t(fu) : nullptr;
                // The usual footprint (unit spacing, scale 1) unrolled; the map kept with occlusion.
                if (K == 3 && fin)
                    compositeFootprint<3, true>(line, stride, frac, rgb1, alpha_total, fin, fs);
                else if (K == 3)
                    compositeFootprint<3, false>(line, stride, frac, rgb1, alpha_total, fin, fs);
                else if (fin)
                    compositeFootprint<0, true>(line, stride, frac, rgb1, alpha_total, fin, fs, K);
                else
                    compositeFootprint<0, false>(line, stride, frac, rgb1, alpha_total, fin, fs, K);
                continue;
            }
            for (int rr = 0; rr < K; ++rr) {
                const int row = fv + rr;
                if (row < band_lo || row >= band_hi) continue;
                float* line = pixels + size_t(row) * stride;
                for (int cc = 0; cc < K; ++cc) {
                    const int col = fu + cc;
                    const float f = frac[rr * K + cc];
                    if (f <= 0 || col < 0 || col >= W) continue;
                    const int done = compositeAdd4(line + 4 * col, rgb1, std::min(alpha_total * f, 1.0f));
                    if (fin_map) fin_map[size_t(row) * fs + size_t(col)] = uint8_t(done);
                }
            }
        }
    }
    c.surface_cells += surface_cells;
    c.cells_occluded += cells_occluded;
}

}  // namespace

void traverseBand(Traversal& t, int row0, int row1, Image& image, BandCounters& out) {
    // Counted on the stack: bands' counters sit side by side in memory, and updating them in place
    // from several threads would share their cache lines.
    BandCounters counters;
    const int lo = std::max(row0, 0), hi = std::min(row1, image.height);
    if (t.clear_image && hi > lo)
        std::memset(image.pixel(0, lo), 0, size_t(hi - lo) * size_t(image.width) * 4 * sizeof(float));
    if (t.finished && hi > lo) std::memset(t.finished + size_t(lo) * t.finished_stride, 0, size_t(hi - lo) * t.finished_stride);
    if (!t.cell_quant) {
        runBand<uint8_t, false>(t, row0, row1, image, counters);
    } else {
        switch (t.type) {
            case ScalarType::Int8: runBand<int8_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::UInt8: runBand<uint8_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::Int16: runBand<int16_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::UInt16: runBand<uint16_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::Int32: runBand<int32_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::UInt32: runBand<uint32_t, true>(t, row0, row1, image, counters); break;
            case ScalarType::Float32: runBand<float, true>(t, row0, row1, image, counters); break;
            case ScalarType::Float64: runBand<double, true>(t, row0, row1, image, counters); break;
        }
    }
    out = counters;
}

}  // namespace isoplane
