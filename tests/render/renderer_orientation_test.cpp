// SPDX-License-Identifier: BSD-3-Clause
// Which way up and which way round the images are, decided without the camera code
// (render/camera/camera.h) that the renderer and the reference ray caster share: a ball near one corner
// of a volume must land in the image quadrant that a right-handed viewer sees, the way
// VTK/ParaView shows the same data. For an eye at azimuth a, elevation e (view.h), image right is
// view direction x world up and image up is world up (+z; +y for views straight along z), so:
//   from +z (elevation 90, ParaView "-Z" view):  +x right, +y up;
//   from -z (elevation -90, ParaView "+Z"):      -x right, +y up;
//   from +x (azimuth 0, ParaView "-X"):          +y right, +z up;
//   from +y (azimuth 90, ParaView "-Y"):         -x right, +z up;
//   from -x (azimuth 180, ParaView "+X"):        -y right, +z up.
// The ball sits at (28, 10, 28) in a 40^3 volume (centre 19.5): high x, low y, high z. A mirrored
// image, a flipped view-up or rows stored bottom-up in the PNG each move it to another quadrant.
// Checked for the default pipeline, the paper's renderer, the reference ray caster, the PNG file
// and isorender run as a user runs it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "formats/image/image_io.h"
#include "formats/volume/volume.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "tests/render/ball_volume.h"
#include "tests/render/test_tables.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

using isoplane_test::cornerBallVolume;
constexpr double kLevel = isoplane_test::kBallLevel;

enum class Quadrant { TopLeft, TopRight, BottomLeft, BottomRight, Unclear };

const char* quadrantName(Quadrant q) {
    static const char* const names[] = {"top left", "top right", "bottom left", "bottom right", "unclear"};
    return names[int(q)];
}

// The quadrant of the alpha-weighted centroid of the image (row 0 at the top); Unclear when the
// centroid is within an eighth of the image of a centre line, or nothing is drawn.
Quadrant quadrantOf(const Image& im) {
    double sx = 0, sy = 0, sa = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const double a = im.pixel(x, y)[3];
            sx += a * (x + 0.5), sy += a * (y + 0.5), sa += a;
        }
    if (!(sa > 10)) return Quadrant::Unclear;
    const double cx = sx / sa - 0.5 * im.width, cy = sy / sa - 0.5 * im.height;
    if (std::fabs(cx) < im.width / 8.0 || std::fabs(cy) < im.height / 8.0) return Quadrant::Unclear;
    return cy < 0 ? (cx < 0 ? Quadrant::TopLeft : Quadrant::TopRight) : (cx < 0 ? Quadrant::BottomLeft : Quadrant::BottomRight);
}

struct Expected {
    double azimuth, elevation;
    Quadrant quadrant;
};

// Worked out in the header comment, from the ball's position alone.
const Expected kViews[] = {
    {0, 90, Quadrant::BottomRight},   // from +z: x = 28 right, y = 10 low
    {0, -90, Quadrant::BottomLeft},   // from -z: x = 28 left, y = 10 low
    {0, 0, Quadrant::TopLeft},        // from +x: y = 10 left, z = 28 high
    {90, 0, Quadrant::TopLeft},       // from +y: x = 28 left, z = 28 high
    {180, 0, Quadrant::TopRight},     // from -x: y = 10 right, z = 28 high
};

RenderOptions renderOptions(const Expected& e) {
    RenderOptions o;
    o.iso = kLevel;
    o.view.azimuth_deg = e.azimuth;
    o.view.elevation_deg = e.elevation;
    o.threads = 2;
    return o;
}

}  // namespace

TEST_CASE("the ball lands in the quadrant a right-handed viewer sees, in every pipeline") {
    Renderer renderer(cornerBallVolume());
    for (const Expected& e : kViews) {
        INFO("azimuth " << e.azimuth << ", elevation " << e.elevation << ": expected " << quadrantName(e.quadrant));
        RenderOptions o = renderOptions(e);
        const Image coverage = renderer.render(testTable(), o);
        CHECK(quadrantName(quadrantOf(coverage)) == std::string(quadrantName(e.quadrant)));
        o.composite = CompositeMode::Add;
        o.normals = NormalSource::Table;
        const Image paper = renderer.render(testTable(), o);
        CHECK(quadrantName(quadrantOf(paper)) == std::string(quadrantName(e.quadrant)));
        ReferenceOptions ro;
        ro.iso = kLevel;
        ro.view = o.view;
        ro.rays = 1;
        ro.threads = 2;
        const Image reference = renderReference(cornerBallVolume(), ro);
        CHECK(quadrantName(quadrantOf(reference)) == std::string(quadrantName(e.quadrant)));
    }
}

TEST_CASE("a PNG keeps the image's rows top to bottom") {
    Renderer renderer(cornerBallVolume());
    const Expected& top = kViews[0];
    const Image im = renderer.render(testTable(), renderOptions(top));
    REQUIRE(quadrantOf(im) == top.quadrant);
    isoplane_test::TempDir dir;
    writePng(dir.file("ball.png"), im);
    CHECK(quadrantName(quadrantOf(readPng(dir.file("ball.png")))) == std::string(quadrantName(top.quadrant)));
}

TEST_CASE("isorender, run as a user runs it, shows the ball where a right-handed viewer sees it") {
    isoplane_test::TempDir dir;
    // The same volume as a NRRD file with attached samples, as a user would have it.
    {
        std::ofstream out(dir.file("ball.nrrd"), std::ios::binary);
        out << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 40 40 40\nencoding: raw\n\n";
        const Volume& v = cornerBallVolume();
        out.write(static_cast<const char*>(v.data), std::streamsize(v.byteCount()));
    }
    for (const Expected& e : kViews) {
        char view[64];
        std::snprintf(view, sizeof view, "%g,%g", e.azimuth, e.elevation);
        const std::string png = dir.file("view.png");
        const isoplane_test::CommandResult r =
            isoplane_test::runCommand(std::string(ISORENDER_EXE) + " " + dir.file("ball.nrrd") + " --iso 127.5 --r 4 --tables " +
                                      isoplane_test::processTempDir() + " --view " + view + " --threads 2 -o " + png +
                                      " 2>&1");
        INFO("isorender --view " << view << ": " << r.output);
        REQUIRE(r.status == 0);
        CHECK(quadrantName(quadrantOf(readPng(png))) == std::string(quadrantName(e.quadrant)));
    }
}
