#pragma once
// Shared pieces of the pybind11 module parkbench._core: building envs from the Python-side
// arguments, turning Python actions into the ints the C++ envs take, and NumPy helpers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/render/raster.hpp"

namespace parkbench::python {

namespace py = pybind11;

//! What ParkingEnv and VectorEnv are built from (the Python constructors' keyword arguments).
struct EnvSpec {
  WorldSet worlds;
  EnvConfig config{};
  std::optional<ActionChunkingConfig> chunking;  //!< none: one primitive per step
  std::optional<CurriculumConfig> curriculum;    //!< none: the logged starts
  int curriculum_stage{1};                       //!< 1-based start stage of the curriculum
  bool promote{true};                            //!< the scheduler promotes by its rule
  bool observe{true};  //!< false: steps skip the observation (the speed mode)
};

//! One env as the spec says: ParkingEnv, under ActionChunking when asked. The curriculum stage
//! is applied by the caller (it owns the scheduler).
std::unique_ptr<Environment> make_env(const EnvSpec& spec);

//! The env config from JSON text; `source` names it in the error ("config", a file name).
EnvConfig parse_env_config(const std::string& json_text, const std::string& source);
ActionChunkingConfig parse_chunking_config(const std::string& json_text);
CurriculumConfig parse_curriculum_config(const std::string& json_text);

//! Checks a Python action against `rows` x `heads` choices in [0, choices) and writes it to
//! `out` (rows * heads ints, row-major). Accepts exactly what the action space's `contains`
//! accepts: unbatched (one env), a Python int or NumPy integer scalar (shape ()) when heads == 1,
//! else an integer array (or sequence) of shape (heads,); batched (a vector env's space), shape
//! (rows,) when heads == 1, else (rows, heads). Throws ValueError naming the shape, dtype or the
//! out-of-range entry; never clamps.
void parse_actions(py::handle action, int rows, int heads, int choices, bool batched, int* out);

//! A new NumPy array with a copy of `count` values (shape `shape`).
template <class T>
py::array_t<T> copy_array(const T* data, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  const py::ssize_t n = out.size();
  std::copy(data, data + n, out.mutable_data());
  return out;
}

//! A picture as Gymnasium's "rgb_array": a new (height, width, 3) uint8 array.
inline py::array_t<std::uint8_t> rgb_array(const render::RgbImage& image) {
  return copy_array(image.pixels.data(), {image.height, image.width, 3});
}

//! The ResetOptions of a Gymnasium `options` dict: "scenario_index", "start" (x, y, heading_rad)
//! and "start_steer_rad"; any other key is a ValueError.
ResetOptions parse_reset_options(py::handle options);

//! The names of kOutcomeNames, indexed by Outcome value (the VectorEnv's info["outcome"] codes),
//! interned once: the module's OUTCOMES.
py::tuple outcome_names();
//! The Python info value of an outcome ("running", "goal", ...): an item of outcome_names().
py::str outcome_name(Outcome outcome);

}  // namespace parkbench::python
