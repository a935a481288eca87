// SPDX-License-Identifier: BSD-3-Clause
/* The isoplane version. CMake refuses to configure when these numbers differ from the project
 * VERSION in the top-level CMakeLists.txt, so the header and the build cannot drift apart.
 * isoplane::version() and isoplane_version() return the version of the library actually linked,
 * which may differ from these macros when a program runs against another shared library. */
#ifndef ISOPLANE_VERSION_H
#define ISOPLANE_VERSION_H

#define ISOPLANE_VERSION_MAJOR 0
#define ISOPLANE_VERSION_MINOR 3
#define ISOPLANE_VERSION_PATCH 0
#define ISOPLANE_VERSION_STRING "0.3.0"

#endif
