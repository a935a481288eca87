// SPDX-License-Identifier: BSD-3-Clause
// Front-to-back traversal of paper sections 3-4 with block skipping and occlusion culling: the
// per-cell steps are the empty-cell test, quantization, isoplane look-up, back-face test, the
// non-uniform transform of section 5.2, the intensity table (4.2), the cell projection table (4.3)
// and the 'add' operator (4.4), or instead of the last two the sub-sample coverage masks of
// render/coverage.h and the real samples' normals. The order and the skipping rules are argued in
// traversal.h.
#include "render/traversal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <tuple>
#include "render/simd.h"

#include "render/cell_samples.h"
#include "common/parallel.h"
#include "render/central_gradient.h"
#include "render/composite.h"
#include "render/fragment_masks.h"

namespace isoplane {
namespace {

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
    float frac_u, frac_v;  // coverage mode: the marker's exact sub-pixel position
    // The cell's real samples less its first one, and the isovalue less it, subtracted in double:
    // plane offsets and gradients depend on differences only, which float keeps for data on any
    // scale and offset (samples of 1 + 1e-12 x, or of 1e6 + x).
    float value[8];
    float iso;
    uint32_t x, y, z;  // central normals: the cell's lowest corner
    // From the surface-cell cache (Traversal::surface_cells) instead of value and iso: the plane
    // offset (coverage) and the outward shading normal of real normals, (0, 0, 0) for the entry's.
    float offset;
    float shade[3];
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

// One band's traversal, in stages: for each block in visibility order, the block-level occlusion
// test, the gathering of its surface cells (cell occlusion, quantization, intensity slots), the
// batched look-up of the tuples the intensity table does not hold yet, and the compositing of the
// cells in traversal order with the operator kMode. The stages share the block's CellWork list.
template <class T, bool kCellQuant, CompositeMode kMode>
class BandRun {
public:
    BandRun(Traversal& t, int row0, int row1, Image& image, BandCounters& c, std::vector<PixelEvent>* log)
        : t_(t), c_(c), log_(log), P_(*t.projection), data_(static_cast<const T*>(t.data)), pixels_(image.rgba.data()),
          W_(t.width), H_(t.height), band_lo_(std::max(row0, 0)), band_hi_(std::min(row1, t.height)),
          occlusion_(t.occlusion && t.finished != nullptr), fin_map_(occlusion_ ? t.finished : nullptr),
          separate_(separateSamples(t.values_type)),
          work_(size_t(kBlockCells) * kBlockCells * kBlockCells), stale_tuples_(8 * work_.size()),
          stale_cells_(work_.size()), stale_found_(work_.size()) {}

    void run() {
        // With kept cells, the next block's are located (and prefetched) while this one is drawn.
        const SurfaceCells::Block* next_cached = t_.surface_cells && !t_.blocks.empty() ? cachedBlock(t_.blocks[0]) : nullptr;
        for (size_t visit = 0; visit < t_.blocks.size(); ++visit) {
            if (visit % kControlStride == kControlStride - 1 && stopRequested()) break;
            const BlockVisit& b = t_.blocks[visit];
            const SurfaceCells::Block* const cached = next_cached;
            if (t_.surface_cells && visit + 1 < t_.blocks.size()) {
                next_cached = cachedBlock(t_.blocks[visit + 1]);
                if (next_cached) t_.surface_cells->prefetch(*next_cached);
            }
            const int r0 = std::max(b.row0, band_lo_), r1 = std::min(b.row1, band_hi_ - 1);
            const int c0 = std::max(b.col0, 0), c1 = std::min(b.col1, W_ - 1);
            if (r0 > r1 || c0 > c1) continue;
            const int owner_row = std::clamp(b.row0, 0, H_ - 1);
            const bool owner = owner_row >= band_lo_ && owner_row < band_hi_;
            if (cached && t_.surface_cells->facesAway(*cached, t_.d)) {
                c_.blocks_backfacing += owner;
                continue;
            }
            if (occlusion_ && opaque(fin_map_, t_.finished_stride, r0, r1, c0, c1)) {
                c_.blocks_occluded += owner;
                continue;
            }
            const int count = t_.surface_cells ? gatherCached(b, owner, cached) : gatherCells(b, owner);
            refreshStaleEntries(count);
            if constexpr (kMode == CompositeMode::Add) compositeAdd(count);
            else compositeCoverage(count);
        }
        if (t_.blocks_done) t_.blocks_done->fetch_add(t_.blocks.size() % kControlStride, std::memory_order_relaxed);
        c_.surface_cells += surface_cells_;
        c_.cells_occluded += cells_occluded_;
    }

    // Counts the last kControlStride visits as done; true when the render is to stop.
    bool stopRequested() {
        if (t_.blocks_done) t_.blocks_done->fetch_add(kControlStride, std::memory_order_relaxed);
        return t_.cancelled();
    }

