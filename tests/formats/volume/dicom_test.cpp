// SPDX-License-Identifier: BSD-3-Clause
// DICOM series (formats/volume/dicom.h) written by GDCM itself: slice order from the positions
// whatever the file order, spacing from the positions, rescale carried as value_scale/offset,
// the LPS patient frame turned into RAS like an LPS NRRD of the same samples, and every
// inconsistent series (tilt, gap, mixed series, sizes, oblique) refused naming the file.
#include <catch2/catch.hpp>

#include "formats/volume/dicom.h"
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "tests/formats/dicom_series_writer.h"
#include "tests/formats/volume_test_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

using namespace isoplane;
using namespace volume_test;
using isoplane_test::DicomSliceSpec;
using isoplane_test::writeDicomSeries;

namespace {

constexpr std::array<size_t, 3> kDims{6, 5, 7};

// Stored value of sample (x, y, z): distinct everywhere, so that any misplaced slice shows.
int16_t stored(size_t x, size_t y, size_t z) { return int16_t(x + 10 * y + 100 * z + 3); }

std::vector<int16_t> storedVolume() {
    std::vector<int16_t> v;
    for (size_t z = 0; z < kDims[2]; ++z)
        for (size_t y = 0; y < kDims[1]; ++y)
            for (size_t x = 0; x < kDims[0]; ++x) v.push_back(stored(x, y, z));
    return v;
}

// Names whose sorted order is not slice order: slice k is file (5 k + 3) mod 7.
std::string shuffledName(size_t k) { return "IM" + std::to_string((5 * k + 3) % 7) + ".dcm"; }

DicomSliceSpec ctSpec() {
    DicomSliceSpec s;
    s.position = {-10, 20, 30};
    s.spacing = {0.5, 0.75};
    s.intercept = -1024;
    return s;
}

}  // namespace

TEST_CASE("a DICOM series folder in shuffled file order loads as the LPS NRRD of the same samples") {
    REQUIRE(dicomSupported());
    ScratchDir dir;
    const std::string folder = dir.file("series");
    std::filesystem::create_directory(folder);
    writeDicomSeries(folder, storedVolume(), kDims, ctSpec(), 2.5, shuffledName);
    writeFile(folder + "/DICOMDIR", std::string("not a slice"));  // left out of the series

    const Volume d = loadVolume(folder);
    CHECK(d.source == folder);
    CHECK(d.dims == kDims);
    CHECK(d.type == ScalarType::Int16);
    CHECK(d.spacing == std::array<double, 3>{0.5, 0.75, 2.5});
    CHECK(d.value_scale == 1.0);
    CHECK(d.value_offset == -1024.0);
    CHECK(d.orientation.source == "ImagePositionPatient");
    CHECK(d.orientation.file_axes == "LPS");
    CHECK(d.orientation.reoriented);

    // The same samples as an LPS NRRD: both end up in RAS, mirrored in x and y.
    std::vector<uint8_t> bytes;
    for (int16_t v : storedVolume()) bytes.push_back(uint8_t(v & 0xff)), bytes.push_back(uint8_t(uint16_t(v) >> 8));
    writeFile(dir.file("same.raw"), bytes);
    writeFile(dir.file("same.nhdr"), "NRRD0004\ntype: short\ndimension: 3\nsizes: 6 5 7\nendian: little\n"
                                     "encoding: raw\ndata file: same.raw\nspace: left-posterior-superior\n"
                                     "space directions: (0.5,0,0) (0,0.75,0) (0,0,2.5)\nspace origin: (-10,20,30)\n");
    const Volume n = loadVolume(dir.file("same.nhdr"));
    CHECK(n.dims == d.dims);
    CHECK(n.spacing == d.spacing);
    CHECK(n.orientation.origin == d.orientation.origin);
    for (size_t z = 0; z < kDims[2]; ++z)
        for (size_t y = 0; y < kDims[1]; ++y)
            for (size_t x = 0; x < kDims[0]; ++x) {
                REQUIRE(d.value(x, y, z) == n.value(x, y, z));
                REQUIRE(d.value(x, y, z) == stored(kDims[0] - 1 - x, kDims[1] - 1 - y, z));
            }

    // A list of slice files, in any order, and a single slice file.
    std::vector<std::string> files;
    for (size_t k = kDims[2]; k-- > 0;) files.push_back(folder + "/" + shuffledName(k));
    const Volume listed = loadDicomSeries(files);
    CHECK(listed.dims == kDims);
    CHECK(listed.value(0, 0, 0) == d.value(0, 0, 0));
    const Volume one = loadVolume(folder + "/" + shuffledName(3));
    CHECK(one.dims == std::array<size_t, 3>{kDims[0], kDims[1], 1});
    CHECK(one.value(0, 0, 0) == stored(kDims[0] - 1, kDims[1] - 1, 3));
}

TEST_CASE("DICOM slices stacked against the normal, and a slope, are honoured") {
    ScratchDir dir;
    const std::string folder = dir.file("down");
    std::filesystem::create_directory(folder);
    DicomSliceSpec spec = ctSpec();
    spec.slope = 2;
    // Slices written from the top down: their positions fall along the normal.
    writeDicomSeries(folder, storedVolume(), kDims, spec, -1.25, shuffledName);
    const Volume d = loadVolume(folder);
    CHECK(d.spacing[2] == 1.25);
    CHECK(d.value_scale == 2.0);
    // Slice 0 of the files lies highest, so it is Volume's last plane.
    CHECK(d.value(0, 0, kDims[2] - 1) == stored(kDims[0] - 1, kDims[1] - 1, 0));
    CHECK(d.value(0, 0, 0) == stored(kDims[0] - 1, kDims[1] - 1, kDims[2] - 1));
}

