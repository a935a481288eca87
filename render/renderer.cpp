// SPDX-License-Identifier: BSD-3-Clause
// Sets up one render (quantization, camera, tables, block order, bands) and runs the traversal of
// traversal.cpp on a pool of threads, each taking whole bands of image rows. Bands do not share
// pixels and every band composites its pixels' fragments in the one global visibility order, so
// the image does not depend on the number of threads.
#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include "common/parallel.h"
#include "render/intensity_table.h"
#include "render/projection_table.h"
#include "render/schedule.h"
#include "render/surface_cells.h"
#include "render/traversal.h"

namespace isoplane {
namespace {

double processCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string tupleText(const std::array<uint8_t, 8>& v) {
    std::string s;
    for (int i = 0; i < 8; ++i) s += (i ? "," : "") + std::to_string(int(v[i]));
    return s;
}

// Largest integer threshold t with (v > t) == (v > iso) for every integer v in 0..255, clamped to
// -1 (every sample inside) .. 255 (none).
int uint8Threshold(double iso) {
    if (iso < 0) return -1;
    if (iso >= 255) return 255;
    return int(std::floor(iso));
}

}  // namespace

RenderOptions inStoredUnits(const Volume& volume, const RenderOptions& opt) {
    if (!volume.scaled()) return opt;
    RenderOptions s = opt;
    s.iso = volume.storedValue(opt.iso);
    s.window_lo = volume.storedValue(opt.window_lo);
    s.window_hi = volume.storedValue(opt.window_hi);
    s.clamp_step = opt.clamp_step / volume.value_scale;
    return s;
}

namespace {

// Quantization (sections 3 and 5.1): how the traversal turns samples into table tuples. Cell mode
// reads the volume itself (uint8 through a table kept while the isovalue, level and range stay);
// clamp and scale map uint8 samples on the fly and quantize a copy of other types.
void setUpQuantization(Traversal& t, const Volume& volume_, const RenderOptions& opt, const TableInfo& info,
                       const MinMaxBlocks& mb, double iso, std::vector<uint8_t>& quantized_,
                       std::unique_ptr<CellQuantLut>& cell_lut_) {
    if (opt.quant == QuantMode::Cell) {
        makeClampMap(iso, info.level, info.r, 1.0);  // validates r, level and iso
        t.cell_quant = true;
        std::vector<uint8_t>().swap(quantized_);
        t.data = volume_.data;
        t.type = volume_.type;
        t.below_max = int(std::floor(info.level));
        t.threshold_u8 = uint8Threshold(iso);
        if (volume_.type == ScalarType::UInt8) {
            // Kept while the isovalue, level and range stay (a new view does not change it).
            if (!cell_lut_ || cell_lut_->iso != iso || cell_lut_->level != info.level || cell_lut_->r != info.r)
                cell_lut_ = std::make_unique<CellQuantLut>(buildCellQuantLut(iso, info.level, info.r));
            t.cell_lut = cell_lut_.get();
        }
    } else {
        QuantMap map;
        if (opt.quant == QuantMode::Clamp) {
            map = makeClampMap(iso, info.level, info.r, opt.clamp_step);
        } else {
            const double lo = std::isnan(opt.window_lo) ? mb.data_min : opt.window_lo;
            const double hi = std::isnan(opt.window_hi) ? mb.data_max : opt.window_hi;
            map = makeScaleMap(iso, info.level, info.r, lo, hi);
        }
        t.below_max = map.below_max;
        t.type = ScalarType::UInt8;
        if (volume_.type == ScalarType::UInt8) {
            t.lut = buildQuantLut(map);  // applied on the fly: no copy of the volume
            t.data = volume_.data;
            t.threshold_u8 = uint8Threshold(iso);
        } else {
            quantized_ = quantizeVolume(volume_, map);
            for (int v = 0; v < 256; ++v) t.lut[v] = uint8_t(v);
            t.data = quantized_.data();
            t.threshold_u8 = map.below_max;
        }
    }
    if (!quantized_.empty() && t.data == quantized_.data()) {
        t.values = volume_.data;
        t.values_type = volume_.type;
    }
}

// Refinement (paper section 7) needs coverage compositing and the table's entry errors; the
// sub-cells are drawn with a view of half the cell's size.
void setUpRefinement(Traversal& t, const Table& table, const RenderOptions& opt, bool coverage,
                     const CoverageView& coverage_view, int footprint, CoverageView* subcell_view) {
    if (!(opt.refine >= 0) || !std::isfinite(opt.refine))
        throw Error("The refinement bound must be a finite number >= 0, not " + std::to_string(opt.refine) + ".");
    if (!coverage) throw Error("Refinement needs coverage compositing (--composite coverage).");
    if (!table.entryErrors() || table.entryErrorStride() < 3)
        throw Error("The table '" + opt.table_name + "' has no entry-error section, which refinement needs; " +
                    "add it with tableerror TABLE --write OUT.");
    *subcell_view = makeSubcellView(coverage_view, footprint);
    t.subcell_view = subcell_view;
    t.refine = opt.refine;
    t.entry_errors = table.entryErrors();
    t.entry_error_stride = table.entryErrorStride();
}

// The image and the traversal's per-pixel buffers for a cam.width x cam.height frame.
void prepareBuffers(Image& image, const Camera& cam, bool coverage, Traversal& t,
                    std::vector<uint8_t, HugePageAllocator<uint8_t>>& finished_,
                    std::vector<uint16_t, HugePageAllocator<uint16_t>>& coverage_) {
    // A buffer with room enough is reused (a new view changes the size a little) and cleared by the
    // bands, each its own rows, on their threads; a new one comes zeroed from the allocation.
    const size_t samples = size_t(cam.width) * size_t(cam.height) * 4;
    t.clear_image = image.rgba.capacity() >= samples;
    if (t.clear_image) {
        image.width = cam.width;
        image.height = cam.height;
        image.rgba.resize(samples);
    } else {
        // Room for views a little larger than this one, so that turning the view keeps the buffer.
        image = Image();
        image.rgba.reserve(samples + samples / 4);
        image.rgba.resize(samples);
        image.width = cam.width;
        image.height = cam.height;
    }
    if (t.occlusion) {
        t.finished_stride = (size_t(cam.width) + 16 + 15) / 16 * 16;
        finished_.resize(t.finished_stride * size_t(cam.height));  // cleared by the bands
        t.finished = finished_.data();
    }
    if (coverage) {
        coverage_.resize(size_t(cam.width) * size_t(cam.height));  // cleared by the bands
        t.coverage = coverage_.data();
    }
}

// A look-up found no entry: a damaged remap section, or a scene table without the scene's class.
[[noreturn]] void throwMissingEntry(const Traversal& t, const TableInfo& info, const RenderOptions& opt) {
    if (!info.scene_subset)
        throw Error("The table '" + opt.table_name + "' has no valid entry for cell tuple (" +
                    tupleText(t.missing_tuple) + "): its remap section points outside the entries; " +
                    "check the file with tableaudit.");
    throw Error("The table '" + opt.table_name + "' is a scene table without the class of cell tuple (" +
                tupleText(t.missing_tuple) + "), which this volume and isovalue need; rebuild it with " +
                "tablegen --scene for this volume and isovalue, or use the full table.");
}

// The grid the traversal walks: the volume's samples, the cells of the min-max blocks, and for
// a part of a larger volume where its samples sit in the whole.
void setUpGrid(Traversal& t, const Volume& volume, const MinMaxBlocks& mb, const VolumePart* part, double iso,
               const TableInfo& info) {
    t.dims = volume.dims;
    t.cell_origin = mb.origin;
    for (int a = 0; a < 3; ++a) t.cell_end[a] = mb.origin[a] + mb.cells[a];
    if (part) t.global_origin = part->origin;
    t.iso = iso;
    t.level = info.level;
    t.r = info.r;
}

// What an intensity entry's geometry (Traversal's geometryOf) reads besides the tuple, the table,
// the view direction, the lighting and the refinement bound: the image's scale through the area
// factor, whether the entry carries its colour, and with coverage the view's constants its shape
// is made for (which change with the scale and the footprint, not only with the direction).
std::vector<double> intensityGeometryKey(const Traversal& t) {
    std::vector<double> key{t.area_factor, t.normals == NormalSource::Table ? 1.0 : 0.0};
    if (const CoverageView* v = t.coverage_view) {
        for (const auto* a : {&v->a, &v->b, &v->e}) key.insert(key.end(), a->begin(), a->end());
        key.insert(key.end(), v->vertex0.begin(), v->vertex0.end());
        for (const auto& s : v->step) key.insert(key.end(), s.begin(), s.end());
        key.push_back(v->fixed_scale);
        key.push_back(v->dilation);
        for (const auto& c : v->corner) key.insert(key.end(), c.begin(), c.end());
        for (const auto& c : v->corner_screen) key.insert(key.end(), c.begin(), c.end());
    }
    return key;
}

// The intensity table for this view and lighting (kept while they and the entries' geometry stay:
// then its entries are reused) and, for gradient normals or refined sub-cells, the shading of real
// normals. Returns whether the intensity entries were reused. t's view (setUpView) is set.
bool prepareShading(Traversal& t, const Table& table, const RenderOptions& opt, const Camera& cam, bool coverage,
                    bool refine, std::unique_ptr<IntensityTable>& intensity_,
                    std::unique_ptr<NormalShading>& normal_shading_) {
    const int r = table.info().r;
    if (!intensity_ || intensity_->range() != r) intensity_ = std::make_unique<IntensityTable>(r, opt.lighting, cam.d);
    if (coverage) intensity_->keepShapes();
    const bool reused = intensity_->prepare(opt.lighting, cam.d, &table, coverage, t.refine, intensityGeometryKey(t));
    if (opt.normals != NormalSource::Table || refine) {
        if (!normal_shading_) normal_shading_ = std::make_unique<NormalShading>();
        normal_shading_->prepare(opt.lighting, cam.d);
        t.normal_shading = normal_shading_.get();
    }
    t.batch_stale_entries = !reused;
    t.table = &table;
    t.intensity = intensity_.get();
    return reused;
}

// The view's image size, direction and the units of the tables' areas (section 5.2).
void setUpView(Traversal& t, const Camera& cam, const CellProjection& projection, const std::array<double, 3>& spacing,
               const RenderOptions& opt) {
    t.projection = &projection;
    t.width = cam.width;
    t.height = cam.height;
    t.d = cam.d;
    for (int a = 0; a < 3; ++a) t.inv_spacing[a] = 1.0 / spacing[a];
    t.area_factor = spacing[0] * spacing[1] * spacing[2] / (cam.pixel_size * cam.pixel_size);
    t.occlusion = opt.skip && opt.occlusion;
    t.audit_occlusion = opt.audit_occlusion;
}

// The blocks to visit, front to back: with skipping only those straddling iso (found once for
// every view of iso).
void orderVisibleBlocks(Traversal& t, const MinMaxBlocks& mb, const CellProjection& projection, const Camera& cam,
                        const RenderOptions& opt, double iso, std::unique_ptr<StraddlingBlocks>& straddling_) {
    if (opt.skip && (!straddling_ || !(straddling_->iso == iso)))
        straddling_ = std::make_unique<StraddlingBlocks>(findStraddling(mb, iso));
    std::array<size_t, 3> first_cell = mb.origin;
    for (int a = 0; a < 3; ++a) first_cell[a] += t.global_origin[a];
    t.blocks = orderBlocks(mb, projection, cam.d, opt.skip ? straddling_.get() : nullptr, first_cell);
}

// One bit per stored table entry, all clear.
std::unique_ptr<std::atomic<uint64_t>[]> clearedEntryBits(uint64_t entries) {
    const size_t words = size_t((entries + 63) / 64);
    std::unique_ptr<std::atomic<uint64_t>[]> bits(new std::atomic<uint64_t>[words]);
    for (size_t i = 0; i < words; ++i) bits[i].store(0, std::memory_order_relaxed);
    return bits;
}

// The bands of image rows and the threads that take them.
struct BandPlan {
    std::vector<int> bounds;  // band b is rows bounds[b] .. bounds[b + 1] - 1
    int bands = 0, threads = 1;
};

BandPlan planBands(const std::vector<BlockVisit>& blocks, int height, const RenderOptions& opt) {
    BandPlan p;
    int threads = opt.threads > 0 ? opt.threads : defaultThreadCount();
    threads = opt.audit_occlusion ? 1 : std::min(threads, 256);
    // Two bands per thread, split by the blocks' work, even it out: more bands draw more cells twice
    // (those on a boundary) for no better balance (docs/design/renderer.md). One band when single-threaded.
    p.bounds = splitBands(blocks, height, threads == 1 ? 1 : 2 * threads);
    p.bands = int(p.bounds.size()) - 1;
    p.threads = std::min(threads, p.bands);
    return p;
}

// Every band traversed on the pool, with its counters (and its pixel events when asked for);
// the wall and CPU time go to st.
std::vector<BandCounters> traverseBands(Traversal& t, const BandPlan& plan, Image& image,
                                        std::vector<std::vector<PixelEvent>>* events, RenderStats& st) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuSeconds();
    std::vector<BandCounters> counters(plan.bands);
    if (events) events->resize(size_t(plan.bands));
    runTasks(size_t(plan.bands), plan.threads, [&](size_t b) {
        traverseBand(t, plan.bounds[b], plan.bounds[b + 1], image, counters[b], events ? &(*events)[b] : nullptr);
    });
    st.traverse_s = secondsSince(t0);
    st.traverse_cpu_s = processCpuSeconds() - cpu0;
    return counters;
}

// The frame's sizes and totals, beside the bands' counters.
void addFrameFigures(const MinMaxBlocks& mb, const Traversal& t, const TableInfo& info, const Camera& cam,
                     const CellProjection& projection, const BandPlan& plan, bool skip, RenderStats& st) {
    st.cells_total = uint64_t(mb.cells[0]) * mb.cells[1] * mb.cells[2];
    st.blocks_total = mb.count();
    st.blocks_empty = skip ? st.blocks_total - t.blocks.size() : 0;
    st.table_entries = info.entries;
    st.intensity_pages = t.intensity->pagesAllocated();
    st.intensity_page_slots = t.intensity->pageCount();
    st.width = cam.width;
    st.height = cam.height;
    st.footprint = projection.K;
    st.threads = plan.threads;
    st.bands = plan.bands;
}

// With keep_surface_cells, the surface cells t reads: those kept when they were collected for the
// same isovalue, table and quantization, else collected now.
void useSurfaceCells(Traversal& t, const Table& table, const RenderOptions& opt, const MinMaxBlocks& mb, double iso,
                     Image& image, int threads, std::unique_ptr<SurfaceCells>& kept, RenderStats& st) {
    if (!opt.keep_surface_cells || !opt.skip || !std::isnan(opt.refine)) {
        kept.reset();
        return;
    }
    SurfaceCellsKey key;
    key.iso = iso, key.table = &table, key.r = t.r, key.level = t.level, key.quant = opt.quant;
    if (opt.quant != QuantMode::Cell)
        key.clamp_step = opt.clamp_step, key.window_lo = opt.window_lo, key.window_hi = opt.window_hi;
    key.composite = uint8_t(opt.composite), key.normals = uint8_t(opt.normals);
    if (kept && kept->key == key) {
        st.surface_cells_kept = "reused";
    } else {
        const auto t0 = std::chrono::steady_clock::now();
        kept.reset();
        kept = std::make_unique<SurfaceCells>();
        kept->key = key;
        kept->has_offset = opt.composite == CompositeMode::Coverage;
        kept->has_normal = opt.normals != NormalSource::Table;
        kept->blocks_per_axis = mb.blocks;
        kept->block_index.assign(mb.count(), -1);
        // Too many: kept without cells, so that this key's next images do not count them again.
        kept->too_many = !collectSurfaceCells(t, image, threads, opt.max_kept_surface_cells, *kept);
        if (t.cancelled()) {
            kept.reset();  // partly collected
            throw RenderCancelled();
        }
        st.surface_cells_s = secondsSince(t0);
        st.surface_cells_kept = "built";
    }
    if (kept->too_many) {
        st.surface_cells_kept = "too-many";
        return;
    }
    st.surface_cells_bytes = kept->bytes();
    t.surface_cells = kept.get();
}

}  // namespace

