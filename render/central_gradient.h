// The renderer's central-difference normals: at each of a cell's 8 corner samples the central
// difference of the samples along each axis (one-sided on the volume's border), interpolated
// trilinearly at a point of the cell. It is the smooth normal of VTK's contour filters and of
// volume renderers, continuous across cell faces, unlike the cell's own trilinear gradient.
// render/reference/central_gradient.cpp computes the same in double for the reference ray caster;
// tests/render compares the two.
#pragma once

#include <array>
#include <cstddef>

namespace isoplane {

// g: the gradient per index unit at p (cell coordinates in [0, 1]^3) of the cell whose lowest
// corner is sample (x, y, z) of a volume of dims samples (each at least 2; x <= dims[0] - 2, ...).
template <class S>
void centralDifferenceAt(const S* data, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z,
                         const float p[3], float g[3]) {
    const size_t X = dims[0], XY = dims[0] * dims[1];
    if (x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2]) {
        // Away from the border every difference is central: per axis, the 4 rows of 4 samples
        // along it through the cell's corners give both corners' differences of each row.
        // In double for every sample type, so that the same values give the same normal whatever
        // their type (integer-valued samples render alike as uint8, int16, float32 and float64).
        using D = double;
        const S* base = data + x + X * y + XY * z;
        const size_t stride[3] = {1, X, XY};
        float out[3];
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;  // the other two axes
            const size_t sa = stride[a], sb = stride[b], sc = stride[c];
            D acc = 0;
            for (int jb = 0; jb < 2; ++jb)
                for (int jc = 0; jc < 2; ++jc) {
                    const S* row = base + size_t(jb) * sb + size_t(jc) * sc;
                    const D near = D(row[sa]) - D(row[0 - sa]);  // the corner at 0
                    const D far = D(row[2 * sa]) - D(row[0]);    // the corner at 1
                    const D wb = jb ? D(p[b]) : 1 - D(p[b]), wc = jc ? D(p[c]) : 1 - D(p[c]);
                    acc += wb * wc * (near + (far - near) * D(p[a]));
                }
            out[a] = float(D(0.5) * acc);
        }
        g[0] = out[0], g[1] = out[1], g[2] = out[2];
        return;
    }
    const size_t stride[3] = {1, X, XY};
    const float w[3][2] = {{1 - p[0], p[0]}, {1 - p[1], p[1]}, {1 - p[2], p[2]}};
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const size_t c[3] = {x + ((i >> 2) & 1), y + ((i >> 1) & 1), z + (i & 1)};
        const size_t at = c[0] + X * c[1] + XY * c[2];
        const double weight = double(w[0][(i >> 2) & 1]) * w[1][(i >> 1) & 1] * w[2][i & 1];
        for (int a = 0; a < 3; ++a) {
            const bool first = c[a] == 0, last = c[a] + 1 == dims[a];
            const double hi = double(data[last ? at : at + stride[a]]), lo = double(data[first ? at : at - stride[a]]);
            sum[a] += weight * (hi - lo) / (first || last ? 1.0 : 2.0);
        }
    }
    for (int a = 0; a < 3; ++a) g[a] = float(sum[a]);
}

}  // namespace isoplane
