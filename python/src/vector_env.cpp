// parkbench._core.VectorEnv: N envs stepped in C++ per call (parkbench::VectorEnv, same-step
// auto-reset), results in NumPy arrays that the C++ side writes in place.
#include "parkbench/env/vector_env.hpp"

#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/render/svg_renderer.hpp"

namespace parkbench::python {

EnvSpec make_spec(const std::vector<Scenario>& scenes, const std::string& config_json,
                  const std::string& config_source, const std::optional<std::string>& chunking_json,
                  const std::optional<std::string>& curriculum_json, int curriculum_stage,
                  bool promote, bool observe);

namespace {

//! The per-env info fields as arrays, one entry per env; the Python dict holds these arrays.
struct InfoArrays {
  py::array_t<std::int8_t> outcome;
  py::array_t<bool> is_success, direction_change, idle;
  py::array_t<std::int32_t> steps, primitive_steps, pivots, scenario_index;
  py::array_t<double> path_length_m, position_error_m, heading_error_rad;
  py::dict dict;

  explicit InfoArrays(py::ssize_t n)
      : outcome(n),
        is_success(n),
        direction_change(n),
        idle(n),
        steps(n),
        primitive_steps(n),
        pivots(n),
        scenario_index(n),
        path_length_m(n),
        position_error_m(n),
        heading_error_rad(n) {
    dict["outcome"] = outcome;
    dict["is_success"] = is_success;
    dict["steps"] = steps;
    dict["primitive_steps"] = primitive_steps;
    dict["direction_change"] = direction_change;
    dict["idle"] = idle;
    dict["path_length_m"] = path_length_m;
    dict["pivots"] = pivots;
    dict["position_error_m"] = position_error_m;
    dict["heading_error_rad"] = heading_error_rad;
    dict["scenario_index"] = scenario_index;
    std::fill_n(flag(is_success), n, false);
    std::fill_n(flag(direction_change), n, false);
    std::fill_n(flag(idle), n, false);
  }
  static bool* flag(py::array_t<bool>& a) { return a.mutable_data(); }
  void write(py::ssize_t k, const StepInfo& i) {
    outcome.mutable_data()[k] = static_cast<std::int8_t>(i.outcome);
    flag(is_success)[k] = i.outcome == Outcome::Goal;
    flag(direction_change)[k] = i.direction_change;
    flag(idle)[k] = i.idle;
    steps.mutable_data()[k] = i.steps;
    primitive_steps.mutable_data()[k] = i.primitive_steps;
    pivots.mutable_data()[k] = i.pivots;
    scenario_index.mutable_data()[k] = i.scenario_index;
    path_length_m.mutable_data()[k] = i.path_length_m;
    position_error_m.mutable_data()[k] = i.position_error_m;
    heading_error_rad.mutable_data()[k] = i.heading_error_rad;
  }
};

//! Observation batches [N x ...] and the dict {"ego", "points", "mask"} that shows them.
struct ObsArrays {
  py::array_t<float> ego, points, mask;
  py::dict dict;
  ObsArrays(py::ssize_t n, const ObservationSpace& s)
      : ego({n, py::ssize_t{s.ego_dim}}),
        points({n, py::ssize_t{s.max_points}, py::ssize_t{s.point_dim}}),
        mask({n, py::ssize_t{s.max_points}}) {
    std::fill_n(ego.mutable_data(), ego.size(), 0.0f);
    std::fill_n(points.mutable_data(), points.size(), 0.0f);
    std::fill_n(mask.mutable_data(), mask.size(), 0.0f);
    dict["ego"] = ego;
    dict["points"] = points;
    dict["mask"] = mask;
  }
  void write_row(py::ssize_t k, const Observation& o) {
    auto row = [k](const std::vector<float>& src, py::array_t<float>& dst) {
      const py::ssize_t len = dst.size() / dst.shape(0);
      const py::ssize_t n = std::min<py::ssize_t>(len, static_cast<py::ssize_t>(src.size()));
      float* out = dst.mutable_data() + k * len;
      std::copy(src.begin(), src.begin() + n, out);
      std::fill(out + n, out + len, 0.0f);
    };
    row(o.ego, ego);
    row(o.points, points);
    row(o.mask, mask);
  }
};

//! Gymnasium's vector info layout: next to each key, "_key" says which envs have it.
void add_key_masks(py::dict& d, const py::object& mask) {
  std::vector<std::string> keys;
  for (const auto& item : d) keys.push_back(item.first.cast<std::string>());
  for (const std::string& key : keys) d[py::str("_" + key)] = mask;
}

class CoreVectorEnv {
public:
  CoreVectorEnv(EnvSpec spec, int num_envs, int num_threads, bool copy)
      : spec_(std::move(spec)),
        envs_(std::make_shared<VectorEnv>([this](int) { return make_env(spec_); },
                                          vector_config(num_envs, num_threads, spec_.observe))),
        n_(envs_->num_envs()),
        copy_(copy),
        actions_(static_cast<std::size_t>(n_ * envs_->action_space().heads)),
        obs_(n_, envs_->observation_space()),
        final_obs_(n_, envs_->observation_space()),
        info_(n_),
        final_info_(n_),
        done_(n_),
        episode_return_(n_),
        episode_length_(n_),
        episode_decisions_(n_) {
    std::fill_n(done_.mutable_data(), n_, false);
    std::fill_n(episode_return_.mutable_data(), n_, 0.0);
    std::fill_n(episode_length_.mutable_data(), n_, 0);
    std::fill_n(episode_decisions_.mutable_data(), n_, 0);
    final_info_.dict["episode_return"] = episode_return_;
    final_info_.dict["episode_length"] = episode_length_;
    final_info_.dict["episode_decisions"] = episode_decisions_;
    envs_->set_episode_callback([this](const EpisodeStats& s, const StepInfo&) {
      episode_return_.mutable_data()[s.env_index] = s.episode_return;
      episode_length_.mutable_data()[s.env_index] = s.length;
      episode_decisions_.mutable_data()[s.env_index] = s.decisions;
      if (scheduler_) scheduler_->record_episode(s.success);
    });
    if (spec_.curriculum) {
      scheduler_.emplace(*spec_.curriculum);
      set_stage(spec_.curriculum_stage);
    }
    // Zero-copy views of the C++ reward and flag vectors. Their base (a capsule sharing the
    // VectorEnv) keeps the memory alive as long as any view lives, without a reference cycle.
    const py::capsule owner(new std::shared_ptr<VectorEnv>(envs_),
                            [](void* p) { delete static_cast<std::shared_ptr<VectorEnv>*>(p); });
    const py::ssize_t n = n_;
    rewards_ = py::array_t<double>({n}, {py::ssize_t{sizeof(double)}}, envs_->rewards(), owner);
    terminated_ = py::array(py::dtype("bool"), {n}, {py::ssize_t{1}}, envs_->terminated(), owner);
    truncated_ = py::array(py::dtype("bool"), {n}, {py::ssize_t{1}}, envs_->truncated(), owner);
    // Views that Python cannot write through: the C++ side owns the memory.
    rewards_.attr("flags").attr("writeable") = false;
    terminated_.attr("flags").attr("writeable") = false;
    truncated_.attr("flags").attr("writeable") = false;
    infos_ = py::dict();
    for (const auto& [key, value] : info_.dict) infos_[key] = value;
    // Every env reports every key each step: one all-true, read-only mask for all of them.
    all_envs_ = py::array_t<bool>(n);
    std::fill_n(all_envs_.mutable_data(), n, true);
    all_envs_.attr("flags").attr("writeable") = false;
    add_key_masks(infos_, all_envs_);
    add_key_masks(final_info_.dict, done_);
    infos_["final_obs"] = final_obs_.dict;
    infos_["_final_obs"] = done_;
    infos_["final_info"] = final_info_.dict;
    infos_["_final_info"] = done_;
  }