TEST_CASE("DICOM positions rounded to 3 decimals are one even series") {
    ScratchDir dir;
    const std::string folder = dir.file("rounded");
    std::filesystem::create_directory(folder);
    DicomSliceSpec s = ctSpec();
    s.cols = kDims[0], s.rows = kDims[1];
    for (size_t k = 0; k < 5; ++k) {
        s.pixels.assign(kDims[0] * kDims[1], int16_t(k));
        s.position = {-10, 20, std::round(2000.0 * double(k) / 3.0) / 1000.0};  // 0, 0.667, 1.333, 2, 2.667
        isoplane_test::writeDicomSlice(folder + "/r" + std::to_string(k), s);
    }
    const Volume v = loadVolume(folder);
    CHECK(v.dims[2] == 5);
    CHECK(v.spacing[2] == Approx(2.667 / 4).epsilon(1e-12));  // the mean step
    for (size_t k = 0; k < 5; ++k) CHECK(v.value(0, 0, k) == double(k));
}

TEST_CASE("inconsistent DICOM series are refused naming the file") {
    ScratchDir dir;
    auto series = [&](const std::string& name, DicomSliceSpec spec, double step) {
        const std::string folder = dir.file(name);
        std::filesystem::create_directory(folder);
        writeDicomSeries(folder, storedVolume(), kDims, spec, step, [](size_t k) { return "s" + std::to_string(k) + ".dcm"; });
        return folder;
    };
    // Gantry tilt: each slice moves along y as well as along the normal.
    {
        const std::string folder = series("tilt", ctSpec(), 2.5);
        for (size_t k = 0; k < kDims[2]; ++k) {
            DicomSliceSpec s = ctSpec();
            s.cols = kDims[0], s.rows = kDims[1];
            s.pixels.assign(kDims[0] * kDims[1], 0);
            s.position = {-10, 20 + 0.4 * double(k), 30 + 2.5 * double(k)};
            isoplane_test::writeDicomSlice(folder + "/s" + std::to_string(k) + ".dcm", s);
        }
        const std::string e = loadError(folder);
        CHECK_THAT(e, Catch::Contains(folder + "/s") && Catch::Contains("gantry tilt"));
    }
    // A missing slice.
    {
        const std::string folder = series("gap", ctSpec(), 2.5);
        std::remove((folder + "/s3.dcm").c_str());
        CHECK_THAT(loadError(folder), Catch::Contains(folder + "/s4.dcm") && Catch::Contains("missing"));
    }
    // Two series in one folder.
    {
        const std::string folder = series("mixed", ctSpec(), 2.5);
        DicomSliceSpec other = ctSpec();
        other.series_uid = "1.2.3.4.5";
        other.cols = kDims[0], other.rows = kDims[1];
        other.pixels.assign(kDims[0] * kDims[1], 0);
        other.position = {-10, 20, 100};
        isoplane_test::writeDicomSlice(folder + "/t.dcm", other);
        CHECK_THAT(loadError(folder), Catch::Contains(folder + "/t.dcm") && Catch::Contains("SeriesInstanceUID") &&
                                          Catch::Contains("several series"));
    }
    // A slice of another size.
    {
        const std::string folder = series("size", ctSpec(), 2.5);
        DicomSliceSpec other = ctSpec();
        other.cols = 3, other.rows = 3;
        other.pixels.assign(9, 0);
        other.position = {-10, 20, 100};
        isoplane_test::writeDicomSlice(folder + "/t.dcm", other);
        CHECK_THAT(loadError(folder), Catch::Contains(folder + "/t.dcm") && Catch::Contains("3 x 3"));
    }
    // An oblique orientation (30 degrees about z).
    {
        DicomSliceSpec spec = ctSpec();
        spec.orientation = {0.8660254037844387, 0.5, 0, -0.5, 0.8660254037844387, 0};
        const std::string folder = series("oblique", spec, 2.5);
        CHECK_THAT(loadError(folder), Catch::Contains(folder) && Catch::Contains("ImageOrientationPatient") &&
                                          Catch::Contains("oblique"));
    }
    // A file that is not DICOM, and an empty folder.
    {
        const std::string folder = series("junk", ctSpec(), 2.5);
        writeFile(folder + "/notes.txt", std::string("hello"));
        CHECK_THAT(loadError(folder), Catch::Contains(folder + "/notes.txt") && Catch::Contains("GDCM cannot read"));
        const std::string empty = dir.file("empty");
        std::filesystem::create_directory(empty);
        CHECK_THAT(loadError(empty), Catch::Contains(empty) && Catch::Contains("holds no files"));
    }
}

// GDCM's libraries are loaded by a module on the first DICOM file (dicom_slice.h); this test
// program links GDCM itself to write the files, so only the module's own mapping shows the load.
TEST_CASE("the first DICOM file loads GDCM's reader module, which then reads every series") {
    ScratchDir dir;
    const std::string folder = dir.file("ct");
    std::filesystem::create_directory(folder);
    writeDicomSeries(folder, storedVolume(), kDims, ctSpec(), 2.5, shuffledName);
    const Volume v = loadVolume(folder);
    CHECK(v.dims == kDims);
    const int16_t* samples = v.as<int16_t>();
    const auto range = std::minmax_element(samples, samples + v.voxelCount());
    CHECK(*range.first == stored(0, 0, 0));
    CHECK(*range.second == stored(kDims[0] - 1, kDims[1] - 1, kDims[2] - 1));
    std::ifstream maps("/proc/self/maps");
    const std::string mapped((std::istreambuf_iterator<char>(maps)), std::istreambuf_iterator<char>());
    CHECK_THAT(mapped, Catch::Contains("libisoplane_dicom_gdcm.so"));
}
