// SPDX-License-Identifier: BSD-3-Clause
// Float against double, and the integer types against float: the same samples
// stored in different scalar types must give the same image. Integer-valued samples are exact in
// every type, so the images must be bit-identical; samples that float32 rounds differ only where
// the rounding moves a quantized value across a rounding boundary, within the stated tolerance.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "tests/hardcases/hardcase_support.h"

using namespace isoplane;
using namespace isoplane_hard;

TEST_CASE("integer samples give identical images as uint8, int16, float32 and float64", "[hardcases][precision]") {
    const size_t n = 56;
    auto f = [n](size_t x, size_t y, size_t z) {
        return std::fmin(255.0, std::fmax(0.0, std::round(sphereField({double(x), double(y), double(z)}, n))));
    };
    OwnedVolume u8 = makeVolume<uint8_t>({n, n, n}, f, ScalarType::UInt8);
    OwnedVolume i16 = makeVolume<int16_t>({n, n, n}, f, ScalarType::Int16);
    OwnedVolume f32 = makeVolume<float>({n, n, n}, f, ScalarType::Float32);
    OwnedVolume f64 = makeVolume<double>({n, n, n}, f, ScalarType::Float64);
    Renderer ru(u8.volume), ri(i16.volume), rf(f32.volume), rd(f64.volume);
    for (int r : {4, 8})
        for (QuantMode q : kQuantModes)
            for (double iso : {127.5, 100.0}) {
                RenderOptions o = renderOptions(iso, q, 40, 25);
                RenderStats su, sd;
                const Image a = ru.render(table(r, Method::EdgeCrossings), o, &su);
                const Image b = ri.render(table(r, Method::EdgeCrossings), o);
                const Image c = rf.render(table(r, Method::EdgeCrossings), o);
                const Image d = rd.render(table(r, Method::EdgeCrossings), o, &sd);
                INFO("r " << r << " " << quantModeName(q) << " iso " << iso);
                checkImage(a, "uint8");
                checkImage(d, "float64");
                CHECK(su.surface_cells == sd.surface_cells);
                CHECK(a.rgba == b.rgba);
                CHECK(a.rgba == c.rgba);
                CHECK(c.rgba == d.rgba);
            }
}

TEST_CASE("unrounded samples: float32 renders the float64 image within tolerance", "[hardcases][precision]") {
    // The sphere field without rounding; float32 keeps about 7 digits of values up to 255, i.e.
    // errors near 1e-5 data units, far below a quantization step (32 units per voxel here), so only
    // the few samples within ~1e-5 of a rounding boundary of the quantizer can change their tuple.
    // Tolerance: at most 0.2 % of the pixels differ by more than 1e-6, and PSNR >= 50 dB.
    const size_t n = 56;
    auto f = [n](size_t x, size_t y, size_t z) {
        return std::fmin(255.0, std::fmax(0.0, sphereField({double(x), double(y), double(z)}, n)));
    };
    OwnedVolume f32 = makeVolume<float>({n, n, n}, f, ScalarType::Float32);
    OwnedVolume f64 = makeVolume<double>({n, n, n}, f, ScalarType::Float64);
    Renderer rf(f32.volume), rd(f64.volume);
    for (int r : {4, 8, 10})
        for (QuantMode q : kQuantModes) {
            RenderOptions o = renderOptions(127.5, q, 40, 25);
            RenderStats sf, sd;
            const Image a = rf.render(table(r, Method::EdgeCrossings), o, &sf);
            const Image b = rd.render(table(r, Method::EdgeCrossings), o, &sd);
            INFO("r " << r << " " << quantModeName(q));
            checkImage(a, "float32");
            checkImage(b, "float64");
            CHECK(sf.surface_cells == sd.surface_cells);
            size_t differ = 0;
            for (size_t i = 0; i < a.rgba.size(); i += 4) {
                bool d = false;
                for (int c = 0; c < 4; ++c) d = d || std::fabs(a.rgba[i + c] - b.rgba[i + c]) > 1e-6f;
                differ += d ? 1 : 0;
            }
            const ImageMetrics m = compareImages(b, a);
            std::printf("float32 vs float64 r %d %s: %zu pixels differ, psnr %.1f\n", r, quantModeName(q), differ,
                        m.psnr);
            CHECK(double(differ) <= 0.002 * double(a.width) * double(a.height));
            CHECK(m.psnr >= 50.0);
        }
}
