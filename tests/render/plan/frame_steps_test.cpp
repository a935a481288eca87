// SPDX-License-Identifier: BSD-3-Clause
// The shared steps of one render (render/plan/frame_steps.h), seen through the statistics they
// fill (the traversal's per-thread busy times), and a sequence's frames drawn the same on any
// number of threads, the crack closing shared out to the bands included.
#include <catch2/catch.hpp>

#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

TEST_CASE("the traversal's busy times are its threads' own CPU time in the bands", "[plan][frame_steps]") {
    const Volume volume = makeSphereVolume(96);
    for (int threads : {1, 2}) {
        RenderOptions opt;
        opt.iso = 127.5;
        opt.threads = threads;
        Renderer renderer(volume);
        RenderStats st;
        renderer.render(testTable(), opt, &st);
        INFO("threads " << threads);
        CHECK(st.traverse_busy_min_s > 0);
        CHECK(st.traverse_busy_min_s <= st.traverse_busy_max_s);
        // Each thread's time is part of the process's over the traversal (a little slack for
        // the clocks' granularity).
        CHECK(st.traverse_busy_max_s + st.traverse_busy_min_s * (threads - 1) <= st.traverse_cpu_s + 1e-3);
        if (threads == 1) CHECK(st.traverse_busy_min_s == st.traverse_busy_max_s);
    }
}

TEST_CASE("a sequence's frames on 2 and 3 threads are the images of one thread", "[plan][frame_steps]") {
    const Volume volume = makeSphereVolume(80);
    for (bool paper : {false, true}) {
        Renderer one(volume), two(volume), three(volume);
        for (int frame = 0; frame < 8; ++frame) {
            RenderOptions opt;
            opt.iso = 100 + 5 * frame;
            opt.view.azimuth_deg = 10.0 * frame;
            opt.view.elevation_deg = 15;
            if (paper) opt.composite = CompositeMode::Add, opt.normals = NormalSource::Table;
            opt.threads = 1;
            const Image a = one.render(testTable(), opt);
            opt.threads = 2;
            RenderStats st;
            const Image b = two.render(testTable(), opt, &st);
            opt.threads = 3;
            const Image c = three.render(testTable(), opt);
            INFO("frame " << frame << (paper ? " paper" : " default"));
            CHECK(st.bands == 4);
            CHECK(a.rgba == b.rgba);
            CHECK(a.rgba == c.rgba);
        }
    }
}
