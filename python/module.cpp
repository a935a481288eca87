// The isoplane Python module (docs/python.md): tables, volumes, the renderer, the reference ray
// caster and the image metrics of the C++ library on numpy arrays, without copies where the
// layout allows and with the GIL released during the work.
#include "python/bindings.h"

#include "runtime/isoplane.h"

PYBIND11_MODULE(_isoplane, m) {
    namespace py = pybind11;
    m.doc() =
        "isoplane: table-driven non-polygonal isosurface rendering (Durkin & Hughes 1994).\n"
        "Volumes are numpy arrays indexed [z, y, x] (C order, used in place); see docs/python.md.";
    m.attr("__version__") = isoplane::version();
    // Every error of the library is a sentence naming the file and the problem.
    py::register_exception<isoplane::Error>(m, "Error", PyExc_RuntimeError);
    isoplane::python::bindTable(m);
    isoplane::python::bindVolume(m);
    isoplane::python::bindImage(m);
    isoplane::python::bindRender(m);
}
