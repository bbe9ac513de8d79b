#include "parkbench/rl/checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/text_lines.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/rl/network_io.hpp"

namespace parkbench::rl {

namespace {
constexpr char kMagic[8] = {'P', 'B', 'C', 'K', 'P', 'T', '\0', '\n'};

// The config part of the metadata is the structs' own field tables (core/field_table.hpp),
// flattened: FlatFields hands every leaf to `leaf(key, value, legacy)` with the keys joined by
// '.', as "env.vehicle.wheelbase". Writing, reading and comparing walk the same tables, so they
// can never disagree on names or order. Angles keep their radian field name and value.
template <class Leaf>
class FlatFields {
public:
  FlatFields(Leaf& leaf, std::string prefix) : leaf_(leaf), prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* key, T& value, config::FieldOptions o = {}) {
    leaf_(prefix_ + key, value, o.legacy);
  }
  template <class T>
  void angle(const char* key, T& value_rad, config::FieldOptions o = {}) {
    leaf_(prefix_ + key, value_rad, o.legacy);
  }
  template <class E, std::size_t N>
  void choice(const char* key, E& value, const config::Choice<std::remove_const_t<E>> (&)[N],
              config::FieldOptions o = {}) {
    leaf_(prefix_ + key, value, o.legacy);
  }
  template <class T>
  void object(const char* key, T& value, config::FieldOptions = {}) {
    FlatFields inner(leaf_, prefix_ + key + ".");
    std::remove_const_t<T>::fields(value, inner);
  }
  template <class List>
  void list(const char* key, List& values, config::FieldOptions = {}) {
    static_assert(std::tuple_size<std::remove_const_t<List>>::value > 0,
                  "checkpoint metadata holds fixed-size lists (std::array) only");
    for (std::size_t i = 0; i < values.size(); ++i) {
      FlatFields inner(leaf_, prefix_ + key + "." + std::to_string(i) + ".");
      std::remove_const_t<typename List::value_type>::fields(values[i], inner);
    }
  }
  //! A fixed description, not state.
  template <class T>
  void label(const char*, T&, config::FieldOptions = {}) {}
  // No optional() or schedule(): a struct in the checkpoint's metadata cannot have them (the
  // build fails when one is added).

private:
  Leaf& leaf_;
  std::string prefix_;
};

template <class Leaf, class Config>
void visit_config(Leaf& leaf, const char* prefix, Config& config) {
  FlatFields<Leaf> flat(leaf, prefix);
  Config::fields(config, flat);
}

template <class V>
void visit_configs(V& v, EnvConfig& env, ActionChunkingConfig& chunking) {
  visit_config(v, "env.", env);
  visit_config(v, "chunking.", chunking);
}

//! The name a key had in the files of earlier builds (the table's names changed since).
std::string earlier_meta_key(const std::string& key) {
  if (key == "env.observation.point_selection") return "env.observation.selection";
  const std::string primitives = "env.actions.primitives.";  // was "env.actions.primitive0."
  if (key.rfind(primitives, 0) == 0) {
    const std::size_t dot = key.find('.', primitives.size());
    return "env.actions.primitive" + key.substr(primitives.size(), dot - primitives.size()) +
           key.substr(dot);
  }
  return {};
}

template <class V>
void visit_state(V& v, TrainerState& t, CurriculumState& c) {
  v("trainer.updates", t.updates);
  v("trainer.env_steps", t.env_steps);
  v("trainer.episodes", t.episodes);
  v("trainer.seed", t.seed);
  for (int i = 0; i < 4; ++i) v(("trainer.rng" + std::to_string(i)).c_str(), t.rng[i]);
  v("curriculum.stage", c.stage);
  v("curriculum.stage_start_env_steps", c.stage_start_env_steps);
  v("curriculum.episodes_in_stage", c.episodes_in_stage);
}

//! The shortest of %.15g / %.16g / %.17g that reads back as exactly `x` (2.8, not 2.79999...).
std::string format(double x) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}
template <class T>
std::string format(const T& x) {
  if constexpr (std::is_enum_v<T>)
    return std::to_string(static_cast<long long>(x));
  else if constexpr (std::is_same_v<T, bool>)
    return x ? "1" : "0";
  else
    return std::to_string(x);
}

//! Collects "key value" pairs in visiting order.
struct Writer {
  std::vector<std::pair<std::string, std::string>> fields;
  template <class T>
  void operator()(const std::string& key, T& value, const char* /*legacy*/ = nullptr) {
    fields.emplace_back(key, format(value));
  }
};

