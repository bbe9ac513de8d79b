// parkbench._core.ParkingEnv: one env (ParkingEnv, optionally under ActionChunking) with the
// Gymnasium step/reset contract; the Python class parkbench.ParkingEnv wraps it.
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/render/svg_renderer.hpp"

namespace parkbench::python {
namespace {

class CoreEnv {
public:
  explicit CoreEnv(EnvSpec spec)
      : spec_(std::move(spec)),
        env_(make_env(spec_)),
        base_(find_parking_env(*env_)),
        obs_space_(env_->observation_space()),
        act_space_(env_->action_space()),
        action_(static_cast<std::size_t>(act_space_.heads), 0) {
    if (spec_.curriculum) {
      scheduler_.emplace(*spec_.curriculum);
      set_stage(spec_.curriculum_stage);
    }
  }

  py::tuple reset(std::optional<std::uint64_t> seed, py::handle options) {
    const ResetOptions reset_options = parse_reset_options(options);
    env_->reset(seed, reset_options, result_);
    started_ = true;
    done_ = false;
    return py::make_tuple(observation(), info());
  }

  py::tuple step(py::handle action) {
    if (!started_)
      throw std::runtime_error("ParkingEnv.step: call reset() before the first step()");
    if (done_)
      throw std::runtime_error(
          "ParkingEnv.step: the episode has ended (terminated or truncated); call reset() first");
    parse_actions(action, 1, act_space_.heads, act_space_.choices, false, action_.data());
    if (spec_.observe)
      env_->step(action_.data(), result_);
    else
      env_->step_unobserved(action_.data(), result_);
    env_steps_ += result_.info.primitive_steps > 0 ? result_.info.primitive_steps : 1;
    done_ = result_.terminated || result_.truncated;
    if (done_ && scheduler_) {
      scheduler_->record_episode(result_.info.outcome == Outcome::Goal);
      if (spec_.promote && scheduler_->maybe_promote(env_steps_)) scheduler_->apply(*base_);
    }
    py::object obs = spec_.observe || done_ ? py::object(observation()) : py::object(py::none());
    return py::make_tuple(std::move(obs), result_.reward, result_.terminated, result_.truncated,
                          info());
  }

  //! The episode so far, to draw: the scene from this episode's start, the driven path and
  //! footprints along it.
  std::pair<Scenario, render::SvgOptions> picture(double footprints_every_m) const {
    require_started("render");
    Scenario shown = base_->current_world().scenario();
    const auto& trajectory = base_->trajectory();
    render::SvgOptions options;
    options.path.reserve(trajectory.size());
    for (const TrajectoryPoint& p : trajectory)
      options.path.push_back({p.state.pose, p.state.steer_rad, p.direction >= 0 ? 1 : -1});
    shown.start = trajectory.front().state.pose;
    options.footprints_every_m = footprints_every_m;
    options.title = shown.name + "  step " + std::to_string(result_.info.steps) + "  " +
                    to_string(result_.info.outcome);
    options.vehicle = spec_.config.vehicle;
    return {std::move(shown), std::move(options)};
  }
  std::string render(double footprints_every_m) const {
    const auto [shown, options] = picture(footprints_every_m);
    return render::scenario_svg(shown, options);
  }
  //! The same picture as an (H, W, 3) uint8 image, the longer side `size_px` pixels.
  py::array_t<std::uint8_t> render_rgb(double footprints_every_m, double size_px) const {
    auto [shown, options] = picture(footprints_every_m);
    options.max_size_px = size_px;
    return rgb_array(render::scenario_rgb(shown, options));
  }

  //! sb3-contrib's action_masks(): head len(prefix)'s mask, given that the heads before it take
  //! `prefix` (a plain env has one head: the call without arguments is MaskablePPO's).
  py::array_t<bool> action_masks(const std::vector<int>& prefix) const {
    require_started("action_masks");
    if (prefix.size() >= static_cast<std::size_t>(act_space_.heads))
      throw py::value_error("ParkingEnv.action_masks: prefix of " + std::to_string(prefix.size()) +
                            " choices for an action of " + std::to_string(act_space_.heads) +
                            " heads (at most heads - 1)");
    for (int choice : prefix)
      if (choice < 0 || choice >= act_space_.choices)
        throw py::value_error("ParkingEnv.action_masks: prefix choice " + std::to_string(choice) +
                              " outside [0, " + std::to_string(act_space_.choices) + ")");
    std::vector<std::uint8_t> row(static_cast<std::size_t>(act_space_.choices));
    env_->action_mask(prefix.data(), static_cast<int>(prefix.size()), row.data());
    py::array_t<bool> out(static_cast<py::ssize_t>(row.size()));
    auto v = out.mutable_unchecked<1>();
    for (std::size_t j = 0; j < row.size(); ++j) v(static_cast<py::ssize_t>(j)) = row[j] != 0;
    return out;
  }

