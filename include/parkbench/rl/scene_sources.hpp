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
  bool mirror{false};  //!< every scene mirrored left/right (a second, free set of the same seed)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("family", self.family);
    v.field("level", self.level);
    v.field("seed", self.seed);
    v.field("n", self.n);
    v.field("mirror", self.mirror);
  }
};

//! A stream of fresh scenes, one per training episode (generator/scene_stream.hpp: episode e's
//! scene is a pure function of the seed and e, so it is the same for any thread count).
struct StreamedScenes {
  std::string family{"rear_in"};  //!< rear_in, head_in, parallel or angled
  std::string level{};            //!< named generator level; empty = the family's default
  std::uint64_t seed{0};          //!< the stream's seed, in the training range
  double mirror_share{0.5};       //!< share of episodes whose scene is mirrored, in [0, 1]
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("family", self.family);
    v.field("level", self.level);
    v.field("seed", self.seed);
    v.field("mirror_share", self.mirror_share);
  }
};

//! What a run trains (or validates) on. The scene groups of the automatic curriculum follow
//! it: one group per (family, level) of the generated sets, in the order the levels first
//! appear for their family (that order is the family's difficulty order), and one per folder.
struct SceneSources {
  std::vector<GeneratedScenes> generated{};
  //! Streams of fresh scenes. Made by generator::SceneStream; the trainer does not take a stream
  //! yet, so make_scene_set() refuses them rather than train on the fixed sets alone.
  std::vector<StreamedScenes> streamed{};
  std::vector<std::string> folders{};  //!< scenario folders (every *.json), one group each
  std::string generator_config{};      //!< generator config JSON; empty = the built-in one
  bool check_solvable{true};           //!< keep only scenes the generator's expert parks
  int threads{2};                      //!< generator threads (results do not depend on it)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.list("generated", self.generated);
    v.list("streamed", self.streamed);
    v.field("folders", self.folders);
    v.field("generator_config", self.generator_config);
    v.field("check_solvable", self.check_solvable);
    v.field("threads", self.threads);
  }
  bool empty() const { return generated.empty() && folders.empty(); }
  //! Throws parkbench::Error naming `owner` and the field: n < 1, threads < 1, empty folder
  //! names, a set or stream seed outside [seed_begin, seed_end), which the message calls
  //! `range`, or a mirror_share outside [0, 1].
  void validate(const std::string& owner, std::uint64_t seed_begin, std::uint64_t seed_end,
                const std::string& range) const;
};

}  // namespace parkbench::rl
