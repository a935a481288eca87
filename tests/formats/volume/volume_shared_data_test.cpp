// SPDX-License-Identifier: BSD-3-Clause
// The shared datasets load with the dims, types and spacings the data README gives, and their
// samples are the raw files' bytes, through every route (NRRD, NIfTI-1 .nii.gz, raw layout).
#include "formats/volume/volume.h"
#include "tests/formats/volume_test_util.h"
#include "tests/skip.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <sys/stat.h>

using namespace isoplane;
using volume_test::readFile;

namespace {

struct Dataset {
    const char* folder;
    const char* raw;
    std::array<size_t, 3> dims;
    ScalarType type;
    std::array<double, 3> spacing;
    bool has_nii;
};

const Dataset kDatasets[] = {
    {"engine", "engine_256x256x128_uint8.raw", {256, 256, 128}, ScalarType::UInt8, {1, 1, 1}, true},
    {"bonsai", "bonsai_256x256x256_uint8.raw", {256, 256, 256}, ScalarType::UInt8, {1, 1, 1}, true},
    {"heptane", "heptane_302x302x302_uint8.raw", {302, 302, 302}, ScalarType::UInt8, {1, 1, 1}, true},
    {"stent", "stent_128x128x256_int16le.raw", {128, 128, 256}, ScalarType::Int16, {1, 1, 1}, false},
    {"headsq", "headsq_64x64x93_int16le.raw", {64, 64, 93}, ScalarType::Int16, {3.2, 3.2, 1.5}, false},
};

std::string dataPath(const Dataset& d, const std::string& name) {
    return std::string(ISOPLANE_SHARED_DATA) + "/" + d.folder + "/" + name;
}

// First and last sample read straight from the raw file's bytes, little-endian.
double rawSample(const std::vector<uint8_t>& raw, ScalarType type, size_t index) {
    if (type == ScalarType::UInt8) return raw[index];
    int16_t v;
    std::memcpy(&v, raw.data() + 2 * index, 2);
    return v;
}

}  // namespace

TEST_CASE("every shared dataset loads through its NRRD header, mapped, equal to its raw file") {
    for (const Dataset& d : kDatasets) {
        const std::string nhdr = dataPath(d, std::string(d.folder) + ".nhdr");
        if (!isoplane_test::skipUnlessPresent(nhdr)) continue;
        INFO(nhdr);
        const Volume v = loadVolume(nhdr);
        CHECK(v.dims == d.dims);
        CHECK(v.type == d.type);
        CHECK(v.spacing[0] == Approx(d.spacing[0]));
        CHECK(v.spacing[1] == Approx(d.spacing[1]));
        CHECK(v.spacing[2] == Approx(d.spacing[2]));
        CHECK(v.mapped);  // little-endian raw data on a little-endian host: no copy
        CHECK(v.source == nhdr);
        const std::vector<uint8_t> raw = readFile(dataPath(d, d.raw));
        REQUIRE(raw.size() == v.byteCount());
        const size_t last = v.voxelCount() - 1;
        CHECK(v.value(0, 0, 0) == rawSample(raw, d.type, 0));
        CHECK(v.value(d.dims[0] - 1, d.dims[1] - 1, d.dims[2] - 1) == rawSample(raw, d.type, last));
        CHECK(std::memcmp(v.data, raw.data(), raw.size()) == 0);
    }
}

TEST_CASE("the shared .nii.gz copies decode to the same samples as the raw files") {
    for (const Dataset& d : kDatasets) {
        if (!d.has_nii) continue;
        const std::string nii = dataPath(d, std::string(d.folder) + ".nii.gz");
        if (!isoplane_test::skipUnlessPresent(nii)) continue;
        INFO(nii);
        const Volume v = loadVolume(nii);
        CHECK(v.dims == d.dims);
        CHECK(v.type == d.type);
        CHECK(v.spacing == d.spacing);
        CHECK_FALSE(v.mapped);
        const Volume ref = loadVolume(dataPath(d, std::string(d.folder) + ".nhdr"));
        REQUIRE(v.byteCount() == ref.byteCount());
        CHECK(std::memcmp(v.data, ref.data, v.byteCount()) == 0);
    }
}

TEST_CASE("a shared raw file loads headerless with a raw layout, mapped or copied on request") {
    const Dataset& d = kDatasets[0];
    const std::string raw_path = dataPath(d, d.raw);
    if (!isoplane_test::skipUnlessPresent(raw_path)) return;
    VolumeLoadOptions options;
    options.have_raw_layout = true;
    options.raw.dims = d.dims;
    options.raw.type = d.type;
    options.raw.spacing = {0.5, 0.75, 2.0};
    const Volume mapped = loadVolume(raw_path, options);
    CHECK(mapped.mapped);
    CHECK(mapped.spacing == options.raw.spacing);
    options.allow_mmap = false;
    const Volume copied = loadVolume(raw_path, options);
    CHECK_FALSE(copied.mapped);
    REQUIRE(copied.byteCount() == mapped.byteCount());
    CHECK(std::memcmp(copied.data, mapped.data, copied.byteCount()) == 0);
    // Copies of a Volume share its mapping rather than copying the samples.
    const Volume alias = mapped;
    CHECK(alias.data == mapped.data);
}
