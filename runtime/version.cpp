// SPDX-License-Identifier: BSD-3-Clause
// The version of the linked library, for a program that wants to check it at run time against
// the ISOPLANE_VERSION_* macros it was compiled with.
#include "runtime/isoplane.h"
#include "runtime/isoplane_c.h"

namespace isoplane {

const char* version() { return ISOPLANE_VERSION_STRING; }

}  // namespace isoplane

extern "C" const char* isoplane_version(void) { return ISOPLANE_VERSION_STRING; }
