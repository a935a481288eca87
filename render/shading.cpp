// SPDX-License-Identifier: BSD-3-Clause
// Blinn-Phong shading (the lighting model behind the intensity table of paper section 4.2): an
// ambient term, and per directional light a Lambertian diffuse term and a specular highlight
// around the half vector between the light and the eye.
#include "render/shading.h"

#include <algorithm>
#include <cmath>

namespace isoplane {
namespace {

// x^e; integer exponents (the usual shininess) by repeated squaring, which is exact enough and
// several times faster than pow() in the intensity table's inner loop.
double power(double x, double e) {
    if (e >= 0 && e <= 1024 && e == std::floor(e)) {
        double result = 1, base = x;
        for (unsigned n = unsigned(e); n; n >>= 1, base *= base)
            if (n & 1) result *= base;
        return result;
    }
    return std::pow(x, e);
}

}  // namespace

std::array<double, 3> shade(const Lighting& lighting, const std::array<double, 3>& n,
                            const std::array<double, 3>& d) {
    const std::array<double, 3> to_eye{-d[0], -d[1], -d[2]};
    std::array<double, 3> out;
    for (int c = 0; c < 3; ++c) out[c] = lighting.ambient * lighting.surface[c];
    for (const DirectionalLight& light : lighting.lights) {
        const std::array<double, 3> l = light.headlight ? to_eye : light.to_light;
        double ndotl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
        if (!(ndotl > 0)) continue;  // the light is behind the surface: no diffuse, no highlight
        std::array<double, 3> h{l[0] + to_eye[0], l[1] + to_eye[1], l[2] + to_eye[2]};
        double hlen = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        double spec = 0;
        if (hlen > 0) {
            double ndoth = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hlen;
            if (ndoth > 0) spec = lighting.specular * power(ndoth, lighting.shininess);
        }
        for (int c = 0; c < 3; ++c)
            out[c] += light.color[c] * (lighting.diffuse * ndotl * lighting.surface[c] + spec);
    }
    for (double& c : out) c = std::clamp(c, 0.0, 1.0);
    return out;
}

bool sameLighting(const Lighting& a, const Lighting& b) {
    if (a.surface != b.surface || a.ambient != b.ambient || a.diffuse != b.diffuse || a.specular != b.specular ||
        a.shininess != b.shininess || a.lights.size() != b.lights.size())
        return false;
    for (size_t i = 0; i < a.lights.size(); ++i)
        if (a.lights[i].to_light != b.lights[i].to_light || a.lights[i].color != b.lights[i].color ||
            a.lights[i].headlight != b.lights[i].headlight)
            return false;
    return true;
}

}  // namespace isoplane
