// Scenes of a training run from its scene sources, grouped for the automatic curriculum.
#include "parkbench/train/training_scenes.hpp"

#include <filesystem>
#include <map>
#include <utility>

#include "parkbench/core/error.hpp"

namespace parkbench::train {

SceneSet make_scene_set(const rl::SceneSources& sources, const SetMaker& make_set,
                        const LoaderConfig& loader) {
  if (!sources.streamed.empty())
    throw Error(
        "scenes.streamed: the trainer takes fixed scene sets only so far; a stream's scenes "
        "are made by generator::SceneStream (docs/generator.md)");
  SceneSet set;
  std::map<std::pair<std::string, std::string>, int> group_of;  // (family, level) -> group
  std::map<std::string, int> levels_of_family;
  for (std::size_t i = 0; i < sources.generated.size(); ++i) {
    const rl::GeneratedScenes& g = sources.generated[i];
    if (!make_set) throw Error("scenes.generated: no scene generator given to make_scene_set");
    const std::string level = g.level.empty() ? "default" : g.level;
    auto [it, added] = group_of.emplace(std::make_pair(g.family, level),
                                        static_cast<int>(set.groups.groups.size()));
    if (added)
      set.groups.groups.push_back({g.family + "/" + level, g.family, levels_of_family[g.family]++});
    std::vector<Scenario> scenes = make_set(g, sources);
    if (static_cast<int>(scenes.size()) != g.n)
      throw Error("scenes.generated[" + std::to_string(i) + "] (" + g.family + "/" + level +
                  ", seed " + std::to_string(g.seed) + "): the generator made " +
                  std::to_string(scenes.size()) + " scenes, " + std::to_string(g.n) + " asked for");
    set.summary.push_back(g.family + "/" + level + " seed " + std::to_string(g.seed) + ": " +
                          std::to_string(scenes.size()) + " generated scenes");
    for (Scenario& s : scenes) {
      set.scenes.push_back(std::move(s));
      set.groups.scenario_group.push_back(it->second);
    }
  }
  for (std::size_t i = 0; i < sources.folders.size(); ++i) {
    const std::filesystem::path dir = sources.folders[i];
    std::string name = dir.filename().string();
    if (name.empty()) name = dir.parent_path().filename().string();  // "dir/" names "dir"
    for (const SceneGroup& g : set.groups.groups)
      if (g.name == name || g.family == name)
        throw Error("scenes.folders[" + std::to_string(i) + "] ('" + dir.string() +
                    "'): its group name '" + name + "' is taken; rename the folder");
    std::vector<Scenario> scenes = load_scenario_dir(dir, loader);
    set.groups.groups.push_back({name, name, 0});
    set.summary.push_back(name + ": " + std::to_string(scenes.size()) + " scenes from " +
                          dir.string());
    for (Scenario& s : scenes) {
      set.scenes.push_back(std::move(s));
      set.groups.scenario_group.push_back(static_cast<int>(set.groups.groups.size()) - 1);
    }
  }
  if (set.scenes.empty())
    throw Error("scenes: no sources (scenes.generated and scenes.folders are empty)");
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < set.scenes.size(); ++i) {
    const auto [it, added] = names.emplace(set.scenes[i].name, i);
    if (!added)
      throw Error("scenes: two scenes are named '" + set.scenes[i].name + "' (scenes " +
                  std::to_string(it->second) + " and " + std::to_string(i) +
                  "); demonstrations are matched by name");
  }
  set.groups.validate(set.scenes.size());
  return set;
}

}  // namespace parkbench::train
