// SPDX-License-Identifier: BSD-3-Clause
// The choice of the coverage masks' kernel (render/mask_kernel.h) changes no image: scenes drawn
// with each kernel that runs here (128-bit, AVX2, AVX-512) are the same bits (plain, clipped by the band and the image, refined-free
// kept-cell turntable views, sub-sampled magnified views), and a kernel that does not run here
// is not selected.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/mask_kernel.h"
#include "render/renderer.h"
#include "tests/render/cut_scenes.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

// Restores the kernel chosen at start-up when a test case ends.
struct KernelScope {
    MaskKernel saved = maskKernel();
    ~KernelScope() { setMaskKernel(saved); }
};

// Whether the AVX2 kernel runs in this build on this CPU; where it does not, the case is
// counted as skipped, with a warning.
bool avx2KernelRunsOrSkips() {
    if (maskKernelRuns(MaskKernel::Avx2)) return true;
    ++isoplane_test::skippedFiles();
    WARN("skipped: this build or CPU does not run the AVX2 mask kernel");
    return false;
}

// The kernels that run here, the 128-bit one first. A CPU without AVX-512 still tests AVX2's
// (a warning says the AVX-512 kernel was not compared).
std::vector<MaskKernel> runningKernels() {
    std::vector<MaskKernel> kernels{MaskKernel::Baseline};
    for (MaskKernel k : {MaskKernel::Avx2, MaskKernel::Avx512}) {
        if (maskKernelRuns(k)) kernels.push_back(k);
        else WARN("not compared: this build or CPU does not run the " << maskKernelName(k) << " mask kernel");
    }
    return kernels;
}

// opt drawn by a fresh renderer with each kernel gives the same bits; with keep_first, a view
// 20 degrees before it is drawn first, so that opt reads the cells that view kept.
void checkSameWithEitherKernel(const Volume& vol, const RenderOptions& opt, bool keep_first) {
    const std::vector<MaskKernel> kernels = runningKernels();
    std::vector<Image> images;
    for (MaskKernel k : kernels) {
        REQUIRE(setMaskKernel(k) == k);
        Renderer renderer(vol);
        if (keep_first) {
            RenderOptions first = opt;
            first.view.azimuth_deg -= 20;
            renderer.render(testTable(), first);
        }
        images.push_back(renderer.render(testTable(), opt));
    }
    CHECK(images[0].width > 0);
    for (size_t k = 1; k < images.size(); ++k) {
        INFO("kernel " << maskKernelName(kernels[k]));
        CHECK(sameImage(images[0], images[k]));
    }
}

}  // namespace

TEST_CASE("setMaskKernel selects only a kernel that runs here", "[mask_kernel]") {
    KernelScope scope;
    CHECK(maskKernelRuns(MaskKernel::Baseline));
    CHECK(setMaskKernel(MaskKernel::Baseline) == MaskKernel::Baseline);
    CHECK(maskKernel() == MaskKernel::Baseline);
    const MaskKernel chosen = setMaskKernel(MaskKernel::Avx2);
    CHECK(chosen == (maskKernelRuns(MaskKernel::Avx2) ? MaskKernel::Avx2 : MaskKernel::Baseline));
    CHECK(maskKernel() == chosen);
    const MaskKernel widest = setMaskKernel(MaskKernel::Avx512);
    CHECK(widest == (maskKernelRuns(MaskKernel::Avx512) ? MaskKernel::Avx512 : chosen));
    CHECK(maskKernel() == widest);
    // A kernel runs only where the one before it does.
    CHECK((!maskKernelRuns(MaskKernel::Avx512) || maskKernelRuns(MaskKernel::Avx2)));
    CHECK(std::string(maskKernelName(MaskKernel::Avx512)) == "avx512");
    CHECK(std::string(maskKernelName(MaskKernel::Avx2)) == "avx2");
    CHECK(std::string(maskKernelName(MaskKernel::Baseline)) == "baseline");
}

