// tableinfo FILE [--json]: a table file's header, parameters, counts and section checksums.
#include <cstdio>
#include <cstring>

#include "formats/table/table_reader.h"
#include "runtime/mapped_files.h"

using namespace isoplane;

namespace {

const char* codecName(uint16_t codec) { return codec == uint16_t(SectionCodec::Zstd) ? "zstd" : "none"; }

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableinfo");
    std::string path;
    bool json = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--json")) json = true;
        else if (!std::strcmp(argv[i], "--help")) {
            std::puts("usage: tableinfo FILE [--json]\n  prints the header, parameters, entry counts and section checksums");
            return 0;
        } else if (path.empty()) path = argv[i];
        else {
            std::fprintf(stderr, "tableinfo: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (path.empty()) {
        std::fputs("usage: tableinfo FILE [--json]\n", stderr);
        return 2;
    }
    try {
        const OpenedTableFile f = openTableFile(path, Verify::Structure);
        const TableFileHeader& h = f.header;
        uint64_t empty = 0, ambiguous = 0, hole = 0;
        for (uint64_t i = 0; i < h.entry_count; ++i) {
            empty += f.sections.flags[i] & kFlagEmpty ? 1 : 0;
            ambiguous += f.sections.flags[i] & kFlagAmbiguous ? 1 : 0;
            hole += f.sections.flags[i] & kFlagHole ? 1 : 0;
        }
        const char* method = methodName(Method(h.method));
        const char* scheme = schemeName(Scheme(h.scheme));
        if (json) {
            std::printf("{\"file\": \"%s\", \"format_version\": \"%u.%u\", \"generator\": \"%s\", \"r\": %u, "
                        "\"level\": %.17g, \"method\": \"%s\", \"scheme\": \"%s\", \"scene_subset\": %s, "
                        "\"entries\": %llu, \"index_entries\": %llu, \"file_bytes\": %llu, \"empty\": %llu, "
                        "\"ambiguous\": %llu, \"hole\": %llu, \"header_crc\": \"%08x\", \"sections\": [",
                        path.c_str(), h.version_major, h.version_minor, h.generator, h.range, h.level, method, scheme,
                        h.flags & kHeaderFlagSceneSubset ? "true" : "false", (unsigned long long)h.entry_count,
                        (unsigned long long)h.index_count, (unsigned long long)f.file_bytes, (unsigned long long)empty,
                        (unsigned long long)ambiguous, (unsigned long long)hole, h.header_crc);
            for (size_t i = 0; i < f.records.size(); ++i) {
                const SectionRecord& s = f.records[i];
                std::printf("%s{\"kind\": \"%s\", \"codec\": \"%s\", \"offset\": %llu, \"stored_bytes\": %llu, "
                            "\"raw_bytes\": %llu, \"stored_crc\": \"%08x\", \"raw_crc\": \"%08x\"}",
                            i ? ", " : "", sectionKindName(s.kind).c_str(), codecName(s.codec), (unsigned long long)s.offset,
                            (unsigned long long)s.stored_bytes, (unsigned long long)s.raw_bytes, s.stored_crc, s.raw_crc);
            }
            std::puts("]}");
        } else {
            std::printf("file            %s (%llu bytes)\n", path.c_str(), (unsigned long long)f.file_bytes);
            std::printf("format          %u.%u, written by %s\n", h.version_major, h.version_minor, h.generator);
            std::printf("r               %u\nlevel           %.17g\nmethod          %s\nscheme          %s%s\n", h.range,
                        h.level, method, scheme, h.flags & kHeaderFlagSceneSubset ? " (scene subset)" : "");
            std::printf("entries         %llu (empty %llu, ambiguous %llu, hole %llu)\n", (unsigned long long)h.entry_count,
                        (unsigned long long)empty, (unsigned long long)ambiguous, (unsigned long long)hole);
            std::printf("index entries   %llu\nheader crc      %08x\n", (unsigned long long)h.index_count, h.header_crc);
            std::printf("%-14s %-5s %10s %12s %12s %9s %9s\n", "section", "codec", "offset", "stored", "raw",
                        "stored_crc", "raw_crc");
            for (const SectionRecord& s : f.records)
                std::printf("%-14s %-5s %10llu %12llu %12llu  %08x  %08x\n", sectionKindName(s.kind).c_str(), codecName(s.codec),
                            (unsigned long long)s.offset, (unsigned long long)s.stored_bytes,
                            (unsigned long long)s.raw_bytes, s.stored_crc, s.raw_crc);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tableinfo: %s\n", e.what());
        return 1;
    }
}
