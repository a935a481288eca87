// SPDX-License-Identifier: BSD-3-Clause
// One render (Renderer::render, render/renderer.h): builds the frame's plan (render/plan/
// frame_plan.h), brings the caches and buffers the Renderer keeps up to date with it, fills the
// traversal's input from both in one function, and runs the traversal of traversal.cpp on a pool
// of threads, each taking whole bands of image rows. Bands do not share pixels and every band
// composites its pixels' fragments in the one global visibility order, so the image does not
// depend on the number of threads. The rest of the Renderer is in render/renderer.cpp; this part
// lives in render/plan/ because it uses the plan, and render/ itself includes none of its
// subfolders (folders never include each other both ways: tests/structure/check_layers.py).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/parallel.h"
#include "render/intensity_table.h"
#include "render/ops/over_resolve.h"
#include "render/plan/frame_plan.h"
#include "render/renderer.h"
#include "render/scene_refusal.h"
#include "render/schedule.h"
#include "render/stats/render_stats.h"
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

// What the traversal reads or writes besides the plan: the Renderer's caches brought up to date for
// this frame, and this frame's buffers.
struct FrameResources {
    const void* data = nullptr;    // the samples the traversal reads: the volume's or the quantized copy
    const void* values = nullptr;  // the real samples when data is the quantized copy, else nullptr
    ScalarType values_type = ScalarType::UInt8;
    const CellQuantLut* cell_lut = nullptr;
    const Table* table = nullptr;
    IntensityTable* intensity = nullptr;
    bool intensity_reused = false;  // the last image's entries kept (IntensityTable::prepare)
    bool new_tuples = false;        // and this frame's scan is not the last image's (meetsNewTuples)
    NormalShading* normal_shading = nullptr;
    uint8_t* finished = nullptr;
    uint16_t* coverage = nullptr;
    std::atomic<uint64_t>* entries_touched = nullptr;
    RenderControl* control = nullptr;
};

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

