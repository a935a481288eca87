// SPDX-License-Identifier: BSD-3-Clause
// The frame plan's pure functions (render/plan/frame_plan.h).
#include "render/plan/frame_plan.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "render/schedule.h"

namespace isoplane {
namespace {

// Largest integer threshold t with (v > t) == (v > iso) for every integer v in 0..255, clamped to
// -1 (every sample inside) .. 255 (none).
int uint8Threshold(double iso) {
    if (iso < 0) return -1;
    if (iso >= 255) return 255;
    return int(std::floor(iso));
}

// Whether two doubles are the same bits (so -0 differs from 0, and a NaN matches itself).
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <size_t N>
bool sameBits(const std::array<double, N>& a, const std::array<double, N>& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * N) == 0;
}

// Whether a plan made for camera `made_for` serves cam: what buildCellProjection and
// makeCoverageView read is the camera, the spacing and whether fragments are polygons.
bool sameProjection(const ViewPlan& made_for, const Camera& cam, const std::array<double, 3>& spacing, bool coverage) {
    const Camera& c = made_for.camera;
    return !made_for.perspective && made_for.coverage() == coverage && sameBits(made_for.spacing, spacing) &&
           sameBits(c.d, cam.d) && sameBits(c.u, cam.u) && sameBits(c.v, cam.v) && sameBits(c.origin_u, cam.origin_u) &&
           sameBits(c.origin_v, cam.origin_v) && sameBits(c.pixel_size, cam.pixel_size) && c.width == cam.width &&
           c.height == cam.height;
}

}  // namespace

GridPlan planGrid(const Volume& volume, const MinMaxBlocks& mb, const VolumePart* part, double iso,
                  const TableInfo& info) {
    GridPlan g;
    g.dims = volume.dims;
    g.cell_origin = mb.origin;
    for (int a = 0; a < 3; ++a) g.cell_end[a] = mb.origin[a] + mb.cells[a];
    if (part) g.global_origin = part->origin;
    for (int a = 0; a < 3; ++a) g.first_cell[a] = g.cell_origin[a] + g.global_origin[a];
    g.iso = iso;
    g.level = info.level;
    g.r = info.r;
    return g;
}

QuantizationPlan planQuantization(ScalarType volume_type, const RenderOptions& stored, const TableInfo& info,
                                  double data_min, double data_max, double iso) {
    QuantizationPlan q;
    const bool uint8 = volume_type == ScalarType::UInt8;
    if (stored.quant == QuantMode::Cell) {
        makeClampMap(iso, info.level, info.r, 1.0);  // validates r, level and iso
        q.cell_quant = true;
        q.type = volume_type;
        q.below_max = int(std::floor(info.level));
        q.threshold_u8 = uint8Threshold(iso);
        q.cell_lut = uint8;
        return q;
    }
    QuantMap map;
    if (stored.quant == QuantMode::Clamp) {
        map = makeClampMap(iso, info.level, info.r, stored.clamp_step);
    } else {
        const double lo = std::isnan(stored.window_lo) ? data_min : stored.window_lo;
        const double hi = std::isnan(stored.window_hi) ? data_max : stored.window_hi;
        map = makeScaleMap(iso, info.level, info.r, lo, hi);
    }
    q.below_max = map.below_max;
    q.type = ScalarType::UInt8;
    if (uint8) {
        q.lut = buildQuantLut(map);  // applied on the fly: no copy of the volume
        q.threshold_u8 = uint8Threshold(iso);
    } else {
        q.quantized_copy = true;
        q.map = map;
        for (int v = 0; v < 256; ++v) q.lut[size_t(v)] = uint8_t(v);
        q.threshold_u8 = map.below_max;
    }
    return q;
}

ViewPlan planView(const RenderOptions& opt, const std::array<size_t, 3>& full_dims,
                  const std::array<double, 3>& spacing, const ViewPlan* previous) {
    if (opt.view.perspective) return planPerspectiveView(opt, full_dims, spacing);
    ViewPlan v;
    v.camera = makeCamera(opt.view, full_dims, spacing);
    v.composite = opt.composite;
    v.normals = opt.normals;
    v.spacing = spacing;
    const Camera& cam = v.camera;
    if (previous && sameProjection(*previous, cam, spacing, v.coverage())) {
        v.projection = previous->projection;
        v.coverage_view = previous->coverage_view;
    } else {
        const double margin = v.coverage() ? coverageFootprintMargin(cam, spacing) : 0.0;
        v.projection = buildCellProjection(cam, spacing, kMarkerSteps, margin, v.coverage());
        if (v.coverage()) v.coverage_view = makeCoverageView(cam, spacing, v.projection);
    }
    const std::array<double, 3> far{double(full_dims[0]) * spacing[0], double(full_dims[1]) * spacing[1],
                                    double(full_dims[2]) * spacing[2]};
    v.d = viewDirection(cam, {0, 0, 0}, far);
    for (int a = 0; a < 3; ++a) v.inv_spacing[a] = 1.0 / spacing[a];
    v.area_factor = spacing[0] * spacing[1] * spacing[2] / (cam.pixel_size * cam.pixel_size);
    v.occlusion = opt.skip && opt.occlusion;
    v.audit_occlusion = opt.audit_occlusion;
    return v;
}