const char* compositeModeName(CompositeMode m) { return m == CompositeMode::Add ? "add" : "coverage"; }
const char* normalSourceName(NormalSource n) {
    return n == NormalSource::Table ? "table" : n == NormalSource::Gradient ? "gradient" : "central";
}
bool parseCompositeMode(const std::string& name, CompositeMode* out) {
    for (CompositeMode m : {CompositeMode::Add, CompositeMode::Coverage})
        if (name == compositeModeName(m)) return *out = m, true;
    return false;
}
bool parseNormalSource(const std::string& name, NormalSource* out) {
    for (NormalSource n : {NormalSource::Table, NormalSource::Gradient, NormalSource::Central})
        if (name == normalSourceName(n)) return *out = n, true;
    return false;
}

Renderer::Renderer(const Volume& volume) : volume_(volume) {}
Renderer::Renderer(const Volume& volume, const VolumePart& part) : volume_(volume), has_part_(true), part_(part) {
    for (int a = 0; a < 3; ++a) {
        const size_t lo = part.cell_lo[a], hi = part.cell_hi[a], o = part.origin[a];
        if (!(lo < hi && hi < part.full_dims[a] && o <= lo && hi < o + volume.dims[a] &&
              o + volume.dims[a] <= part.full_dims[a]))
            throw Error("The part of '" + volume.source + "' to render does not fit its samples or the whole volume.");
        if (lo % kBlockCells != 0)
            throw Error("The part of '" + volume.source + "' to render does not start on a block boundary.");
    }
}
Renderer::~Renderer() = default;

