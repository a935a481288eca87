// SPDX-License-Identifier: BSD-3-Clause
// The conventions every command-line program keeps (docs/guide/tools.md): --version and -h answer with
// exit 0, a usage error exits 2 naming the problem, numeric options are refused when negative,
// NaN or out of range, and --json output stays valid JSON for any file name.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "tests/run_checked.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

struct Tool {
    std::string name, exe;
};

#ifdef ISORENDER_MPI_EXE
// isorender-mpi under mpirun on `processes` processes, allowed to run as root (CI does) for this
// command only; each job bounded so that a hang fails instead of stalling the suite.
std::string mpiRun(int processes) {
    return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none "
           "timeout 60 " MPIEXEC_EXE " --oversubscribe -np " + std::to_string(processes) + " " ISORENDER_MPI_EXE;
}
#endif

std::vector<Tool> tools() {
    std::vector<Tool> t = {{"tablegen", TABLEGEN_EXE}, {"tableinfo", TABLEINFO_EXE}, {"tableaudit", TABLEAUDIT_EXE},
                           {"tableh5", TABLEH5_EXE},   {"volinfo", VOLINFO_EXE},     {"isocompare", ISOCOMPARE_EXE},
                           {"isoref", ISOREF_EXE},     {"isorender", ISORENDER_EXE}};
#ifdef TABLEERROR_EXE
    t.push_back({"tableerror", TABLEERROR_EXE});
#endif
#ifdef ISORENDER_MPI_EXE
    t.push_back({"isorender-mpi", mpiRun(2)});
#endif
    return t;
}

// A file name with a double quote, a backslash, a tab, a newline and a control character: each
// must be escaped in JSON. No single quote, so that the shell's '...' carries it unchanged.
const std::string kAwkward = "q\"uote\\back\tslash\nnew\x01line";

std::string quoted(const std::string& path) { return "'" + path + "'"; }

}  // namespace

TEST_CASE("every tool answers --version and -h with exit 0, and exits 2 on an unknown option") {
    for (const Tool& t : tools()) {
        INFO(t.name);
        const Run version = run(t.exe + " --version");
        CHECK(version.status == 0);
        CHECK(version.output.rfind(t.name + " (isoplane ", 0) == 0);
        for (const char* help : {" -h", " --help"}) {
            const Run h = run(t.exe + help);
            CHECK(h.status == 0);
            CHECK(h.output.rfind("usage: " + t.name, 0) == 0);
            CHECK_THAT(h.output, Catch::Contains("--quiet") && Catch::Contains("--version"));
        }
        const Run bad = run(t.exe + " --no-such-option 2>&1");
        CHECK(bad.status == 2);
        CHECK_THAT(bad.output, Catch::Contains(t.name + ": unknown option '--no-such-option' (see " + t.name + " --help)"));
    }
}

#ifdef ISORENDER_MPI_EXE
TEST_CASE("isorender-mpi answers --help and --version and says a usage error once, whatever the processes") {
    for (const char* args : {" --version", " --help", " --no-such-option 2>&1", " builtin:sphere:8 2>&1"}) {
        INFO(args);
        const Run r = run(mpiRun(3) + args);
        const std::string first = std::string(args).find("version") != std::string::npos ? "isorender-mpi (isoplane "
                                  : std::string(args).find("help") != std::string::npos  ? "usage: isorender-mpi"
                                                                                          : "isorender-mpi: ";
        CHECK(r.status == (first == "isorender-mpi: " ? 2 : 0));
        CHECK(r.output.rfind(first, 0) == 0);
        CHECK(r.output.find(first, 1) == std::string::npos);
    }
}
#endif

TEST_CASE("tablegen without arguments prints its usage and does nothing") {
    isoplane_test::TempDir dir;
    const Run r = run("cd " + dir.path() + " && " + std::string(TABLEGEN_EXE) + " 2>&1");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("usage: tablegen") && Catch::Contains("--all"));
    CHECK(run("ls -A " + dir.path()).output.empty());
}

