// SPDX-License-Identifier: BSD-3-Clause
// The rims of a cut-away, where a cut face meets the surface: with the cut cells drawn with the
// planes of their real samples (render/cpu/cut_cell_plane.h), an uncapped crop of the sphere is at
// least as close to the reference as the uncut sphere from the same view. With the tuples' table
// normals the rims move by a sub-sample or more where a face meets the sphere at a shallow angle,
// and five of these six crops fall 0.7 to 5.5 dB below the uncut image.
#include <catch2/catch.hpp>

#include <array>

#include "formats/volume/builtin.h"
#include "render/metrics/metrics.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "tests/render/cut_scenes.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

// PSNR (dB) of the renderer's image of vol under cut against the reference's, from (az, el).
double psnrAgainstReference(Renderer& renderer, const Volume& vol, const Cutaway& cut, double az, double el) {
    RenderOptions o;
    o.iso = kSphereLevel;
    o.view.azimuth_deg = az, o.view.elevation_deg = el;
    o.threads = 2;
    o.composite = CompositeMode::Coverage;
    o.normals = NormalSource::Central;
    o.cut = cut;
    ReferenceOptions ro;
    ro.iso = o.iso, ro.cut = cut, ro.view = o.view, ro.lighting = o.lighting, ro.threads = 2;
    ro.normals = ReferenceNormals::CentralDifference;
    return compareImages(renderReference(vol, ro), renderer.render(testTable(), o)).psnr;
}

}  // namespace

TEST_CASE("cutaway rims: uncapped crops of the sphere are as close to the reference as the uncut sphere") {
    const Volume vol = makeSphereVolume(64);
    Renderer renderer(vol);
    // Crop faces on sample planes and between them, meeting the sphere at shallow angles; views
    // that see into the cut (its back sides) and views that see the rims against the background.
    const Cutaway crops[] = {crop(5, 50, 10, 57.5, 0, 35), crop(0, 31.5, 0, 63, 20, 63)};
    const std::array<double, 2> views[] = {{30, 20}, {200, -30}, {-60, 10}};
    for (const std::array<double, 2>& view : views) {
        const double whole = psnrAgainstReference(renderer, vol, Cutaway(), view[0], view[1]);
        for (const Cutaway& cut : crops) {
            const double cropped = psnrAgainstReference(renderer, vol, cut, view[0], view[1]);
            INFO("view " << view[0] << "," << view[1] << ": uncut " << whole << " dB, cropped " << cropped << " dB");
            CHECK(cropped >= whole);
        }
    }
}

TEST_CASE("cutaway rims: a capped crop's rims follow the reference too") {
    const Volume vol = makeSphereVolume(64);
    Renderer renderer(vol);
    Cutaway capped = crop(5, 50, 10, 57.5, 0, 35);
    capped.cap = true;
    // The caps cover the faces; the rims are where the sphere's front sides meet them.
    const double psnr = psnrAgainstReference(renderer, vol, capped, 300, 45);
    INFO("PSNR " << psnr << " dB");
    // With the tuples' planes 60.8 dB; with the cut cells' own 63.2.
    CHECK(psnr > 62.0);
}
