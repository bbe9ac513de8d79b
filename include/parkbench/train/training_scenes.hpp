#pragma once
// The scenes a TrainConfig's `scenes` (or `validation.scenes`) section names, made in-process:
// generated sets (deterministic: the same config gives the same scenes on every start, so a
// resumed run trains on exactly the scenes it began with) and scenario folders, in source
// order, grouped for the automatic curriculum.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/env/auto_curriculum.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/scene_sources.hpp"

namespace parkbench::generator {
struct GeneratorConfig;  // generator/generator_config.hpp
}

namespace parkbench::train {

//! The generator config that a SceneSources names (its file, or the built-in one when it names
//! none), read and validated once per file name. The set maker and the scene cache's key share
//! one, so a run reads each generator config file once.
class GeneratorConfigs {
public:
  //! Throws parkbench::Error naming the file when it is unreadable or invalid.
  const generator::GeneratorConfig& of(const rl::SceneSources& sources);

private:
  std::map<std::string, std::shared_ptr<const generator::GeneratorConfig>> by_file_;
};

//! Makes one generated set of `sources` (its generator config, threads and solvability check).
//! The tools pass generator_set_maker(); tests may pass a smaller one.
using SetMaker = std::function<std::vector<Scenario>(const rl::GeneratedScenes& set,
                                                     const rl::SceneSources& sources)>;

//! The scene generator's own set maker: generator::generate_set with the sources' generator
//! config (or the built-in one), threads and check_solvable. Throws parkbench::Error on a bad
//! request (unknown level, unreadable generator config) or when a set comes back short.
SetMaker generator_set_maker(
    std::shared_ptr<GeneratorConfigs> configs = std::make_shared<GeneratorConfigs>());

//! Everything the scenes of `set` depend on, as text, for caches: the request, the solvability
//! check, the resolved level's parameters, the check's budgets and the vehicle (from the sources'
//! generator config, or the built-in one) and generator::kSceneGeneratorVersion. Thread counts
//! are left out: they change no result. Throws like generator_set_maker() on a bad request.
std::string generated_set_key(const rl::GeneratedScenes& set, const rl::SceneSources& sources,
                              GeneratorConfigs& configs);

struct SceneSet {
  std::vector<Scenario> scenes;
  //! Groups: one per (family, level) of the generated sets, named "family/level" ("family/
  //! default" for the family's default level), ranked in the order the levels first appear for
  //! their family; then one per folder, named by the folder, a family of its own.
  SceneGroups groups;
  std::vector<std::string> summary;  //!< one line per source, for the log
};

//! Makes every source in order. Throws parkbench::Error on an empty result, an unreadable
//! folder, or two scenes with one name (demonstrations are matched to scenes by name).
SceneSet make_scene_set(const rl::SceneSources& sources, const SetMaker& make_set,
                        const LoaderConfig& loader = {});

}  // namespace parkbench::train
