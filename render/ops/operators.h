// SPDX-License-Identifier: BSD-3-Clause
// The list of compositing operators, one row per operator type, in CompositeMode order. The
// registry (render/ops/registry.cpp), the names on command lines (compositeModeName,
// parseCompositeMode), the option parser's --composite values and the CPU band kernel's
// instantiations are generated from it, so that a new operator is its header, one row here and
// one CompositeMode value.
#pragma once

#include <string>

#include "render/ops/add.h"
#include "render/ops/coverage.h"
#include "render/ops/over.h"

// X(Op) for each operator type Op, in CompositeMode order.
#define ISOPLANE_COMPOSITE_OPERATORS(X) \
    X(AddOperator)                      \
    X(CoverageOperator)                 \
    X(OverOperator)

namespace isoplane {

// The operator type Op as a value, for a generic lambda to take as its argument.
template <class Op>
struct OperatorTag {
    using type = Op;
};

// The number of operators in the list.
constexpr int kCompositeOperatorCount = 0
#define ISOPLANE_COUNT_OPERATOR(Op) +1
    ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_COUNT_OPERATOR)
#undef ISOPLANE_COUNT_OPERATOR
    ;

// f(OperatorTag<Op>{}) for the operator type Op of mode; Error for a mode without one. Chosen
// once per band or per list of cells, never per fragment: f is instantiated for every operator.
template <class F>
decltype(auto) visitOperator(CompositeMode mode, F&& f) {
#define ISOPLANE_VISIT_OPERATOR(Op) \
    if (mode == Op::kMode) return f(OperatorTag<Op>{});
    ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_VISIT_OPERATOR)
#undef ISOPLANE_VISIT_OPERATOR
    throw Error("no compositing operator for mode " + std::to_string(int(mode)));
}

// Whether mode's fragments are the cell's polygon (Op::kDrawsPolygons): the traversal then keeps
// each cell's real samples for the polygon's plane offset.
constexpr bool drawsPolygons(CompositeMode mode) {
#define ISOPLANE_DRAWS_POLYGONS(Op) \
    if (mode == Op::kMode) return Op::kDrawsPolygons;
    ISOPLANE_COMPOSITE_OPERATORS(ISOPLANE_DRAWS_POLYGONS)
#undef ISOPLANE_DRAWS_POLYGONS
    return false;
}

}  // namespace isoplane
