// SPDX-License-Identifier: BSD-3-Clause
// Skipping checks whose input file is absent, and only then. A test that needs a file outside
// the tree (../shared/data) calls skipUnlessPresent(path) first: true when the file exists;
// otherwise the skip is recorded and shown (a WARN naming the file) and the caller returns.
// A file that exists but fails to load is never a skip: it is the test's failure.
//
// test_main.cpp counts what happened: a test case that made no assertion and recorded a skip is
// skipped; one that made no assertion without a skip fails the program (it checked nothing); a
// program whose every test case was skipped exits 77, which ctest reports as "Not Run (Skipped)"
// rather than passed (isoplane_add_test sets SKIP_RETURN_CODE 77). Each program prints how many
// test cases it skipped and why.
#pragma once

#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <string>

namespace isoplane_test {

// The files recorded as absent by the running test case (reset by test_main.cpp per case).
inline int& skippedFiles() {
    static int count = 0;
    return count;
}

inline bool skipUnlessPresent(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return true;
    ++skippedFiles();
    WARN("skipped: " << path << " is absent");
    return false;
}

}  // namespace isoplane_test
