// SPDX-License-Identifier: BSD-3-Clause
// HDF5 round trips of tables, the self-description of the export (formats/table/HDF5.md: the
// representative tuples, the symmetry table, chunked and deflated datasets, UTF-8 strings), its
// reading through h5py when installed, and rejection of malformed HDF5 files.
#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cstring>
#include <fstream>

#include "formats/table/table_hdf5.h"
#include "runtime/indexing.h"
#include "runtime/symmetry.h"
#include "tablegen/generate.h"
#include "tests/run_checked.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
std::string writeTable(const isoplane_test::TempDir& dir, int r, Scheme s) {
    const std::string path = dir.file("t.iptab");
    generateTableFile(path, s, r, Method::SansClamped, midpointLevel(r), 3, 2);
    return path;
}
// A whole dataset of rows x cols elements of mem_type; fails the test if its size differs.
template <class T>
std::vector<T> readWhole(hid_t file, const char* name, hid_t mem_type, size_t count) {
    const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
    REQUIRE(set >= 0);
    const hid_t space = H5Dget_space(set);
    CHECK(size_t(H5Sget_simple_extent_npoints(space)) == count);
    std::vector<T> out(count);
    if (count) CHECK(H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
    H5Sclose(space);
    H5Dclose(set);
    return out;
}

// The h5py checker beside this source file.
std::string checkScript() {
    const std::string here = __FILE__;
    return here.substr(0, here.find_last_of('/') + 1) + "table_hdf5_h5py_check.py";
}

bool isUtf8VariableString(hid_t where, const char* name) {
    const hid_t attr = H5Aopen(where, name, H5P_DEFAULT);
    if (attr < 0) return false;
    const hid_t type = H5Aget_type(attr);
    const bool ok = H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0 && H5Tget_cset(type) == H5T_CSET_UTF8;
    H5Tclose(type);
    H5Aclose(attr);
    return ok;
}

bool isChunkedAndDeflated(hid_t file, const char* name) {
    const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
    const hid_t plist = H5Dget_create_plist(set);
    bool deflate = false;
    for (int k = 0; k < H5Pget_nfilters(plist); ++k) {
        unsigned flags = 0, values[8];
        size_t n_values = 8;
        deflate |= H5Pget_filter2(plist, unsigned(k), &flags, &n_values, values, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE;
    }
    const bool chunked = H5Pget_layout(plist) == H5D_CHUNKED;
    H5Pclose(plist);
    H5Dclose(set);
    return chunked && deflate;
}

}  // namespace

TEST_CASE("the export names each entry's representative tuple and holds the 48 symmetries") {
    isoplane_test::TempDir dir;
    for (auto [s, r] : {std::pair<Scheme, int>{Scheme::Full, 3}, {Scheme::Paper, 4}, {Scheme::Exact48, 4},
                        {Scheme::Exact96, 4}}) {
        INFO(schemeName(s) << " r " << r);
        const std::string path = writeTable(dir, r, s);
        exportTableHdf5(path, dir.file("t.h5"));
        const Table table = Table::open(path);
        const uint64_t n = table.info().entries;
        const hid_t file = H5Fopen(dir.file("t.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        REQUIRE(file >= 0);
        for (const char* name : {"format", "format_version", "method", "scheme", "generator", "description"})
            CHECK(isUtf8VariableString(file, name));
        for (const char* name : {"normal", "area", "flags", "residual", "representative"}) {
            INFO(name);
            CHECK(isChunkedAndDeflated(file, name));
            const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
            CHECK(isUtf8VariableString(set, "description"));
            CHECK(isUtf8VariableString(set, "units"));
            H5Dclose(set);
        }

        // The runtime's look-up of each representative answers with that very entry; an exact
        // scheme's representative is the smallest key of its class.
        const std::vector<uint8_t> rep = readWhole<uint8_t>(file, "representative", H5T_NATIVE_UINT8, 8 * n);
        uint64_t wrong_entry = 0, out_of_range = 0, not_smallest = 0;
        for (uint64_t i = 0; i < n; ++i) {
            const uint8_t* v = &rep[8 * i];
            for (int k = 0; k < 8; ++k) out_of_range += v[k] >= r;
            if (table.lookupFull(v).entry != i) ++wrong_entry;
            if ((s == Scheme::Exact48 || s == Scheme::Exact96) &&
                canonicalForm(v, r, s == Scheme::Exact96).key != tupleKey(v))
                ++not_smallest;
        }
        CHECK(out_of_range == 0);
        CHECK(wrong_entry == 0);
        CHECK(not_smallest == 0);

        const std::vector<uint8_t> vertex = readWhole<uint8_t>(file, "symmetry/vertex", H5T_NATIVE_UINT8, 48 * 8);
        const std::vector<int8_t> matrix = readWhole<int8_t>(file, "symmetry/matrix", H5T_NATIVE_INT8, 48 * 9);
        for (int g = 0; g < kSymmetryCount; ++g) {
            const CubeSymmetry& sym = cubeSymmetries()[size_t(g)];
            CHECK(std::memcmp(&vertex[8 * size_t(g)], sym.vertex, 8) == 0);
            CHECK(std::memcmp(&matrix[9 * size_t(g)], sym.matrix, 9) == 0);
        }
        H5Fclose(file);
    }
}

TEST_CASE("h5py reads the export as str attributes and arrays equal to the runtime's table") {
    if (isoplane_test::runCommand("/usr/bin/python3 -c 'import h5py' 2>/dev/null").status != 0) {
        WARN("h5py is not installed for /usr/bin/python3 (scripts/setup.sh installs python3-h5py): not checked");
        return;
    }
    isoplane_test::TempDir dir;
    for (Scheme s : {Scheme::Paper, Scheme::Exact48, Scheme::Exact96}) {
        INFO(schemeName(s));
        const std::string path = writeTable(dir, 4, s);
        exportTableHdf5(path, dir.file("t.h5"));
        const Table table = Table::open(path);
        const uint64_t n = table.info().entries;
        std::vector<float> normal, area;
        for (uint64_t i = 0; i < n; ++i) {
            normal.insert(normal.end(), table.geometry()[i].normal, table.geometry()[i].normal + 3);
            area.push_back(table.geometry()[i].area);
        }
        {
            std::ofstream dump(dir.file("runtime.bin"), std::ios::binary);
            dump.write(reinterpret_cast<const char*>(normal.data()), std::streamsize(normal.size() * 4));
            dump.write(reinterpret_cast<const char*>(area.data()), std::streamsize(n * 4));
            dump.write(reinterpret_cast<const char*>(table.flags()), std::streamsize(n));
            dump.write(reinterpret_cast<const char*>(table.residuals()), std::streamsize(n * 4));
            if (table.remap())
                dump.write(reinterpret_cast<const char*>(table.remap()), std::streamsize(table.info().index_entries * 4));
        }
        const isoplane_test::CommandResult check = isoplane_test::runChecked(
            "/usr/bin/python3 " + checkScript() + " " + dir.file("t.h5") + " " + dir.file("runtime.bin") + " 2>&1");
        INFO(check.output);
        CHECK(check.status == 0);
        CHECK(check.output == "ok\n");
    }
}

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