    // Counts a table answer that cannot be right (Traversal::answers_*); false when it is not
    // finite, which nothing may draw.
    bool answerLooksRight(const LookupResult& found, const uint8_t* tuple) {
        const Isoplane& p = found.plane;
        if (!std::isfinite(p.normal[0]) || !std::isfinite(p.normal[1]) || !std::isfinite(p.normal[2]) ||
            !std::isfinite(p.area)) {
            t_.answers_nonfinite.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        bool below = false, above = false;
        for (int i = 0; i < 8; ++i) below |= tuple[i] < t_.level, above |= tuple[i] > t_.level;
        const bool explained = found.flags & (kFlagAmbiguous | kFlagHole);
        if (below && above && ((found.flags & kFlagEmpty) || (!explained && !(p.area > 0))))
            t_.answers_contradicting.fetch_add(1, std::memory_order_relaxed);
        return true;
    }

    // Section 5.2: U = N / S; the fragment faces the eye when U.d > 0 and its projected area is
    // A (Sx Sy Sz) |U| (N'.d) = A (Sx Sy Sz) (U.d). Computed once per distinct tuple, then cached
    // beside its colour (intensity_table.h), with the polygon's shape in coverage mode.
    FragmentGeometry geometryOf(const LookupResult& found, const uint8_t* tuple) {
        FragmentGeometry g;
        if (found.flags & kFlagMissing) {
            if (!t_.missing.exchange(true)) {
                std::lock_guard<std::mutex> lock(t_.missing_mutex);
                std::copy(tuple, tuple + 8, t_.missing_tuple.begin());
            }
            g.flags = kIntensityNoArea;
            return g;
        }
        // Which stored entries this image uses.
        const uint64_t bit = uint64_t(1) << (found.entry & 63);
        if (!(t_.entries_touched[found.entry >> 6].fetch_or(bit, std::memory_order_relaxed) & bit))
            ++c_.table_entries;
        const Isoplane& plane = found.plane;
        const float* n = plane.normal;
        if (!answerLooksRight(found, tuple)) {
            g.flags = kIntensityNoArea;
            return g;
        }
        if constexpr (kMode == CompositeMode::Coverage) {
            if (t_.refine >= 0 && !(found.flags & kFlagEmpty) &&
                t_.entry_errors[size_t(found.entry) * t_.entry_error_stride + 2] > t_.refine) {
                // Drawn through its sub-cells, which decide their own facing.
                g.has_shape = true;
                g.shape.refine = 1;
                g.alpha = float(plane.area * t_.area_factor *
                                std::fabs(n[0] * t_.inv_spacing[0] * t_.d[0] + n[1] * t_.inv_spacing[1] * t_.d[1] +
                                          n[2] * t_.inv_spacing[2] * t_.d[2]));
                g.shaded = false;
                return g;
            }
        }
        // A hole's plane misses the cell, but coverage mode places it through the cell's edge
        // crossings (coverage.h), so it is drawn there.
        const bool drawable = plane.area > 0 ||
                              (kMode == CompositeMode::Coverage && (found.flags & kFlagHole) &&
                               n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f);
        if (!drawable) {  // empty, ambiguous, or (with 'add') a hole: nothing to draw
            g.flags = kIntensityNoArea;
            return g;
        }
        const double ux = n[0] * t_.inv_spacing[0], uy = n[1] * t_.inv_spacing[1], uz = n[2] * t_.inv_spacing[2];
        const double ud = ux * t_.d[0] + uy * t_.d[1] + uz * t_.d[2];
        if (!(ud > 0)) {
            g.flags = kIntensityBackfacing;
            return g;
        }
        const double ulen = std::sqrt(ux * ux + uy * uy + uz * uz);
        g.normal[0] = ux / ulen, g.normal[1] = uy / ulen, g.normal[2] = uz / ulen;
        g.alpha = float(plane.area * t_.area_factor * ud);
        g.shaded = t_.normals == NormalSource::Table;
        if constexpr (kMode == CompositeMode::Coverage) {
            g.has_shape = makeFragmentShape(*t_.coverage_view, n, tuple, t_.level, &g.shape);
            if (!g.has_shape) g.flags = kIntensityNoArea;
        }
        return g;
    }

    // The constants of one block's cell scan, copied out of t_, P_ and this into a local: the
    // byte stores of the tuples may alias any object, so values read through t_, P or this inside
    // the cell loop would be reloaded after each of them.
    struct BlockScan {
        size_t X, Y, XY;
        const T* data;
        const T* end;
        int K, n, W, H, band_lo, band_hi;
        bool fwd_x, fwd_y, fwd_z, occlusion, keep_values, keep_position, separate_values;
        void (*load_values)(const void*, size_t, size_t, size_t, double, float*, float*);
        uint8_t* fin_map;
        size_t fs;
        __m128d step_uv, n_pd;
        __m128i n_max;
        const CellQuantLut* cell_lut;
        IntensityTable* intensity;
        CellWork* work;
        size_t x0, y0, z0;  // the block's first cell
        int nx, ny, nz;     // its cells along each axis
        // Every footprint of the block inside the image and the band, with a pixel to spare
        // against rounding between the rectangle and the markers: no per-cell tests needed.
        bool block_inside;
    };

    // The surface cells a block scan met and those it found occluded, owned by this band.
    struct ScanCounts {
        uint64_t surface_cells = 0, cells_occluded = 0;
    };

    BlockScan blockScan(const BlockVisit& b) {
        BlockScan s;
        s.X = t_.dims[0], s.Y = t_.dims[1], s.XY = s.X * s.Y;
        s.data = data_;
        s.end = data_ + s.XY * t_.dims[2];
        const CellProjection& P = P_;
        s.K = P.K, s.n = P.n, s.W = W_, s.H = H_, s.band_lo = band_lo_, s.band_hi = band_hi_;
        s.fwd_x = t_.d[0] >= 0, s.fwd_y = t_.d[1] >= 0, s.fwd_z = t_.d[2] >= 0;
        s.occlusion = occlusion_;
        s.keep_values = t_.normals != NormalSource::Table || kMode == CompositeMode::Coverage;
        s.keep_position = t_.normals == NormalSource::Central;
        s.separate_values = t_.values != nullptr;
        s.load_values = separate_.values;
        s.fin_map = fin_map_;
        s.fs = t_.finished_stride;
        s.step_uv = _mm_setr_pd(P.step[0][0], P.step[0][1]);
        s.n_pd = _mm_set1_pd(double(s.n));
        s.n_max = _mm_set1_epi32(s.n - 1);
        s.cell_lut = t_.cell_lut;
        s.intensity = t_.intensity;
        s.work = work_.data();
        const std::array<size_t, 3>& co = t_.cell_origin;
        s.x0 = co[0] + size_t(b.bx) * kBlockCells, s.y0 = co[1] + size_t(b.by) * kBlockCells,
        s.z0 = co[2] + size_t(b.bz) * kBlockCells;
        s.nx = int(std::min<size_t>(kBlockCells, t_.cell_end[0] - s.x0));
        s.ny = int(std::min<size_t>(kBlockCells, t_.cell_end[1] - s.y0));
        s.nz = int(std::min<size_t>(kBlockCells, t_.cell_end[2] - s.z0));
        s.block_inside = b.col0 >= 1 && b.col1 <= s.W - 2 && b.row0 >= s.band_lo + 1 && b.row1 <= s.band_hi - 2;
        return s;
    }

    // The above-bits of the block's (ny + 1) x (nz + 1) sample rows, [z - z0][y - y0], each read
    // once: a cell row's four sample rows are shared with its neighbours'.
    using BlockAbove = uint32_t[kBlockCells + 1][kBlockCells + 1];
    void blockAbove(const BlockScan& s, BlockAbove& above) const {
        for (int lz = 0; lz <= s.nz; ++lz)
            for (int ly = 0; ly <= s.ny; ++ly)
                above[lz][ly] = rowAbove(t_, s.data + s.x0 + s.X * ((s.y0 + ly) + s.Y * (s.z0 + lz)), s.nx + 1, s.end);
    }

    // The block's surface cells in traversal order, minus those the finished-pixel map proves
    // occluded: quantized, their intensity slots located (and prefetched). Returns their number.
    int gatherCells(const BlockVisit& b, bool owner) {
        const BlockScan s = enterBlock(b, owner);
        BlockAbove above;
        blockAbove(s, above);
        ScanCounts counts;
        int count = 0;
        forRowsInOrder(s, [&](int ly, int lz) {
            const uint32_t mask =
                cellMask(above[lz][ly], above[lz + 1][ly], above[lz][ly + 1], above[lz + 1][ly + 1], s.nx);
            if (mask != 0) count = gatherRow(s, s.y0 + ly, s.z0 + lz, mask, count, counts);
        });
        surface_cells_ += counts.surface_cells;
        cells_occluded_ += counts.cells_occluded;
        return count;
    }

    // The block's scan constants; the block counted as entered by the band that owns it.
    BlockScan enterBlock(const BlockVisit& b, bool owner) {
        const BlockScan s = blockScan(b);
        if (owner) {
            c_.cells_visited += uint64_t(s.nx) * s.ny * s.nz;
            ++c_.blocks_visited;
        }
        return s;
    }

    // f(ly, lz) for the block's cell rows in traversal order: z outer, y inner, each rising when
    // d's component is >= 0 (traversal.h); the cells of a row follow in x, likewise.
    template <class F>
    static void forRowsInOrder(const BlockScan& s, F&& f) {
        for (int zi = 0; zi < s.nz; ++zi) {
            const int lz = s.fwd_z ? zi : s.nz - 1 - zi;
            for (int yi = 0; yi < s.ny; ++yi) f(s.fwd_y ? yi : s.ny - 1 - yi, lz);
        }
    }

    // The four sample rows of cell row (y, z) of the block.
    Rows<T> rowsAt(const BlockScan& s, size_t y, size_t z) const {
        Rows<T> rows;
        rows.p00 = s.data + s.x0 + s.X * (y + s.Y * z);
        rows.p01 = rows.p00 + s.XY;
        rows.p10 = rows.p00 + s.X;
        rows.p11 = rows.p10 + s.XY;
        return rows;
    }

    // The marker of the block's first cell in cell row (y, z), u and v. From the cell's position
    // in the whole volume: a part renders its cells at the same pixels and sub-pixel positions,
    // bit for bit, as the whole volume does.
    __m128d rowMarker(const BlockScan& s, size_t y, size_t z) const {
        const CellProjection& P = P_;
        const std::array<size_t, 3>& g = t_.global_origin;
        const double mu = P.marker0[0] + double(y + g[1]) * P.step[1][0] + double(z + g[2]) * P.step[2][0] +
                          double(s.x0 + g[0]) * P.step[0][0];
        const double mv = P.marker0[1] + double(y + g[1]) * P.step[1][1] + double(z + g[2]) * P.step[2][1] +
                          double(s.x0 + g[0]) * P.step[0][1];
        return _mm_setr_pd(mu, mv);
    }

    // Cell i of a row whose first marker is m_uv: its footprint, sub-pixel position, band
    // ownership and (coverage) exact sub-pixel position in w. False when the footprint misses the
    // band, or when the cell is occluded (counted).
    bool placeCell(const BlockScan& s, __m128d m_uv, int i, CellWork& w, ScanCounts& counts) const {
        // The marker (cu, cv) = (mu, mv) + i (step_u, step_v), its pixel and sub-pixel
        // position, for u and v at once; the same operations as in scalar form.
        const __m128d c_uv = _mm_add_pd(m_uv, _mm_mul_pd(_mm_set1_pd(double(i)), s.step_uv));
        const __m128d f_uv = _mm_floor_pd(c_uv);
        const __m128i fi = _mm_cvttpd_epi32(f_uv);
        const __m128d frac_uv = _mm_sub_pd(c_uv, f_uv);
        const __m128i si = _mm_min_epi32(_mm_cvttpd_epi32(_mm_mul_pd(frac_uv, s.n_pd)), s.n_max);
        const int fu = _mm_cvtsi128_si32(fi), fv = _mm_extract_epi32(fi, 1);
        bool own = true, inside = true;
        if (!s.block_inside) {
            if (fv + s.K <= s.band_lo || fv >= s.band_hi) return false;  // footprint outside the band
            const int own_row = std::clamp(fv, 0, s.H - 1);
            own = own_row >= s.band_lo && own_row < s.band_hi;
            // Whether the footprint lies within the image and the band: only then may
            // pixels be read and written without checks.
            inside = fu >= 0 && fu + s.K <= s.W && fv >= s.band_lo && fv + s.K <= s.band_hi;
        }
        counts.surface_cells += own;
        w.fu = fu, w.fv = fv, w.own = own;
        w.sx = uint8_t(_mm_cvtsi128_si32(si));
        w.sy = uint8_t(_mm_extract_epi32(si, 1));
        w.inside = inside;
        if (s.occlusion && w.inside && footprintFinished(s, w)) {
            counts.cells_occluded += own;
            return false;
        }
        if constexpr (kMode == CompositeMode::Coverage) {
            w.frac_u = float(_mm_cvtsd_f64(frac_uv));
            w.frac_v = float(_mm_cvtsd_f64(_mm_unpackhi_pd(frac_uv, frac_uv)));
        }
        return true;
    }

    // The surface cells of cell row (y, z) of the block, those of mask, appended to the work list
    // from position count in traversal order. Returns the new count.
    int gatherRow(const BlockScan& s, size_t y, size_t z, uint32_t mask, int count, ScanCounts& counts) {
        const Rows<T> rows = rowsAt(s, y, z);
        const __m128d m_uv = rowMarker(s, y, z);
        while (mask) {
            const int i = takeNextCell(mask, s.fwd_x);
            CellWork& w = s.work[count];
            if (!placeCell(s, m_uv, i, w, counts)) continue;
            ++count;
            if (s.keep_position) w.x = uint32_t(s.x0 + size_t(i)), w.y = uint32_t(y), w.z = uint32_t(z);
            keepValues(s, rows, i, w);
            quantizeTuple(s, rows, i, w.q);
            w.slot = s.intensity->locate(w.q);
        }
        return count;
    }

    // The kept cells of block b, or nullptr when it holds none.
    const SurfaceCells::Block* cachedBlock(const BlockVisit& b) const {
        const SurfaceCells& cells = *t_.surface_cells;
        const std::array<size_t, 3>& nb = cells.blocks_per_axis;
        const int32_t k = cells.block_index[b.bx + nb[0] * (b.by + nb[1] * size_t(b.bz))];
        return k >= 0 ? &cells.blocks[size_t(k)] : nullptr;
    }

    // gatherCells from the surface-cell cache: the block's cells read from cached (nullptr: the
    // block holds none) in the same order, with their tuples, offsets and normals.
    int gatherCached(const BlockVisit& b, bool owner, const SurfaceCells::Block* cached) {
        const BlockScan s = enterBlock(b, owner);
        if (!cached) return 0;
        // The arrays in locals: the stores into the work list may alias anything read through
        // t_ or cells, which would otherwise be reloaded for every cell.
        const SurfaceCells& cells = *t_.surface_cells;
        const uint8_t* const xs = cells.x.data();
        const uint32_t* const tuples = cells.tuple.data();
        const std::array<uint8_t, 8>* const distinct = cells.distinct.data();
        const float* const offsets = cells.has_offset ? cells.offset.data() : nullptr;
        const float* const normals = cells.has_normal ? cells.normal.data() : nullptr;
        IntensityTable::Slot* const* const slots = t_.cached_slots;
        ScanCounts counts;
        int count = 0;
        forRowsInOrder(s, [&](int ly, int lz) {
            const int row = ly + kBlockCells * lz;
            const uint32_t begin = cached->first + cached->row_start[row];
            const uint32_t end = cached->first + cached->row_start[row + 1];
            if (begin == end) return;
            const __m128d m_uv = rowMarker(s, s.y0 + size_t(ly), s.z0 + size_t(lz));
            for (uint32_t k = 0; k < end - begin; ++k) {
                const uint32_t c = s.fwd_x ? begin + k : end - 1 - k;
                CellWork& w = s.work[count];
                if (!placeCell(s, m_uv, xs[c], w, counts)) continue;
                ++count;
                const uint32_t tuple = tuples[c];
                w.slot = slots[tuple];
                __builtin_prefetch(w.slot);
                std::memcpy(w.q, distinct[tuple].data(), 8);
                if (offsets) w.offset = offsets[c];
                if (normals) std::memcpy(w.shade, normals + 3 * size_t(c), sizeof w.shade);
            }
        });
        surface_cells_ += counts.surface_cells;
        cells_occluded_ += counts.cells_occluded;
        return count;
    }

    // Cell-level occlusion: whether every pixel the cell can write is finished already, so that it
    // cannot change the image (composite.h, coverage.h); nor will it later, since coverage only
    // grows. Saves the quantization and the table look-up. The centre pixel first: when it is
    // open (the common case on a surface seen for the first time) the others are not read.
    bool footprintFinished(const BlockScan& s, const CellWork& w) const {
        const int K = s.K;
        const size_t fs = s.fs;
        if (!s.fin_map[size_t(w.fv + K / 2) * fs + size_t(w.fu + K / 2)]) return false;
        const uint8_t* f = s.fin_map + size_t(w.fv) * fs + size_t(w.fu);
        bool open = false;
        if (K <= 4) {
            // Four map bytes per row against the footprint row's cover mask.
            const uint32_t* cov = P_.covers(w.sx, w.sy);
            uint32_t missing = 0;
            for (int rr = 0; rr < K; ++rr, f += fs) {
                uint32_t done;
                std::memcpy(&done, f, 4);
                missing |= cov[rr] & ~done;
            }
            open = missing != 0;
        } else if constexpr (kMode == CompositeMode::Add) {
            const float* frac = P_.fractions(w.sx, w.sy);
            for (int rr = 0; rr < K; ++rr, f += fs, frac += K)
                for (int cc = 0; cc < K; ++cc) open |= (frac[cc] > 0) & (f[cc] == 0);
        } else {
            // A dilated polygon may reach any pixel of a large footprint.
            for (int rr = 0; rr < K; ++rr, f += fs)
                for (int cc = 0; cc < K; ++cc) open |= f[cc] == 0;
        }
        return !open;
    }

    // The cell's real samples less its first one (CellWork::value), when its shading or its
    // coverage shape needs them.
    void keepValues(const BlockScan& s, const Rows<T>& rows, int i, CellWork& w) const {
        if (s.keep_values && s.separate_values) {
            s.load_values(t_.values, size_t(rows.p00 - s.data) + size_t(i), s.X, s.XY, t_.iso, w.value, &w.iso);
        } else if (s.keep_values) {
            const T v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                            rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
            relativeValues(v, t_.iso, w.value, &w.iso);
        }
    }

    // The cell's table tuple q: per cell (section 5.1) with kCellQuant, else each sample through
    // the quantization table (section 3).
    void quantizeTuple(const BlockScan& s, const Rows<T>& rows, int i, uint8_t* q) const {
        if constexpr (kCellQuant && std::is_same<T, uint8_t>::value) {
            const uint8_t v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                                  rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
            quantizeCellU8(*s.cell_lut, v, q);
        } else if constexpr (kCellQuant) {
            const double v[8] = {double(rows.p00[i]),     double(rows.p01[i]),
                                 double(rows.p10[i]),     double(rows.p11[i]),
                                 double(rows.p00[i + 1]), double(rows.p01[i + 1]),
                                 double(rows.p10[i + 1]), double(rows.p11[i + 1])};
            quantizeCell(v, t_.iso, t_.level, t_.r, t_.below_max, q);
        } else {
            q[0] = t_.lut[rows.p00[i]], q[1] = t_.lut[rows.p01[i]];
            q[2] = t_.lut[rows.p10[i]], q[3] = t_.lut[rows.p11[i]];
            q[4] = t_.lut[rows.p00[i + 1]], q[5] = t_.lut[rows.p01[i + 1]];
            q[6] = t_.lut[rows.p10[i + 1]], q[7] = t_.lut[rows.p11[i + 1]];
        }
    }

    // A block's cells whose intensity entries are stale in this image (a new view), looked up
    // together before they are drawn (Table::lookupFullBatch overlaps the look-ups' misses).
    // Skipped when the last image's entries were kept, where few are stale.
    void refreshStaleEntries(int count) {
        if (!t_.batch_stale_entries) return;
        computeStaleEntries(
            count, [&](int k) { return work_[size_t(k)].slot; }, [&](int k) { return work_[size_t(k)].q; }, false);
    }

    // The stale entries among n slots (at most work_.size()), slotOf(k) and tupleOf(k) giving the
    // k-th slot and its tuple, looked up in one batch and computed. A tuple met twice is computed
    // once: entryAt() computes only a stale entry. With defer_missing, a tuple the table has no
    // entry for stays stale, for the cell that reaches it to report.
    template <class SlotOf, class TupleOf>
    void computeStaleEntries(int n, SlotOf&& slotOf, TupleOf&& tupleOf, bool defer_missing) {
        IntensityTable* const intensity = t_.intensity;
        int stale = 0;
        for (int k = 0; k < n; ++k) {
            if (intensity->isCurrent(slotOf(k))) continue;
            std::memcpy(&stale_tuples_[8 * size_t(stale)], tupleOf(k), 8);
            stale_cells_[size_t(stale++)] = k;
        }
        if (stale == 0) return;
        t_.table->lookupFullBatch(stale_tuples_.data(), size_t(stale), stale_found_.data());
        for (int m = 0; m < stale; ++m) {
            const LookupResult& found = stale_found_[size_t(m)];
            if (defer_missing && (found.flags & kFlagMissing)) continue;
            float alpha_unused;
            bool computed = false;
            intensity->entryAt(slotOf(stale_cells_[size_t(m)]), &stale_tuples_[8 * size_t(m)], &alpha_unused,
                               [&](const uint8_t* tuple) { return geometryOf(found, tuple); }, &computed);
            c_.distinct_entries += computed;
        }
    }

    // The cell's entry (computed now if stale), counted; false when there is nothing to draw.
    // In coverage mode *alpha is only meaningful once the shape is read (coverage.h).
    bool visibleEntry(const CellWork& w, uint32_t* e, float* alpha) {
        bool computed = false;
        *e = t_.intensity->entryAt(w.slot, w.q, alpha,
                                   [&](const uint8_t* tuple) { return geometryOf(t_.table->lookupFull(tuple), tuple); },
                                   &computed);
        c_.distinct_entries += computed;
        if (*e & kIntensityInvisible) {
            c_.backfacing_cells += w.own && (*e & kIntensityBackfacing);
            return false;
        }
        if constexpr (kMode == CompositeMode::Coverage) *alpha = t_.intensity->shape(w.slot).alpha;
        if (w.own) {
            c_.projected_area += *alpha;
            ++c_.cells_composited;
        }
        return true;
    }

    // The fragment's packed colour: the entry's (table normal) or the shading of the real normal
    // (realNormal; read from the surface-cell cache when it is used).
    uint32_t fragmentColor(const CellWork& w, uint32_t e, const FragmentShape* shape, float rho) {
        if (t_.normals == NormalSource::Table) return e;
        if (t_.surface_cells) {
            if (w.shade[0] == 0 && w.shade[1] == 0 && w.shade[2] == 0) return e;
            return t_.normal_shading->color(w.shade[0], w.shade[1], w.shade[2]);
        }
        float n[3];
        if (!realNormal(w, shape ? shape->normal : nullptr, rho, n)) return e;
        return t_.normal_shading->color(n[0], n[1], n[2]);
    }

    // The outward normal in world orientation of the real samples' gradient (central differences
    // or trilinear) at the fragment: the point of the plane plane_normal.x = rho nearest the
    // cell's centre with a plane, else the centre. Where the gradient vanishes (a saddle's centre)
    // or is not finite (infinite samples), the table's normal; false when that is 0 too (then the
    // entry's colour is used).
    bool realNormal(const CellWork& w, const float* plane_normal, float rho, float out[3]) {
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
            // (Rare: one more look-up.) U = N / S, as in geometryOf.
            const LookupResult found = t_.table->lookupFull(w.q);
            const float* n = found.plane.normal;
            nx = -n[0] * float(t_.inv_spacing[0]), ny = -n[1] * float(t_.inv_spacing[1]), nz = -n[2] * float(t_.inv_spacing[2]);
            if (nx == 0 && ny == 0 && nz == 0) return false;
        }
        out[0] = nx, out[1] = ny, out[2] = nz;
        return true;
    }

