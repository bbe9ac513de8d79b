#pragma once
// parkbench_eval --sweep FILE: a list of planner settings evaluated one after the other on the
// same cases, one Markdown row each (docs/results.md, "Test-time aids";
// configs/sweeps/test_time_aids.json); with a list of perturbations too, a grid of per-seed
// successes, a row per perturbation and a column per setting (docs/results.md, "Robustness";
// configs/sweeps/robustness.json).
#include <optional>
#include <string>
#include <vector>

#include "parkbench/score/metrics.hpp"
#include "parkbench/score/perturbation.hpp"

namespace parkbench::cli {

//! One setting: applied on top of the command line's --config/--preset/--set.
struct SweepSetting {
  std::string label;                  //!< the row's name
  std::optional<std::string> preset;  //!< replaces the planner config's "preset"
  std::optional<std::string> set;     //!< overrides as --set takes them: "K=V,K=V"
  //! Cases spawned as curriculum stage K, as --spawn-stage K gives them (with the command line's
  //! --spawns and --seed); unset: the folder's logged starts.
  std::optional<int> spawn_stage;
};

//! One perturbation of the grid: replaces the command line's robustness options.
struct SweepPerturbation {
  std::string label;                 //!< the row's name
  score::Perturbation perturbation;  //!< seed unset: --seed, --seed + 1, ... per repeat
  int repeat{1};                     //!< seeds, as --repeat [1, 1000]
  std::string flags;  //!< the same as parkbench_eval flags, for the table: "--point-noise 0.05"
};

struct Sweep {
  std::vector<SweepSetting> settings;
  std::vector<SweepPerturbation> perturbations;  //!< empty: a row per setting
};

//! A sweep file, {"settings": [{"label": .., "preset": .., "set": .., "spawn_stage": K}, ...],
//! "perturbations":
//! [{"label": .., "perturb_start": "M,DEG", "point_noise": S, "keep_points": F, "repeat": N},
//! ...]} ("perturbations" optional); throws parkbench::Error naming the file, the entry and
//! the key.
Sweep load_sweep(const std::string& file);
//! load_sweep on the file's text (`source` names it in errors); fuzz/fuzz_sweep.cpp feeds it.
Sweep parse_sweep(const std::string& text, const std::string& source);

struct SweepRow {
  std::string label;
  score::Summary summary;
};

//! "| setting | success | time (ms) | distance (m) | pivots |" and a row per setting; the means
//! over the successes, "-" where none succeeded.
std::string format_sweep_table(const std::vector<SweepRow>& rows);

//! Successes of one setting under one perturbation, per seed.
struct SweepCell {
  std::vector<std::size_t> successes;  //!< one per seed
  std::size_t cases_per_seed{0};
};

//! "| perturbation | flags | SETTING | ... |" and a row per perturbation, each cell "a, b, c of
//! N (x %)": the successes of each seed and the rate over all. cells[p][s]: perturbation p,
//! setting s.
std::string format_sweep_grid(const Sweep& sweep, const std::vector<std::vector<SweepCell>>& cells);

}  // namespace parkbench::cli
