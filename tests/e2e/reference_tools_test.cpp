// SPDX-License-Identifier: BSD-3-Clause
// isocompare and isoref as programs: output format, error messages and exit codes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "common/json.h"
#include "formats/image/image_io.h"
#include "render/metrics/metrics.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

using Run = isoplane_test::CommandResult;

Run run(const std::string& command) { return isoplane_test::runCommand(command + " 2>&1"); }

std::string tempDir() { return isoplane_test::processTempDir(); }

Image ramp(int w, int h, float gain) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(x, y);
            p[3] = (x + y) % 3 == 0 ? 0.0f : 1.0f;
            for (int c = 0; c < 3; ++c) p[c] = p[3] * gain * float(x + c) / float(w + 2);
        }
    return img;
}

}  // namespace

TEST_CASE("isocompare prints the metrics as JSON and writes a difference image", "[tools]") {
    const std::string a = tempDir() + "/a.rgba", b = tempDir() + "/b.rgba", diff = tempDir() + "/d.png";
    writeRawRgba(a, ramp(20, 16, 1.0f));
    writeRawRgba(b, ramp(20, 16, 0.9f));
    Run same = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + a + " --json");
    REQUIRE(same.status == 0);
    CHECK(same.output.find("\"psnr\":null") != std::string::npos);
    CHECK(same.output.find("\"rgb_rmse\":0,") != std::string::npos);
    CHECK(same.output.find("\"ssim\":1,") != std::string::npos);

    Run other = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b + " --json --diff " + diff);
    REQUIRE(other.status == 0);
    ImageMetrics m = compareImages(readRawRgba(a), readRawRgba(b));
    CHECK(other.output == metricsJson(m) + "\n");
    Image d = readPng(diff);
    CHECK(d.width == 20);
    CHECK(d.height == 16);

    Run text = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b);
    REQUIRE(text.status == 0);
    CHECK(text.output.find("psnr") != std::string::npos);
    CHECK(text.output.find("psnr_covered") != std::string::npos);
    CHECK(other.output.find("\"psnr_covered\":") != std::string::npos);
}

TEST_CASE("isocompare rejects images of different sizes and bad arguments", "[tools]") {
    const std::string a = tempDir() + "/s1.rgba", b = tempDir() + "/s2.png";
    writeRawRgba(a, ramp(20, 16, 1.0f));
    writePng(b, ramp(21, 16, 1.0f), 8);
    Run r = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b);
    CHECK(r.status != 0);
    CHECK(r.output.find("isocompare: ") == 0);
    CHECK(r.output.find("s1.rgba") != std::string::npos);
    CHECK(r.output.find("21x16") != std::string::npos);
    CHECK(run(std::string(ISOCOMPARE_EXE) + " " + a).status != 0);
    CHECK(run(std::string(ISOCOMPARE_EXE) + " " + a + " " + a + " --bogus").status != 0);
    Run missing = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + tempDir() + "/none.png");
    CHECK(missing.status != 0);
    CHECK(missing.output.find("none.png") != std::string::npos);
}

