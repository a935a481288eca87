// SPDX-License-Identifier: BSD-3-Clause
// Which cells of a block a cut-away keeps, and which of them its boundary crosses: the one rule
// both cell sources apply (the volume scan, render/cpu/volume_scan.h, and the kept cells,
// render/cpu/kept_cells.h), so that they gather the same cells with the same marks.
//
// Why per block, then per row, then per cell. A block the frame draws lies inside the region or
// across its boundary (the frame plan drops the blocks beyond it); only a crossed block looks at
// its cells. A half-space along an index axis (every crop face) decides a cell by one coordinate,
// so the block's cell layers are classified once (blockCellSides): a row beyond it is dropped
// before its cells are placed, and a cell's side is a bit test. Only oblique planes are tested
// cell by cell. The verdicts are cellRangeSide's for the one cell, bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/cutaway.h"

namespace isoplane {

// One cell row of a block: kept, its cells not beyond an axis-aligned half-space (bit i: the
// block's cell i along x); cut, those of them an axis-aligned half-space crosses.
struct CutRow {
    uint32_t kept = ~0u, cut = 0;
};

// The verdicts of one block's cells against the kept region of a frame.
class CutRows {
public:
    // The block of cells [first, first + count) (global indices, count <= 32 per axis) against
    // region (nullptr: no cut-away, every cell kept, none cut).
    void plan(const KeptRegion* region, const size_t first[3], const int count[3]) {
        crossed_ = false;
        sides_.oblique = false;  // cell() asks it alone
        if (!region) return;
        const BoxSide block = cellRangeSide(*region, first, count);
        if (block == BoxSide::Inside) return;
        region_ = region;
        for (int a = 0; a < 3; ++a) first_[a] = first[a];
        crossed_ = true;
        if (block == BoxSide::Cut) {
            sides_ = blockCellSides(*region, first, count);
        } else {
            sides_ = BlockCellSides{};
            sides_.outside[1] = ~0u;  // every row beyond
        }
    }

    // Whether the block's cells may differ from Inside: only then need a source ask per row and
    // cell (the other blocks gather as without a cut).
    bool crossed() const { return crossed_; }

    // Row (ly, lz) of the block into row; false when the whole row lies beyond the region.
    bool row(int ly, int lz, CutRow& row) const {
        if (!crossed_) {
            row.kept = ~0u, row.cut = 0;
            return true;
        }
        if ((sides_.outside[1] >> ly | sides_.outside[2] >> lz) & 1) return false;
        row.kept = ~sides_.outside[0];
        row.cut = (sides_.cut[1] >> ly | sides_.cut[2] >> lz) & 1 ? ~0u : sides_.cut[0];
        return true;
    }

    // The side of cell (i, ly, lz) of the block, a cell of row (ly, lz)'s row.kept: Inside (drawn
    // as without a cut), Cut (drawn with its cut mask) or Outside (beyond an oblique half-space,
    // not drawn).
    BoxSide cell(const CutRow& row, int i, int ly, int lz) const {
        BoxSide side = row.cut >> i & 1 ? BoxSide::Cut : BoxSide::Inside;
        if (sides_.oblique) {
            const size_t cell[3] = {first_[0] + size_t(i), first_[1] + size_t(ly), first_[2] + size_t(lz)};
            const BoxSide oblique = obliqueCellSide(*region_, cell);
            if (oblique == BoxSide::Outside) return BoxSide::Outside;
            if (oblique == BoxSide::Cut) side = BoxSide::Cut;
        }
        return side;
    }

private:
    const KeptRegion* region_ = nullptr;
    size_t first_[3] = {0, 0, 0};
    BlockCellSides sides_;
    bool crossed_ = false;
};

}  // namespace isoplane
