// Binary scene cache of a run folder.
#include "parkbench/train/scene_cache.hpp"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/rl/network_io.hpp"

namespace parkbench::train {
namespace {
constexpr char kMagic[8] = {'P', 'B', 'S', 'C', 'E', 'N', 'E', '1'};

class Writer {
public:
  template <class T>
  void put(T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out.append(s);
  }
  void put(const Point2& p) {
    put(p.x);
    put(p.y);
  }
  void put(const Pose& p) {
    put(p.x);
    put(p.y);
    put(p.heading_rad);
  }
  std::string out;
};

class Reader {
public:
  Reader(const std::string& bytes, std::size_t end, std::string context)
      : bytes_(bytes), end_(end), context_(std::move(context)) {}
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string text() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::uint64_t count(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    // A damaged count cannot make us allocate beyond the file (division: no overflow).
    if (n > (end_ - pos_) / item_bytes) throw Error(context_ + ": truncated scene cache");
    return n;
  }
  Point2 point() {
    Point2 p;
    p.x = get<double>();
    p.y = get<double>();
    return p;
  }
  Pose pose() {
    Pose p;
    p.x = get<double>();
    p.y = get<double>();
    p.heading_rad = get<double>();
    return p;
  }
  bool done() const { return pos_ == end_; }

private:
  void need(std::uint64_t n) const {
    if (n > end_ - pos_) throw Error(context_ + ": truncated scene cache");
  }
  const std::string& bytes_;
  std::size_t end_;
  std::string context_;
  std::size_t pos_{sizeof kMagic};
};
}  // namespace

void save_scene_cache(const std::filesystem::path& file, const std::string& key,
                      const SceneSet& set) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.put(key);
  w.put(static_cast<std::uint64_t>(set.scenes.size()));
  for (const Scenario& s : set.scenes) {
    w.put(s.name);
    w.put(s.source_path);
    w.put(s.start);
    w.put(s.target);
    w.put(static_cast<std::uint64_t>(s.obstacles.size()));
    for (const Polyline& p : s.obstacles) {
      w.put(static_cast<std::uint64_t>(p.nodes.size()));
      for (const Point2& q : p.nodes) w.put(q);
    }
    w.put(static_cast<std::uint64_t>(s.obstacle_points.size()));
    for (const Point2& q : s.obstacle_points) w.put(q);
    w.put(static_cast<std::uint64_t>(s.dropped_outliers));
  }
  w.put(static_cast<std::uint64_t>(set.groups.groups.size()));
  for (const SceneGroup& g : set.groups.groups) {
    w.put(g.name);
    w.put(g.family);
    w.put(static_cast<std::int32_t>(g.level));
  }
  w.put(static_cast<std::uint64_t>(set.groups.scenario_group.size()));
  for (int g : set.groups.scenario_group) w.put(static_cast<std::int32_t>(g));
  w.put(static_cast<std::uint64_t>(set.summary.size()));
  for (const std::string& line : set.summary) w.put(line);
  w.put(fnv1a(w.out.data(), w.out.size()));
  io::write_file_atomically(file, w.out);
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
  Reader r(bytes, end, context);
  if (r.text() != key) return std::nullopt;  // made for other sources
  SceneSet set;
  set.scenes.resize(r.count(1));
  for (Scenario& s : set.scenes) {
    s.name = r.text();
    s.source_path = r.text();
    s.start = r.pose();
    s.target = r.pose();
    s.obstacles.resize(r.count(8));
    for (Polyline& p : s.obstacles) {
      p.nodes.resize(r.count(16));
      for (Point2& q : p.nodes) q = r.point();
    }
    s.obstacle_points.resize(r.count(16));
    for (Point2& q : s.obstacle_points) q = r.point();
    s.dropped_outliers = static_cast<std::size_t>(r.get<std::uint64_t>());
  }
  set.groups.groups.resize(r.count(1));
  for (SceneGroup& g : set.groups.groups) {
    g.name = r.text();
    g.family = r.text();
    g.level = r.get<std::int32_t>();
  }
  set.groups.scenario_group.resize(r.count(4));
  for (int& g : set.groups.scenario_group) g = r.get<std::int32_t>();
  set.summary.resize(r.count(8));
  for (std::string& line : set.summary) line = r.text();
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
    const std::filesystem::path file =
        dir / ("set_" + set.family + "_" + level + "_" + std::to_string(set.seed) + "_" +
               std::to_string(set.n) + ".bin");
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
