// SPDX-License-Identifier: BSD-3-Clause
// Writes the checked-in seed corpus of the fuzz targets (fuzz/corpus/<target>/) and the crafted
// files of the hostile-input corpus (tests/hostile/files/). The files are small (a few KB) and
// checked in; rerun after a format change:
//   build/bin/make_corpus fuzz/corpus tests/hostile/files
// Every crafted table keeps its checksums valid, so that only the damage named is wrong.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <hdf5.h>
#include <zlib.h>
#include <string>
#include <tuple>
#include <vector>

#include "formats/image/image_io.h"
#include "runtime/table_layout.h"
#include "formats/table/table_writer.h"
#include "runtime/crc32.h"
#include "runtime/indexing.h"
#include "runtime/table_reader.h"
#include "fuzz/volume_bytes.h"
#include "tablegen/generate.h"

using namespace isoplane;
using Bytes = std::vector<uint8_t>;

namespace {

void put(const std::string& path, const Bytes& b) { volume_bytes::writeFile(path, b); }
void put(const std::string& path, const std::string& s) { volume_bytes::writeFile(path, s); }
Bytes cat(const std::string& s, const Bytes& b) { return volume_bytes::concat(s, b); }

TableFileHeader& header(Bytes& b) { return *reinterpret_cast<TableFileHeader*>(b.data()); }
SectionRecord& record(Bytes& b, int i) { return *reinterpret_cast<SectionRecord*>(b.data() + 128 + 64 * i); }
void fixHeaderCrcs(Bytes& b) {
    TableFileHeader& h = header(b);
    h.directory_crc = crc32(b.data() + 128, 64 * h.section_count);
    h.header_crc = crc32(b.data(), 124);
}
int findSection(Bytes& b, SectionKind kind) {
    for (int i = 0; i < int(header(b).section_count); ++i)
        if (record(b, i).kind == uint32_t(kind)) return i;
    return -1;
}

Bytes tableBytes(const GeneratedTable& t, int zstd_level, const std::vector<uint32_t>* remap = nullptr) {
    std::vector<SectionPayload> sections = tableSections(t);
    if (remap)
        for (SectionPayload& s : sections)
            if (s.kind == SectionKind::Remap) s.data = remap->data();
    return encodeTableFile(t.params, sections, zstd_level);
}

// 5 x 4 x 3 int16 samples with values around 0 (volume_bytes' pattern).
Bytes le16() { return volume_bytes::testVolumeBytes(); }

void writeHdf5(const std::string& path, hid_t file_type, bool chunked, bool spacing) {
    const std::vector<uint8_t> bytes = le16();
    std::vector<int16_t> s(bytes.size() / 2);
    std::memcpy(s.data(), bytes.data(), bytes.size());
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[3] = {volume_bytes::kZ, volume_bytes::kY, volume_bytes::kX};
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (chunked) {
        H5Pset_chunk(dcpl, 3, dims);
        H5Pset_deflate(dcpl, 6);
    }
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "/volume", file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_INT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
    if (spacing) {
        const double sp[3] = {0.5, 1, 2};
        const hsize_t three = 3;
        const hid_t aspace = H5Screate_simple(1, &three, nullptr);
        const hid_t a = H5Acreate2(d, "spacing", H5T_IEEE_F64LE, aspace, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_DOUBLE, sp);
        H5Aclose(a);
        H5Sclose(aspace);
    }
    H5Dclose(d);
    H5Sclose(space);
    H5Pclose(dcpl);
    H5Fclose(f);
}

Image smallImage(int w, int h) {
    Image im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = im.pixel(x, y);
            const float a = float((x + y) % 3) / 2.0f;
            p[0] = a * 0.8f, p[1] = a * float(x) / float(w), p[2] = a * 0.25f, p[3] = a;
        }
    return im;
}

void makeFolders(const std::string& fz, const std::string& hf) {
    for (const char* t : {"fuzz_table_reader", "fuzz_table_lookup", "fuzz_volume_nrrd", "fuzz_volume_nifti",
                          "fuzz_volume_hdf5", "fuzz_image_png", "fuzz_image_raw", "fuzz_png_deflate", "fuzz_manifest",
                          "fuzz_scene_table"})
        mkdir((fz + "/" + t).c_str(), 0777);
    mkdir(hf.c_str(), 0777);
}

