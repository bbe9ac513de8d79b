#pragma once
// Where a training run's scenes come from: sets of the scene generator
// (generator/scene_generator.hpp), made in-process at the start of the run, and scenario
// folders. The seed range a set must lie in is how "never train on validation or test scenes"
// is enforced: TrainConfig::validate() rejects a training set outside kTrainSeedBegin ..
// kValidationSeedBegin, and a validation set outside the validation range.
#include <cstdint>
#include <string>
#include <vector>

namespace parkbench::rl {

//! One generated set: generate_set(config, {family, level, seed, n, threads, check_solvable}).
struct GeneratedScenes {
  std::string family{"rear_in"};  //!< rear_in, head_in, parallel or angled
  std::string level{};            //!< named generator level; empty = the family's default
  std::uint64_t seed{0};          //!< set seed (must lie in the range of the set's purpose)
  int n{1};                       //!< scenes in the set
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("family", self.family);
    v.field("level", self.level);
    v.field("seed", self.seed);
    v.field("n", self.n);
  }
};

//! What a run trains (or validates) on. The scene groups of the automatic curriculum follow
//! it: one group per (family, level) of the generated sets, in the order the levels first
//! appear for their family (that order is the family's difficulty order), and one per folder.
struct SceneSources {
  std::vector<GeneratedScenes> generated{};
  std::vector<std::string> folders{};  //!< scenario folders (every *.json), one group each
  std::string generator_config{};      //!< generator config JSON; empty = the built-in one
  bool check_solvable{true};           //!< keep only scenes the generator's expert parks
  int threads{2};                      //!< generator threads (results do not depend on it)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.list("generated", self.generated);
    v.field("folders", self.folders);
    v.field("generator_config", self.generator_config);
    v.field("check_solvable", self.check_solvable);
    v.field("threads", self.threads);
  }
  bool empty() const { return generated.empty() && folders.empty(); }
  //! Throws parkbench::Error naming `owner` and the field: n < 1, threads < 1, empty folder
  //! names, or a set seed outside [seed_begin, seed_end), which the message calls `range`.
  void validate(const std::string& owner, std::uint64_t seed_begin, std::uint64_t seed_end,
                const std::string& range) const;
};

}  // namespace parkbench::rl
