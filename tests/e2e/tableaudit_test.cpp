// SPDX-License-Identifier: BSD-3-Clause
// tableaudit as scripts use it: one JSON object per file on standard output whatever the file's
// fault, naming the tier that refused it and the first failing entries; several files per run;
// --manifest over a whole table set.
#include <catch2/catch.hpp>

#include <dirent.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/run_checked.h"

namespace {

using Json = nlohmann::json;
const std::string kAudit = TABLEAUDIT_EXE, kTablegen = TABLEGEN_EXE;

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

// The .iptab files of a folder, sorted.
std::vector<std::string> tablesIn(const std::string& dir) {
    std::vector<std::string> out;
    DIR* d = opendir(dir.c_str());
    REQUIRE(d != nullptr);
    while (dirent* e = readdir(d)) {
        const std::string name = e->d_name;
        if (name.size() > 6 && name.compare(name.size() - 6, 6, ".iptab") == 0) out.push_back(dir + "/" + name);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

bool isGood(const std::string& path) {
    for (const char* good : {"/r3-good.iptab", "/good-r2-v1.0.iptab", "/good-r2-v1.0-zstd.iptab",
                             "/future-minor-optional-section.iptab"})
        if (path.size() >= std::strlen(good) && path.compare(path.size() - std::strlen(good), std::string::npos, good) == 0)
            return true;
    return false;
}

// One run's standard output as exactly one JSON object.
Json oneObject(const std::string& command, int* status) {
    const isoplane_test::CommandResult r = isoplane_test::runChecked(command + " 2>/dev/null");
    *status = r.status;
    const std::vector<std::string> out = lines(r.output);
    INFO(command << "\n" << r.output);
    REQUIRE(out.size() == 1);
    Json j;
    REQUIRE_NOTHROW(j = Json::parse(out[0]));
    REQUIRE(j.is_object());
    return j;
}

void flipByte(const std::string& path, size_t at) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    REQUIRE(f.good());
    f.seekg(std::streamoff(at));
    char c = 0;
    f.get(c);
    f.seekp(std::streamoff(at));
    f.put(char(c ^ 1));
}

}  // namespace

TEST_CASE("tableaudit --json prints one object naming the failure for every damaged table") {
    std::vector<std::string> files = tablesIn(std::string(SOURCE_DIR) + "/tests/hostile/files");
    const std::vector<std::string> more = tablesIn(std::string(SOURCE_DIR) + "/tests/formats/data/table");
    files.insert(files.end(), more.begin(), more.end());
    REQUIRE(files.size() >= 30);
    int damaged = 0;
    for (const std::string& file : files) {
        INFO(file);
        int status = -1;
        const Json j = oneObject(kAudit + " '" + file + "' --json --samples 2000", &status);
        CHECK(j.at("file") == file);
        if (isGood(file)) {
            CHECK(status == 0);
            CHECK(j.at("passed") == true);
            CHECK(j.at("tier").is_null());
            continue;
        }
        ++damaged;
        CHECK(status == 1);
        CHECK(j.at("passed") == false);
        const std::string tier = j.at("tier");
        CHECK((tier == "structure" || tier == "checksum" || tier == "entries"));
        const std::string message = j.at("message");
        CHECK_THAT(message, Catch::StartsWith(file + ": "));
        CHECK(message.size() > file.size() + 10);
        if (tier == "entries") {
            REQUIRE(!j.at("failures").empty());
            for (const Json& f : j.at("failures")) {
                CHECK(f.at("entry").is_number_unsigned());
                for (const char* key : {"check", "field", "value", "expected", "tolerance", "message"})
                    CHECK(f.contains(key));
            }
        }
    }
    CHECK(damaged >= 30);
}

TEST_CASE("tableaudit --json names the entry, field, value, expected value and tolerance") {
    const std::string dir = std::string(SOURCE_DIR) + "/tests/hostile/files/";
    int status = -1;
    const Json zero = oneObject(kAudit + " " + dir + "every-area-zero-crc-valid.iptab --json", &status);
    CHECK(status == 1);
    CHECK(zero.at("tier") == "entries");
    const Json& first = zero.at("failures").at(0);
    CHECK(first.at("check") == "entry");
    CHECK(first.at("entry") == 2);  // entries 0 and 1 are empty, and their area 0 is right
    CHECK(first.at("tuple") == "[0 0 0 0 0 0 0 2]");
    CHECK(first.at("field") == "area");
    CHECK(first.at("value") == 0.0);
    CHECK(first.at("expected").get<double>() == Approx(0.216506351));  // sqrt(3)/8
    CHECK(first.at("tolerance").get<double>() == Approx(1e-6));
    CHECK(zero.at("failures").size() == 10);

    const Json nan = oneObject(kAudit + " " + dir + "nan-residuals-crc-valid.iptab --json", &status);
    CHECK(status == 1);
    CHECK(nan.at("tier") == "entries");
    CHECK(nan.at("nonfinite_entries") == 267);
    CHECK(nan.at("failures").at(0).at("check") == "values");
    CHECK(nan.at("failures").at(0).at("field") == "residual");
    CHECK(nan.at("failures").at(0).at("value").is_null());  // NaN has no JSON number

    const Json missing = oneObject(kAudit + " " + dir + "no-such-table.iptab --json", &status);
    CHECK(status == 1);
    CHECK(missing.at("tier") == "open");
    CHECK_THAT(missing.at("message").get<std::string>(), Catch::Contains("No such file"));
}

TEST_CASE("tableaudit takes several files: one JSON line each, exit 1 when any fails") {
    const std::string dir = std::string(SOURCE_DIR) + "/tests/hostile/files/";
    const std::string files = dir + "r3-good.iptab " + dir + "truncated-last-byte.iptab " + dir + "r3-good.iptab";
    const isoplane_test::CommandResult r = isoplane_test::runChecked(kAudit + " " + files + " --json --samples 1000 2>/dev/null");
    CHECK(r.status == 1);
    const std::vector<std::string> out = lines(r.output);
    REQUIRE(out.size() == 3);
    CHECK(Json::parse(out[0]).at("passed") == true);
    CHECK(Json::parse(out[1]).at("tier") == "structure");
    CHECK(Json::parse(out[2]).at("passed") == true);
    CHECK(isoplane_test::runChecked(kAudit + " " + dir + "r3-good.iptab " + dir + "r3-good.iptab --samples 1000").status == 0);
}

TEST_CASE("tableaudit --manifest passes a generated set and names the file with one changed byte") {
    isoplane_test::TempDir dir;
    const std::string manifest = dir.file("MANIFEST.tsv");
    REQUIRE(isoplane_test::runChecked(kTablegen + " --r 2..4 --out " + dir.path() + " --manifest " + manifest +
                                      " --threads 2 > /dev/null").status == 0);
    const std::string audit = kAudit + " --manifest " + manifest + " " + dir.path() + " --samples 2000 --json";
    isoplane_test::CommandResult r = isoplane_test::runChecked(audit + " 2>/dev/null");
    CHECK(r.status == 0);
    std::vector<std::string> out = lines(r.output);
    REQUIRE(out.size() == 10);  // 9 tables, then the set
    for (size_t i = 0; i < 9; ++i) CHECK(Json::parse(out[i]).at("passed") == true);
    Json set = Json::parse(out[9]);
    CHECK(set.at("files") == 9);
    CHECK(set.at("failed") == 0);
    CHECK(set.at("passed") == true);

    const std::string victim = "isoplane-r3-sans-clamped-exact48-L1.iptab";
    flipByte(dir.file(victim), 1000);
    r = isoplane_test::runChecked(audit + " 2>&1");
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::Contains(victim + ": has SHA-256 "));
    out = lines(r.output);
    set = Json::parse(out.back());
    CHECK(set.at("failed") == 1);
    CHECK(set.at("failed_files").at(0) == victim);
    bool named = false;
    for (const std::string& line : out)
        if (line[0] == '{' && Json::parse(line).value("tier", Json()).is_string()) {
            const Json j = Json::parse(line);
            CHECK(j.at("tier") == "manifest");
            named = j.at("file").get<std::string>().find(victim) != std::string::npos;
        }
    CHECK(named);

    // The text form exits 1 and names it too; a file the manifest lists but the folder lacks fails.
    std::remove(dir.file("isoplane-r2-all-voxels-exact48-L0.5.iptab").c_str());
    r = isoplane_test::runChecked(kAudit + " --manifest " + manifest + " " + dir.path() + " --samples 2000 2>&1");
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::Contains(victim));
    CHECK_THAT(r.output, Catch::Contains("isoplane-r2-all-voxels-exact48-L0.5.iptab: cannot open the table file"));
    CHECK_THAT(r.output, Catch::Contains("9 files, 2 failed, FAILED"));

    // A manifest that cannot be read still gives its one object.
    int status = -1;
    const Json none = oneObject(kAudit + " --manifest " + dir.file("absent.tsv") + " " + dir.path() + " --json", &status);
    CHECK(status == 1);
    CHECK(none.at("passed") == false);
    CHECK(none.at("tier") == "manifest");
    CHECK_THAT(none.at("message").get<std::string>(), Catch::Contains("absent.tsv"));
}
