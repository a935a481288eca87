// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the hard-case suite (see hardcase_support.h).
#include "tests/hardcases/hardcase_support.h"

#include <catch2/catch.hpp>

#include <cmath>

#include "tests/render/test_tables.h"

using namespace isoplane;

namespace isoplane_hard {

const Table& table(int r, Method method) { return testTable(r, method); }

template <class T>
OwnedVolume makeVolume(std::array<size_t, 3> dims, const std::function<double(size_t, size_t, size_t)>& f,
                       ScalarType type, std::array<double, 3> spacing) {
    OwnedVolume out;
    out.bytes = std::make_shared<std::vector<unsigned char>>(dims[0] * dims[1] * dims[2] * sizeof(T));
    T* p = reinterpret_cast<T*>(out.bytes->data());
    for (size_t z = 0; z < dims[2]; ++z)
        for (size_t y = 0; y < dims[1]; ++y)
            for (size_t x = 0; x < dims[0]; ++x) p[x + dims[0] * (y + dims[1] * z)] = T(f(x, y, z));
    out.volume.dims = dims;
    out.volume.spacing = spacing;
    out.volume.type = type;
    out.volume.data = out.bytes->data();
    out.volume.owner = out.bytes;
    out.volume.source = "hard-case volume";
    return out;
}
template OwnedVolume makeVolume<uint8_t>(std::array<size_t, 3>, const std::function<double(size_t, size_t, size_t)>&,
                                         ScalarType, std::array<double, 3>);
template OwnedVolume makeVolume<int16_t>(std::array<size_t, 3>, const std::function<double(size_t, size_t, size_t)>&,
                                         ScalarType, std::array<double, 3>);
template OwnedVolume makeVolume<float>(std::array<size_t, 3>, const std::function<double(size_t, size_t, size_t)>&,
                                       ScalarType, std::array<double, 3>);
template OwnedVolume makeVolume<double>(std::array<size_t, 3>, const std::function<double(size_t, size_t, size_t)>&,
                                        ScalarType, std::array<double, 3>);

size_t checkImage(const Image& image, const std::string& what) {
    size_t bad = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        const float a = image.rgba[i + 3];
        bool ok = std::isfinite(a) && a >= 0.0f && a <= 1.0f;
        for (int c = 0; c < 3; ++c) {
            const float v = image.rgba[i + c];
            ok = ok && std::isfinite(v) && v >= 0.0f && v <= a + 1e-6f;
        }
        bad += ok ? 0 : 1;
    }
    INFO(what << ": " << bad << " pixels with a non-finite or out-of-range sample");
    CHECK(bad == 0);
    CHECK(image.width > 0);
    CHECK(image.rgba.size() == size_t(image.width) * size_t(image.height) * 4);
    return bad;
}

uint64_t countSurfaceCells(const Volume& v, double iso) {
    uint64_t n = 0;
    for (size_t z = 0; z + 1 < v.dims[2]; ++z)
        for (size_t y = 0; y + 1 < v.dims[1]; ++y)
            for (size_t x = 0; x + 1 < v.dims[0]; ++x) {
                double lo = HUGE_VAL, hi = -HUGE_VAL;
                for (int i = 0; i < 8; ++i) {
                    const double s = v.value(x + ((i >> 2) & 1), y + ((i >> 1) & 1), z + (i & 1));
                    lo = std::fmin(lo, s);
                    hi = std::fmax(hi, s);
                }
                n += (lo <= iso && iso < hi) ? 1 : 0;
            }
    return n;
}

RenderOptions renderOptions(double iso, QuantMode quant, double az, double el) {
    RenderOptions o;
    o.iso = iso;
    o.quant = quant;
    o.view.azimuth_deg = az;
    o.view.elevation_deg = el;
    o.threads = 2;
    return o;
}

}  // namespace isoplane_hard