  py::tuple reset(std::optional<std::uint64_t> seed, py::handle options) {
    if (!options.is_none())
      throw py::value_error(
          "VectorEnv.reset: options are not supported (only a seed); use "
          "parkbench.ParkingEnv for per-episode options");
    {
      py::gil_scoped_release release;
      envs_->reset(seed);
    }
    started_ = true;
    bool* done = done_.mutable_data();
    for (py::ssize_t k = 0; k < n_; ++k) {
      done[k] = false;
      info_.write(k, envs_->result(static_cast<int>(k)).info);
      obs_.write_row(k, envs_->result(static_cast<int>(k)).observation);
    }
    return py::make_tuple(out(obs_.dict), out(infos_));
  }

  py::tuple step(py::handle actions) {
    if (!started_) throw std::runtime_error("VectorEnv.step: call reset() before the first step()");
    const ActionSpace space = envs_->action_space();
    parse_actions(actions, n_, space.heads, space.choices, true, actions_.data());
    {
      py::gil_scoped_release release;
      envs_->step(actions_.data());
    }
    if (scheduler_ && spec_.promote && scheduler_->maybe_promote(envs_->env_steps()))
      scheduler_->apply(*envs_);
    bool* done = done_.mutable_data();
    for (py::ssize_t k = 0; k < n_; ++k) {
      const int i = static_cast<int>(k);
      done[k] = envs_->done(i);
      info_.write(k, envs_->result(i).info);
      if (spec_.observe || done[k]) obs_.write_row(k, envs_->result(i).observation);
      if (done[k]) {
        final_obs_.write_row(k, envs_->final_observation(i));
        final_info_.write(k, envs_->final_info(i));
      }
    }
    return py::make_tuple(spec_.observe ? out(obs_.dict) : py::object(py::none()), out(rewards_),
                          out(terminated_), out(truncated_), out(infos_));
  }

