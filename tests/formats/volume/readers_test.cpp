// SPDX-License-Identifier: BSD-3-Clause
// Each accepted NRRD, NIfTI-1 and raw variant (SPEC.md) read back from files written here.
#include "formats/volume/builtin.h"
#include "formats/volume/nrrd.h"
#include "formats/volume/readers.h"
#include "formats/volume/volume.h"
#include "tests/formats/volume_test_util.h"
#include "tests/skip.h"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

using namespace isoplane;
using namespace volume_test;

namespace {

void requireTestVolume(const Volume& v) {
    REQUIRE(v.dims == std::array<size_t, 3>{kX, kY, kZ});
    REQUIRE(v.type == ScalarType::Int16);
    REQUIRE(reinterpret_cast<uintptr_t>(v.data) % alignof(int16_t) == 0);
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) REQUIRE(v.value(x, y, z) == testValue(x, y, z));
}

const char* kHeader =
    "NRRD0004\n"
    "# a comment\n"
    "type: short\n"
    "dimension: 3\n"
    "sizes: 5 4 3\n"
    "spacings: 0.5 1 2.5\n";

}  // namespace

TEST_CASE("detached NRRD, little-endian raw data: mapped, values and spacing") {
    ScratchDir dir;
    writeFile(dir.file("v.raw"), testVolumeBytes());
    writeFile(dir.file("v.nhdr"), std::string(kHeader) + "endian: little\nencoding: raw\ndata file: v.raw\n");
    const Volume v = loadVolume(dir.file("v.nhdr"));
    requireTestVolume(v);
    CHECK(v.mapped);
    CHECK(v.spacing == std::array<double, 3>{0.5, 1, 2.5});
}

TEST_CASE("detached NRRD with an absolute data file path, line skip and byte skip") {
    ScratchDir dir;
    // 20 bytes before the samples: mapped from the page below; 21: copied, to stay aligned.
    for (const char* junk : {"XY", "XYZ"}) {
        writeFile(dir.file("v.raw"), concat(std::string("line one\nline two\n") + junk, testVolumeBytes()));
        writeFile(dir.file("v.nhdr"), std::string(kHeader) + "endian: little\nencoding: raw\nline skip: 2\n"
                                      "byte skip: " + std::to_string(std::strlen(junk)) +
                                      "\ndata file: " + dir.file("v.raw") + "\n");
        const Volume v = loadVolume(dir.file("v.nhdr"));
        requireTestVolume(v);
        CHECK(v.mapped == (std::strlen(junk) == 2));
    }
}

TEST_CASE("NRRD byte skip -1 takes the samples from the end of the file") {
    ScratchDir dir;
    writeFile(dir.file("v.raw"), concat("some leading junk of any length", testVolumeBytes()));
    writeFile(dir.file("v.nhdr"), std::string(kHeader) + "endian: little\nencoding: raw\nbyte skip: -1\ndata file: v.raw\n");
    requireTestVolume(loadVolume(dir.file("v.nhdr")));
}

TEST_CASE("big-endian NRRD data are byte-swapped into a heap copy") {
    ScratchDir dir;
    writeFile(dir.file("v.raw"), swapBytes(testVolumeBytes(), 2));
    writeFile(dir.file("v.nhdr"), std::string(kHeader) + "endian: big\nencoding: raw\ndata file: v.raw\n");
    const Volume v = loadVolume(dir.file("v.nhdr"));
    requireTestVolume(v);
    CHECK_FALSE(v.mapped);
}

TEST_CASE("attached NRRD with CRLF lines and key/value pairs") {
    ScratchDir dir;
    const std::string header =
        "NRRD0005\r\ntype: int16\r\ndimension: 3\r\nsizes: 5 4 3\r\nendian: little\r\n"
        "encoding: raw\r\nmodality:=CT\r\nspace directions: (2,0,0) (0,3,0) (0,0,0.25)\r\n"
        "space: right-anterior-superior\r\n\r\n";
    writeFile(dir.file("v.nrrd"), concat(header, testVolumeBytes()));
    const Volume v = loadVolume(dir.file("v.nrrd"));
    requireTestVolume(v);
    CHECK(v.mapped == (header.size() % 2 == 0));
    CHECK(v.spacing == std::array<double, 3>{2, 3, 0.25});
}

