// SPDX-License-Identifier: BSD-3-Clause
// PNG image data (the concatenated IDAT payload, PNG specification section 10) for 8- or 16-bit
// samples: every row Sub-filtered (section 9.2), then deflated (RFC 1951) into a zlib stream
// (RFC 1950). The encoder looks for one kind of redundancy only, the kind a rendered frame has:
// runs, i.e. a filtered byte equal to the one before it (flat background, a flat colour) or a
// filtered pixel equal to the one before it (a constant gradient). It codes them as matches at
// distance 1 or at the pixel size, with one dynamic Huffman code per block of about 256 KiB. A
// block that would come out larger than its bytes is stored instead. There is no hash table and
// no search, which is what makes it several times faster than zlib at level 1 on rendered frames;
// the files are within a few percent of zlib level 1's on smooth surfaces, larger on textured ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoplane {

// The zlib stream for `height` rows of `row_bytes` bytes each (samples, row 0 first), with pixels
// of `pixel_bytes` bytes (the Sub filter's distance). Any sizes; 0 rows give the empty stream.
std::vector<uint8_t> deflatePngRows(const uint8_t* samples, size_t row_bytes, size_t height, size_t pixel_bytes);

}  // namespace isoplane
