// The set maker of the real scene generator (generator/scene_generator.hpp).
#include <memory>
#include <nlohmann/json.hpp>

#include "parkbench/config/config_json.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/pipeline/training_scenes.hpp"

namespace parkbench::pipeline {

SetMaker generator_set_maker() {
  // The generator config is read once per sources' file name and kept by the maker.
  auto cache =
      std::make_shared<std::pair<std::string, std::shared_ptr<generator::GeneratorConfig>>>();
  return [cache](const rl::GeneratedScenes& set, const rl::SceneSources& sources) {
    if (!cache->second || cache->first != sources.generator_config) {
      cache->first = sources.generator_config;
      cache->second = std::make_shared<generator::GeneratorConfig>(
          sources.generator_config.empty()
              ? generator::default_generator_config()
              : generator::load_generator_config(sources.generator_config));
    }
    generator::SetRequest request;
    request.family = generator::family_from_string(set.family);
    request.level = set.level;
    request.seed = set.seed;
    request.n = set.n;
    request.threads = sources.threads;
    request.check_solvable = sources.check_solvable;
    return generator::generate_set(*cache->second, request).scenes;
  };
}

std::string generated_set_key(const rl::GeneratedScenes& set, const rl::SceneSources& sources) {
  const generator::GeneratorConfig config =
      sources.generator_config.empty() ? generator::default_generator_config()
                                       : generator::load_generator_config(sources.generator_config);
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

}  // namespace parkbench::pipeline
