#pragma once
// Procedural parking scenes in four families (rear-in, head-in, parallel, angled), written as
// ordinary Scenario values so that every tool and the ParkBench writer take them unchanged.
// Deterministic: (config, family, level, seed, index) gives the same scene on any machine and
// thread count. Contract shared by the generator, parkbench_generate and the evaluation suite.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/scene_families.hpp"
#include "parkbench/core/seed_ranges.hpp"
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::generator {

enum class Family { RearIn, HeadIn, Parallel, Angled };
inline constexpr config::Choice<Family> kFamilyNames[] = {{kSceneFamilyNames[0], Family::RearIn},
                                                          {kSceneFamilyNames[1], Family::HeadIn},
                                                          {kSceneFamilyNames[2], Family::Parallel},
                                                          {kSceneFamilyNames[3], Family::Angled}};
static_assert(std::size(kFamilyNames) == std::size(kSceneFamilyNames),
              "every scene family has a name in core/scene_families.hpp");
const char* to_string(Family family);  //!< its name in kFamilyNames
//! Throws parkbench::Error naming the unknown family and the known ones.
Family family_from_string(const std::string& name);

struct GeneratorConfig;  // all families and named levels; defined in generator_config.hpp

//! The drawing code's version: raise it with any change that makes other scenes from the same
//! config and seed. Caches of generated scenes (a run folder's scenes/) are keyed by it.
inline constexpr int kSceneGeneratorVersion = 1;

//! The built-in config (the defaults of the rear-in family follow ParkBench's measurements).
GeneratorConfig default_generator_config();
//! Reads a generator config JSON; throws parkbench::Error naming the file and the key.
GeneratorConfig load_generator_config(const std::filesystem::path& file);

//! One set of scenes: the first n candidates (index 0, 1, ...) that pass the solvability check.
struct SetRequest {
  Family family{Family::RearIn};
  std::string level;          //!< named difficulty level; empty = the family's default level
  std::uint64_t seed{0};      //!< set seed, in one of the reserved ranges
  int n{1};                   //!< scenes wanted
  int threads{1};             //!< worker threads; the result does not depend on it
  bool check_solvable{true};  //!< keep only scenes an expert planner parks within its budget
  //! Every scene of the set mirrored (generator/scene_mirror.hpp), named "..._mirror": the same
  //! candidates are checked and kept, so the set is the exact mirror of the unmirrored one.
  bool mirror{false};
};

struct SetResult {
  std::vector<Scenario> scenes;  //!< n scenes, named "<family>_<level>_<seed>_<index>[_mirror]"
  int candidates{0};             //!< candidates generated (kept + discarded)
  int discarded{0};              //!< candidates the solvability check rejected
  double generate_s{0.0};        //!< wall time spent generating [s]
  double check_s{0.0};           //!< wall time spent in the solvability check [s]
};

//! One candidate scene, unchecked. Throws parkbench::Error on an unknown level.
Scenario generate_scene(const GeneratorConfig& config, Family family, const std::string& level,
                        std::uint64_t seed, std::size_t index);
//! A whole set; throws parkbench::Error on a bad request (unknown level, n < 1, ...). With `comm`
//! of several ranks (collective; docs/cluster.md) every rank makes each batch's candidates (cheap)
//! but checks only its block of them, and the ranks share the verdicts: every rank returns the
//! one-process set (generate_s and check_s are this rank's).
SetResult generate_set(const GeneratorConfig& config, const SetRequest& request,
                       const mpi::Communicator* comm = nullptr);

//! Receives each scene of a set, in index order, as soon as its batch has been checked.
using SceneSink = std::function<void(Scenario&&)>;
//! The most candidates made (and held) at once: a set streams through batches of this size (or
//! of one candidate per thread and rank, where that is more), never the whole set.
inline constexpr int kMaxBatch = 256;
//! generate_set's scenes handed to `sink` one by one instead of collected (result.scenes stays
//! empty), so that memory holds one batch, not the set: parkbench_generate writes each scene
//! as it comes. The same scenes in the same order as generate_set; a throw from `sink` ends it.
SetResult stream_set(const GeneratorConfig& config, const SetRequest& request,
                     const SceneSink& sink, const mpi::Communicator* comm = nullptr);
//! generate_set for a caller that holds the set (a suite, a training run): the same scenes, with
//! a progress line (scenes made, elapsed time, ETA) logged as "`label`: ..." at most every 2 s,
//! so that a long generation shows where it stands.
SetResult generate_set_with_progress(const GeneratorConfig& config, const SetRequest& request,
                                     const std::string& label);

}  // namespace parkbench::generator
