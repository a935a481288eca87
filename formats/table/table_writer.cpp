// Writer for table files, format 1.0 (runtime/SPEC.md).
#include "formats/table/table_writer.h"

#include <zstd.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "runtime/table_reader.h"
#include "runtime/crc32.h"

namespace isoplane {

void encodeSection(SectionPayload& s, int zstd_level) {
    const size_t raw = size_t(s.element_count) * s.element_bytes;
    s.raw_crc = crc32(s.data, raw);
    if (zstd_level > 0) {
        // Compressed into an uninitialized buffer of the worst-case size, then copied at its real
        // size: zero-filling the bound (ten times the output for a geometry section) and faulting
        // its pages in cost more than the compression itself.
        const size_t bound = ZSTD_compressBound(raw);
        std::unique_ptr<uint8_t[]> buffer(new uint8_t[bound]);
        ZSTD_CCtx* cctx = ZSTD_createCCtx();
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, zstd_level);
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 1);
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 0);
        const size_t got = ZSTD_compress2(cctx, buffer.get(), bound, s.data, raw);
        ZSTD_freeCCtx(cctx);
        if (ZSTD_isError(got)) throw Error(std::string("zstd compression failed: ") + ZSTD_getErrorName(got));
        s.encoded.assign(buffer.get(), buffer.get() + got);
        s.codec = SectionCodec::Zstd;
        s.stored_crc = crc32(s.encoded.data(), s.encoded.size());
    } else {
        s.encoded.clear();
        s.codec = SectionCodec::None;
        s.stored_crc = s.raw_crc;
    }
    s.is_encoded = true;
}

std::vector<uint8_t> encodeTableFile(const TableParameters& p, std::vector<SectionPayload>& sections, int zstd_level,
                                     const std::string& path) {
    for (SectionPayload& s : sections)
        if (!s.is_encoded) encodeSection(s, zstd_level);

    TableFileHeader h;
    std::memset(&h, 0, sizeof h);
    std::memcpy(h.magic, kTableMagic, 8);
    h.version_major = kTableVersionMajor;
    h.version_minor = kTableVersionMinor;
    h.header_bytes = sizeof(TableFileHeader);
    h.range = uint32_t(p.r);
    h.method = uint8_t(p.method);
    h.scheme = uint8_t(p.scheme);
    h.payload_encoding = uint8_t(PayloadEncoding::GeometryF32);
    h.flags = p.scene_subset ? kHeaderFlagSceneSubset : 0;
    h.level = p.level;
    h.entry_count = p.entry_count;
    h.index_count = p.index_count;
    h.section_count = uint32_t(sections.size());
    std::snprintf(h.generator, sizeof h.generator, "isoplane %s", ISOPLANE_GENERATOR_VERSION);

    std::vector<SectionRecord> records(sections.size());
    uint64_t offset = alignUp(sizeof(TableFileHeader) + sections.size() * sizeof(SectionRecord), kSectionAlignment);
    for (size_t i = 0; i < sections.size(); ++i) {
        const SectionPayload& s = sections[i];
        SectionRecord& rec = records[i];
        std::memset(&rec, 0, sizeof rec);
        rec.kind = uint32_t(s.kind);
        rec.codec = uint16_t(s.codec);
        rec.offset = offset;
        rec.raw_bytes = s.element_count * s.element_bytes;
        rec.stored_bytes = s.codec == SectionCodec::None ? rec.raw_bytes : s.encoded.size();
        rec.element_count = s.element_count;
        rec.element_bytes = s.element_bytes;
        rec.stored_crc = s.stored_crc;
        rec.raw_crc = s.raw_crc;
        offset = alignUp(offset + rec.stored_bytes, kSectionAlignment);
    }
    // No padding after the last section: any truncation cuts into data.
    const uint64_t file_bytes = records.empty() ? offset : records.back().offset + records.back().stored_bytes;
    h.directory_crc = crc32(records.data(), records.size() * sizeof(SectionRecord));
    h.header_crc = crc32(&h, offsetof(TableFileHeader, header_crc));
    validateHeader(h, file_bytes, path);

    std::vector<uint8_t> bytes(file_bytes, 0);
    std::memcpy(bytes.data(), &h, sizeof h);
    std::memcpy(bytes.data() + sizeof h, records.data(), records.size() * sizeof(SectionRecord));
    for (size_t i = 0; i < sections.size(); ++i) {
        const void* stored = sections[i].codec == SectionCodec::None ? sections[i].data : sections[i].encoded.data();
        // An empty section (a scene table of a scene without surface cells) has no data pointer.
        if (records[i].stored_bytes > 0) std::memcpy(bytes.data() + records[i].offset, stored, records[i].stored_bytes);
    }
    return bytes;
}

void writeTableFile(const std::string& path, const TableParameters& p, std::vector<SectionPayload>& sections,
                    int zstd_level) {
    writeFileAtomically(path, encodeTableFile(p, sections, zstd_level, path), "table file");
}

}  // namespace isoplane