  //! Env `index`'s episode so far, to draw (as ParkingEnv's picture).
  std::pair<Scenario, render::SvgOptions> picture(int index, double footprints_every_m) {
    if (index < 0 || index >= n_)
      throw py::index_error("VectorEnv.render: env index " + std::to_string(index) +
                            " out of range [0, " + std::to_string(n_) + ")");
    if (!started_) throw std::runtime_error("VectorEnv.render: call reset() first");
    const ParkingEnv* env = find_parking_env(envs_->env(index));
    Scenario shown = env->current_world().scenario();
    render::SvgOptions options;
    for (const TrajectoryPoint& p : env->trajectory())
      options.path.push_back({p.state.pose, p.state.steer_rad, p.direction >= 0 ? 1 : -1});
    shown.start = env->trajectory().front().state.pose;
    options.footprints_every_m = footprints_every_m;
    options.title = shown.name + "  env " + std::to_string(index);
    options.vehicle = spec_.config.vehicle;
    return {std::move(shown), std::move(options)};
  }
  std::string render(int index, double footprints_every_m) {
    const auto [shown, options] = picture(index, footprints_every_m);
    return render::scenario_svg(shown, options);
  }
  py::array_t<std::uint8_t> render_rgb(int index, double footprints_every_m, double size_px) {
    auto [shown, options] = picture(index, footprints_every_m);
    options.max_size_px = size_px;
    return rgb_array(render::scenario_rgb(shown, options));
  }

  void set_stage(int stage) {
    if (!scheduler_)
      throw std::runtime_error("no curriculum: construct the env with curriculum=True or a config");
    CurriculumState state;
    state.stage = stage;
    state.stage_start_env_steps = envs_->env_steps();
    scheduler_->restore(state);
    scheduler_->apply(*envs_);
  }
  py::object stage() const {
    return scheduler_ ? py::object(py::int_(scheduler_->stage())) : py::none();
  }

  int num_envs() const { return static_cast<int>(n_); }
  const VectorEnv& envs() const { return *envs_; }

private:
  static VectorEnvConfig vector_config(int num_envs, int num_threads, bool observe) {
    VectorEnvConfig c{num_envs, num_threads};
    c.observe = observe;
    c.validate();
    return c;
  }
  py::object out(const py::object& value) const {
    if (!copy_) return value;
    if (py::isinstance<py::dict>(value)) {
      py::object done_copy;
      return copy_dict(value.cast<py::dict>(), done_copy);
    }
    return value.attr("copy")();
  }
  //! A dict of copies of every array (and nested dict) of `d`, except the read-only all-true
  //! mask, which is shared; done_ (the mask of several keys) is copied once into `done_copy`.
  py::dict copy_dict(const py::dict& d, py::object& done_copy) const {
    py::dict copied;
    for (const auto& [key, value] : d) {
      if (value.is(all_envs_)) {
        copied[key] = value;
      } else if (value.is(done_)) {
        if (!done_copy) done_copy = done_.attr("copy")();
        copied[key] = done_copy;
      } else if (py::isinstance<py::dict>(value)) {
        copied[key] = copy_dict(value.cast<py::dict>(), done_copy);
      } else if (py::isinstance<py::array>(value)) {
        copied[key] = value.attr("copy")();
      } else {
        copied[key] = value;
      }
    }
    return copied;
  }

