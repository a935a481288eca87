// SPDX-License-Identifier: BSD-3-Clause
// HDF5 datasets written here with the HDF5 C API, read back through loadVolume("f.h5:/path").
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "tests/formats/volume_test_util.h"

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

using namespace isoplane;
using namespace volume_test;
using Catch::Contains;

namespace {

// Writes `data` (native type `mem_type`) as dataset `name` of file type `file_type` with HDF5
// dims `hdims` (slowest first); chunked and deflated when `compress`; optional spacing attribute.
void writeDataset(const std::string& path, const char* name, hid_t file_type, hid_t mem_type,
                  std::vector<hsize_t> hdims, const void* data, bool compress,
                  const double* spacing = nullptr) {
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (compress) {
        H5Pset_chunk(dcpl, int(hdims.size()), hdims.data());
        H5Pset_deflate(dcpl, 6);
    }
    const hid_t space = H5Screate_simple(int(hdims.size()), hdims.data(), nullptr);
    const hid_t d = H5Dcreate2(f, name, file_type, space, lcpl, dcpl, H5P_DEFAULT);
    REQUIRE(d >= 0);
    REQUIRE(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    if (spacing) {
        const hsize_t three = 3;
        const hid_t aspace = H5Screate_simple(1, &three, nullptr);
        const hid_t a = H5Acreate2(d, "spacing", H5T_IEEE_F64LE, aspace, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_DOUBLE, spacing);
        H5Aclose(a);
        H5Sclose(aspace);
    }
    H5Dclose(d);
    H5Sclose(space);
    H5Pclose(dcpl);
    H5Pclose(lcpl);
    H5Fclose(f);
}

std::vector<int16_t> testSamples() {
    std::vector<int16_t> out;
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) out.push_back(testValue(x, y, z));
    return out;
}

void requireTestVolume(const Volume& v) {
    REQUIRE(v.dims == std::array<size_t, 3>{kX, kY, kZ});
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) REQUIRE(v.value(x, y, z) == testValue(x, y, z));
}

}  // namespace

TEST_CASE("HDF5: a contiguous dataset in a group is mapped, dims reversed, spacing read") {
    ScratchDir dir;
    const std::string path = dir.file("v.h5");
    const std::vector<int16_t> s = testSamples();
    const double spacing[3] = {0.5, 2, 3};
    writeDataset(path, "/scans/ct", H5T_STD_I16LE, H5T_NATIVE_INT16, {kZ, kY, kX}, s.data(), false, spacing);
    const Volume v = loadVolume(path + ":/scans/ct");
    requireTestVolume(v);
    CHECK(v.type == ScalarType::Int16);
    CHECK(v.mapped);
    CHECK(v.spacing == std::array<double, 3>{0.5, 2, 3});
    CHECK(v.source == path + ":/scans/ct");
}

TEST_CASE("HDF5: chunked deflated and big-endian datasets are converted into memory") {
    ScratchDir dir;
    const std::vector<int16_t> s = testSamples();
    writeDataset(dir.file("c.h5"), "vol", H5T_STD_I16LE, H5T_NATIVE_INT16, {kZ, kY, kX}, s.data(), true);
    const Volume c = loadVolume(dir.file("c.h5") + ":/vol");
    requireTestVolume(c);
    CHECK_FALSE(c.mapped);
    CHECK(c.spacing == std::array<double, 3>{1, 1, 1});

    writeDataset(dir.file("b.h5"), "vol", H5T_STD_I16BE, H5T_NATIVE_INT16, {kZ, kY, kX}, s.data(), false);
    const Volume b = loadVolume(dir.file("b.h5") + ":vol");
    requireTestVolume(b);
    CHECK_FALSE(b.mapped);

    std::vector<float> f(s.begin(), s.end());
    writeDataset(dir.file("f.h5"), "vol", H5T_IEEE_F32BE, H5T_NATIVE_FLOAT, {kZ, kY, kX}, f.data(), false);
    const Volume fv = loadVolume(dir.file("f.h5") + ":/vol");
    CHECK(fv.type == ScalarType::Float32);
    requireTestVolume(fv);
}