RefinementPlan planRefinement(const Table& table, const RenderOptions& opt, const ViewPlan& view) {
    RefinementPlan p;
    if (std::isnan(opt.refine)) return p;
    if (!(opt.refine >= 0) || !std::isfinite(opt.refine))
        throw Error("The refinement bound must be a finite number >= 0, not " + std::to_string(opt.refine) + ".");
    if (!table.entryErrors() || table.entryErrorStride() < 3)
        throw Error("The table '" + opt.table_name + "' has no entry-error section, which refinement needs; " +
                    "add it with tableerror TABLE --write OUT.");
    p.on = true;
    p.subcell_view = makeSubcellView(view.coverage_view, view.projection.K);
    p.refine = opt.refine;
    p.entry_errors = table.entryErrors();
    p.entry_error_stride = table.entryErrorStride();
    return p;
}

std::vector<double> intensityGeometryKey(const ViewPlan& view) {
    std::vector<double> key{view.area_factor, view.normals == NormalSource::Table ? 1.0 : 0.0};
    if (view.coverage()) {
        const CoverageView* v = &view.coverage_view;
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

std::vector<uint64_t> scanKey(const GridPlan& g, const QuantizationPlan& q, const KeptRegion& cut,
                              const void* samples) {
    std::vector<uint64_t> key{reinterpret_cast<uintptr_t>(samples), uint64_t(g.r), uint64_t(q.cell_quant),
                              uint64_t(q.type), uint64_t(cut.empty())};
    auto bits = [&key](double x) {
        uint64_t b = 0;
        std::memcpy(&b, &x, 8);
        key.push_back(b);
    };
    bits(g.iso), bits(g.level);
    for (int a = 0; a < 3; ++a) {
        key.insert(key.end(), {g.cell_origin[a], g.cell_end[a], g.global_origin[a]});
        bits(cut.box_lo[a]), bits(cut.box_hi[a]);
    }
    return key;
}

std::vector<BlockVisit> planBlocks(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid,
                                   const StraddlingBlocks* straddling) {
    return orderBlocks(mb, view.projection, visibilityOrder(view.camera), straddling, grid.first_cell);
}

KeptRegion planCut(const RenderOptions& opt, const ViewPlan& view, const std::array<size_t, 3>& full_dims,
                   const std::array<double, 3>& spacing) {
    KeptRegion region = makeKeptRegion(opt.cut, full_dims, spacing);
    if (region.cap) shadeCaps(region, opt.lighting, view.d);
    if (!region.empty()) planEntryFaces(region, view.camera);
    // No ray enters through a cut face when every face the eye sees is the volume's own: then
    // no back side can show, and none is computed.
    if (!region.empty() && !region.cap && !region.faces.empty())
        region.exposed.assign(size_t(view.camera.width) * size_t(view.camera.height), 0);
    return region;
}

size_t cutAwayBlocks(const KeptRegion& region, const GridPlan& grid, std::vector<BlockVisit>& blocks) {
    if (region.empty()) return 0;
    // A block's cells along each axis, and whether the half-spaces along that axis put its layer
    // of blocks beyond the region: decided once per layer, not per block.
    std::array<std::vector<uint8_t>, 3> layer_outside;
    auto range = [&](int a, size_t index, size_t* first, int* count) {
        const size_t local = grid.cell_origin[a] + index * kBlockCells;
        *first = local + grid.global_origin[a];
        *count = int(std::min<size_t>(kBlockCells, grid.cell_end[a] - local));
    };
    for (int a = 0; a < 3; ++a) {
        const size_t layers = (grid.cell_end[a] - grid.cell_origin[a] + kBlockCells - 1) / kBlockCells;
        layer_outside[a].resize(layers);
        for (size_t i = 0; i < layers; ++i) {
            size_t first;
            int count;
            range(a, i, &first, &count);
            layer_outside[a][i] = axisRangeOutside(region, a, first, count);
        }
    }
    const size_t before = blocks.size();
    blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                                [&](const BlockVisit& b) {
                                    const size_t index[3] = {b.bx, b.by, b.bz};
                                    if (layer_outside[0][index[0]] || layer_outside[1][index[1]] ||
                                        layer_outside[2][index[2]])
                                        return true;
                                    size_t first[3];
                                    int count[3];
                                    for (int a = 0; a < 3; ++a) range(a, index[a], &first[a], &count[a]);
                                    return obliqueRangeSide(region, first, count) == BoxSide::Outside;
                                }),
                 blocks.end());
    return before - blocks.size();
}