    // Central differences of the real samples (the volume's, also beside a quantized copy).
    void centralGradient(const CellWork& w, const float p[3], float g[3]) {
        if (t_.values) separate_.central(t_.values, t_.dims, w.x, w.y, w.z, p, g);
        else centralDifferenceAt(data_, t_.dims, w.x, w.y, w.z, p, g);
    }

    // The paper's operator: the fragment's projected area spread over the cell's footprint by the
    // cell projection table, each share composited with 'add' (composite.h).
    void compositeAdd(int count) {
        const CellProjection& P = P_;
        const int K = P.K, W = W_, band_lo = band_lo_, band_hi = band_hi_;
        const size_t stride = size_t(W) * 4, fs = t_.finished_stride;
        float* const pixels = pixels_;
        uint8_t* const fin_map = fin_map_;
        // Composite the block's surface cells in traversal order; their table slots were
        // prefetched above, so the misses of one block overlap instead of queueing.
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[k];
            const int fu = w.fu, fv = w.fv;
            float alpha_total = 0;
            uint32_t e;
            if (!visibleEntry(w, &e, &alpha_total)) continue;
            if (t_.audit_occlusion) {  // before drawing: does one covered pixel still take light?
                const float* frac_audit = P.fractions(w.sx, w.sy);
                bool open = false;
                for (int rr = 0; rr < K; ++rr)
                    for (int cc = 0; cc < K; ++cc) {
                        const int row = fv + rr, col = fu + cc;
                        if (row < band_lo || row >= band_hi || col < 0 || col >= W || !(frac_audit[rr * K + cc] > 0)) continue;
                        open |= pixels[(size_t(row) * W + size_t(col)) * 4 + 3] < kFinishedAlpha;
                    }
                c_.cells_changing += open;
            }
            const uint32_t color = fragmentColor(w, e, nullptr, 0.0f);
            const __m128 rgb1 = unpackColor(color);
            const float* frac = P.fractions(w.sx, w.sy);
            if (w.inside && !log_) {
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
                    const float b = std::min(alpha_total * f, 1.0f);
                    // A finished pixel takes no more light here nor behind anything in front.
                    if (log_ && line[4 * col + 3] < kFinishedAlpha)
                        log_->push_back({uint32_t(size_t(row) * size_t(W) + size_t(col)), color, floatBits(b)});
                    const int done = compositeAdd4(line + 4 * col, rgb1, b);
                    if (fin_map) fin_map[size_t(row) * fs + size_t(col)] = uint8_t(done);
                }
            }
        }
    }

