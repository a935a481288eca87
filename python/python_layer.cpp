// The module's Python layer: python/python_layer.py, compiled in as text (the generated
// python/python_layer_source.h) so that the module stays one file, and run in the module's
// namespace once every C++ function is registered.
#include "python/bindings.h"

#include "python/python_layer_source.h"

namespace isoplane {
namespace python {

void addPythonLayer(py::module_& m) {
    // Compiled under its source's name, so that a traceback through it says where it comes from.
    py::module_ builtins = py::module_::import("builtins");
    py::object code = builtins.attr("compile")(kPythonLayerSource, "python/python_layer.py", "exec");
    builtins.attr("exec")(code, m.attr("__dict__"));
}

}  // namespace python
}  // namespace isoplane