TEST_CASE("gzip NRRD, attached and detached, with byte skip inside the stream") {
    ScratchDir dir;
    const std::string header = std::string(kHeader) + "endian: little\nencoding: gzip\n";
    writeFile(dir.file("a.nrrd"), concat(header + "\n", gzipBytes(testVolumeBytes())));
    const Volume a = loadVolume(dir.file("a.nrrd"));
    requireTestVolume(a);
    CHECK_FALSE(a.mapped);

    std::vector<uint8_t> skipped = concat("0123456", testVolumeBytes());
    writeFile(dir.file("d.raw.gz"), gzipBytes(skipped));
    writeFile(dir.file("d.nhdr"), header + "byte skip: 7\ndata file: d.raw.gz\n");
    requireTestVolume(loadVolume(dir.file("d.nhdr")));

    // Big-endian and compressed together.
    writeFile(dir.file("b.raw.gz"), gzipBytes(swapBytes(testVolumeBytes(), 2)));
    writeFile(dir.file("b.nhdr"), std::string(kHeader) + "endian: big\nencoding: gz\ndata file: b.raw.gz\n");
    requireTestVolume(loadVolume(dir.file("b.nhdr")));
}

TEST_CASE("gzip NRRD of a shared dataset equals its raw file") {
    const std::string raw = std::string(ISOPLANE_SHARED_DATA) + "/headsq/headsq_64x64x93_int16le.raw";
    if (!isoplane_test::skipUnlessPresent(raw)) return;
    const std::vector<uint8_t> bytes = readFile(raw);
    REQUIRE(!bytes.empty());
    ScratchDir dir;
    writeFile(dir.file("h.nrrd"), concat("NRRD0004\ntype: short\ndimension: 3\nsizes: 64 64 93\n"
                                         "spacings: 3.2 3.2 1.5\nendian: little\nencoding: gzip\n\n",
                                         gzipBytes(bytes)));
    const Volume v = loadVolume(dir.file("h.nrrd"));
    REQUIRE(v.byteCount() == bytes.size());
    CHECK(std::memcmp(v.data, bytes.data(), bytes.size()) == 0);
}

TEST_CASE("4-D NRRD with a size-1 axis is a 3-D volume") {
    ScratchDir dir;
    writeFile(dir.file("v.raw"), testVolumeBytes());
    writeFile(dir.file("f.nhdr"), "NRRD0004\ntype: short\ndimension: 4\nsizes: 1 5 4 3\n"
                                  "spacings: nan 0.5 1 2.5\nendian: little\nencoding: raw\ndata file: v.raw\n");
    const Volume f = loadVolume(dir.file("f.nhdr"));
    requireTestVolume(f);
    CHECK(f.spacing == std::array<double, 3>{0.5, 1, 2.5});
    writeFile(dir.file("l.nhdr"), "NRRD0004\ntype: short\ndimension: 4\nsizes: 5 4 3 1\n"
                                  "endian: little\nencoding: raw\ndata file: v.raw\n");
    requireTestVolume(loadVolume(dir.file("l.nhdr")));
}

TEST_CASE("every NRRD type spelling maps to its scalar type") {
    const std::pair<const char*, ScalarType> cases[] = {
        {"signed char", ScalarType::Int8}, {"int8", ScalarType::Int8}, {"int8_t", ScalarType::Int8},
        {"uchar", ScalarType::UInt8}, {"unsigned char", ScalarType::UInt8}, {"uint8", ScalarType::UInt8},
        {"uint8_t", ScalarType::UInt8}, {"short", ScalarType::Int16}, {"short int", ScalarType::Int16},
        {"signed short", ScalarType::Int16}, {"signed short int", ScalarType::Int16},
        {"int16", ScalarType::Int16}, {"int16_t", ScalarType::Int16}, {"ushort", ScalarType::UInt16},
        {"unsigned short", ScalarType::UInt16}, {"unsigned short int", ScalarType::UInt16},
        {"uint16", ScalarType::UInt16}, {"uint16_t", ScalarType::UInt16}, {"int", ScalarType::Int32},
        {"signed int", ScalarType::Int32}, {"int32", ScalarType::Int32}, {"int32_t", ScalarType::Int32},
        {"uint", ScalarType::UInt32}, {"unsigned int", ScalarType::UInt32},
        {"uint32", ScalarType::UInt32}, {"uint32_t", ScalarType::UInt32},
        {"float", ScalarType::Float32}, {"double", ScalarType::Float64},
    };
    for (const auto& c : cases) {
        INFO(c.first);
        const std::string text = std::string("NRRD0001\ntype: ") + c.first +
                                 "\ndimension: 3\nsizes: 2 3 4\nendian: big\nencoding: raw\n";
        const NrrdHeader h = parseNrrdHeader(text.data(), text.size(), "t.nhdr");
        CHECK(h.type == c.second);
        CHECK(h.dims == std::array<size_t, 3>{2, 3, 4});
        CHECK(h.big_endian);
        CHECK_FALSE(h.blank_line);
    }
}

