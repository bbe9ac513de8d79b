#pragma once
// Curriculum learning, paper sections 3.2 and 4.1 (Figure "cl") and appendix C: the scheduler
// that promotes between the 8 stages. The stages' settings are in env/curriculum_config.hpp,
// how a stage spawns its starts in env/curriculum_spawn.hpp (both included here).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/env/curriculum_config.hpp"
#include "parkbench/env/curriculum_spawn.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

class VectorEnv;

//! A promotion, for logging: message() = "curriculum: stage 3 -> 4 at 1.2M steps (success 0.83
//! over 200)".
struct PromotionEvent {
  int from_stage{1};
  int to_stage{2};
  std::int64_t env_steps{0};
  double success_rate{0.0};  //!< window success rate (SuccessRate rule)
  int window{0};             //!< episodes in the window
  std::string message() const;
};

//! Checkpointable state of a scheduler.
struct CurriculumState {
  int stage{1};                           //!< 1-based
  std::int64_t stage_start_env_steps{0};  //!< env step count when the stage began
  std::int64_t episodes_in_stage{0};
  std::vector<std::uint8_t> window{};  //!< recent outcomes (1 = success), oldest first
};

//! Holds the current stage and decides promotions. Not thread-safe: call it from the learner's
//! thread, between vector-env steps.
class CurriculumScheduler {
public:
  explicit CurriculumScheduler(CurriculumConfig config = {});

  int stage() const { return stage_; }  //!< 1-based, 1 .. num_stages()
  int num_stages() const { return static_cast<int>(config_.stages.size()); }
  const CurriculumStage& current() const {
    return config_.stages[static_cast<std::size_t>(stage_ - 1)];
  }
  const CurriculumConfig& config() const { return config_; }

  void record_episode(bool success);
  //! Success rate over the window (0 if empty) and the episodes in it.
  double success_rate() const;
  int window_size() const { return count_; }
  std::int64_t episodes_in_stage() const { return episodes_in_stage_; }

  //! Promotes by one stage if the rule says so; `env_steps` is the total so far. Calls the
  //! promotion callback (if any) and returns true on promotion. Never past the last stage.
  bool maybe_promote(std::int64_t env_steps);
  void set_promotion_callback(std::function<void(const PromotionEvent&)> callback) {
    on_promote_ = std::move(callback);
  }

  //! Applies the current stage to every ParkingEnv of `envs` (found through wrappers);
  //! throws parkbench::Error if some env has none.
  void apply(VectorEnv& envs) const;
  void apply(ParkingEnv& env) const { apply_curriculum_stage(env, config_, stage_, demos_); }
  //! The demonstrations Demonstration stages spawn on (from the next apply() on).
  void set_demonstrations(std::shared_ptr<const DemonstrationStates> demos) {
    demos_ = std::move(demos);
  }

  CurriculumState state() const;
  //! Throws parkbench::Error on a state that does not fit this config.
  void restore(const CurriculumState& state);

private:
  void clear_window();

  CurriculumConfig config_;
  int stage_{1};
  std::int64_t stage_start_env_steps_{0};
  std::int64_t episodes_in_stage_{0};
  std::vector<std::uint8_t> ring_;  // window_episodes slots
  int head_{0};                     // next slot to write
  int count_{0};
  int successes_{0};
  std::function<void(const PromotionEvent&)> on_promote_;
  std::shared_ptr<const DemonstrationStates> demos_;
};

}  // namespace parkbench
