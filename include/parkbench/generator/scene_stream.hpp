#pragma once
// A stream of fresh training scenes, one per episode, instead of a fixed set: episode e's scene
// is a pure function of (config, request, e), so any worker can make any episode's scene, in any
// order and on any thread count, and a resumed run sees the scenes it would have seen.
#include <cstdint>
#include <string>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"

namespace parkbench::generator {

struct StreamRequest {
  Family family{Family::RearIn};
  std::string level;          //!< named level; empty = the family's default level
  std::uint64_t seed{0};      //!< the stream's seed, in the training range (never validation/test)
  double mirror_share{0.0};   //!< share of episodes whose scene is mirrored (scene_mirror.hpp)
  bool check_solvable{true};  //!< keep only candidates the generator's expert parks
};

//! Candidates one episode may try: episode e owns the indices [e * kStreamTries, (e + 1) *
//! kStreamTries) of the stream's seed, so no two episodes share a scene.
inline constexpr std::uint64_t kStreamTries = 16;

class SceneStream {
public:
  //! Throws parkbench::Error on an invalid config, an unknown level, a seed outside the training
  //! range or a mirror_share outside [0, 1].
  SceneStream(GeneratorConfig config, StreamRequest request);

  //! Episode `episode`'s scene: the first of its candidates that passes the solvability check,
  //! mirrored for a mirror_share of the episodes (chosen by a hash of seed and episode), named
  //! "<family>_<level>_<seed>_<index>[_mirror]". Throws parkbench::Error when none of its
  //! kStreamTries candidates passes (the level is too hard for the check's budgets).
  Scenario scene(std::uint64_t episode) const;
  //! scene(first), ..., scene(first + count - 1), made on `threads` threads; the same scenes in
  //! the same order for any thread count.
  std::vector<Scenario> scenes(std::uint64_t first, int count, int threads) const;

  const StreamRequest& request() const { return request_; }

private:
  GeneratorConfig config_;
  StreamRequest request_;
  std::string level_;  //!< the resolved level name
};

}  // namespace parkbench::generator
