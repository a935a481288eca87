// Table generation (tablegen/generate.h).
#include "tablegen/generate.h"

#include <cmath>
#include <cstdio>

#include "tablegen/entry.h"
#include "tablegen/parallel.h"

namespace isoplane {

GeneratedTable generateTable(const SchemeEnumeration& e, Method method, double level, int threads) {
    const int r = e.r;
    if (!std::isfinite(level) || level < 0 || level > r - 1) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "level %g is outside 0..r-1 = 0..%d", level, r - 1);
        throw Error(buf);
    }
    if (e.scheme == Scheme::Exact96 && level != midpointLevel(r))
        throw Error("the exact96 scheme is valid only at the midpoint level (r-1)/2, where v -> r-1-v maps "
                    "the isosurface to itself; use exact48 for other levels");
    GeneratedTable out;
    out.params.r = r;
    out.params.level = level;
    out.params.method = method;
    out.params.scheme = e.scheme;
    out.params.entry_count = e.entries;
    out.params.index_count = e.remap.size();
    out.geometry.resize(e.entries);
    out.flags.resize(e.entries);
    out.residuals.resize(e.entries);
    out.remap = e.remap.empty() ? nullptr : &e.remap;
    parallelFor(e.entries, threads, [&](uint64_t begin, uint64_t end) {
        uint8_t t[8];
        for (uint64_t i = begin; i < end; ++i) {
            e.entryTuple(i, t);
            const EntryValue value = computeEntry(t, r, level, method);
            out.geometry[i] = value.plane;
            out.flags[i] = value.flags;
            out.residuals[i] = value.residual;
        }
    });
    return out;
}

std::vector<SectionPayload> tableSections(const GeneratedTable& t) {
    std::vector<SectionPayload> sections;
    const uint64_t n = t.params.entry_count;
    auto add = [&](SectionKind kind, uint32_t element_bytes, uint64_t count, const void* data) {
        SectionPayload s;
        s.kind = kind;
        s.element_bytes = element_bytes;
        s.element_count = count;
        s.data = data;
        sections.push_back(std::move(s));
    };
    add(SectionKind::Geometry, sizeof(Isoplane), n, t.geometry.data());
    add(SectionKind::Flags, 1, n, t.flags.data());
    add(SectionKind::Residual, 4, n, t.residuals.data());
    if (t.remap) add(SectionKind::Remap, 4, t.remap->size(), t.remap->data());
    return sections;
}

std::string standardTableName(int r, Method method, Scheme scheme, double level) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "isoplane-r%d-%s-%s-L%g.iptab", r, methodName(method), schemeName(scheme), level);
    return buf;
}

}  // namespace isoplane
