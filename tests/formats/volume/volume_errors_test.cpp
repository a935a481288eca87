// SPDX-License-Identifier: BSD-3-Clause
// Every rejection path of the NRRD, NIfTI-1 and raw readers: each message names the file and the
// field at fault (SPEC.md, "Errors").
#include "formats/volume/builtin.h"
#include "formats/volume/nifti.h"
#include "formats/volume/nrrd.h"
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "tests/formats/volume_test_util.h"

#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <limits>
#include <random>

using namespace isoplane;
using namespace volume_test;
using Catch::Contains;

namespace {

const std::string kGood =
    "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nendian: little\nencoding: raw\ndata file: v.raw\n";

// Writes v.raw (the test volume) and v.nhdr with `header`, then loads v.nhdr.
Volume loadHeader(const ScratchDir& dir, const std::string& header) {
    writeFile(dir.file("v.raw"), testVolumeBytes());
    writeFile(dir.file("v.nhdr"), header);
    return loadVolume(dir.file("v.nhdr"));
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the good header used below loads") {
    ScratchDir dir;
    CHECK(loadHeader(dir, kGood).voxelCount() == kX * kY * kZ);
}

TEST_CASE("NRRD header errors name the file and the field") {
    ScratchDir dir;
    const std::string f = dir.file("v.nhdr");
    auto fails = [&](const std::string& header, const std::string& what) {
        INFO(header);
        REQUIRE_THROWS_AS(loadHeader(dir, header), Error);
        REQUIRE_THROWS_WITH(loadHeader(dir, header), Contains(f) && Contains(what));
    };
    fails(replaced(kGood, "NRRD0004", "NRRX0004"), "magic");
    fails(replaced(kGood, "NRRD0004", "NRRD0007"), "NRRD version 7");
    fails(replaced(kGood, "type: short\n", ""), "field 'type' is missing");
    fails(replaced(kGood, "sizes: 5 4 3\n", ""), "field 'sizes' is missing");
    fails(replaced(kGood, "encoding: raw\n", ""), "field 'encoding' is missing");
    fails(replaced(kGood, "endian: little\n", ""), "field 'endian' is missing");
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 4"), "field 'sizes' has 2 values, expected 3");
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 -4 3"), "field 'sizes'");
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 0 3"), "field 'sizes'");
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 4x 3"), "field 'sizes'");
    fails(replaced(kGood, "dimension: 3", "dimension: 2"), "field 'dimension' is 2");
    fails(replaced(replaced(kGood, "dimension: 3", "dimension: 4"), "sizes: 5 4 3", "sizes: 2 5 4 3"),
          "field 'sizes'");
    fails(replaced(kGood, "type: short", "type: int64"), "field 'type' is 'int64'");
    fails(replaced(kGood, "type: short", "type: block"), "field 'type'");
    fails(replaced(kGood, "type: short", "type: quaternion"), "field 'type' value 'quaternion'");
    fails(replaced(kGood, "encoding: raw", "encoding: bzip2"), "field 'encoding' is 'bzip2'");
    fails(replaced(kGood, "encoding: raw", "encoding: rot13"), "field 'encoding' value 'rot13'");
    fails(replaced(kGood, "endian: little", "endian: middle"), "field 'endian'");
    fails(kGood + "spacings: 1 nan 1\n", "field 'spacings'");
    fails(kGood + "spacings: 1 0 1\n", "field 'spacings'");
    fails(kGood + "spacings: 1 1\n", "field 'spacings' has 2 values, expected 3");
    fails(kGood + "spacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n", "'space directions'");
    fails(kGood + "space directions: (1,0,0) (1,1,0) (0,0,1)\n", "field 'space directions'");
    fails(kGood + "space directions: (1,0,0) none (0,0,1)\n", "field 'space directions'");
    fails(kGood + "space directions: (1,0,0) [0,1,0] (0,0,1)\n", "field 'space directions'");
    fails(kGood + "type: short\n", "field 'type' appears twice");
    fails(kGood + "colour: blue\n", "field 'colour' is not a NRRD field");
    fails(kGood + "this line has no separator\n", "is not a 'field: value' line");
    fails(kGood + "byte skip: -2\n", "field 'byte skip'");
    fails(kGood + "line skip: many\n", "field 'line skip'");
    fails(replaced(kGood, "data file: v.raw", "data file: LIST"), "field 'data file'");
    fails(replaced(kGood, "data file: v.raw", "data file: slice%03d.raw 1 10 1"), "field 'data file'");
    fails(replaced(kGood, "encoding: raw", "encoding: gzip") + "byte skip: -1\n", "field 'byte skip'");
}

TEST_CASE("NRRD data errors: truncation, skips, missing or bad data files") {
    ScratchDir dir;
    const std::string f = dir.file("v.nhdr");
    auto fails = [&](const std::string& header, const std::string& what) {
        INFO(header);
        REQUIRE_THROWS_WITH(loadHeader(dir, header), Contains(f) && Contains(what));
    };
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 4 4"), "truncated");
    fails(replaced(kGood, "sizes: 5 4 3", "sizes: 5 4 4"), "field 'sizes' (5 x 4 x 4 int16) needs 160 bytes");
    fails(kGood + "byte skip: 1\n", "truncated");
    fails(kGood + "byte skip: 100000\n", "field 'byte skip'");
    fails(kGood + "line skip: 100000\n", "field 'line skip'");
    fails(replaced(kGood, "data file: v.raw", "data file: nowhere.raw"), "data file");
    fails(replaced(kGood, "data file: v.raw", "data file: nowhere.raw"), "nowhere.raw");
    fails(replaced(kGood, "data file: v.raw\n", ""), "field 'data file' is missing");
    // gzip: a stream that is not gzip, a corrupt one, and one that ends early.
    fails(replaced(kGood, "encoding: raw", "encoding: gzip"), "field 'encoding' says gzip");
    std::vector<uint8_t> gz = gzipBytes(testVolumeBytes());
    for (size_t i = 20; i < gz.size() - 8; ++i) gz[i] ^= 0x5A;
    writeFile(dir.file("bad.gz"), gz);
    fails(replaced(replaced(kGood, "encoding: raw", "encoding: gzip"), "v.raw", "bad.gz"), "bad.gz' is corrupt");
    writeFile(dir.file("short.gz"), gzipBytes(std::vector<uint8_t>(100, 1)));
    fails(replaced(replaced(kGood, "encoding: raw", "encoding: gzip"), "v.raw", "short.gz"), "truncated");
    // An attached file without the blank line, and an attached file with no data at all.
    writeFile(dir.file("a.nrrd"), replaced(kGood, "data file: v.raw\n", ""));
    REQUIRE_THROWS_WITH(loadVolume(dir.file("a.nrrd")), Contains(dir.file("a.nrrd")) && Contains("field 'data file'"));
    writeFile(dir.file("b.nrrd"), replaced(kGood, "data file: v.raw\n", "\n"));
    REQUIRE_THROWS_WITH(loadVolume(dir.file("b.nrrd")), Contains(dir.file("b.nrrd")) && Contains("truncated"));
    REQUIRE_THROWS_WITH(loadVolume(dir.file("none.nhdr")), Contains(dir.file("none.nhdr")) && Contains("cannot open"));
}

TEST_CASE("NRRD headers up to the 1 MiB limit load; a longer one is refused") {
    // The reader sizes its buffer by the file and grows it to the limit only for a longer file:
    // headers of every length up to the limit, detached and attached, read whole.
    ScratchDir dir;
    auto comments = [](size_t bytes) {  // whole comment lines of about `bytes` bytes
        const std::string line = "# " + std::string(76, 'c') + "\n";
        std::string s;
        while (s.size() + line.size() <= bytes) s += line;
        return s;
    };
    const std::string magic = "NRRD0004\n";
    for (const size_t pad : {size_t(0), size_t(4095), size_t(600) << 10, (size_t(1) << 20) - 400}) {
        INFO(pad);
        const std::string detached = magic + comments(pad) + kGood.substr(magic.size());
        CHECK(detached.size() <= (size_t(1) << 20));
        CHECK(loadHeader(dir, detached).voxelCount() == kX * kY * kZ);
        std::vector<uint8_t> attached;
        const std::string text = replaced(detached, "data file: v.raw\n", "\n");
        attached.assign(text.begin(), text.end());
        const std::vector<uint8_t> data = testVolumeBytes();
        attached.insert(attached.end(), data.begin(), data.end());
        writeFile(dir.file("a.nrrd"), attached);
        CHECK(loadVolume(dir.file("a.nrrd")).voxelCount() == kX * kY * kZ);
    }
    const std::string longer = magic + comments((size_t(1) << 20) + 4096) + kGood.substr(magic.size());
    REQUIRE_THROWS_WITH(loadHeader(dir, longer), Contains(dir.file("v.nhdr")) && Contains("longer than 1 MiB"));
}

TEST_CASE("overflowing or oversized NRRD dims are refused before any allocation") {
    ScratchDir dir;
    const std::string f = dir.file("v.nhdr");
    // Each axis fits in 64 bits; the product does not.
    REQUIRE_THROWS_WITH(loadHeader(dir, replaced(kGood, "sizes: 5 4 3", "sizes: 4294967296 4294967296 4294967296")),
                        Contains(f) && Contains("field 'sizes'"));
    REQUIRE_THROWS_WITH(loadHeader(dir, replaced(kGood, "sizes: 5 4 3", "sizes: 99999999999999999999 1 1")),
                        Contains(f) && Contains("field 'sizes'"));
    // 2^41 bytes: over the 2^40 limit although the product is representable.
    REQUIRE_THROWS_WITH(loadHeader(dir, replaced(kGood, "sizes: 5 4 3", "sizes: 16384 16384 4096")),
                        Contains(f) && Contains("2^40"));
    // 512 GiB of gzip-compressed samples: more than this machine's memory, refused up front.
    writeFile(dir.file("tiny.gz"), gzipBytes(std::vector<uint8_t>(10, 0)));
    const std::string big = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8192 8192 8192\nencoding: gzip\ndata file: tiny.gz\n";
    REQUIRE_THROWS_WITH(loadHeader(dir, big), Contains(f) && Contains("physical memory"));
}

TEST_CASE("a gzip volume is bounded by what its stream can hold and by the process's limits before inflating") {
    ScratchDir dir;
    const std::string f = dir.file("v.nhdr");
    // 100 MB declared, a stream of a few dozen bytes: deflate cannot expand that far.
    writeFile(dir.file("tiny.gz"), gzipBytes(std::vector<uint8_t>(10, 0)));
    const std::string declared = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1000 1000 100\nencoding: gzip\ndata file: tiny.gz\n";
    REQUIRE_THROWS_WITH(loadHeader(dir, declared), Contains(f) && Contains("inflate to at most") && Contains("tiny.gz"));
    // 2 GB declared under an address-space limit 512 MB above what the process uses: the limit
    // is named before the stream is looked at (or the memory available, on a small machine).
    const std::string large = replaced(declared, "sizes: 1000 1000 100", "sizes: 2000 1000 1000");
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer's shadow memory is most of the address space a process uses: a limit a
    // little above it means nothing here.
    return;
#endif
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        unsigned long long pages = 0;
        if (FILE* statm = std::fopen("/proc/self/statm", "r")) {
            if (std::fscanf(statm, "%llu", &pages) != 1) pages = 0;
            std::fclose(statm);
        }
        const rlim_t bytes = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + (rlim_t(512) << 20);
        const rlimit limit{bytes, bytes};
        setrlimit(RLIMIT_AS, &limit);
        try {
            loadHeader(dir, large);
        } catch (const Error& e) {
            const std::string m = e.what();
            _exit(m.find("address space limit") != std::string::npos || m.find("available now") != std::string::npos ? 1 : 3);
        } catch (...) {
            _exit(4);
        }
        _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
}

TEST_CASE("random corruptions of a header give Error or a volume, never a crash") {
    std::mt19937 rng(12345);
    const std::string base = kGood + "spacings: 1 2 3\n# comment\nkey:=value\n";
    for (int trial = 0; trial < 3000; ++trial) {
        std::string h = base;
        const int edits = 1 + int(rng() % 4);
        for (int e = 0; e < edits; ++e) {
            const size_t at = rng() % h.size();
            switch (rng() % 3) {
                case 0: h[at] = char(rng() % 256); break;
                case 1: h.erase(at, 1 + rng() % 4); break;
                default: h.insert(at, 1, char(" :\n0-9(,)#"[rng() % 11])); break;
            }
            if (h.empty()) h = "N";
        }
        try {
            const NrrdHeader parsed = parseNrrdHeader(h.data(), h.size(), "fuzz.nhdr");
            CHECK(parsed.dims[0] * parsed.dims[1] * parsed.dims[2] >= 1);
        } catch (const Error& e) {
            CHECK_THAT(e.what(), Contains("fuzz.nhdr: "));
        }
    }
}

TEST_CASE("NIfTI-1 errors name the file and the field") {
    ScratchDir dir;
    const std::vector<uint8_t> data = testVolumeBytes();
    auto fails = [&](const NiftiBytes& h, const std::string& what, bool gzip = false, size_t keep = SIZE_MAX) {
        const std::string path = dir.file(gzip ? "v.nii.gz" : "v.nii");
        std::vector<uint8_t> bytes = concat(std::string(h.b.begin(), h.b.end()), data);
        bytes.resize(std::min(keep, bytes.size()));
        writeFile(path, gzip ? gzipBytes(bytes) : bytes);
        INFO(what);
        REQUIRE_THROWS_WITH(loadVolume(path), Contains(path) && Contains(what));
    };
    const NiftiBytes good({5, 4, 3}, 4, 16);
    { writeFile(dir.file("ok.nii"), concat(std::string(good.b.begin(), good.b.end()), data));
      CHECK(loadVolume(dir.file("ok.nii")).voxelCount() == kX * kY * kZ); }
    NiftiBytes h = good;
    h.put<int32_t>(0, 349);
    fails(h, "field 'sizeof_hdr' is 349");
    h = good;
    h.put<int32_t>(0, 540);
    fails(h, "NIfTI-2");
    h = good;
    std::memcpy(h.b.data() + 344, "ni1\0", 4);
    fails(h, "field 'magic'");
    h = good;
    std::memcpy(h.b.data() + 344, "\0\0\0\0", 4);
    fails(h, "field 'magic'");
    h = good;
    h.put<int16_t>(40, 2);
    fails(h, "field 'dim[0]' is 2");
    h = good;
    h.put<int16_t>(40, 4);
    h.put<int16_t>(48, 7);
    fails(h, "field 'dim[4]' is 7");
    h = good;
    h.put<int16_t>(44, 0);
    fails(h, "field 'dim[2]' is 0");
    h = good;
    h.put<int16_t>(70, 128);  // DT_RGB24
    fails(h, "field 'datatype' is 128");
    h = good;
    h.put<int16_t>(72, 8);
    fails(h, "field 'bitpix' is 8");
    h = good;
    h.put<float>(80, std::numeric_limits<float>::quiet_NaN());
    fails(h, "field 'pixdim[1]'");
    h = good;
    h.put<float>(108, 100.0f);
    fails(h, "field 'vox_offset'");
    h = good;
    h.put<float>(108, 352.5f);
    fails(h, "field 'vox_offset'");
    h = good;
    h.put<float>(108, 1e7f);
    fails(h, "field 'vox_offset'");
    fails(h, "field 'vox_offset'", true);
    fails(good, "truncated", false, 352 + 100);
    fails(good, "field 'dim'", true, 352 + 100);
    fails(good, "field 'sizeof_hdr'", false, 200);
    fails(good, "348-byte", true, 200);
}

TEST_CASE("NIfTI-1 header parser rejects every short buffer") {
    const NiftiBytes good({5, 4, 3}, 4, 16);
    for (size_t n = 0; n < kNiftiHeaderBytes; ++n)
        REQUIRE_THROWS_WITH(parseNiftiHeader(good.b.data(), n, "x.nii"), Contains("x.nii: ") && Contains("sizeof_hdr"));
    CHECK(parseNiftiHeader(good.b.data(), kNiftiHeaderBytes, "x.nii").dims == std::array<size_t, 3>{5, 4, 3});
}

TEST_CASE("raw layout errors") {
    ScratchDir dir;
    writeFile(dir.file("v.bin"), testVolumeBytes());
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin")), Contains(dir.file("v.bin")) && Contains("no raw layout"));
    VolumeLoadOptions o;
    o.have_raw_layout = true;
    o.raw.type = ScalarType::Int16;
    o.raw.dims = {kX, kY, kZ + 1};
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin"), o), Contains(dir.file("v.bin")) && Contains("truncated") &&
                                                             Contains("field 'raw dims'"));
    o.raw.dims = {kX, kY, kZ - 1};
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin"), o), Contains(dir.file("v.bin")) && Contains("raw dims"));
    o.raw.dims = {kX, 0, kZ};
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin"), o), Contains(dir.file("v.bin")) && Contains("raw dims"));
    o.raw.dims = {kX, kY, kZ};
    o.raw.spacing = {1, -1, 1};
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin"), o), Contains(dir.file("v.bin")) && Contains("spacing"));
    o.raw.spacing = {1, 1, 1};
    o.raw.header_bytes = 1000;
    REQUIRE_THROWS_WITH(loadVolume(dir.file("v.bin"), o), Contains(dir.file("v.bin")) && Contains("raw header bytes"));
}

TEST_CASE("built-in specs: unknown names and bad sizes") {
    REQUIRE_THROWS_WITH(loadVolumeOrBuiltin("builtin:cube"), Contains("builtin:cube") && Contains("unknown built-in"));
    REQUIRE_THROWS_WITH(loadVolumeOrBuiltin("builtin:sphere:12x"), Contains("builtin:sphere:12x") && Contains("size"));
    REQUIRE_THROWS_WITH(loadVolumeOrBuiltin("builtin:sphere:1"), Contains("size 1"));
    REQUIRE_THROWS_WITH(loadVolumeOrBuiltin("builtin:marschner-lobb:"), Contains("size"));
}
