// SPDX-License-Identifier: BSD-3-Clause
// Refinement's sub-cell order and offsets with unequal spacings and with views along the axes,
// where a component of the view direction is zero: tests/render/refine_order_check.h.
#include <catch2/catch.hpp>

#include "tests/render/refine_order_check.h"

using isoplane::refine_order_check::checkOrder;

TEST_CASE("refined sub-cells: spacing 1 x 1.5 x 2 and views along the axes", "[refine]") {
    checkOrder(40, {1, 1.5, 2});
    checkOrder(40, {1, 1.5, 2}, true);
}
