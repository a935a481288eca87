// SPDX-License-Identifier: BSD-3-Clause
// The renderer's statistics, declared once: ISOPLANE_RENDER_STATS lists every figure of an image
// with its kind, default, JSON number format and meaning, and everything else is generated from
// that list: the per-band counters the traversal fills (BandCounters), the image's statistics
// (RenderStats), their summation over the bands (addBandCounters), the --stats JSON line
// (statsJson) and any other view of them (forEachListedStat: the Python dict, the MPI figures).
// A new figure is one row here and the code that measures it.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "common/json.h"

namespace isoplane {

// How a figure is stored and written.
enum class StatKind : uint8_t {
    Count,          // uint64_t, a whole number
    OptionalCount,  // int64_t, -1 when not measured (JSON null); summed over the bands only when measured
    Int,            // int
    Real,           // double, written through the row's printf format
    Flag,           // bool
    Text,           // const char*, a static string
};

// The rows, in the order of the JSON line (which tests and scripts read). Three row macros:
//   FRAME(kind, name, default, format, description): set once per image by the renderer;
//   BAND(kind, name, default, format, band_member, description): counted by every band of rows
//     into BandCounters::band_member and summed into RenderStats::name;
//   UNLISTED(kind, name, default, format, description): kept in RenderStats for the callers
//     that judge the image (render/table_answers.h), not written to JSON.
// format is the printf conversion of a Real ("" for the other kinds).
#define ISOPLANE_RENDER_STATS(FRAME, BAND, UNLISTED)                                                                 \
    FRAME(Int, width, 0, "", "image width in pixels")                                                               \
    FRAME(Int, height, 0, "", "image height in pixels")                                                             \
    FRAME(Int, threads, 0, "", "threads the traversal ran on")                                                      \
    FRAME(Int, bands, 0, "", "bands of image rows the traversal was split into")                                    \
    FRAME(Real, iso, 0, "%.17g", "the isovalue drawn, in physical units")                                           \
    FRAME(Int, footprint, 0, "", "K: a cell's footprint is K x K pixels (render/camera/projection_table.h)")                         \
    FRAME(Count, cells_total, 0, "", "cells in the volume")                                                         \
    BAND(Count, cells_visited, 0, "", cells_visited, "cells of the blocks the traversal entered")                   \
    BAND(Count, surface_cells, 0, "", surface_cells, "cells with vertices on both sides of iso")                    \
    BAND(Count, backfacing_cells, 0, "", backfacing_cells, "surface cells whose isoplane faces away from the eye")   \
    BAND(Count, distinct_entries, 0, "", distinct_entries,                                                          \
         "intensity-table entries computed (distinct 8-tuples lit)")                                                \
    BAND(Count, table_entries_touched, 0, "", table_entries,                                                        \
         "stored isoplane-table entries (classes) the tuples of this image fell into, of table_entries")            \
    FRAME(Count, table_entries, 0, "", "stored isoplane-table entries")                                             \
    FRAME(Count, intensity_pages, 0, "", "intensity-table pages allocated")                                         \
    FRAME(Count, intensity_page_slots, 0, "", "slots of an intensity-table page (r^4)")                             \
    FRAME(Flag, intensity_reused, false, "",                                                                        \
          "same view, lighting and table as the last image: its intensity entries kept")                            \
    FRAME(Count, blocks_total, 0, "", "min-max blocks of the volume")                                               \
    BAND(Count, blocks_visited, 0, "", blocks_visited, "blocks the traversal entered")                              \
    FRAME(Count, blocks_empty, 0, "", "blocks skipped as holding no surface cell")                                  \
    BAND(Count, blocks_occluded, 0, "", blocks_occluded, "blocks skipped because their footprint was opaque")       \
    BAND(Count, cells_occluded, 0, "", cells_occluded,                                                              \
         "surface cells skipped because every pixel they cover was finished")                                       \
    BAND(Count, cells_composited, 0, "", cells_composited, "front-facing fragments drawn")                          \
    BAND(OptionalCount, cells_changing, -1, "", cells_changing,                                                     \
         "with audit_occlusion: of the fragments drawn, those that changed a pixel (one covered pixel not yet "    \
         "finished), the least any exact occlusion test has to draw; null when not audited")                        \
    BAND(Count, blocks_backfacing, 0, "", blocks_backfacing,                                                        \
         "with kept surface cells: blocks skipped as all their cells face away")                                    \
    FRAME(Text, surface_cells_kept, "off", "",                                                                      \
          "keep_surface_cells: built (collected for this image, in surface_cells_s, part of render_s), reused, "   \
          "too-many (more than max_kept_surface_cells: counted once, in surface_cells_s, then scanned), or off")    \
    FRAME(Real, surface_cells_s, 0, "%.6f", "seconds collecting or counting the kept surface cells")                \
    FRAME(Count, surface_cells_bytes, 0, "", "bytes of the kept surface cells")                                     \
    BAND(Count, cells_refined, 0, "", cells_refined, "with refine: composited cells drawn as sub-cells")            \
    FRAME(Count, pixels_closed, 0, "",                                                                              \
          "coverage mode: pixels the resolve made opaque (closeCoverageCracks, render/coverage.h)")                 \
    BAND(Real, projected_area, 0, "%.3f", projected_area,                                                           \
         "sum of the front-facing fragments' projected areas in pixels, before compositing")                       \
    FRAME(Count, blocks_cut_away, 0, "", "blocks skipped as lying beyond the cut-away's kept region")              \
    BAND(Count, cells_cut, 0, "", cells_cut, "composited cells whose fragment the cut-away's boundary cuts")       \
    BAND(Count, pixels_capped, 0, "", pixels_capped, "pixels the cut-away's cap faces cover sub-samples of")       \
    BAND(Count, cells_inside, 0, "", cells_inside,                                                                  \
         "composited back sides of planes, drawn where a cut-away without cap exposes the material's inside")      \
    FRAME(Real, blocks_s, 0, "%.6f", "seconds building the min-max blocks, 0 when the renderer had them")                      \
    FRAME(Real, quantize_s, 0, "%.6f", "seconds quantizing the volume")                                             \
    FRAME(Real, setup_s, 0, "%.6f", "seconds setting up the image's tables and buffers")                                    \
    FRAME(Real, traverse_s, 0, "%.6f", "seconds of the traversal")                                                  \
    FRAME(Real, traverse_cpu_s, 0, "%.6f", "CPU seconds of the whole process during the traversal (all threads)")   \
    FRAME(Real, traverse_busy_max_s, 0, "%.6f",                                                                     \
          "CPU seconds of the traversal's busiest thread, its bands' own (the load balance: against _min_s)")        \
    FRAME(Real, traverse_busy_min_s, 0, "%.6f", "CPU seconds of the traversal's least busy thread, its bands' own") \
    FRAME(Real, resolve_s, 0, "%.6f", "seconds of the coverage resolve")                                            \
    FRAME(Real, render_s, 0, "%.6f", "seconds from volume in memory to finished image")                             \
    UNLISTED(Count, table_answers_nonfinite, 0, "",                                                                 \
             "distinct tuples of this image whose table normal or area is not finite, drawn as nothing")            \
    UNLISTED(Count, table_answers_contradicting, 0, "",                                                             \
             "distinct tuples with values on both sides of the level that the table calls empty, or answers "       \
             "with no area without calling the tuple ambiguous or a hole, drawn as nothing; tuples whose colours "  \
             "were kept from the last image are not counted again")

namespace stats_detail {
template <StatKind K> struct Storage;
template <> struct Storage<StatKind::Count> { using type = uint64_t; using band = uint64_t; };
template <> struct Storage<StatKind::OptionalCount> { using type = int64_t; using band = uint64_t; };
template <> struct Storage<StatKind::Int> { using type = int; };
template <> struct Storage<StatKind::Real> { using type = double; using band = double; };
template <> struct Storage<StatKind::Flag> { using type = bool; };
template <> struct Storage<StatKind::Text> { using type = const char*; };
}  // namespace stats_detail

#define ISOPLANE_STAT_IGNORE(...)
#define ISOPLANE_STAT_MEMBER(kind, name, def, format, ...) \
    stats_detail::Storage<StatKind::kind>::type name = def;
#define ISOPLANE_STAT_BAND_MEMBER(kind, name, def, format, member, description) \
    stats_detail::Storage<StatKind::kind>::band member = 0;

// What one band of image rows counts; the traversal adds to it without sharing it between threads.
struct BandCounters {
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_IGNORE, ISOPLANE_STAT_BAND_MEMBER, ISOPLANE_STAT_IGNORE)
};