  EnvSpec spec_;
  std::shared_ptr<VectorEnv> envs_;
  py::ssize_t n_;
  bool copy_;
  std::vector<int> actions_;
  ObsArrays obs_, final_obs_;
  InfoArrays info_, final_info_;
  py::array_t<bool> done_;
  py::array_t<bool> all_envs_;  // the "_key" mask of every info key: all true, read-only
  py::array_t<double> episode_return_;
  py::array_t<std::int32_t> episode_length_, episode_decisions_;
  py::array_t<double> rewards_;
  py::array terminated_, truncated_;
  py::dict infos_;
  std::optional<CurriculumScheduler> scheduler_;
  bool started_{false};
};

}  // namespace

void bind_vector_env(py::module_& m) {
  py::class_<CoreVectorEnv>(m, "VectorEnv",
                            "N parking envs stepped in C++ (see parkbench.VectorEnv).")
      .def(py::init([](const std::vector<Scenario>& scenes, int num_envs, int num_threads,
                       bool copy, const std::string& config_json, const std::string& config_source,
                       const std::optional<std::string>& chunking,
                       const std::optional<std::string>& curriculum, int curriculum_stage,
                       bool promote, bool observe) {
             return std::make_unique<CoreVectorEnv>(
                 make_spec(scenes, config_json, config_source, chunking, curriculum,
                           curriculum_stage, promote, observe),
                 num_envs, num_threads, copy);
           }),
           py::arg("scenes"), py::arg("num_envs"), py::arg("num_threads") = 1,
           py::arg("copy") = true, py::arg("config_json") = "{}",
           py::arg("config_source") = "config", py::arg("chunking_json") = py::none(),
           py::arg("curriculum_json") = py::none(), py::arg("curriculum_stage") = 1,
           py::arg("promote") = true, py::arg("observe") = true)
      .def("reset", &CoreVectorEnv::reset, py::arg("seed") = py::none(),
           py::arg("options") = py::none())
      .def("step", &CoreVectorEnv::step, py::arg("actions"))
      .def("render", &CoreVectorEnv::render, py::arg("index") = 0,
           py::arg("footprints_every_m") = 1.0)
      .def("render_rgb", &CoreVectorEnv::render_rgb, py::arg("index") = 0,
           py::arg("footprints_every_m") = 1.0, py::arg("size_px") = 600.0)
      .def("set_curriculum_stage", &CoreVectorEnv::set_stage, py::arg("stage"))
      .def_property_readonly("curriculum_stage", &CoreVectorEnv::stage)
      .def_property_readonly("num_envs", &CoreVectorEnv::num_envs)
      .def_property_readonly("num_threads",
                             [](const CoreVectorEnv& e) { return e.envs().num_threads(); })
      .def_property_readonly(
          "ego_dim", [](const CoreVectorEnv& e) { return e.envs().observation_space().ego_dim; })
      .def_property_readonly(
          "max_points",
          [](const CoreVectorEnv& e) { return e.envs().observation_space().max_points; })
      .def_property_readonly(
          "point_dim",
          [](const CoreVectorEnv& e) { return e.envs().observation_space().point_dim; })
      .def_property_readonly(
          "low", [](const CoreVectorEnv& e) { return e.envs().observation_space().low; })
      .def_property_readonly(
          "high", [](const CoreVectorEnv& e) { return e.envs().observation_space().high; })
      .def_property_readonly("heads",
                             [](const CoreVectorEnv& e) { return e.envs().action_space().heads; })
      .def_property_readonly("choices",
                             [](const CoreVectorEnv& e) { return e.envs().action_space().choices; })
      .def_property_readonly("env_steps",
                             [](const CoreVectorEnv& e) { return e.envs().env_steps(); })
      .def_property_readonly("episodes",
                             [](const CoreVectorEnv& e) { return e.envs().episodes(); });
}

}  // namespace parkbench::python
