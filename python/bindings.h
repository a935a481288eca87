// Shared pieces of the isoplane Python module (docs/python.md): how a Python object becomes an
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

#include <string>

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

// obj: an isoplane.Volume, a numpy array (or anything numpy.asarray takes), or a path / built-in
// name for loadVolumeOrBuiltin. spacing (None or 3 positive numbers) is given in the order of the
// array's axes, like scikit-image's, so (sz, sy, sx) for axes "zyx"; for a Volume or a path it
// replaces the file's spacing in the same order. axes is "zyx" (default) or "xyz". Throws
// TypeError for an unsupported dtype, ValueError for a wrong shape, axes or spacing, and
// isoplane.Error for a file that cannot be read. A file is read into memory unless `mmap` (then
// mapped where the format allows: faster and smaller, but a file that shrinks while mapped
// raises SIGBUS, which the module turns into a message and exit status 1).
PyVolume toVolume(py::handle obj, py::handle spacing, const std::string& axes, bool mmap = false);

// The image as a numpy (height, width, 4) float32 array that takes over its buffer (no copy).
py::array imageToArray(Image&& image);
// A (height, width, 4) array (any real dtype; converted to float32) or a PNG / raw RGBA path.
Image imageFromPython(py::handle obj, const char* what);

// Registration of each area's classes and functions on the module.
void bindTable(py::module_& m);
void bindVolume(py::module_& m);
void bindRender(py::module_& m);
void bindImage(py::module_& m);

}  // namespace python
}  // namespace isoplane
