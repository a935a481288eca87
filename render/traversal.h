// SPDX-License-Identifier: BSD-3-Clause
// The front-to-back cell traversal (paper sections 3 and 4, with block skipping and occlusion).
// Internal to the renderer: renderer.cpp sets a Traversal up and runs traverseBand() for each
// horizontal band of the image, possibly on several threads.
//
// Order. With an orthographic view, visiting the grid in nested loops with each axis running in
// the direction of the sign of d's component is a visibility order: if cell a is in front of cell b
// along d, a comes first (compare the outermost axis on which they differ). Blocks are visited in
// that order, and the cells of a block in the same order; blocks are boxes of the same grid, so the
// combined order is again a visibility order. The order never depends on skipping or on threads,
// and each pixel belongs to exactly one band, so every pixel receives the same fragments in the
// same sequence whatever the skipping and thread settings: the images are identical.
//
// Skipping (on unless --no-skip). A block whose min-max range does not straddle iso holds no
// surface cell, and a block whose footprint within the band is already opaque (alpha = 1 exactly,
// see composite.h) can change no pixel of the band: skipping either leaves the image unchanged.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "render/coverage.h"
#include "render/cutaway.h"
#include "formats/image/image.h"
#include "render/intensity_table.h"
#include "render/minmax_blocks.h"
#include "render/normal_shading.h"
#include "render/partial_image.h"
#include "render/camera/projection_table.h"
#include "render/quantize.h"
#include "render/renderer.h"
#include "render/stats/render_stats.h"
#include "render/surface_cells.h"
#include "render/camera/camera.h"
#include "render/camera/perspective.h"
#include "runtime/isoplane.h"

namespace isoplane {

// A block to visit, with the pixel rectangle (inclusive) that its cells' footprints can touch.
struct BlockVisit {
    uint32_t bx, by, bz;
    int col0, col1, row0, row1;
};

// A perspective frame (render/camera/perspective.h): each visit draws a box of cells with the
// affine map tangent to the camera at the box's centre. The box of visit k is the part of block
// (bx, by, bz) starting at cell offset (ox, oy, oz) within it, size cells a side (kBlockCells for
// a whole block; less where a block had to be subdivided to keep the map within its error bound
// or in front of the near plane), clipped to the grid's cells.
struct PerspectiveVisit {
    uint8_t ox = 0, oy = 0, oz = 0, size = 0;
};
struct PerspectiveFrame {
    PerspectiveCamera camera;
    std::array<double, 3> spacing{};
    std::array<size_t, 3> first_cell{};  // the camera's cell index of block (0, 0, 0)'s first cell
    Lighting lighting;
    // The eye inside the volume's box: the back sides of planes are drawn too (turned to face the
    // eye), since the eye may sit inside material; from outside, only front sides, as the
    // orthographic camera draws.
    bool two_sided = false;
    std::vector<PerspectiveVisit> visits;  // one per Traversal::blocks entry
};

constexpr size_t kControlStride = 16;  // block visits between two looks at Traversal::cancel
// The most layers of a scene (RenderOptions::surfaces) the traversal draws.
constexpr int kMaxSurfaceLayers = 16;
// The most sub-sample masks a pixel of a layered scene keeps: two per layer (Traversal::layer_depths).
constexpr int kMaxMaskSlots = 2 * kMaxSurfaceLayers;

struct Traversal {
    std::array<size_t, 3> dims{};
    // The cells drawn: block (0, 0, 0) starts at sample cell_origin of data, the last cell ends
    // before cell_end (sample indices of data). global_origin: the index, in the whole volume, of
    // data's sample (0, 0, 0) when data holds a part of it (VolumePart), else 0.
    std::array<size_t, 3> cell_origin{}, cell_end{}, global_origin{};
    const void* data = nullptr;  // the volume's samples, or its quantized uint8 copy
    ScalarType type = ScalarType::UInt8;
    bool cell_quant = false;      // quantize per cell from the samples (section 5.1)
    std::array<uint8_t, 256> lut{};  // uint8 data outside cell mode: sample -> q
    const CellQuantLut* cell_lut = nullptr;  // uint8 data in cell mode
    int threshold_u8 = 0;         // uint8 data: a sample is inside (above) when v > threshold_u8
    double iso = 0;               // other types: inside when v > iso
    // The real samples, when data is a quantized copy (clamp and scale modes of a volume that is
    // not uint8): the plane offsets and gradient normals are computed from them, so that a volume
    // renders alike whatever its sample type. Else nullptr, and data's samples are the real ones.
    const void* values = nullptr;
    ScalarType values_type = ScalarType::UInt8;
    double level = 0;
    int r = 8;
    int below_max = 0;

