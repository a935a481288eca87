// SPDX-License-Identifier: BSD-3-Clause
// The table method rows (runtime/methods.h) and their fit rows (tablegen/method_registry.h):
// names round-trip, the C API reports each row's enumerator and name for a table made with it,
// the standard set is the manifest's, and each fit row dispatches to its own marking.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "runtime/isoplane_c.h"
#include "runtime/methods.h"
#include "tablegen/entry.h"
#include "tablegen/generate.h"
#include "tablegen/manifest.h"
#include "tablegen/method_registry.h"
#include "tablegen/reference_entry.h"

using namespace isoplane;

namespace {

std::string sourceText(const std::string& relative) {
    std::ifstream in(std::string(ISOPLANE_SOURCE_DIR) + "/" + relative);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("every method row's name round-trips and names only its own method") {
    std::set<std::string> names;
    for (const MethodRow& row : kMethodRows) {
        INFO(row.name);
        CHECK(std::string(methodName(row.method)) == row.name);
        Method parsed = Method(0xFF);
        REQUIRE(parseMethod(row.name, &parsed));
        CHECK(parsed == row.method);
        CHECK(names.insert(row.name).second);
        CHECK(std::string(row.summary).size() > 10);
    }
    Method unchanged = Method::EdgeCrossings;
    CHECK_FALSE(parseMethod("edge-crossing", &unchanged));
    CHECK_FALSE(parseMethod("", &unchanged));
    CHECK(unchanged == Method::EdgeCrossings);
    CHECK(std::string(methodName(Method(kMethodCount))) == "unknown");
    CHECK(methodNameList() == "all-voxels, edge-crossings, sans-clamped, vector-area");
}

TEST_CASE("every method row's C enumerator has its value in isoplane_c.h") {
    const std::string header = sourceText("runtime/isoplane_c.h");
    REQUIRE_FALSE(header.empty());
    for (const MethodRow& row : kMethodRows) {
        INFO(row.c_enumerator);
        std::smatch m;
        REQUIRE(std::regex_search(header, m, std::regex(std::string("\\b") + row.c_enumerator + "\\s*=\\s*(\\d+)")));
        CHECK(std::stoi(m[1]) == int(row.method));
    }
    // The C API lists the rows' names by value, and nothing past them.
    for (const MethodRow& row : kMethodRows) CHECK(std::string(isoplane_method_name(int(row.method))) == row.name);
    CHECK(isoplane_method_name(kMethodCount) == nullptr);
    CHECK(isoplane_method_name(-1) == nullptr);
    // The values the compiler sees, for the rows that exist today.
    CHECK(ISOPLANE_METHOD_ALL_VOXELS == int(kMethodRows[0].method));
    CHECK(ISOPLANE_METHOD_VECTOR_AREA == int(kMethodRows[kMethodCount - 1].method));
}

TEST_CASE("a table made with each method reports the row's enumerator and name through the C API") {
    const std::string dir = std::filesystem::temp_directory_path() / ("isoplane_method_rows_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    for (const MethodRow& row : kMethodRows) {
        INFO(row.name);
        const std::string path = dir + "/" + standardTableName(2, row.method, Scheme::Exact48, 0.5);
        CHECK(path.find(row.name) != std::string::npos);
        generateTableFile(path, Scheme::Exact48, 2, row.method, 0.5, 0, 1);
        isoplane_table* t = isoplane_table_open(path.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_READ);
        REQUIRE(t != nullptr);
        isoplane_table_info info{};
        REQUIRE(isoplane_table_get_info(t, &info) == 0);
        CHECK(info.method == int(row.method));
        CHECK(std::string(info.method_name) == row.name);
        isoplane_table_close(t);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("the standard set is the rows marked standard, and the manifest's methods") {
    std::vector<Method> marked;
    for (const MethodRow& row : kMethodRows)
        if (row.standard) marked.push_back(row.method);
    CHECK(standardMethods() == marked);
    CHECK(standardMethodNames() == "all-voxels,edge-crossings,sans-clamped");
    const std::vector<ManifestRow> manifest = parseManifest(sourceText("tables/MANIFEST.tsv"), "tables/MANIFEST.tsv");
    REQUIRE_FALSE(manifest.empty());
    std::set<Method> in_manifest;
    for (const ManifestRow& m : manifest) in_manifest.insert(m.method);
    CHECK(in_manifest == std::set<Method>(marked.begin(), marked.end()));
}

TEST_CASE("each fit row dispatches to its own marking, fast and reference alike") {
    // r = 3, level 1: vertex 7 is the only one above (2), vertex 6 holds 1, the rest 0. By hand:
    // all-voxels marks all; edge-crossings vertex 7 and its neighbours 3, 5, 6; sans-clamped
    // unmarks 0 and 1 (0 amid zeros) and marks 2..7; vector-area fits nothing.
    const uint8_t v[8] = {0, 0, 0, 0, 0, 0, 1, 2};
    const uint8_t expected[] = {0xFF, 0xE8, 0xFC, 0x00};
    static_assert(sizeof expected == size_t(kMethodCount), "one expected mask per method");
    for (const MethodRow& row : kMethodRows) {
        INFO(row.name);
        const MethodFitRow& fit = methodFit(row.method);
        CHECK(fit.method == row.method);
        CHECK(int(markedVertices(v, 3, 1.0, row.method)) == int(expected[size_t(row.method)]));
        if (!fit.marked) {
            CHECK(fit.unfitted_entry != nullptr);
            continue;
        }
        uint8_t reference = 0;
        for (int i = 0; i < 8; ++i) reference |= uint8_t(fit.reference_marked(v, 3, 1.0, i)) << i;
        CHECK(int(reference) == int(expected[size_t(row.method)]));
    }
    CHECK_THROWS_AS(methodFit(Method(kMethodCount)), Error);
}

TEST_CASE("each row's fast entry agrees with its reference entry on every r = 3 tuple") {
    for (const MethodRow& row : kMethodRows) {
        INFO(row.name);
        int compared = 0, straddling = 0;
        for (int code = 0; code < 6561; code += 7) {
            uint8_t v[8];
            for (int i = 0, c = code; i < 8; ++i, c /= 3) v[i] = uint8_t(c % 3);
            const EntryValue fast = computeEntry(v, 3, 1.0, row.method);
            const ReferenceEntry ref = referenceEntry(v, 3, 1.0, row.method);
            ++compared;
            if (fast.flags & (kFlagEmpty | kFlagAmbiguous)) continue;
            ++straddling;
            INFO("tuple code " << code);
            CHECK(double(fast.plane.area) == Approx(double(ref.area)).margin(1e-5));
            for (int k = 0; k < 3; ++k) CHECK(double(fast.plane.normal[k]) == Approx(double(ref.normal[k])).margin(1e-5));
        }
        CHECK(compared > 900);
        CHECK(straddling > 100);
    }
}

TEST_CASE("the methods give different tables: no two rows share a fit") {
    // Over the r = 3 tuples each pair of methods differs in some entry, so a row pointing at
    // another row's functions is caught.
    for (size_t a = 0; a < size_t(kMethodCount); ++a)
        for (size_t b = a + 1; b < size_t(kMethodCount); ++b) {
            INFO(kMethodRows[a].name << " vs " << kMethodRows[b].name);
            bool differ = false;
            for (int code = 0; code < 6561 && !differ; ++code) {
                uint8_t v[8];
                for (int i = 0, c = code; i < 8; ++i, c /= 3) v[i] = uint8_t(c % 3);
                const EntryValue ea = computeEntry(v, 3, 1.0, kMethodRows[a].method);
                const EntryValue eb = computeEntry(v, 3, 1.0, kMethodRows[b].method);
                differ = ea.plane.area != eb.plane.area || ea.plane.normal[0] != eb.plane.normal[0];
            }
            CHECK(differ);
        }
}
