// SPDX-License-Identifier: BSD-3-Clause
// isocompare: image metrics of an image against a reference (docs/design/reference.md).
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/json.h"
#include "formats/image/image_io.h"
#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"
#include "tools/cli.h"
#include "tools/output_paths.h"

namespace {

const char* kMetrics =
    "Compares IMAGE against REFERENCE (PNG or raw float RGBA, by extension; same size).\n"
    "Colour metrics use premultiplied colour (the image over black), values in [0, 1]:\n"
    "  rgb_rmse             RMSE over all pixels and the R, G, B channels\n"
    "  psnr                 20 log10(1 / rgb_rmse) dB (JSON null when the colours are identical)\n"
    "  rgb_rmse_covered, psnr_covered\n"
    "                       the same over covered_any: the pixels where either image has alpha > 0\n"
    "  ssim                 mean SSIM of Rec. 709 luminance (Wang et al. 2004, 11x11 Gaussian,\n"
    "                       sigma 1.5, K1 0.01, K2 0.03, L 1)\n"
    "  alpha_rmse           RMSE of alpha\n"
    "  silhouette_mismatch  pixels covered (alpha >= 0.5) in exactly one image\n"
    "  hole_pixels          pixels covered in REFERENCE but not in IMAGE\n"
    "With --by-alpha, the colour and alpha errors apart for three classes of REFERENCE's pixels:\n"
    "opaque (alpha 1: an opaque layer, or every ray of the pixel, ended on a surface),\n"
    "translucent (0 < alpha < 1: only translucent layers, or a partly covered silhouette pixel)\n"
    "and empty (alpha 0): pixels, rgb_rmse, psnr and alpha_rmse of each.";

// The errors over one class of the reference's pixels.
struct ClassErrors {
    long long pixels = 0;
    double rgb_sq = 0, alpha_sq = 0;
    double rgbRmse() const { return pixels ? std::sqrt(rgb_sq / (3.0 * double(pixels))) : 0.0; }
    double alphaRmse() const { return pixels ? std::sqrt(alpha_sq / double(pixels)) : 0.0; }
};

constexpr const char* kAlphaClasses[3] = {"opaque", "translucent", "empty"};

// Index 0: reference alpha 1, 1: in (0, 1), 2: 0; alpha within a float rounding of 1 counts as 1
// (k x k rays that all hit sum to 1 up to rounding).
std::array<ClassErrors, 3> errorsByAlpha(const isoplane::Image& ref, const isoplane::Image& img) {
    std::array<ClassErrors, 3> out;
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const float *a = ref.pixel(x, y), *b = img.pixel(x, y);
            ClassErrors& e = out[a[3] >= 1 - 1e-6f ? 0 : a[3] > 0 ? 1 : 2];
            ++e.pixels;
            for (int c = 0; c < 3; ++c) e.rgb_sq += double(a[c] - b[c]) * double(a[c] - b[c]);
            e.alpha_sq += double(a[3] - b[3]) * double(a[3] - b[3]);
        }
    return out;
}

std::string byAlphaJson(const std::array<ClassErrors, 3>& classes) {
    using namespace isoplane;
    json::Object all(json::Spacing::Compact);
    for (int k = 0; k < 3; ++k) {
        json::Object o(json::Spacing::Compact);
        const double psnr = psnrFromRmse(classes[size_t(k)].rgbRmse());
        o.add("pixels", classes[size_t(k)].pixels).add("rgb_rmse", classes[size_t(k)].rgbRmse(), "%.9g");
        if (std::isfinite(psnr)) o.add("psnr", psnr, "%.9g");
        else o.addJson("psnr", "null");
        o.add("alpha_rmse", classes[size_t(k)].alphaRmse(), "%.9g");
        all.addJson(kAlphaClasses[k], o.text());
    }
    return all.text();
}

void printByAlpha(const std::array<ClassErrors, 3>& classes) {
    for (int k = 0; k < 3; ++k) {
        const ClassErrors& e = classes[size_t(k)];
        std::printf("%-12s %lld pixels: rgb_rmse %.6g (%.4f dB), alpha_rmse %.6g\n", kAlphaClasses[k], e.pixels,
                    e.rgbRmse(), isoplane::psnrFromRmse(e.rgbRmse()), e.alphaRmse());
    }
}

void printText(const isoplane::ImageMetrics& m) {
    std::printf("size                 %d x %d\n", m.width, m.height);
    std::printf("rgb_rmse             %.6g\n", m.rgb_rmse);
    if (std::isfinite(m.psnr)) std::printf("psnr                 %.4f dB\n", m.psnr);
    else std::printf("psnr                 inf (identical colour)\n");
    std::printf("rgb_rmse_covered     %.6g over %lld pixels\n", m.rgb_rmse_covered, static_cast<long long>(m.covered_any));
    if (std::isfinite(m.psnr_covered)) std::printf("psnr_covered         %.4f dB\n", m.psnr_covered);
    else std::printf("psnr_covered         inf (identical colour)\n");
    std::printf("ssim                 %.6f\n", m.ssim);
    std::printf("alpha_rmse           %.6g\n", m.alpha_rmse);
    std::printf("silhouette_mismatch  %lld\n", static_cast<long long>(m.silhouette_mismatch));
    std::printf("hole_pixels          %lld\n", static_cast<long long>(m.hole_pixels));
    std::printf("covered              %lld reference, %lld image\n", static_cast<long long>(m.covered_reference),
                static_cast<long long>(m.covered_test));
}

int run(int argc, char** argv) {
    using namespace isoplane;
    std::string paths[2], diff_path;
    bool json = false, by_alpha = false;
    double gain = 4.0;
    cli::Parser p("isocompare", "isocompare REFERENCE IMAGE [--json] [--by-alpha] [--diff OUT.png] [--diff-gain G]", kMetrics);
    p.positional("REFERENCE", &paths[0])
        .positional("IMAGE", &paths[1])
        .flag("--json", "print one JSON object instead of text", &json)
        .flag("--by-alpha", "also the errors per class of the reference's alpha (opaque, translucent, empty)", &by_alpha)
        .text("--diff", "OUT.png", "write min(1, G*|A-B|) per channel; holes magenta, extra pixels cyan", &diff_path)
        .positive("--diff-gain", "G", "the gain G of --diff, above 0 (default 4)", &gain);
    if (!p.parse(argc, argv)) return 0;
    cli::refuseOutputsOverInputs({{paths[0], "REFERENCE"}, {paths[1], "IMAGE"}}, {{diff_path, "--diff"}});
    const Image ref = readImage(paths[0]);
    const Image img = readImage(paths[1]);
    if (ref.width != img.width || ref.height != img.height) {
        throw Error("The images differ in size: reference '" + paths[0] + "' is " + std::to_string(ref.width) + "x" +
                    std::to_string(ref.height) + ", '" + paths[1] + "' is " + std::to_string(img.width) + "x" +
                    std::to_string(img.height) + ".");
    }
    const ImageMetrics m = compareImages(ref, img);
    if (!diff_path.empty()) writePng(diff_path, differenceImage(ref, img, gain), 8);
    if (json) {
        std::string text = metricsJson(m);
        if (by_alpha) text = text.substr(0, text.size() - 1) + ",\"by_alpha\":" + byAlphaJson(errorsByAlpha(ref, img)) + "}";
        std::printf("%s\n", text.c_str());
    } else {
        printText(m);
        if (by_alpha) printByAlpha(errorsByAlpha(ref, img));
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return isoplane::cli::runTool("isocompare", argc, argv, run); }
