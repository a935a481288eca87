// SPDX-License-Identifier: BSD-3-Clause
// Placement and value scaling at load (formats/volume/orientation.h, SPEC.md "Orientation" and
// "Value scaling"): NIfTI sform/qform and NRRD space directions turn into flips and permutations
// of the samples into the RAS frame, oblique grids are refused naming the file, and
// scl_slope/scl_inter become a positive value_scale (a negative slope reflects the samples).
#include <catch2/catch.hpp>

#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "tests/formats/volume_test_util.h"

#include <cmath>
#include <functional>

using namespace isoplane;
using namespace volume_test;

namespace {

// The test volume's .nii with the header poked by `edit`.
std::string niftiFile(const ScratchDir& dir, const std::string& name, const std::function<void(NiftiBytes&)>& edit) {
    NiftiBytes h({int16_t(kX), int16_t(kY), int16_t(kZ)}, 4, 16, {1, 2, 3});
    edit(h);
    writeFile(dir.file(name), concat(std::string(h.b.begin(), h.b.end()), testVolumeBytes()));
    return dir.file(name);
}

void setSform(NiftiBytes& h, const std::array<std::array<float, 4>, 3>& rows) {
    h.put<int16_t>(254, 2);  // sform_code: aligned
    for (int w = 0; w < 3; ++w)
        for (int k = 0; k < 4; ++k) h.put<float>(280 + 16 * w + 4 * k, rows[w][k]);
}

std::string nrrdFile(const ScratchDir& dir, const std::string& name, const std::string& fields) {
    writeFile(dir.file(name + ".raw"), testVolumeBytes());
    writeFile(dir.file(name + ".nhdr"), "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nendian: little\n"
                                        "encoding: raw\ndata file: " + name + ".raw\n" + fields);
    return dir.file(name + ".nhdr");
}

// Volume sample (x, y, z) is the file's sample file_index(x, y, z).
void requireSamples(const Volume& v, const std::function<std::array<size_t, 3>(size_t, size_t, size_t)>& file_index) {
    for (size_t z = 0; z < v.dims[2]; ++z)
        for (size_t y = 0; y < v.dims[1]; ++y)
            for (size_t x = 0; x < v.dims[0]; ++x) {
                const std::array<size_t, 3> f = file_index(x, y, z);
                INFO(x << "," << y << "," << z);
                REQUIRE(v.value(x, y, z) == testValue(f[0], f[1], f[2]));
            }
}

}  // namespace

TEST_CASE("NIfTI without sform or qform keeps index space, mapped and unchanged") {
    ScratchDir dir;
    const Volume v = loadVolume(niftiFile(dir, "plain.nii", [](NiftiBytes&) {}));
    CHECK(v.mapped);
    CHECK(v.orientation.source == "none");
    CHECK(v.orientation.file_axes.empty());
    CHECK(v.spacing == std::array<double, 3>{1, 2, 3});
    requireSamples(v, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{x, y, z}; });
}

TEST_CASE("NIfTI sform with a negative x step mirrors the samples in x") {
    ScratchDir dir;
    const std::string path = niftiFile(dir, "mirror.nii", [](NiftiBytes& h) {
        setSform(h, {{{-1, 0, 0, 10}, {0, 2, 0, -20}, {0, 0, 3, 5}}});
    });
    const Volume v = loadVolume(path);
    CHECK_FALSE(v.mapped);
    CHECK(v.orientation.source == "sform");
    CHECK(v.orientation.frame == "RAS");
    CHECK(v.orientation.file_axes == "LAS");
    CHECK(v.orientation.reoriented);
    CHECK(v.orientation.origin == std::array<double, 3>{10 - 4, -20, 5});  // the file's last x sample
    CHECK(v.spacing == std::array<double, 3>{1, 2, 3});
    requireSamples(v, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{kX - 1 - x, y, z}; });

    // The identity sform changes nothing and keeps the mapping.
    const Volume same = loadVolume(niftiFile(dir, "identity.nii", [](NiftiBytes& h) {
        setSform(h, {{{1, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, 3, 0}}});
    }));
    CHECK(same.mapped);
    CHECK(same.orientation.file_axes == "RAS");
    CHECK_FALSE(same.orientation.reoriented);
    requireSamples(same, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{x, y, z}; });
}