// collectSurfaceCells of t's blocks, or for a perspective frame of every block of straddling.
bool collectFrameCells(Traversal& t, const MinMaxBlocks& mb, const StraddlingBlocks* straddling, Image& image,
                       int threads, uint64_t max_cells, SurfaceCells& out) {
    if (!t.perspective) return collectSurfaceCells(t, image, threads, max_cells, out);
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
    // The kept cells are those of every block, and a cut-away removes blocks and cells: not kept.
    if (!opt.keep_surface_cells || !opt.skip || !std::isnan(opt.refine) || !opt.cut.empty() ||
        (t.perspective && !straddling)) {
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

}  // namespace

// What one layer of a scene keeps from frame to frame, as the Renderer keeps for a single surface.
struct LayerCaches {
    std::vector<uint8_t> quantized;
    std::unique_ptr<CellQuantLut> cell_lut;
    std::unique_ptr<IntensityTable> intensity;
    std::unique_ptr<NormalShading> normal_shading;
    std::unique_ptr<SurfaceCells> surface_cells;  // with keep_surface_cells, as the single surface's
    std::vector<uint32_t> colors;  // Traversal::layer_colors, two planes of one per pixel
    std::vector<float> depths;     // Traversal::layer_depths
};

namespace {

// A scene of several layers (RenderOptions::surfaces): what one layer's traversal reads, built as
// a frame of its own isovalue (plan, and its caches brought up to date: samples, intensity table
// and shading in its colour), beside the buffers every layer shares.
struct LayerFrame {
    RenderOptions opt, stored;
    StraddlingBlocks straddling;
    FramePlan plan;
    FrameResources res;
    Traversal t;
    std::vector<IntensityTable::Slot*> cached_slots;  // with kept cells: per distinct tuple
};

// The renderer's state a layered frame reads and the buffers it fills.
struct LayeredScene {
    const Volume& volume;
    const MinMaxBlocks& mb;
    const VolumePart* part;
    const Table& table;
    const RenderOptions& opt;
    int threads;
    std::vector<uint8_t, HugePageAllocator<uint8_t>>& finished;
    std::vector<uint16_t, HugePageAllocator<uint16_t>>& coverage;
    std::vector<std::shared_ptr<LayerCaches>>& caches;
};

// One opaque layer is the single surface at its isovalue, in its colour: the same image bit for bit.
bool isOneOpaqueSurface(const RenderOptions& opt) { return opt.surfaces.size() == 1 && opt.surfaces[0].opacity == 1; }

// Refuses layers whose values cannot be drawn (their combinations: render/scene_refusal.h). Here,
// not in planFrame: each layer's frame is planned with its own single isovalue, its surfaces cleared.
void checkSurfaces(const RenderOptions& opt) {
    if (!std::isnan(opt.iso)) throw Error("--iso and --surface exclude each other: give the isovalues as --surface layers.");
    if (opt.surfaces.size() > size_t(kMaxSurfaceLayers))
        throw Error("at most " + std::to_string(kMaxSurfaceLayers) + " --surface layers, got " +
                    std::to_string(opt.surfaces.size()));
    for (const SurfaceLayer& layer : opt.surfaces) {
        if (!std::isfinite(layer.iso)) throw Error("a --surface isovalue must be a finite number");
        if (!(layer.opacity > 0 && layer.opacity <= 1)) throw Error("a --surface opacity must lie in (0, 1]");
        for (double c : layer.color)
            if (!(c >= 0 && c <= 1)) throw Error("--surface colour components must lie in 0..1");
    }
}

// Refuses layers' values, then what the renderer does not combine, naming the volume.
void refuseScene(const Volume& volume, const RenderOptions& opt, bool part) {
    if (!opt.surfaces.empty()) checkSurfaces(opt);
    if (const std::optional<std::string> why = sceneRefusal(opt, part))
        throw Error(volume.source.empty() ? *why : volume.source + ": " + *why);
}

RenderOptions asSingleSurface(const RenderOptions& opt) {
    RenderOptions one = opt;
    one.iso = opt.surfaces[0].iso;
    one.lighting.surface = opt.surfaces[0].color;
    one.surfaces.clear();
    return one;
}

// Layer frame f for layer (of the scene's options), planned as a frame of its own with 'over'.
// view: the view planned for the scene's first layer (nullptr for that one): every layer shares it.
void planLayer(const LayeredScene& s, const SurfaceLayer& layer, const Image& image, const ViewPlan* view,
               std::atomic<uint64_t>* touched, LayerCaches& caches, LayerFrame& f) {
    f.opt = s.opt;
    f.opt.surfaces.clear();
    f.opt.iso = layer.iso;
    f.opt.lighting.surface = layer.color;
    f.opt.composite = CompositeMode::Over;
    f.stored = inStoredUnits(s.volume, f.opt);
    if (s.opt.skip) f.straddling = findStraddling(s.mb, f.stored.iso);
    FrameInputs in;
    in.volume = &s.volume, in.blocks = &s.mb, in.part = s.part, in.table = &s.table;
    in.options = &f.opt, in.stored = &f.stored, in.iso = f.stored.iso, in.threads = s.threads;
    in.straddling = s.opt.skip ? &f.straddling : nullptr;
    in.image_capacity = image.rgba.capacity();
    in.view = view;
    f.plan = planFrame(in);
    f.res.control = s.opt.control;
    prepareSamples(f.plan.quantization, f.plan.grid, s.volume, caches.quantized, caches.cell_lut, f.res);
    prepareShading(f.plan, s.table, f.opt.lighting, caches.intensity, caches.normal_shading, f.res);
    f.res.entries_touched = touched;
}

// With keep_surface_cells, every layer's traversal reads its layer's kept surface cells (kept
// per layer as for the single surface, collected from the layer's own straddling blocks), or, when
// one layer has too many, every layer scans the volume. The statistics sum the layers'.
void keepLayerCells(const LayeredScene& s, std::vector<std::unique_ptr<LayerFrame>>& frames, Image& image,
                    int threads, RenderStats& st) {
    bool built = false, too_many = false;
    for (size_t L = 0; L < frames.size(); ++L) {
        LayerFrame& f = *frames[L];
        RenderStats layer;
        useSurfaceCells(f.t, s.table, f.opt, s.mb, f.stored.iso, &f.straddling, image, threads,
                        s.caches[L]->surface_cells, layer);
        const std::string kept = layer.surface_cells_kept;
        if (kept == "off") return;
        built |= kept == "built";
        too_many |= kept == "too-many";
        st.surface_cells_s += layer.surface_cells_s;
        st.surface_cells_bytes += layer.surface_cells_bytes;
    }
    st.surface_cells_kept = too_many ? "too-many" : built ? "built" : "reused";
    if (too_many)
        for (const auto& f : frames) f->t.surface_cells = nullptr;
}

// The layers' traversals filled, sharing the image's buffers; the first one's holds the blocks
// straddling any layer and the list of layers. Returns the bands.
BandPlan fillLayers(const LayeredScene& s, std::vector<std::unique_ptr<LayerFrame>>& frames,
                    const std::vector<float>& opacity, Image& image, RenderStats& st) {
    const int n = int(frames.size());
    std::vector<double> isos;
    uint32_t opaque = 0;
    for (int L = 0; L < n; ++L) {
        isos.push_back(frames[size_t(L)]->stored.iso);
        opaque |= uint32_t(opacity[size_t(L)] == 1.0f) << L;
    }
    FramePlan& first = frames[0]->plan;
    const StraddlingBlocks any = findStraddlingAny(s.mb, isos);
    std::vector<BlockVisit> blocks = planBlocks(s.mb, first.view, first.grid, s.opt.skip ? &any : nullptr);
    std::vector<uint32_t> block_layers =
        s.opt.skip ? straddledLayers(s.mb, blocks, isos) : std::vector<uint32_t>(blocks.size(), (1u << n) - 1);
    const BandPlan bands = planBands(blocks, first.view.camera.height, s.threads, s.opt.audit_occlusion);
    BufferPlan buffers = first.buffers;
    buffers.coverage_masks *= 2 * size_t(n);  // a first and a second sheet per layer
    prepareBuffers(buffers, first.view.camera, image, s.finished, s.coverage, frames[0]->res);
    for (int L = 0; L < n; ++L) {
        LayerFrame& f = *frames[size_t(L)];
        f.res.finished = frames[0]->res.finished, f.res.coverage = frames[0]->res.coverage;
        fillTraversal(f.t, f.plan, f.res);
        f.t.clear_image = buffers.reuse_image;
        f.t.layer_index = L, f.t.layer_count = n, f.t.layer_opacity = opacity.data(), f.t.opaque_layers = opaque;
        LayerCaches& caches = *s.caches[size_t(L)];
        const size_t pixels = size_t(image.width) * size_t(image.height);
        caches.colors.resize(2 * pixels), caches.depths.resize(pixels);  // read only where written this frame
        f.t.layer_colors = caches.colors.data(), f.t.layer_depths = caches.depths.data();
        frames[0]->t.layers.push_back(&f.t);
    }
    keepLayerCells(s, frames, image, bands.threads, st);
    frames[0]->t.blocks = std::move(blocks);
    frames[0]->t.block_layers = std::move(block_layers);
    return bands;
}

// The layers' crack-closing resolve (render/ops/over_resolve.h) on the traversed image; its changes
// follow the last band's in *events, after every change the traversal made to any pixel.
void resolveLayers(const std::vector<std::unique_ptr<LayerFrame>>& frames, const std::vector<float>& opacity,
                   Image& image, std::vector<std::vector<PixelEvent>>* events, RenderStats& st) {
    const auto t_resolve = std::chrono::steady_clock::now();
    std::vector<const uint32_t*> colors;
    for (const auto& f : frames) colors.push_back(f->t.layer_colors);
    st.pixels_closed = closeSheetCracks(frames[0]->t.coverage, colors, opacity, image.width, image.height,
                                        closesGaps(frames[0]->plan.view.coverage_view), image.rgba.data(),
                                        events && !events->empty() ? &events->back() : nullptr);
    st.resolve_s = secondsSince(t_resolve);
}

// Renders the scene's layers (checkSurfaces passed, several or translucent) in one pass into
// image, the statistics into st and then *stats_out (when given), the render timed from t_start.
void renderLayers(const LayeredScene& s, Image& image, std::vector<std::vector<PixelEvent>>* events,
                  std::chrono::steady_clock::time_point t_start, RenderStats& st, RenderStats* stats_out) {
    std::vector<SurfaceLayer> layers = s.opt.surfaces;
    std::stable_sort(layers.begin(), layers.end(), [](const SurfaceLayer& a, const SurfaceLayer& b) { return a.iso < b.iso; });
    const TableInfo& info = s.table.info();
    const std::unique_ptr<std::atomic<uint64_t>[]> touched = clearedEntryBits(info.entries);
    std::vector<std::unique_ptr<LayerFrame>> frames;
    std::vector<float> opacity;
    const auto t_setup = std::chrono::steady_clock::now();
    s.caches.resize(layers.size());
    for (const SurfaceLayer& layer : layers) {
        std::shared_ptr<LayerCaches>& caches = s.caches[frames.size()];
        if (!caches) caches = std::make_shared<LayerCaches>();
        frames.push_back(std::make_unique<LayerFrame>());
        planLayer(s, layer, image, frames.size() > 1 ? &frames[0]->plan.view : nullptr, touched.get(), *caches,
                  *frames.back());
        opacity.push_back(float(layer.opacity));
    }
    const BandPlan bands = fillLayers(s, frames, opacity, image, st);
    st.setup_s = secondsSince(t_setup) - st.surface_cells_s;  // the plans, caches and buffers
    Traversal& t = frames[0]->t;
    st.iso = layers[0].iso;
    st.intensity_reused = frames[0]->res.intensity_reused;
    BandCounters entry_counters;
    const auto t_entries = std::chrono::steady_clock::now();
    if (t.surface_cells) {  // then every layer's
        std::vector<Traversal*> kept;
        std::vector<std::vector<IntensityTable::Slot*>*> slots;
        for (const auto& f : frames) kept.push_back(&f->t), slots.push_back(&f->cached_slots);
        prepareSurfaceEntries(kept, image, bands.threads, slots, entry_counters);
    }
    const double entries_s = secondsSince(t_entries);
    if (s.opt.control) s.opt.control->blocks_total.store(uint64_t(bands.bands) * t.blocks.size());
    std::vector<BandCounters> counters = traverseBands(t, bands, image, events, st);
    if (t.cancelled()) throw RenderCancelled();
    st.traverse_s += entries_s;  // the kept cells' intensity entries are part of the traversal
    counters.push_back(entry_counters);
    resolveLayers(frames, opacity, image, events, st);
    for (const auto& f : frames) {
        if (f->t.missing.load()) throwMissingEntry(f->t, info, s.opt);
        st.table_answers_nonfinite += f->t.answers_nonfinite.load();
        st.table_answers_contradicting += f->t.answers_contradicting.load();
    }
    addBandCounters(counters, s.opt.audit_occlusion, &st);
    FramePlan& first = frames[0]->plan;
    first.bands = bands;
    addFrameFigures(s.mb, first, t.blocks.size(), info, *t.intensity, s.opt.skip, st);
    st.render_s = secondsSince(t_start);
    if (stats_out) *stats_out = st;
}

// planFrame with the last frame's view plan lent to planView; this frame's plan then replaces it.
FramePlan planKeepingView(FrameInputs in, std::shared_ptr<ViewPlan>& last_view) {
    in.previous_view = last_view.get();
    FramePlan plan = planFrame(in);
    if (!plan.view.perspective) last_view = std::make_shared<ViewPlan>(plan.view);
    return plan;
}

}  // namespace

void Renderer::render(const Table& table, const RenderOptions& opt, Image& image, RenderStats* stats_out,
                      std::vector<std::vector<PixelEvent>>* events) {
    refuseScene(volume_, opt, has_part_);
    if (isOneOpaqueSurface(opt)) return render(table, asSingleSurface(opt), image, stats_out, events);
    using Clock = std::chrono::steady_clock;
    const auto t_start = Clock::now();
    RenderStats st;

    auto t0 = Clock::now();
    const bool had_blocks = blocks_ != nullptr;
    const int threads = opt.threads > 0 ? opt.threads : defaultThreadCount();
    const MinMaxBlocks& mb = blocks(threads);
    st.blocks_s = had_blocks ? 0.0 : secondsSince(t0);

    const TableInfo& info = table.info();
    // The options speak physical units; the samples, the blocks and the tables stored ones.
    const RenderOptions stored = inStoredUnits(volume_, opt);
    const double iso = std::isnan(stored.iso) ? 0.5 * (mb.data_min + mb.data_max) : stored.iso;
    st.iso = std::isnan(opt.iso) ? volume_.physicalValue(iso) : opt.iso;
    if (opt.control) {
        opt.control->blocks_done.store(0);
        opt.control->blocks_total.store(0);
        if (opt.control->cancel.load(std::memory_order_relaxed)) throw RenderCancelled();
    }

    if (!opt.surfaces.empty())
        return renderLayers({volume_, mb, has_part_ ? &part_ : nullptr, table, opt, threads, finished_, coverage_, layer_caches_},
                            image, events, t_start, st, stats_out);
    // The plan (grid, quantization, view, refinement, blocks, bands, buffers), from the straddling
    // blocks of iso (found once for every view of iso).
    t0 = Clock::now();
    if (opt.skip && (!straddling_ || !(straddling_->iso == iso)))
        straddling_ = std::make_unique<StraddlingBlocks>(findStraddling(mb, iso));
    FrameInputs in;
    in.volume = &volume_, in.blocks = &mb, in.part = has_part_ ? &part_ : nullptr, in.table = &table;
    in.options = &opt, in.stored = &stored, in.iso = iso, in.threads = threads;
    in.straddling = opt.skip ? straddling_.get() : nullptr;
    in.image_capacity = image.rgba.capacity();
    FramePlan plan = planKeepingView(in, last_view_);  // not const: fillTraversal moves its block list
    const double plan_s = secondsSince(t0);

    // The caches and buffers the plan asks for, then the kernel's input from both.
    t0 = Clock::now();
    FrameResources res;
    res.control = opt.control;
    prepareSamples(plan.quantization, plan.grid, volume_, quantized_, cell_lut_, res);
    st.quantize_s = secondsSince(t0);
    t0 = Clock::now();
    prepareShading(plan, table, opt.lighting, intensity_, normal_shading_, res);
    st.intensity_reused = res.intensity_reused;
    const std::unique_ptr<std::atomic<uint64_t>[]> touched = clearedEntryBits(info.entries);
    res.entries_touched = touched.get();
    prepareBuffers(plan.buffers, plan.view.camera, image, finished_, coverage_, res);
    Traversal t;
    fillTraversal(t, plan, res);
    st.setup_s = plan_s + secondsSince(t0);
    useSurfaceCells(t, table, opt, mb, iso, straddling_.get(), image, plan.bands.threads, surface_cells_, st);

    std::vector<IntensityTable::Slot*> cached_slots;
    BandCounters entry_counters;
    const auto t_entries = Clock::now();
    if (t.surface_cells && !t.perspective) prepareSurfaceEntries(t, image, plan.bands.threads, cached_slots, entry_counters);
    const double entries_s = secondsSince(t_entries);
    if (opt.control) opt.control->blocks_total.store(uint64_t(plan.bands.bands) * t.blocks.size());
    std::vector<BandCounters> counters = traverseBands(t, plan.bands, image, events, st);
    if (t.cancelled()) throw RenderCancelled();
    st.traverse_s += entries_s;  // the kept cells' intensity entries are part of the traversal
    counters.push_back(entry_counters);
    const Camera& cam = plan.view.camera;
    if (plan.view.composite == CompositeMode::Coverage) {
        const auto t_resolve = Clock::now();
        st.pixels_closed = closeCoverageCracks(coverage_.data(), cam.width, cam.height, 0, cam.height, image.rgba.data());
        st.resolve_s = secondsSince(t_resolve);
    }
    if (t.missing.load()) throwMissingEntry(t, info, opt);
    addBandCounters(counters, opt.audit_occlusion, &st);
    st.table_answers_nonfinite = t.answers_nonfinite.load();
    st.table_answers_contradicting = t.answers_contradicting.load();
    addFrameFigures(mb, plan, plannedBlocks(t), info, *t.intensity, opt.skip, st);
    st.render_s = secondsSince(t_start);
    if (stats_out) *stats_out = st;
}

CompositeMode effectiveCompositeMode(const RenderOptions& opt) {
    return opt.surfaces.empty() || isOneOpaqueSurface(opt) ? opt.composite : CompositeMode::Over;
}

}  // namespace isoplane
