// SPDX-License-Identifier: BSD-3-Clause
// Table generation (tablegen/generate.h).
#include "tablegen/generate.h"

#include <cmath>
#include <cstdio>

#include "common/large_array.h"
#include "common/parallel.h"
#include "tablegen/entry.h"

namespace isoplane {

void checkTableLevel(Scheme scheme, int r, double level) {
    if (!std::isfinite(level) || level < 0 || level > r - 1) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "level %g is outside 0..r-1 = 0..%d", level, r - 1);
        throw Error(buf);
    }
    if (scheme == Scheme::Exact96 && level != midpointLevel(r))
        throw Error("the exact96 scheme is valid only at the midpoint level (r-1)/2, where v -> r-1-v maps "
                    "the isosurface to itself; use exact48 for other levels");
}

TableParameters tableParameters(const SchemeEnumeration& e, Method method, double level) {
    TableParameters p;
    p.r = e.r;
    p.level = level;
    p.method = method;
    p.scheme = e.scheme;
    p.entry_count = e.entries;
    p.index_count = e.remap.size();
    return p;
}

void computeEntries(const SchemeEnumeration& e, Method method, double level, uint64_t begin, uint64_t end,
                    const EntryArrays& out) {
    uint8_t t[8];
    for (uint64_t i = begin; i < end; ++i) {
        e.entryTuple(i, t);
        const EntryValue value = computeEntry(t, e.r, level, method);
        out.geometry[i] = value.plane;
        out.flags[i] = value.flags;
        out.residuals[i] = value.residual;
    }
}

GeneratedTable generateTable(const SchemeEnumeration& e, Method method, double level, int threads) {
    checkTableLevel(e.scheme, e.r, level);
    GeneratedTable out;
    out.params = tableParameters(e, method, level);
    reserveLarge(out.geometry, e.entries);
    reserveLarge(out.flags, e.entries);
    reserveLarge(out.residuals, e.entries);
    out.geometry.resize(e.entries);
    out.flags.resize(e.entries);
    out.residuals.resize(e.entries);
    out.remap = e.remap.empty() ? nullptr : &e.remap;
    const EntryArrays arrays{out.geometry.data(), out.flags.data(), out.residuals.data()};
    parallelFor(e.entries, threads,
                [&](uint64_t begin, uint64_t end) { computeEntries(e, method, level, begin, end, arrays); });
    return out;
}

GeneratedTable generateSceneTable(const SchemeEnumeration& e, Method method, double level,
                                  const std::vector<uint32_t>& tuple_keys, int threads) {
    if (e.remap.empty()) throw Error("scene tables need the exact48 or exact96 scheme");
    const PaperIndexer paper(e.r);
    std::vector<uint8_t> used(e.entries, 0);
    for (uint32_t key : tuple_keys) {
        uint8_t v[8];
        keyToTuple(key, v);
        for (int k = 0; k < 8; ++k)
            if (v[k] >= e.r) throw Error("scene tuple value " + std::to_string(v[k]) + " is outside 0..r-1");
        used[rankThroughRemap(paper, e.remap.data(), v).entry] = 1;
    }
    GeneratedTable out;
    std::vector<uint32_t> new_id(e.entries, kRemapMissing);
    for (uint64_t c = 0; c < e.entries; ++c)
        if (used[c]) {
            new_id[c] = uint32_t(out.scene_classes.size());
            out.scene_classes.push_back(uint32_t(c));
        }
    const uint64_t n = out.scene_classes.size();
    out.params.r = e.r;
    out.params.level = level;
    out.params.method = method;
    out.params.scheme = e.scheme;
    out.params.entry_count = n;
    out.params.index_count = e.remap.size();
    out.params.scene_subset = true;
    out.scene_remap.resize(e.remap.size());
    for (size_t p = 0; p < e.remap.size(); ++p) {
        const uint32_t w = e.remap[p], id = new_id[remapClass(w)];
        out.scene_remap[p] = id == kRemapMissing ? kRemapMissing : withRemapClass(w, id);
    }
    out.geometry.resize(n);
    out.flags.resize(n);
    out.residuals.resize(n);
    parallelFor(n, threads, [&](uint64_t begin, uint64_t end) {
        uint8_t t[8];
        for (uint64_t i = begin; i < end; ++i) {
            e.entryTuple(out.scene_classes[i], t);
            const EntryValue value = computeEntry(t, e.r, level, method);
            out.geometry[i] = value.plane;
            out.flags[i] = value.flags;
            out.residuals[i] = value.residual;
        }
    });
    return out;
}

std::vector<SectionPayload> tableSections(const TableParameters& p, const Isoplane* geometry, const uint8_t* flags,
                                          const float* residuals, const std::vector<uint32_t>* remap) {
    std::vector<SectionPayload> sections;
    auto add = [&](SectionKind kind, uint32_t element_bytes, uint64_t count, const void* data) {
        SectionPayload s;
        s.kind = kind;
        s.element_bytes = element_bytes;
        s.element_count = count;
        s.data = data;
        sections.push_back(std::move(s));
    };
    add(SectionKind::Geometry, sizeof(Isoplane), p.entry_count, geometry);
    add(SectionKind::Flags, 1, p.entry_count, flags);
    add(SectionKind::Residual, 4, p.entry_count, residuals);
    if (remap) add(SectionKind::Remap, 4, remap->size(), remap->data());
    return sections;
}

std::vector<SectionPayload> tableSections(const GeneratedTable& t) {
    std::vector<SectionPayload> sections =
        tableSections(t.params, t.geometry.data(), t.flags.data(), t.residuals.data(), t.remapWords());
    if (t.params.scene_subset) {
        SectionPayload s;
        s.kind = SectionKind::SceneClasses;
        s.element_bytes = 4;
        s.element_count = t.params.entry_count;
        s.data = t.scene_classes.data();
        sections.push_back(std::move(s));
    }
    return sections;
}

void generateTableFile(const std::string& path, Scheme scheme, int r, Method method, double level, int zstd_level,
                       int threads) {
    const SchemeEnumeration e = enumerateScheme(scheme, r, threads);
    GeneratedTable t = generateTable(e, method, level, threads);
    std::vector<SectionPayload> sections = tableSections(t);
    writeTableFile(path, t.params, sections, zstd_level);
}

std::string standardTableName(int r, Method method, Scheme scheme, double level) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "isoplane-r%d-%s-%s-L%g.iptab", r, methodName(method), schemeName(scheme), level);
    return buf;
}

}  // namespace isoplane