    // Unites the masks of the fragment n.x = rho (shape, marker position fu, fv) with those of the
    // pixels in the image and the band (a finished pixel is full, so its mask adds nothing); the
    // sub-samples it adds take the packed colour colorOf() returns. With eager, the colour is asked
    // for first and each pixel is written without a branch on its mask; else only once a mask adds
    // a sub-sample (most fragments behind the front surface add none, and shading may need a
    // gradient). Returns whether a pixel changed.
    template <class ColorOf>
    bool uniteFragment(const CellWork& w, const CoverageView& view, const FragmentShape& shape, float rho, float fu,
                       float fv, bool eager, ColorOf&& colorOf) {
        const int clip[4] = {-w.fu, W_ - 1 - w.fu, band_lo_ - w.fv, band_hi_ - 1 - w.fv};
        int rect[4];
        uint32_t any_added = 0;
        bool have_color = eager;
        uint32_t color = eager ? colorOf() : 0;
        __m128 rgb1 = unpackColor(color);
        forFragmentMasks(view, shape, rho, P_.K, fu, fv, clip, rect, [&](int rr, int cc, uint32_t m) {
            const size_t p = size_t(w.fv + rr) * size_t(W_) + size_t(w.fu + cc);
            const uint32_t had = t_.coverage[p], added = m & ~had;
            any_added |= added;
            if (!have_color) {
                if (!added) return;
                color = colorOf();
                rgb1 = unpackColor(color);
                have_color = true;
            }
            if (log_ || !eager) {
                if (added) compositeSubsamples(p, w.fu + cc, w.fv + rr, had, added, color, rgb1);
                return;
            }
            compositeSubsamplesAlways(p, w.fu + cc, w.fv + rr, had, added, rgb1);
        });
        return any_added != 0;
    }

