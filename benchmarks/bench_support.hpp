#pragma once
// Shared by the benchmarks: which scenarios they measure on.
#include <cstdlib>
#include <filesystem>

#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace parkbench::bench {

//! $PARKBENCH_DATA if set, else the shared ParkBench copy, else the bundled scenarios.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  if (std::filesystem::is_directory(PARKBENCH_BENCH_SHARED_DIR)) return PARKBENCH_BENCH_SHARED_DIR;
  return PARKBENCH_BENCH_SCENARIO_DIR;
}

//! Worlds for every scenario of data_dir(), with the default EnvConfig; built once.
inline const WorldSet& worlds() {
  static const WorldSet set = make_worlds(load_scenario_dir(data_dir()), EnvConfig{});
  return set;
}

}  // namespace parkbench::bench
