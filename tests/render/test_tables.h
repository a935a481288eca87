// SPDX-License-Identifier: BSD-3-Clause
// Tables for the renderer's scene tests, generated in-process (tablegen library) into the test's
// working folder on first use, so the tests need no pre-built table set.
#pragma once

#include <string>

#include "runtime/isoplane.h"

namespace isoplane {

// The standard r-range table of a method at the midpoint level, exact48 scheme.
const Table& testTable(int r = 8, Method method = Method::EdgeCrossings);


}  // namespace isoplane
