// SPDX-License-Identifier: BSD-3-Clause
// A Renderer kept between images (render/renderer.h: min-max blocks, the intensity table's pages,
// the real normals' shading, kept surface cells) draws every image bit for bit as a fresh
// Renderer does with the same options, whatever images came before: each image here is compared
// with a fresh renderer's, first for two sequences that once differed, then for random sequences
// of options that mix what the kept state depends on.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

Lighting lightFrom(std::array<double, 3> to_light) {
    Lighting lighting;
    lighting.lights.assign(1, DirectionalLight{});
    lighting.lights[0].to_light = to_light;
    return lighting;
}

struct Step {
    int r = 8;
    RenderOptions opt;
};

RenderOptions baseOptions(double iso, double azimuth, double elevation) {
    RenderOptions opt;
    opt.iso = iso;
    opt.view.azimuth_deg = azimuth;
    opt.view.elevation_deg = elevation;
    opt.threads = 2;
    return opt;
}

// Renders the steps with one renderer and each with a fresh one; returns the steps whose images
// differ, and counts the reused intensity tables and kept surface cells.
struct SequenceResult {
    std::vector<size_t> differing;
    int intensity_reused = 0, cells_reused = 0;
};

SequenceResult runSequence(const Volume& volume, const std::vector<Step>& steps) {
    SequenceResult result;
    Renderer reused(volume);
    for (size_t k = 0; k < steps.size(); ++k) {
        RenderStats st;
        const Image a = reused.render(testTable(steps[k].r), steps[k].opt, &st);
        Renderer fresh(volume);
        const Image b = fresh.render(testTable(steps[k].r), steps[k].opt);
        if (!sameImage(a, b)) result.differing.push_back(k);
        result.intensity_reused += st.intensity_reused;
        result.cells_reused += std::string(st.surface_cells_kept) == "reused";
    }
    return result;
}

std::string describe(const std::vector<Step>& steps, const std::vector<size_t>& which) {
    std::string s;
    for (size_t k : which) {
        const Step& st = steps[k];
        const RenderOptions& o = st.opt;
        s += "step " + std::to_string(k) + ": r " + std::to_string(st.r) + " iso " + std::to_string(o.iso) + " view " +
             std::to_string(o.view.azimuth_deg) + "," + std::to_string(o.view.elevation_deg) + " scale " +
             std::to_string(o.view.scale) + " lights " + std::to_string(o.lighting.lights.size()) +
             (o.lighting.lights[0].headlight ? " headlight" : " directional") + " " + compositeModeName(o.composite) +
             " " + normalSourceName(o.normals) + " " + quantModeName(o.quant) + (o.keep_surface_cells ? " kept" : "") +
             "\n";
    }
    return s;
}

// A random sequence whose options come from small sets, so that consecutive images often share
// what a kept state is keyed by (and the fast paths run) while differing in something else.
std::vector<Step> randomSteps(uint32_t seed, size_t count, const std::vector<double>& isos) {
    std::mt19937 rng(seed);
    auto pick = [&](size_t n) { return size_t(std::uniform_int_distribution<size_t>(0, n - 1)(rng)); };
    const std::vector<std::array<double, 2>> views{{40, 20}, {300, -30}, {41, 20}, {130, 60}};
    const std::vector<double> scales{1.0, 0.5, 0.75};
    const std::vector<Lighting> lightings{Lighting(), lightFrom({1, 0, 0}), lightFrom({0, 0.6, 0.8})};
    std::vector<Step> steps;
    Step s;
    s.opt = baseOptions(isos[0], 40, 20);
    for (size_t k = 0; k < count; ++k) {
        // Change one to three options at a time, as a viewer does.
        for (size_t changes = 1 + pick(3); changes > 0; --changes) {
            switch (pick(8)) {
                case 0: s.r = 4 + int(pick(5)); break;
                case 1: s.opt.iso = isos[pick(isos.size())]; break;
                case 2: {
                    const auto& v = views[pick(views.size())];
                    s.opt.view.azimuth_deg = v[0], s.opt.view.elevation_deg = v[1];
                    break;
                }
                case 3: s.opt.view.scale = scales[pick(scales.size())]; break;
                case 4: s.opt.lighting = lightings[pick(lightings.size())]; break;
                case 5:
                    s.opt.normals = pick(3) == 0 ? NormalSource::Table : pick(2) ? NormalSource::Central : NormalSource::Gradient;
                    s.opt.composite = pick(3) == 0 ? CompositeMode::Add : CompositeMode::Coverage;
                    break;
                case 6: s.opt.quant = pick(2) ? QuantMode::Cell : pick(2) ? QuantMode::Clamp : QuantMode::Scale; break;
                default: s.opt.keep_surface_cells = !s.opt.keep_surface_cells; break;
            }
        }
        steps.push_back(s);
    }
    return steps;
}

const std::string kEngine = std::string(ISOPLANE_SHARED_DATA) + "/engine/engine.nhdr";

}  // namespace

