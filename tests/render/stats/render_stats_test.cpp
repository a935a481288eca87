// SPDX-License-Identifier: BSD-3-Clause
// The statistics generated from their one list: every listed figure in the JSON line with its
// value, every band counter summed, the JSON valid.
#include "render/stats/render_stats.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iterator>
#include <set>
#include <string>

using namespace isoplane;

namespace {

void setDistinct(uint64_t& x, uint64_t v) { x = v; }
void setDistinct(int64_t& x, uint64_t v) { x = int64_t(v); }
void setDistinct(int& x, uint64_t v) { x = int(v); }
void setDistinct(double& x, uint64_t v) { x = double(v) + 0.25; }
void setDistinct(bool& x, uint64_t) { x = true; }
void setDistinct(const char*& x, uint64_t) { x = "reused"; }

// The JSON value of one figure against the figure (reals chosen exact in every row's format).
void checkJson(const nlohmann::ordered_json& j, const char* name, uint64_t x) { CHECK(j.at(name).get<uint64_t>() == x); }
void checkJson(const nlohmann::ordered_json& j, const char* name, int64_t x) { CHECK(j.at(name).get<int64_t>() == x); }
void checkJson(const nlohmann::ordered_json& j, const char* name, int x) { CHECK(j.at(name).get<int>() == x); }
void checkJson(const nlohmann::ordered_json& j, const char* name, double x) { CHECK(j.at(name).get<double>() == x); }
void checkJson(const nlohmann::ordered_json& j, const char* name, bool x) { CHECK(j.at(name).get<bool>() == x); }
void checkJson(const nlohmann::ordered_json& j, const char* name, const char* x) { CHECK(j.at(name).get<std::string>() == x); }

// Every figure of `st` set to a value of its own, from `seed` up.
RenderStats distinctStats(uint64_t seed) {
    RenderStats st;
    uint64_t v = seed;
#define SET_STAT(kind, name, ...) setDistinct(st.name, v++);
    ISOPLANE_RENDER_STATS(SET_STAT, SET_STAT, SET_STAT)
#undef SET_STAT
    return st;
}


}  // namespace

TEST_CASE("stats: the list names every figure once, in the documented JSON order") {
    const std::vector<StatField>& fields = renderStatFields();
    std::set<std::string> names;
    for (const StatField& f : fields) {
        CHECK(names.insert(f.name).second);
        CHECK(std::string(f.description).size() > 10);
        if (f.kind == StatKind::Real) CHECK(std::string(f.format).size() > 1);
    }
    // The first and last keys that scripts read by position, and the ones kept out of JSON.
    REQUIRE(fields.size() == 45);
    CHECK(std::string(fields.front().name) == "width");
    CHECK(std::string(fields[42].name) == "render_s");
    CHECK(!fields[43].listed);
    CHECK(!fields[44].listed);
}

TEST_CASE("stats: the JSON line parses and holds every listed figure with its value") {
    const RenderStats st = distinctStats(3);
    json::Object before(json::Spacing::Compact);
    before.add("input", "a \"quoted\" name");
    const std::string text = statsJson(st, before);
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    CHECK(j.begin().key() == "input");
    CHECK(j["input"] == "a \"quoted\" name");
    size_t listed = 0;
    auto key = std::next(j.begin());
    for (const StatField& f : renderStatFields()) {
        if (!f.listed) {
            CHECK(!j.contains(f.name));
            continue;
        }
        ++listed;
        INFO(f.name);
        REQUIRE(key != j.end());
        CHECK(key.key() == f.name);
        ++key;
    }
    CHECK(j.size() == listed + 1);
#define CHECK_JSON(kind, name, ...) checkJson(j, #name, st.name);
    ISOPLANE_RENDER_STATS(CHECK_JSON, CHECK_JSON, ISOPLANE_STAT_IGNORE)
#undef CHECK_JSON
    CHECK(j["width"] == 3);
    CHECK(j["iso"] == 7.25);
    CHECK(j["intensity_reused"] == true);
    CHECK(j["surface_cells_kept"] == "reused");
    CHECK(j["cells_changing"] == st.cells_changing);
}

TEST_CASE("stats: the JSON keeps the order and formats of the list") {
    RenderStats st;
    st.iso = 80;
    st.projected_area = 1.23456;
    st.render_s = 0.5;
    const std::string text = statsJson(st);
    CHECK(text.rfind("{\"width\":0,\"height\":0,\"threads\":0,\"bands\":0,\"iso\":80,\"footprint\":0,", 0) == 0);
    CHECK(text.find("\"cells_changing\":null,") != std::string::npos);
    CHECK(text.find("\"surface_cells_kept\":\"off\"") != std::string::npos);
    CHECK(text.find("\"projected_area\":1.235,") != std::string::npos);
    CHECK(text.find(",\"render_s\":0.500000}") != std::string::npos);
    st.cells_changing = 0;  // audited, and no drawn cell changed a pixel: 0, not "not measured"
    CHECK(statsJson(st).find("\"cells_changing\":0,") != std::string::npos);
    st.traverse_s = NAN;
    CHECK(nlohmann::json::parse(statsJson(st))["traverse_s"].is_null());
}

TEST_CASE("stats: addBandCounters sums every band counter over the bands") {
    std::vector<BandCounters> bands(2);
    uint64_t v = 1;
#define SET_BAND(kind, name, def, format, member, description) \
    bands[0].member = decltype(bands[0].member)(v), bands[1].member = decltype(bands[1].member)(100 * v), ++v;
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_IGNORE, SET_BAND, ISOPLANE_STAT_IGNORE)
#undef SET_BAND
    RenderStats st;
    st.cells_visited = 5;  // a figure counted before the bands' is added to
    addBandCounters(bands, false, &st);
    CHECK(st.cells_visited == 5 + 1 + 100);
    CHECK(st.surface_cells == 2 + 200);
    CHECK(st.table_entries_touched == bands[0].table_entries + bands[1].table_entries);
    CHECK(st.table_entries == 0);  // a frame figure of the same name is not a band's
    CHECK(st.projected_area == bands[0].projected_area + bands[1].projected_area);
    CHECK(st.cells_changing == -1);  // not audited
    CHECK(st.cells_total == 0);
    // Every BAND row, through the list.
    uint64_t k = 1;
#define CHECK_BAND(kind, name, def, format, member, description) \
    if (StatKind::kind != StatKind::OptionalCount) {               \
        INFO(#name);                                               \
        CHECK(double(st.name) == double(k) + 100.0 * double(k) + (k == 1 ? 5 : 0)); \
    }                                                              \
    ++k;
    ISOPLANE_RENDER_STATS(ISOPLANE_STAT_IGNORE, CHECK_BAND, ISOPLANE_STAT_IGNORE)
#undef CHECK_BAND
    RenderStats audited;
    addBandCounters(bands, true, &audited);
    CHECK(audited.cells_changing == int64_t(bands[0].cells_changing + bands[1].cells_changing));
    RenderStats none;
    addBandCounters({}, true, &none);
    CHECK(none.cells_changing == 0);
}
