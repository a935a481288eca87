// SPDX-License-Identifier: BSD-3-Clause
// Orthographic view set-up shared by isorender and the reference ray caster, so that both use
// exactly the same pixel grid (paper section 3: inter-pixel spacing equals inter-voxel spacing).
//
// World coordinates: voxel (x, y, z) sits at (x*Sx, y*Sy, z*Sz). The view direction d points from
// the eye into the scene. For azimuth a and elevation e (degrees) the eye lies in direction
// (cos e cos a, cos e sin a, sin e) from the volume, so d = -(that). World up is +z (+y when d is
// within 1e-6 of the z axis). Image axes: u = normalize(d x up) is +column and v = d x u, which
// points down the screen, is +row.
// Pixel (i, j) covers image-plane coordinates [i, i+1) x [j, j+1), where a world point p maps to
// ((p.u - origin_u) / pixel_size, (p.v - origin_v) / pixel_size). The default image just covers the
// projection of the volume's bounding box (the 8 corner samples), with pixel_size = min spacing /
// scale; width = ceil(extent_u / pixel_size), likewise height, and the box is centred in it.
// Framing::Sphere frames the box's bounding sphere instead (centre the box's centre, radius half
// its diagonal), whose projection is the same disc from every direction: every view of a volume
// gets the same image size, for turntables and other sequences. A requested size (width, height
// > 0) replaces the scale: the pixel size is the least that fits the framed extent into
// width x height pixels, and the extent is centred in them.
#pragma once

#include <array>
#include <cstddef>

namespace isoplane {

struct ViewSpec {
    double azimuth_deg = 30.0;
    double elevation_deg = 20.0;
    bool use_direction = false;   // take direction instead of azimuth / elevation
    std::array<double, 3> direction{0, 0, -1};  // eye -> scene, need not be unit
    double scale = 1.0;           // pixels per min-spacing; ignored with a requested size
    enum class Framing { Box, Sphere };
    Framing framing = Framing::Box;
    int width = 0, height = 0;    // both > 0: the image size in pixels, fitted to the framing
};

struct Camera {
    std::array<double, 3> d{}, u{}, v{};  // unit view direction, image column and row axes
    double origin_u = 0, origin_v = 0;    // image-plane coordinates of pixel (0, 0)'s corner
    double pixel_size = 1;                // world units per pixel
    int width = 0, height = 0;

    // Image-plane position (in pixels) of a world point.
    double px(const std::array<double, 3>& p) const {
        return (p[0] * u[0] + p[1] * u[1] + p[2] * u[2] - origin_u) / pixel_size;
    }
    double py(const std::array<double, 3>& p) const {
        return (p[0] * v[0] + p[1] * v[1] + p[2] * v[2] - origin_v) / pixel_size;
    }
};

// Throws isoplane::Error for a zero direction, a non-finite angle or scale <= 0, a requested size
// with one side 0 or negative, or an image larger than 32768 pixels a side.
Camera makeCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                  const std::array<double, 3>& spacing);

}  // namespace isoplane
