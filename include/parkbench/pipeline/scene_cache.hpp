#pragma once
// A binary copy of a SceneSet in the run folder, so that a resumed run does not generate its
// scenes again (the solvability check makes that minutes). Exact: every double is stored as its
// bits, so the cached scenes are the generated ones bit for bit. The file carries the sources it
// was made from (a key) and a checksum; a file for other sources, or a damaged one, is not used.
#include <filesystem>
#include <optional>
#include <string>

#include "parkbench/pipeline/training_scenes.hpp"

namespace parkbench::pipeline {

//! Writes `set` with `key` (e.g. the sources as JSON) atomically to `file`.
void save_scene_cache(const std::filesystem::path& file, const std::string& key, const SceneSet& set);
//! The cached set, or nothing when the file is missing or holds another key. Throws
//! parkbench::Error naming the file when it is damaged (bad magic, truncated, checksum).
std::optional<SceneSet> load_scene_cache(const std::filesystem::path& file, const std::string& key);

//! make_scene_set() through the cache `file`: read when it holds these sources, else made and
//! written. The key is the sources as JSON without the thread count (no result depends on it)
//! and the generator config file's text, if the sources name one.
SceneSet cached_scene_set(const rl::SceneSources& sources, const SetMaker& make_set,
                          const std::filesystem::path& file, bool* from_cache = nullptr);

}  // namespace parkbench::pipeline
