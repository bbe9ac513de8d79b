// The extension module parkbench._core; the Python package parkbench (python/parkbench/) builds
// the public, Gymnasium-shaped API on top of it.
#include <spdlog/spdlog.h>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"

namespace parkbench::python {
void bind_scenes(py::module_& m);
void bind_parking_env(py::module_& m);
void bind_vector_env(py::module_& m);
void bind_planning(py::module_& m);
void bind_generator(py::module_& m);
}  // namespace parkbench::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "parkbench C++ core (use the parkbench package, not this module)";
  // Every parkbench::Error is bad input (a file, a config key, a value): a ValueError subclass
  // carrying the C++ message.
  py::register_exception<parkbench::Error>(m, "Error", PyExc_ValueError);
  parkbench::python::bind_scenes(m);
  parkbench::python::bind_parking_env(m);
  parkbench::python::bind_vector_env(m);
  parkbench::python::bind_planning(m);
  parkbench::python::bind_generator(m);
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const spdlog::level::level_enum value = spdlog::level::from_str(level);
        if (value == spdlog::level::off && level != "off")
          throw py::value_error(
              "set_log_level: '" + level +
              "' is not one of trace, debug, info, warning, error, critical, off");
        spdlog::set_level(value);
      },
      py::arg("level"), "Level of the library's log messages (default \"info\"; on stdout).");
}