TEST_CASE("each scalar type's samples come back as stored, both byte orders") {
    ScratchDir dir;
    const std::pair<const char*, ScalarType> types[] = {
        {"int8", ScalarType::Int8},   {"uint8", ScalarType::UInt8},   {"int16", ScalarType::Int16},
        {"uint16", ScalarType::UInt16}, {"int32", ScalarType::Int32}, {"uint32", ScalarType::UInt32},
        {"float", ScalarType::Float32}, {"double", ScalarType::Float64}};
    for (const auto& t : types) {
        for (const char* endian : {"little", "big"}) {
            INFO(t.first << " " << endian);
            const size_t size = scalarSize(t.second);
            std::vector<uint8_t> bytes;
            std::vector<double> expect;
            for (int i = 0; i < 8; ++i) {
                // Values each type holds exactly, negative only for signed types.
                const bool is_signed = t.second == ScalarType::Int8 || t.second == ScalarType::Int16 ||
                                       t.second == ScalarType::Int32 || t.second == ScalarType::Float32 ||
                                       t.second == ScalarType::Float64;
                const double value = is_signed ? (i * 37 % 101) - 50 : (i * 37 % 101);
                expect.push_back(t.second == ScalarType::Float32 || t.second == ScalarType::Float64 ? value + 0.25 : value);
                uint8_t buf[8];
                switch (t.second) {
                    case ScalarType::Int8: { int8_t s = int8_t(value); std::memcpy(buf, &s, 1); break; }
                    case ScalarType::UInt8: { uint8_t s = uint8_t(value); std::memcpy(buf, &s, 1); break; }
                    case ScalarType::Int16: { int16_t s = int16_t(value); std::memcpy(buf, &s, 2); break; }
                    case ScalarType::UInt16: { uint16_t s = uint16_t(value); std::memcpy(buf, &s, 2); break; }
                    case ScalarType::Int32: { int32_t s = int32_t(value); std::memcpy(buf, &s, 4); break; }
                    case ScalarType::UInt32: { uint32_t s = uint32_t(value); std::memcpy(buf, &s, 4); break; }
                    case ScalarType::Float32: { float s = float(value + 0.25); std::memcpy(buf, &s, 4); break; }
                    case ScalarType::Float64: { double s = value + 0.25; std::memcpy(buf, &s, 8); break; }
                }
                bytes.insert(bytes.end(), buf, buf + size);
            }
            if (std::string(endian) == "big") bytes = swapBytes(bytes, size);
            writeFile(dir.file("t.raw"), bytes);
            writeFile(dir.file("t.nhdr"), std::string("NRRD0004\ntype: ") + t.first +
                                              "\ndimension: 3\nsizes: 2 2 2\nendian: " + endian +
                                              "\nencoding: raw\ndata file: t.raw\n");
            const Volume v = loadVolume(dir.file("t.nhdr"));
            CHECK(v.type == t.second);
            for (size_t i = 0; i < 8; ++i) CHECK(v.value(i & 1, (i >> 1) & 1, i >> 2) == expect[i]);
        }
    }
}