const MinMaxBlocks& Renderer::blocks(int threads) {
    if (!blocks_) {
        if (has_part_) {
            std::array<size_t, 3> first, cells;
            for (int a = 0; a < 3; ++a)
                first[a] = part_.cell_lo[a] - part_.origin[a], cells[a] = part_.cell_hi[a] - part_.cell_lo[a];
            blocks_ = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume_, first, cells, threads));
        } else {
            blocks_ = std::make_unique<MinMaxBlocks>(buildMinMaxBlocks(volume_, threads));
        }
    }
    return *blocks_;
}

Image Renderer::render(const Table& table, const RenderOptions& opt, RenderStats* stats_out) {
    Image image;
    render(table, opt, image, stats_out);
    return image;
}

void Renderer::render(const Table& table, const RenderOptions& opt, Image& image, RenderStats* stats_out,
                      std::vector<std::vector<PixelEvent>>* events) {
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    RenderStats st;

    auto t0 = Clock::now();
    const bool had_blocks = blocks_ != nullptr;
    const MinMaxBlocks& mb = blocks(opt.threads > 0 ? opt.threads : defaultThreadCount());
    st.blocks_s = had_blocks ? 0.0 : secondsSince(t0);

    const TableInfo& info = table.info();
    // The options speak physical units; the samples, the blocks and the tables stored ones.
    const RenderOptions stored = inStoredUnits(volume_, opt);
    const double iso = std::isnan(stored.iso) ? 0.5 * (mb.data_min + mb.data_max) : stored.iso;
    st.iso = std::isnan(opt.iso) ? volume_.physicalValue(iso) : opt.iso;

    // Quantization (sections 3 and 5.1).
    t0 = Clock::now();
    Traversal t;
    if (opt.control) {
        opt.control->blocks_done.store(0);
        opt.control->blocks_total.store(0);
        t.cancel = &opt.control->cancel;
        t.blocks_done = &opt.control->blocks_done;
        if (t.cancelled()) throw RenderCancelled();
    }
    setUpGrid(t, volume_, mb, has_part_ ? &part_ : nullptr, iso, info);
    setUpQuantization(t, volume_, stored, info, mb, iso, quantized_, cell_lut_);
    st.quantize_s = secondsSince(t0);

    // View, cell projection table, intensity table, block order and bands.
    t0 = Clock::now();
    const Camera cam = makeCamera(opt.view, has_part_ ? part_.full_dims : volume_.dims, volume_.spacing);
    const bool coverage = opt.composite == CompositeMode::Coverage;
    const CellProjection projection = buildCellProjection(
        cam, volume_.spacing, kMarkerSteps, coverage ? coverageFootprintMargin(cam, volume_.spacing) : 0.0);
    CoverageView coverage_view, subcell_view;
    t.composite = opt.composite;
    t.normals = opt.normals;
    if (coverage) {
        coverage_view = makeCoverageView(cam, volume_.spacing, projection);
        t.coverage_view = &coverage_view;
    }
    const bool refine = !std::isnan(opt.refine);
    if (refine) setUpRefinement(t, table, opt, coverage, coverage_view, projection.K, &subcell_view);
    setUpView(t, cam, projection, volume_.spacing, opt);
    st.intensity_reused = prepareShading(t, table, opt, cam, coverage, refine, intensity_, normal_shading_);
    orderVisibleBlocks(t, mb, projection, cam, opt, iso, straddling_);
    const std::unique_ptr<std::atomic<uint64_t>[]> touched = clearedEntryBits(info.entries);
    t.entries_touched = touched.get();
    const BandPlan plan = planBands(t.blocks, cam.height, opt);
    prepareBuffers(image, cam, coverage, t, finished_, coverage_);
    st.setup_s = secondsSince(t0);
    useSurfaceCells(t, table, opt, mb, iso, image, plan.threads, surface_cells_, st);

    std::vector<IntensityTable::Slot*> cached_slots;
    BandCounters entry_counters;
    const auto t_entries = Clock::now();
    if (t.surface_cells) prepareSurfaceEntries(t, image, plan.threads, cached_slots, entry_counters);
    const double entries_s = secondsSince(t_entries);
    if (opt.control) opt.control->blocks_total.store(uint64_t(plan.bands) * t.blocks.size());
    std::vector<BandCounters> counters = traverseBands(t, plan, image, events, st);
    if (t.cancelled()) throw RenderCancelled();
    st.traverse_s += entries_s;  // the kept cells' intensity entries are part of the traversal
    counters.push_back(entry_counters);
    if (coverage) {
        const auto t_resolve = Clock::now();
        st.pixels_closed = closeCoverageCracks(coverage_.data(), cam.width, cam.height, 0, cam.height, image.rgba.data());
        st.resolve_s = secondsSince(t_resolve);
    }
    if (t.missing.load()) throwMissingEntry(t, info, opt);
    addBandCounters(counters, opt.audit_occlusion, &st);
    st.table_answers_nonfinite = t.answers_nonfinite.load();
    st.table_answers_contradicting = t.answers_contradicting.load();
    addFrameFigures(mb, t, info, cam, projection, plan, opt.skip, st);
    st.render_s = secondsSince(t_start);
    if (stats_out) *stats_out = st;
}

}  // namespace isoplane