  void set_stage(int stage) {
    if (!scheduler_)
      throw std::runtime_error("no curriculum: construct the env with curriculum=True or a config");
    CurriculumState state;
    state.stage = stage;
    state.stage_start_env_steps = env_steps_;
    scheduler_->restore(state);
    scheduler_->apply(*base_);
  }
  py::object stage() const {
    return scheduler_ ? py::object(py::int_(scheduler_->stage())) : py::none();
  }

  const ObservationSpace& obs_space() const { return obs_space_; }
  const ActionSpace& act_space() const { return act_space_; }
  std::int64_t env_steps() const { return env_steps_; }
  bool done() const { return done_; }
  py::tuple state() const {
    require_started("state");
    const VehicleState& s = base_->state();
    return py::make_tuple(s.pose.x, s.pose.y, s.pose.heading_rad, s.steer_rad);
  }
  py::array_t<double> trajectory() const {
    const auto& t = base_->trajectory();
    py::array_t<double> out({static_cast<py::ssize_t>(t.size()), py::ssize_t{5}});
    auto v = out.mutable_unchecked<2>();
    for (std::size_t k = 0; k < t.size(); ++k) {
      const auto i = static_cast<py::ssize_t>(k);
      v(i, 0) = t[k].state.pose.x;
      v(i, 1) = t[k].state.pose.y;
      v(i, 2) = t[k].state.pose.heading_rad;
      v(i, 3) = t[k].state.steer_rad;
      v(i, 4) = t[k].direction;
    }
    return out;
  }
  const Scenario& scene() const {
    require_started("scene");
    return base_->current_world().scenario();
  }
  std::vector<Scenario> scenes() const {
    std::vector<Scenario> out;
    for (const auto& w : spec_.worlds) out.push_back(w->scenario());
    return out;
  }
  int num_scenes() const { return static_cast<int>(spec_.worlds.size()); }

private:
  void require_started(const char* what) const {
    if (!started_)
      throw std::runtime_error(std::string("ParkingEnv.") + what + ": call reset() first");
  }
  //! Dict keys made once: building a str per key and step would cost ~1 µs a step.
  struct Keys {
    py::str ego{"ego"}, points{"points"}, mask{"mask"}, outcome{"outcome"},
        is_success{"is_success"}, steps{"steps"}, primitive_steps{"primitive_steps"},
        direction_change{"direction_change"}, idle{"idle"}, path_length_m{"path_length_m"},
        pivots{"pivots"}, position_error_m{"position_error_m"},
        heading_error_rad{"heading_error_rad"}, scenario_index{"scenario_index"};
  };
  static const Keys& keys() {
    static const Keys* k = new Keys;  // leaked on purpose, as outcome_name()'s strings
    return *k;
  }
  py::dict observation() const {
    const Keys& k = keys();
    const Observation& o = result_.observation;
    py::dict d;
    d[k.ego] = copy_array(o.ego.data(), {obs_space_.ego_dim});
    d[k.points] = copy_array(o.points.data(), {obs_space_.max_points, obs_space_.point_dim});
    d[k.mask] = copy_array(o.mask.data(), {obs_space_.max_points});
    return d;
  }
  py::dict info() const {
    const Keys& k = keys();
    const StepInfo& i = result_.info;
    py::dict d;
    d[k.outcome] = outcome_name(i.outcome);
    d[k.is_success] = py::bool_(i.outcome == Outcome::Goal);
    d[k.steps] = py::int_(i.steps);
    d[k.primitive_steps] = py::int_(i.primitive_steps);
    d[k.direction_change] = py::bool_(i.direction_change);
    d[k.idle] = py::bool_(i.idle);
    d[k.path_length_m] = py::float_(i.path_length_m);
    d[k.pivots] = py::int_(i.pivots);
    d[k.position_error_m] = py::float_(i.position_error_m);
    d[k.heading_error_rad] = py::float_(i.heading_error_rad);
    d[k.scenario_index] = py::int_(i.scenario_index);
    return d;
  }

