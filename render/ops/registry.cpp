// SPDX-License-Identifier: BSD-3-Clause
// The registry of compositing operators (render/ops/operator.h): one row per operator type.
#include "render/ops/operator.h"

#include <string>

#include "render/ops/operators.h"

namespace isoplane {

// renderer.h's names of the modes, from the operator list.
const char* compositeModeName(CompositeMode m) {
#define ISOPLANE_OPERATOR_NAME(Op) \
    if (m == Op::kMode) return Op::kName;
    ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_OPERATOR_NAME)
#undef ISOPLANE_OPERATOR_NAME
    return "unknown";
}
bool parseCompositeMode(const std::string& name, CompositeMode* out) {
#define ISOPLANE_PARSE_OPERATOR(Op) \
    if (name == Op::kName) return *out = Op::kMode, true;
    ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_PARSE_OPERATOR)
#undef ISOPLANE_PARSE_OPERATOR
    return false;
}

const std::vector<CompositeOperator>& compositeOperators() {
#define ISOPLANE_OPERATOR_ROW(Op) operatorRow<Op>(),
    static const std::vector<CompositeOperator> rows = {ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_OPERATOR_ROW)};
#undef ISOPLANE_OPERATOR_ROW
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
