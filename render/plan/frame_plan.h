// SPDX-License-Identifier: BSD-3-Clause
// The frame plan: what one image's traversal is set up from, computed before anything is drawn.
// Each part comes from a pure function of explicit inputs (the options, the volume's description,
// its min-max blocks, the table, the camera) and is a plain value, so the order in which they are
// built is the order of their inputs: the grid and the quantization need the isovalue; the view
// needs the camera; the refinement needs the view's coverage constants; the intensity table's key
// needs the view and the refinement; the blocks need the view's projection and the grid; the bands
// need the blocks; the buffers need the view's image size. No function here touches a cache or a
// buffer: the Renderer turns the plan into the caches and buffers it keeps (render/renderer.h) and
// fills the kernel's input from both (render/renderer.cpp). docs/design/frame-plan.md explains why.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/volume/volume.h"
#include "render/camera/camera.h"
#include "render/camera/perspective.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"
#include "render/cutaway.h"
#include "render/minmax_blocks.h"
#include "render/quantize.h"
#include "render/renderer.h"
#include "render/traversal.h"
#include "runtime/isoplane.h"

namespace isoplane {

struct StraddlingBlocks;  // render/schedule.h

// The grid the traversal walks: the volume's samples, the cells of the min-max blocks, and for a
// part of a larger volume where its samples sit in the whole.
struct GridPlan {
    std::array<size_t, 3> dims{};           // the samples held
    std::array<size_t, 3> cell_origin{};    // sample index of block (0, 0, 0)'s first cell
    std::array<size_t, 3> cell_end{};       // one past the last cell drawn (sample indices)
    std::array<size_t, 3> global_origin{};  // index in the whole volume of sample (0, 0, 0)
    std::array<size_t, 3> first_cell{};     // cell_origin + global_origin: in the camera's volume
    double iso = 0;                         // stored units
    double level = 0;                       // the table's level
    int r = 8;                              // the table's range
};
// part: nullptr for a whole volume.
GridPlan planGrid(const Volume& volume, const MinMaxBlocks& mb, const VolumePart* part, double iso,
                  const TableInfo& info);

// Quantization (paper sections 3 and 5.1): how the traversal turns samples into table tuples.
struct QuantizationPlan {
    bool cell_quant = false;                // quantize per cell from the real samples (section 5.1)
    ScalarType type = ScalarType::UInt8;    // of the samples the traversal reads
    int below_max = 0;                      // largest q that counts as outside
    int threshold_u8 = 0;                   // uint8 samples read: inside when v > threshold_u8
    std::array<uint8_t, 256> lut{};         // uint8 samples outside cell mode: sample -> q
    bool cell_lut = false;                  // uint8 volume in cell mode: a CellQuantLut of (iso, level, r)
    // A volume that is not uint8, outside cell mode: the traversal reads quantizeVolume(volume,
    // map), and the volume's own samples are the real values (plane offsets, gradient normals).
    bool quantized_copy = false;
    QuantMap map;                           // with quantized_copy
};
// stored: the options in stored units (inStoredUnits). data_min, data_max: the min-max blocks'
// range (scale mode's default window). Throws isoplane::Error for a range, level or isovalue the
// quantization cannot use.
QuantizationPlan planQuantization(ScalarType volume_type, const RenderOptions& stored, const TableInfo& info,
                                  double data_min, double data_max, double iso);

// The view: the camera, its cell projection table and what the kernel derives from them (section 5.2).
struct ViewPlan {
    Camera camera;
    CellProjection projection;  // with the coverage footprint margin in coverage mode
    CompositeMode composite = CompositeMode::Add;
    NormalSource normals = NormalSource::Table;
    CoverageView coverage_view;  // coverage mode only
    // The view direction every block shares (viewDirection over the whole volume): the kernel's
    // single d is the orthographic camera's (render/camera/camera.h, point 4).
    std::array<double, 3> d{};
    std::array<double, 3> inv_spacing{};  // 1 / S per axis
    std::array<double, 3> spacing{};      // S, what projection and coverage_view were made for
    double area_factor = 1;               // Sx Sy Sz / pixel_size^2: table area -> pixels
    bool occlusion = true;                // skip and occlusion
    bool audit_occlusion = false;
    // A perspective view (render/camera/perspective.h): camera holds its image axes and size only,
    // projection and coverage_view are unused (each drawn box has its own).
    bool perspective = false;
    PerspectiveCamera perspective_camera;
    // Fragments are the cell's polygon with sub-sample masks (coverage and 'over').
    bool coverage() const { return composite == CompositeMode::Coverage || composite == CompositeMode::Over; }
};
// full_dims: the whole volume's dims (a part is drawn with the whole volume's camera). Throws
// isoplane::Error for a bad view (makeCamera) or a footprint over 16 x 16 pixels.
// previous: an earlier frame's orthographic plan (or nullptr); when this frame's camera, spacing
// and fragment kind are bit for bit the ones it was made for, its cell projection and coverage view
// are taken instead of built again (a sweep of isovalues keeps its view: the projection table was
// a few million instructions of every new isovalue's frame). The plan is the same either way.
ViewPlan planView(const RenderOptions& opt, const std::array<size_t, 3>& full_dims,
                  const std::array<double, 3>& spacing, const ViewPlan* previous = nullptr);

// planView for a perspective view (opt.view.perspective). Throws isoplane::Error for a bad camera
// (makePerspectiveCamera); what a perspective frame does not draw is refused before any plan
// (render/scene_refusal.h).
ViewPlan planPerspectiveView(const RenderOptions& opt, const std::array<size_t, 3>& full_dims,
                             const std::array<double, 3>& spacing);

// Refinement (paper section 7): cells whose entry's vector-area error exceeds refine are drawn as
// 8 sub-cells with a view of half the cell's size.
struct RefinementPlan {
    bool on = false;
    double refine = -1;  // -1 when off
    const float* entry_errors = nullptr;
    size_t entry_error_stride = 0;
    CoverageView subcell_view;
};
// Off when opt.refine is NaN. Throws isoplane::Error for a bound that is not finite and >= 0 or a
// table without an entry-error section (what refinement does not combine with:
// render/scene_refusal.h).
RefinementPlan planRefinement(const Table& table, const RenderOptions& opt, const ViewPlan& view);

// What an intensity entry's geometry reads besides the tuple, the table, the view direction, the
// lighting and the refinement bound (IntensityTable::prepare's geometry_key): the image's scale
// through the area factor, whether the entry carries its colour, and with coverage the view's
// constants its shape is made for.
std::vector<double> intensityGeometryKey(const ViewPlan& view);

// What decides the tuples a frame's scan meets (IntensityTable::meetsNewTuples): the samples it
// reads, the isovalue, the quantization and the cells drawn (grid, crop box).
std::vector<uint64_t> scanKey(const GridPlan& grid, const QuantizationPlan& q, const KeptRegion& cut,
                              const void* samples);

// The blocks to visit, in the camera's visibility order: only those straddling the isovalue when
// straddling is given (it must be findStraddling(mb, grid.iso)), else every block.
std::vector<BlockVisit> planBlocks(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid,
                                   const StraddlingBlocks* straddling);

// The kept region of opt.cut (render/cutaway.h), its caps shaded and entry faces planned for the
// view, and without a cap its exposure buffer (one mask per pixel). Throws
// isoplane::Error for a cut makeKeptRegion refuses; what cut-aways are not drawn with is refused
// before any plan (render/scene_refusal.h).
KeptRegion planCut(const RenderOptions& opt, const ViewPlan& view, const std::array<size_t, 3>& full_dims,
                   const std::array<double, 3>& spacing);

// Removes from blocks those whose cells (with their polygons' dilation) lie beyond the kept
// region, keeping the others' order. Returns how many it removed.
size_t cutAwayBlocks(const KeptRegion& region, const GridPlan& grid, std::vector<BlockVisit>& blocks);
// A perspective view's boxes to visit, front to back (SplitOrder over the blocks, straddling ones
// only when straddling is given), each with its pixel rectangle, into the returned list and, one
// per visit, its part of the block into visits. A block is subdivided into octants, recursively,
// where its cells' shape bound (AffineView::error_px) exceeds kPerspectiveErrorPx, where it
// reaches in front of the near plane or where its cells would cover more than 16 x 16 pixels; a
// single cell is drawn with its own tangent map whatever its bound, and left out when part of it
// lies in front of the near plane (behind the eye, in particular) or it is too large to draw.
// Boxes whose rectangle misses the image are left out, and with straddling and samples (the whole
// volume mb was built from) the parts of a split block whose samples do not straddle grid.iso.
constexpr double kPerspectiveErrorPx = 0.05;
std::vector<BlockVisit> planPerspectiveBlocks(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid,
                                              const StraddlingBlocks* straddling, const std::array<double, 3>& spacing,
                                              std::vector<PerspectiveVisit>& visits, const Volume* samples = nullptr);
// The blocks whose surface cells a perspective frame keeps (RenderOptions::keep_surface_cells):
// every block of straddling (findStraddling(mb, iso)), ascending in (bz, by, bx), rectangles unset.
// The boxes a frame visits depend on its eye (none behind it), the kept cells serve every eye; a
// cut-away frame keeps them too, as the blocks it draws depend on its cut.
std::vector<BlockVisit> perspectiveKeptBlocks(const MinMaxBlocks& mb, const StraddlingBlocks& straddling);

// The bands of image rows and the threads that take them.
struct BandPlan {
    std::vector<int> bounds;  // band b is rows bounds[b] .. bounds[b + 1] - 1; covers 0..height once
    int bands = 0, threads = 1;
};
// threads: the threads asked for (> 0); audit_occlusion runs one band on one thread.
BandPlan planBands(const std::vector<BlockVisit>& blocks, int height, int threads, bool audit_occlusion);

// The image and the traversal's per-pixel buffers for a width x height frame.
struct BufferPlan {
    size_t rgba_floats = 0;      // width * height * 4
    bool reuse_image = false;    // the image's buffer has room: reused, each band clears its rows
    size_t rgba_reserve = 0;     // a fresh buffer: room for views a little larger
    size_t finished_stride = 0;  // with occlusion: bytes per row of the finished-pixel map, else 0
    size_t finished_bytes = 0;
    size_t coverage_masks = 0;   // coverage mode: one 16-bit mask per pixel, else 0
};
BufferPlan planBuffers(int width, int height, size_t image_capacity, bool occlusion, bool coverage);

// One frame's plan, every part above.
struct FramePlan {
    GridPlan grid;
    QuantizationPlan quantization;
    ViewPlan view;
    RefinementPlan refinement;
    std::vector<double> intensity_key;  // intensityGeometryKey(view)
    std::vector<BlockVisit> blocks;     // moved into the traversal when it is filled
    KeptRegion cut;                     // empty: the whole volume
    size_t blocks_cut_away = 0;         // removed from blocks by cutAwayBlocks
    PerspectiveFrame perspective;       // with view.perspective: the traversal's camera and boxes
    BandPlan bands;
    BufferPlan buffers;
};

// The inputs of a frame's plan. The pointers must stay valid while the plan is built.
struct FrameInputs {
    const Volume* volume = nullptr;
    const MinMaxBlocks* blocks = nullptr;
    const VolumePart* part = nullptr;   // nullptr: the whole volume
    const Table* table = nullptr;
    const RenderOptions* options = nullptr;  // as given (physical units)
    const RenderOptions* stored = nullptr;   // inStoredUnits(*volume, *options)
    double iso = 0;                          // stored units, the default resolved
    const StraddlingBlocks* straddling = nullptr;  // with skip: findStraddling(*blocks, iso)
    int threads = 1;                         // > 0
    size_t image_capacity = 0;               // floats the caller's image buffer holds
    // The view planned already from options that differ only in the isovalue and the colour (the
    // layers of a scene share one), copied instead of planned again; nullptr: planned here.
    const ViewPlan* view = nullptr;
    const ViewPlan* previous_view = nullptr; // the last frame's view plan, for planView's reuse
};
// Throws isoplane::Error for what the parts above reject, in that order.
FramePlan planFrame(const FrameInputs& in);

}  // namespace isoplane