TEST_CASE("numeric options are refused when negative, NaN or out of range, naming the option") {
    isoplane_test::TempDir dir;
    const std::string table = dir.file("t.iptab");
    REQUIRE(run(std::string(TABLEGEN_EXE) + " --r 3 --method edge-crossings --out " + dir.path()).status == 0);
    REQUIRE(run("mv " + dir.file("isoplane-r3-edge-crossings-exact48-L1.iptab") + " " + table).status == 0);
    const std::string audit = std::string(TABLEAUDIT_EXE) + " " + table, gen = std::string(TABLEGEN_EXE) + " --out " + dir.path();
    const std::string ref = std::string(ISOREF_EXE) + " builtin:sphere:8 -o " + dir.file("x.png");
    const std::string render = std::string(ISORENDER_EXE) + " builtin:sphere:8 -o " + dir.file("x.png");
    const std::string png = std::string(ISOPLANE_SOURCE_DIR) + "/docs/images/accuracy_bonsai40.png";
    const std::string small = std::string(ISOPLANE_SOURCE_DIR) + "/tests/hostile/files/small.nrrd";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {audit + " --samples -5", "option --samples: -5 is negative"},
        {audit + " --samples nan", "option --samples: 'nan' is not a finite number"},
        {audit + " --samples 1e30", "option --samples: 1e30 is outside 1..1000000000000"},
        {audit + " --sample 2.5", "option --sample: 2.5 is not a whole number"},
        {audit + " --threads 0", "option --threads: 0 is outside 1..1024"},
        {gen + " --threads -2", "option --threads: -2 is negative"},
        {gen + " --zstd-level nan", "option --zstd-level: 'nan' is not a finite number"},
        {gen + " --zstd-level 20", "option --zstd-level: 20 is outside 1..19"},
        {gen + " --level -0.5", "option --level: -0.5 is negative"},
        {gen + " --r 11", "outside 2..10"},
        {gen + " --scene builtin:sphere:8 --r 3 --clamp-step -1", "option --clamp-step: -1 is negative"},
        {std::string(TABLEH5_EXE) + " import a.h5 b.iptab --zstd-level -1", "option --zstd-level: -1 is negative"},
        {std::string(VOLINFO_EXE) + " " + small + " --raw-header-bytes -4", "option --raw-header-bytes: -4 is negative"},
        {std::string(VOLINFO_EXE) + " x.raw --raw-type uint8 --raw-dims 2,nan,2", "option --raw-dims: 'nan' is not a finite"},
        {std::string(ISOCOMPARE_EXE) + " " + png + " " + png + " --diff-gain -1", "option --diff-gain: -1 is negative"},
        {std::string(ISOCOMPARE_EXE) + " " + png + " " + png + " --diff-gain 0", "option --diff-gain: 0 is not above 0"},
        {ref + " --iso 100 --rays 65", "option --rays: 65 is outside 1..64"},
        {ref + " --iso nan", "option --iso: 'nan' is not a finite number"},
        {ref + " --iso 100 --rays -1", "option --rays: -1 is negative"},
        {render + " --r 11", "option --r: r = 11 is outside 2..10"},
        {render + " --level -1", "option --level: -1 is negative"},
        {render + " --refine nan", "option --refine: 'nan' is not a finite number"},
        {render + " --clamp-step 0", "option --clamp-step: 0 is not above 0"},
        {render + " --threads 0", "option --threads"},
        {render + " --raw-header-bytes -3", "option --raw-header-bytes: -3 is negative"},
#ifdef ISORENDER_MPI_EXE
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --r 11", "option --r: r = 11 is outside 2..10"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --level -1", "option --level: -1 is negative"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --iso nan", "option --iso: 'nan' is not a finite number"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --clamp-step 0", "option --clamp-step: 0 is not above 0"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --timeout -5", "option --timeout: -5 is negative"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --threads 0", "option --threads"},
        {mpiRun(2) + " builtin:sphere:8 -o " + dir.file("x.png") + " --raw-header-bytes -3",
         "option --raw-header-bytes: -3 is negative"},
#endif
#ifdef TABLEERROR_EXE
        {std::string(TABLEERROR_EXE) + " " + table + " --samples -1", "option --samples: -1 is negative"},
        {std::string(TABLEERROR_EXE) + " " + table + " --subdivision 0", "option --subdivision: 0 is outside 1..1024"},
        {std::string(TABLEERROR_EXE) + " " + table + " --threads nan", "option --threads: 'nan' is not a finite number"},
#endif
    };
    for (const auto& c : cases) {
        INFO(c.first);
        const Run r = run(c.first + " 2>&1");
        CHECK(r.status == 2);
        CHECK_THAT(r.output, Catch::Contains(c.second));
    }
}

TEST_CASE("--json output is valid JSON for a file name with quotes, backslashes and control characters") {
    isoplane_test::TempDir dir;
    const std::string table = dir.file(kAwkward + ".iptab");
    REQUIRE(run(std::string(TABLEGEN_EXE) + " --r 3 --method edge-crossings --out " + dir.path()).status == 0);
    REQUIRE(run("mv " + dir.file("isoplane-r3-edge-crossings-exact48-L1.iptab") + " " + quoted(table)).status == 0);
    const std::string volume = dir.file(kAwkward + ".nrrd");
    REQUIRE(run("cp " + std::string(ISOPLANE_SOURCE_DIR) + "/tests/hostile/files/small.nrrd " + quoted(volume)).status == 0);
    struct Case {
        std::string command, key, expected;
    };
    std::vector<Case> cases = {
        {std::string(TABLEINFO_EXE) + " " + quoted(table) + " --json", "file", table},
        {std::string(TABLEAUDIT_EXE) + " " + quoted(table) + " --json --samples 1000", "file", table},
        {std::string(VOLINFO_EXE) + " " + quoted(volume), "source", volume},
        {std::string(TABLEGEN_EXE) + " --scene " + quoted(volume) + " --iso 100 --r 3 --method edge-crossings --out " +
             dir.path(),
         "scene", volume},
        {std::string(ISORENDER_EXE) + " " + quoted(volume) + " --r 3 --tables " + dir.path() + " --stats -o " +
             quoted(dir.file(kAwkward + ".png")),
         "input", volume},
#ifdef TABLEERROR_EXE
        {std::string(TABLEERROR_EXE) + " " + quoted(table) + " --json --threads 2", "file", table},
#endif
#ifdef ISORENDER_MPI_EXE
        {mpiRun(2) + " " + quoted(volume) + " --r 3 --tables " + dir.path() + " --stats -o " +
             quoted(dir.file(kAwkward + "-mpi.png")),
         "input", volume},
#endif
    };
    for (const Case& c : cases) {
        INFO(c.command);
        const Run r = run(c.command);
        REQUIRE(r.status == 0);
        nlohmann::json parsed;
        REQUIRE_NOTHROW(parsed = nlohmann::json::parse(r.output));
        CHECK(parsed.at(c.key).get<std::string>() == c.expected);
    }
}
