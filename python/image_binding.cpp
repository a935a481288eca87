// SPDX-License-Identifier: BSD-3-Clause
// Images between isoplane and numpy, and isoplane.compare: isocompare's metrics
// (render/metrics/metrics.h) of an image against a reference.
#include "python/bindings.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "formats/image/image_io.h"
#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace python {

Image ImageBuffers::take() {
    std::lock_guard<std::mutex> hold(lock_);
    if (spare_.empty()) return Image();
    auto largest = std::max_element(spare_.begin(), spare_.end(), [](const Image& a, const Image& b) {
        return a.rgba.capacity() < b.rgba.capacity();
    });
    Image out = std::move(*largest);
    spare_.erase(largest);
    return out;
}

void ImageBuffers::give(Image&& image) {
    std::lock_guard<std::mutex> hold(lock_);
    if (spare_.size() < kSpare) spare_.push_back(std::move(image));
}

py::array imageToArray(Image&& image, bool premultiplied, const std::shared_ptr<ImageBuffers>& back_to) {
    struct Held {
        Image image;
        std::weak_ptr<ImageBuffers> back;
    };
    auto* owned = new Held{std::move(image), back_to};
    py::capsule free_image(owned, [](void* p) {
        auto* held = static_cast<Held*>(p);
        if (auto buffers = held->back.lock()) buffers->give(std::move(held->image));
        delete held;
    });
    const Image& im = owned->image;
    const py::ssize_t w = im.width, h = im.height, f = py::ssize_t(sizeof(float));
    py::array plain = py::array_t<float>({h, w, py::ssize_t(4)}, {w * 4 * f, 4 * f, f}, im.rgba.data(), free_image);
    if (!premultiplied) return plain;
    return py::reinterpret_borrow<py::array>(asImage(plain));
}

py::object asImage(py::array array) {
    py::module_ self = py::module_::import("isoplane");
    if (!py::hasattr(self, "Image")) return std::move(array);
    return array.attr("view")(self.attr("Image"));
}

void toStraightAlpha(Image& image) {
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        float* p = &image.rgba[i];
        const double a = std::clamp(double(p[3]), 0.0, 1.0);
        for (int c = 0; c < 3; ++c) p[c] = a > 0 ? float(std::clamp(double(p[c]) / a, 0.0, 1.0)) : 0.0f;
        p[3] = float(a);
    }
}

namespace {

// write_png's and png_bytes' background: None (keep alpha) or (r, g, b) in 0..1 into rgb.
bool backgroundArg(py::handle background, float rgb[3]) {
    if (background.is_none()) return false;
    std::vector<double> c;
    try {
        c = background.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
        throw py::type_error("background must be (r, g, b), three numbers in 0..1");
    }
    if (c.size() != 3) throw py::value_error("background needs 3 numbers (r, g, b) in 0..1");
    for (int k = 0; k < 3; ++k) {
        if (!(c[size_t(k)] >= 0 && c[size_t(k)] <= 1)) throw py::value_error("background components must lie in 0..1");
        rgb[k] = float(c[size_t(k)]);
    }
    return true;
}


// write_png, png_bytes and straight_alpha: a premultiplied image as its PNG or its straight colour.
void bindImageEncoding(py::module_& m) {
    m.def(
        "write_png",
        [](const PathArg& path, py::object image, int bits, py::object background) {
            if (bits != 8 && bits != 16) throw py::value_error("bits must be 8 or 16");
            const Image im = imageFromPython(image, "image");
            float rgb[3] = {0, 0, 0};
            const bool opaque = backgroundArg(background, rgb);
            py::gil_scoped_release release;
            writePng(path, im, bits, opaque ? rgb : nullptr);
        },
        py::arg("path"), py::arg("image"), py::arg("bits") = 8, py::arg("background") = py::none(),
        "Writes an (H, W, 4) premultiplied image as a PNG (straight alpha), as isorender -o does; with "
        "background=(r, g, b) composited over it and opaque. Atomic. path: str or os.PathLike.");
    m.def(
        "png_bytes",
        [](py::object image, int bits, py::object background) {
            if (bits != 8 && bits != 16) throw py::value_error("bits must be 8 or 16");
            const Image im = imageFromPython(image, "image");
            float rgb[3] = {0, 0, 0};
            const bool opaque = backgroundArg(background, rgb);
            std::vector<uint8_t> png;
            {
                py::gil_scoped_release release;
                png = pngBytes(im, bits, opaque ? rgb : nullptr);
            }
            return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
        },
        py::arg("image"), py::arg("bits") = 8, py::arg("background") = py::none(),
        "The bytes write_png writes for the image, in memory (what an isoplane.Image shows in Jupyter).");
    m.def(
        "straight_alpha",
        [](py::object image) {
            Image im = imageFromPython(image, "image");
            {
                py::gil_scoped_release release;
                toStraightAlpha(im);
            }
            return imageToArray(std::move(im), false);
        },
        py::arg("image"), R"doc(
The premultiplied (H, W, 4) image with straight colour: rgb / alpha (0 where alpha is 0), clamped
to 0..1, as matplotlib's imshow and PIL expect (render(..., straight_alpha=True) returns it
directly). Computed as the PNG writer computes it before quantizing.)doc");
}

}  // namespace

