// SPDX-License-Identifier: BSD-3-Clause
// runCommand for the Catch tests that run programs: a program that did not exit normally (killed
// by a signal, or not started) fails the test at once, whatever its output.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "tests/test_util.h"

namespace isoplane_test {

inline CommandResult runChecked(const std::string& command) {
    CommandResult r = runCommand(command);
    REQUIRE(r.status != -1);
    return r;
}

}  // namespace isoplane_test
