// SPDX-License-Identifier: BSD-3-Clause
// The lighting model shared by isorender's intensity table (paper section 4.2) and the reference
// ray caster: Blinn-Phong with ambient, diffuse and specular terms and directional lights.
#pragma once

#include <array>
#include <vector>

namespace isoplane {

struct DirectionalLight {
    std::array<double, 3> to_light{0, 0, 1};  // unit vector from the surface towards the light
    std::array<double, 3> color{1, 1, 1};
    bool headlight = false;                   // to_light = -d, whatever the view
};

struct Lighting {
    std::array<double, 3> surface{0.90, 0.86, 0.78};
    double ambient = 0.12;
    double diffuse = 0.78;
    double specular = 0.25;
    double shininess = 24.0;
    // One white headlight, copied from whiteHeadlight() rather than given as an initializer list:
    // GCC 12 falsely warns (-Wmaybe-uninitialized) about the list wherever this constructor is
    // inlined.
    std::vector<DirectionalLight> lights = std::vector<DirectionalLight>(1, whiteHeadlight());

    static DirectionalLight whiteHeadlight() {
        DirectionalLight light;
        light.headlight = true;
        return light;
    }
};

// Whether two lightings shade every normal alike (every field equal).
bool sameLighting(const Lighting& a, const Lighting& b);

// Colour reflected towards the eye by a surface with outward unit normal n (pointing towards the
// viewer for a front face) seen along view direction d (eye -> scene); each channel in [0, 1].
std::array<double, 3> shade(const Lighting& lighting, const std::array<double, 3>& n,
                            const std::array<double, 3>& d);

}  // namespace isoplane
