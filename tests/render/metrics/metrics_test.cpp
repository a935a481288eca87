// SPDX-License-Identifier: BSD-3-Clause
// Image metrics (render/metrics): identities, hand-computed cases, and SSIM against a direct
// two-dimensional evaluation of Wang et al.'s formula.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

using namespace isoplane;

namespace {

Image randomImage(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(x, y);
            p[3] = u(rng);
            for (int c = 0; c < 3; ++c) p[c] = u(rng) * p[3];
        }
    }
    return img;
}

Image constantImage(int w, int h, float r, float g, float b, float a) {
    Image img(w, h);
    for (int i = 0; i < w * h; ++i) {
        float* p = &img.rgba[size_t(i) * 4];
        p[0] = r; p[1] = g; p[2] = b; p[3] = a;
    }
    return img;
}

// Direct evaluation: for every window position, 2-D Gaussian weights w(i,j) = exp(-(di^2+dj^2) /
// (2 sigma^2)) normalised over the window, weighted moments, eq. 13 of Wang et al. 2004.
double directSsim(const Image& a, const Image& b) {
    const int nx = std::min(11, a.width), ny = std::min(11, a.height);
    const double cx = 0.5 * (nx - 1), cy = 0.5 * (ny - 1);
    double wsum = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) wsum += std::exp(-((i - cx) * (i - cx) + (j - cy) * (j - cy)) / 4.5);
    double total = 0;
    int count = 0;
    for (int oy = 0; oy + ny <= a.height; ++oy) {
        for (int ox = 0; ox + nx <= a.width; ++ox) {
            double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
            for (int j = 0; j < ny; ++j) {
                for (int i = 0; i < nx; ++i) {
                    double w = std::exp(-((i - cx) * (i - cx) + (j - cy) * (j - cy)) / 4.5) / wsum;
                    double x = luminance(a.pixel(ox + i, oy + j)), y = luminance(b.pixel(ox + i, oy + j));
                    mx += w * x; my += w * y;
                    sxx += w * x * x; syy += w * y * y; sxy += w * x * y;
                }
            }
            double vx = sxx - mx * mx, vy = syy - my * my, cv = sxy - mx * my;
            const double c1 = 0.0001, c2 = 0.0009;
            total += (2 * mx * my + c1) * (2 * cv + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            ++count;
        }
    }
    return total / count;
}

}  // namespace

TEST_CASE("identical images have zero error, infinite PSNR and SSIM 1", "[metrics]") {
    Image a = randomImage(23, 17, 1);
    ImageMetrics m = compareImages(a, a);
    CHECK(m.rgb_rmse == 0.0);
    CHECK(std::isinf(m.psnr));
    CHECK(m.psnr > 0);
    CHECK(m.ssim == Approx(1.0).margin(1e-12));
    CHECK(m.alpha_rmse == 0.0);
    CHECK(m.silhouette_mismatch == 0);
    CHECK(m.hole_pixels == 0);
    CHECK(m.width == 23);
    CHECK(m.height == 17);
    std::string json = metricsJson(m);
    CHECK(json.find("\"psnr\":null") != std::string::npos);
    for (const char* key : {"rgb_rmse", "ssim", "alpha_rmse", "silhouette_mismatch", "hole_pixels", "width", "height"})
        CHECK(json.find(std::string("\"") + key + "\":") != std::string::npos);
}

TEST_CASE("colour RMSE and PSNR of a hand-computed case", "[metrics]") {
    Image a = constantImage(2, 2, 0.5f, 0.5f, 0.5f, 1.0f);
    Image b = a;
    b.pixel(1, 0)[0] = 0.1f;   // error 0.4 in one of 12 colour samples
    b.pixel(0, 1)[2] = 0.8f;   // and 0.3 in another
    double expected = std::sqrt((0.4 * 0.4 + 0.3 * 0.3) / 12.0);
    ImageMetrics m = compareImages(a, b);
    CHECK(m.rgb_rmse == Approx(expected).epsilon(1e-6));
    CHECK(m.psnr == Approx(-20 * std::log10(expected)).epsilon(1e-6));
    CHECK(m.psnr == Approx(10 * std::log10(12.0 / 0.25)).epsilon(1e-6));
    CHECK(m.alpha_rmse == 0.0);
    CHECK(psnrFromRmse(0.1) == Approx(20.0));
    CHECK(psnrFromRmse(1.0) == Approx(0.0).margin(1e-12));
}

