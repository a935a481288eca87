// SPDX-License-Identifier: BSD-3-Clause
// JSON form of ImageMetrics, for isocompare --json and the benchmarks' JSON lines.
#include <cmath>
#include <cstdio>

#include "render/metrics/metrics.h"

namespace isoplane {
namespace {

std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

}  // namespace

std::string metricsJson(const ImageMetrics& m) {
    return "{\"width\":" + std::to_string(m.width) + ",\"height\":" + std::to_string(m.height) +
           ",\"rgb_rmse\":" + number(m.rgb_rmse) + ",\"psnr\":" + number(m.psnr) +
           ",\"rgb_rmse_covered\":" + number(m.rgb_rmse_covered) + ",\"psnr_covered\":" + number(m.psnr_covered) +
           ",\"covered_any\":" + std::to_string(m.covered_any) +
           ",\"ssim\":" + number(m.ssim) + ",\"alpha_rmse\":" + number(m.alpha_rmse) +
           ",\"silhouette_mismatch\":" + std::to_string(m.silhouette_mismatch) +
           ",\"hole_pixels\":" + std::to_string(m.hole_pixels) +
           ",\"covered_reference\":" + std::to_string(m.covered_reference) +
           ",\"covered_test\":" + std::to_string(m.covered_test) + "}";
}

}  // namespace isoplane
