#pragma once
// A binary copy of a SceneSet in the run folder, so that a resumed run does not generate its
// scenes again (the solvability check makes that minutes). Exact: every double is stored as its
// bits, so the cached scenes are the generated ones bit for bit. The file carries the sources it
// was made from (a key) and a checksum; a file for other sources, or a damaged one, is not used.
#include <filesystem>
#include <optional>
#include <string>

#include "parkbench/train/training_scenes.hpp"

namespace parkbench::train {

//! Writes `set` with `key` (e.g. the sources as JSON) atomically to `file`.
void save_scene_cache(const std::filesystem::path& file, const std::string& key,
                      const SceneSet& set);
//! The cached set, or nothing when the file is missing or holds another key. Throws
//! parkbench::Error naming the file when it is damaged (bad magic, truncated, checksum).
std::optional<SceneSet> load_scene_cache(const std::filesystem::path& file, const std::string& key);

//! `inner` with a cache per generated set in `dir` (set_<family>_<level>_<seed>_<n>.bin, with
//! _mirror before .bin for a mirrored set): a set is read when its file holds the same request,
//! else made and written at once, so a run interrupted while generating resumes with the sets
//! already made. The key is generated_set_key(): the request and the resolved generator settings
//! it depends on. `cached`, if given, counts the sets read from the cache. Pass the `configs`
//! that `inner` reads (generator_set_maker's) so that each generator config file is read once.
SetMaker cached_set_maker(
    SetMaker inner, const std::filesystem::path& dir, int* cached = nullptr,
    std::shared_ptr<GeneratorConfigs> configs = std::make_shared<GeneratorConfigs>());

}  // namespace parkbench::train
