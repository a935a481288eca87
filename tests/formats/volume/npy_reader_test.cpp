// SPDX-License-Identifier: BSD-3-Clause
// The .npy reader (SPEC.md, "NumPy .npy"): files as numpy.save writes them, in both orders and
// byte orders and all three format versions, and the malformed headers it must refuse.
#include "formats/volume/npy.h"
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "tests/formats/volume_test_util.h"

#include <catch2/catch.hpp>

#include <cstring>

using namespace isoplane;
using namespace volume_test;
using Catch::Contains;

namespace {

// A .npy file as numpy.save writes it: magic, version, little-endian header length, the dict
// padded with spaces to a multiple of 64 bytes and ended by '\n', then the samples.
std::vector<uint8_t> npyFile(const std::string& dict, const std::vector<uint8_t>& samples, int major = 1) {
    const size_t preamble = major == 1 ? 10 : 12;
    std::string header = dict;
    while ((preamble + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::vector<uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', uint8_t(major), 0};
    const size_t len = header.size();
    for (size_t i = 0; i < preamble - 8; ++i) out.push_back(uint8_t(len >> (8 * i)));
    out.insert(out.end(), header.begin(), header.end());
    out.insert(out.end(), samples.begin(), samples.end());
    return out;
}

// Samples of a 4 x 3 x 2 (X x Y x Z) volume, value(x, y, z) = x + 10 y + 100 z, as the file of
// the array a[z, y, x] (shape (2, 3, 4)) holds them: x fastest in C order, z fastest in Fortran
// order (numpy.save(np.asfortranarray(a))), which numpy.load gives back as the same array.
template <class T>
std::vector<uint8_t> samples(bool big_endian, bool fortran = false) {
    std::vector<uint8_t> out;
    for (int i = 0; i < 24; ++i) {
        const int x = fortran ? i / 6 : i % 4, y = fortran ? i / 2 % 3 : i / 4 % 3, z = fortran ? i % 2 : i / 12;
        const T v = T(x + 10 * y + 100 * z);
        uint8_t b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (big_endian) std::reverse(b, b + sizeof(T));
        out.insert(out.end(), b, b + sizeof(T));
    }
    return out;
}

void checkValues(const Volume& v) {
    REQUIRE(v.dims == std::array<size_t, 3>{4, 3, 2});
    CHECK(v.spacing == std::array<double, 3>{1, 1, 1});
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) CHECK(v.value(size_t(x), size_t(y), size_t(z)) == x + 10 * y + 100 * z);
}

}  // namespace

TEST_CASE(".npy volumes load in C and Fortran order, both byte orders and every version") {
    ScratchDir dir;
    const std::string f = dir.file("v.npy");
    struct Case {
        const char* descr;
        ScalarType type;
        std::vector<uint8_t> le, be, le_fortran, be_fortran;
    };
    const Case cases[] = {
        {"u1", ScalarType::UInt8, samples<uint8_t>(false), samples<uint8_t>(false), samples<uint8_t>(false, true), samples<uint8_t>(false, true)},
        {"i2", ScalarType::Int16, samples<int16_t>(false), samples<int16_t>(true), samples<int16_t>(false, true), samples<int16_t>(true, true)},
        {"u2", ScalarType::UInt16, samples<uint16_t>(false), samples<uint16_t>(true), samples<uint16_t>(false, true), samples<uint16_t>(true, true)},
        {"i4", ScalarType::Int32, samples<int32_t>(false), samples<int32_t>(true), samples<int32_t>(false, true), samples<int32_t>(true, true)},
        {"u4", ScalarType::UInt32, samples<uint32_t>(false), samples<uint32_t>(true), samples<uint32_t>(false, true), samples<uint32_t>(true, true)},
        {"f4", ScalarType::Float32, samples<float>(false), samples<float>(true), samples<float>(false, true), samples<float>(true, true)},
        {"f8", ScalarType::Float64, samples<double>(false), samples<double>(true), samples<double>(false, true), samples<double>(true, true)},
    };
    for (const Case& c : cases) {
        const bool one_byte = std::strcmp(c.descr, "u1") == 0;
        for (int big = 0; big < 2; ++big)
            for (int major = 1; major <= 3; ++major) {
                const std::string order = one_byte ? "|" : big ? ">" : "<";
                INFO(order << c.descr << " version " << major);
                writeFile(f, npyFile("{'descr': '" + order + c.descr + "', 'fortran_order': False, 'shape': (2, 3, 4), }",
                                     big ? c.be : c.le, major));
                const Volume v = loadVolume(f);
                CHECK(v.type == c.type);
                // Samples in host order at an offset of 64 bytes are mapped in place.
                CHECK(v.mapped == (big == 0 || one_byte));
                checkValues(v);
                // Fortran order, the same shape: the same array, so the same volume, reordered.
                writeFile(f, npyFile("{\"shape\": (2, 3, 4), \"fortran_order\": True, \"descr\": \"" + order + c.descr +
                                         "\"}",
                                     big ? c.be_fortran : c.le_fortran, major));
                const Volume fortran = loadVolume(f);
                CHECK_FALSE(fortran.mapped);
                checkValues(fortran);
            }
    }
    // The int8 descr numpy writes, with Python 2's long suffixes.
    writeFile(f, npyFile("{'descr': '|i1', 'fortran_order': False, 'shape': (2L, 3L, 4L), }", samples<int8_t>(false)));
    checkValues(loadVolume(f));
    VolumeLoadOptions copy;
    copy.allow_mmap = false;
    CHECK_FALSE(loadVolume(f, copy).mapped);
}

TEST_CASE("malformed .npy files are refused with the file and the problem") {
    ScratchDir dir;
    const std::string f = dir.file("v.npy");
    const std::vector<uint8_t> data = samples<uint16_t>(false);
    const std::string good = "{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4), }";
    auto fails = [&](const std::vector<uint8_t>& bytes, const std::string& what) {
        writeFile(f, bytes);
        INFO(what);
        REQUIRE_THROWS_AS(loadVolume(f), Error);
        REQUIRE_THROWS_WITH(loadVolume(f), Contains(f) && Contains(what));
    };
    auto header = [&](const std::string& dict) { return npyFile(dict, data); };
    // The good file loads, so every failure below is the edit's doing.
    writeFile(f, header(good));
    CHECK(loadVolume(f).voxelCount() == 24);

    fails({}, "shorter than the 10-byte");
    fails({'N', 'U', 'M', 'P', 'Y', 'X', 1, 0, 0, 0, 0, 0}, "magic");
    std::vector<uint8_t> v9 = header(good);
    v9[6] = 9;
    fails(v9, "version 9.0");
    std::vector<uint8_t> long_header = header(good);
    long_header[9] = 0x7f;  // the header length now runs past the end of the file
    fails(long_header, "is truncated: the .npy header claims");
    std::vector<uint8_t> huge = npyFile(good, data, 2);
    huge[11] = 0x40;  // 1 GiB of header
    fails(huge, "more than the 1 MiB");
    std::vector<uint8_t> no_newline = header(good);
    no_newline[10 + 117] = ' ';  // the '\n' at the end of the 128-byte preamble
    fails(no_newline, "does not end with a newline");

    fails(header("'descr': '<u2'"), "lacks '{' at its start");
    fails(header("{'descr': '<u2', 'fortran_order': False}"), "lacks the key 'shape'");
    fails(header("{'fortran_order': False, 'shape': (2, 3, 4)}"), "lacks the key 'descr'");
    fails(header("{'descr': '<u2', 'shape': (2, 3, 4)}"), "lacks the key 'fortran_order'");
    fails(header("{'descr': '<u2', 'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4)}"), "names 'descr' twice");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4), 'extra': 1}"), "the key 'extra'");
    fails(header("{'descr': '<u2', 'fortran_order': 0, 'shape': (2, 3, 4)}"), "neither True nor False");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (6, 4)}"), "has 2 axes");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (1, 2, 3, 4)}"), "has 4 axes");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, -3, 4)}"), "not a whole number");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4}"), "lacks ')'");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (99999999999999999999, 3, 4)}"), "too large");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4)} x"), "text after the dictionary");
    fails(header("{'descr' '<u2', 'fortran_order': False, 'shape': (2, 3, 4)}"), "lacks ':' after the key 'descr'");
    fails(header("{'descr': '<i8', 'fortran_order': False, 'shape': (2, 3, 4)}"), "'<i8', a type isoplane does not read");
    fails(header("{'descr': '<c8', 'fortran_order': False, 'shape': (2, 3, 4)}"), "'<c8'");
    fails(header("{'descr': '=u2', 'fortran_order': False, 'shape': (2, 3, 4)}"), "native byte order");
    fails(header("{'descr': '|u2', 'fortran_order': False, 'shape': (2, 3, 4)}"), "without a byte order");
    fails(header("{'descr': [('a', '<u2')], 'fortran_order': False, 'shape': (2, 3, 4)}"), "structured");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 0, 4)}"), "every axis needs at least 1 sample");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 5)}"), "is truncated");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 2)}"), "describes 152");
    fails(header("{'descr': '<u2', 'fortran_order': False, 'shape': (65536, 65536, 65536)}"), "more than 2^40 bytes");
}

TEST_CASE("the .npy header parser never reads outside its bytes") {
    // Every prefix of a good file either parses or throws: no prefix is read past its end
    // (run under the sanitizers, this is the bounds check).
    const std::vector<uint8_t> file =
        npyFile("{'descr': '<u2', 'fortran_order': False, 'shape': (2, 3, 4), }", samples<uint16_t>(false));
    int parsed = 0;
    for (size_t n = 0; n <= 128; ++n) {
        std::vector<uint8_t> prefix(file.begin(), file.begin() + long(n));
        try {
            const NpyHeader h = parseNpyHeader(prefix.data(), prefix.size(), "prefix.npy");
            CHECK(h.data_offset == 128);
            ++parsed;
        } catch (const Error& e) {
            CHECK_THAT(e.what(), Contains("prefix.npy"));
        }
    }
    CHECK(parsed == 1);  // only the whole 128-byte header
}