  EnvSpec spec_;
  std::unique_ptr<Environment> env_;
  ParkingEnv* base_;
  ObservationSpace obs_space_;
  ActionSpace act_space_;
  std::vector<int> action_;
  StepResult result_;
  std::optional<CurriculumScheduler> scheduler_;
  std::int64_t env_steps_{0};
  bool started_{false};
  bool done_{false};
};

}  // namespace

EnvSpec make_spec(const std::vector<Scenario>& scenes, const std::string& config_json,
                  const std::string& config_source, const std::optional<std::string>& chunking_json,
                  const std::optional<std::string>& curriculum_json, int curriculum_stage,
                  bool promote, bool observe) {
  if (scenes.empty()) throw Error("scenarios: no scenes given");
  EnvSpec spec;
  spec.config = parse_env_config(config_json, config_source);
  spec.worlds = make_worlds(scenes, spec.config);
  if (chunking_json) spec.chunking = parse_chunking_config(*chunking_json);
  if (curriculum_json) spec.curriculum = parse_curriculum_config(*curriculum_json);
  spec.curriculum_stage = curriculum_stage;
  spec.promote = promote;
  spec.observe = observe;
  return spec;
}

void bind_parking_env(py::module_& m) {
  m.attr("OUTCOMES") = outcome_names();
  py::class_<CoreEnv>(m, "ParkingEnv",
                      "One parking env in C++ (see parkbench.ParkingEnv for the Gymnasium class).")
      .def(py::init([](const std::vector<Scenario>& scenes, const std::string& config_json,
                       const std::string& config_source, const std::optional<std::string>& chunking,
                       const std::optional<std::string>& curriculum, int curriculum_stage,
                       bool promote, bool observe) {
             return std::make_unique<CoreEnv>(make_spec(scenes, config_json, config_source,
                                                        chunking, curriculum, curriculum_stage,
                                                        promote, observe));
           }),
           py::arg("scenes"), py::arg("config_json") = "{}", py::arg("config_source") = "config",
           py::arg("chunking_json") = py::none(), py::arg("curriculum_json") = py::none(),
           py::arg("curriculum_stage") = 1, py::arg("promote") = true, py::arg("observe") = true)
      .def("reset", &CoreEnv::reset, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &CoreEnv::step, py::arg("action"))
      .def("render", &CoreEnv::render, py::arg("footprints_every_m") = 1.0)
      .def("render_rgb", &CoreEnv::render_rgb, py::arg("footprints_every_m") = 1.0,
           py::arg("size_px") = 600.0)
      .def("action_masks", &CoreEnv::action_masks, py::arg("prefix") = std::vector<int>{})
      .def("set_curriculum_stage", &CoreEnv::set_stage, py::arg("stage"))
      .def_property_readonly("curriculum_stage", &CoreEnv::stage)
      .def_property_readonly("ego_dim", [](const CoreEnv& e) { return e.obs_space().ego_dim; })
      .def_property_readonly("max_points",
                             [](const CoreEnv& e) { return e.obs_space().max_points; })
      .def_property_readonly("point_dim", [](const CoreEnv& e) { return e.obs_space().point_dim; })
      .def_property_readonly("low", [](const CoreEnv& e) { return e.obs_space().low; })
      .def_property_readonly("high", [](const CoreEnv& e) { return e.obs_space().high; })
      .def_property_readonly("heads", [](const CoreEnv& e) { return e.act_space().heads; })
      .def_property_readonly("choices", [](const CoreEnv& e) { return e.act_space().choices; })
      .def_property_readonly("env_steps", &CoreEnv::env_steps)
      .def_property_readonly("done", &CoreEnv::done)
      .def_property_readonly("state", &CoreEnv::state)
      .def_property_readonly("trajectory", &CoreEnv::trajectory)
      .def_property_readonly("scene", &CoreEnv::scene)
      .def_property_readonly("scenes", &CoreEnv::scenes)
      .def_property_readonly("num_scenes", &CoreEnv::num_scenes);
}

}  // namespace parkbench::python
