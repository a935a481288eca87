// SPDX-License-Identifier: BSD-3-Clause
// No tool writes over its own inputs or writes one output over another (tools/output_paths.h):
// the check itself on names, links and missing files, then every tool that writes, on the outputs
// that replaced inputs with exit 0 before: each run must fail with the message, leave every input
// byte for byte as it was and write nothing.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <map>
#include <string>
#include <vector>

#include "runtime/isoplane.h"
#include "tests/run_checked.h"
#include "tools/output_paths.h"

namespace {

using isoplane::cli::CommandFile;
using isoplane::cli::refuseOutputsOverInputs;
using Run = isoplane_test::CommandResult;

void touch(const std::string& path, const std::string& text = "x") {
    isoplane_test::writeBytes(path, std::vector<unsigned char>(text.begin(), text.end()));
}

std::string refusal(const std::vector<CommandFile>& in, const std::vector<CommandFile>& out) {
    try {
        refuseOutputsOverInputs(in, out);
    } catch (const isoplane::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("refuseOutputsOverInputs: the same file by name, link, hard link or folder link") {
    const isoplane_test::TempDir dir;
    const std::string d = dir.path();
    touch(d + "/in.raw");
    touch(d + "/other.raw");
    REQUIRE(mkdir((d + "/sub").c_str(), 0755) == 0);
    REQUIRE(symlink((d + "/in.raw").c_str(), (d + "/link.raw").c_str()) == 0);
    REQUIRE(symlink((d + "/sub").c_str(), (d + "/sublink").c_str()) == 0);
    REQUIRE(link((d + "/in.raw").c_str(), (d + "/hard.raw").c_str()) == 0);
    char cwd[4096];
    REQUIRE(getcwd(cwd, sizeof cwd) != nullptr);
    REQUIRE(chdir(d.c_str()) == 0);  // for the relative names
    const std::vector<CommandFile> in{{d + "/in.raw", "INPUT"}};

    CHECK(refusal(in, {{d + "/other.raw", "-o"}, {d + "/new.png", "--raw-out"}}).empty());
    CHECK(refusal(in, {{"", "-o"}, {"", "--raw-out"}}).empty());
    for (const std::string& same : {d + "/in.raw", d + "/link.raw", d + "/hard.raw", d + "/sub/../in.raw",
                                    d + "//in.raw", std::string("in.raw"), std::string("./sublink/../in.raw")}) {
        INFO(same);
        const std::string said = refusal(in, {{d + "/new.png", "-o"}, {same, "--raw-out"}});
        CHECK_THAT(said, Catch::Contains("--raw-out " + same + " is the same file as INPUT " + d + "/in.raw"));
        CHECK_THAT(said, Catch::Contains("would replace an input"));
    }
    // Files yet to be written: the same name in the same folder, whatever links lead there.
    for (const auto& pair : std::vector<std::pair<std::string, std::string>>{
             {d + "/sub/a.png", d + "/sublink/a.png"}, {"sub/a.png", d + "/sub/a.png"}, {"a.png", "./a.png"}}) {
        INFO(pair.first << " and " << pair.second);
        CHECK_THAT(refusal({}, {{pair.first, "-o"}, {pair.second, "--raw-out"}}),
                   Catch::Contains("one output would replace the other"));
    }
    CHECK(refusal({}, {{d + "/sub/a.png", "-o"}, {d + "/sub/b.png", "--raw-out"}}).empty());
    // An input yet to be made (a standard table built on first use) is an input too.
    CHECK_THAT(refusal({{d + "/sub/table.iptab", "the table"}}, {{d + "/sublink/table.iptab", "-o"}}),
               Catch::Contains("is the same file as the table"));
    REQUIRE(chdir(cwd) == 0);
}

namespace {

const std::string kBin = ISORENDER_EXE_DIR;
const char* const kSceneTable = "isoplane-r3-edge-crossings-exact48-L1-scene-sc-iso6-cell.iptab";

// A folder of inputs: a NRRD header and its data file, a second one whose data file is named as
// a frame of a sequence, a table, two images and an HDF5 export of the table.
struct Inputs {
    isoplane_test::TempDir dir;
    std::string d = dir.path();
    std::string table;  // a copy of the r = 3 standard table

    Inputs() {
        std::vector<unsigned char> samples;
        for (int i = 0; i < 8 * 8 * 8; ++i) {
            const int x = i % 8, y = i / 8 % 8, z = i / 64;
            samples.push_back((unsigned char)((x - 3.5) * (x - 3.5) + (y - 3.5) * (y - 3.5) + (z - 3.5) * (z - 3.5)));
        }
        isoplane_test::writeBytes(d + "/vol.raw", samples);
        isoplane_test::writeBytes(d + "/s2.raw", samples);
        touch(d + "/vol.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: vol.raw\n");
        touch(d + "/s.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: s2.raw\n");
        // A volume whose data file has the name tablegen --scene gives its scene table.
        isoplane_test::writeBytes(d + "/" + kSceneTable, samples);
        touch(d + "/sc.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: " +
                                  std::string(kSceneTable) + "\n");
        const Run a = isoplane_test::runChecked(kBin + "/isorender " + d + "/vol.nhdr --r 3 --tables " + d +
                                                "/tables --iso 6 -o " + d + "/a.png --raw-out " + d + "/a.rgba 2>&1");
        INFO(a.output);
        REQUIRE(a.status == 0);
        REQUIRE(isoplane_test::runChecked(kBin + "/isorender " + d + "/vol.nhdr --r 3 --tables " + d +
                                          "/tables --iso 9 -o " + d + "/b.png 2>&1").status == 0);
        table = d + "/t.iptab";
        REQUIRE(isoplane_test::runChecked("cp " + d + "/tables/*.iptab " + table).status == 0);
        REQUIRE(isoplane_test::runChecked(kBin + "/tableh5 export " + table + " " + d + "/t.h5 2>&1").status == 0);
        REQUIRE(symlink(d.c_str(), (d + "/dirlink").c_str()) == 0);
        REQUIRE(link((d + "/vol.raw").c_str(), (d + "/hard.raw").c_str()) == 0);
    }

    // Every regular file's bytes, by name (the links' through their targets).
    std::map<std::string, std::vector<unsigned char>> snapshot() const {
        std::map<std::string, std::vector<unsigned char>> files;
        for (const char* name : {"vol.raw", "s2.raw", "vol.nhdr", "s.nhdr", "a.png", "a.rgba", "b.png", "t.iptab", "t.h5",
                                 "hard.raw", "sc.nhdr", kSceneTable})
            files[name] = isoplane_test::readBytes(d + "/" + name);
        return files;
    }
};

struct Case {
    std::string command, said;
};

// The commands on the inputs in d; each case runs on inputs of its own, so that one that replaced
// an input cannot make the next one fail for another reason.
std::vector<Case> overwritingCommands(const std::string& d, const std::string& table) {
    const std::string render = kBin + "/isorender " + d + "/vol.nhdr --r 3 --tables " + d + "/tables --iso 6";
    const std::string reference = kBin + "/isoref " + d + "/vol.nhdr --iso 6";
    return {
        {render + " -o " + d + "/vol.raw", "-o " + d + "/vol.raw is the same file as INPUT's data file " + d + "/vol.raw"},
        {render + " -o " + d + "/vol.nhdr", "-o " + d + "/vol.nhdr is the same file as INPUT " + d + "/vol.nhdr"},
        {render + " --raw-out " + d + "/vol.raw", "--raw-out " + d + "/vol.raw is the same file as INPUT's data file"},
        {kBin + "/isorender " + d + "/vol.nhdr --r 3 --table " + table + " -o " + table,
         "-o " + table + " is the same file as --table " + table},
        {render + " -o " + d + "/x.out --raw-out " + d + "/x.out", "--raw-out " + d + "/x.out is the same file as -o"},
        {render + " -o " + d + "/dirlink/vol.raw", "is the same file as INPUT's data file"},
        {kBin + "/isorender " + d + "/dirlink/vol.nhdr --r 3 --tables " + d + "/tables -o " + d + "/vol.raw",
         "is the same file as INPUT's data file " + d + "/dirlink/vol.raw"},
        {render + " -o " + d + "/hard.raw", "-o " + d + "/hard.raw is the same file as INPUT's data file"},
        // A sequence: frame 2's name is the second volume's data file; frame 3's two names meet.
        {kBin + "/isorender " + d + "/s.nhdr --r 3 --tables " + d + "/tables --turntable 3 -o " + d + "/s%d.raw",
         "-o " + d + "/s2.raw is the same file as INPUT's data file"},
        {render + " --turntable 4 -o " + d + "/f%d.png --raw-out " + d + "/f%d.png",
         "--raw-out " + d + "/f0.png is the same file as -o " + d + "/f0.png"},
        {reference + " -o " + d + "/vol.raw", "-o " + d + "/vol.raw is the same file as INPUT's data file"},
        {reference + " -o " + d + "/y.png --raw-out " + d + "/y.png", "is the same file as -o " + d + "/y.png"},
        {kBin + "/tableh5 export " + table + " " + table, "OUT.h5 " + table + " is the same file as TABLE.iptab"},
        {kBin + "/tableh5 import " + d + "/t.h5 " + d + "/dirlink/t.h5", "is the same file as IN.h5 " + d + "/t.h5"},
        {kBin + "/isocompare " + d + "/a.png " + d + "/b.png --diff " + d + "/a.png", "--diff " + d + "/a.png is the same file as REFERENCE"},
        {kBin + "/isocompare " + d + "/a.png " + d + "/b.png --diff " + d + "/b.png", "is the same file as IMAGE"},
        {kBin + "/tablegen --out " + d + "/gen --r 3 --method edge-crossings --manifest " + d + "/gen/" +
             "isoplane-r3-edge-crossings-exact48-L1.iptab",
         "--manifest " + d + "/gen/isoplane-r3-edge-crossings-exact48-L1.iptab is the same file as a table of the set"},
        {kBin + "/tablegen --out " + d + " --scene " + d + "/sc.nhdr --r 3 --iso 6 --method edge-crossings",
         "the edge-crossings scene table " + d + "/" + kSceneTable + " is the same file as --scene's data file"},
#ifdef ISORENDER_MPI_EXE
        {"OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none "
         "timeout 60 " MPIEXEC_EXE " --oversubscribe -np 2 " ISORENDER_MPI_EXE " " + d + "/vol.nhdr --r 3 --tables " +
             d + "/tables -o " + d + "/vol.raw",
         "rank 0 of 2: -o " + d + "/vol.raw is the same file as INPUT's data file"},
#endif
    };
}

}  // namespace

TEST_CASE("no tool writes over its inputs or writes one output over another") {
    const size_t count = overwritingCommands("D", "T").size();
    for (size_t k = 0; k < count; ++k) {
        const Inputs in;
        const std::string d = in.d;
        const Case c = overwritingCommands(d, in.table)[k];
        INFO(c.command);
        const auto before = in.snapshot();
        const Run r = isoplane_test::runChecked(c.command + " 2>&1");
        INFO(r.output);
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Catch::Contains(c.said));
        CHECK_THAT(r.output, Catch::Contains("nothing was written"));
        CHECK(in.snapshot() == before);
        for (const char* written : {"/x.out", "/f0.png", "/y.png", "/gen/isoplane-r3-edge-crossings-exact48-L1.iptab"})
            CHECK(access((d + written).c_str(), F_OK) != 0);
    }
}

TEST_CASE("outputs beside the inputs are still written") {
    const Inputs in;
    const std::string d = in.d;
    const Run r = isoplane_test::runChecked(kBin + "/isorender " + d + "/vol.nhdr --r 3 --tables " + d +
                                            "/tables --turntable 2 -o " + d + "/g%d.png --raw-out " + d + "/g%d.rgba 2>&1");
    INFO(r.output);
    CHECK(r.status == 0);
    for (const char* name : {"/g0.png", "/g1.png", "/g0.rgba", "/g1.rgba"}) CHECK(access((d + name).c_str(), F_OK) == 0);
    CHECK(isoplane_test::runChecked(kBin + "/isocompare " + d + "/a.png " + d + "/b.png --diff " + d + "/diff.png").status == 0);
    CHECK(isoplane_test::runChecked(kBin + "/tableh5 export " + in.table + " " + d + "/u.h5").status == 0);
}