    // Pixel p = (col, row), whose mask was had: the sub-samples added take the colour.
    void compositeSubsamples(size_t p, int col, int row, uint32_t had, uint32_t added, uint32_t color, __m128 rgb1) {
        const uint32_t now = had | added;
        t_.coverage[p] = uint16_t(now);
        if (log_) log_->push_back({uint32_t(p), color, added});
        // Multiples of 1/16: alpha is exact and reaches exactly 1 with the last bit.
        compositeCoverageShare(pixels_ + 4 * p, rgb1, added, now == kCoverageFull);
        if (now == kCoverageFull && fin_map_) fin_map_[size_t(row) * t_.finished_stride + size_t(col)] = 1;
    }

    // compositeSubsamples without a branch on the mask, which no predictor guesses (no pixel
    // events): a pixel it adds nothing to is written back unchanged (its colour plus 0, its mask,
    // its finished byte).
    void compositeSubsamplesAlways(size_t p, int col, int row, uint32_t had, uint32_t added, __m128 rgb1) {
        const uint32_t now = had | added;
        t_.coverage[p] = uint16_t(now);
        float* px = pixels_ + 4 * p;
        const __m128 share = _mm_set1_ps(float(__builtin_popcount(added)) * (1.0f / 16.0f));
        const __m128 sum = _mm_add_ps(_mm_loadu_ps(px), _mm_mul_ps(rgb1, share));
        const __m128 full = _mm_castsi128_ps(_mm_setr_epi32(0, 0, 0, now == kCoverageFull ? -1 : 0));
        _mm_storeu_ps(px, _mm_blendv_ps(sum, _mm_set1_ps(1.0f), full));
        if (fin_map_) fin_map_[size_t(row) * t_.finished_stride + size_t(col)] |= uint8_t(now == kCoverageFull);
    }

