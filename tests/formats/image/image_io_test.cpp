// SPDX-License-Identifier: BSD-3-Clause
// Image files (formats/image/SPEC.md): PNG and raw float RGBA round trips, the other PNG colour
// types, and every error path of both readers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <png.h>
#include <string>
#include <unistd.h>
#include <vector>

#include "formats/image/image_io.h"
#include "runtime/isoplane.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::string tempDir() { return isoplane_test::processTempDir(); }

std::string tempPath(const std::string& name) { return tempDir() + "/" + name; }

std::vector<uint8_t> readBytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// Straight colours and alphas on the 8-bit grid, premultiplied in float: an 8-bit PNG must give
// them back exactly (to float rounding).
Image gridImage(int w, int h, int levels) {
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(x, y);
            int a = (x * 37 + y * 11) % (levels + 1);
            float alpha = float(a) / float(levels);
            for (int c = 0; c < 3; ++c) {
                int s = (x * 13 + y * 7 + c * 101) % (levels + 1);
                p[c] = a == 0 ? 0.0f : float(double(s) / levels * alpha);
            }
            p[3] = alpha;
        }
    }
    return img;
}

void requireClose(const Image& a, const Image& b, double tol) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    double worst = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::fabs(double(a.rgba[i]) - b.rgba[i]));
    REQUIRE(worst <= tol);
}

void requireErrorContaining(const std::function<void()>& f, const std::string& a, const std::string& b) {
    try {
        f();
        FAIL("expected isoplane::Error");
    } catch (const Error& e) {
        std::string msg = e.what();
        INFO(msg);
        CHECK(msg.find(a) != std::string::npos);
        CHECK(msg.find(b) != std::string::npos);
    }
}

bool noTemporaries() {
    DIR* d = opendir(tempDir().c_str());
    bool clean = true;
    while (dirent* e = readdir(d)) {
        if (std::string(e->d_name).find(".tmp") != std::string::npos) clean = false;
    }
    closedir(d);
    return clean;
}

}  // namespace

TEST_CASE("8-bit PNG round trip keeps grid values and writes straight alpha", "[image]") {
    Image img = gridImage(17, 9, 255);
    std::string path = tempPath("grid8.png");
    writePng(path, img, 8);
    requireClose(readPng(path), img, 1e-6);
    CHECK(noTemporaries());
}

TEST_CASE("16-bit PNG round trip is within half a 16-bit step", "[image]") {
    Image img = gridImage(13, 5, 1000);  // not on the 16-bit grid
    std::string path = tempPath("grid16.png");
    writePng(path, img, 16);
    Image back = readPng(path);
    // Straight colour and alpha each err by at most 0.5/65535; the premultiplied product by the sum.
    requireClose(back, img, 1.0 / 65535 + 1e-7);
    // And it really is 16-bit: 8-bit could not get this close.
    writePng(tempPath("grid16as8.png"), img, 8);
    Image coarse = readPng(tempPath("grid16as8.png"));
    double worst = 0;
    for (size_t i = 0; i < img.rgba.size(); ++i) worst = std::max(worst, std::fabs(double(coarse.rgba[i]) - img.rgba[i]));
    CHECK(worst > 1.0 / 65535 + 1e-7);
}

TEST_CASE("PNG image data in several IDAT chunks, 8 and 16 bits, reads back exactly", "[image]") {
    // Noise does not compress: 700 x 500 pixels are stored blocks of more than 1 MiB, so the
    // writer splits them over IDAT chunks (at most 1 MiB each).
    Image img(700, 500);
    uint32_t state = 9;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
        float straight[4];
        for (float& v : straight) state = state * 1664525u + 1013904223u, v = float(state >> 24) / 255.0f;
        for (int c = 0; c < 3; ++c) img.rgba[i + size_t(c)] = straight[c] * straight[3];
        img.rgba[i + 3] = straight[3];
    }
    for (int bits : {8, 16}) {
        const std::string path = tempPath("chunks" + std::to_string(bits) + ".png");
        writePng(path, img, bits);
        const std::vector<uint8_t> file = readBytes(path);
        size_t idat_chunks = 0;
        for (size_t at = 8; at + 8 <= file.size();) {
            const size_t n = size_t(file[at]) << 24 | size_t(file[at + 1]) << 16 | size_t(file[at + 2]) << 8 | file[at + 3];
            idat_chunks += std::string(file.begin() + long(at) + 4, file.begin() + long(at) + 8) == "IDAT";
            CHECK(n <= (size_t(1) << 20));
            at += 12 + n;
        }
        CHECK(idat_chunks >= size_t(bits == 8 ? 2 : 3));
        // Straight 8-bit samples come back within the premultiplication's rounding.
        requireClose(readPng(path), img, bits == 8 ? 1e-6 : 1.0 / 65535 + 1e-7);
    }
}