// Tables: every scheme at r = 2 or 3, packed and not, a scene subset; the same seeds serve the
// reader (Verify::Full) and the look-up target (Verify::Structure).
void writeTableSeeds(const std::string& fz, const std::string& hf, const SchemeEnumeration& e3, const GeneratedTable& r3) {
    const SchemeEnumeration e2 = enumerateScheme(Scheme::Exact48, 2, 1);
    const GeneratedTable r2 = generateTable(e2, Method::AllVoxels, 0.5, 1);
    const GeneratedTable r2_96 = generateTable(enumerateScheme(Scheme::Exact96, 2, 1), Method::EdgeCrossings, 0.5, 1);
    const GeneratedTable r2_full = generateTable(enumerateScheme(Scheme::Full, 2, 1), Method::SansClamped, 0.5, 1);
    const GeneratedTable r2_paper = generateTable(enumerateScheme(Scheme::Paper, 2, 1), Method::EdgeCrossings, 0.5, 1);
    std::vector<uint32_t> keys;
    for (uint64_t i = 0; i < e3.entries; i += 9) keys.push_back(e3.entry_keys[i]);
    const GeneratedTable r3_scene = generateSceneTable(e3, Method::EdgeCrossings, 1, keys, 1);
    std::vector<std::pair<std::string, Bytes>> tables = {
        {"r3-exact48.iptab", tableBytes(r3, 0)},         {"r3-exact48-zstd.iptab", tableBytes(r3, 3)},
        {"r2-exact48.iptab", tableBytes(r2, 0)},         {"r2-exact96-zstd.iptab", tableBytes(r2_96, 3)},
        {"r2-full.iptab", tableBytes(r2_full, 0)},       {"r2-paper-zstd.iptab", tableBytes(r2_paper, 1)},
        {"r3-scene.iptab", tableBytes(r3_scene, 0)},     {"r3-scene-zstd.iptab", tableBytes(r3_scene, 3)},
    };
    // Remap words that leave the table, with valid checksums (the renderer's crash of old).
    std::vector<uint32_t> past = *r3.remapWords(), sym63 = *r3.remapWords();
    for (size_t i = 0; i < past.size(); i += 7) past[i] = 0x00FFFFFFu;
    for (size_t i = 0; i < sym63.size(); i += 5) sym63[i] = makeRemapWord(remapClass(sym63[i]), 63, false);
    tables.push_back({"r3-remap-past-entries.iptab", tableBytes(r3, 0, &past)});
    tables.push_back({"r3-remap-past-entries-zstd.iptab", tableBytes(r3, 3, &past)});
    tables.push_back({"r3-remap-symmetry63.iptab", tableBytes(r3, 0, &sym63)});
    tables.push_back({"r3-remap-symmetry63-zstd.iptab", tableBytes(r3, 3, &sym63)});
    for (const auto& [name, bytes] : tables) {
        put(fz + "/fuzz_table_reader/" + name, bytes);
        put(fz + "/fuzz_table_lookup/" + name, bytes);
        if (name.find("remap") != std::string::npos) put(hf + "/" + name, bytes);
    }
}

