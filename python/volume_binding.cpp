// SPDX-License-Identifier: BSD-3-Clause
// isoplane.Volume: numpy arrays and volume files as isoplane Volumes, in place where the layout
// allows (bindings.h states the axis order and the zero-copy rule).
#include "python/bindings.h"

#include <pybind11/stl.h>

#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "formats/volume/builtin.h"
#include "formats/volume/dicom.h"
#include "formats/volume/npy.h"
#include "formats/volume/registry.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"

namespace isoplane {
namespace python {
namespace {

// The Volume sample type of a numpy dtype in native byte order, or false.
bool scalarTypeOf(const py::dtype& dtype, ScalarType* type) {
    return dtype.itemsize() > 0 && npyScalarType(dtype.kind(), size_t(dtype.itemsize()), type);
}

bool nativeByteOrder(const py::dtype& dtype) {
    const char order = dtype.attr("byteorder").cast<std::string>()[0];
    return order == '=' || order == '|';
}

// Spacing in array-axis order -> x, y, z.
std::array<double, 3> spacingXyz(py::handle spacing, const std::string& axes) {
    const std::vector<double> s = spacing.cast<std::vector<double>>();
    if (s.size() != 3) throw py::value_error("spacing needs 3 numbers, one per array axis; got " + std::to_string(s.size()));
    for (double v : s)
        if (!(v > 0) || !std::isfinite(v))
            throw py::value_error("spacing " + std::to_string(v) + " is not a positive finite number");
    return axes == "zyx" ? std::array<double, 3>{s[2], s[1], s[0]} : std::array<double, 3>{s[0], s[1], s[2]};
}

void checkAxes(const std::string& axes) {
    if (axes != "zyx" && axes != "xyz")
        throw py::value_error("axes must be 'zyx' (array[z, y, x], C order) or 'xyz' (array[x, y, z], Fortran order), not '" +
                              axes + "'");
}

// The file size the samples of `v` need, checked before anything reads them.
void checkMemmapFile(const PyVolume& v) {
    struct stat st {};
    if (::stat(v.memmap_file.c_str(), &st) != 0)
        throw Error(v.memmap_file + ": the file of the numpy.memmap is gone (" + std::strerror(errno) + ").");
    if (uint64_t(st.st_size) < v.memmap_end)
        throw Error(v.memmap_file + ": the file of the numpy.memmap holds " + std::to_string(st.st_size) +
                    " bytes, fewer than the " + std::to_string(v.memmap_end) +
                    " its samples reach: it shrank after it was mapped, and reading them would raise SIGBUS.");
}

// When `array` is a numpy.memmap or a view of one: its file and the file offset just past its
// last byte, into out.
void findMemmap(py::module_& np, const py::array& array, PyVolume* out) {
    const py::object memmap_type = np.attr("memmap"), mmap_type = py::module_::import("mmap").attr("mmap");
    py::object m = array, root;
    for (int depth = 0; depth < 64 && py::isinstance<py::array>(m); ++depth) {
        const py::object base = m.attr("base");
        if (py::isinstance(m, memmap_type) && py::isinstance(base, mmap_type)) {
            root = m;
            break;
        }
        m = base;
    }
    if (!root || root.attr("filename").is_none()) return;
    const py::object bounds = py::hasattr(np, "byte_bounds") ? np.attr("byte_bounds")
                                                             : py::module_::import("numpy.lib.array_utils").attr("byte_bounds");
    const auto span = bounds(array).cast<std::pair<uint64_t, uint64_t>>();
    const uint64_t root_data = root.attr("ctypes").attr("data").cast<uint64_t>();
    out->memmap_file = py::str(root.attr("filename")).cast<std::string>();
    out->memmap_end = root.attr("offset").cast<uint64_t>() + (span.second - root_data);
}

PyVolume fromArray(py::handle obj, const std::string& axes) {
    py::module_ np = py::module_::import("numpy");
    py::array array = py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                                     : py::array(np.attr("asarray")(obj));
    PyVolume out;
    findMemmap(np, array, &out);
    if (!out.memmap_file.empty()) checkMemmapFile(out);  // before a copy would read it
    const std::string dtype_name = py::str(array.dtype()).cast<std::string>();
    ScalarType type;
    if (!scalarTypeOf(array.dtype(), &type))
        throw py::type_error("volume dtype " + dtype_name +
                             " is not one isoplane reads (uint8, int8, uint16, int16, uint32, int32, float32, "
                             "float64); convert it with .astype(...)");
    if (array.ndim() != 3)
        throw py::value_error("a volume needs a 3-D array (" + std::string(axes == "zyx" ? "z, y, x" : "x, y, z") +
                              "), not one of " + std::to_string(array.ndim()) + " dimensions");
    const bool c_order = axes == "zyx";
    const int wanted = c_order ? py::array::c_style : py::array::f_style;
    if (!(array.flags() & wanted) || !nativeByteOrder(array.dtype())) {
        // One copy into the layout the renderer reads; the caller's array is left alone.
        py::object native = array.attr("astype")(array.dtype().attr("newbyteorder")("="), c_order ? "C" : "F");
        array = py::reinterpret_borrow<py::array>(native);
        out.copied = true;
        out.memmap_file.clear();  // the copy is the module's own memory
    }
    for (int a = 0; a < 3; ++a)
        if (array.shape(a) < 1) throw py::value_error("the volume array has an axis of size 0");
    const size_t s0 = size_t(array.shape(0)), s1 = size_t(array.shape(1)), s2 = size_t(array.shape(2));
    out.volume.dims = c_order ? std::array<size_t, 3>{s2, s1, s0} : std::array<size_t, 3>{s0, s1, s2};
    out.volume.type = type;
    out.volume.data = array.data();
    out.volume.source = "numpy array";
    out.keep = array;
    return out;
}

// A list or tuple whose items are all paths: the slice files of a DICOM series.
bool isPathList(py::handle obj, std::vector<std::string>* paths) {
    if (!py::isinstance<py::list>(obj) && !py::isinstance<py::tuple>(obj)) return false;
    const py::sequence items = py::reinterpret_borrow<py::sequence>(obj);
    if (items.size() == 0) return false;
    const py::object fspath = py::module_::import("os").attr("fspath");
    for (py::handle item : items) {
        if (!py::isinstance<py::str>(item) && !py::hasattr(item, "__fspath__")) return false;
        paths->push_back(py::str(fspath(item)).cast<std::string>());
    }
    return true;
}

}  // namespace

MemmapCheck::MemmapCheck(const PyVolume& v) : volume_(v) {
    if (v.memmap_file.empty()) return;
    checkMemmapFile(v);
    slot_ = registerMappedFile(v.volume.data, v.volume.voxelCount() * scalarSize(v.volume.type), v.memmap_file);
}

MemmapCheck::~MemmapCheck() { unregisterMappedFile(slot_); }

void MemmapCheck::checkAgain() const {
    if (!volume_.memmap_file.empty()) checkMemmapFile(volume_);
}

PyVolume toVolume(py::handle obj, py::handle spacing, const std::string& axes, bool mmap) {
    checkAxes(axes);
    PyVolume out;
    if (py::isinstance<PyVolume>(obj)) {
        out = obj.cast<const PyVolume&>();
    } else if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
        const std::string path = py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
        VolumeLoadOptions options;
        options.allow_mmap = mmap;
        py::gil_scoped_release release;
        out.volume = loadVolumeOrBuiltin(path, options);
    } else if (std::vector<std::string> paths; isPathList(obj, &paths)) {
        py::gil_scoped_release release;
        out.volume = loadDicomSeries(paths);
    } else {
        out = fromArray(obj, axes);
    }
    if (!spacing.is_none()) out.volume.spacing = spacingXyz(spacing, axes);
    return out;
}

// What the file's header says the samples mean: their physical units and their placement.
void addMeaning(py::class_<PyVolume>& c) {
    c.def_property_readonly("value_scale", [](const PyVolume& v) { return v.volume.value_scale; },
                               "physical value = stored * value_scale + value_offset (NIfTI, DICOM); "
                               "render's iso is physical")
        .def_property_readonly("value_offset", [](const PyVolume& v) { return v.volume.value_offset; })
        .def_property_readonly("orientation", [](const PyVolume& v) {
            const VolumeOrientation& o = v.volume.orientation;
            py::dict d;
            d["source"] = o.source, d["frame"] = o.frame, d["file_axes"] = o.file_axes;
            d["reoriented"] = o.reoriented;
            d["origin"] = py::make_tuple(o.origin[0], o.origin[1], o.origin[2]);
            return d;
        }, "where the file placed its samples (formats/volume/SPEC.md, \"Orientation\"): source, frame, "
           "file_axes, reoriented, origin (x, y, z)");
}

void bindVolume(py::module_& m) {
    // The formats come from their rows (formats/volume/registry.h); pybind11 keeps the pointer.
    static const std::string volume_doc = R"doc(
A volume as isoplane renders it: samples x fastest, which is a C-contiguous numpy array indexed
[z, y, x] (the layout scikit-image, h5py and numpy.load give). Such an array is used in place, not
copied (copied is False and array() shares its memory); a Fortran-contiguous array indexed
[x, y, z] also is, with axes="xyz". Any other layout or a non-native byte order is copied once.

Volume(source, spacing=None, axes="zyx", mmap=False)
  source   numpy array, a list of a DICOM series' slice files (any order), or a path or name:
           )doc" + volumeFormatsHelp(11, 100, std::string(11, ' ')) + R"doc(
           (orientation and scaling applied as formats/volume/SPEC.md says)
  spacing  3 positive numbers in the array's axis order ((sz, sy, sx) for "zyx"); default the
           file's spacing, or 1
  axes     "zyx" or "xyz": the meaning of the array's axes and of spacing
  mmap     for a path: map the file where the format allows instead of reading it (faster and
           no copy, but a file that shrinks while mapped ends the process with a message))doc";
    py::class_<PyVolume> volume_class(m, "Volume", volume_doc.c_str());
    addMeaning(volume_class);
    volume_class
        .def(py::init([](py::object source, py::object spacing, const std::string& axes, bool mmap) {
                 return toVolume(source, spacing, axes, mmap);
             }),
             py::arg("source"), py::arg("spacing") = py::none(), py::arg("axes") = "zyx", py::arg("mmap") = false)
        .def_property_readonly("shape", [](const PyVolume& v) {
            return py::make_tuple(v.volume.dims[2], v.volume.dims[1], v.volume.dims[0]);
        }, "(Z, Y, X): the shape of array()")
        .def_property_readonly("dims_xyz", [](const PyVolume& v) {
            return py::make_tuple(v.volume.dims[0], v.volume.dims[1], v.volume.dims[2]);
        }, "(X, Y, Z) samples")
        .def_property_readonly("spacing", [](const PyVolume& v) {
            return py::make_tuple(v.volume.spacing[2], v.volume.spacing[1], v.volume.spacing[0]);
        }, "(sz, sy, sx): spacing in the order of array()'s axes")
        .def_property_readonly("spacing_xyz", [](const PyVolume& v) {
            return py::make_tuple(v.volume.spacing[0], v.volume.spacing[1], v.volume.spacing[2]);
        })
        .def_property_readonly("dtype", [](const PyVolume& v) { return std::string(scalarTypeName(v.volume.type)); })
        .def_property_readonly("source", [](const PyVolume& v) { return v.volume.source; })
        .def_property_readonly("mapped", [](const PyVolume& v) { return v.volume.mapped; },
                               "the samples are a read-only mapping of the file")
        .def_property_readonly("copied", [](const PyVolume& v) { return v.copied; },
                               "the samples were copied out of the caller's array to get the layout")
        .def_property_readonly("data_address", [](const PyVolume& v) { return reinterpret_cast<uintptr_t>(v.volume.data); },
                               "address of the first sample (compare with array.ctypes.data)")
        .def("range", [](const PyVolume& v) -> py::object {
            double lo = 0, hi = 0;
            bool any;
            const MemmapCheck memmap(v);
            {
                py::gil_scoped_release release;
                any = sampleRange(v.volume, &lo, &hi);
            }
            memmap.checkAgain();
            if (!any) return py::none();
            return py::make_tuple(lo, hi);
        }, "(min, max) of the samples, NaN left out; None when every sample is NaN")
        .def("array", [](py::object self) {
            const PyVolume& v = self.cast<const PyVolume&>();
            const size_t size = scalarSize(v.volume.type);
            const char* formats[] = {"i1", "u1", "i2", "u2", "i4", "u4", "f4", "f8"};
            py::dtype dtype(std::string("=") + formats[int(v.volume.type)]);
            const std::array<size_t, 3>& d = v.volume.dims;
            std::vector<py::ssize_t> shape = {py::ssize_t(d[2]), py::ssize_t(d[1]), py::ssize_t(d[0])};
            std::vector<py::ssize_t> strides = {py::ssize_t(size * d[0] * d[1]), py::ssize_t(size * d[0]), py::ssize_t(size)};
            // The view keeps this Volume (and so the mapping, buffer or caller's array) alive.
            py::array out(dtype, shape, strides, v.volume.data, self);
            // Mapped files are read-only, and a render reads the samples while the GIL is released.
            out.attr("setflags")(py::arg("write") = false);
            return out;
        }, "the samples as a read-only numpy array indexed [z, y, x], sharing the volume's memory")
        .def("__repr__", [](const PyVolume& v) {
            return "<isoplane.Volume " + v.volume.source + " shape (z, y, x) = (" + std::to_string(v.volume.dims[2]) + ", " +
                   std::to_string(v.volume.dims[1]) + ", " + std::to_string(v.volume.dims[0]) + ") " +
                   scalarTypeName(v.volume.type) + ">";
        });
    m.def("load_volume", [](py::object path, py::object spacing, bool mmap) { return toVolume(path, spacing, "zyx", mmap); },
          py::arg("path"), py::arg("spacing") = py::none(), py::arg("mmap") = false,
          "Reads a volume file (or builtin:...) as an isoplane.Volume; spacing (sz, sy, sx) overrides the file's; "
          "mmap=True maps the file where the format allows instead of reading it.");
}

}  // namespace python
}  // namespace isoplane