TEST_CASE("images are the same bits with either mask kernel", "[mask_kernel]") {
    KernelScope scope;
    if (!avx2KernelRunsOrSkips()) return;
    const Volume sphere = makeSphereVolume(48);
    struct Scene {
        const char* what;
        double azimuth, elevation, scale;
        int threads;
        NormalSource normals;
        bool keep;
    };
    const Scene scenes[] = {{"central normals, 2 threads", 30, 20, 1.0, 2, NormalSource::Central, false},
                            {"table normals, 1 thread", -65, 40, 1.3, 1, NormalSource::Table, false},
                            {"magnified cells", 10, -35, 4.0, 2, NormalSource::Central, false},
                            {"kept cells, a second view", 75, 5, 1.0, 2, NormalSource::Central, true}};
    for (const Scene& sc : scenes) {
        RenderOptions opt;
        opt.iso = kSphereLevel;
        opt.view.azimuth_deg = sc.azimuth, opt.view.elevation_deg = sc.elevation, opt.view.scale = sc.scale;
        opt.threads = sc.threads;
        opt.normals = sc.normals;
        opt.keep_surface_cells = sc.keep;
        INFO(sc.what);
        checkSameWithEitherKernel(sphere, opt, sc.keep);
    }
}

TEST_CASE("perspective images are the same bits with either mask kernel", "[mask_kernel]") {
    KernelScope scope;
    if (!avx2KernelRunsOrSkips()) return;
    const Volume sphere = makeSphereVolume(48);
    struct Eye {
        const char* what;
        std::array<double, 3> eye;
        double fov;
        NormalSource normals;
        bool keep;
    };
    // Far, near (cells magnified in part of the image) and inside the sphere looking out.
    const Eye eyes[] = {{"far, central normals", {140, 95, 80}, 30, NormalSource::Central, false},
                        {"near, table normals", {60, 45, 40}, 50, NormalSource::Table, false},
                        {"inside, kept cells", {26, 23.5, 23.5}, 70, NormalSource::Central, true}};
    for (const Eye& e : eyes) {
        RenderOptions opt;
        opt.iso = kSphereLevel;
        opt.threads = 2;
        opt.normals = e.normals;
        opt.keep_surface_cells = e.keep;
        opt.view.perspective = true;
        opt.view.eye = e.eye;
        opt.view.look_at = {23.5, 23.5, 23.5};
        opt.view.fov_deg = e.fov;
        opt.view.width = opt.view.height = 128;
        const std::vector<MaskKernel> kernels = runningKernels();
        std::vector<Image> images(kernels.size());
        std::vector<RenderStats> stats(kernels.size());
        for (size_t k = 0; k < kernels.size(); ++k) {
            REQUIRE(setMaskKernel(kernels[k]) == kernels[k]);
            Renderer renderer(sphere);
            if (e.keep) renderer.render(testTable(), opt);
            images[k] = renderer.render(testTable(), opt, &stats[k]);
        }
        INFO(e.what);
        CHECK(stats[0].cells_composited > 100);
        for (size_t k = 1; k < kernels.size(); ++k) {
            INFO("kernel " << maskKernelName(kernels[k]));
            CHECK(stats[0].cells_composited == stats[k].cells_composited);
            // A box's entries are made together, their shapes in the kernel's lanes: each as
            // often as the cells' own turns would make it.
            CHECK(stats[0].distinct_entries == stats[k].distinct_entries);
            CHECK(sameImage(images[0], images[k]));
        }
    }
}

TEST_CASE("cut-away images are the same bits with either mask kernel", "[mask_kernel]") {
    // A cut frame's plain fragments and the back sides it exposes inside the region take the AVX2
    // masks, its cut cells the 128-bit kernel: the images must not depend on the split.
    KernelScope scope;
    if (!avx2KernelRunsOrSkips()) return;
    const Volume sphere = makeSphereVolume(48);
    struct Scene {
        const char* what;
        Cutaway cut;
        bool cap, keep;
    };
    Cutaway crop_and_plane = crop(4, 40, 0, 30.5, 6, 47);
    crop_and_plane.planes = {{0.6, -0.5, 0.62, 20}};
    const Scene scenes[] = {{"a crop, its inside seen", crop(0, 30, 0, 47, 0, 30), false, false},
                            {"a crop, capped", crop(0, 30, 0, 47, 0, 30), true, false},
                            {"an oblique plane", clip(0.6, 0.5, 0.62, 30), false, false},
                            {"a crop and a plane, kept cells", crop_and_plane, false, true}};
    for (const Scene& sc : scenes) {
        RenderOptions opt;
        opt.iso = kSphereLevel;
        opt.view.azimuth_deg = 30, opt.view.elevation_deg = 20;
        opt.threads = 2;
        opt.normals = NormalSource::Central;
        opt.cut = sc.cut;
        opt.cut.cap = sc.cap;
        opt.keep_surface_cells = sc.keep;
        INFO(sc.what);
        checkSameWithEitherKernel(sphere, opt, sc.keep);
    }
}
