// SPDX-License-Identifier: BSD-3-Clause
// A cut-away's slits (render/cutaway_see_through.h): where a ray enters the kept region through
// one cut face in material and leaves it through another still in material, it meets no surface
// and the reference sees the background. The sphere of 64 seen from (200, -30) cropped to
// 10:58,0:40,0:63 has such a slit between its faces x = 10 and x = 58; where it closes, at pixel
// (45, 49), it is 6 of 16 sub-samples wide between covered pixels, and the coverage resolve
// closed it as a crack: 80 % of the image's squared error in that one pixel, 47.1 dB against the
// uncut sphere's 51.5.
#include <catch2/catch.hpp>

#include <cmath>

#include "formats/volume/builtin.h"
#include "render/cutaway_see_through.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "tests/render/cut_scenes.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

const Cutaway kSlitCrop = crop(10, 58, 0, 40, 0, 63);

ViewSpec slitView() {
    ViewSpec v;
    v.azimuth_deg = 200, v.elevation_deg = -30;
    return v;
}

CapSamples samplesOf(const Volume& vol) {
    CapSamples s;
    s.data = vol.data, s.type = vol.type, s.dims = vol.dims, s.iso = kSphereLevel;
    return s;
}

RenderOptions sphereOptions(const Cutaway& cut) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.view = slitView();
    o.threads = 2;
    o.composite = CompositeMode::Coverage;
    o.normals = NormalSource::Central;
    o.cut = cut;
    return o;
}

Image referenceOf(const Volume& vol, const RenderOptions& o) {
    ReferenceOptions ro;
    ro.iso = o.iso, ro.cut = o.cut, ro.view = o.view, ro.lighting = o.lighting, ro.threads = 2;
    ro.normals = ReferenceNormals::CentralDifference;
    return renderReference(vol, ro);
}

}  // namespace

TEST_CASE("cutaway slits: the rays through the slit at the crop's corner meet no surface") {
    const Volume vol = makeSphereVolume(64);
    const KeptRegion region = makeKeptRegion(kSlitCrop, vol.dims, vol.spacing);
    const Camera cam = makeCamera(slitView(), vol.dims, vol.spacing);
    // The reference's rays of pixel (45, 49): those through sub-samples 0, 1, 2, 4, 5 and 8
    // enter at x = 10 in material and leave at x = 58 in material; the others cross the sphere
    // just behind the face x = 10.
    CHECK(seeThroughSamples(region, samplesOf(vol), cam, 45, 49, 0xffff) == 0x0137u);
    CHECK(seeThroughSamples(region, samplesOf(vol), cam, 45, 49, 0x0006) == 0x0006u);
    // A pixel of the sphere's front, far from the cut: every ray meets it.
    CHECK(seeThroughSamples(region, samplesOf(vol), cam, 60, 50, 0xffff) == 0u);
    // A corner of the image: its rays miss the kept region.
    CHECK(seeThroughSamples(region, samplesOf(vol), cam, 0, 0, 0xffff) == 0xffffu);
}

TEST_CASE("cutaway slits: the corner pixel keeps the reference's coverage, the crop at least the uncut figure") {
    const Volume vol = makeSphereVolume(64);
    Renderer renderer(vol);
    const RenderOptions cut = sphereOptions(kSlitCrop), whole = sphereOptions(Cutaway());
    const Image ref = referenceOf(vol, cut), img = renderer.render(testTable(), cut);
    REQUIRE(img.width == ref.width);
    REQUIRE(img.height == ref.height);
    // Closed as a crack, the pixel was opaque against the reference's 10 of 16 rays.
    INFO("corner alpha " << img.pixel(45, 49)[3] << ", reference " << ref.pixel(45, 49)[3]);
    CHECK(std::fabs(img.pixel(45, 49)[3] - ref.pixel(45, 49)[3]) <= 1.0f / 16);
    const double cropped = compareImages(ref, img).psnr;
    const double uncut = compareImages(referenceOf(vol, whole), renderer.render(testTable(), whole)).psnr;
    INFO("cropped " << cropped << " dB, uncut " << uncut << " dB");
    CHECK(cropped >= uncut);
}