TEST_CASE("reused renderer: new table r and lights, then the default lights again") {
    if (!isoplane_test::skipUnlessPresent(kEngine)) return;
    const Volume engine = loadVolume(kEngine);
    std::vector<Step> steps(3);
    steps[0].r = 6;
    steps[0].opt = baseOptions(80, 40, 20);
    steps[1].opt = baseOptions(190, 40, 20);
    steps[1].opt.lighting = lightFrom({1, 0, 0});
    steps[2].opt = baseOptions(80, 40, 20);
    const SequenceResult result = runSequence(engine, steps);
    INFO(describe(steps, result.differing));
    CHECK(result.differing.empty());
}

TEST_CASE("reused renderer: kept surface cells and intensity entries across a new scale") {
    if (!isoplane_test::skipUnlessPresent(kEngine)) return;
    const Volume engine = loadVolume(kEngine);
    std::vector<Step> steps(3);
    for (size_t k = 0; k < steps.size(); ++k) {
        steps[k].r = 4;
        steps[k].opt = baseOptions(80, 300, -30);
        steps[k].opt.lighting = lightFrom({1, 0, 0});
        steps[k].opt.keep_surface_cells = true;
    }
    steps[1].opt.view.scale = 0.5;
    const SequenceResult result = runSequence(engine, steps);
    INFO(describe(steps, result.differing));
    CHECK(result.differing.empty());
    CHECK(result.cells_reused == 2);  // the cells do not depend on the scale
}

TEST_CASE("reused renderer: a plain turntable keeps its intensity entries and surface cells") {
    const Volume volume = makeMarschnerLobbVolume(40);
    std::vector<Step> steps;
    for (double azimuth : {30.0, 30.0, 31.0, 31.0}) {
        Step s;
        s.opt = baseOptions(0.5, azimuth, 20);
        s.opt.keep_surface_cells = true;
        steps.push_back(s);
    }
    const SequenceResult result = runSequence(volume, steps);
    CHECK(result.differing.empty());
    CHECK(result.intensity_reused == 2);
    CHECK(result.cells_reused == 3);
}

TEST_CASE("reused renderer: random option sequences match fresh renders") {
    const Volume ml = makeMarschnerLobbVolume(40);
    for (uint32_t seed : {1u, 2u}) {
        const std::vector<Step> steps = randomSteps(seed, 32, {0.3, 0.5, 0.7});
        const SequenceResult result = runSequence(ml, steps);
        INFO("Marschner-Lobb, seed " << seed << "\n" << describe(steps, result.differing));
        CHECK(result.differing.empty());
        CHECK(result.intensity_reused + result.cells_reused > 0);  // the fast paths ran
    }
    if (!isoplane_test::skipUnlessPresent(kEngine)) return;
    const Volume engine = loadVolume(kEngine);
    const std::vector<Step> steps = randomSteps(3, 32, {80, 190, 120});
    const SequenceResult result = runSequence(engine, steps);
    INFO("engine\n" << describe(steps, result.differing));
    CHECK(result.differing.empty());
    CHECK(result.intensity_reused + result.cells_reused > 0);
}

namespace {

// A noisy 16-bit volume (a ball plus hash noise), whose cells quantized one by one meet new tuples
// at every isovalue, as a CT's do.
Volume noisyInt16Ball(size_t n) {
    auto samples = std::make_shared<std::vector<int16_t>>(n * n * n);
    const double c = 0.5 * double(n - 1);
    for (size_t z = 0; z < n; ++z)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < n; ++x) {
                const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                const uint32_t h = uint32_t((x * 73856093u) ^ (y * 19349663u) ^ (z * 83492791u)) % 97u;
                (*samples)[x + n * (y + n * z)] = int16_t(1000.0 - 40.0 * r + double(h));
            }
    Volume v;
    v.dims = {n, n, n};
    v.type = ScalarType::Int16;
    v.data = samples->data();
    v.owner = samples;
    v.source = "noisy int16 ball";
    return v;
}

}  // namespace

TEST_CASE("reused renderer: an isovalue sweep of a noisy 16-bit volume matches fresh renders") {
    const Volume ball = noisyInt16Ball(40);
    for (const bool paper : {false, true}) {
        std::vector<Step> steps;
        for (double iso : {500.0, 560.0, 620.0, 700.0, 560.0}) {
            Step s;
            s.opt = baseOptions(iso, 30, 20);
            if (paper) s.opt.composite = CompositeMode::Add, s.opt.normals = NormalSource::Table;
            steps.push_back(s);
        }
        steps.back().opt.threads = 1;
        const SequenceResult result = runSequence(ball, steps);
        INFO((paper ? "paper\n" : "default\n") << describe(steps, result.differing));
        CHECK(result.differing.empty());
        CHECK(result.intensity_reused == 4);  // the entries of the view are kept from isovalue to isovalue
    }
}
