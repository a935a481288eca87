// isocompare: image metrics of an image against a reference (docs/reference.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "formats/image/image_io.h"
#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

namespace {

const char* kUsage =
    "usage: isocompare REFERENCE IMAGE [--json] [--diff OUT.png] [--diff-gain G]\n"
    "\n"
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
    "--json          print one JSON object instead of text\n"
    "--diff OUT.png  write min(1, G*|A-B|) per channel; holes magenta, extra pixels cyan\n"
    "--diff-gain G   the gain G of --diff (default 4)\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace isoplane;
    std::string paths[2], diff_path;
    int npaths = 0;
    bool json = false;
    double gain = 4.0;
    try {
        for (int i = 1; i < argc; ++i) {
            std::string a = argv[i];
            if (a == "--help" || a == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (a == "--json") {
                json = true;
            } else if (a == "--diff" || a == "--diff-gain") {
                if (i + 1 >= argc) throw Error("Option " + a + " needs a value.");
                std::string v = argv[++i];
                if (a == "--diff") {
                    diff_path = v;
                } else {
                    char* end = nullptr;
                    gain = std::strtod(v.c_str(), &end);
                    if (end == v.c_str() || *end || !std::isfinite(gain) || gain <= 0) {
                        throw Error("Option --diff-gain needs a positive number, not '" + v + "'.");
                    }
                }
            } else if (!a.empty() && a[0] == '-') {
                throw Error("Unknown option '" + a + "' (see --help).");
            } else if (npaths < 2) {
                paths[npaths++] = a;
            } else {
                throw Error("Too many arguments: expected two images (see --help).");
            }
        }
        if (npaths != 2) throw Error("Expected two images, the reference and the image to compare (see --help).");
        Image ref = readImage(paths[0]);
        Image img = readImage(paths[1]);
        if (ref.width != img.width || ref.height != img.height) {
            throw Error("The images differ in size: reference '" + paths[0] + "' is " +
                        std::to_string(ref.width) + "x" + std::to_string(ref.height) + ", '" + paths[1] +
                        "' is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ".");
        }
        ImageMetrics m = compareImages(ref, img);
        if (!diff_path.empty()) writePng(diff_path, differenceImage(ref, img, gain), 8);
        if (json) {
            std::printf("%s\n", metricsJson(m).c_str());
        } else {
            std::printf("size                 %d x %d\n", m.width, m.height);
            std::printf("rgb_rmse             %.6g\n", m.rgb_rmse);
            if (std::isfinite(m.psnr)) {
                std::printf("psnr                 %.4f dB\n", m.psnr);
            } else {
                std::printf("psnr                 inf (identical colour)\n");
            }
            std::printf("rgb_rmse_covered     %.6g over %lld pixels\n", m.rgb_rmse_covered,
                        static_cast<long long>(m.covered_any));
            if (std::isfinite(m.psnr_covered)) {
                std::printf("psnr_covered         %.4f dB\n", m.psnr_covered);
            } else {
                std::printf("psnr_covered         inf (identical colour)\n");
            }
            std::printf("ssim                 %.6f\n", m.ssim);
            std::printf("alpha_rmse           %.6g\n", m.alpha_rmse);
            std::printf("silhouette_mismatch  %lld\n", static_cast<long long>(m.silhouette_mismatch));
            std::printf("hole_pixels          %lld\n", static_cast<long long>(m.hole_pixels));
            std::printf("covered              %lld reference, %lld image\n",
                        static_cast<long long>(m.covered_reference), static_cast<long long>(m.covered_test));
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isocompare: %s\n", e.what());
        return 1;
    }
}
