// SPDX-License-Identifier: BSD-3-Clause
// The decomposition of a volume into z slabs for a distributed render (docs/design/compositing.md):
// which cells each of N parts renders, which sample planes it reads for them, and the order in
// which the parts' changes are composited.
//
// Why z slabs of whole min-max blocks. A part renders its cells with the whole volume's camera
// and records its pixel changes (render/partial_image.h); those combine exactly only when each
// part's cells are one run of the traversal's visibility order, which a slab of whole blocks is
// for an orthographic view: the traversal visits blocks in an order monotone in z (by the sign of
// the view direction's z), so every cell of a slab in front precedes every cell of a slab behind.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "render/camera/camera.h"

namespace isoplane {

// The z slab of cells [lo, hi) of part `rank` of `parts`: whole min-max blocks (kBlockCells), as
// equal in number as they can be; empty (lo == hi) for the parts beyond the volume's blocks
// along z. cells_z: the volume's cells along z (0 for a volume with a side under 2 samples).
std::array<size_t, 2> slabCells(size_t cells_z, int rank, int parts);

// The sample planes [first, last) the cells [lo, hi) read out of `planes`: their corners lo..hi,
// and with central-difference normals one more plane on each side where the volume has one (the
// difference at a corner reaches its neighbours on both sides). A slab without cells reads one
// plane, for the volume's header.
std::array<size_t, 2> slabSamples(std::array<size_t, 2> cells, size_t planes, bool central);

// The parts front to back along the camera's view direction: part k holds slabCells(.., k, ..),
// so the order is 0..parts-1 when the view looks towards increasing z (d[2] >= 0) and the reverse
// otherwise.
std::vector<int> slabVisibilityOrder(const Camera& camera, int parts);

}  // namespace isoplane