    // Sub-sample coverage (coverage.h): the fragment's polygon masks, united with each pixel's
    // mask; the sub-samples it adds take its colour.
    void compositeCoverage(int count) {
        const CoverageView& view = *t_.coverage_view;
        // The colour first when it is cheap: the entry's, or the shading of a kept normal.
        const bool eager = t_.surface_cells || t_.normals == NormalSource::Table;
        // The block's shapes are spread over the pool: start their loads together.
        for (int k = 0; k < count; ++k) t_.intensity->prefetchShape(work_[k].slot);
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[k];
            float alpha_total = 0;
            uint32_t e;
            if (!visibleEntry(w, &e, &alpha_total)) continue;
            const FragmentShape& shape = t_.intensity->shape(w.slot);
            if (shape.refine) {
                c_.cells_refined += w.own;
                c_.cells_changing += compositeSubcells(w);
                continue;
            }
            const float rho = t_.surface_cells ? w.offset : planeOffset(shape, w.value, w.iso);
            c_.cells_changing += uniteFragment(w, view, shape, rho, w.frac_u, w.frac_v, eager,
                                               [&] { return fragmentColor(w, e, &shape, rho); });
        }
    }

    // Refinement (paper section 7: "subdivide the cell, interpolating interior values as
    // necessary, and recursively apply our surface approximation method to the resulting
    // sub-cells"), one level: the cell's real samples interpolated trilinearly at the 27 points of
    // its 2 x 2 x 2 sub-cells, each sub-cell quantized with its own range (cell mode, section 5.1),
    // looked up and drawn like a cell at half size, the sub-cells in visibility order. Shaded with
    // the sub-cell's gradient. Returns whether a pixel changed.
    bool compositeSubcells(const CellWork& w) {
        const CoverageView& cell_view = *t_.coverage_view;
        const CoverageView& view = *t_.subcell_view;
        const float* v = w.value;
        float lattice[3][3][3];
        for (int ix = 0; ix < 3; ++ix)
            for (int iy = 0; iy < 3; ++iy)
                for (int iz = 0; iz < 3; ++iz) {
                    const float x = 0.5f * ix, y = 0.5f * iy, z = 0.5f * iz;
                    const float c00 = v[0] + (v[4] - v[0]) * x, c01 = v[1] + (v[5] - v[1]) * x;
                    const float c10 = v[2] + (v[6] - v[2]) * x, c11 = v[3] + (v[7] - v[3]) * x;
                    const float c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
                    lattice[ix][iy][iz] = c0 + (c1 - c0) * z;
                }
        const int below_max = int(std::floor(t_.level));
        bool changed = false;
        for (int zi = 0; zi < 2; ++zi)
            for (int yi = 0; yi < 2; ++yi)
                for (int xi = 0; xi < 2; ++xi) {
                    const int ox = t_.d[0] >= 0 ? xi : 1 - xi, oy = t_.d[1] >= 0 ? yi : 1 - yi,
                              oz = t_.d[2] >= 0 ? zi : 1 - zi;
                    float sv[8];
                    double sd[8];
                    bool above = false, below = false;
                    for (int i = 0; i < 8; ++i) {
                        sv[i] = lattice[ox + ((i >> 2) & 1)][oy + ((i >> 1) & 1)][oz + (i & 1)];
                        sd[i] = sv[i];
                        above |= sv[i] > w.iso, below |= !(sv[i] > w.iso);
                    }
                    if (!(above && below)) continue;
                    uint8_t q[8];
                    quantizeCell(sd, w.iso, t_.level, t_.r, below_max, q);
                    const LookupResult found = t_.table->lookupFull(q);
                    if (found.flags & kFlagMissing) {
                        if (!t_.missing.exchange(true)) {
                            std::lock_guard<std::mutex> lock(t_.missing_mutex);
                            std::copy(q, q + 8, t_.missing_tuple.begin());
                        }
                        continue;
                    }
                    const float* n = found.plane.normal;
                    if (!(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f)) continue;
                    const double ne = n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2];
                    if (!(ne > 0)) continue;
                    FragmentShape shape;
                    if (!makeFragmentShape(view, n, q, t_.level, &shape)) continue;
                    float rel[8];
                    for (int i = 0; i < 8; ++i) rel[i] = sv[i] - sv[0];
                    const float rho = planeOffset(shape, rel, w.iso - sv[0]);
                    const std::array<float, 2> shift = subcellShift(cell_view, ox, oy, oz);
                    // Shaded with the sub-cell's gradient at its fragment, in world orientation (the
                    // factor 2 of the sub-cell's units does not change the direction).
                    auto colorOf = [&] {
                        float centre[3], g[3];
                        const float off = rho - 0.5f * (n[0] + n[1] + n[2]);
                        for (int k = 0; k < 3; ++k) centre[k] = std::clamp(0.5f + off * n[k], 0.0f, 1.0f);
                        trilinearGradient(rel, centre, g);
                        float nx = -g[0] * float(t_.inv_spacing[0]), ny = -g[1] * float(t_.inv_spacing[1]),
                              nz = -g[2] * float(t_.inv_spacing[2]);
                        if (t_.normals == NormalSource::Table || (nx == 0 && ny == 0 && nz == 0) ||
                            !std::isfinite(nx + ny + nz))
                            nx = -n[0] * float(t_.inv_spacing[0]), ny = -n[1] * float(t_.inv_spacing[1]),
                            nz = -n[2] * float(t_.inv_spacing[2]);
                        return t_.normal_shading->color(nx, ny, nz);
                    };
                    changed |= uniteFragment(w, view, shape, rho, w.frac_u + shift[0], w.frac_v + shift[1], false, colorOf);
                }
        return changed;
    }

