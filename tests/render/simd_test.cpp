// SPDX-License-Identifier: BSD-3-Clause
// The renderer's vector kernels give the same bits with either backend of common/simd.h:
// one scene (simd_scene.h) drawn by the target's backend and by the plain C++
// one, compared word for word. On a target without SSE4.1, or with ISOPLANE_SIMD_SCALAR set for
// the whole build, both are the plain C++ backend and the comparison is trivially equal.
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "tests/render/simd_scene.h"

using isoplane_test::KernelScene;

namespace {

template <class T>
void requireSameBits(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
    REQUIRE(a.size() == b.size());
    size_t first = a.size();
    for (size_t i = 0; i < a.size() && first == a.size(); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) first = i;
    INFO(what << ": first difference at element " << first << " of " << a.size());
    REQUIRE(first == a.size());
}

}  // namespace

TEST_CASE("the vector kernels draw the same scene bit for bit in both backends") {
    const KernelScene native = isoplane_test::kernelSceneDefaultBackend();
    const KernelScene scalar = isoplane_test::kernelSceneForcedScalar();
    WARN("backends compared: " << native.backend << " and " << scalar.backend);
    REQUIRE(scalar.backend == "scalar");
    REQUIRE(native.width == scalar.width);
    REQUIRE(native.height == scalar.height);
    REQUIRE(native.fragments == scalar.fragments);
    CHECK(native.offset_mismatches == 0);
    CHECK(scalar.offset_mismatches == 0);
    // The scene must reach every kernel, or equal outputs would prove nothing.
    CHECK(native.fragments > 500);
    CHECK(native.normals.size() > 3000);
    size_t covered = 0, full = 0, added = 0;
    for (size_t p = 0; p < native.masks.size(); ++p) {
        covered += native.masks[p] != 0;
        full += native.coverage_rgba[4 * p + 3] == 1.0f;
        added += native.add_rgba[4 * p + 3] > 0;
    }
    CHECK(covered > 300);
    CHECK(full > 100);
    CHECK(added > 300);
    requireSameBits(native.above, scalar.above, "aboveBits");
    requireSameBits(native.normals, scalar.normals, "centralDifferenceAt");
    requireSameBits(native.add_rgba, scalar.add_rgba, "compositeAdd4 over footprints");
    requireSameBits(native.masks, scalar.masks, "forFragmentMasks");
    requireSameBits(native.coverage_rgba, scalar.coverage_rgba, "compositeCoverageShare");
}
