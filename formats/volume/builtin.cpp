// SPDX-License-Identifier: BSD-3-Clause
// Built-in volumes: the paper's Figure 5 sphere (section 5.1) and Marschner-Lobb (Vis 1994).
#include "formats/volume/builtin.h"

#include "formats/volume/registry.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace isoplane {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRampSlope = 255.0 / 8.0;  // value change per voxel of distance

// The one expression every sphere sample goes through, so the fast fill and sphereField agree.
inline double sphereValue(double distance, double radius) {
    return 127.5 - (distance - radius) * kRampSlope;
}

inline uint8_t sphereSample(double distance, double radius) {
    const double v = std::round(sphereValue(distance, radius));
    return uint8_t(std::min(255.0, std::max(0.0, v)));
}

void checkSize(size_t n, const char* what) {
    if (n < 2 || n > 4096)
        throw Error(std::string("builtin:") + what + ": size " + std::to_string(n) +
                    " is outside 2..4096.");
}

}  // namespace

double sphereRadius(size_t n) { return 0.47 * double(n); }

double sphereField(const std::array<double, 3>& p, size_t n) {
    const double c = (double(n) - 1) / 2;
    const double d = std::sqrt((p[0] - c) * (p[0] - c) + (p[1] - c) * (p[1] - c) + (p[2] - c) * (p[2] - c));
    return sphereValue(d, sphereRadius(n));
}

std::array<double, 3> sphereGradient(const std::array<double, 3>& p, size_t n) {
    const double c = (double(n) - 1) / 2;
    const double q[3] = {p[0] - c, p[1] - c, p[2] - c};
    const double d = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (d == 0) return {0, 0, 0};
    return {-kRampSlope * q[0] / d, -kRampSlope * q[1] / d, -kRampSlope * q[2] / d};
}

Volume makeSphereVolume(size_t n) { return makeSphereSlab(n, 0, n); }

Volume makeSphereSlab(size_t n, size_t z_first, size_t z_end) {
    checkSize(n, "sphere");
    if (!(z_first < z_end && z_end <= n))
        throw Error("builtin:sphere:" + std::to_string(n) + ": the planes to build lie outside 0.." + std::to_string(n - 1) + ".");
    Volume v;
    v.dims = {n, n, z_end - z_first};
    v.type = ScalarType::UInt8;
    v.source = "builtin:sphere:" + std::to_string(n);
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(uint64_t(n) * n * v.dims[2], v.source);
    uint8_t* out = buffer.get();
    const double c = (double(n) - 1) / 2, radius = sphereRadius(n);
    // Samples rounding to 255 need distance <= R - 127/kRampSlope (3.98); to 0, >= R + 3.98.
    // Margins of 4.5 voxels leave the formula to decide everything near the ramp.
    const double inner = std::max(0.0, radius - 4.5), outer = radius + 4.5;
    for (size_t z = z_first; z < z_end; ++z)
        for (size_t y = 0; y < n; ++y) {
            uint8_t* row = out + n * (y + n * (z - z_first));
            const double dyz2 = (double(y) - c) * (double(y) - c) + (double(z) - c) * (double(z) - c);
            // [o0, o1) holds every x nearer than `outer`, [i0, i1) only x nearer than `inner`;
            // each bound has a voxel of slack against rounding in the square roots.
            const auto index = [n](double x) {
                return size_t(std::min(double(n), std::max(0.0, x)));
            };
            size_t o0 = 0, o1 = 0, i0 = 0, i1 = 0;
            if (dyz2 < outer * outer) {
                const double h = std::sqrt(outer * outer - dyz2);
                o0 = index(std::ceil(c - h) - 1);
                o1 = index(std::floor(c + h) + 2);
            }
            if (dyz2 < inner * inner) {
                const double h = std::sqrt(inner * inner - dyz2);
                i0 = index(std::ceil(c - h) + 1);
                i1 = index(std::floor(c + h));
            }
            if (i1 <= i0) i0 = i1 = o1;
            std::memset(row, 0, o0);
            std::memset(row + o1, 0, n - o1);
            std::memset(row + i0, 255, i1 - i0);
            for (size_t x = o0; x < o1; ++x) {
                if (x == i0) x = i1;
                if (x >= o1) break;
                const double dx = double(x) - c;
                row[x] = sphereSample(std::sqrt(dx * dx + dyz2), radius);
            }
        }
    v.data = out;
    v.owner = buffer;
    return v;
}