TEST_CASE("PNG stores straight alpha and flattens over a background", "[image]") {
    Image img(2, 1);
    float* p = img.pixel(0, 0);
    p[0] = 0.2f; p[1] = 0.1f; p[2] = 0.0f; p[3] = 0.4f;  // straight (0.5, 0.25, 0)
    std::string path = tempPath("straight.png");
    writePng(path, img, 8);
    Image back = readPng(path);
    CHECK(back.pixel(0, 0)[0] == Approx(0.4 * std::round(0.5 * 255) / 255).margin(1e-6));
    CHECK(back.pixel(0, 0)[3] == Approx(std::round(0.4 * 255) / 255).margin(1e-6));
    for (int c = 0; c < 4; ++c) CHECK(back.pixel(1, 0)[c] == 0.0f);

    const float bg[3] = {1.0f, 0.0f, 0.5f};
    writePng(path, img, 16, bg);
    back = readPng(path);
    CHECK(back.pixel(0, 0)[0] == Approx(0.2 + 0.6 * 1.0).margin(1e-4));
    CHECK(back.pixel(0, 0)[1] == Approx(0.1).margin(1e-4));
    CHECK(back.pixel(0, 0)[2] == Approx(0.6 * 0.5).margin(1e-4));
    CHECK(back.pixel(0, 0)[3] == 1.0f);
    CHECK(back.pixel(1, 0)[0] == 1.0f);
    CHECK(back.pixel(1, 0)[2] == Approx(0.5).margin(1e-4));
}

TEST_CASE("pngSamples gives the documented formula's bytes for any finite pixel and stops at the first other",
          "[image]") {
    // The formula: a = clamp(alpha, 0, 1); channel = clamp(c / a, 0, 1) (0 when a = 0), or
    // c + (1 - a) background; then round(x * 255) with halves up, in double.
    auto formula = [](const float* p, const float* background, uint8_t* out) {
        const double a = std::clamp(double(p[3]), 0.0, 1.0);
        for (int c = 0; c < 4; ++c) {
            double v = c == 3 ? (background ? 1.0 : a)
                              : background ? double(p[c]) + (1.0 - a) * double(background[c])
                                           : (a > 0 ? double(p[c]) / a : 0.0);
            v = std::clamp(v, 0.0, 1.0) * 255.0;
            const unsigned q = unsigned(v);
            out[c] = uint8_t(q + (v - double(q) >= 0.5 ? 1 : 0));
        }
    };
    const float specials[] = {0.0f, -0.0f, 1.0f, 1e-40f, -1e-40f, 0.5f / 255, 1.5f / 255, 254.5f / 255,
                              1e-30f, 3e38f, -3e38f, 0.99999994f};
    uint32_t state = 12345;
    auto next = [&state] { return state = state * 1664525u + 1013904223u; };
    const size_t n = 200000;
    std::vector<float> px(4 * n);
    for (float& x : px) {
        const uint32_t k = next() % 6;
        x = k == 0 ? specials[next() % 12] : k == 1 ? float(next() % 256) / 255.0f : float(next() % 20000) / 10000.0f - 0.5f;
    }
    std::fill(px.begin(), px.begin() + 4 * 100, 0.0f);  // empty pixels too
    const float background[3] = {0.2f, 0.5f, 0.9f};
    // pngSamples picks the AVX2 kernel where the CPU has it; the baseline is the 128-bit one.
    using Samples = size_t (*)(const float*, size_t, int, const float*, uint8_t*);
    for (const Samples samples : {Samples(pngSamples), Samples(pngSamplesBaseline)}) {
        for (const float* bg : {static_cast<const float*>(nullptr), background}) {
            std::vector<uint8_t> got(4 * n), want(4 * n);
            REQUIRE(samples(px.data(), n, 8, bg, got.data()) == n);
            for (size_t i = 0; i < n; ++i) formula(&px[4 * i], bg, &want[4 * i]);
            CHECK(got == want);
        }
        // A channel that is not finite stops the conversion there, inside a run of non-empty
        // pixels or at its start.
        for (const float bad : {NAN, INFINITY, -INFINITY})
            for (int c = 0; c < 4; ++c)
                for (const size_t at : {size_t(100), size_t(777)}) {
                    std::vector<float> q(px.begin(), px.begin() + 4 * 1000);
                    q[4 * at + size_t(c)] = bad;
                    std::vector<uint8_t> out(4 * 1000);
                    CHECK(samples(q.data(), 1000, 8, nullptr, out.data()) == at);
                }
    }
}

