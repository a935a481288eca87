// SPDX-License-Identifier: BSD-3-Clause
// Volumes keep their meaning through isorender and volinfo, run as a user runs them: a mirrored
// NIfTI (sform with a negative x step) or NRRD (a flipped space direction) renders as the
// horizontal mirror of the plain file, a scaled NIfTI renders at its physical isovalue exactly as
// the unscaled file at the stored one, and a DICOM series written by GDCM renders exactly as the
// NRRD of the same volume (PSNR = infinity).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formats/image/image_io.h"
#include "tests/formats/volume_test_util.h"
#include "tests/run_checked.h"
#if ISOPLANE_TEST_HAVE_GDCM
#include "tests/formats/dicom_series_writer.h"
#endif

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;
using volume_test::NiftiBytes;
using volume_test::writeFile;

const std::string kIsorender = ISORENDER_EXE;
const std::string kVolinfo = VOLINFO_EXE;

const std::string& folder() {
    static const std::string dir = isoplane_test::processTempDir() + "/volumes";
    std::filesystem::create_directories(dir);
    return dir;
}

constexpr int kX = 24, kY = 20, kZ = 16;

// A ball near low x with a bar running to high x: no mirror symmetry in x or y. 0..250.
double field(int x, int y, int z) {
    const double ball = std::sqrt((x - 7.0) * (x - 7.0) + (y - 8.0) * (y - 8.0) + (z - 8.0) * (z - 8.0)) - 5.0;
    const double bx = std::max(0.0, std::fabs(x - 14.0) - 7.0), by = std::fabs(y - 11.0) - 2.0, bz = std::fabs(z - 8.0) - 2.0;
    const double bar = std::max({bx, by, bz});
    return std::max(0.0, std::min(250.0, 125.0 - 40.0 * std::min(ball, bar)));
}

template <class T>
std::vector<uint8_t> samples(const std::function<T(int, int, int)>& value) {
    std::vector<uint8_t> out;
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) {
                const T v = value(x, y, z);
                const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
                out.insert(out.end(), b, b + sizeof v);
            }
    return out;
}

std::vector<uint8_t> fieldU8() {
    return samples<uint8_t>([](int x, int y, int z) { return uint8_t(std::lround(field(x, y, z))); });
}

std::string nifti(const std::string& name, int16_t datatype, int16_t bitpix, const std::vector<uint8_t>& data,
                  const std::function<void(NiftiBytes&)>& edit) {
    NiftiBytes h({kX, kY, kZ}, datatype, bitpix);
    edit(h);
    const std::string path = folder() + "/" + name;
    writeFile(path, volume_test::concat(std::string(h.b.begin(), h.b.end()), data));
    return path;
}

std::string nrrd(const std::string& name, const std::string& type, const std::vector<uint8_t>& data,
                 const std::string& fields) {
    writeFile(folder() + "/" + name + ".raw", data);
    writeFile(folder() + "/" + name + ".nhdr", "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: " +
                                                   std::to_string(kX) + " " + std::to_string(kY) + " " +
                                                   std::to_string(kZ) + "\nendian: little\nencoding: raw\n"
                                                   "data file: " + name + ".raw\n" + fields);
    return folder() + "/" + name + ".nhdr";
}

// The image isorender draws of `input` at `iso`, seen from +y (image right is -x, up is +z).
isoplane::Image render(const std::string& input, const std::string& iso, const std::string& extra = "") {
    static int count = 0;
    const std::string out = folder() + "/image" + std::to_string(count++) + ".rgba";
    const Run r = run(kIsorender + " " + input + " --iso " + iso + " --r 4 --threads 2 --view 90,0 " + extra + " --tables " +
                      isoplane_test::processTempDir() + "/tables --raw-out " + out + " 2>&1");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, !Catch::Contains("warning"));
    return isoplane::readRawRgba(out);
}

bool sameImage(const isoplane::Image& a, const isoplane::Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

// b is a mirrored left to right.
bool mirrored(const isoplane::Image& a, const isoplane::Image& b) {
    if (a.width != b.width || a.height != b.height) return false;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 4; ++c)
                if (a.pixel(x, y)[c] != b.pixel(a.width - 1 - x, y)[c]) return false;
    return true;
}

