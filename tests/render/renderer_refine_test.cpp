// SPDX-License-Identifier: BSD-3-Clause
// Refinement (render/cpu/refinement.h, paper section 7): cells whose table entry's error exceeds the
// bound are drawn as sub-cells. Needs a table with the entry-error section (tablegen/entry_error.h).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>

#include "runtime/table_reader.h"
#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tablegen/entry_error.h"
#include "tablegen/generate.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The standard exact48 table of range r with its entry-error section (subdivision 8, no
// orthogonal fits), generated in-process once.
const Table& tableWithErrors(int r) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<Table>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[r];
    if (!slot) {
        const std::string dir = "render-refine-tables-" + std::to_string(::getpid());
        ::mkdir(dir.c_str(), 0755);
        const double level = midpointLevel(r);
        const std::string path = dir + "/" + standardTableName(r, Method::EdgeCrossings, Scheme::Exact48, level);
        const std::string with_errors = path + ".errors.iptab";
        generateTableFile(path, Scheme::Exact48, r, Method::EdgeCrossings, level, 0, 2);
        {
            const OpenedTableFile opened = openTableFile(path, Verify::Full);
            TableErrorOptions options;
            options.subdivision = 8;
            options.plane_fit_sample = 0;
            options.threads = 2;
            writeTableWithErrors(opened, computeTableErrors(opened, options), kEntryErrorColumns, with_errors, 0);
        }
        slot = std::make_unique<Table>(Table::open(with_errors));
        ::unlink(path.c_str());
        ::unlink(with_errors.c_str());
        ::rmdir(dir.c_str());
    }
    return *slot;
}

}  // namespace

TEST_CASE("refinement draws sub-cells exactly where entries are wrong enough, keeping every invariant") {
    const size_t n = 64;
    const Volume vol = makeSphereVolume(n);
    Renderer renderer(vol);
    const Table& table = tableWithErrors(4);
    RenderOptions o;
    o.iso = kSphereLevel;
    o.threads = 1;
    o.table_name = "r4 with errors";
    RenderStats plain, none, all, all_two, all_noskip;
    const Image base = renderer.render(table, o, &plain);
    o.refine = 1e9;  // no entry is that wrong
    CHECK(renderer.render(table, o, &none).rgba == base.rgba);
    CHECK(none.cells_refined == 0);
    o.refine = 0;  // every straddling entry has some error: all cells become sub-cells
    const Image a = renderer.render(table, o, &all);
    CHECK(all.cells_refined > 0);
    CHECK(all.cells_refined <= all.cells_composited);
    CHECK(a.rgba != base.rgba);
    o.threads = 2;
    CHECK(renderer.render(table, o, &all_two).rgba == a.rgba);
    o.skip = false;
    CHECK(renderer.render(table, o, &all_noskip).rgba == a.rgba);
    // Sub-cells close the surface like cells: the total within 1 % of the disc.
    const double disc = kPi * sphereRadius(n) * sphereRadius(n);
    INFO("coverage " << alphaSum(a) / disc - 1 << ", refined " << all.cells_refined);
    CHECK(std::fabs(alphaSum(a) / disc - 1) < 0.01);
    // What refinement needs, said as errors.
    o.skip = true;
    CHECK_THROWS_WITH(renderer.render(testTable(4), o), Catch::Contains("no entry-error section"));
    o.composite = CompositeMode::Add;
    CHECK_THROWS_WITH(renderer.render(table, o), Catch::Contains("coverage compositing"));
}

