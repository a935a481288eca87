// SPDX-License-Identifier: BSD-3-Clause
// Image metrics for comparing a rendered image against the reference (docs/design/reference.md has the
// definitions). Every function takes premultiplied float RGBA images (formats/image/image.h) of
// the same size; the first argument is the reference. Colour metrics use the premultiplied
// colour, i.e. the image composited over black, so a pixel's coverage error shows in its colour
// error too.
#pragma once

#include <cstdint>
#include <string>

#include "formats/image/image.h"

namespace isoplane {

// A pixel is "covered" when its alpha is at least this: half of the pixel's area, the threshold
// that makes a covered/uncovered decision on a partly covered silhouette pixel a coin toss.
constexpr double kCoveredAlpha = 0.5;

// SSIM constants of Wang, Bovik, Sheikh and Simoncelli, "Image quality assessment: from error
// visibility to structural similarity", IEEE TIP 13(4), 2004.
constexpr double kSsimK1 = 0.01;
constexpr double kSsimK2 = 0.03;
constexpr double kSsimDynamicRange = 1.0;  // L: values are in [0, 1]
constexpr int kSsimWindow = 11;            // 11 x 11 Gaussian window ...
constexpr double kSsimSigma = 1.5;         // ... with standard deviation 1.5 pixels

struct ImageMetrics {
    int width = 0, height = 0;
    double rgb_rmse = 0;   // over all pixels and the three colour channels
    double psnr = 0;       // dB, peak 1.0; +infinity for identical colour
    // The same over the pixels where either image has alpha > 0 only: the background both
    // renderers get right for free would otherwise dilute the error of a small object.
    double rgb_rmse_covered = 0;  // 0 when no pixel is covered in either image
    double psnr_covered = 0;      // +infinity for identical colour (or no covered pixel)
    int64_t covered_any = 0;      // the pixels rgb_rmse_covered averages over
    double ssim = 1;       // mean SSIM of the Rec. 709 luminance
    double alpha_rmse = 0;
    int64_t silhouette_mismatch = 0;  // covered in exactly one of the two images
    int64_t hole_pixels = 0;          // covered in the reference, not in the test image
    int64_t covered_reference = 0;
    int64_t covered_test = 0;
};

// Throws isoplane::Error when the images differ in size or are empty.
ImageMetrics compareImages(const Image& reference, const Image& test);

// The parts, for callers that need one number (same preconditions as compareImages).
double rgbRmse(const Image& a, const Image& b);
double alphaRmse(const Image& a, const Image& b);
double psnrFromRmse(double rmse);  // 20 log10(1 / rmse); +infinity when rmse == 0
// rgbRmse over the pixels where either image has alpha > 0; *pixels (optional) receives their count.
double rgbRmseCovered(const Image& a, const Image& b, int64_t* pixels = nullptr);
// Mean of the SSIM map over every window position that lies inside the image ("valid"
// filtering, as in Wang et al.'s reference code, without its automatic downsampling). A side
// shorter than 11 pixels uses a window as long as that side, with the same sigma.
double ssimLuminance(const Image& a, const Image& b);
double luminance(const float* rgba);  // 0.2126 R + 0.7152 G + 0.0722 B

// A picture of the differences, opaque: each colour channel is min(1, gain * |A - B|) on black;
// reference-only covered pixels (holes) are magenta (1, 0, 1), test-only ones cyan (0, 1, 1).
Image differenceImage(const Image& reference, const Image& test, double gain = 4.0);

// One JSON object (no trailing newline) with the keys width, height, rgb_rmse, psnr,
// rgb_rmse_covered, psnr_covered, covered_any, ssim, alpha_rmse, silhouette_mismatch, hole_pixels,
// covered_reference, covered_test. An infinite PSNR is written as null, since JSON has no infinity.
std::string metricsJson(const ImageMetrics& m);

}  // namespace isoplane
