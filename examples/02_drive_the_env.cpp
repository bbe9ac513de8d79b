// Example 02: drive the ParkingEnv by hand.
//
// Loads one bundled scenario (the perpendicular slot in scenarios/, or a file given on the
// command line), resets the Gym-style environment at the logged start and plays a scripted
// manoeuvre of primitive actions (paper appendix D) that parks rear-in: forward along the aisle,
// pre-steer, one reversing arc into the slot. Every step prints its Eq. (2) reward and flags; at
// the end the episode's info (outcome, steps, path length, pivots, remaining errors) is printed.
// The script is tuned to this one scene; on another file it just shows the interface.
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace parkbench;
  try {
    const fs::path file =
        argc > 1 ? fs::path(argv[1])
                 : fs::path(PARKBENCH_EXAMPLE_SCENARIO_DIR) / "perpendicular_slot.json";
    const EnvConfig config;  // the paper's rewards, tolerances and vehicle
    ParkingEnv env(make_worlds({load_scenario(file)}, config), config);

    StepResult result;
    env.reset(0, {}, result);
    const ObservationSpace space = env.observation_space();
    std::printf("%s: ego_dim %d, %d points; target in ego frame (%.2f, %.2f) x %.0f m\n",
                file.filename().string().c_str(), space.ego_dim, space.max_points,
                result.observation.ego[0], result.observation.ego[1],
                config.observation.sensing_range_m);

    // (primitive index, repetitions), see ActionSet for the names: drive past the slot, steer to
    // full right lock on the spot, reverse along the 4.8 m minimum-radius arc (W_B / tan 32 deg)
    // so that the neighbour's corner stays inside the turning circle, straighten the wheels and
    // reverse into the slot until the goal tolerance is met.
    const std::vector<std::pair<int, int>> script{{1, 143}, {6, 4}, {4, 94}, {7, 4}, {4, 40}};
    for (const auto& [action, repeats] : script) {
      for (int i = 0; i < repeats; ++i) {
        int a = action;
        env.step(&a, result);
        const VehicleState& s = env.state();
        std::printf(
            "step %3d  %-22s reward %+6.3f  pose (%6.2f, %6.2f, %6.1f deg)%s%s%s\n",
            result.info.steps, config.actions.primitives[static_cast<std::size_t>(a)].name,
            result.reward, s.pose.x, s.pose.y, rad_to_deg(s.pose.heading_rad),
            result.info.direction_change ? "  [direction change]" : "",
            result.info.idle ? "  [idle]" : "",
            result.terminated ? "  [terminated]" : (result.truncated ? "  [truncated]" : ""));
        if (result.terminated || result.truncated) break;
      }
      if (result.terminated || result.truncated) break;
    }
    const StepInfo& info = result.info;
    std::printf(
        "outcome %s after %d steps: path %.2f m, %d pivots, position error %.2f m, "
        "heading error %.1f deg, %zu obstacle points observed\n",
        to_string(info.outcome), info.steps, info.path_length_m, info.pivots, info.position_error_m,
        rad_to_deg(info.heading_error_rad), env.observed_point_indices().size());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
