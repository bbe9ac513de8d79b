// parkbench._core: scenes (parkbench::Scenario) and their files, and SVG pictures of them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/render/svg_renderer.hpp"

namespace parkbench::python {

//! A path as the (K, 5) array [x, y, heading_rad, steer_rad, direction] the Python API uses.
py::array_t<double> path_to_array(const std::vector<PathPoint>& path) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{5}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    v(i, 0) = path[k].pose.x;
    v(i, 1) = path[k].pose.y;
    v(i, 2) = path[k].pose.heading_rad;
    v(i, 3) = path[k].steer_rad;
    v(i, 4) = path[k].direction;
  }
  return out;
}

//! The inverse of path_to_array; throws ValueError on another shape or a non-finite value.
std::vector<PathPoint> array_to_path(py::handle array) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || (a.shape(1) != 5 && a.shape(1) != 3))
    throw py::value_error(
        "path: expected an array of shape (K, 5) [x, y, heading_rad, "
        "steer_rad, direction] or (K, 3) [x, y, heading_rad]");
  const auto v = a.unchecked<2>();
  std::vector<PathPoint> path(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    PathPoint& p = path[static_cast<std::size_t>(i)];
    p.pose = {v(i, 0), v(i, 1), v(i, 2)};
    if (a.shape(1) == 5) {
      p.steer_rad = v(i, 3);
      p.direction = v(i, 4) < 0.0 ? -1 : 1;
    }
    if (!is_finite(p.pose) || !std::isfinite(p.steer_rad))
      throw py::value_error("path: row " + std::to_string(i) + " is not finite");
  }
  return path;
}

namespace {

LoaderConfig parse_loader_config(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw Error("loader: not valid JSON");
  LoaderConfig config;
  try {
    parkbench::io::read_into(j, config);
  } catch (const Error& e) {
    throw Error("loader: " + e.message());
  }
  return config;
}

py::tuple pose_tuple(const Pose& p) { return py::make_tuple(p.x, p.y, p.heading_rad); }
Pose tuple_pose(const std::vector<double>& v, const char* what) {
  if (v.size() != 3)
    throw py::value_error(std::string(what) + ": expected (x, y, heading_rad), got " +
                          std::to_string(v.size()) + " values");
  const Pose p{v[0], v[1], v[2]};
  if (!is_finite(p)) throw py::value_error(std::string(what) + ": must be finite");
  return p;
}
py::array_t<double> points_array(const std::vector<Point2>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) {
    v(static_cast<py::ssize_t>(k), 0) = points[k].x;
    v(static_cast<py::ssize_t>(k), 1) = points[k].y;
  }
  return out;
}

}  // namespace

void bind_scenes(py::module_& m) {
  py::class_<Scenario>(m, "Scene",
                       "A parking scene: start and target poses of the rear axle, obstacle "
                       "polylines and the points interpolated along them (world frame, metres).")
      .def_readonly("name", &Scenario::name)
      .def_readonly("source_path", &Scenario::source_path)
      .def_property(
          "start", [](const Scenario& s) { return pose_tuple(s.start); },
          [](Scenario& s, const std::vector<double>& v) { s.start = tuple_pose(v, "Scene.start"); },
          "Start pose (x, y, heading_rad) of the rear axle; settable.")
      .def_property(
          "target", [](const Scenario& s) { return pose_tuple(s.target); },
          [](Scenario& s, const std::vector<double>& v) {
            s.target = tuple_pose(v, "Scene.target");
          },
          "Target pose (x, y, heading_rad) of the rear axle; settable.")
      .def_property_readonly(
          "obstacles",
          [](const Scenario& s) {
            py::list out;
            for (const Polyline& p : s.obstacles) out.append(points_array(p.nodes));
            return out;
          },
          "The obstacle polylines, each a (K, 2) array.")
      .def_property_readonly(
          "obstacle_points", [](const Scenario& s) { return points_array(s.obstacle_points); },
          "The (M, 2) obstacle points the observation sees.")
      .def_readonly("dropped_outliers", &Scenario::dropped_outliers)
      .def(
          "copy", [](const Scenario& s) { return Scenario(s); }, "A copy (to change its start).")
      .def("to_json", &scenario_to_json, "The scene in ParkBench JSON.")
      .def(
          "save",
          [](const Scenario& s, const std::filesystem::path& file) { save_scenario(s, file); },
          py::arg("file"), "Writes the scene in ParkBench JSON (atomically).")
      .def("__repr__", [](const Scenario& s) {
        return "<parkbench.Scene '" + s.name + "': " + std::to_string(s.obstacles.size()) +
               " polylines, " + std::to_string(s.obstacle_points.size()) + " points>";
      });

  m.def(
      "load_scene",
      [](const std::filesystem::path& file, const std::string& loader_json) {
        return load_scenario(file, parse_loader_config(loader_json));
      },
      py::arg("file"), py::arg("loader_json") = "{}", "Loads one scene file.");
  m.def(
      "load_scene_dir",
      [](const std::filesystem::path& dir, const std::string& loader_json) {
        return load_scenario_dir(dir, parse_loader_config(loader_json));
      },
      py::arg("dir"), py::arg("loader_json") = "{}",
      "Loads every scene file of a folder, sorted by file name.");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source, const std::string& loader_json) {
        return parse_scenario(text, source, parse_loader_config(loader_json));
      },
      py::arg("text"), py::arg("source") = "text", py::arg("loader_json") = "{}",
      "Parses ParkBench JSON text.");
  m.def(
      "default_scene_dir",
      [](const std::filesystem::path& fallback) { return default_scenario_dir(fallback); },
      py::arg("fallback"));
  m.def(
      "render_svg",
      [](const Scenario& scene, py::object path, const std::string& title,
         double footprints_every_m, bool draw_points) {
        render::SvgOptions options;
        if (!path.is_none()) options.path = array_to_path(path);
        options.title = title;
        options.footprints_every_m = footprints_every_m;
        options.draw_points = draw_points;
        return render::scenario_svg(scene, options);
      },
      py::arg("scene"), py::arg("path") = py::none(), py::arg("title") = "",
      py::arg("footprints_every_m") = 0.0, py::arg("draw_points") = true);
}

}  // namespace parkbench::python