// The figures of one image (the rows' descriptions above say what each means).
struct RenderStats {
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_MEMBER, ISOPLANE_STAT_MEMBER, ISOPLANE_STAT_MEMBER)
};

#undef ISOPLANE_STAT_MEMBER
#undef ISOPLANE_STAT_BAND_MEMBER

// One row of the list as data.
struct StatField {
    const char* name;
    StatKind kind;
    const char* format;  // a Real's printf conversion
    bool from_bands;     // summed from BandCounters
    bool listed;         // written to JSON (every row but the UNLISTED ones)
    const char* description;
};

// Every row, in the list's order.
const std::vector<StatField>& renderStatFields();

// Calls fn(field, value) for every listed figure of `stats`, in JSON order; value has the row's
// storage type (uint64_t, int64_t, int, double, bool, const char*).
template <class Fn>
void forEachListedStat(const RenderStats& stats, Fn&& fn) {
    const std::vector<StatField>& fields = renderStatFields();
    size_t i = 0;
#define ISOPLANE_STAT_VISIT(kind, name, ...) fn(fields[i++], stats.name);
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_VISIT, ISOPLANE_STAT_VISIT, ISOPLANE_STAT_IGNORE)
#undef ISOPLANE_STAT_VISIT
}

// Calls fn(field, number) for every listed figure that is a number (all but the Text rows), in
// JSON order: counts and reals as doubles, a flag as 0 or 1, an unmeasured OptionalCount as NaN.
template <class Fn>
void forEachStatNumber(const RenderStats& stats, Fn&& fn) {
    forEachListedStat(stats, [&fn](const StatField& f, const auto& value) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same<T, int64_t>::value) {
            fn(f, value < 0 ? std::nan("") : double(value));
        } else if constexpr (!std::is_same<T, const char*>::value) {
            fn(f, double(value));
        }
    });
}

// Adds every band's counters to the BAND rows of *out, in band order (so that the sum of the
// projected areas is the same bit for bit for the same bands). cells_changing is set (from -1)
// only with audit_occlusion.
void addBandCounters(const std::vector<BandCounters>& counters, bool audit_occlusion, RenderStats* out);

// The listed figures as members of `object`, in the list's order: counts as integers, reals
// through their format (null when not finite), cells_changing null when not measured.
void addRenderStats(json::Object& object, const RenderStats& stats);

// One line of compact JSON: the members of `before` (the caller's: input, options, frame), then
// the figures.
std::string statsJson(const RenderStats& stats, json::Object before = json::Object(json::Spacing::Compact));

}  // namespace isoplane