TEST_CASE("covered PSNR averages over the pixels either image covers", "[metrics]") {
    // 4 x 2 pixels: the reference covers pixels 0 and 1 (alpha 1 and 0.25), the test image pixel 0
    // and pixel 2 (alpha 0.01); pixels 3..7 are background in both and stay out of the mean.
    Image a(4, 2), b(4, 2);
    a.pixel(0, 0)[3] = 1.0f;
    a.pixel(0, 0)[0] = 0.5f;
    a.pixel(1, 0)[3] = 0.25f;
    a.pixel(1, 0)[1] = 0.2f;
    b.pixel(0, 0)[3] = 1.0f;
    b.pixel(0, 0)[0] = 0.3f;   // error 0.2
    b.pixel(2, 0)[3] = 0.01f;
    b.pixel(2, 0)[2] = 0.01f;  // error 0.01; pixel 1 errs by 0.2 (the test image has nothing there)
    const double sum = 0.2 * 0.2 + 0.2 * 0.2 + 0.01 * 0.01;
    ImageMetrics m = compareImages(a, b);
    CHECK(m.covered_any == 3);
    CHECK(m.rgb_rmse_covered == Approx(std::sqrt(sum / 9)).epsilon(1e-6));
    CHECK(m.psnr_covered == Approx(-20 * std::log10(std::sqrt(sum / 9))).epsilon(1e-6));
    CHECK(m.rgb_rmse == Approx(std::sqrt(sum / 24)).epsilon(1e-6));
    // The whole-frame figure is the covered one diluted by the background: 10 log10(24 / 9) dB more.
    CHECK(m.psnr - m.psnr_covered == Approx(10 * std::log10(24.0 / 9.0)).epsilon(1e-6));
    int64_t pixels = 0;
    CHECK(rgbRmseCovered(b, a, &pixels) == Approx(m.rgb_rmse_covered).epsilon(1e-12));
    CHECK(pixels == 3);
    const std::string json = metricsJson(m);
    for (const char* key : {"rgb_rmse_covered", "psnr_covered", "covered_any"})
        CHECK(json.find(std::string("\"") + key + "\":") != std::string::npos);
    // No pixel covered in either image: nothing to differ, so the covered PSNR is infinite (null).
    Image empty(3, 3);
    ImageMetrics e = compareImages(empty, empty);
    CHECK(e.covered_any == 0);
    CHECK(e.rgb_rmse_covered == 0.0);
    CHECK(std::isinf(e.psnr_covered));
    CHECK(metricsJson(e).find("\"psnr_covered\":null") != std::string::npos);
}

TEST_CASE("alpha RMSE, silhouette mismatch and holes of a hand-computed case", "[metrics]") {
    Image a(4, 1), b(4, 1);
    const float ref_alpha[4] = {1.0f, 0.6f, 0.4f, 0.0f};
    const float test_alpha[4] = {0.5f, 0.49f, 0.5f, 1.0f};
    for (int x = 0; x < 4; ++x) {
        a.pixel(x, 0)[3] = ref_alpha[x];
        b.pixel(x, 0)[3] = test_alpha[x];
    }
    ImageMetrics m = compareImages(a, b);
    // covered (alpha >= 0.5): reference {0, 1}, test {0, 2, 3}
    CHECK(m.covered_reference == 2);
    CHECK(m.covered_test == 3);
    CHECK(m.silhouette_mismatch == 3);  // pixels 1, 2, 3
    CHECK(m.hole_pixels == 1);          // pixel 1
    double e2 = 0.5 * 0.5 + 0.11 * 0.11 + 0.1 * 0.1 + 1.0;
    CHECK(m.alpha_rmse == Approx(std::sqrt(e2 / 4)).epsilon(1e-6));
    // Swapping the roles turns holes into the other kind of mismatch.
    ImageMetrics r = compareImages(b, a);
    CHECK(r.silhouette_mismatch == 3);
    CHECK(r.hole_pixels == 2);  // pixels 2 and 3
}