TEST_CASE("NIfTI-1 .nii and .nii.gz, little- and big-endian, scl_slope carried as value_scale") {
    ScratchDir dir;
    NiftiBytes h({5, 4, 3}, 4, 16, {0.5f, 1.0f, 2.5f});
    h.put<float>(112, 2.0f);   // scl_slope
    h.put<float>(116, -1.0f);  // scl_inter
    h.put<int16_t>(40, 4);     // dim[0] = 4 with dim[4] = 1
    const std::vector<uint8_t> data = testVolumeBytes();

    writeFile(dir.file("le.nii"), concat(std::string(h.b.begin(), h.b.end()), data));
    const Volume le = loadVolume(dir.file("le.nii"));
    requireTestVolume(le);
    CHECK(le.mapped);
    CHECK(le.spacing == std::array<double, 3>{0.5, 1, 2.5});
    CHECK(le.value_scale == 2.0);
    CHECK(le.value_offset == -1.0);

    const std::vector<uint8_t> be_header = h.bigEndian();
    writeFile(dir.file("be.nii"), concat(std::string(be_header.begin(), be_header.end()), swapBytes(data, 2)));
    const Volume be = loadVolume(dir.file("be.nii"));
    requireTestVolume(be);
    CHECK_FALSE(be.mapped);
    CHECK(be.spacing == le.spacing);
    CHECK(be.value_scale == 2.0);

    writeFile(dir.file("le.nii.gz"), gzipBytes(concat(std::string(h.b.begin(), h.b.end()), data)));
    const Volume gz = loadVolume(dir.file("le.nii.gz"));
    requireTestVolume(gz);
    CHECK_FALSE(gz.mapped);

    // A larger vox_offset (an extension block) moves the data.
    NiftiBytes x({5, 4, 3}, 4, 16);
    x.put<float>(108, 400.0f);
    x.b.resize(400, 0xAB);
    writeFile(dir.file("ext.nii"), concat(std::string(x.b.begin(), x.b.end()), data));
    requireTestVolume(loadVolume(dir.file("ext.nii")));
}

TEST_CASE("headerless raw files: header bytes and big-endian layouts") {
    ScratchDir dir;
    writeFile(dir.file("v.bin"), concat("HDR!", swapBytes(testVolumeBytes(), 2)));
    VolumeLoadOptions options;
    options.have_raw_layout = true;
    options.raw.dims = {kX, kY, kZ};
    options.raw.type = ScalarType::Int16;
    options.raw.big_endian = true;
    options.raw.header_bytes = 4;
    options.raw.spacing = {1, 2, 3};
    const Volume v = loadVolume(dir.file("v.bin"), options);
    requireTestVolume(v);
    CHECK(v.spacing == std::array<double, 3>{1, 2, 3});
}

TEST_CASE("a 1024^3 uint8 raw volume is memory-mapped, not copied") {
    ScratchDir dir;
    const std::string path = dir.file("big.raw");
    const int fd = open(path.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
    REQUIRE(fd >= 0);
    // A sparse file: 1 GiB of zeros that takes no disk space, with one marked sample at the end.
    const off_t bytes = off_t(1) << 30;
    REQUIRE(ftruncate(fd, bytes) == 0);
    const uint8_t mark = 77;
    REQUIRE(pwrite(fd, &mark, 1, bytes - 1) == 1);
    close(fd);
    VolumeLoadOptions options;
    options.have_raw_layout = true;
    options.raw.dims = {1024, 1024, 1024};
    const Volume v = loadVolume(path, options);
    CHECK(v.mapped);
    CHECK(v.byteCount() == uint64_t(bytes));
    CHECK(v.value(1023, 1023, 1023) == 77);
    CHECK(v.value(512, 100, 3) == 0);
}

// GDCM's libraries build their dictionaries when loaded; the readers leave them to the module of
// formats/volume/dicom_slice.h, so a program that reads no DICOM file never maps them.
TEST_CASE("reading volumes other than DICOM never maps GDCM's libraries") {
    const Volume v = loadVolumeOrBuiltin("builtin:sphere:16");
    CHECK(v.dims[0] == 16);
    std::ifstream maps("/proc/self/maps");
    const std::string mapped((std::istreambuf_iterator<char>(maps)), std::istreambuf_iterator<char>());
    CHECK_THAT(mapped, Catch::Contains("[stack]"));  // the maps were read
    CHECK_THAT(mapped, !Catch::Contains("libgdcm"));
}

TEST_CASE("the readers' helper folders start with $ISOPLANE_LIBEXEC and include the build's programs") {
    ::setenv("ISOPLANE_LIBEXEC", "/nonexistent/libexec", 1);
    const std::vector<std::string> folders = helperFolders();
    ::unsetenv("ISOPLANE_LIBEXEC");
    REQUIRE(!folders.empty());
    CHECK(folders.front() == "/nonexistent/libexec");
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    REQUIRE(n > 0);
    const std::string path(exe, size_t(n));
    const std::string exe_folder = path.substr(0, path.rfind('/'));
    CHECK(std::find(folders.begin(), folders.end(), exe_folder) != folders.end());
}
