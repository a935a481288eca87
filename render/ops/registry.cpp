// SPDX-License-Identifier: BSD-3-Clause
// The registry of compositing operators (render/ops/operator.h): one row per operator type.
#include "render/ops/operator.h"

#include <string>

#include "render/ops/add.h"
#include "render/ops/coverage.h"

namespace isoplane {

const std::vector<CompositeOperator>& compositeOperators() {
    static const std::vector<CompositeOperator> rows = {
        operatorRow<AddOperator>(),
        operatorRow<CoverageOperator>(),
    };
    return rows;
}

const CompositeOperator& compositeOperator(CompositeMode mode) {
    for (const CompositeOperator& row : compositeOperators())
        if (row.mode == mode) return row;
    throw Error("no compositing operator for mode " + std::to_string(int(mode)));
}

void replayEvents(CompositeMode mode, const PixelEvent* events, size_t count, size_t first_pixel, size_t pixels,
                  float* rgba, uint16_t* masks) {
    replayEvents(compositeOperator(mode), events, count, first_pixel, pixels, rgba, masks);
}

}  // namespace isoplane