public:
    // The number of surface cells of block b.
    uint32_t countBlock(const BlockVisit& b) {
        const BlockScan s = blockScan(b);
        BlockAbove above;
        blockAbove(s, above);
        uint32_t n = 0;
        for (int lz = 0; lz < s.nz; ++lz)
            for (int ly = 0; ly < s.ny; ++ly)
                n += uint32_t(__builtin_popcount(
                    cellMask(above[lz][ly], above[lz + 1][ly], above[lz][ly + 1], above[lz + 1][ly + 1], s.nx)));
        return n;
    }

    // Writes block b's surface cells to out from block.first on, in rising z, y and x, with what
    // they need that does not depend on the view (surface_cells.h), and block's rows and box.
    void fillBlock(const BlockVisit& b, SurfaceCells& out, LargeArray<std::array<uint8_t, 8>>& tuples,
                   SurfaceCells::Block& block) {
        const BlockScan s = blockScan(b);
        BlockAbove above;
        blockAbove(s, above);
        int count = 0;
        for (int lz = 0; lz < kBlockCells; ++lz)
            for (int ly = 0; ly < kBlockCells; ++ly) {
                block.row_start[ly + kBlockCells * lz] = uint16_t(count);
                if (lz >= s.nz || ly >= s.ny) continue;
                uint32_t mask = cellMask(above[lz][ly], above[lz + 1][ly], above[lz][ly + 1], above[lz + 1][ly + 1], s.nx);
                const size_t y = s.y0 + size_t(ly), z = s.z0 + size_t(lz);
                const Rows<T> rows = rowsAt(s, y, z);
                while (mask) {
                    const int i = takeNextCell(mask, true);
                    CellWork& w = work_[size_t(count)];
                    w.x = uint32_t(s.x0 + size_t(i)), w.y = uint32_t(y), w.z = uint32_t(z);
                    keepValues(s, rows, i, w);
                    quantizeTuple(s, rows, i, w.q);
                    std::memcpy(&stale_tuples_[8 * size_t(count++)], w.q, 8);
                }
            }
        block.row_start[kBlockCells * kBlockCells] = uint16_t(count);
        for (int k = 0; k < 3; ++k) block.facing_lo[k] = HUGE_VAL, block.facing_hi[k] = -HUGE_VAL;
        t_.table->lookupFullBatch(stale_tuples_.data(), size_t(count), stale_found_.data());
        for (int k = 0; k < count; ++k) {
            const CellWork& w = work_[size_t(k)];
            collectCell(w, stale_found_[size_t(k)], out, block.first + uint32_t(k), block);
            std::memcpy(tuples[block.first + uint32_t(k)].data(), w.q, 8);
            out.x[block.first + uint32_t(k)] = uint8_t(w.x - s.x0);
        }
    }

    // The intensity slots of the cached distinct tuples [lo, hi) into slots, with their entries
    // computed for this image, looked up in batches. A tuple the table has no entry for is left
    // stale: a cell that reaches it reports it, as in the scan.
    void prepareEntries(size_t lo, size_t hi, IntensityTable::Slot** slots) {
        const SurfaceCells& cells = *t_.surface_cells;
        for (size_t start = lo; start < hi; start += work_.size()) {
            const int n = int(std::min(work_.size(), hi - start));
            for (int k = 0; k < n; ++k) slots[start + size_t(k)] = t_.intensity->locate(cells.distinct[start + size_t(k)].data());
            computeStaleEntries(
                n, [&](int k) { return slots[start + size_t(k)]; },
                [&](int k) { return cells.distinct[start + size_t(k)].data(); }, true);
        }
    }

private:
    // crossingOffset(n, q, t_.level) through tuple_offsets_; n is the table's normal of q.
    bool tupleOffset(const float n[3], const uint8_t q[8], double* offset) {
        if (tuple_offsets_.empty()) tuple_offsets_.resize(4096);
        uint64_t key;
        std::memcpy(&key, q, 8);
        TupleOffset& memo = tuple_offsets_[size_t((key * 0x9E3779B97F4A7C15ull) >> 52)];
        if (!memo.valid || memo.tuple != key) {
            memo.tuple = key;
            memo.valid = true;
            memo.has_crossing = crossingOffset(n, q, t_.level, &memo.offset);
        }
        *offset = memo.offset;
        return memo.has_crossing;
    }

    // The cell w with table entry found, as cell `index` of out: its tuple, and its offset and
    // normal when the pipeline uses them, computed as the traversal computes them
    // (compositeCoverage, fragmentColor); its U = N / S widens the block's box.
    void collectCell(const CellWork& w, const LookupResult& found, SurfaceCells& out, uint32_t index,
                     SurfaceCells::Block& block) {
        float offset = 0, normal[3] = {0, 0, 0};
        if (found.flags & kFlagMissing) {
            block.always_read = true;
        } else {
            const float* n = found.plane.normal;
            for (int k = 0; k < 3; ++k) {
                const double u = n[k] * t_.inv_spacing[k];
                block.facing_lo[k] = std::min(block.facing_lo[k], u), block.facing_hi[k] = std::max(block.facing_hi[k], u);
            }
            double tuple_offset;
            const bool has_shape = out.has_offset && tupleOffset(n, w.q, &tuple_offset);
            if (has_shape) {
                FragmentShape shape{};
                std::copy(n, n + 3, shape.normal);
                shape.rho = float(tuple_offset);
                offset = planeOffset(shape, w.value, w.iso);
            }
            if (out.has_normal && !realNormal(w, has_shape ? n : nullptr, offset, normal))
                normal[0] = normal[1] = normal[2] = 0;
        }
        if (out.has_offset) out.offset.data()[index] = offset;
        if (out.has_normal) std::copy(normal, normal + 3, out.normal.data() + 3 * size_t(index));
    }

    Traversal& t_;
    BandCounters& c_;
    std::vector<PixelEvent>* const log_;  // every pixel change, when recorded (partial_image.h)
    const CellProjection& P_;
    const T* const data_;
    float* const pixels_;
    const int W_, H_, band_lo_, band_hi_;
    const bool occlusion_;
    uint8_t* const fin_map_;
    const SeparateSamples separate_;
    std::vector<CellWork> work_;
    std::vector<uint8_t> stale_tuples_;
    std::vector<int> stale_cells_;
    std::vector<LookupResult> stale_found_;
    // The collection's crossingOffset results by tuple, direct-mapped: a scene has far fewer
    // distinct tuples than surface cells (the sphere 512: 18 k for 1.09 M).
    struct TupleOffset {
        uint64_t tuple = 0;
        double offset = 0;
        bool valid = false, has_crossing = false;
    };
    std::vector<TupleOffset> tuple_offsets_;
    uint64_t surface_cells_ = 0, cells_occluded_ = 0;
};

// The traversal's sample type T and quantization, as a tag: dispatchSamples calls f with the
// tag that t's data and quantization need.
template <class T, bool kCellQuant>
struct SampleKind {};