TEST_CASE("PNG reader accepts grey, RGB and palette files", "[image]") {
    const int w = 4, h = 3;
    SECTION("8-bit grey") {
        std::vector<uint8_t> px(w * h);
        for (int i = 0; i < w * h; ++i) px[size_t(i)] = uint8_t(i * 20);
        png_image pi{};
        pi.version = PNG_IMAGE_VERSION;
        pi.width = w; pi.height = h; pi.format = PNG_FORMAT_GRAY;
        std::string path = tempPath("grey.png");
        REQUIRE(png_image_write_to_file(&pi, path.c_str(), 0, px.data(), 0, nullptr));
        Image img = readPng(path);
        REQUIRE(img.width == w);
        for (int i = 0; i < w * h; ++i) {
            for (int c = 0; c < 3; ++c) CHECK(img.rgba[size_t(i) * 4 + size_t(c)] == Approx(i * 20 / 255.0).margin(1e-6));
            CHECK(img.rgba[size_t(i) * 4 + 3] == 1.0f);
        }
    }
    SECTION("16-bit grey and 8-bit grey with alpha") {
        std::vector<uint16_t> px(w * h);
        for (int i = 0; i < w * h; ++i) px[size_t(i)] = uint16_t(i * 5000 + 7);
        png_image pi{};
        pi.version = PNG_IMAGE_VERSION;
        pi.width = w; pi.height = h; pi.format = PNG_FORMAT_LINEAR_Y;
        std::string path = tempPath("grey16.png");
        REQUIRE(png_image_write_to_file(&pi, path.c_str(), 0, px.data(), 0, nullptr));
        Image img = readPng(path);
        for (int i = 0; i < w * h; ++i) {
            CHECK(img.rgba[size_t(i) * 4 + 1] == Approx(px[size_t(i)] / 65535.0).margin(1e-7));
            CHECK(img.rgba[size_t(i) * 4 + 3] == 1.0f);
        }
        std::vector<uint8_t> ga(w * h * 2);
        for (int i = 0; i < w * h; ++i) {
            ga[size_t(i) * 2] = 200;
            ga[size_t(i) * 2 + 1] = uint8_t(i * 20);
        }
        png_image pa{};
        pa.version = PNG_IMAGE_VERSION;
        pa.width = w; pa.height = h; pa.format = PNG_FORMAT_GA;
        std::string apath = tempPath("grey_alpha.png");
        REQUIRE(png_image_write_to_file(&pa, apath.c_str(), 0, ga.data(), 0, nullptr));
        Image aimg = readPng(apath);
        for (int i = 0; i < w * h; ++i) {
            double alpha = i * 20 / 255.0;
            CHECK(aimg.rgba[size_t(i) * 4 + 3] == Approx(alpha).margin(1e-6));
            if (i > 0) CHECK(aimg.rgba[size_t(i) * 4 + 2] == Approx(200 / 255.0 * alpha).margin(1e-6));
        }
    }
    SECTION("8-bit RGB") {
        std::vector<uint8_t> px(w * h * 3);
        for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 7);
        png_image pi{};
        pi.version = PNG_IMAGE_VERSION;
        pi.width = w; pi.height = h; pi.format = PNG_FORMAT_RGB;
        std::string path = tempPath("rgb.png");
        REQUIRE(png_image_write_to_file(&pi, path.c_str(), 0, px.data(), 0, nullptr));
        Image img = readPng(path);
        for (int i = 0; i < w * h; ++i) {
            for (int c = 0; c < 3; ++c) CHECK(img.rgba[size_t(i) * 4 + size_t(c)] == Approx(px[size_t(i * 3 + c)] / 255.0).margin(1e-6));
            CHECK(img.rgba[size_t(i) * 4 + 3] == 1.0f);
        }
    }
    SECTION("palette") {
        std::vector<uint8_t> px(w * h);
        uint8_t colormap[3 * 3] = {255, 0, 0, 0, 255, 0, 10, 20, 30};
        for (int i = 0; i < w * h; ++i) px[size_t(i)] = uint8_t(i % 3);
        png_image pi{};
        pi.version = PNG_IMAGE_VERSION;
        pi.width = w; pi.height = h; pi.format = PNG_FORMAT_RGB_COLORMAP; pi.colormap_entries = 3;
        std::string path = tempPath("palette.png");
        REQUIRE(png_image_write_to_file(&pi, path.c_str(), 0, px.data(), 0, colormap));
        Image img = readPng(path);
        for (int i = 0; i < w * h; ++i) {
            for (int c = 0; c < 3; ++c) CHECK(img.rgba[size_t(i) * 4 + size_t(c)] == Approx(colormap[(i % 3) * 3 + c] / 255.0).margin(1e-6));
        }
    }
}

