// SPDX-License-Identifier: BSD-3-Clause
// The shared steps of one render: render/plan/frame_steps.h.
#include "render/plan/frame_steps.h"

#include <algorithm>
#include <ctime>
#include <utility>

#include "common/parallel.h"

namespace isoplane::frame_steps {

double processCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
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

// The samples the plan's quantization reads: the volume itself, or its quantized copy (made for
// this frame); uint8 cell mode's table, kept while the isovalue, level and range stay.
void prepareSamples(const QuantizationPlan& q, const GridPlan& grid, const Volume& volume,
                    std::vector<uint8_t>& quantized, std::unique_ptr<CellQuantLut>& cell_lut, FrameResources& r) {
    if (q.quantized_copy) {
        quantized = quantizeVolume(volume, q.map);
    } else if (q.cell_quant) {
        std::vector<uint8_t>().swap(quantized);
    }
    r.data = q.quantized_copy ? static_cast<const void*>(quantized.data()) : volume.data;
    if (q.quantized_copy && !quantized.empty()) {
        r.values = volume.data;
        r.values_type = volume.type;
    }
    if (q.cell_lut) {
        if (!cell_lut || cell_lut->iso != grid.iso || cell_lut->level != grid.level || cell_lut->r != grid.r)
            cell_lut = std::make_unique<CellQuantLut>(buildCellQuantLut(grid.iso, grid.level, grid.r));
        r.cell_lut = cell_lut.get();
    }
}

// The intensity table for this view and lighting (its entries kept while they, the table and the
// entries' geometry stay) and, for gradient normals or refined sub-cells, the shading of real normals.
void prepareShading(const FramePlan& plan, const Table& table, const Lighting& lighting,
                    std::unique_ptr<IntensityTable>& intensity, std::unique_ptr<NormalShading>& normal_shading,
                    FrameResources& r) {
    const ViewPlan& view = plan.view;
    const int range = table.info().r;
    if (!intensity || intensity->range() != range)
        intensity = std::make_unique<IntensityTable>(range, lighting, view.d);
    if (view.coverage()) intensity->keepShapes();
    r.intensity_reused = intensity->prepare(lighting, view.d, &table, view.coverage(), plan.refinement.refine,
                                            plan.intensity_key);
    r.new_tuples = intensity->meetsNewTuples(scanKey(plan.grid, plan.quantization, plan.cut, r.data));
    if (view.normals != NormalSource::Table || plan.refinement.on) {
        if (!normal_shading) normal_shading = std::make_unique<NormalShading>();
        normal_shading->prepare(lighting, view.d);
        r.normal_shading = normal_shading.get();
    }
    r.table = &table;
    r.intensity = intensity.get();
}

// The image and the per-pixel buffers sized as the plan says (cleared by the bands).
void prepareBuffers(const BufferPlan& b, const Camera& cam, Image& image,
                    std::vector<uint8_t, HugePageAllocator<uint8_t>>& finished,
                    std::vector<uint16_t, HugePageAllocator<uint16_t>>& coverage, FrameResources& r) {
    if (!b.reuse_image) {
        image = Image();
        image.rgba.reserve(b.rgba_reserve);
    }
    image.rgba.resize(b.rgba_floats);
    image.width = cam.width;
    image.height = cam.height;
    if (b.finished_bytes) {
        finished.resize(b.finished_bytes);
        r.finished = finished.data();
    }
    if (b.coverage_masks) {
        coverage.resize(b.coverage_masks);
        r.coverage = coverage.data();
    }
}

// The kernel's input, every field the plan or the resources decide, in one place. The kept surface
// cells and their intensity slots come later: they are collected by a traversal filled here. The
// plan's block list, its one large part, moves into the traversal rather than being copied (a copy
// is a fresh allocation of up to megabytes every frame); the rest of the plan must outlive t.
void fillTraversal(Traversal& t, FramePlan& plan, const FrameResources& r) {
    const GridPlan& g = plan.grid;
    t.dims = g.dims, t.cell_origin = g.cell_origin, t.cell_end = g.cell_end, t.global_origin = g.global_origin;
    t.iso = g.iso, t.level = g.level, t.r = g.r;
    const QuantizationPlan& q = plan.quantization;
    t.cell_quant = q.cell_quant, t.type = q.type, t.below_max = q.below_max, t.threshold_u8 = q.threshold_u8;
    t.lut = q.lut;
    t.cell_lut = r.cell_lut;
    t.data = r.data;
    t.values = r.values, t.values_type = r.values_type;
    const ViewPlan& v = plan.view;
    t.composite = v.composite, t.normals = v.normals;
    t.coverage_view = v.coverage() ? &v.coverage_view : nullptr;
    t.projection = &v.projection;
    t.width = v.camera.width, t.height = v.camera.height;
    t.d = v.d, t.inv_spacing = v.inv_spacing, t.area_factor = v.area_factor;
    t.occlusion = v.occlusion, t.audit_occlusion = v.audit_occlusion;
    const RefinementPlan& rf = plan.refinement;
    if (rf.on) {
        t.subcell_view = &rf.subcell_view;
        t.refine = rf.refine, t.entry_errors = rf.entry_errors, t.entry_error_stride = rf.entry_error_stride;
    }
    t.table = r.table, t.intensity = r.intensity, t.normal_shading = r.normal_shading;
    t.batch_stale_entries = !r.intensity_reused || r.new_tuples;
    t.new_tuples = r.new_tuples;
    t.blocks = std::move(plan.blocks);
    t.perspective = v.perspective ? &plan.perspective : nullptr;
    t.entries_touched = r.entries_touched;
    t.clear_image = plan.buffers.reuse_image;
    t.finished_stride = plan.buffers.finished_stride, t.finished = r.finished;
    t.coverage = r.coverage;
    if (!plan.cut.empty()) {
        t.cut = &plan.cut;
        t.camera = &plan.view.camera;
        t.cap_samples.data = r.values ? r.values : r.data;
        t.cap_samples.type = r.values ? r.values_type : q.type;
        t.cap_samples.dims = g.dims;
        t.cap_samples.iso = g.iso;
        if (!plan.cut.exposed.empty()) t.exposed = plan.cut.exposed.data();
    }
    if (r.control) t.cancel = &r.control->cancel, t.blocks_done = &r.control->blocks_done;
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

// One bit per stored table entry, all clear.
std::unique_ptr<std::atomic<uint64_t>[]> clearedEntryBits(uint64_t entries) {
    const size_t words = size_t((entries + 63) / 64);
    std::unique_ptr<std::atomic<uint64_t>[]> bits(new std::atomic<uint64_t>[words]);
    for (size_t i = 0; i < words; ++i) bits[i].store(0, std::memory_order_relaxed);
    return bits;
}

// Every band traversed on the pool, with its counters (and its pixel events when asked for);
// the wall and CPU time go to st.
std::vector<BandCounters> traverseBands(Traversal& t, const BandPlan& plan, Image& image,
                                        std::vector<std::vector<PixelEvent>>* events, RenderStats& st,
                                        const BandFinish& finish) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuSeconds();
    std::vector<BandCounters> counters(plan.bands);
    if (events) events->resize(size_t(plan.bands));
    // Each worker's own CPU time in its bands: under load the wall time says little about whether
    // the bands kept both threads equally busy, the threads' CPU times do.
    std::vector<double> busy(size_t(taskWorkers(size_t(plan.bands), plan.threads)), 0.0);
    runTasks(size_t(plan.bands), plan.threads, [&](size_t b, int worker) {
        const double c0 = threadCpuSeconds();
        traverseBand(t, plan.bounds[b], plan.bounds[b + 1], image, counters[b], events ? &(*events)[b] : nullptr);
        if (finish) finish(b);
        busy[size_t(worker)] += threadCpuSeconds() - c0;
    });
    st.traverse_s = secondsSince(t0);
    st.traverse_cpu_s = processCpuSeconds() - cpu0;
    st.traverse_busy_max_s = *std::max_element(busy.begin(), busy.end());
    st.traverse_busy_min_s = *std::min_element(busy.begin(), busy.end());
    return counters;
}

// The frame's sizes and totals, beside the bands' counters.
void addFrameFigures(const MinMaxBlocks& mb, const FramePlan& plan, size_t blocks_planned, const TableInfo& info,
                     const IntensityTable& intensity, bool skip, RenderStats& st) {
    st.cells_total = uint64_t(mb.cells[0]) * mb.cells[1] * mb.cells[2];
    st.blocks_total = mb.count();
    st.blocks_cut_away = plan.blocks_cut_away;
    st.blocks_empty = skip ? st.blocks_total - blocks_planned - plan.blocks_cut_away : 0;
    st.table_entries = info.entries;
    st.intensity_pages = intensity.pagesAllocated();
    st.intensity_page_slots = intensity.pageCount();
    st.width = plan.view.camera.width;
    st.height = plan.view.camera.height;
    st.footprint = plan.view.projection.K;
    st.threads = plan.bands.threads;
    st.bands = plan.bands.bands;
}

// The blocks t visits: a perspective frame may visit a block as several consecutive boxes.
size_t plannedBlocks(const Traversal& t) {
    if (!t.perspective) return t.blocks.size();
    size_t n = 0;
    for (size_t k = 0; k < t.blocks.size(); ++k) {
        const BlockVisit &b = t.blocks[k], *prev = k ? &t.blocks[k - 1] : nullptr;
        n += !prev || prev->bx != b.bx || prev->by != b.by || prev->bz != b.bz;
    }
    return n;
}

// collectSurfaceCells of t's blocks, or for a perspective frame or a cut-away's (whose blocks are
// a part of those straddling) of every block of straddling.
bool collectFrameCells(Traversal& t, const MinMaxBlocks& mb, const StraddlingBlocks* straddling, Image& image,
                       int threads, uint64_t max_cells, SurfaceCells& out) {
    if (!t.perspective && !t.cut) return collectSurfaceCells(t, image, threads, max_cells, out);
    std::vector<BlockVisit> visits = perspectiveKeptBlocks(mb, *straddling);
    visits.swap(t.blocks);
    const bool collected = collectSurfaceCells(t, image, threads, max_cells, out);
    visits.swap(t.blocks);
    return collected;
}

// With keep_surface_cells, the surface cells t reads: those kept when they were collected for the
// same isovalue, table and quantization, else collected now. A perspective frame reads them too
// (its boxes' parts of the blocks), but its entries are each box's own: no prepareSurfaceEntries.
void useSurfaceCells(Traversal& t, const Table& table, const RenderOptions& opt, const MinMaxBlocks& mb, double iso,
                     const StraddlingBlocks* straddling, Image& image, int threads,
                     std::unique_ptr<SurfaceCells>& kept, RenderStats& st) {
    // The kept cells are those of every straddling block: a cut-away frame collects them from
    // every such block, not from the ones it draws, and cuts them as it reads them.
    if (!opt.keep_surface_cells || !opt.skip || !std::isnan(opt.refine) || ((t.perspective || t.cut) && !straddling)) {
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
        kept->has_offset = opt.composite == CompositeMode::Coverage || opt.composite == CompositeMode::Over;
        kept->has_normal = opt.normals != NormalSource::Table;
        kept->blocks_per_axis = mb.blocks;
        kept->block_index.assign(mb.count(), -1);
        // Too many: kept without cells, so that this key's next images do not count them again.
        kept->too_many = !collectFrameCells(t, mb, straddling, image, threads, opt.max_kept_surface_cells, *kept);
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

}  // namespace isoplane::frame_steps