namespace {

// f = (axial(z) + radial(x, y)) / (2 (1 + alpha)); split so that the volume can tabulate the
// two terms, with the same operations in the same order as marschnerLobb (identical bits).
inline double mlAxial(double z) { return 1 - std::sin(kPi * z / 2); }
inline double mlRadial(double x, double y) {
    const double r = std::sqrt(x * x + y * y);
    return kMarschnerLobbAlpha * (1 + std::cos(2 * kPi * kMarschnerLobbFM * std::cos(kPi * r / 2)));
}
constexpr double kMlDenominator = 2 * (1 + kMarschnerLobbAlpha);

}  // namespace

double marschnerLobb(double x, double y, double z) {
    return (mlAxial(z) + mlRadial(x, y)) / kMlDenominator;
}

std::array<double, 3> marschnerLobbGradient(double x, double y, double z) {
    const double k = 1 / (2 * (1 + kMarschnerLobbAlpha));
    const double r = std::sqrt(x * x + y * y);
    // d rho / d r = 2 pi f_M (pi/2) sin(pi r / 2) sin(2 pi f_M cos(pi r / 2)); it is O(r) at 0,
    // so (d rho/d r) x / r stays finite and the r = 0 limit is 0.
    double gx = 0, gy = 0;
    if (r > 0) {
        const double drho = 2 * kPi * kMarschnerLobbFM * (kPi / 2) * std::sin(kPi * r / 2) *
                            std::sin(2 * kPi * kMarschnerLobbFM * std::cos(kPi * r / 2));
        gx = k * kMarschnerLobbAlpha * drho * x / r;
        gy = k * kMarschnerLobbAlpha * drho * y / r;
    }
    const double gz = -k * (kPi / 2) * std::cos(kPi * z / 2);
    return {gx, gy, gz};
}

Volume makeMarschnerLobbVolume(size_t n) {
    checkSize(n, "marschner-lobb");
    Volume v;
    v.dims = {n, n, n};
    v.type = ScalarType::Float32;
    v.source = "builtin:marschner-lobb:" + std::to_string(n);
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(uint64_t(n) * n * n * 4, v.source);
    float* out = reinterpret_cast<float*>(buffer.get());
    std::vector<double> coord(n), radial(n * n), axial(n);
    for (size_t i = 0; i < n; ++i) coord[i] = -1 + 2.0 * double(i) / double(n - 1);
    for (size_t y = 0; y < n; ++y)
        for (size_t x = 0; x < n; ++x) radial[x + n * y] = mlRadial(coord[x], coord[y]);
    for (size_t z = 0; z < n; ++z) axial[z] = mlAxial(coord[z]);
    for (size_t z = 0; z < n; ++z)
        for (size_t i = 0; i < n * n; ++i) out[i + n * n * z] = float((axial[z] + radial[i]) / kMlDenominator);
    v.data = out;
    v.owner = buffer;
    return v;
}

bool parseBuiltinSpec(const std::string& spec, std::string* name_out, size_t* n_out) {
    const std::string prefix = "builtin:";
    if (spec.compare(0, prefix.size(), prefix) != 0) return false;
    std::string name = spec.substr(prefix.size());
    size_t n = 0;
    const size_t colon = name.find(':');
    if (colon != std::string::npos) {
        const std::string digits = name.substr(colon + 1);
        name = name.substr(0, colon);
        if (digits.empty() || digits.size() > 5 ||
            digits.find_first_not_of("0123456789") != std::string::npos)
            throw Error(spec + ": the size '" + digits + "' is not a whole number.");
        n = size_t(std::stoul(digits));
        if (n == 0) throw Error(spec + ": the size must be at least 2 (or leave out ':N' for the default).");
    }
    if (name == "sphere") n = n ? n : 256;
    else if (name == "marschner-lobb") n = n ? n : 64;
    else throw Error(spec + ": unknown built-in volume '" + name + "' (built-ins: sphere[:N], marschner-lobb[:N]).");
    *name_out = name;
    *n_out = n;
    return true;
}

Volume loadVolumeOrBuiltin(const std::string& spec, const VolumeLoadOptions& options) {
    return volumeFormatOf(spec, options).load(spec, options);
}

}  // namespace isoplane