TEST_CASE("HDF5 errors name the file and the dataset") {
    ScratchDir dir;
    const std::string path = dir.file("v.h5");
    const std::vector<int16_t> s = testSamples();
    writeDataset(path, "/a/flat", H5T_STD_I16LE, H5T_NATIVE_INT16, {kZ * kY, kX}, s.data(), false);
    REQUIRE_THROWS_WITH(loadVolume(path + ":/a/missing"), Contains(path) && Contains("no dataset '/a/missing'"));
    REQUIRE_THROWS_WITH(loadVolume(path + ":/b/c/d"), Contains(path) && Contains("no dataset '/b/c/d'"));
    REQUIRE_THROWS_WITH(loadVolume(path + ":/a"), Contains(path) && Contains("'/a' is not a dataset"));
    REQUIRE_THROWS_WITH(loadVolume(path + ":/a/flat"), Contains(path) && Contains("has rank 2") &&
                                                           Contains("'/a/flat'"));
    REQUIRE_THROWS_WITH(loadVolume(path + ":"), Contains(path) && Contains("no dataset named"));

    std::vector<int64_t> wide(s.begin(), s.end());
    writeDataset(dir.file("w.h5"), "w", H5T_STD_I64LE, H5T_NATIVE_INT64, {kZ, kY, kX}, wide.data(), false);
    REQUIRE_THROWS_WITH(loadVolume(dir.file("w.h5") + ":/w"), Contains(dir.file("w.h5")) && Contains("type"));

    writeFile(dir.file("not.h5"), std::string("plain text"));
    REQUIRE_THROWS_WITH(loadVolume(dir.file("not.h5") + ":/x"), Contains(dir.file("not.h5")) && Contains("HDF5"));
    REQUIRE_THROWS_WITH(loadVolume(dir.file("absent.h5") + ":/x"), Contains(dir.file("absent.h5")));
}

namespace {

// Sets ISOPLANE_LIBEXEC for the scope of a test and restores what was there.
struct LibexecOverride {
    std::string old;
    bool had;
    explicit LibexecOverride(const std::string& dir) {
        const char* v = std::getenv("ISOPLANE_LIBEXEC");
        had = v != nullptr;
        if (had) old = v;
        setenv("ISOPLANE_LIBEXEC", dir.c_str(), 1);
    }
    ~LibexecOverride() {
        if (had) setenv("ISOPLANE_LIBEXEC", old.c_str(), 1);
        else unsetenv("ISOPLANE_LIBEXEC");
    }
};

void writeHelper(const std::string& dir, const std::string& script) {
    const std::string path = dir + "/isoplane-hdf5-check";
    writeFile(path, "#!/bin/sh\n" + script + "\n");
    REQUIRE(chmod(path.c_str(), 0755) == 0);
}

}  // namespace

TEST_CASE("HDF5: the isolating child process is waited on for a bounded time, then killed") {
    ScratchDir dir;
    const std::string path = dir.file("v.h5");
    const std::vector<int16_t> s = testSamples();
    writeDataset(path, "vol", H5T_STD_I16LE, H5T_NATIVE_INT16, {kZ, kY, kX}, s.data(), true);
    VolumeLoadOptions options;
    options.hdf5_check_seconds = 0.5;
    {
        // A helper that never finishes stands for libhdf5 looping on a malformed file.
        LibexecOverride libexec(dir.path);
        writeHelper(dir.path, "exec sleep 60");
        const auto start = std::chrono::steady_clock::now();
        REQUIRE_THROWS_WITH(loadVolume(path + ":/vol", options),
                            Contains(path) && Contains("did not finish reading it within 0.5 s"));
        CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));
        // One that dies by a signal is a crash of the library.
        writeHelper(dir.path, "kill -SEGV $$");
        REQUIRE_THROWS_WITH(loadVolume(path + ":/vol", options), Contains(path) && Contains("made the HDF5 library crash"));
    }
    // The real helper, found beside the test programs, reads it; so does a read without isolation.
    requireTestVolume(loadVolume(path + ":/vol", options));
    options.isolate_hdf5 = false;
    requireTestVolume(loadVolume(path + ":/vol", options));
}

TEST_CASE("HDF5: loads from many threads at once finish, each through its own child process") {
    ScratchDir dir;
    const std::string path = dir.file("v.h5");
    const std::vector<int16_t> s = testSamples();
    writeDataset(path, "vol", H5T_STD_I16LE, H5T_NATIVE_INT16, {kZ, kY, kX}, s.data(), true);
    std::vector<std::thread> threads;
    std::atomic<int> loaded{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&] {
            for (int i = 0; i < 10; ++i)
                if (loadVolume(path + ":/vol").voxelCount() == kX * kY * kZ) ++loaded;
        });
    for (std::thread& t : threads) t.join();
    CHECK(loaded == 40);
}