Image imageFromPython(py::handle obj, const char* what) {
    if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
        const std::string path = py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
        py::gil_scoped_release release;
        return readImage(path);
    }
    py::array any = py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                                   : py::array(py::module_::import("numpy").attr("asarray")(obj));
    const char kind = any.dtype().kind();
    if (kind != 'f' && kind != 'u' && kind != 'i')
        throw py::type_error(std::string(what) + " must be a real-valued (H, W, 4) array, not " +
                             py::str(any.dtype()).cast<std::string>());
    if (any.ndim() != 3 || any.shape(2) != 4 || any.shape(0) < 1 || any.shape(1) < 1)
        throw py::value_error(std::string(what) + " must have shape (H, W, 4) (premultiplied RGBA), got " +
                              py::str(any.attr("shape")).cast<std::string>());
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(any);
    if (!a) throw py::error_already_set();
    Image image(int(a.shape(1)), int(a.shape(0)));
    std::copy(a.data(), a.data() + a.size(), image.rgba.begin());
    return image;
}

void bindImage(py::module_& m) {
    bindImageEncoding(m);
    m.def(
        "compare",
        [](py::object reference, py::object image) {
            const Image a = imageFromPython(reference, "reference");
            const Image b = imageFromPython(image, "image");
            if (a.width != b.width || a.height != b.height)
                throw py::value_error("the images differ in size: reference " + std::to_string(a.width) + "x" +
                                      std::to_string(a.height) + ", image " + std::to_string(b.width) + "x" +
                                      std::to_string(b.height));
            ImageMetrics mm;
            {
                py::gil_scoped_release release;
                mm = compareImages(a, b);
            }
            py::dict d;
            d["width"] = mm.width;
            d["height"] = mm.height;
            d["rgb_rmse"] = mm.rgb_rmse;
            d["psnr"] = mm.psnr;
            d["rgb_rmse_covered"] = mm.rgb_rmse_covered;
            d["psnr_covered"] = mm.psnr_covered;
            d["covered_any"] = mm.covered_any;
            d["ssim"] = mm.ssim;
            d["alpha_rmse"] = mm.alpha_rmse;
            d["silhouette_mismatch"] = mm.silhouette_mismatch;
            d["hole_pixels"] = mm.hole_pixels;
            d["covered_reference"] = mm.covered_reference;
            d["covered_test"] = mm.covered_test;
            return d;
        },
        py::arg("reference"), py::arg("image"), R"doc(
isocompare's metrics of image against reference (the reference first), each an (H, W, 4)
premultiplied RGBA array or a PNG / raw RGBA file: a dict with width, height, rgb_rmse, psnr,
rgb_rmse_covered, psnr_covered, covered_any, ssim, alpha_rmse, silhouette_mismatch, hole_pixels,
covered_reference, covered_test (docs/design/reference.md). Identical colour gives psnr = inf.)doc");
    m.def(
        "read_image",
        [](py::object path) { return imageToArray(imageFromPython(path, "path")); }, py::arg("path"),
        "Reads a PNG or raw float RGBA file (formats/image/SPEC.md) as an (H, W, 4) float32 premultiplied array.");
    m.def(
        "write_raw_image",
        [](const PathArg& path, py::object image) {
            const Image im = imageFromPython(image, "image");
            py::gil_scoped_release release;
            writeRawRgba(path, im);
        },
        py::arg("path"), py::arg("image"), "Writes an (H, W, 4) image as a raw float RGBA file (atomically).");
}

}  // namespace python
}  // namespace isoplane
