// Binary scene cache of a run folder.
#include "parkbench/train/scene_cache.hpp"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/rl/network_io.hpp"

namespace parkbench::train {
namespace {
constexpr char kMagic[8] = {'P', 'B', 'S', 'C', 'E', 'N', 'E', '1'};

// Poses and points field by field: the file's layout does not depend on the structs' padding.
void put_point(ByteWriter& w, const Point2& p) {
  w.put(p.x);
  w.put(p.y);
}
void put_pose(ByteWriter& w, const Pose& p) {
  w.put(p.x);
  w.put(p.y);
  w.put(p.heading_rad);
}
Point2 get_point(ByteReader& r) {
  Point2 p;
  p.x = r.get<double>("a point");
  p.y = r.get<double>("a point");
  return p;
}
Pose get_pose(ByteReader& r) {
  Pose p;
  p.x = r.get<double>("a pose");
  p.y = r.get<double>("a pose");
  p.heading_rad = r.get<double>("a pose");
  return p;
}
}  // namespace

void save_scene_cache(const std::filesystem::path& file, const std::string& key,
                      const SceneSet& set) {
  ByteWriter w;
  w.put_bytes(kMagic, sizeof kMagic);
  w.put_string(key);
  w.put(static_cast<std::uint64_t>(set.scenes.size()));
  for (const Scenario& s : set.scenes) {
    w.put_string(s.name);
    w.put_string(s.source_path);
    put_pose(w, s.start);
    put_pose(w, s.target);
    w.put(static_cast<std::uint64_t>(s.obstacles.size()));
    for (const Polyline& p : s.obstacles) {
      w.put(static_cast<std::uint64_t>(p.nodes.size()));
      for (const Point2& q : p.nodes) put_point(w, q);
    }
    w.put(static_cast<std::uint64_t>(s.obstacle_points.size()));
    for (const Point2& q : s.obstacle_points) put_point(w, q);
    w.put(static_cast<std::uint64_t>(s.dropped_outliers));
  }
  w.put(static_cast<std::uint64_t>(set.groups.groups.size()));
  for (const SceneGroup& g : set.groups.groups) {
    w.put_string(g.name);
    w.put_string(g.family);
    w.put(static_cast<std::int32_t>(g.level));
  }
  w.put(static_cast<std::uint64_t>(set.groups.scenario_group.size()));
  for (int g : set.groups.scenario_group) w.put(static_cast<std::int32_t>(g));
  w.put(static_cast<std::uint64_t>(set.summary.size()));
  for (const std::string& line : set.summary) w.put_string(line);
  w.put(fnv1a(w.bytes().data(), w.bytes().size()));
  io::write_file_atomically(file, w.bytes());
}

std::optional<SceneSet> load_scene_cache(const std::filesystem::path& file,
                                         const std::string& key) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  const std::string bytes = io::read_file(file);
  const std::string context = file.string();
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw Error(context + ": not a parkbench scene cache (bad magic); delete it to regenerate");
  const std::size_t end = bytes.size() - 8;
  std::uint64_t hash = 0;
  std::memcpy(&hash, bytes.data() + end, sizeof hash);
  if (fnv1a(bytes.data(), end) != hash)
    throw Error(context +
                ": checksum mismatch (the scene cache is damaged); delete it to regenerate");
  ByteReader r(std::string_view(bytes).substr(sizeof kMagic, end - sizeof kMagic), context);
  if (r.get_string("the key") != key) return std::nullopt;  // made for other sources
  SceneSet set;
  set.scenes.resize(r.get_count(1, "the scene count"));
  for (Scenario& s : set.scenes) {
    s.name = r.get_string("a scene name");
    s.source_path = r.get_string("a source path");
    s.start = get_pose(r);
    s.target = get_pose(r);
    s.obstacles.resize(r.get_count(8, "an obstacle count"));
    for (Polyline& p : s.obstacles) {
      p.nodes.resize(r.get_count(16, "a polyline's node count"));
      for (Point2& q : p.nodes) q = get_point(r);
    }
    s.obstacle_points.resize(r.get_count(16, "an obstacle point count"));
    for (Point2& q : s.obstacle_points) q = get_point(r);
    s.dropped_outliers = static_cast<std::size_t>(r.get<std::uint64_t>("dropped outliers"));
  }
  set.groups.groups.resize(r.get_count(1, "the group count"));
  for (SceneGroup& g : set.groups.groups) {
    g.name = r.get_string("a group name");
    g.family = r.get_string("a group family");
    g.level = r.get<std::int32_t>("a group level");
  }
  set.groups.scenario_group.resize(r.get_count(4, "the scene-to-group count"));
  for (int& g : set.groups.scenario_group) g = r.get<std::int32_t>("a scene's group");
  set.summary.resize(r.get_count(8, "the summary's line count"));
  for (std::string& line : set.summary) line = r.get_string("a summary line");
  if (!r.done()) throw Error(context + ": trailing bytes in the scene cache");
  if (!set.groups.empty()) {
    try {
      set.groups.validate(set.scenes.size());
    } catch (const Error& e) {
      throw Error(context + ": " + e.what());
    }
  }
  return set;
}

SetMaker cached_set_maker(SetMaker inner, const std::filesystem::path& dir, int* cached,
                          std::shared_ptr<GeneratorConfigs> configs) {
  return [inner = std::move(inner), dir, cached, configs = std::move(configs)](
             const rl::GeneratedScenes& set, const rl::SceneSources& sources) {
    const std::string key = generated_set_key(set, sources, *configs);
    const std::string level = set.level.empty() ? "default" : set.level;
    // A set and its mirror image (the same seed) have files of their own.
    const std::filesystem::path file =
        dir / ("set_" + set.family + "_" + level + "_" + std::to_string(set.seed) + "_" +
               std::to_string(set.n) + (set.mirror ? "_mirror" : "") + ".bin");
    if (std::optional<SceneSet> hit = load_scene_cache(file, key)) {
      if (cached) ++*cached;
      return std::move(hit->scenes);
    }
    SceneSet made;
    made.scenes = inner(set, sources);
    std::filesystem::create_directories(dir);
    save_scene_cache(file, key, made);
    return std::move(made.scenes);
  };
}

}  // namespace parkbench::train
