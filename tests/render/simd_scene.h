// SPDX-License-Identifier: BSD-3-Clause
// A small scene drawn with the renderer's vector kernels alone (cell_samples.h, central_gradient.h,
// fragment_masks.h, composite.h), compiled twice into one test program: with the target's backend
// of common/simd.h and with the plain C++ one forced (tests/render/CMakeLists.txt). Every output is
// kept so that simd_test.cpp can compare the two bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isoplane_test {

struct KernelScene {
    std::string backend;                // common/simd.h's backendName() in that translation unit
    std::vector<uint32_t> above;        // aboveBits of every 16-sample window of every row
    std::vector<float> normals;         // central-difference gradients, two points per cell
    std::vector<float> add_rgba;        // 'add' compositing of each cell's footprint
    std::vector<float> coverage_rgba;   // coverage compositing of each cell's fragment
    std::vector<uint16_t> masks;        // the coverage masks afterwards
    size_t fragments = 0;               // cells that reached the coverage kernel
    size_t offset_mismatches = 0;       // fragments whose planeOffsets4 differs from planeOffset
    int width = 0, height = 0;
};

KernelScene kernelSceneDefaultBackend();
KernelScene kernelSceneForcedScalar();

}  // namespace isoplane_test
