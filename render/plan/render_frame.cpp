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
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/large_array.h"
#include "common/parallel.h"
#include "render/cutaway_see_through.h"
#include "render/intensity_table.h"
#include "render/ops/over_resolve.h"
#include "render/plan/frame_plan.h"
#include "render/plan/frame_steps.h"
#include "render/renderer.h"
#include "render/scene_refusal.h"
#include "render/schedule.h"
#include "render/stats/render_stats.h"
#include "render/surface_cells.h"
#include "render/traversal.h"

namespace isoplane {

using namespace frame_steps;

// What one layer of a scene keeps from frame to frame, as the Renderer keeps for a single surface.
struct LayerCaches {
    std::vector<uint8_t> quantized;
    std::unique_ptr<CellQuantLut> cell_lut;
    std::unique_ptr<IntensityTable> intensity;
    std::unique_ptr<NormalShading> normal_shading;
    std::unique_ptr<SurfaceCells> surface_cells;  // with keep_surface_cells, as the single surface's
    // Traversal::layer_colors (two planes of 4 bytes a pixel) and then Traversal::layer_depths
    // (one plane of floats) in one allocation, which first touches one huge page where three
    // apart touched two: read only where written this frame, so left uninitialized.
    LargeArray<unsigned char> sheets;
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

// One opaque layer is the single surface at its isovalue, in its colour: the same image bit for bit.
bool isOneOpaqueSurface(const RenderOptions& opt) { return !opt.surfaces.empty() && !drawsLayers(opt); }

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
        static_assert(sizeof(uint32_t) == 4 && sizeof(float) == 4, "a sheet plane holds 4 bytes a pixel");
        if (caches.sheets.size() < 12 * pixels) caches.sheets = LargeArray<unsigned char>(12 * pixels);
        f.t.layer_colors = reinterpret_cast<uint32_t*>(caches.sheets.data());
        f.t.layer_depths = reinterpret_cast<float*>(caches.sheets.data() + 8 * pixels);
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

// The crack closing of the rows beside the bands' boundaries (the first and the last row of
// every band), which the bands left: each reads a row of the band beside it. Returns the pixels closed.
uint64_t closeBandEdges(const uint16_t* masks, const Camera& cam, const std::vector<int>& bounds, float* rgba,
                        const OpenSamples* open) {
    uint64_t closed = 0;
    for (size_t b = 0; b + 1 < bounds.size(); ++b) {
        const int lo = bounds[b], hi = bounds[b + 1];
        closed += closeCoverageCracks(masks, cam.width, cam.height, lo, std::min(lo + 1, hi), rgba, open);
        if (hi - 1 > lo) closed += closeCoverageCracks(masks, cam.width, cam.height, hi - 1, hi, rgba, open);
    }
    return closed;
}

// The bands traversed (traverseBands) and, in coverage mode, the image's cracks closed. The crack
// closing reads each pixel's neighbours' masks: a band closes the rows whose neighbours are all
// its own on its thread, the rows beside a boundary wait for the traversal's end.
std::vector<BandCounters> traverseClosingCracks(Traversal& t, const FramePlan& plan, Image& image,
                                                std::vector<std::vector<PixelEvent>>* events, const uint16_t* masks,
                                                RenderStats& st) {
    const Camera& cam = plan.view.camera;
    const bool close_cracks = plan.view.composite == CompositeMode::Coverage;
    std::vector<uint64_t> closed(size_t(plan.bands.bands), 0);
    // A cut's slits are no cracks (render/cutaway_see_through.h).
    std::optional<CutSlits> slits;
    if (t.cut) slits.emplace(*t.cut, t.cap_samples, cam);
    const OpenSamples* open = slits ? &*slits : nullptr;
    const BandFinish close_inner = [&](size_t b) {
        closed[b] = closeCoverageCracks(masks, cam.width, cam.height, plan.bands.bounds[b] + 1, plan.bands.bounds[b + 1] - 1,
                                        image.rgba.data(), open);
    };
    std::vector<BandCounters> counters = traverseBands(t, plan.bands, image, events, st, close_cracks ? close_inner : nullptr);
    if (!close_cracks || t.cancelled()) return counters;
    const auto t_resolve = std::chrono::steady_clock::now();
    st.pixels_closed = closeBandEdges(masks, cam, plan.bands.bounds, image.rgba.data(), open);
    for (uint64_t n : closed) st.pixels_closed += n;
    st.resolve_s = secondsSince(t_resolve);
    return counters;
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
    std::vector<BandCounters> counters = traverseClosingCracks(t, plan, image, events, coverage_.data(), st);
    if (t.cancelled()) throw RenderCancelled();
    st.traverse_s += entries_s;  // the kept cells' intensity entries are part of the traversal
    counters.push_back(entry_counters);
    if (t.missing.load()) throwMissingEntry(t, info, opt);
    addBandCounters(counters, opt.audit_occlusion, &st);
    st.table_answers_nonfinite = t.answers_nonfinite.load();
    st.table_answers_contradicting = t.answers_contradicting.load();
    addFrameFigures(mb, plan, plannedBlocks(t), info, *t.intensity, opt.skip, st);
    st.render_s = secondsSince(t_start);
    if (stats_out) *stats_out = st;
}

bool drawsLayers(const RenderOptions& opt) {
    return !opt.surfaces.empty() && !(opt.surfaces.size() == 1 && opt.surfaces[0].opacity == 1);
}

CompositeMode effectiveCompositeMode(const RenderOptions& opt) {
    return drawsLayers(opt) ? CompositeMode::Over : opt.composite;
}

}  // namespace isoplane