//! Parses each field from the meta map; a missing or malformed value names the key.
struct Reader {
  const std::map<std::string, std::string>& meta;
  const std::string& context;
  //! The value of `key`, under its name in earlier files if need be; for a field added after
  //! a file was written, the value its table says such files imply.
  std::string text(const std::string& key, const char* legacy = nullptr) const {
    auto it = meta.find(key);
    if (it == meta.end()) it = meta.find(earlier_meta_key(key));
    if (it != meta.end()) return it->second;
    if (legacy) return legacy;
    throw Error(context + ": meta field '" + key + "' is missing");
  }
  [[noreturn]] void bad(const std::string& key, const std::string& value) const {
    throw Error(context + ": meta field '" + key + "' has a malformed value '" + value + "'");
  }
  template <class T>
  void operator()(const std::string& key, T& value, const char* legacy = nullptr) const {
    const std::string s = text(key, legacy);
    char* end = nullptr;
    errno = 0;
    if constexpr (std::is_floating_point_v<T>) {
      value = std::strtod(s.c_str(), &end);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      value = std::strtoull(s.c_str(), &end, 10);
    } else {
      const long long x = std::strtoll(s.c_str(), &end, 10);
      value = static_cast<T>(x);
    }
    if (s.empty() || errno != 0 || end != s.c_str() + s.size()) bad(key, s);
  }
};

std::map<std::string, std::string> parse_meta(const std::string& text, const std::string& context) {
  std::map<std::string, std::string> meta;
  for_each_line(text, [&](int number, const std::string& line) {
    const auto space = line.find(' ');
    if (space == std::string::npos || space == 0)
      throw Error(context + ": meta line " + std::to_string(number) + " is not 'key value': '" +
                  line + "'");
    meta[line.substr(0, space)] = line.substr(space + 1);
  });
  return meta;
}

void put_section(ByteWriter& w, const std::string& name, const std::string& payload) {
  w.put(static_cast<std::uint32_t>(name.size()));
  w.put_bytes(name.data(), name.size());
  w.put(static_cast<std::uint64_t>(payload.size()));
  w.put_bytes(payload.data(), payload.size());
}
}  // namespace

std::string serialize_checkpoint(const Checkpoint& checkpoint) {
  Checkpoint c = checkpoint;  // the visitors take non-const references
  Writer meta;
  std::string kind = c.is_policy() ? "policy" : "checkpoint";
  meta.fields.emplace_back("kind", kind);
  meta.fields.emplace_back("format", "parkbench checkpoint v" + std::to_string(kCheckpointVersion));
  c.network_config = read_network_config(c.network, "checkpoint network");
  visit_configs(meta, c.env, c.chunking);
  visit_config(meta, "network.", c.network_config);
  visit_state(meta, c.trainer, c.curriculum);
  std::string meta_text;
  for (const auto& [key, value] : meta.fields) meta_text += key + " " + value + "\n";

  const std::string window(c.curriculum.window.begin(), c.curriculum.window.end());
  ByteWriter w;
  w.put_bytes(kMagic, sizeof kMagic);
  w.put(kCheckpointVersion);
  const std::uint32_t count =
      (c.is_policy() ? 4 : 5) + static_cast<std::uint32_t>(c.extra_sections.size());
  w.put(count);
  put_section(w, "meta", meta_text);
  put_section(w, "network", c.network);
  if (!c.is_policy()) put_section(w, "optimizer", c.optimizer);
  put_section(w, "curriculum_window", window);
  put_section(w, "config_json", c.config_json);
  for (const auto& [name, payload] : c.extra_sections) {
    if (name.empty() || name.size() > 64)
      throw Error("checkpoint: extra section name '" + name + "' must have 1 to 64 characters");
    put_section(w, name, payload);
  }
  const std::uint64_t hash = fnv1a(w.bytes().data(), w.bytes().size());
  w.put(hash);
  return w.take();
}

Checkpoint deserialize_checkpoint(std::string_view bytes, const std::string& context) {
  ByteReader r(bytes, context);
  r.expect_magic(kMagic, "a parkbench checkpoint");
  const auto version = r.get<std::uint32_t>("version");
  if (version != kCheckpointVersion)
    throw Error(context + ": checkpoint version " + std::to_string(version) +
                " is not supported (this build reads version " +
                std::to_string(kCheckpointVersion) + ")");
  if (bytes.size() < sizeof(std::uint64_t) + 16) throw Error(context + ": truncated checkpoint");
  std::uint64_t stored_hash;
  std::memcpy(&stored_hash, bytes.data() + bytes.size() - sizeof stored_hash, sizeof stored_hash);
  const std::size_t body = bytes.size() - sizeof stored_hash;
  const auto count = r.get<std::uint32_t>("section count");
  std::map<std::string, std::string> sections;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto name_size = r.get<std::uint32_t>("section name length");
    if (name_size > 64) throw Error(context + ": corrupt section header");
    std::string name(name_size, '\0');
    r.get_bytes(name.data(), name_size, "section name");
    const auto size = r.get<std::uint64_t>("section length");
    if (size > r.remaining()) throw Error(context + ": truncated in section '" + name + "'");
    std::string payload(size, '\0');
    r.get_bytes(payload.data(), size, "section payload");
    sections[name] = std::move(payload);
  }
  if (r.remaining() != sizeof stored_hash)
    throw Error(context + ": truncated or has trailing bytes (" + std::to_string(r.remaining()) +
                " bytes after the sections, expected 8)");
  if (fnv1a(bytes.data(), body) != stored_hash)
    throw Error(context + ": checksum mismatch (the file is corrupt)");

  auto section = [&](const char* name) -> std::string& {
    const auto it = sections.find(name);
    if (it == sections.end()) throw Error(context + ": section '" + name + "' is missing");
    return it->second;
  };
  Checkpoint c;
  const auto meta = parse_meta(section("meta"), context);
  Reader reader{meta, context};
  visit_configs(reader, c.env, c.chunking);
  // The checksum proves only that the file is what its writer wrote: a hand-made or foreign file
  // may carry any values, so they are validated as a config file's would be.
  try {
    c.env.validate();
    c.chunking.validate();
  } catch (const Error& e) {
    throw Error(context + ": " + e.message());
  }
  visit_state(reader, c.trainer, c.curriculum);
  c.network = std::move(section("network"));
  c.network_config = read_network_config(c.network, context + " (network)");
  const std::string kind = reader.text("kind");
  if (kind == "checkpoint")
    c.optimizer = std::move(section("optimizer"));
  else if (kind != "policy")
    throw Error(context + ": meta field 'kind' = '" + kind + "' (expected checkpoint or policy)");
  const std::string& window = section("curriculum_window");
  c.curriculum.window.assign(window.begin(), window.end());
  c.config_json = std::move(section("config_json"));
  for (auto& [name, payload] : sections)
    if (name != "meta" && name != "network" && name != "optimizer" && name != "curriculum_window" &&
        name != "config_json")
      c.extra_sections[name] = std::move(payload);
  // The meta copy of the network config must agree with the blob's.
  NetworkConfig meta_network;
  visit_config(reader, "network.", meta_network);
  if (meta_network != c.network_config)
    throw Error(context + ": the meta network fields disagree with the network blob");
  return c;
}

