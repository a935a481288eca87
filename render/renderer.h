// SPDX-License-Identifier: BSD-3-Clause
// isoplane's renderer: the non-polygonal isosurface renderer of Durkin & Hughes 1994 (sections 3 to
// 5) with empty-space skipping, occlusion culling and threads, and its coverage pipeline beyond the
// paper (render/coverage.h). docs/design/renderer.md
// describes the pipeline, the quantization formulas and the statistics.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "formats/image/image.h"
#include "render/intensity_table.h"
#include "render/minmax_blocks.h"
#include "render/normal_shading.h"
#include "render/quantize.h"
#include "render/shading.h"
#include "render/stats/render_stats.h"
#include "render/camera/camera.h"
#include "render/scene_options.h"
#include "runtime/isoplane.h"

namespace isoplane {

struct StraddlingBlocks;  // render/schedule.h
struct SurfaceCells;      // render/surface_cells.h
struct PixelEvent;        // render/partial_image.h
struct LayerCaches;       // render/plan/render_frame.cpp
struct ViewPlan;          // render/plan/frame_plan.h

// How fragments combine into pixels.
enum class CompositeMode : uint8_t {
    Add = 0,       // the paper's 'add' over the cell's whole projection (sections 4.3, 4.4)
    Coverage = 1,  // 4 x 4 sub-sample masks of the fragment's polygon, united (render/coverage.h)
    Over = 2,      // translucent layers composited per sub-sample front to back (render/ops/over.h)
};
// Where a fragment's shading normal comes from.
enum class NormalSource : uint8_t {
    Table = 0,     // the isoplane table's normal of the quantized tuple (the paper's intensity table)
    Gradient = 1,  // the gradient of the trilinear interpolant of the cell's real samples at the
                   // fragment's centroid, shaded through a per-view table (render/normal_shading.h)
    Central = 2,   // the central differences at the cell's corners, interpolated at the fragment
                   // (render/central_gradient.h): smooth across cells, like VTK's normals
};
// The operators' names (render/ops/operators.h lists them; defined in render/ops/registry.cpp).
const char* compositeModeName(CompositeMode m);  // "add", "coverage", "over"
const char* normalSourceName(NormalSource n);    // "table", "gradient", "central"
bool parseCompositeMode(const std::string& name, CompositeMode* out);
bool parseNormalSource(const std::string& name, NormalSource* out);

// A render watched from another thread (a viewer, the Python module waiting for its render):
// progress to read and a request to stop, both atomic. The renderer resets blocks_done and sets
// blocks_total when its traversal starts, counts block visits over every band as it goes, and
// reads cancel between phases and every few blocks; once cancel is set the render stops within a
// few blocks per band and throws RenderCancelled, leaving the image undefined (the Renderer itself
// stays usable: its next image is the one it would have drawn anyway).
struct RenderControl {
    std::atomic<bool> cancel{false};
    std::atomic<uint64_t> blocks_done{0}, blocks_total{0};
    // The traversal's share done, 0..1 (0 before it starts).
    double fraction() const {
        const uint64_t total = blocks_total.load(std::memory_order_relaxed);
        const uint64_t done = blocks_done.load(std::memory_order_relaxed);
        return total ? std::fmin(1.0, double(done) / double(total)) : 0.0;
    }
};

// What render() throws once RenderControl::cancel is set.
class RenderCancelled : public Error {
public:
    RenderCancelled() : Error("The render was cancelled.") {}
};

// Isovalues, windows and clamp steps are in the volume's physical units (Volume::value_scale and
// value_offset applied: NIfTI scl_slope/scl_inter, DICOM rescale), which are its stored units
// for an unscaled volume.
struct RenderOptions {
    double iso = NAN;                   // NaN: the midpoint of the data range
    QuantMode quant = QuantMode::Cell;
    // The defaults give the smallest image error per millisecond (docs/results/2026-12-12-speed-vs-error.md); Add with
    // Table is the paper's renderer, image for image.
    CompositeMode composite = CompositeMode::Coverage;
    NormalSource normals = NormalSource::Central;
    // Refinement (paper section 7), coverage mode only: cells whose table entry's vector-area
    // error (the table's entry-error section, written by tableerror --write) exceeds refine are
    // drawn as 8 sub-cells. NaN: off.
    double refine = NAN;
    double clamp_step = 1.0;            // clamp mode: data units per quantization step
    double window_lo = NAN, window_hi = NAN;  // scale mode: NaN = the data's min / max
    // Several translucent isosurfaces instead of iso (empty: the one opaque surface at iso).
    std::vector<SurfaceLayer> surfaces;
    Cutaway cut;  // empty: the whole volume
    ViewSpec view;
    Lighting lighting;
    int threads = 0;                    // 0: every core
    bool skip = true;                   // empty-space skipping and occlusion culling
    bool occlusion = true;              // with skip: occlusion culling too (off: for measuring)
    // Count the composited cells that change a pixel (cells_changing): one more read of the
    // footprint per composited cell, and one band (one thread) so that each cell is counted once.
    bool audit_occlusion = false;
    // Keep the surface cells of this isovalue for the next images (render/surface_cells.h): for a
    // sequence of views of one isovalue. The first image with a new isovalue, table, quantization,
    // composite mode or normal source collects them (slower than a plain render); the next images
    // read them instead of the volume, with the same result bit for bit. Costs 5 (paper pipeline)
    // to 21 bytes a surface cell. Ignored with refine or without skip; when off, cells
    // kept before are freed.
    bool keep_surface_cells = false;
    // The most surface cells kept; a surface with more is scanned for every image.
    uint64_t max_kept_surface_cells = uint64_t(1) << 27;  // 2.8 GB with the coverage pipeline
    std::string table_name;             // for messages about the table
    RenderControl* control = nullptr;   // progress and cancellation; nullptr: neither
};

// The options with iso, window_lo/hi and clamp_step in the volume's stored units; `opt` itself
// when the volume is not scaled.
RenderOptions inStoredUnits(const Volume& volume, const RenderOptions& opt);

// Whether render() draws opt's surfaces as layers with 'over': several, or one translucent. One
// opaque --surface is the single surface at its isovalue, in its colour, the same image bit for bit.
bool drawsLayers(const RenderOptions& opt);

// The operator render() composites opt with: 'over' for layered surfaces (several, or one
// translucent; one opaque --surface is drawn as the single surface at its isovalue), else
// opt.composite. What --stats reports as the frame's composite mode.
CompositeMode effectiveCompositeMode(const RenderOptions& opt);

// A part of a larger volume (one brick of a distributed render, docs/design/distributed.md): the Volume
// given to the Renderer holds the samples [origin, origin + its dims) of a volume of full_dims
// samples, and only the cells [cell_lo, cell_hi) (indices in the whole volume) are drawn, with the
// whole volume's camera, at the pixels the whole volume's render gives them. The samples must
// include each drawn cell's corners and, for central-difference normals, one more sample on each
// side where the whole volume has one. cell_lo must be a multiple of kBlockCells on every axis, so
// that the part's blocks are blocks of the whole volume and its cells are drawn in the whole
// render's order restricted to them. Data-dependent defaults (the isovalue, scale mode's window)
// come from the part's samples: a caller gives them explicitly.
struct VolumePart {
    std::array<size_t, 3> full_dims{0, 0, 0};
    std::array<size_t, 3> origin{0, 0, 0};
    std::array<size_t, 3> cell_lo{0, 0, 0}, cell_hi{0, 0, 0};
};

// Renders one volume, keeping its min-max blocks and its intensity table's pages between images.
// The volume must outlive it. One image at a time: render() itself uses the threads.
class Renderer {
public:
    explicit Renderer(const Volume& volume);
    // Throws isoplane::Error when the part does not fit the volume or the rules above.
    Renderer(const Volume& volume, const VolumePart& part);
    ~Renderer();

