// SPDX-License-Identifier: BSD-3-Clause
// Shared pieces of the isoplane Python module (docs/guide/python.md): how a Python object becomes an
// isoplane Volume or Image without copying, and how each area registers its functions.
//
// Axis order: an isoplane Volume stores x fastest (index = x + X*(y + Y*z), formats/volume/volume.h),
// which is exactly the memory of a C-contiguous numpy array indexed [z, y, x] (the order
// scikit-image, h5py and numpy.load give a volume) and of a Fortran-contiguous array indexed
// [x, y, z]. Such arrays are used in place; any other layout, a byte order other than the
// machine's, or a non-array sequence is copied once into the layout first.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "formats/image/image.h"
#include "formats/volume/volume.h"

namespace isoplane {
namespace python {

namespace py = pybind11;

// A volume the module renders: the Volume (dims X, Y, Z; spacing x, y, z) and the Python object
// whose memory its data point into, kept alive as long as the volume is.
struct PyVolume {
    Volume volume;
    py::object keep;      // the numpy array holding the samples; None for loaded or built-in volumes
    bool copied = false;  // the samples were copied out of the caller's array to get the layout
    // When the samples are the caller's numpy.memmap (or a view of one), used in place: its file
    // and the file offset just past the last sample the volume reads.
    std::string memmap_file;
    uint64_t memmap_end = 0;
};

// A volume used in place from a numpy.memmap reads the caller's mapping of a file, which raises
// SIGBUS when the file shrinks under it. MemmapCheck checks the file's size against the samples
// when made (throwing isoplane.Error naming the file when it no longer holds them) and registers
// the samples as a mapping of that file (runtime/mapped_files.h), so that a fault inside them is
// reported naming the file; checkAgain() after the work throws when the file shrank meanwhile. A
// volume of any other kind makes it do nothing.
class MemmapCheck {
public:
    explicit MemmapCheck(const PyVolume& v);
    ~MemmapCheck();
    MemmapCheck(const MemmapCheck&) = delete;
    MemmapCheck& operator=(const MemmapCheck&) = delete;
    void checkAgain() const;

private:
    const PyVolume& volume_;
    int slot_ = -1;
};

// A file path argument: a str or any os.PathLike (pathlib.Path), as Python's own file functions
// take it; it converts to the path text where a std::string is wanted.
struct PathArg {
    std::string text;
    operator const std::string&() const { return text; }
};

// obj: an isoplane.Volume, a numpy array (or anything numpy.asarray takes), or a path / built-in
// name for loadVolumeOrBuiltin. spacing (None or 3 positive numbers) is given in the order of the
// array's axes, like scikit-image's, so (sz, sy, sx) for axes "zyx"; for a Volume or a path it
// replaces the file's spacing in the same order. axes is "zyx" (default) or "xyz". Throws
// TypeError for an unsupported dtype, ValueError for a wrong shape, axes or spacing, and
// isoplane.Error for a file that cannot be read. A file is read into memory unless `mmap` (then
// mapped where the format allows: faster and smaller, but a file that shrinks while mapped
// raises SIGBUS, which the module turns into a message and exit status 1).
PyVolume toVolume(py::handle obj, py::handle spacing, const std::string& axes, bool mmap = false);


// The spare image buffers of an isoplane.Renderer. A fresh buffer costs every image a serial
// zero-fill and a page fault per page (8 MB for a view of a 512³ volume) before the bands start,
// where a reused one is cleared by the bands themselves, in parallel (as isorender's two kept
// images are); so an array's buffer comes back here when numpy frees the array, and the
// renderer's next image takes it. A buffer is only ever reused once no array refers to it.
class ImageBuffers {
public:
    // The spare image of largest capacity, or an empty one when none is spare.
    Image take();
    // Keeps image's buffer as a spare, at most kSpare of them (a caller that holds the last image
    // while asking for the next frees the one before: two cover that).
    void give(Image&& image);
    static constexpr size_t kSpare = 2;

private:
    std::mutex lock_;
    std::vector<Image> spare_;
};

// The image as a numpy (height, width, 4) float32 array that takes over its buffer (no copy): an
// isoplane.Image (asImage) when premultiplied, else (straight colour) a plain ndarray, which
// would not display as it is. Once numpy frees the array, its buffer goes back to `back_to` when
// one is given and still exists, else it is freed.
py::array imageToArray(Image&& image, bool premultiplied = true,
                       const std::shared_ptr<ImageBuffers>& back_to = nullptr);
// Premultiplied colour to straight colour in place: rgb / alpha (0 where alpha is 0), each
// channel and alpha clamped to 0..1, computed as the PNG writer computes it before quantizing.
void toStraightAlpha(Image& image);
// A (height, width, 4) array (any real dtype; converted to float32) or a PNG / raw RGBA path.
Image imageFromPython(py::handle obj, const char* what);

// The premultiplied image of an (H, W, 4) float32 array as isoplane.Image (a numpy.ndarray that
// displays itself in Jupyter through _repr_png_); the plain array before the Python layer is set up.
py::object asImage(py::array array);

// Registration of each area's classes and functions on the module.
void bindTable(py::module_& m);
void bindVolume(py::module_& m);
void bindRender(py::module_& m);
void bindImage(py::module_& m);

}  // namespace python
}  // namespace isoplane

namespace pybind11 {
namespace detail {

template <>
struct type_caster<isoplane::python::PathArg> {
    PYBIND11_TYPE_CASTER(isoplane::python::PathArg, const_name("os.PathLike"));
    bool load(handle src, bool) {
        object fs = reinterpret_steal<object>(PyOS_FSPath(src.ptr()));
        if (!fs) {
            PyErr_Clear();
            return false;
        }
        if (PyBytes_Check(fs.ptr())) {
            value.text = std::string(PyBytes_AS_STRING(fs.ptr()), size_t(PyBytes_GET_SIZE(fs.ptr())));
            return true;
        }
        Py_ssize_t size = 0;
        const char* utf8 = PyUnicode_AsUTF8AndSize(fs.ptr(), &size);
        if (!utf8) {
            PyErr_Clear();
            return false;
        }
        value.text.assign(utf8, size_t(size));
        return true;
    }
    static handle cast(const isoplane::python::PathArg& path, return_value_policy, handle) {
        return PyUnicode_DecodeFSDefaultAndSize(path.text.data(), Py_ssize_t(path.text.size()));
    }
};

}  // namespace detail
}  // namespace pybind11