TEST_CASE("PNG errors name the file and the problem", "[image]") {
    std::string text = tempPath("not_a_png.png");
    writeBytes(text, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
    requireErrorContaining([&] { readPng(text); }, text, "not a PNG");
    std::string tiny = tempPath("tiny.png");
    writeBytes(tiny, {0x89, 'P', 'N'});
    requireErrorContaining([&] { readPng(tiny); }, tiny, "not a PNG");

    std::string good = tempPath("good.png");
    writePng(good, gridImage(32, 32, 255), 8);
    std::vector<uint8_t> bytes = readBytes(good);
    for (size_t cut : {size_t(12), size_t(40), bytes.size() / 2, bytes.size() - 5}) {
        std::string cutpath = tempPath("cut.png");
        writeBytes(cutpath, std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(cut)));
        INFO("cut at " << cut);
        requireErrorContaining([&] { readPng(cutpath); }, cutpath, "truncated");
    }
    // A flipped bit in the header chunk breaks its CRC.
    std::vector<uint8_t> bad = bytes;
    bad[18] ^= 0x40;
    std::string crc = tempPath("crc.png");
    writeBytes(crc, bad);
    requireErrorContaining([&] { readPng(crc); }, crc, "PNG");

    std::string missing = tempPath("does_not_exist.png");
    requireErrorContaining([&] { readPng(missing); }, missing, "Cannot open");
    requireErrorContaining([&] { writePng(tempPath("x.png"), gridImage(2, 2, 255), 12); }, "x.png", "bit depth 12");
    requireErrorContaining([&] { writePng(tempPath("e.png"), Image(), 8); }, "e.png", "non-empty");
    Image nan_img(1, 1);
    nan_img.rgba[1] = std::numeric_limits<float>::quiet_NaN();
    requireErrorContaining([&] { writePng(tempPath("n.png"), nan_img, 8); }, "n.png", "non-finite");
    requireErrorContaining([&] { writePng(tempDir() + "/no/such/dir/a.png", gridImage(2, 2, 255), 8); },
                           "no/such/dir/a.png", "temporary");
}