    CompositeMode composite = CompositeMode::Add;
    NormalSource normals = NormalSource::Table;
    // Coverage mode: the view's ray-test constants and one 16-bit sub-sample mask per pixel
    // (width x height, rows owned by bands like the image's).
    const CoverageView* coverage_view = nullptr;
    uint16_t* coverage = nullptr;
    NormalShading* normal_shading = nullptr;  // Gradient normals, and refined sub-cells
    // Refinement (coverage mode): cells whose entry's vector-area error (the table's entry-error
    // section, column 2) exceeds refine are drawn as 8 sub-cells; off when refine < 0.
    double refine = -1;
    const float* entry_errors = nullptr;
    size_t entry_error_stride = 0;
    const CoverageView* subcell_view = nullptr;

    const Table* table = nullptr;
    IntensityTable* intensity = nullptr;
    const CellProjection* projection = nullptr;
    int width = 0, height = 0;
    std::array<double, 3> d{};           // unit view direction
    std::array<double, 3> inv_spacing{};  // 1 / S per axis (section 5.2)
    double area_factor = 1;               // Sx Sy Sz / pixel_size^2: table area -> pixels
    bool occlusion = true;
    bool audit_occlusion = false;  // count cells_changing (RenderOptions::audit_occlusion)
    // Look each block's stale tuples up in one batch, so that their table reads' cache misses
    // overlap. Also when the last image's entries were kept: a new isovalue of the same view meets
    // new tuples in every block (the stent CT: four in ten of a frame's surface cells), and each one
    // looked up alone waits for two misses in turn; a block without any costs a load per cell. Off
    // for the kept surface cells, whose entries are all computed before the bands.
    bool batch_stale_entries = true;
    // A new isovalue (or other scan) of a view whose entries were kept: the frame meets stale
    // entries in most blocks, so the volume scan locates a block's intensity slots in two passes
    // and prefetches the next block's sample rows, and the stale entries are batched, each to
    // overlap cache misses. Off for a frame of the kept view's last scan, whose entries are all
    // current (the work would buy nothing), and for a new view (every entry stale, the batch on).
    bool new_tuples = false;
    // With occlusion: one byte per pixel, 1 once the pixel is finished (alpha = 1), rows of
    // finished_stride bytes (>= width + 16, so a 16-byte read from any column stays in its row).
    // Each band clears and writes only its own rows. Occlusion tests read it instead of the
    // image's alpha: sixteen times denser, and four footprint pixels per load.
    uint8_t* finished = nullptr;
    size_t finished_stride = 0;
    bool clear_image = false;  // each band zeroes its rows before drawing (a reused buffer)

