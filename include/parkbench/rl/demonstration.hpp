#pragma once
// Demonstrations: primitive action sequences that drive ParkingEnv from a start state to the goal
// (made by the primitive A* expert, train/demonstration_search.hpp), their JSON file, and
// their replay into (observation, chunk action, return) samples for behaviour cloning.
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench::rl {

struct Demonstration {
  std::string scenario;      //!< the scenario's name (file stem); matched against the worlds
  VehicleState start{};      //!< start state, steering included; no motion before it
  std::vector<int> actions;  //!< primitive indices, 0..7; the last one reaches the goal
};

//! Writes `demos` as JSON, atomically. Throws parkbench::Error on an I/O failure.
void save_demonstrations(const std::vector<Demonstration>& demos,
                         const std::filesystem::path& file);
//! Reads and validates a demonstrations file; throws parkbench::Error naming the file and the
//! entry on malformed JSON, missing fields, non-finite numbers or out-of-range actions.
std::vector<Demonstration> load_demonstrations(const std::filesystem::path& file);

//! The states `demo` passes through under `env`'s model: its start, then the result of every
//! action but the last (the goal step's result is left out).
std::vector<VehicleState> demonstration_path(const Demonstration& demo, const EnvConfig& env);

//! The states each demonstration passes through (demonstration_path),
//! grouped by the index of its scenario in `worlds`, for Demonstration curriculum stages.
//! Demonstrations of scenarios not in `worlds`, and those with a state that collides under the
//! world's checker (an env with a wider safety margin than the expert's), are left out.
DemonstrationStates demonstration_states(const std::vector<Demonstration>& demos,
                                         const WorldSet& worlds, const EnvConfig& env);

//! Behaviour-cloning samples: one per chunked decision.
struct DemoSamples {
  std::vector<Observation> observations;
  std::vector<int> actions;     //!< heads per sample, row-major (padding: the last primitive)
  std::vector<float> returns;   //!< undiscounted return from the decision to the goal
  std::vector<int> demo_index;  //!< the demonstration each sample came from
  //! With an action mask (EnvConfig::action_mask): heads * choices bytes per sample, 1 = allowed
  //! (each head's in the state the earlier heads reach); empty without one.
  std::vector<std::uint8_t> masks;
  int heads{1};
  int choices{8};
  int size() const { return static_cast<int>(observations.size()); }
};

//! Why a demonstration gave no samples.
struct ReplayFailure {
  int demo_index{0};
  std::string reason;
};

//! Replays every demonstration in ParkingEnv (over `worlds`, under `env`) wrapped in
//! ActionChunking `chunking`, and records each decision's observation, the next `horizon`
//! primitives (Sequence) or the repeated one (Repeat: only demonstrations whose runs fit), and the
//! return to go. A demonstration whose scenario is not among `worlds`, or whose replay does not
//! end at the goal, is skipped and listed in `failures` (if given). Deterministic.
DemoSamples replay_demonstrations(const std::vector<Demonstration>& demos, const WorldSet& worlds,
                                  const EnvConfig& env, const ActionChunkingConfig& chunking,
                                  std::vector<ReplayFailure>* failures = nullptr);

}  // namespace parkbench::rl