double alpha(const isoplane::Image& im) {
    double s = 0;
    for (size_t i = 3; i < im.rgba.size(); i += 4) s += im.rgba[i];
    return s;
}

}  // namespace

TEST_CASE("a NIfTI mirrored by its sform, and a NRRD by its space directions, render mirrored") {
    const std::string plain = nifti("plain.nii", 2, 8, fieldU8(), [](NiftiBytes&) {});
    const std::string mirror = nifti("mirror.nii", 2, 8, fieldU8(), [](NiftiBytes& h) {
        h.put<int16_t>(254, 1);  // sform_code
        const float rows[3][4] = {{-1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
        for (int w = 0; w < 3; ++w)
            for (int k = 0; k < 4; ++k) h.put<float>(280 + 16 * w + 4 * k, rows[w][k]);
    });
    const isoplane::Image a = render(plain, "100.5");
    const isoplane::Image b = render(mirror, "100.5");
    REQUIRE(alpha(a) > 50);
    CHECK_FALSE(sameImage(a, b));
    CHECK(mirrored(a, b));
    // The file's samples mirrored by hand (no sform) give the same image bit for bit.
    const std::vector<uint8_t> flipped = samples<uint8_t>([](int x, int y, int z) {
        return uint8_t(std::lround(field(kX - 1 - x, y, z)));
    });
    CHECK(sameImage(b, render(nifti("by-hand.nii", 2, 8, flipped, [](NiftiBytes&) {}), "100.5")));

    const std::string nrrd_plain = nrrd("plain", "uchar", fieldU8(), "space: RAS\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n");
    const std::string nrrd_flip = nrrd("flip", "uchar", fieldU8(), "space: RAS\nspace directions: (-1,0,0) (0,1,0) (0,0,1)\n");
    const isoplane::Image c = render(nrrd_plain, "100.5");
    CHECK(sameImage(a, c));
    CHECK(mirrored(c, render(nrrd_flip, "100.5")));

    // An oblique sform stops isorender with the file and the field named (exit status 1).
    const std::string oblique = nifti("oblique.nii", 2, 8, fieldU8(), [](NiftiBytes& h) {
        h.put<int16_t>(254, 1);
        const float rows[3][4] = {{0.8f, -0.6f, 0, 0}, {0.6f, 0.8f, 0, 0}, {0, 0, 1, 0}};
        for (int w = 0; w < 3; ++w)
            for (int k = 0; k < 4; ++k) h.put<float>(280 + 16 * w + 4 * k, rows[w][k]);
    });
    const Run refused = run(kIsorender + " " + oblique + " --r 4 -o " + folder() + "/oblique.png 2>&1");
    CHECK(refused.status == 1);
    CHECK_THAT(refused.output, Catch::Contains(oblique) && Catch::Contains("srow") && Catch::Contains("obliquely"));

    const Run info = run(kVolinfo + " " + mirror);
    REQUIRE(info.status == 0);
    CHECK_THAT(info.output, Catch::Contains("\"orientation\":{\"source\":\"sform\",\"frame\":\"RAS\",\"file_axes\":\"LAS\","
                                            "\"reoriented\":true"));
}

TEST_CASE("a scaled NIfTI renders at its physical isovalue as the unscaled file at the stored one") {
    const std::vector<uint8_t> stored = samples<int16_t>([](int x, int y, int z) { return int16_t(std::lround(field(x, y, z))); });
    const std::string plain = nifti("plain16.nii", 4, 16, stored, [](NiftiBytes&) {});
    const std::string scaled = nifti("scaled.nii", 4, 16, stored, [](NiftiBytes& h) {
        h.put<float>(112, 2.0f);      // scl_slope
        h.put<float>(116, -1000.0f);  // scl_inter
    });
    const isoplane::Image a = render(plain, "100.5");
    REQUIRE(alpha(a) > 50);
    CHECK(sameImage(a, render(scaled, "-799")));  // 2 * 100.5 - 1000
    // Clamp steps and windows are physical too.
    CHECK(sameImage(render(plain, "100.5", "--quant clamp --clamp-step 3"),
                    render(scaled, "-799", "--quant clamp --clamp-step 6")));
    CHECK(sameImage(render(plain, "100.5", "--quant scale --window 20,220"),
                    render(scaled, "-799", "--quant scale --window -960,-560")));

    // A negative slope: physical = -stored, so the inside is where stored < 100.5; the same image
    // as a file holding 255 - stored, unscaled, at 154.5.
    const std::string negative = nifti("negative.nii", 2, 8, fieldU8(), [](NiftiBytes& h) { h.put<float>(112, -1.0f); });
    const std::vector<uint8_t> complement = samples<uint8_t>([](int x, int y, int z) {
        return uint8_t(255 - std::lround(field(x, y, z)));
    });
    CHECK(sameImage(render(negative, "-100.5"), render(nifti("complement.nii", 2, 8, complement, [](NiftiBytes&) {}), "154.5")));

    // volinfo shows both ranges; an isovalue outside them warns in physical units.
    const Run info = run(kVolinfo + " " + scaled);
    CHECK_THAT(info.output, Catch::Contains("\"min\":0,\"max\":250,\"value_scale\":2,\"value_offset\":-1000,"
                                            "\"physical_min\":-1000,\"physical_max\":-500"));
    const Run empty = run(kIsorender + " " + scaled + " --iso 100 --r 4 --threads 2 --tables " +
                          isoplane_test::processTempDir() + "/tables -o " + folder() + "/empty.png 2>&1");
    CHECK(empty.status == 0);
    CHECK_THAT(empty.output, Catch::Contains("lie in -1000..-500 in physical units") && Catch::Contains("stored 0..250"));
}

#if ISOPLANE_TEST_HAVE_GDCM
TEST_CASE("a DICOM series folder renders as the NRRD of the same volume, and volinfo shows it") {
    // CT-like: stored s, RescaleIntercept -1024; the NRRD holds the physical values s - 1024.
    std::vector<int16_t> stored;
    for (int z = 0; z < kZ; ++z)
        for (int y = 0; y < kY; ++y)
            for (int x = 0; x < kX; ++x) stored.push_back(int16_t(std::lround(field(x, y, z)) * 4));
    const std::string series = folder() + "/series";
    std::filesystem::create_directories(series);
    isoplane_test::DicomSliceSpec spec;
    spec.intercept = -1024;
    spec.spacing = {1, 1};
    spec.position = {0, 0, 0};
    isoplane_test::writeDicomSeries(series, stored, {kX, kY, kZ}, spec, 1.0,
                                    [](size_t k) { return "CT" + std::to_string((7 * k + 5) % kZ); });
    std::vector<uint8_t> physical;
    for (int16_t s : stored) {
        const int16_t v = int16_t(s - 1024);
        const uint8_t* b = reinterpret_cast<const uint8_t*>(&v);
        physical.insert(physical.end(), b, b + 2);
    }
    const std::string same = nrrd("series-as-nrrd", "short", physical,
                                  "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n");
    const isoplane::Image a = render(same, "-622");  // (100.5 * 4) - 1024
    REQUIRE(alpha(a) > 50);
    CHECK(sameImage(a, render(series, "-622")));

    // A gantry tilt: each slice also moves along y. volinfo and isorender refuse it, naming a slice.
    const std::string tilted = folder() + "/tilted";
    std::filesystem::create_directories(tilted);
    for (int k = 0; k < 4; ++k) {
        isoplane_test::DicomSliceSpec s = spec;
        s.cols = kX, s.rows = kY;
        s.pixels.assign(size_t(kX * kY), 0);
        s.position = {0, 0.3 * k, 1.0 * k};
        isoplane_test::writeDicomSlice(tilted + "/t" + std::to_string(k), s);
    }
    for (const std::string& command : {kVolinfo + " " + tilted, kIsorender + " " + tilted + " -o " + folder() + "/t.png"}) {
        const Run r = run(command + " 2>&1");
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Catch::Contains(tilted + "/t") && Catch::Contains("gantry tilt"));
    }

    const Run info = run(kVolinfo + " " + series);
    REQUIRE(info.status == 0);
    CHECK_THAT(info.output, Catch::Contains("\"dims\":[24,20,16]") && Catch::Contains("\"value_offset\":-1024") &&
                                Catch::Contains("\"source\":\"ImagePositionPatient\",\"frame\":\"RAS\",\"file_axes\":\"LPS\""));
}
#endif