TEST_CASE("raw float RGBA round trip is bit exact with the documented layout", "[image]") {
    Image img(3, 2);
    for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = float(i) * 0.1f - 0.3f + 1e-7f * float(i * i);
    img.rgba[5] = 1.5f;  // out-of-range values are kept
    std::string path = tempPath("img.rgba");
    writeRawRgba(path, img);
    Image back = readRawRgba(path);
    REQUIRE(back.width == 3);
    REQUIRE(back.height == 2);
    REQUIRE(back.rgba == img.rgba);
    CHECK(readImage(path).rgba == img.rgba);
    CHECK(noTemporaries());

    std::vector<uint8_t> bytes = readBytes(path);
    REQUIRE(bytes.size() == 20 + 3 * 2 * 16);
    CHECK(std::string(bytes.begin(), bytes.begin() + 8) == "IPRGBA32");
    CHECK(bytes[8] == 3);
    CHECK(bytes[12] == 2);
    for (int i : {9, 10, 11, 13, 14, 15, 16, 17, 18, 19}) CHECK(bytes[size_t(i)] == 0);
    // Sample 5 (G of pixel 1) = 1.5f = 0x3fc00000, little-endian.
    CHECK(bytes[20 + 5 * 4 + 2] == 0xc0);
    CHECK(bytes[20 + 5 * 4 + 3] == 0x3f);
}

TEST_CASE("readImage dispatches PNG by extension, case-insensitively", "[image]") {
    std::string path = tempPath("UPPER.PNG");
    Image img = gridImage(5, 4, 255);
    writePng(path, img, 8);
    requireClose(readImage(path), img, 1e-6);
}

TEST_CASE("raw float RGBA errors name the file and the problem", "[image]") {
    std::string path = tempPath("src.rgba");
    writeRawRgba(path, gridImage(4, 3, 255));
    const std::vector<uint8_t> good = readBytes(path);
    std::string bad = tempPath("bad.rgba");

    writeBytes(bad, std::vector<uint8_t>(good.begin(), good.begin() + 19));
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "truncated");

    std::vector<uint8_t> b = good;
    b[0] = 'X';
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "bad magic");

    b = good;
    b[17] = 1;
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "reserved");

    b = good;
    b[8] = 0;
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "0x3");

    writeBytes(bad, std::vector<uint8_t>(good.begin(), good.end() - 4));
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "size mismatch");
    b = good;
    b.push_back(0);
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "size mismatch");

    b = good;
    b[8] = 0xff; b[9] = 0xff; b[10] = 0xff; b[11] = 0x7f;  // absurd width
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "outside");

    b = good;
    b[20 + 7 * 4 + 3] = 0x7f; b[20 + 7 * 4 + 2] = 0xc0;  // sample 7 (pixel 1) -> NaN
    writeBytes(bad, b);
    requireErrorContaining([&] { readRawRgba(bad); }, bad, "pixel (1, 0)");

    requireErrorContaining([&] { readRawRgba(tempPath("nothing.rgba")); }, "nothing.rgba", "Cannot open");
    requireErrorContaining([&] { writeRawRgba(tempPath("e.rgba"), Image()); }, "e.rgba", "non-empty");
}

TEST_CASE("writes replace an existing file whole", "[image]") {
    std::string path = tempPath("replace.rgba");
    writeRawRgba(path, gridImage(8, 8, 255));
    writeRawRgba(path, gridImage(2, 1, 255));
    CHECK(readRawRgba(path).width == 2);
    CHECK(noTemporaries());
}

TEST_CASE("pngBytes gives the bytes writePng writes, 8 and 16 bits, with and without a background",
          "[image][png]") {
    Image image = gridImage(37, 23, 255);
    image.rgba[4 * 5 + 3] = 0.25f;  // a partly covered pixel: straight alpha divides it
    const float background[3] = {0.2f, 0.4f, 0.6f};
    for (int bits : {8, 16})
        for (const float* bg : {static_cast<const float*>(nullptr), background}) {
            const std::string path = tempPath("encoded.png");
            writePng(path, image, bits, bg);
            CHECK(pngBytes(image, bits, bg) == readBytes(path));
        }
    requireErrorContaining([&] { pngBytes(image, 12); }, "bit depth 12", "8 or 16");
    requireErrorContaining([&] { pngBytes(Image()); }, "0x0", "non-empty");
    Image bad = gridImage(3, 2, 255);
    bad.rgba[4 * 4 + 1] = NAN;
    requireErrorContaining([&] { pngBytes(bad); }, "pixel (1, 1)", "non-finite");
}

TEST_CASE("pngBytes names the image it was given in its errors", "[image][png]") {
    const Image img = gridImage(37, 11, 6);
    REQUIRE_THROWS_WITH(pngBytes(img, 12, nullptr, "frame 3"), Catch::Contains("frame 3") && Catch::Contains("bit depth 12"));
}
