// SPDX-License-Identifier: BSD-3-Clause
// Per-pixel error metrics: RMSE of colour and alpha, PSNR and the coverage counts.
#include <cmath>
#include <limits>

#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

void requireSameSize(const Image& a, const Image& b) {
    if (a.width <= 0 || a.height <= 0 || a.rgba.size() != size_t(a.width) * size_t(a.height) * 4 ||
        b.rgba.size() != size_t(b.width) * size_t(b.height) * 4) {
        throw Error("Cannot compare images: an image is empty or its pixel buffer does not match its size.");
    }
    if (a.width != b.width || a.height != b.height) {
        throw Error("Cannot compare images of different sizes: the reference is " +
                    std::to_string(a.width) + "x" + std::to_string(a.height) + ", the other " +
                    std::to_string(b.width) + "x" + std::to_string(b.height) + ".");
    }
}

double channelRmse(const Image& a, const Image& b, int first, int count) {
    requireSameSize(a, b);
    double sum = 0;
    const size_t n = size_t(a.width) * size_t(a.height);
    for (size_t i = 0; i < n; ++i) {
        for (int c = first; c < first + count; ++c) {
            double e = double(a.rgba[i * 4 + size_t(c)]) - double(b.rgba[i * 4 + size_t(c)]);
            sum += e * e;
        }
    }
    return std::sqrt(sum / (double(n) * count));
}

}  // namespace

double rgbRmse(const Image& a, const Image& b) { return channelRmse(a, b, 0, 3); }
double alphaRmse(const Image& a, const Image& b) { return channelRmse(a, b, 3, 1); }

double rgbRmseCovered(const Image& a, const Image& b, int64_t* pixels) {
    requireSameSize(a, b);
    double sum = 0;
    int64_t count = 0;
    const size_t n = size_t(a.width) * size_t(a.height);
    for (size_t i = 0; i < n; ++i) {
        if (!(a.rgba[i * 4 + 3] > 0) && !(b.rgba[i * 4 + 3] > 0)) continue;
        ++count;
        for (int c = 0; c < 3; ++c) {
            double e = double(a.rgba[i * 4 + size_t(c)]) - double(b.rgba[i * 4 + size_t(c)]);
            sum += e * e;
        }
    }
    if (pixels) *pixels = count;
    return count > 0 ? std::sqrt(sum / (double(count) * 3)) : 0.0;
}

double psnrFromRmse(double rmse) {
    if (rmse <= 0) return std::numeric_limits<double>::infinity();
    return -20.0 * std::log10(rmse);
}

double luminance(const float* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

ImageMetrics compareImages(const Image& reference, const Image& test) {
    requireSameSize(reference, test);
    ImageMetrics m;
    m.width = reference.width;
    m.height = reference.height;
    m.rgb_rmse = rgbRmse(reference, test);
    m.psnr = psnrFromRmse(m.rgb_rmse);
    m.rgb_rmse_covered = rgbRmseCovered(reference, test, &m.covered_any);
    m.psnr_covered = psnrFromRmse(m.rgb_rmse_covered);
    m.alpha_rmse = alphaRmse(reference, test);
    m.ssim = ssimLuminance(reference, test);
    const size_t n = size_t(m.width) * size_t(m.height);
    for (size_t i = 0; i < n; ++i) {
        bool in_ref = reference.rgba[i * 4 + 3] >= kCoveredAlpha;
        bool in_test = test.rgba[i * 4 + 3] >= kCoveredAlpha;
        m.covered_reference += in_ref;
        m.covered_test += in_test;
        m.silhouette_mismatch += in_ref != in_test;
        m.hole_pixels += in_ref && !in_test;
    }
    return m;
}

}  // namespace isoplane