    // The blocks (built on first use, on up to `threads` threads, in blocks_s of that render).
    const MinMaxBlocks& blocks(int threads = 1);
    // Throws isoplane::Error on a bad option, a table whose range or level cannot be used, or a
    // scene table that lacks a class this view needs.
    Image render(const Table& table, const RenderOptions& options, RenderStats* stats = nullptr);
    // The same, into image: its buffer is reused when it has room (cleared by the render threads),
    // so a sequence of images touches no fresh memory; otherwise it is replaced. With events, also
    // records every change of a pixel (partial_image.h), one list per band of rows, in band order.
    void render(const Table& table, const RenderOptions& options, Image& image, RenderStats* stats = nullptr,
                std::vector<std::vector<PixelEvent>>* events = nullptr);

private:
    // What outlives a frame, and what keys it: a frame's plan (render/plan/frame_plan.h) decides
    // whether each is kept or rebuilt.
    const Volume& volume_;
    bool has_part_ = false;
    VolumePart part_;  // with has_part_
    std::unique_ptr<MinMaxBlocks> blocks_;          // of the volume (or part): built on first use
    std::unique_ptr<StraddlingBlocks> straddling_;  // keyed by the isovalue (stored units; schedule.h)
    // Keyed by the table's range r (rebuilt when it changes); its entries are kept while the
    // lighting, the view direction, the table, the shapes, the refinement bound and the geometry key
    // stay (IntensityTable::prepare).
    std::unique_ptr<IntensityTable> intensity_;
    std::vector<uint8_t> quantized_;  // non-uint8 clamp/scale: the quantized copy, made every frame
    std::unique_ptr<CellQuantLut> cell_lut_;  // uint8 cell mode: keyed by (isovalue, level, r)
    // Per-pixel buffers sized for each frame and cleared by its bands: no content outlives a frame.
    std::vector<uint8_t, HugePageAllocator<uint8_t>> finished_;     // the traversal's finished-pixel map (traversal.h)
    std::vector<uint16_t, HugePageAllocator<uint16_t>> coverage_;   // coverage mode: each pixel's sub-sample mask
    std::unique_ptr<NormalShading> normal_shading_;  // gradient normals: entries kept while lighting and d stay
    // With keep_surface_cells: keyed by SurfaceCellsKey (isovalue, table, r, level, quantization and
    // its map, composite mode, normal source; render/surface_cells.h).
    std::unique_ptr<SurfaceCells> surface_cells_;
    // Translucent layers (RenderOptions::surfaces): each layer's intensity table, shading and
    // samples, kept as the single surface's above are, by ascending isovalue. shared_ptr: the
    // type is complete only where the layers are drawn.
    std::vector<std::shared_ptr<LayerCaches>> layer_caches_;
    // The last single-surface frame's view plan: its projection table serves the next frame of the
    // same camera (planView). shared_ptr: the type is complete only where frames are planned.
    std::shared_ptr<ViewPlan> last_view_;
};

}  // namespace isoplane