// Hostile tables: truncations, and bit flips with every checksum recomputed.
void writeHostileTables(const std::string& hf, const GeneratedTable& r3) {
    const Bytes good = tableBytes(r3, 0);
    put(hf + "/r3-good.iptab", good);
    put(hf + "/truncated-in-header.iptab", Bytes(good.begin(), good.begin() + 100));
    put(hf + "/truncated-in-directory.iptab", Bytes(good.begin(), good.begin() + 200));
    put(hf + "/truncated-in-sections.iptab", Bytes(good.begin(), good.end() - 300));
    put(hf + "/truncated-last-byte.iptab", Bytes(good.begin(), good.end() - 1));
    {
        Bytes b = good;
        header(b).range = 11;  // a flipped bit of r, header checksum recomputed
        fixHeaderCrcs(b);
        put(hf + "/flip-range-crc-fixed.iptab", b);
    }
    {
        Bytes b = good;
        header(b).entry_count ^= 1u << 20;
        fixHeaderCrcs(b);
        put(hf + "/flip-entry-count-crc-fixed.iptab", b);
    }
    {
        Bytes b = good;
        record(b, 0).offset ^= 8;  // off the 64-byte grid, directory checksum recomputed
        fixHeaderCrcs(b);
        put(hf + "/flip-section-offset-crc-fixed.iptab", b);
    }
    {
        Bytes b = good;
        record(b, 1).raw_bytes ^= 1u << 30;
        fixHeaderCrcs(b);
        put(hf + "/flip-section-size-crc-fixed.iptab", b);
    }
    {
        Bytes b = good;
        const int f = findSection(b, SectionKind::Flags);
        SectionRecord& rec = record(b, f);
        b[rec.offset + 3] ^= 0x80;  // a reserved flag bit, the section's checksums recomputed
        rec.stored_crc = rec.raw_crc = crc32(b.data() + rec.offset, rec.stored_bytes);
        fixHeaderCrcs(b);
        put(hf + "/flip-entry-flag-crc-fixed.iptab", b);
    }
    {
        Bytes b = good;
        const int g = findSection(b, SectionKind::Geometry);
        b[record(b, g).offset + 40] ^= 0x10;  // checksum left stale: Verify::Full must notice
        put(hf + "/flip-geometry-stale-crc.iptab", b);
    }
}

// Tables whose every checksum is valid but whose answers are wrong: the renderer and the audit
// must say so rather than draw a blank or wrong image.
void writeWrongAnswerTables(const std::string& hf, const GeneratedTable& r3) {
    GeneratedTable zero = r3;
    for (Isoplane& g : zero.geometry) g.area = 0;
    put(hf + "/every-area-zero-crc-valid.iptab", tableBytes(zero, 0));
    GeneratedTable nan_residual = r3;
    for (float& x : nan_residual.residuals) x = NAN;
    put(hf + "/nan-residuals-crc-valid.iptab", tableBytes(nan_residual, 0));
    GeneratedTable nan_normal = r3;
    for (Isoplane& g : nan_normal.geometry)
        if (g.area > 0) g.normal[0] = NAN;
    put(hf + "/nan-normals-crc-valid.iptab", tableBytes(nan_normal, 0));
}

// An optional section (a kind no reader knows) whose 17-byte zstd frame declares 2^34 decoded
// bytes: a reader that sizes its buffer from the directory allocates 16 GiB.
void writeOptionalSectionDeclaring16GiB(const std::string& hf, const GeneratedTable& r3) {
    std::vector<SectionPayload> sections = tableSections(r3);
    const Bytes zeros(64, 0);
    SectionPayload extra;
    extra.kind = SectionKind(0x8002);
    extra.element_bytes = 1, extra.element_count = zeros.size(), extra.data = zeros.data();
    sections.push_back(extra);
    Bytes b = encodeTableFile(r3.params, sections, 0);
    const int k = findSection(b, SectionKind(0x8002));
    SectionRecord& rec = record(b, k);
    const uint64_t declared = uint64_t(1) << 34;
    // Magic, descriptor (8-byte content size, single segment), the size, one last RLE block.
    Bytes frame = {0x28, 0xB5, 0x2F, 0xFD, 0xE0};
    for (int i = 0; i < 8; ++i) frame.push_back(uint8_t(declared >> (8 * i)));
    const uint32_t block = 1u | (1u << 1) | (uint32_t(1) << 17 << 3);
    frame.insert(frame.end(), {uint8_t(block), uint8_t(block >> 8), uint8_t(block >> 16), 0});
    std::memcpy(b.data() + rec.offset, frame.data(), frame.size());
    rec.codec = uint16_t(SectionCodec::Zstd);
    rec.stored_bytes = frame.size();
    rec.raw_bytes = rec.element_count = declared;
    rec.stored_crc = crc32(frame.data(), frame.size());
    fixHeaderCrcs(b);
    put(hf + "/optional-section-declares-16GiB.iptab", b);
}

void writeStringAttr(hid_t where, const char* name, const char* value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, &value);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
}

