// SPDX-License-Identifier: BSD-3-Clause
// tableerror as a program: summary, JSON, --write, and its error messages and exit codes.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tablegen/entry_error.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

using Run = isoplane_test::CommandResult;

Run run(const std::string& arguments) {
    return isoplane_test::runCommand(std::string(TABLEERROR_EXE) + " " + arguments + " 2>&1");
}

std::string writeTable(const isoplane_test::TempDir& dir) {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 3, 1);
    GeneratedTable t = generateTable(e, Method::EdgeCrossings, 1, 1);
    std::vector<SectionPayload> sections = tableSections(t);
    const std::string path = dir.file("t.iptab");
    writeTableFile(path, t.params, sections, 3);
    return path;
}

}  // namespace

TEST_CASE("tableerror prints a summary, JSON, and writes a table that verifies", "[tools]") {
    isoplane_test::TempDir dir;
    const std::string table = writeTable(dir);
    const Run text = run(table + " --subdivision 8 --threads 2");
    CHECK(text.status == 0);
    CHECK(text.output.find("value fit |area error|") != std::string::npos);
    CHECK(text.output.find("orthogonal fit normal angle") != std::string::npos);

    const std::string out = dir.file("out.iptab");
    const Run json = run(table + " --subdivision 8 --json --write " + out);
    CHECK(json.status == 0);
    CHECK(json.output.rfind("{\"file\": ", 0) == 0);
    CHECK(json.output.find("\"fit_rms_distance\": {\"count\": ") != std::string::npos);
    CHECK(json.output.find("\"hole\": ") != std::string::npos);
    const Table t = Table::open(out, Verify::Full);
    REQUIRE(t.entryErrors() != nullptr);
    CHECK(t.entryErrorStride() == size_t(kEntryErrorColumns));
    CHECK(t.entryErrors()[kColSubdivision] == 8);
}

TEST_CASE("tableerror refuses bad input with a message and a non-zero status", "[tools]") {
    isoplane_test::TempDir dir;
    const std::string table = writeTable(dir);
    const Run missing = run(dir.file("absent.iptab"));
    CHECK(missing.status == 1);
    CHECK(missing.output.rfind("tableerror: ", 0) == 0);
    CHECK(missing.output.find("absent.iptab") != std::string::npos);

    isoplane_test::writeBytes(dir.file("junk.iptab"), std::vector<unsigned char>(300, 7));
    const Run junk = run(dir.file("junk.iptab"));
    CHECK(junk.status == 1);
    CHECK(junk.output.find("junk.iptab") != std::string::npos);

    // Command-line mistakes are usage errors (docs/guide/tools.md).
    CHECK(run(table + " --subdivision 0").status == 2);
    CHECK(run(table + " --subdivision x").status == 2);
    CHECK(run(table + " --sample -3").status == 2);
    CHECK(run(table + " --frobnicate").status == 2);
    CHECK(run("").status == 2);
}