TEST_CASE("NIfTI sform that swaps axes permutes dims, spacing and samples") {
    ScratchDir dir;
    // File axis i runs along world y (step 1), j along world x (step 2).
    const Volume v = loadVolume(niftiFile(dir, "swap.nii", [](NiftiBytes& h) {
        setSform(h, {{{0, 2, 0, 0}, {1, 0, 0, 0}, {0, 0, 3, 0}}});
    }));
    CHECK(v.dims == std::array<size_t, 3>{kY, kX, kZ});
    CHECK(v.spacing == std::array<double, 3>{2, 1, 3});
    CHECK(v.orientation.file_axes == "ARS");
    requireSamples(v, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{y, x, z}; });
}

TEST_CASE("NIfTI qform: a half turn about z flips x and y, qfac -1 flips z; sform wins over qform") {
    ScratchDir dir;
    const Volume turn = loadVolume(niftiFile(dir, "turn.nii", [](NiftiBytes& h) {
        h.put<int16_t>(252, 1);   // qform_code: scanner
        h.put<float>(264, 1.0f);  // quatern_d = 1: 180 degrees about z
    }));
    CHECK(turn.orientation.source == "qform");
    CHECK(turn.orientation.file_axes == "LPS");
    requireSamples(turn, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{kX - 1 - x, kY - 1 - y, z}; });

    const Volume qfac = loadVolume(niftiFile(dir, "qfac.nii", [](NiftiBytes& h) {
        h.put<int16_t>(252, 1);
        h.put<float>(76, -1.0f);  // pixdim[0] = qfac
    }));
    CHECK(qfac.orientation.file_axes == "RAI");
    requireSamples(qfac, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{x, y, kZ - 1 - z}; });

    const Volume both = loadVolume(niftiFile(dir, "both.nii", [](NiftiBytes& h) {
        h.put<int16_t>(252, 1);
        h.put<float>(264, 1.0f);
        setSform(h, {{{1, 0, 0, 0}, {0, 2, 0, 0}, {0, 0, -3, 0}}});
    }));
    CHECK(both.orientation.source == "sform");
    CHECK(both.orientation.file_axes == "RAI");
}

TEST_CASE("an oblique or degenerate placement is refused naming the file and the field") {
    ScratchDir dir;
    const std::string oblique = niftiFile(dir, "oblique.nii", [](NiftiBytes& h) {
        setSform(h, {{{0.8f, -0.6f, 0, 0}, {0.6f, 0.8f, 0, 0}, {0, 0, 1, 0}}});
    });
    const std::string e = loadError(oblique);
    CHECK_THAT(e, Catch::Contains(oblique) && Catch::Contains("srow") && Catch::Contains("oblique") &&
                      Catch::Contains("36.9 degrees") && Catch::Contains("resample"));
    const std::string twice = niftiFile(dir, "twice.nii", [](NiftiBytes& h) {
        setSform(h, {{{1, 1, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}}});
    });
    CHECK_THAT(loadError(twice), Catch::Contains(twice) && Catch::Contains("same world axis"));
    const std::string tilted = nrrdFile(dir, "oblique", "space: RAS\nspace directions: (0.8,0.6,0) (-0.6,0.8,0) (0,0,1)\n");
    CHECK_THAT(loadError(tilted), Catch::Contains(tilted) && Catch::Contains("'space directions'") &&
                                      Catch::Contains("oblique"));
    // A tilt far below a voxel across the volume is not oblique.
    const Volume tiny = loadVolume(nrrdFile(dir, "tiny", "space directions: (1,0.00001,0) (-0.00001,1,0) (0,0,1)\n"));
    CHECK(tiny.orientation.file_axes == "+x+y+z");
}

