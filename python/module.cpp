// SPDX-License-Identifier: BSD-3-Clause
// The isoplane Python module (docs/guide/python.md): tables, volumes, the renderer, the reference ray
// caster and the image metrics of the C++ library on numpy arrays, without copies where the
// layout allows and with the GIL released during the work.
#include "python/bindings.h"

#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"

PYBIND11_MODULE(_isoplane, m) {
    namespace py = pybind11;
    m.doc() =
        "isoplane: table-driven non-polygonal isosurface rendering (Durkin & Hughes 1994).\n"
        "Volumes are numpy arrays indexed [z, y, x] (C order, used in place); see docs/guide/python.md.";
    m.attr("__version__") = isoplane::version();
    // Every error of the library is a sentence naming the file and the problem.
    py::register_exception<isoplane::Error>(m, "Error", PyExc_RuntimeError);
    // A mapped table, cache file or volume that shrinks under a look-up or a render ends the
    // interpreter with a line naming the file and exit status 1, as the tools do, instead of a
    // bare SIGBUS; other SIGBUS faults reach the handler installed before (faulthandler's).
    isoplane::exitOnMappedFileFault("python (isoplane)");
    isoplane::python::bindTable(m);
    isoplane::python::bindVolume(m);
    isoplane::python::bindImage(m);
    isoplane::python::bindRender(m);
}
