#pragma once
// Where an episode of ParkingEnv starts: the hooks that choose its scenario and start state
// (the curricula plug in here).
#include <functional>

#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/rng.hpp"

namespace parkbench {

class World;

//! Chooses the start state of an episode (the curriculum plugs in here).
//! Must be thread-compatible: each env owns its own sampler or calls a const one.
using StartSampler = std::function<VehicleState(const World& world, int scenario_index, Rng& rng)>;
//! Chooses the scenario (index into the env's WorldSet) of an episode whose ResetOptions name
//! none, from the env's RNG (the automatic curriculum plugs in here). Same rules as StartSampler.
using ScenarioChooser = std::function<int(Rng& rng)>;

}  // namespace parkbench
