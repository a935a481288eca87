// SPDX-License-Identifier: BSD-3-Clause
// The kept surface cells serve every frame of their isovalue, whatever else the frame changes (the
// camera, a cut-away): the check that one renderer's cells, built by one frame, draw two other
// kinds of frame in turn exactly as a renderer scanning the volume draws them.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

namespace isoplane {

// One renderer keeping surface cells draws first, then second, then first again: the first frame
// builds the cells, the other two reuse them, and each of the two later images is the image a
// fresh renderer scanning the volume draws for its options.
inline void checkKeptCellsServeBoth(const Volume& vol, RenderOptions first, RenderOptions second) {
    Renderer kept(vol);
    first.keep_surface_cells = second.keep_surface_cells = true;
    RenderStats a, b, c;
    kept.render(testTable(), first, &a);
    const Image second_image = kept.render(testTable(), second, &b);
    const Image first_again = kept.render(testTable(), first, &c);
    CHECK(std::string(a.surface_cells_kept) == "built");
    CHECK(std::string(b.surface_cells_kept) == "reused");
    CHECK(std::string(c.surface_cells_kept) == "reused");
    first.keep_surface_cells = second.keep_surface_cells = false;
    CHECK(sameImage(second_image, Renderer(vol).render(testTable(), second)));
    CHECK(sameImage(first_again, Renderer(vol).render(testTable(), first)));
}

}  // namespace isoplane