// A table in HDF5 (formats/table/HDF5.md) whose datasets declare `entries` rows but hold no
// data: chunked, deflated, never written, so the file stays a few KB.
void writeHdf5TableDeclaring(const std::string& path, int32_t r, uint64_t entries) {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    writeStringAttr(f, "format", "isoplane-table");
    writeStringAttr(f, "format_version", "1.1");
    writeStringAttr(f, "method", "edge-crossings");
    writeStringAttr(f, "scheme", "exact48");
    const double level = (r - 1) / 2.0;
    const int32_t scene = 0;
    const hid_t scalar = H5Screate(H5S_SCALAR);
    for (auto [name, type, value] : {std::tuple<const char*, hid_t, const void*>{"r", H5T_NATIVE_INT32, &r},
                                     {"level", H5T_NATIVE_DOUBLE, &level}, {"scene_subset", H5T_NATIVE_INT32, &scene}}) {
        const hid_t a = H5Acreate2(f, name, type, scalar, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, type, value);
        H5Aclose(a);
    }
    H5Sclose(scalar);
    for (auto [name, cols, type] : {std::tuple<const char*, hsize_t, hid_t>{"area", 0, H5T_NATIVE_FLOAT},
                                    {"normal", 3, H5T_NATIVE_FLOAT}, {"flags", 0, H5T_NATIVE_UINT8},
                                    {"residual", 0, H5T_NATIVE_FLOAT}}) {
        const int rank = cols ? 2 : 1;
        const hsize_t dims[2] = {entries, cols}, chunk[2] = {1 << 16, cols};
        const hid_t space = H5Screate_simple(rank, dims, nullptr);
        const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_chunk(dcpl, rank, chunk);
        H5Pset_deflate(dcpl, 6);
        H5Dclose(H5Dcreate2(f, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
        H5Pclose(dcpl);
        H5Sclose(space);
    }
    H5Fclose(f);
}

// A volume dataset of 1024^3 uint16 (2 GiB) in a file of a few KB: chunked, never written.
void writeHdf5VolumeUnwritten(const std::string& path) {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[3] = {1024, 1024, 1024}, chunk[3] = {64, 64, 64};
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 3, chunk);
    H5Pset_deflate(dcpl, 6);
    H5Dclose(H5Dcreate2(f, "/volume", H5T_STD_U16LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
}

void putChunk(Bytes& png, const char* type, const Bytes& data) {
    const uint32_t n = uint32_t(data.size());
    for (int k = 3; k >= 0; --k) png.push_back(uint8_t(n >> (8 * k)));
    Bytes body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    png.insert(png.end(), body.begin(), body.end());
    const uint32_t crc = uint32_t(::crc32(0, body.data(), uInt(body.size())));
    for (int k = 3; k >= 0; --k) png.push_back(uint8_t(crc >> (8 * k)));
}

// A PNG of 110 bytes whose IHDR declares 8192 x 8192 16-bit RGBA (512 MiB decoded).
Bytes pngDeclaringHugeImage() {
    Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    putChunk(png, "IHDR", {0, 0, 0x20, 0, 0, 0, 0x20, 0, 16, 6, 0, 0, 0});
    Bytes raw(64, 0), idat(128);
    uLongf got = uLongf(idat.size());
    compress(idat.data(), &got, raw.data(), uLong(raw.size()));
    idat.resize(got);
    putChunk(png, "IDAT", idat);
    putChunk(png, "IEND", {});
    return png;
}

// NRRD: attached raw, gzip, big-endian, detached with skips, 4-D with a size-1 axis.
void writeNrrdSeeds(const std::string& fz) {
    const Bytes v = le16(), be = volume_bytes::swapBytes(le16(), 2);
    const std::string dims = "sizes: 5 4 3\n";
    const std::string n = fz + "/fuzz_volume_nrrd/";
    put(n + "attached-raw-int16.nrrd", cat("NRRD0004\ntype: short\ndimension: 3\n" + dims + "endian: little\nencoding: raw\n\n", v));
    put(n + "attached-gzip-int16.nrrd", cat("NRRD0005\ntype: int16\ndimension: 3\n" + dims + "encoding: gzip\nspacings: 1 2 0.5\n\n", volume_bytes::gzipBytes(v)));
    put(n + "attached-big-endian.nrrd", cat("NRRD0004\ntype: short\ndimension: 3\n" + dims + "endian: big\nencoding: raw\n\n", be));
    put(n + "attached-uint8-4d.nrrd", cat("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 1 4 3 2\nencoding: raw\n\n", Bytes(v.begin(), v.begin() + 24)));
    put(n + "attached-float.nrrd", cat("NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 3\nendian: little\nencoding: raw\n\n", Bytes(v.begin(), v.begin() + 48)));
    put(n + "detached-byte-skip-end.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nbyte skip: -1\ndata file: fuzz.raw\n");
    put(n + "detached-line-skip.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nline skip: 2\ndata file: fuzz.raw\n");
    put(n + "detached-gzip.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gz\ndata file: fuzz.raw.gz\n");
}

// NIfTI-1: int16 little- and big-endian, gzip, float with scaling, uint8.
void writeNiftiSeeds(const std::string& fz) {
    const Bytes v = le16(), be = volume_bytes::swapBytes(le16(), 2);
    const std::string ni = fz + "/fuzz_volume_nifti/";
    volume_bytes::NiftiBytes h16({5, 4, 3}, 4, 16, {0.5f, 1.0f, 2.0f});
    put(ni + "int16.nii", cat("", [&] { Bytes b = h16.b; b.insert(b.end(), v.begin(), v.end()); return b; }()));
    put(ni + "int16-big-endian.nii", [&] { Bytes b = h16.bigEndian(); b.insert(b.end(), be.begin(), be.end()); return b; }());
    put(ni + "int16.nii.gz", volume_bytes::gzipBytes([&] { Bytes b = h16.b; b.insert(b.end(), v.begin(), v.end()); return b; }()));
    volume_bytes::NiftiBytes hf32({2, 2, 3}, 16, 32);
    hf32.put<float>(112, 2.0f);
    hf32.put<float>(116, -1.0f);
    put(ni + "float-scaled.nii", [&] { Bytes b = hf32.b; b.insert(b.end(), v.begin(), v.begin() + 48); return b; }());
    volume_bytes::NiftiBytes h8({2, 2, 2}, 2, 8);
    put(ni + "uint8.nii", [&] { Bytes b = h8.b; b.insert(b.end(), v.begin(), v.begin() + 8); return b; }());
}

// HDF5: contiguous (mapped), chunked and deflated, big-endian with spacing; images; the
// manifest's head and a CRLF copy.
void writeHdf5ImageAndManifestSeeds(const std::string& fz) {
    const std::string h5 = fz + "/fuzz_volume_hdf5/";
    writeHdf5(h5 + "contiguous-int16.h5", H5T_STD_I16LE, false, false);
    writeHdf5(h5 + "chunked-deflate.h5", H5T_STD_I16LE, true, true);
    writeHdf5(h5 + "big-endian-spacing.h5", H5T_STD_I16BE, false, true);

    writePng(fz + "/fuzz_image_png/rgba8.png", smallImage(5, 3), 8);
    writePng(fz + "/fuzz_image_png/rgba16.png", smallImage(3, 4), 16);
    const float bg[3] = {0.1f, 0.2f, 0.3f};
    writePng(fz + "/fuzz_image_png/opaque8.png", smallImage(4, 4), 8, bg);
    writeRawRgba(fz + "/fuzz_image_raw/3x2.iprgba", smallImage(3, 2));
    writeRawRgba(fz + "/fuzz_image_raw/1x1.iprgba", smallImage(1, 1));

    std::string manifest = "# file\tr\tmethod\tscheme\tlevel\tentries\tbytes\tsha256\n";
    manifest += "isoplane-r2-all-voxels-exact48-L0.5.iptab\t2\tall-voxels\texact48\t0.5\t22\t772\te6eb31b69fdf40914320793aec96f7686bb0c0f93c0b742167e598794df8d671\n";
    manifest += "isoplane-r3-edge-crossings-exact48-L1.iptab\t3\tedge-crossings\texact48\t1\t267\t3953\td370990e003b80634bfc3efd8af7a8f2988eb0a4db5772d23f13261117607b74\n";
    put(fz + "/fuzz_manifest/head.tsv", manifest);
    std::string crlf;
    for (char c : manifest) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    put(fz + "/fuzz_manifest/crlf.tsv", crlf);
}

// Scene path: r, method/quant, iso, clamp step, dims, type, samples (fuzz_scene_table.cpp).
void writeSceneSeeds(const std::string& fz) {
    const std::string sc = fz + "/fuzz_scene_table/";
    Bytes sphere = {1, 1, 64 + 4, 0, 5, 5, 5, 0};
    for (int z = 0; z < 6; ++z)
        for (int y = 0; y < 6; ++y)
            for (int x = 0; x < 6; ++x)
                sphere.push_back(uint8_t(3 * ((x - 2.5) * (x - 2.5) + (y - 2.5) * (y - 2.5) + (z - 2.5) * (z - 2.5))));
    put(sc + "sphere-r3-cell.bin", sphere);
    Bytes clamp = sphere;
    clamp[0] = 2 + 0x10, clamp[1] = 0;  // r 4, exact96, clamp
    put(sc + "sphere-r4-exact96-clamp.bin", clamp);
    Bytes scale = sphere;
    scale[1] = 1 << 2 | 2 | 0x80, scale[2] = 255;  // scale mode, midpoint isovalue, zstd
    put(sc + "sphere-r2-scale-zstd.bin", scale);
    Bytes fl = {2, 1, 64, 0, 3, 3, 3, 2};
    for (int i = 0; i < 64; ++i) {
        const float f = float(i % 7) - 3.0f;
        uint8_t b[4];
        std::memcpy(b, &f, 4);
        fl.insert(fl.end(), b, b + 4);
    }
    put(sc + "float-r4.bin", fl);
}

// The encoder's input: pixel size selector, row length - 1, samples (fuzz/fuzz_png_deflate.cpp).
void writeDeflateSeeds(const std::string& fz) {
    const std::string d = fz + "/fuzz_png_deflate/";
    Bytes flat = {3, 63};
    flat.resize(2 + 64 * 20, 0);
    put(d + "flat", flat);
    Bytes gradient = {3, 127};
    for (int i = 0; i < 128 * 30; ++i) gradient.push_back(uint8_t(i / 4 * (i % 4 + 1)));
    put(d + "gradient", gradient);
    Bytes mixed = {7, 200};
    uint32_t state = 1;
    for (int i = 0; i < 201 * 25; ++i) {
        state = state * 1664525u + 1013904223u;
        mixed.push_back((i / 50) % 2 ? uint8_t(state >> 24) : uint8_t(i / 8));
    }
    put(d + "mixed", mixed);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fputs("usage: make_corpus FUZZ_CORPUS_DIR HOSTILE_FILES_DIR\n", stderr);
        return 2;
    }
    const std::string fz = argv[1], hf = argv[2];
    makeFolders(fz, hf);
    const SchemeEnumeration e3 = enumerateScheme(Scheme::Exact48, 3, 1);
    const GeneratedTable r3 = generateTable(e3, Method::EdgeCrossings, 1, 1);
    writeTableSeeds(fz, hf, e3, r3);
    writeHostileTables(hf, r3);
    writeWrongAnswerTables(hf, r3);
    writeOptionalSectionDeclaring16GiB(hf, r3);
    writeHdf5TableDeclaring(hf + "/h5-table-declares-3e7-entries.h5", 10, 30000000);
    writeHdf5TableDeclaring(hf + "/h5-table-declares-1e9-entries.h5", 10, 1000000000);
    writeHdf5TableDeclaring(hf + "/h5-table-r10-unwritten.h5", 10, expectedEntryCount(Scheme::Exact48, 10));
    writeHdf5VolumeUnwritten(hf + "/h5-volume-unwritten-2GiB.h5");
    put(hf + "/png-declares-512MiB.png", pngDeclaringHugeImage());
    writeNrrdSeeds(fz);
    writeNiftiSeeds(fz);
    writeHdf5ImageAndManifestSeeds(fz);
    writeSceneSeeds(fz);
    writeDeflateSeeds(fz);
    std::puts("make_corpus: written");
    return 0;
}
