// SPDX-License-Identifier: BSD-3-Clause
// The steps of one render that a single surface's frame and each layer of a layered scene share
// (render_frame.cpp): the Renderer's caches and this frame's buffers brought up to date with the
// frame's plan, the traversal's input filled from both, the bands run on the pool, the kept
// surface cells used, and the frame's figures. Internal to render/plan/.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/intensity_table.h"
#include "render/plan/frame_plan.h"
#include "render/renderer.h"
#include "render/schedule.h"
#include "render/stats/render_stats.h"
#include "render/surface_cells.h"
#include "render/traversal.h"

namespace isoplane::frame_steps {

// CPU seconds of the whole process, all threads.
double processCpuSeconds();
// CPU seconds of the calling thread.
double threadCpuSeconds();

// Wall seconds since t0.
double secondsSince(std::chrono::steady_clock::time_point t0);

// An 8-tuple as the tools print it: "v0,v1,...,v7".
std::string tupleText(const std::array<uint8_t, 8>& v);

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
                    std::vector<uint8_t>& quantized, std::unique_ptr<CellQuantLut>& cell_lut, FrameResources& r);

// The intensity table for this view and lighting (its entries kept while they, the table and the
// entries' geometry stay) and, for gradient normals or refined sub-cells, the shading of real normals.
void prepareShading(const FramePlan& plan, const Table& table, const Lighting& lighting,
                    std::unique_ptr<IntensityTable>& intensity, std::unique_ptr<NormalShading>& normal_shading,
                    FrameResources& r);

// The image and the per-pixel buffers sized as the plan says (cleared by the bands).
void prepareBuffers(const BufferPlan& b, const Camera& cam, Image& image,
                    std::vector<uint8_t, HugePageAllocator<uint8_t>>& finished,
                    std::vector<uint16_t, HugePageAllocator<uint16_t>>& coverage, FrameResources& r);

// The kernel's input, every field the plan or the resources decide, in one place. The kept surface
// cells and their intensity slots come later: they are collected by a traversal filled here. The
// plan's block list, its one large part, moves into the traversal rather than being copied (a copy
// is a fresh allocation of up to megabytes every frame); the rest of the plan must outlive t.
void fillTraversal(Traversal& t, FramePlan& plan, const FrameResources& r);

// A look-up found no entry: a damaged remap section, or a scene table without the scene's class.
[[noreturn]] void throwMissingEntry(const Traversal& t, const TableInfo& info, const RenderOptions& opt);

// One bit per stored table entry, all clear.
std::unique_ptr<std::atomic<uint64_t>[]> clearedEntryBits(uint64_t entries);

// What a band does on its thread once it has drawn its rows (band b: rows plan.bounds[b] ..
// plan.bounds[b + 1] - 1): work on its own rows that needs no other band's pixels.
using BandFinish = std::function<void(size_t band)>;

// Every band traversed on the pool, each followed by finish (when given) on the same thread, with
// its counters (and its pixel events when asked for); the wall and CPU time go to st.
std::vector<BandCounters> traverseBands(Traversal& t, const BandPlan& plan, Image& image,
                                        std::vector<std::vector<PixelEvent>>* events, RenderStats& st,
                                        const BandFinish& finish = nullptr);

// The frame's sizes and totals, beside the bands' counters.
void addFrameFigures(const MinMaxBlocks& mb, const FramePlan& plan, size_t blocks_planned, const TableInfo& info,
                     const IntensityTable& intensity, bool skip, RenderStats& st);

// The blocks t visits: a perspective frame may visit a block as several consecutive boxes.
size_t plannedBlocks(const Traversal& t);

// collectSurfaceCells of t's blocks, or for a perspective frame or a cut-away's of every block of
// straddling.
bool collectFrameCells(Traversal& t, const MinMaxBlocks& mb, const StraddlingBlocks* straddling, Image& image,
                       int threads, uint64_t max_cells, SurfaceCells& out);

// With keep_surface_cells, the surface cells t reads: those kept when they were collected for the
// same isovalue, table and quantization, else collected now. A perspective frame reads them too
// (its boxes' parts of the blocks), but its entries are each box's own: no prepareSurfaceEntries.
void useSurfaceCells(Traversal& t, const Table& table, const RenderOptions& opt, const MinMaxBlocks& mb, double iso,
                     const StraddlingBlocks* straddling, Image& image, int threads,
                     std::unique_ptr<SurfaceCells>& kept, RenderStats& st);

}  // namespace isoplane::frame_steps