BandPlan planBands(const std::vector<BlockVisit>& blocks, int height, int threads, bool audit_occlusion) {
    BandPlan p;
    threads = audit_occlusion ? 1 : std::min(threads, 256);
    // Two bands per thread, split by the blocks' work, even it out: more bands draw more cells twice
    // (those on a boundary) for no better balance (docs/design/renderer.md). One band when single-threaded.
    p.bounds = splitBands(blocks, height, threads == 1 ? 1 : 2 * threads);
    p.bands = int(p.bounds.size()) - 1;
    p.threads = std::min(threads, p.bands);
    return p;
}

BufferPlan planBuffers(int width, int height, size_t image_capacity, bool occlusion, bool coverage) {
    BufferPlan b;
    // A buffer with room enough is reused (a new view changes the size a little) and cleared by the
    // bands, each its own rows, on their threads; a new one comes zeroed from the allocation.
    b.rgba_floats = size_t(width) * size_t(height) * 4;
    b.reuse_image = image_capacity >= b.rgba_floats;
    // Room for views a little larger than this one, so that turning the view keeps the buffer.
    b.rgba_reserve = b.reuse_image ? 0 : b.rgba_floats + b.rgba_floats / 4;
    if (occlusion) {
        // >= width + 16, so that a 16-byte read from any column stays in its row.
        b.finished_stride = (size_t(width) + 16 + 15) / 16 * 16;
        b.finished_bytes = b.finished_stride * size_t(height);
    }
    if (coverage) b.coverage_masks = size_t(width) * size_t(height);
    return b;
}

FramePlan planFrame(const FrameInputs& in) {
    const Volume& volume = *in.volume;
    const MinMaxBlocks& mb = *in.blocks;
    const TableInfo& info = in.table->info();
    FramePlan p;
    p.grid = planGrid(volume, mb, in.part, in.iso, info);
    p.quantization = planQuantization(volume.type, *in.stored, info, mb.data_min, mb.data_max, in.iso);
    p.view = in.view ? *in.view
                     : planView(*in.options, in.part ? in.part->full_dims : volume.dims, volume.spacing, in.previous_view);
    p.refinement = planRefinement(*in.table, *in.options, p.view);
    p.intensity_key = intensityGeometryKey(p.view);
    if (p.view.perspective) {
        p.blocks = planPerspectiveBlocks(mb, p.view, p.grid, in.straddling, volume.spacing, p.perspective.visits, &volume);
        p.perspective.camera = p.view.perspective_camera;
        p.perspective.spacing = volume.spacing;
        p.perspective.first_cell = p.grid.first_cell;
        p.perspective.lighting = in.options->lighting;
        const std::array<size_t, 3>& dims = in.part ? in.part->full_dims : volume.dims;
        p.perspective.two_sided = true;
        for (int a = 0; a < 3; ++a) {
            const double e = p.perspective.camera.eye[size_t(a)];
            p.perspective.two_sided &= e >= 0 && e <= double(dims[size_t(a)] - 1) * volume.spacing[size_t(a)];
        }
    } else {
        p.blocks = planBlocks(mb, p.view, p.grid, in.straddling);
    }
    if (!in.options->cut.empty()) {
        try {
            p.cut = planCut(*in.options, p.view, in.part ? in.part->full_dims : volume.dims, volume.spacing);
        } catch (const Error& e) {
            throw Error(volume.source.empty() ? std::string(e.what()) : volume.source + ": " + e.what());
        }
        p.blocks_cut_away = cutAwayBlocks(p.cut, p.grid, p.blocks);
        // The back sides' entries differ from the entries of a frame without them.
        if (!p.cut.exposed.empty()) p.intensity_key.push_back(1);
    }
    p.bands = planBands(p.blocks, p.view.camera.height, in.threads, in.options->audit_occlusion);
    p.buffers = planBuffers(p.view.camera.width, p.view.camera.height, in.image_capacity, p.view.occlusion,
                            p.view.coverage());
    return p;
}

}  // namespace isoplane
