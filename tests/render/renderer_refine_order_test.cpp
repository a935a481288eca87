// SPDX-License-Identifier: BSD-3-Clause
// Refinement's sub-cells come in front-to-back order at their offsets (render/traversal.cpp,
// paper section 7), for unit spacing and oblique views: tests/render/refine_order_check.h.
#include <catch2/catch.hpp>

#include "tests/render/refine_order_check.h"

using isoplane::refine_order_check::checkOrder;

TEST_CASE("refined sub-cells are drawn front to back at their offsets, seen from above", "[refine]") { checkOrder(35); }

TEST_CASE("refined sub-cells are drawn front to back at their offsets, seen from below", "[refine]") { checkOrder(-50); }
