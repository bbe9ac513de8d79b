#include <pybind11/stl.h>

#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"

namespace parkbench::python {

std::unique_ptr<Environment> make_env(const EnvSpec& spec) {
  std::unique_ptr<Environment> env = std::make_unique<ParkingEnv>(spec.worlds, spec.config);
  if (spec.chunking) env = std::make_unique<ActionChunking>(std::move(env), *spec.chunking);
  return env;
}

namespace {
nlohmann::json parse_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
}
template <class T>
T parse_config(const std::string& text, const std::string& source) {
  const nlohmann::json j = parse_json(text, source);
  T value{};
  try {
    if (!j.is_null()) parkbench::io::read_into(j, value);
  } catch (const Error& e) {
    throw Error(source + ": " + e.message());
  }
  return value;
}
}  // namespace

EnvConfig parse_env_config(const std::string& json_text, const std::string& source) {
  return parse_config<EnvConfig>(json_text, source);
}
ActionChunkingConfig parse_chunking_config(const std::string& json_text) {
  return parse_config<ActionChunkingConfig>(json_text, "chunking");
}
CurriculumConfig parse_curriculum_config(const std::string& json_text) {
  return parse_config<CurriculumConfig>(json_text, "curriculum");
}

namespace {
[[noreturn]] void value_error(const std::string& message) { throw py::value_error(message); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += (d ? ", " : "") + std::to_string(a.shape(d)) + (a.ndim() == 1 ? "," : "");
  return s + ")";
}

//! The one shape an action may have, as the error messages write it.
std::string wanted_shape(int rows, int heads, bool batched) {
  if (!batched) return heads == 1 ? "() or a scalar" : "(" + std::to_string(heads) + ",)";
  if (heads == 1) return "(" + std::to_string(rows) + ",)";
  return "(" + std::to_string(rows) + ", " + std::to_string(heads) + ")";
}

}  // namespace

void parse_actions(py::handle action, int rows, int heads, int choices, bool batched, int* out) {
  const int total = rows * heads;
  // The action space's shape: () for Discrete, (heads,) for MultiDiscrete, a leading batch
  // axis for a vector env. Nothing else is taken, so step() and contains() agree.
  const int want_ndim = batched ? (heads == 1 ? 1 : 2) : (heads == 1 ? 0 : 1);
  // Fast path: a plain Python int (not bool) for a single choice.
  if (PyLong_Check(action.ptr()) && !PyBool_Check(action.ptr())) {
    if (want_ndim != 0)
      value_error("action: expected an integer array of shape " +
                  wanted_shape(rows, heads, batched) + ", got a scalar");
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(action.ptr(), &overflow);
    if (overflow || v < 0 || v >= choices)
      value_error("action = " + py::str(action).cast<std::string>() + " is out of range [0, " +
                  std::to_string(choices) + ")");
    out[0] = static_cast<int>(v);
    return;
  }
  if (PyBool_Check(action.ptr())) value_error("action: expected an integer, got bool");
  if (action.is_none()) value_error("action: expected an integer action, got None");
  py::array a = py::array::ensure(action);
  if (!a)
    value_error("action: expected an integer or an integer array, got " +
                py::str(py::type::handle_of(action)).cast<std::string>());
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    value_error("action: expected an integer dtype, got " + py::str(a.dtype()).cast<std::string>() +
                " (dtype kind '" + kind + "')");
  bool ok = a.ndim() == want_ndim;
  if (ok && want_ndim >= 1) ok = a.shape(0) == (batched ? rows : heads);
  if (ok && want_ndim == 2) ok = a.shape(1) == heads;
  if (!ok)
    value_error("action: expected shape " + wanted_shape(rows, heads, batched) + ", got " +
                shape_text(a));
  auto fail = [&](int k, const std::string& value) {
    value_error("action" + (total == 1 ? std::string() : "[" + std::to_string(k) + "]") + " = " +
                value + " is out of range [0, " + std::to_string(choices) + ")");
  };
  auto copy_checked = [&](const auto* data) {
    for (int k = 0; k < total; ++k) {
      const long long v = static_cast<long long>(data[k]);
      if (v < 0 || v >= choices) fail(k, std::to_string(v));
      out[k] = static_cast<int>(v);
    }
  };
  // int32 / int64 C-contiguous arrays are read in place; anything else is converted first.
  if (py::isinstance<py::array_t<std::int64_t, py::array::c_style>>(a)) {
    copy_checked(static_cast<const std::int64_t*>(a.data()));
  } else if (py::isinstance<py::array_t<std::int32_t, py::array::c_style>>(a)) {
    copy_checked(static_cast<const std::int32_t*>(a.data()));
  } else if (kind == 'u' && a.itemsize() == 8) {
    const auto b = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    const std::uint64_t* data = b.data();
    for (int k = 0; k < total; ++k) {
      if (data[k] >= static_cast<std::uint64_t>(choices)) fail(k, std::to_string(data[k]));
      out[k] = static_cast<int>(data[k]);
    }
  } else {
    const auto b = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    copy_checked(b.data());
  }
}

static void parse_reset_option(const std::string& key, py::handle value, ResetOptions& out);

ResetOptions parse_reset_options(py::handle options) {
  ResetOptions out;
  if (options.is_none()) return out;
  if (!py::isinstance<py::dict>(options))
    value_error("reset options: expected a dict or None, got " +
                py::str(py::type::handle_of(options)).cast<std::string>());
  for (const auto& [key_handle, value] : options.cast<py::dict>()) {
    const std::string key = py::str(key_handle).cast<std::string>();
    try {
      parse_reset_option(key, value, out);
    } catch (const py::cast_error&) {
      value_error("reset options '" + key + "': " + py::repr(value).cast<std::string>() +
                  " has the wrong type");
    }
  }
  return out;
}

static void parse_reset_option(const std::string& key, py::handle value, ResetOptions& out) {
  {
    if (key == "scenario_index") {
      if (!value.is_none()) out.scenario_index = value.cast<int>();
    } else if (key == "start") {
      if (value.is_none()) return;
      const auto v = value.cast<std::vector<double>>();
      if (v.size() != 3)
        value_error("reset options 'start': expected (x, y, heading_rad), got " +
                    std::to_string(v.size()) + " values");
      out.start = Pose{v[0], v[1], v[2]};
    } else if (key == "start_steer_rad") {
      if (!value.is_none()) out.start_steer_rad = value.cast<double>();
    } else {
      value_error("reset options: unknown key '" + key +
                  "' (known: scenario_index, start, start_steer_rad)");
    }
  }
}

py::tuple outcome_names() {
  // Leaked on purpose: destroying Python objects after the interpreter finalised would crash.
  static const py::tuple* names = [] {
    auto* tuple = new py::tuple(std::size(kOutcomeNames));
    for (std::size_t i = 0; i < std::size(kOutcomeNames); ++i)
      (*tuple)[i] = py::str(to_string(static_cast<Outcome>(i)));
    return tuple;
  }();
  return *names;
}

py::str outcome_name(Outcome outcome) {
  return outcome_names()[static_cast<std::size_t>(outcome)].cast<py::str>();
}

}  // namespace parkbench::python