TEST_CASE("SSIM of two constant images is the luminance term alone", "[metrics]") {
    Image a = constantImage(16, 16, 0.5f, 0.5f, 0.5f, 1.0f);
    Image b = constantImage(16, 16, 0.25f, 0.25f, 0.25f, 1.0f);
    // sigma = 0 everywhere: SSIM = (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1), luminance = grey.
    double expected = (2 * 0.5 * 0.25 + 1e-4) / (0.25 + 0.0625 + 1e-4);
    CHECK(ssimLuminance(a, b) == Approx(expected).epsilon(1e-9));
}

TEST_CASE("SSIM matches a direct 2-D evaluation of Wang et al.'s formula", "[metrics]") {
    for (auto [w, h] : {std::pair<int, int>{11, 11}, {24, 13}, {5, 30}, {7, 4}}) {
        INFO(w << "x" << h);
        Image a = randomImage(w, h, 7);
        Image b = randomImage(w, h, 8);
        // Make b a noisy version of a so that SSIM is far from 0 and from 1.
        for (size_t i = 0; i < a.rgba.size(); ++i) b.rgba[i] = 0.8f * a.rgba[i] + 0.2f * b.rgba[i];
        double s = ssimLuminance(a, b);
        CHECK(s == Approx(directSsim(a, b)).epsilon(1e-9));
        CHECK(s < 0.999);
        CHECK(s > 0.3);
        CHECK(ssimLuminance(b, a) == Approx(s).epsilon(1e-12));  // symmetric
    }
}

TEST_CASE("SSIM falls as noise grows", "[metrics]") {
    Image a = randomImage(40, 40, 3);
    Image n = randomImage(40, 40, 4);
    double last = 1.0;
    for (float t : {0.05f, 0.2f, 0.5f}) {
        Image b = a;
        for (size_t i = 0; i < b.rgba.size(); ++i) b.rgba[i] = (1 - t) * a.rgba[i] + t * n.rgba[i];
        double s = ssimLuminance(a, b);
        CHECK(s < last);
        last = s;
    }
}

TEST_CASE("images of different sizes are an error", "[metrics]") {
    Image a(4, 4), b(4, 5);
    CHECK_THROWS_AS(compareImages(a, b), Error);
    CHECK_THROWS_WITH(compareImages(a, b), Catch::Contains("4x4") && Catch::Contains("4x5"));
    CHECK_THROWS_AS(ssimLuminance(a, b), Error);
    CHECK_THROWS_AS(differenceImage(a, b), Error);
    CHECK_THROWS_AS(compareImages(Image(), Image()), Error);
}

TEST_CASE("difference image amplifies errors and paints silhouette disagreements", "[metrics]") {
    Image a = constantImage(3, 1, 0.5f, 0.5f, 0.5f, 1.0f);
    Image b = a;
    b.pixel(0, 0)[1] = 0.4f;                 // error 0.1 in G
    b.pixel(1, 0)[3] = 0.2f;                 // uncovered in b: a hole
    a.pixel(2, 0)[3] = 0.3f;                 // uncovered in a only: extra
    Image d = differenceImage(a, b, 4.0);
    CHECK(d.pixel(0, 0)[0] == 0.0f);
    CHECK(d.pixel(0, 0)[1] == Approx(0.4).margin(1e-6));
    CHECK(d.pixel(0, 0)[3] == 1.0f);
    CHECK(d.pixel(1, 0)[0] == 1.0f);
    CHECK(d.pixel(1, 0)[1] == 0.0f);
    CHECK(d.pixel(1, 0)[2] == 1.0f);
    CHECK(d.pixel(2, 0)[0] == 0.0f);
    CHECK(d.pixel(2, 0)[1] == 1.0f);
}
