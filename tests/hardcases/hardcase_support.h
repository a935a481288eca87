// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the hard-case suite: tables generated in-process, volumes
// built from a function, and the checks every image of the suite must pass.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "formats/image/image.h"
#include "render/renderer.h"
#include "runtime/isoplane.h"

namespace isoplane_hard {

// The standard exact48 table of (r, method) at level (r-1)/2, generated on first use into a
// temporary file (removed again; the open table keeps its mapping) and cached for the process.
const isoplane::Table& table(int r, isoplane::Method method);

// A volume that owns its samples; T is the stored scalar type.
struct OwnedVolume {
    std::shared_ptr<std::vector<unsigned char>> bytes;
    isoplane::Volume volume;
};
template <class T>
OwnedVolume makeVolume(std::array<size_t, 3> dims, const std::function<double(size_t, size_t, size_t)>& f,
                       isoplane::ScalarType type, std::array<double, 3> spacing = {1, 1, 1});

// Fails the current test (CHECK) unless every sample is finite, alpha lies in [0, 1] and the
// premultiplied colour in [0, alpha] (to 1e-6); returns the number of bad samples.
size_t checkImage(const isoplane::Image& image, const std::string& what);

// Cells with min <= iso < max over their 8 samples (the convention of runtime/isoplane.h),
// counted directly from Volume::value.
uint64_t countSurfaceCells(const isoplane::Volume& volume, double iso);

isoplane::RenderOptions renderOptions(double iso, isoplane::QuantMode quant, double az = 30, double el = 20);

constexpr isoplane::Method kMethods[] = {isoplane::Method::EdgeCrossings, isoplane::Method::AllVoxels,
                                         isoplane::Method::SansClamped};
constexpr isoplane::QuantMode kQuantModes[] = {isoplane::QuantMode::Cell, isoplane::QuantMode::Scale,
                                               isoplane::QuantMode::Clamp};

}  // namespace isoplane_hard