void save_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint) {
  io::write_file_atomically(file, serialize_checkpoint(checkpoint));
}

Checkpoint load_checkpoint(const std::filesystem::path& file) {
  return deserialize_checkpoint(io::read_file(file), file.string());
}

std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::int64_t updates) {
  char name[40];
  std::snprintf(name, sizeof name, "update_%08lld.pbck", static_cast<long long>(updates));
  return run_dir / "checkpoints" / name;
}

namespace {

//! The checkpoints of RUN_DIR/checkpoints by update: the files named update_N.pbck (N digits);
//! temporary files of an interrupted write and other names are not checkpoints. Throws
//! parkbench::Error naming the folder if there is none.
std::map<std::int64_t, std::filesystem::path> checkpoints_by_update(
    const std::filesystem::path& run_dir) {
  std::map<std::int64_t, std::filesystem::path> found;
  std::error_code ec;
  const std::filesystem::path dir = run_dir / "checkpoints";
  if (std::filesystem::is_directory(dir, ec))
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("update_", 0) != 0 || entry.path().extension() != ".pbck") continue;
      const std::string digits = name.substr(7, name.size() - 7 - 5);
      if (digits.empty() || digits.size() > 18 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        continue;
      found[std::stoll(digits)] = entry.path();
    }
  if (found.empty()) throw Error(dir.string() + ": no checkpoint (update_*.pbck) to resume from");
  return found;
}

}  // namespace

std::filesystem::path latest_checkpoint(const std::filesystem::path& run_dir) {
  return checkpoints_by_update(run_dir).rbegin()->second;
}

ResumePoint resume_checkpoint(const std::filesystem::path& run_dir, int checkpoint_every) {
  const auto found = checkpoints_by_update(run_dir);
  ResumePoint point;
  const auto newest = found.rbegin();
  point.file = newest->second;
  point.updates = newest->first;
  if (checkpoint_every <= 0) return point;
  for (auto it = found.rbegin(); it != found.rend(); ++it)
    if (it->first % checkpoint_every == 0) {
      point.exact = true;
      if (it != newest) {
        point.newer = newest->second;
        point.file = it->second;
        point.updates = it->first;
      }
      break;
    }
  return point;
}

std::vector<std::string> check_compatible(const Checkpoint& checkpoint, const EnvConfig& env,
                                          const ActionChunkingConfig& chunking,
                                          const NetworkConfig& network,
                                          const std::string& context) {
  Checkpoint a = checkpoint;
  EnvConfig env_b = env;
  ActionChunkingConfig chunking_b = chunking;
  NetworkConfig network_b = network;
  Writer wa, wb;
  visit_configs(wa, a.env, a.chunking);
  visit_config(wa, "network.", a.network_config);
  visit_configs(wb, env_b, chunking_b);
  visit_config(wb, "network.", network_b);
  std::vector<std::string> reward_changes;
  for (std::size_t i = 0; i < wa.fields.size(); ++i) {
    // The step limit follows the curriculum stage, so it is not part of compatibility.
    if (wa.fields[i].first == "env.max_episode_steps") continue;
    if (wa.fields[i].second == wb.fields[i].second) continue;
    if (wa.fields[i].first.rfind("env.reward.", 0) == 0) {
      reward_changes.push_back(wa.fields[i].first + ": " + wa.fields[i].second + " -> " +
                               wb.fields[i].second);
      continue;
    }
    throw Error(context + ": " + wa.fields[i].first + " = " + wa.fields[i].second +
                " in the checkpoint, " + wb.fields[i].second + " in the config");
  }
  return reward_changes;
}

}  // namespace parkbench::rl
