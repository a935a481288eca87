// SPDX-License-Identifier: BSD-3-Clause
// The volume format rows (formats/volume/registry.h): one small file of every format, each
// detected by its own row and by no other, loaded through its row as loadVolumeOrBuiltin loads
// it, its z slabs equal to the whole load's planes, its files listed, its help shown.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/registry.h"
#include "formats/volume/slab.h"
#include "tests/formats/volume_test_util.h"
#if ISOPLANE_HAVE_GDCM
#include "tests/formats/dicom_series_writer.h"
#endif

using namespace isoplane;
using namespace volume_test;

namespace {

// A volume argument, the row that must read it, and whether its samples are testValue's.
struct Sample {
    std::string spec;
    std::string row;
    bool test_values = true;
    VolumeLoadOptions options;
};

std::vector<uint8_t> npyBytes() {
    std::string dict = "{'descr': '<i2', 'fortran_order': False, 'shape': (3, 4, 5), }";
    while ((10 + dict.size() + 1) % 64) dict += ' ';
    dict += '\n';
    const std::string start = std::string("\x93NUMPY\x01\x00", 8) + char(dict.size() & 0xff) + char(dict.size() >> 8);
    return concat(start + dict, testVolumeBytes());
}

void writeHdf5(const std::string& path) {
    std::vector<int16_t> samples;
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) samples.push_back(testValue(x, y, z));
    const hsize_t dims[3] = {kZ, kY, kX};
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "/v", H5T_STD_I16LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(d >= 0);
    REQUIRE(H5Dwrite(d, H5T_NATIVE_INT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, samples.data()) >= 0);
    H5Dclose(d);
    H5Sclose(space);
    H5Fclose(f);
}

// One file (or built-in) of every row, written into `dir`.
std::vector<Sample> everyFormat(const ScratchDir& dir) {
    std::vector<Sample> out;
    out.push_back({"builtin:sphere:8", "built-in", false, {}});
    out.push_back({"builtin:marschner-lobb:6", "built-in", false, {}});
    writeHdf5(dir.file("v.h5"));
    out.push_back({dir.file("v.h5") + ":/v", "HDF5", true, {}});
    writeFile(dir.file("v.raw"), testVolumeBytes());
    writeFile(dir.file("v.nhdr"), std::string("NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\n"
                                              "encoding: raw\nendian: little\ndata file: v.raw\n\n"));
    out.push_back({dir.file("v.nhdr"), "NRRD", true, {}});
    std::vector<uint8_t> nifti = NiftiBytes({5, 4, 3}, 4, 16).b;  // NIfTI datatype 4: int16
    const std::vector<uint8_t> nifti_samples = testVolumeBytes();
    nifti.insert(nifti.end(), nifti_samples.begin(), nifti_samples.end());
    writeFile(dir.file("v.nii"), nifti);
    out.push_back({dir.file("v.nii"), "NIfTI-1", true, {}});
    writeFile(dir.file("v.npy"), npyBytes());
    out.push_back({dir.file("v.npy"), "NumPy", true, {}});
#if ISOPLANE_HAVE_GDCM
    std::filesystem::create_directory(dir.file("series"));
    std::vector<int16_t> samples;
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) samples.push_back(testValue(x, y, z));
    isoplane_test::writeDicomSeries(dir.file("series"), samples, {kX, kY, kZ}, isoplane_test::DicomSliceSpec{}, 1.0,
                                    [](size_t k) { return "slice" + std::to_string(k) + ".dcm"; });
    out.push_back({dir.file("series"), "DICOM", false, {}});
#endif
    Sample raw{dir.file("v.raw"), "raw", true, {}};
    raw.options.have_raw_layout = true;
    raw.options.raw.dims = {kX, kY, kZ};
    raw.options.raw.type = ScalarType::Int16;
    out.push_back(raw);
    return out;
}

void requireSameSamples(const Volume& a, const Volume& b) {
    REQUIRE(a.dims == b.dims);
    REQUIRE(a.type == b.type);
    CHECK(a.spacing == b.spacing);
    CHECK(std::memcmp(a.data, b.data, a.byteCount()) == 0);
}

}  // namespace

TEST_CASE("every volume format row detects its own files and only those") {
    ScratchDir dir;
    const std::vector<Sample> samples = everyFormat(dir);
    std::map<std::string, int> detected;
    for (const Sample& s : samples) {
        INFO(s.spec);
        CHECK(volumeFormatOf(s.spec, s.options).name == s.row);
        for (const VolumeFormat& f : volumeFormats()) {
            if (&f == &volumeFormats().back()) continue;  // raw takes whatever is left
            INFO(f.name);
            CHECK(f.detects(s.spec, s.options) == (s.row == f.name));
            if (f.detects(s.spec, s.options)) ++detected[f.name];
        }
    }
    for (const VolumeFormat& f : volumeFormats()) {
        if (&f == &volumeFormats().back() || (std::string(f.name) == "DICOM" && !ISOPLANE_HAVE_GDCM)) continue;
        INFO(f.name);
        CHECK(detected[f.name] > 0);
    }
    // loadVolume reads files only: a built-in spec goes to the raw row, which asks for a layout.
    CHECK(volumeFormatOf("builtin:sphere", {}, false).name == std::string("raw"));
    CHECK_THROWS_WITH(loadVolume("builtin:sphere"), Catch::Contains("no raw layout"));
    // That message names every other file row.
    for (const VolumeFormat& f : volumeFormats())
        if (!f.built_in && &f != &volumeFormats().back())
            CHECK_THROWS_WITH(loadVolume(dir.file("v.bin")), Catch::Contains(f.help));
    CHECK(std::string(volumeFormatOf(dir.file("V.NHDR"), {}).name) == "NRRD");
    CHECK(std::string(volumeFormatOf(dir.file("v.nii.gz"), {}).name) == "NIfTI-1");
    CHECK(std::string(volumeFormatOf(dir.file("v.bin"), {}).name) == "raw");
}

