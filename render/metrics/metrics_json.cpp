// SPDX-License-Identifier: BSD-3-Clause
// JSON form of ImageMetrics, for isocompare --json and the benchmarks' JSON lines.
#include "common/json.h"
#include "render/metrics/metrics.h"

namespace isoplane {

std::string metricsJson(const ImageMetrics& m) {
    const char* const real = "%.9g";
    json::Object o(json::Spacing::Compact);
    o.add("width", m.width)
        .add("height", m.height)
        .add("rgb_rmse", m.rgb_rmse, real)
        .add("psnr", m.psnr, real)
        .add("rgb_rmse_covered", m.rgb_rmse_covered, real)
        .add("psnr_covered", m.psnr_covered, real)
        .add("covered_any", (long long)m.covered_any)
        .add("ssim", m.ssim, real)
        .add("alpha_rmse", m.alpha_rmse, real)
        .add("silhouette_mismatch", (long long)m.silhouette_mismatch)
        .add("hole_pixels", (long long)m.hole_pixels)
        .add("covered_reference", (long long)m.covered_reference)
        .add("covered_test", (long long)m.covered_test);
    return o.text();
}

}  // namespace isoplane
