// HDF5 round trips of tables, and rejection of malformed HDF5 files.
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cstring>

#include "formats/table/table_hdf5.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
std::string writeTable(const isoplane_test::TempDir& dir, int r, Scheme s) {
    const std::string path = dir.file("t.iptab");
    generateTableFile(path, s, r, Method::SansClamped, midpointLevel(r), 3, 2);
    return path;
}
}  // namespace

TEST_CASE("export then import reproduces every entry, flag, residual and remap word") {
    isoplane_test::TempDir dir;
    for (Scheme s : {Scheme::Paper, Scheme::Exact48, Scheme::Exact96}) {
        const std::string path = writeTable(dir, 4, s);
        exportTableHdf5(path, dir.file("t.h5"));
        importTableHdf5(dir.file("t.h5"), dir.file("back.iptab"), 3);
        const Table a = Table::open(path), b = Table::open(dir.file("back.iptab"));
        REQUIRE(a.info().entries == b.info().entries);
        CHECK(b.info().scheme == s);
        CHECK(b.info().method == Method::SansClamped);
        CHECK(b.info().level == 1.5);
        CHECK(std::memcmp(a.geometry(), b.geometry(), a.info().entries * sizeof(Isoplane)) == 0);
        CHECK(std::memcmp(a.flags(), b.flags(), a.info().entries) == 0);
        CHECK(std::memcmp(a.residuals(), b.residuals(), a.info().entries * 4) == 0);
        if (a.remap()) CHECK(std::memcmp(a.remap(), b.remap(), a.info().index_entries * 4) == 0);
        // Identical contents give identical file bytes.
        CHECK(isoplane_test::readBytes(path) == isoplane_test::readBytes(dir.file("back.iptab")));
    }
}

TEST_CASE("malformed HDF5 input is rejected with the file and the problem named") {
    isoplane_test::TempDir dir;
    const std::string path = writeTable(dir, 3, Scheme::Exact48);
    const std::string h5 = dir.file("t.h5");
    exportTableHdf5(path, h5);
    REQUIRE_THROWS_WITH(importTableHdf5(dir.file("absent.h5"), dir.file("x.iptab"), 0),
                        Catch::Contains("absent.h5") && Catch::Contains("not a readable HDF5 file"));
    {  // drop the remap dataset
        const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        H5Ldelete(f, "remap", H5P_DEFAULT);
        H5Fclose(f);
    }
    REQUIRE_THROWS_WITH(importTableHdf5(h5, dir.file("x.iptab"), 0), Catch::Contains("lacks the dataset /remap"));
    exportTableHdf5(path, h5);
    {  // corrupt one flag byte into a reserved bit
        const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t d = H5Dopen2(f, "flags", H5P_DEFAULT);
        std::vector<uint8_t> flags(267);
        H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, flags.data());
        flags[5] |= 0x40;
        H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, flags.data());
        H5Dclose(d);
        H5Fclose(f);
    }
    REQUIRE_THROWS_WITH(importTableHdf5(h5, dir.file("x.iptab"), 0), Catch::Contains("reserved flag bits"));
    CHECK(isoplane_test::readBytes(dir.file("x.iptab")).empty());  // nothing half-written
}
