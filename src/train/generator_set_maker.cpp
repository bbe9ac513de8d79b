// The set maker of the real scene generator (generator/scene_generator.hpp).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/train/training_scenes.hpp"

namespace parkbench::train {

const generator::GeneratorConfig& GeneratorConfigs::of(const rl::SceneSources& sources) {
  std::shared_ptr<const generator::GeneratorConfig>& config = by_file_[sources.generator_config];
  if (!config)
    config = std::make_shared<const generator::GeneratorConfig>(
        sources.generator_config.empty()
            ? generator::default_generator_config()
            : generator::load_generator_config(sources.generator_config));
  return *config;
}

SetMaker generator_set_maker(std::shared_ptr<GeneratorConfigs> configs) {
  return [configs = std::move(configs)](const rl::GeneratedScenes& set,
                                        const rl::SceneSources& sources) {
    generator::SetRequest request;
    request.family = generator::family_from_string(set.family);
    request.level = set.level;
    request.seed = set.seed;
    request.n = set.n;
    request.threads = sources.threads;
    request.check_solvable = sources.check_solvable;
    request.mirror = set.mirror;
    return generator::generate_set_with_progress(
               configs->of(sources), request,
               "generated set " + set.family + " seed " + std::to_string(set.seed))
        .scenes;
  };
}

std::string generated_set_key(const rl::GeneratedScenes& set, const rl::SceneSources& sources,
                              GeneratorConfigs& configs) {
  const generator::GeneratorConfig& config = configs.of(sources);
  const generator::Family family = generator::family_from_string(set.family);
  // The resolved values, not the file's text: a reformatted file keeps its cache, an edited
  // default (a new built-in level setting) does not.
  const nlohmann::json key = {{"set", set},
                              {"check_solvable", sources.check_solvable},
                              {"level", config.level(family, set.level)},
                              {"check", config.check},
                              {"vehicle", config.vehicle},
                              {"generator_version", generator::kSceneGeneratorVersion}};
  return key.dump();
}

}  // namespace parkbench::train
