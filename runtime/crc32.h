// SPDX-License-Identifier: BSD-3-Clause
// CRC-32 (the IEEE 802.3 polynomial, reflected, as zlib and PNG compute it), slicing-by-8.
// The table file's section checksums (runtime/SPEC.md); tests cross-check it with zlib.
#pragma once

#include <cstddef>
#include <cstdint>

namespace isoplane {

uint32_t crc32(const void* data, size_t size, uint32_t previous = 0);

}  // namespace isoplane