TEST_CASE("NRRD space directions, space and space origin: flips and permutations into RAS") {
    ScratchDir dir;
    const Volume flip = loadVolume(nrrdFile(dir, "flip", "space: right-anterior-superior\n"
                                                         "space directions: (-1,0,0) (0,1,0) (0,0,1)\n"
                                                         "space origin: (4,0,0)\n"));
    CHECK(flip.orientation.file_axes == "LAS");
    CHECK(flip.orientation.origin == std::array<double, 3>{0, 0, 0});
    requireSamples(flip, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{kX - 1 - x, y, z}; });

    // LPS (DICOM's and ITK's frame) with identity directions is RAS mirrored in x and y.
    const Volume lps = loadVolume(nrrdFile(dir, "lps", "space: left-posterior-superior\n"
                                                       "space directions: (1,0,0) (0,1,0) (0,0,2)\n"));
    CHECK(lps.orientation.file_axes == "LPS");
    CHECK(lps.spacing == std::array<double, 3>{1, 1, 2});
    requireSamples(lps, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{kX - 1 - x, kY - 1 - y, z}; });

    // A frame without anatomical names is kept as named.
    const Volume scanner = loadVolume(nrrdFile(dir, "scanner", "space: scanner-xyz\n"
                                                               "space directions: (0,1,0) (2,0,0) (0,0,1)\n"));
    CHECK(scanner.orientation.frame == "scanner-xyz");
    CHECK(scanner.orientation.file_axes == "+y+x+z");
    CHECK(scanner.spacing == std::array<double, 3>{2, 1, 1});
    requireSamples(scanner, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{y, x, z}; });

    // Negative spacings run the axis the other way.
    const Volume spacings = loadVolume(nrrdFile(dir, "spacings", "spacings: 1 -2 3\n"));
    CHECK(spacings.orientation.source == "spacings");
    CHECK(spacings.spacing == std::array<double, 3>{1, 2, 3});
    requireSamples(spacings, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{x, kY - 1 - y, z}; });

    // Positive spacings and plain headers: nothing moves, the file stays mapped.
    const Volume plain = loadVolume(nrrdFile(dir, "plain", "spacings: 1 2 3\n"));
    CHECK(plain.mapped);
    CHECK_FALSE(plain.orientation.reoriented);

    const std::string bad_space = nrrdFile(dir, "bad", "space: left-posterior-superior-time\n");
    CHECK_THAT(loadError(bad_space), Catch::Contains(bad_space) && Catch::Contains("field 'space'"));
}

TEST_CASE("NIfTI scl_slope / scl_inter: a positive slope is carried, a negative one reflects the samples") {
    ScratchDir dir;
    const Volume scaled = loadVolume(niftiFile(dir, "scaled.nii", [](NiftiBytes& h) {
        h.put<float>(112, 2.0f);
        h.put<float>(116, -1000.0f);
    }));
    CHECK(scaled.mapped);
    CHECK(scaled.value_scale == 2.0);
    CHECK(scaled.value_offset == -1000.0);
    CHECK(scaled.storedValue(-840.0) == 80.0);
    CHECK(scaled.physicalValue(80.0) == -840.0);
    requireSamples(scaled, [](size_t x, size_t y, size_t z) { return std::array<size_t, 3>{x, y, z}; });

    // slope 0 means "no scaling" (NIfTI).
    const Volume zero = loadVolume(niftiFile(dir, "zero.nii", [](NiftiBytes& h) { h.put<float>(116, 5.0f); }));
    CHECK_FALSE(zero.scaled());

    const Volume negative = loadVolume(niftiFile(dir, "negative.nii", [](NiftiBytes& h) {
        h.put<float>(112, -0.5f);
        h.put<float>(116, 7.0f);
    }));
    CHECK(negative.value_scale == 0.5);
    CHECK(negative.type == ScalarType::Int16);
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) {
                const double raw = testValue(x, y, z);
                REQUIRE(negative.value(x, y, z) == -1 - raw);  // ~v
                REQUIRE(negative.physicalValue(negative.value(x, y, z)) == -0.5 * raw + 7.0);
            }
}