TEST_CASE("every volume format row loads its file as loadVolumeOrBuiltin does") {
    ScratchDir dir;
    for (const Sample& s : everyFormat(dir)) {
        INFO(s.spec);
        const VolumeFormat& f = volumeFormatOf(s.spec, s.options);
        const Volume v = f.load(s.spec, s.options);
        requireSameSamples(v, loadVolumeOrBuiltin(s.spec, s.options));
        if (f.built_in) continue;
        requireSameSamples(v, loadVolume(s.spec, s.options));
        REQUIRE(v.dims == std::array<size_t, 3>{kX, kY, kZ});
        CHECK(v.type == ScalarType::Int16);
        if (!s.test_values) continue;
        for (size_t z = 0; z < kZ; ++z)
            for (size_t y = 0; y < kY; ++y)
                for (size_t x = 0; x < kX; ++x) CHECK(v.value(x, y, z) == testValue(x, y, z));
    }
    const Volume sphere = loadVolumeOrBuiltin("builtin:sphere:8");
    requireSameSamples(sphere, makeSphereVolume(8));
}

TEST_CASE("every volume format row's slabs equal the whole load's planes") {
    ScratchDir dir;
    for (const Sample& s : everyFormat(dir)) {
        const Volume whole = loadVolumeOrBuiltin(s.spec, s.options);
        const size_t plane = whole.dims[0] * whole.dims[1] * scalarSize(whole.type);
        const size_t planes = whole.dims[2];
        for (const std::array<size_t, 2> range : {std::array<size_t, 2>{0, 1}, {1, planes}, {0, planes}, {planes - 1, planes}}) {
            INFO(s.spec << " planes " << range[0] << ".." << range[1]);
            const VolumeSlab slab = loadVolumeSlab(s.spec, s.options, [&](const std::array<size_t, 3>& dims) {
                CHECK(dims == whole.dims);
                return range;
            });
            CHECK(slab.full_dims == whole.dims);
            CHECK(slab.z_first == range[0]);
            REQUIRE(slab.volume.dims == std::array<size_t, 3>{whole.dims[0], whole.dims[1], range[1] - range[0]});
            CHECK(std::memcmp(slab.volume.data, static_cast<const uint8_t*>(whole.data) + range[0] * plane,
                              (range[1] - range[0]) * plane) == 0);
            const std::string expected = s.row == "HDF5" ? "hyperslab"
                                         : s.spec.rfind("builtin:sphere", 0) == 0 ? "generated"
                                         : whole.mapped                             ? "mapped"
                                                                                    : "copied";
            CHECK(slab.access == expected);
        }
        INFO(s.spec);
        CHECK_THROWS_WITH(loadVolumeSlab(s.spec, s.options, [&](const std::array<size_t, 3>&) {
                              return std::array<size_t, 2>{0, planes + 1};
                          }),
                          Catch::Contains("outside its"));
    }
}

TEST_CASE("every volume format row lists the files its spec reads") {
    ScratchDir dir;
    for (const Sample& s : everyFormat(dir)) {
        INFO(s.spec);
        const std::vector<std::string> files = volumeFiles(s.spec);
        if (s.row == "built-in") CHECK(files.empty());
        else if (s.row == "HDF5") CHECK(files == std::vector<std::string>{dir.file("v.h5")});
        else if (s.row == "NRRD") CHECK(files == std::vector<std::string>{dir.file("v.nhdr"), dir.file("v.raw")});
        else CHECK(files == std::vector<std::string>{s.spec});
    }
}

TEST_CASE("the formats' help lists every row in detection order, built-ins last") {
    const std::string help = volumeFormatsHelp();
    size_t at = 0;
    for (const VolumeFormat& f : volumeFormats()) {
        if (f.built_in) continue;
        INFO(f.help);
        const size_t found = help.find(f.help, at);
        REQUIRE(found != std::string::npos);
        at = found;
    }
    for (const VolumeFormat& f : volumeFormats())
        if (f.built_in) CHECK(help.find(std::string(", or ") + f.help) != std::string::npos);
    CHECK(help.find("FILE.h5:/dataset, .nhdr/.nrrd, .nii/.nii.gz, .npy") == 0);
    CHECK(help.find("FILE.h5:/dataset") != std::string::npos);
    CHECK(help.find("builtin:sphere[:N]") != std::string::npos);
    CHECK(help.find('\n') == std::string::npos);
    // Wrapped: no line past the width, continuation lines indented, the same words.
    std::string wrapped = volumeFormatsHelp(30, 60, "  ");
    size_t column = 30, longest = 0;
    for (char c : wrapped) {
        column = c == '\n' ? 0 : column + 1;
        longest = std::max(longest, column);
    }
    CHECK(longest <= 60);
    CHECK(wrapped.find("\n  ") != std::string::npos);
    for (size_t nl; (nl = wrapped.find("\n  ")) != std::string::npos;) wrapped.replace(nl, 3, " ");
    CHECK(wrapped.find('\n') == std::string::npos);
    const std::string joined = wrapped;
    CHECK(joined == help);
}