template <class F>
void dispatchSamples(const Traversal& t, F&& f) {
    if (!t.cell_quant) return f(SampleKind<uint8_t, false>{});
    switch (t.type) {
        case ScalarType::Int8: return f(SampleKind<int8_t, true>{});
        case ScalarType::UInt8: return f(SampleKind<uint8_t, true>{});
        case ScalarType::Int16: return f(SampleKind<int16_t, true>{});
        case ScalarType::UInt16: return f(SampleKind<uint16_t, true>{});
        case ScalarType::Int32: return f(SampleKind<int32_t, true>{});
        case ScalarType::UInt32: return f(SampleKind<uint32_t, true>{});
        case ScalarType::Float32: return f(SampleKind<float, true>{});
        case ScalarType::Float64: return f(SampleKind<double, true>{});
    }
}

template <class T, bool kCellQuant>
void runBand(SampleKind<T, kCellQuant>, Traversal& t, int row0, int row1, Image& image, BandCounters& c,
             std::vector<PixelEvent>* log) {
    if (t.composite == CompositeMode::Add) BandRun<T, kCellQuant, CompositeMode::Add>(t, row0, row1, image, c, log).run();
    else BandRun<T, kCellQuant, CompositeMode::Coverage>(t, row0, row1, image, c, log).run();
}

// f(run) with the BandRun of t's composite mode for samples of kind, over the whole image.
template <class T, bool kCellQuant, class F>
void withWholeImageRun(SampleKind<T, kCellQuant>, Traversal& t, Image& image, BandCounters& counters, F&& f) {
    if (t.composite == CompositeMode::Add) {
        BandRun<T, kCellQuant, CompositeMode::Add> run(t, 0, t.height, image, counters, nullptr);
        f(run);
    } else {
        BandRun<T, kCellQuant, CompositeMode::Coverage> run(t, 0, t.height, image, counters, nullptr);
        f(run);
    }
}

// f(run, c) for c in [0, chunks) on up to `threads` threads, each with its own whole-image BandRun
// counting into counters[c]: how the surface-cell collection and the kept tuples' entries use the
// traversal's scan and look-ups outside the bands.
template <class F>
void forChunkRuns(Traversal& t, Image& image, size_t chunks, int threads, std::vector<BandCounters>& counters, F&& f) {
    counters.assign(chunks, BandCounters());
    runTasks(chunks, threads, [&](size_t c) {
        dispatchSamples(t, [&](auto kind) {
            withWholeImageRun(kind, t, image, counters[c], [&](auto& run) { f(run, c); });
        });
    });
}

}  // namespace

void traverseBand(Traversal& t, int row0, int row1, Image& image, BandCounters& out, std::vector<PixelEvent>* log) {
    // Counted on the stack: bands' counters sit side by side in memory, and updating them in place
    // from several threads would share their cache lines.
    BandCounters counters;
    if (log) log->clear();
    const int lo = std::max(row0, 0), hi = std::min(row1, image.height);
    if (t.clear_image && hi > lo)
        std::memset(image.pixel(0, lo), 0, size_t(hi - lo) * size_t(image.width) * 4 * sizeof(float));
    if (t.finished && hi > lo) std::memset(t.finished + size_t(lo) * t.finished_stride, 0, size_t(hi - lo) * t.finished_stride);
    if (t.coverage && hi > lo) std::memset(t.coverage + size_t(lo) * size_t(image.width), 0, size_t(hi - lo) * size_t(image.width) * 2);
    dispatchSamples(t, [&](auto kind) { runBand(kind, t, row0, row1, image, counters, log); });
    out = counters;
}

void prepareSurfaceEntries(Traversal& t, Image& image, int threads, std::vector<IntensityTable::Slot*>& slots,
                           BandCounters& counters) {
    const SurfaceCells& cells = *t.surface_cells;
    slots.assign(cells.distinct.size(), nullptr);
    threads = std::max(threads, 1);
    const size_t n = cells.distinct.size(), chunks = std::min(n, size_t(threads) * 4);
    std::vector<BandCounters> parts;
    forChunkRuns(t, image, chunks, threads, parts, [&](auto& run, size_t c) {
        run.prepareEntries(n * c / chunks, n * (c + 1) / chunks, slots.data());
    });
    for (const BandCounters& p : parts) {
        counters.distinct_entries += p.distinct_entries;
        counters.table_entries += p.table_entries;
    }
    t.cached_slots = slots.data();
    t.batch_stale_entries = false;
}

bool collectSurfaceCells(Traversal& t, Image& image, int threads, uint64_t max_cells, SurfaceCells& out) {
    // Two passes over chunks of blocks in parallel: count each block's cells, then write them
    // where the counts place them, so that the arrays are allocated once and first touched by the
    // threads that fill them.
    // The cells are stored in ascending (bz, by, bx) block order, whatever the first view: every
    // view visits the blocks in nested loops over z, y and x, each rising or falling, so that it
    // reads the arrays in runs forward or backward, which the processor's prefetchers follow.
    threads = std::max(threads, 1);
    std::vector<BlockVisit> order = t.blocks;
    std::sort(order.begin(), order.end(), [](const BlockVisit& a, const BlockVisit& b) {
        return std::tie(a.bz, a.by, a.bx) < std::tie(b.bz, b.by, b.bx);
    });
    const size_t blocks = order.size(), chunks = std::min(blocks, size_t(threads) * 8);
    std::vector<BandCounters> unused;
    auto forChunks = [&](auto&& perBlock) {
        forChunkRuns(t, image, chunks, threads, unused, [&](auto& run, size_t c) {
            for (size_t b = blocks * c / chunks; b < blocks * (c + 1) / chunks && !t.cancelled(); ++b) perBlock(run, b);
        });
    };
    std::vector<uint32_t> counts(blocks);
    forChunks([&](auto& run, size_t b) { counts[b] = run.countBlock(order[b]); });
    const uint64_t total = std::accumulate(counts.begin(), counts.end(), uint64_t(0));
    if (total > max_cells || total > UINT32_MAX || t.cancelled()) return false;
    std::vector<int32_t> kept(blocks, -1);
    out.blocks.reserve(size_t(std::count_if(counts.begin(), counts.end(), [](uint32_t n) { return n > 0; })));
    uint32_t first = 0;
    for (size_t b = 0; b < blocks; ++b) {
        if (counts[b] == 0) continue;
        const BlockVisit& v = order[b];
        const std::array<size_t, 3>& nb = out.blocks_per_axis;
        kept[b] = int32_t(out.blocks.size());
        out.block_index[v.bx + nb[0] * (v.by + nb[1] * size_t(v.bz))] = kept[b];
        out.blocks.emplace_back();
        out.blocks.back().first = first;
        first += counts[b];
    }
    LargeArray<std::array<uint8_t, 8>> tuples(total);
    out.x = LargeArray<uint8_t>(total);
    if (out.has_offset) out.offset = LargeArray<float>(total);
    if (out.has_normal) out.normal = LargeArray<float>(3 * total);
    forChunks([&](auto& run, size_t b) {
        if (kept[b] >= 0) run.fillBlock(order[b], out, tuples, out.blocks[size_t(kept[b])]);
    });
    if (t.cancelled()) return false;
    out.indexTuples(tuples);
    return true;
}

}  // namespace isoplane