TEST_CASE("isoref renders a built-in on the camera's grid and reports errors", "[tools]") {
    const std::string png = tempDir() + "/s.png", raw = tempDir() + "/s.rgba";
    Run r = run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 127.5 --rays 2 --view-dir 0,0,-1 -o " + png +
                " --raw-out " + raw + " --stats");
    REQUIRE(r.status == 0);
    CHECK(r.output.find("\"hits\":") != std::string::npos);
    Image img = readRawRgba(raw);
    // Looking down z at a 24^3 box: 23 x 23 pixels of size 1.
    CHECK(img.width == 23);
    CHECK(img.height == 23);
    CHECK(readPng(png).width == 23);
    CHECK(img.pixel(11, 11)[3] == 1.0f);
    CHECK(img.pixel(0, 0)[3] == 0.0f);

    Run noiso = run(std::string(ISOREF_EXE) + " builtin:sphere:24 -o " + png);
    CHECK(noiso.status != 0);
    CHECK(noiso.output.find("isoref: ") == 0);
    CHECK(noiso.output.find("--iso") != std::string::npos);
    Run nan_iso = run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso nan -o " + png);
    CHECK(nan_iso.status == 2);  // a usage error
    CHECK(nan_iso.output.find("option --iso: 'nan' is not a finite number") != std::string::npos);
    Run outside = run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 300 --rays 1 -o " + png);
    CHECK(outside.status == 0);
    CHECK(outside.output.find("warning: the isovalue 300 lies outside") != std::string::npos);
    CHECK(run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 1 --rays 99 -o " + png).status != 0);
    CHECK(run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 1 --view 1 -o " + png).status != 0);
    CHECK(run(std::string(ISOREF_EXE) + " " + tempDir() + "/none.nhdr --iso 1 -o " + png).status != 0);
}

TEST_CASE("isoref --normals central keeps the coverage and changes the shading", "[tools]") {
    const std::string tri = tempDir() + "/n-tri.rgba", cen = tempDir() + "/n-cen.rgba", png = tempDir() + "/n.png";
    const std::string base = std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 127.5 --rays 2 --stats --raw-out ";
    Run a = run(base + tri);
    Run b = run(base + cen + " --normals central");
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    CHECK(a.output.find("\"normals\":\"trilinear\"") != std::string::npos);
    CHECK(b.output.find("\"normals\":\"central\"") != std::string::npos);
    const ImageMetrics m = compareImages(readRawRgba(tri), readRawRgba(cen));
    CHECK(m.alpha_rmse == 0.0);
    CHECK(m.rgb_rmse > 0.0);
    Run analytic = run(base + cen + " --normals central --analytic");
    REQUIRE(analytic.status == 0);
    CHECK(analytic.output.find("\"normals\":\"analytic\"") != std::string::npos);
    Run bad = run(std::string(ISOREF_EXE) + " builtin:sphere:24 --iso 127.5 --normals gouraud -o " + png);
    CHECK(bad.status == 2);
    CHECK(bad.output.find("option --normals: 'gouraud' is neither 'trilinear' nor 'central'") != std::string::npos);
    Run help = run(std::string(ISOREF_EXE) + " --help");
    CHECK(help.output.find("--normals trilinear|central") != std::string::npos);
}

TEST_CASE("isocompare --by-alpha splits the errors by the reference's alpha", "[tools]") {
    // Reference: one opaque, one translucent and two empty pixels; the image errs by 0.1 in
    // colour on the opaque one, by 0.2 in alpha on the translucent one, and covers one empty one.
    Image ref(4, 1), img(4, 1);
    const float ref_px[4][4] = {{0.5f, 0.5f, 0.5f, 1}, {0.2f, 0.2f, 0.2f, 0.5f}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    const float img_px[4][4] = {{0.6f, 0.6f, 0.6f, 1}, {0.2f, 0.2f, 0.2f, 0.7f}, {0, 0, 0, 0}, {0.3f, 0.3f, 0.3f, 1}};
    for (int x = 0; x < 4; ++x)
        for (int c = 0; c < 4; ++c) ref.pixel(x, 0)[c] = ref_px[x][c], img.pixel(x, 0)[c] = img_px[x][c];
    const std::string a = tempDir() + "/alpha-ref.rgba", b = tempDir() + "/alpha-img.rgba";
    writeRawRgba(a, ref);
    writeRawRgba(b, img);
    Run r = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b + " --json --by-alpha");
    REQUIRE(r.status == 0);
    // The same float differences in double, as isocompare takes them.
    const std::string opaque = json::number(double(0.6f - 0.5f), "%.9g");
    const std::string translucent = json::number(double(0.7f - 0.5f), "%.9g");
    const std::string empty = json::number(std::sqrt(3 * double(0.3f) * double(0.3f) / 6), "%.9g");
    CHECK(r.output.find("\"by_alpha\":{\"opaque\":{\"pixels\":1,\"rgb_rmse\":" + opaque + ",") != std::string::npos);
    CHECK(r.output.find("\"translucent\":{\"pixels\":1,\"rgb_rmse\":0,\"psnr\":null,\"alpha_rmse\":" + translucent + "}") !=
          std::string::npos);
    CHECK(r.output.find("\"empty\":{\"pixels\":2,\"rgb_rmse\":" + empty + ",") != std::string::npos);
    // Without the option the JSON is compareImages' alone.
    CHECK(run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b + " --json").output ==
          metricsJson(compareImages(ref, img)) + "\n");
    Run text = run(std::string(ISOCOMPARE_EXE) + " " + a + " " + b + " --by-alpha");
    CHECK(text.output.find("translucent  1 pixels") != std::string::npos);
}
