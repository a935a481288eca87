// SPDX-License-Identifier: BSD-3-Clause
// The summation and JSON of the renderer's statistics, generated from their list
// (render/stats/render_stats.h).
#include "render/stats/render_stats.h"

#include <type_traits>

namespace isoplane {
namespace {

// One BAND row summed over the bands.
template <StatKind K, class Total, class Member>
void sumBands(Total& total, const std::vector<BandCounters>& counters, Member BandCounters::*member, bool audited) {
    if (K == StatKind::OptionalCount) {
        if (!audited) return;
        total = 0;
    }
    for (const BandCounters& c : counters) total += Total(c.*member);
}

template <class T>
void addStat(json::Object& o, const StatField& f, const T& value) {
    if constexpr (std::is_same<T, double>::value) {
        o.add(f.name, value, f.format);
    } else if constexpr (std::is_same<T, int64_t>::value) {
        if (value < 0) o.addJson(f.name, "null");
        else o.add(f.name, (long long)value);
    } else if constexpr (std::is_same<T, uint64_t>::value) {
        o.add(f.name, (unsigned long long)value);
    } else {
        o.add(f.name, value);
    }
}

}  // namespace

const std::vector<StatField>& renderStatFields() {
#define ISOPLANE_STAT_FRAME_FIELD(kind, name, def, format, description) \
    StatField{#name, StatKind::kind, format, false, true, description},
#define ISOPLANE_STAT_BAND_FIELD(kind, name, def, format, member, description) \
    StatField{#name, StatKind::kind, format, true, true, description},
#define ISOPLANE_STAT_UNLISTED_FIELD(kind, name, def, format, description) \
    StatField{#name, StatKind::kind, format, false, false, description},
    static const std::vector<StatField> fields{ISOPLANE_RENDER_STATS(
        ISOPLANE_STAT_FRAME_FIELD, ISOPLANE_STAT_BAND_FIELD, ISOPLANE_STAT_UNLISTED_FIELD)};
#undef ISOPLANE_STAT_FRAME_FIELD
#undef ISOPLANE_STAT_BAND_FIELD
#undef ISOPLANE_STAT_UNLISTED_FIELD
    return fields;
}

void addBandCounters(const std::vector<BandCounters>& counters, bool audit_occlusion, RenderStats* out) {
#define ISOPLANE_STAT_SUM(kind, name, def, format, member, description) \
    sumBands<StatKind::kind>(out->name, counters, &BandCounters::member, audit_occlusion);
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_IGNORE, ISOPLANE_STAT_SUM, ISOPLANE_STAT_IGNORE)
#undef ISOPLANE_STAT_SUM
}

void addRenderStats(json::Object& object, const RenderStats& stats) {
    forEachListedStat(stats, [&object](const StatField& f, const auto& value) { addStat(object, f, value); });
}

std::string statsJson(const RenderStats& stats, json::Object before) {
    addRenderStats(before, stats);
    return before.text();
}

}  // namespace isoplane
