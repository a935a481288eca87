// SPDX-License-Identifier: BSD-3-Clause
// Writer for table files, format 1.0 (runtime/SPEC.md, section 8).
#include "formats/table/table_writer.h"

#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "runtime/table_reader.h"
#include "runtime/crc32.h"

namespace isoplane {
namespace {

const uint8_t kZeroPadding[kSectionAlignment] = {};

uint64_t storedBytes(const SectionPayload& s) {
    return s.codec == SectionCodec::None ? s.element_count * s.element_bytes : s.encoded.size();
}

TableFileHeader headerFor(const TableParameters& p, size_t section_count) {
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
    h.section_count = uint32_t(section_count);
    std::snprintf(h.generator, sizeof h.generator, "isoplane %s", ISOPLANE_GENERATOR_VERSION);
    return h;
}

// The directory: the sections in the order given, each at the next multiple of 64.
std::vector<SectionRecord> directoryFor(const std::vector<const SectionPayload*>& sections) {
    std::vector<SectionRecord> records(sections.size());
    uint64_t offset = alignUp(sizeof(TableFileHeader) + sections.size() * sizeof(SectionRecord), kSectionAlignment);
    for (size_t i = 0; i < sections.size(); ++i) {
        const SectionPayload& s = *sections[i];
        SectionRecord& rec = records[i];
        std::memset(&rec, 0, sizeof rec);
        rec.kind = uint32_t(s.kind);
        rec.codec = uint16_t(s.codec);
        rec.offset = offset;
        rec.raw_bytes = s.element_count * s.element_bytes;
        rec.stored_bytes = storedBytes(s);
        rec.element_count = s.element_count;
        rec.element_bytes = s.element_bytes;
        rec.stored_crc = s.stored_crc;
        rec.raw_crc = s.raw_crc;
        offset = alignUp(offset + rec.stored_bytes, kSectionAlignment);
    }
    return records;
}

}  // namespace

SectionEncoder::SectionEncoder(int zstd_level) : level_(zstd_level) {
    if (level_ <= 0) return;
    context_ = ZSTD_createCCtx();
    if (!context_) throw Error("zstd compression failed: no memory for a context");
    ZSTD_CCtx_setParameter(context_, ZSTD_c_compressionLevel, level_);
    ZSTD_CCtx_setParameter(context_, ZSTD_c_contentSizeFlag, 1);
    ZSTD_CCtx_setParameter(context_, ZSTD_c_checksumFlag, 0);
}

SectionEncoder::~SectionEncoder() { ZSTD_freeCCtx(context_); }

void SectionEncoder::encode(SectionPayload& s) {
    const size_t raw = size_t(s.element_count) * s.element_bytes;
    s.raw_crc = crc32(s.data, raw);
    if (level_ > 0) {
        // Into the reused worst-case buffer, then copied at the real size: a buffer of the bound
        // per section (about the raw size: ten times the output for a geometry section) would
        // be faulted in anew each time, which costs more than the compression.
        const size_t bound = ZSTD_compressBound(raw);
        if (output_.size() < bound) output_ = LargeArray<uint8_t>(bound);
        const size_t got = ZSTD_compress2(context_, output_.data(), bound, s.data, raw);
        if (ZSTD_isError(got)) throw Error(std::string("zstd compression failed: ") + ZSTD_getErrorName(got));
        std::vector<uint8_t> encoded;
        reserveLarge(encoded, got);
        encoded.assign(output_.data(), output_.data() + got);
        s.encoded = std::move(encoded);
        s.codec = SectionCodec::Zstd;
        s.stored_crc = crc32(s.encoded.data(), s.encoded.size());
    } else {
        s.encoded.clear();
        s.codec = SectionCodec::None;
        s.stored_crc = s.raw_crc;
    }
    s.is_encoded = true;
}

void encodeSection(SectionPayload& s, int zstd_level) { SectionEncoder(zstd_level).encode(s); }

TableFileLayout layOutTableFile(const TableParameters& p, const std::vector<const SectionPayload*>& sections,
                                const std::string& name) {
    TableFileHeader h = headerFor(p, sections.size());
    const std::vector<SectionRecord> records = directoryFor(sections);
    const uint64_t first = alignUp(sizeof h + records.size() * sizeof(SectionRecord), kSectionAlignment);
    // No padding after the last section: any truncation cuts into data.
    const uint64_t file_bytes = records.empty() ? first : records.back().offset + records.back().stored_bytes;
    h.directory_crc = crc32(records.data(), records.size() * sizeof(SectionRecord));
    h.header_crc = crc32(&h, offsetof(TableFileHeader, header_crc));
    validateHeader(h, file_bytes, name);

    TableFileLayout out;
    out.bytes = file_bytes;
    out.head.assign(size_t(std::min(first, file_bytes)), 0);
    std::memcpy(out.head.data(), &h, sizeof h);
    std::memcpy(out.head.data() + sizeof h, records.data(), records.size() * sizeof(SectionRecord));
    out.pieces.push_back({out.head.data(), out.head.size()});
    for (size_t i = 0; i < sections.size(); ++i) {
        const SectionPayload& s = *sections[i];
        // An empty section (a scene table of a scene without surface cells) has no data pointer.
        if (records[i].stored_bytes > 0)
            out.pieces.push_back(
                {s.codec == SectionCodec::None ? s.data : s.encoded.data(), size_t(records[i].stored_bytes)});
        const uint64_t end = records[i].offset + records[i].stored_bytes;
        const uint64_t next = i + 1 < sections.size() ? records[i + 1].offset : end;
        if (next > end) out.pieces.push_back({kZeroPadding, size_t(next - end)});
    }
    return out;
}

TableFileLayout layOutTableFile(const TableParameters& p, const std::vector<SectionPayload>& sections,
                                const std::string& name) {
    std::vector<const SectionPayload*> pointers;
    for (const SectionPayload& s : sections) pointers.push_back(&s);
    return layOutTableFile(p, pointers, name);
}

std::vector<uint8_t> encodeTableFile(const TableParameters& p, std::vector<SectionPayload>& sections, int zstd_level,
                                     const std::string& name) {
    SectionEncoder encoder(zstd_level);
    for (SectionPayload& s : sections)
        if (!s.is_encoded) encoder.encode(s);
    const TableFileLayout layout = layOutTableFile(p, sections, name);
    std::vector<uint8_t> bytes;
    bytes.reserve(layout.bytes);
    for (const FilePiece& piece : layout.pieces) {
        const uint8_t* data = static_cast<const uint8_t*>(piece.data);
        bytes.insert(bytes.end(), data, data + piece.size);
    }
    return bytes;
}

void writeTableFile(const std::string& path, const TableParameters& p, std::vector<SectionPayload>& sections,
                    int zstd_level) {
    SectionEncoder encoder(zstd_level);
    for (SectionPayload& s : sections)
        if (!s.is_encoded) encoder.encode(s);
    writeFileAtomically(path, layOutTableFile(p, sections, path).pieces, "table file");
}

}  // namespace isoplane