    std::vector<BlockVisit> blocks;  // front to back
    // A cut-away (coverage mode): the kept region, nullptr for the whole volume. Cells beyond it
    // are skipped, cells it crosses drawn with their cut masks; with its cap, each band first
    // draws the cut faces (cutaway.h) from cap_samples seen by camera.
    const KeptRegion* cut = nullptr;
    const Camera* camera = nullptr;
    CapSamples cap_samples;
    // A cut-away without its cap: per pixel, the sub-samples whose ray enters the kept region
    // through a cut face (cutaway.h exposeRows, each band its rows). The back sides of the
    // planes are drawn there, turned to the eye: the inside of the material the cut opens.
    uint16_t* exposed = nullptr;
    // Layers (CompositeMode::Over, render/cpu/composite_over.h): this traversal draws layer
    // layer_index of layer_count, numbered by ascending isovalue. coverage then holds layer_count
    // sub-sample masks per pixel (pixel p's at p * layer_count), each the sub-samples that layer
    // covered; layer_opacity[L] is layer L's opacity (nullptr: every layer opaque), bit L of
    // opaque_layers set when it is 1.
    int layer_index = 0, layer_count = 1;
    const float* layer_opacity = nullptr;
    uint32_t opaque_layers = 1;
    // Layers: per pixel, the packed colour of this layer's last fragment there (width x height),
    // what the resolve (render/ops/over_resolve.h) closes the layer's cracks with; nullptr when
    // there is no resolve (one surface through --composite over).
    uint32_t* layer_colors = nullptr;
    // Layers: per pixel, the depth along the view of this layer's deepest fragment there of its
    // first sheet (width x height), read only where the layer has covered a sub-sample. With it,
    // coverage holds two masks per layer (pixel p's layer L at p * 2 layer_count + 2 L, then its
    // second sheet), layer_colors two planes (first sheet, second sheet), and a translucent
    // layer's fragment lying well behind its first sheet composites again where the first sheet
    // covered: a ray entering the layer a second time (composite_over.h).
    float* layer_depths = nullptr;
    // A scene of several layers, on its first layer's traversal: every layer's traversal (this one
    // first; they differ in the isovalue, its quantization, intensity table and shading), and for
    // each block of blocks (the blocks straddling any layer) bit L set when it straddles layer L.
    std::vector<Traversal*> layers;
    std::vector<uint32_t> block_layers;
    // A perspective frame's camera and boxes; nullptr: the orthographic camera (projection, d).
    const PerspectiveFrame* perspective = nullptr;
    // The surface cells of this isovalue, table and quantization (surface_cells.h), read instead
    // of the samples; nullptr: the samples are scanned. Not with refinement, which reads the
    // samples of each refined cell.
    const SurfaceCells* surface_cells = nullptr;
    // With surface_cells: the intensity slot of each of its distinct tuples (prepareSurfaceEntries).
    IntensityTable::Slot* const* cached_slots = nullptr;
    std::atomic<uint64_t>* entries_touched = nullptr;  // one bit per stored table entry
    // RenderControl's stop request and block-visit count (renderer.h); nullptr: neither. Read
    // every kControlStride block visits of a band, and between the blocks of the collection.
    const std::atomic<bool>* cancel = nullptr;
    std::atomic<uint64_t>* blocks_done = nullptr;
    bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }

    // Distinct tuples whose table answer cannot be right (drawn as nothing; reported in
    // RenderStats): a normal or area that is not finite, or a tuple with values on both sides of
    // the level that the table calls empty, or gives no area without calling it ambiguous or a hole.
    std::atomic<uint64_t> answers_nonfinite{0}, answers_contradicting{0};
    // The first look-up a scene table could not answer (reported after the render).
    std::atomic<bool> missing{false};
    std::mutex missing_mutex;
    std::array<uint8_t, 8> missing_tuple{};
};

// Renders the rows [row0, row1) of the image from every block of t.blocks that reaches them. With
// log, also records there every change of a pixel not yet finished, in the order made
// (partial_image.h); the log is cleared first.
void traverseBand(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                  std::vector<PixelEvent>* log = nullptr);

// Collects the surface cells of every block of t.blocks into out (its has_offset, has_normal,
// blocks_per_axis and block_index, all -1, set by the caller), for t's isovalue, table,
// quantization, composite mode and normals, on up to `threads` threads: what traverseBand reads
// from t.surface_cells instead of the samples. image: the frame's image (not written). Returns
// false, having counted them and left out as it was, when there are more than max_cells; also
// false, with out partly filled, when t.cancelled() (the caller discards out).
bool collectSurfaceCells(Traversal& t, Image& image, int threads, uint64_t max_cells, SurfaceCells& out);

// With t.surface_cells, before the bands: the intensity slot of each of its distinct tuples into
// slots, their entries computed for this image, on up to `threads` threads (the paper's intensity
// table, section 4.2, filled for the tuples the isovalue has); sets t.cached_slots and turns the
// bands' batched look-ups off. The entries computed and the table entries used go to counters.
// With a cut-away (t.cut) only the slots are located: the entries are computed as the bands meet
// them, the batched look-ups left as the frame plan set them.
void prepareSurfaceEntries(Traversal& t, Image& image, int threads, std::vector<IntensityTable::Slot*>& slots,
                           BandCounters& counters);
// prepareSurfaceEntries of several traversals at once (the layers of a scene, each with its
// surface_cells), their entries spread over one set of up to `threads` threads: slots[k] for ts[k].
void prepareSurfaceEntries(const std::vector<Traversal*>& ts, Image& image, int threads,
                           const std::vector<std::vector<IntensityTable::Slot*>*>& slots, BandCounters& counters);

}  // namespace isoplane
