// SPDX-License-Identifier: BSD-3-Clause
// The one Catch2 main of every test executable. Debug builds trap floating-point invalid
// operations and division by zero, so a NaN born anywhere under test stops the test where it is
// born (libigl's practice). Skips are counted as tests/skip.h describes.
#define CATCH_CONFIG_RUNNER
#define CATCH_CONFIG_EXTERNAL_INTERFACES
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "tests/skip.h"

#if !defined(NDEBUG) && defined(__GLIBC__)
#include <fenv.h>
#endif

namespace {

struct CaseCounts {
    int ran = 0, skipped = 0;
    std::vector<std::string> empty;  // test cases that checked nothing and skipped nothing
};

CaseCounts& counts() {
    static CaseCounts c;
    return c;
}

// Sorts every finished test case into ran, skipped or empty.
struct SkipCounter : Catch::TestEventListenerBase {
    using TestEventListenerBase::TestEventListenerBase;
    void testCaseStarting(const Catch::TestCaseInfo&) override { isoplane_test::skippedFiles() = 0; }
    void testCaseEnded(const Catch::TestCaseStats& stats) override {
        if (stats.totals.assertions.total() > 0) ++counts().ran;
        else if (isoplane_test::skippedFiles() > 0) ++counts().skipped;
        else counts().empty.push_back(stats.testInfo.name);
    }
};

}  // namespace

CATCH_REGISTER_LISTENER(SkipCounter)

int main(int argc, char* argv[]) {
#if !defined(NDEBUG) && defined(__GLIBC__)
    feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
    Catch::Session session;
    if (int rc = session.applyCommandLine(argc, argv)) return rc;
    const int failures = session.run();
    const CaseCounts& c = counts();
    if (session.configData().listTests || session.configData().listTestNamesOnly || session.configData().listTags)
        return failures;
    if (c.skipped > 0)
        std::printf("%d test case%s skipped for absent files (named in the warnings above)\n", c.skipped,
                    c.skipped == 1 ? "" : "s");
    for (const std::string& name : c.empty)
        std::printf("FAILED: test case '%s' made no assertion and skipped nothing\n", name.c_str());
    if (failures != 0 || !c.empty.empty()) return failures != 0 ? failures : 1;
    return c.ran == 0 && c.skipped > 0 ? 77 : 0;
}
