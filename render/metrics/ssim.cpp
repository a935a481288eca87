// SPDX-License-Identifier: BSD-3-Clause
// Structural similarity (Wang, Bovik, Sheikh, Simoncelli 2004, eq. 13 with the paper's constants),
// on luminance, with the 11 x 11 circular-symmetric Gaussian window (sigma 1.5) normalised to unit
// sum, evaluated at every position where the window fits inside the image. The window is separable,
// so the five local moments are filtered by rows and then by columns.
#include <algorithm>
#include <cmath>
#include <vector>

#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

std::vector<double> gaussianTaps(int n) {
    std::vector<double> w(static_cast<size_t>(n));
    double centre = 0.5 * (n - 1), sum = 0;
    for (int i = 0; i < n; ++i) {
        w[size_t(i)] = std::exp(-(i - centre) * (i - centre) / (2 * kSsimSigma * kSsimSigma));
        sum += w[size_t(i)];
    }
    for (double& x : w) x /= sum;
    return w;
}

// "Valid" separable filtering of a w x h field: (w - nx + 1) x (h - ny + 1) outputs.
std::vector<double> filterValid(const std::vector<double>& f, int w, int h, const std::vector<double>& tx,
                                const std::vector<double>& ty) {
    const int nx = int(tx.size()), ny = int(ty.size());
    const int ow = w - nx + 1, oh = h - ny + 1;
    std::vector<double> rows(size_t(ow) * size_t(h));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < nx; ++k) s += tx[size_t(k)] * f[size_t(y) * size_t(w) + size_t(x + k)];
            rows[size_t(y) * size_t(ow) + size_t(x)] = s;
        }
    }
    std::vector<double> out(size_t(ow) * size_t(oh));
    for (int y = 0; y < oh; ++y) {
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int k = 0; k < ny; ++k) s += ty[size_t(k)] * rows[size_t(y + k) * size_t(ow) + size_t(x)];
            out[size_t(y) * size_t(ow) + size_t(x)] = s;
        }
    }
    return out;
}

}  // namespace

double ssimLuminance(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.width <= 0 || a.height <= 0) {
        throw Error("Cannot compute SSIM of images of different sizes: " + std::to_string(a.width) + "x" +
                    std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                    std::to_string(b.height) + ".");
    }
    const int w = a.width, h = a.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<double> x(n), y(n), xx(n), yy(n), xy(n);
    for (size_t i = 0; i < n; ++i) {
        x[i] = luminance(&a.rgba[i * 4]);
        y[i] = luminance(&b.rgba[i * 4]);
        xx[i] = x[i] * x[i];
        yy[i] = y[i] * y[i];
        xy[i] = x[i] * y[i];
    }
    const std::vector<double> tx = gaussianTaps(std::min(kSsimWindow, w));
    const std::vector<double> ty = gaussianTaps(std::min(kSsimWindow, h));
    const std::vector<double> mx = filterValid(x, w, h, tx, ty), my = filterValid(y, w, h, tx, ty);
    const std::vector<double> sxx = filterValid(xx, w, h, tx, ty), syy = filterValid(yy, w, h, tx, ty);
    const std::vector<double> sxy = filterValid(xy, w, h, tx, ty);
    const double c1 = (kSsimK1 * kSsimDynamicRange) * (kSsimK1 * kSsimDynamicRange);
    const double c2 = (kSsimK2 * kSsimDynamicRange) * (kSsimK2 * kSsimDynamicRange);
    double sum = 0;
    for (size_t i = 0; i < mx.size(); ++i) {
        double mu_x = mx[i], mu_y = my[i];
        double var_x = sxx[i] - mu_x * mu_x, var_y = syy[i] - mu_y * mu_y, cov = sxy[i] - mu_x * mu_y;
        sum += ((2 * mu_x * mu_y + c1) * (2 * cov + c2)) /
               ((mu_x * mu_x + mu_y * mu_y + c1) * (var_x + var_y + c2));
    }
    return sum / double(mx.size());
}

}  // namespace isoplane
