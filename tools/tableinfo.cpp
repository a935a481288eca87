// SPDX-License-Identifier: BSD-3-Clause
// tableinfo FILE [--json]: a table file's header, parameters, counts and section checksums.
#include <cstdio>
#include <cstring>

#include "runtime/table_reader.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "common/json.h"

using namespace isoplane;

namespace {

const char* codecName(uint16_t codec) { return codec == uint16_t(SectionCodec::Zstd) ? "zstd" : "none"; }

struct FlagCounts {
    uint64_t empty = 0, ambiguous = 0, hole = 0;
};

FlagCounts countFlags(const OpenedTableFile& f) {
    FlagCounts c;
    for (uint64_t i = 0; i < f.header.entry_count; ++i) {
        c.empty += f.sections.flags[i] & kFlagEmpty ? 1 : 0;
        c.ambiguous += f.sections.flags[i] & kFlagAmbiguous ? 1 : 0;
        c.hole += f.sections.flags[i] & kFlagHole ? 1 : 0;
    }
    return c;
}

std::string hex8(uint32_t v) {
    char buf[12];
    std::snprintf(buf, sizeof buf, "%08x", v);
    return buf;
}

void printJson(const std::string& path, const OpenedTableFile& f, const FlagCounts& c) {
    const TableFileHeader& h = f.header;
    std::vector<std::string> sections;
    for (const SectionRecord& s : f.records)
        sections.push_back(json::Object()
                               .add("kind", sectionKindName(s.kind))
                               .add("codec", codecName(s.codec))
                               .add("offset", (unsigned long long)s.offset)
                               .add("stored_bytes", (unsigned long long)s.stored_bytes)
                               .add("raw_bytes", (unsigned long long)s.raw_bytes)
                               .add("stored_crc", hex8(s.stored_crc))
                               .add("raw_crc", hex8(s.raw_crc))
                               .text());
    json::Object o;
    o.add("file", path)
        .add("format_version", std::to_string(h.version_major) + "." + std::to_string(h.version_minor))
        .add("generator", std::string(h.generator, strnlen(h.generator, sizeof h.generator)))
        .add("r", h.range)
        .add("level", h.level)
        .add("method", methodName(Method(h.method)))
        .add("scheme", schemeName(Scheme(h.scheme)))
        .add("scene_subset", bool(h.flags & kHeaderFlagSceneSubset))
        .add("entries", (unsigned long long)h.entry_count)
        .add("index_entries", (unsigned long long)h.index_count)
        .add("file_bytes", (unsigned long long)f.file_bytes)
        .add("empty", (unsigned long long)c.empty)
        .add("ambiguous", (unsigned long long)c.ambiguous)
        .add("hole", (unsigned long long)c.hole)
        .add("header_crc", hex8(h.header_crc))
        .addJson("sections", json::array(sections));
    std::puts(o.text().c_str());
}

void printText(const std::string& path, const OpenedTableFile& f, const FlagCounts& c) {
    const TableFileHeader& h = f.header;
    std::printf("file            %s (%llu bytes)\n", path.c_str(), (unsigned long long)f.file_bytes);
    std::printf("format          %u.%u, written by %.*s\n", h.version_major, h.version_minor, int(sizeof h.generator),
                h.generator);
    std::printf("r               %u\nlevel           %.17g\nmethod          %s\nscheme          %s%s\n", h.range,
                h.level, methodName(Method(h.method)), schemeName(Scheme(h.scheme)),
                h.flags & kHeaderFlagSceneSubset ? " (scene subset)" : "");
    std::printf("entries         %llu (empty %llu, ambiguous %llu, hole %llu)\n", (unsigned long long)h.entry_count,
                (unsigned long long)c.empty, (unsigned long long)c.ambiguous, (unsigned long long)c.hole);
    std::printf("index entries   %llu\nheader crc      %08x\n", (unsigned long long)h.index_count, h.header_crc);
    std::printf("%-14s %-5s %10s %12s %12s %9s %9s\n", "section", "codec", "offset", "stored", "raw", "stored_crc",
                "raw_crc");
    for (const SectionRecord& s : f.records)
        std::printf("%-14s %-5s %10llu %12llu %12llu  %08x  %08x\n", sectionKindName(s.kind).c_str(), codecName(s.codec),
                    (unsigned long long)s.offset, (unsigned long long)s.stored_bytes, (unsigned long long)s.raw_bytes,
                    s.stored_crc, s.raw_crc);
}

int run(int argc, char** argv) {
    std::string path;
    bool json = false;
    cli::Parser p("tableinfo", "tableinfo FILE [--json]",
                  "Prints a table file's header, parameters, entry counts and section checksums.");
    p.positional("FILE", &path).flag("--json", "one JSON object instead of the text", &json);
    if (!p.parse(argc, argv)) return 0;
    const OpenedTableFile f = openTableFile(path, Verify::Structure);
    const FlagCounts c = countFlags(f);
    if (json) printJson(path, f, c);
    else printText(path, f, c);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("tableinfo");
    return cli::runTool("tableinfo", argc, argv, run);
}
