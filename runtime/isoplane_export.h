// SPDX-License-Identifier: BSD-3-Clause
/* ISOPLANE_API marks the runtime's public interface. The runtime library is compiled with hidden
 * visibility, so that a shared libisoplane exports its public API and nothing of its internals
 * (indexing, symmetry, the file reader), whose names may change between any two versions.
 * Plain C so that isoplane_c.h can use it. */
#ifndef ISOPLANE_EXPORT_H
#define ISOPLANE_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define ISOPLANE_API __attribute__((visibility("default")))
#else
#define ISOPLANE_API
#endif

#endif
