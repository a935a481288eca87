// SPDX-License-Identifier: BSD-3-Clause
// Built-in test volumes (builtin:NAME[:N], no file needed) and the analytic fields they sample, for demos, tests
// and an analytic reference renderer.
#pragma once

#include "formats/volume/volume.h"

#include <array>
#include <cstddef>
#include <string>

namespace isoplane {

// The test sphere of the paper's Figure 5 (section 5.1): "a 256^3 volume ... a 'spherical'
// isosurface, of radius 120, at a level of 127.5 ... a linear ramp [from 0 to 255] over a
// distance of eight voxels". With c = (n-1)/2 on each axis and R = 0.47 n (120.32 at n = 256,
// the paper's 120, and the radius the VTK peer figures in shared/notes/vtk-peer.md use):
//   sphereField(p, n) = 127.5 - (|p - c| - R) * 255 / 8
// Values DECREASE outward: the inside is bright (255), like material in CT, so the gradient, and
// the isoplane normal, points inward. The field is unclamped and unrounded; its 127.5 level set
// is exactly the sphere |p - c| = R.
double sphereField(const std::array<double, 3>& p, size_t n);
// Gradient of sphereField: -(255/8) (p - c)/|p - c|; zero at the centre.
std::array<double, 3> sphereGradient(const std::array<double, 3>& p, size_t n);
constexpr double kSphereLevel = 127.5;
double sphereRadius(size_t n);  // 0.47 n

// uint8 n^3 samples v = clamp(round(sphereField(p, n)), 0, 255) (std::round: halves away from
// zero) at the integer points p, spacing 1; owns its heap buffer. Built at memory speed: only the
// samples within the ramp's shell are computed, the rest filled as 0 or 255. n >= 2.
Volume makeSphereVolume(size_t n = 256);
// The planes z_first <= z < z_end of makeSphereVolume(n), the same samples, without building the
// rest: dims {n, n, z_end - z_first}.
Volume makeSphereSlab(size_t n, size_t z_first, size_t z_end);

// The Marschner-Lobb test function (Marschner & Lobb, Vis 1994) with alpha = 0.25, f_M = 6:
//   rho(r) = cos(2 pi f_M cos(pi r / 2)),  r = sqrt(x^2 + y^2)
//   f(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho(r))) / (2 (1 + alpha))
// in 0..1 on [-1, 1]^3; the usual level is 0.5.
constexpr double kMarschnerLobbAlpha = 0.25;
constexpr double kMarschnerLobbFM = 6.0;
constexpr double kMarschnerLobbLevel = 0.5;
double marschnerLobb(double x, double y, double z);
std::array<double, 3> marschnerLobbGradient(double x, double y, double z);

// float32 n^3 samples of marschnerLobb at x_i = -1 + 2 i / (n - 1) (same for y, z), spacing 1
// (index space; one sample step is 2/(n-1) in the function's coordinates). n >= 2.
Volume makeMarschnerLobbVolume(size_t n = 64);

// "builtin:sphere[:N]" (default 256) or "builtin:marschner-lobb[:N]" (default 64): false for a
// spec without the "builtin:" prefix, else the built-in's name and size (the default filled in).
// Throws Error on an unknown built-in or a bad N.
bool parseBuiltinSpec(const std::string& spec, std::string* name, size_t* n);

// "builtin:sphere[:N]" (default 256) or "builtin:marschner-lobb[:N]" (default 64) builds that
// volume; any other spec goes to loadVolume. Throws Error on an unknown built-in or a bad N.
Volume loadVolumeOrBuiltin(const std::string& spec, const VolumeLoadOptions& options = {});

}  // namespace isoplane
