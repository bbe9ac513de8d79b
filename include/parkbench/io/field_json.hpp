#pragma once
// JSON in and out of any struct with a field table (core/field_table.hpp), through one generic
// nlohmann serializer: for such a struct `json j = value;` and `j.get<T>()` work with no per-type
// code. Conventions of the JSON form:
//  - Keys are the C++ field names, except that angles are written in DEGREES under a "_deg" key:
//    VehicleParams::max_steer_rad <-> "max_steer_deg". Every other unit is the one of the field's
//    suffix (_m, _s, _mps).
//  - Reading: a missing key keeps the struct's value; an unknown key is an error naming the key
//    and its path (catches typos such as "max_stear_deg"); a wrong type is an error; "preset" is
//    applied first where the struct has preset(name); the struct's validate() runs last. Errors
//    read "config key 'env/vehicle/max_stear_deg': ...", built here and nowhere else.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/pose.hpp"

namespace parkbench::io {

// The field-table vocabulary (core/field_table.hpp).
using config::checkpoint_legacy;
using config::Choice;
using config::degree_key;
using config::FieldOptions;
using config::has_fields;
using config::has_preset;
using config::has_validate;
using config::name_of;
using config::names_list;
using config::written_if;

//! "a/b" + "c" = "a/b/c": the one way key paths are joined.
inline std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "/" + key;
}
//! The one format of a config error: "config key 'a/b/0/c': message".
inline Error key_error(const std::string& path, const std::string& message) {
  return Error("config key '" + path + "': " + message);
}
//! A JSON value, shortened for an error message.
inline std::string short_dump(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

template <class T>
void write_json(nlohmann::json& j, const T& value);
template <class T>
void read_json(const nlohmann::json& j, T& value, const std::string& path = {});

namespace detail {

class JsonWriter {
public:
  explicit JsonWriter(nlohmann::json& out) : out_(out) { out_ = nlohmann::json::object(); }

  template <class T>
  void field(const char* key, const T& value, FieldOptions o = {}) {
    if (o.written) out_[key] = value;
  }
  void angle(const char* key, double value_rad, FieldOptions o = {}) {
    if (o.written) out_[degree_key(key)] = rad_to_deg(value_rad);
  }
  template <class E, std::size_t N>
  void choice(const char* key, E value, const Choice<E> (&names)[N], FieldOptions o = {}) {
    if (o.written) out_[key] = name_of(value, names);
  }
  template <class T>
  void object(const char* key, const T& value, FieldOptions o = {}) {
    if (o.written) write_json(out_[key], value);
  }
  template <class List>
  void list(const char* key, const List& values, FieldOptions o = {}) {
    if (!o.written) return;
    nlohmann::json array = nlohmann::json::array();
    for (const auto& value : values) write_json(array.emplace_back(), value);
    out_[key] = std::move(array);
  }
  void optional(const char* key, const std::optional<double>& value, FieldOptions o = {}) {
    if (o.written) out_[key] = value ? nlohmann::json(*value) : nlohmann::json(nullptr);
  }
  //! A number for a constant, "lin_<value>" for a linear schedule (the RL Zoo's form).
  template <class Schedule>
  void schedule(const char* key, double value, Schedule schedule, FieldOptions o = {}) {
    if (!o.written) return;
    if (schedule == Schedule::Constant) {
      out_[key] = value;
      return;
    }
    std::ostringstream text;
    text.precision(17);
    text << "lin_" << value;
    out_[key] = text.str();
  }
  void label(const char* key, const char* value, FieldOptions o = {}) {
    if (o.written) out_[key] = value;
  }
  template <class Range>
  void range(const char* key, const Range& value, FieldOptions o = {}) {
    if (o.written) out_[key] = nlohmann::json::array({value.min, value.max});
  }
  template <class Map>
  void map(const char* key, const Map& values, FieldOptions o = {}) {
    if (!o.written) return;
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [name, value] : values) write_json(object[name], value);
    out_[key] = std::move(object);
  }

private:
  nlohmann::json& out_;
};

class JsonReader {
  template <class T>
  void check_range(const char* key, T value, T lo, T hi) const {
    if (value < lo || value > hi)
      throw key_error(join_path(path_, key), nlohmann::json(value).dump() + " is out of range [" +
                                                 nlohmann::json(lo).dump() + ", " +
                                                 nlohmann::json(hi).dump() + "]");
  }

public:
  JsonReader(const nlohmann::json& object, std::string path)
      : object_(object), path_(std::move(path)) {
    if (!object_.is_object())
      throw error_at(path_, "expected a JSON object, got " + short_dump(object_));
  }
  //! The reader keeps a reference to the object: a temporary would be gone by the first read.
  JsonReader(nlohmann::json&&, std::string) = delete;

  //! The raw value of a key (nullptr when absent); the key counts as known.
  const nlohmann::json* take(const std::string& key) {
    known_.push_back(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  //! The raw value of a key that must be there: absent, it is "config key 'path/key': missing
  //! (what)".
  const nlohmann::json& require(const std::string& key, const std::string& what) {
    const nlohmann::json* v = take(key);
    if (!v) throw key_error(join_path(path_, key), "missing (" + what + ")");
    return *v;
  }
  //! field() of a key that must be there (see require()).
  template <class T>
  void required(const char* key, T& value, const std::string& what) {
    parse(require(key, what), value, join_path(path_, key));
  }
  //! field() of a number that must lie in [lo, hi] when given: outside it, "config key
  //! 'path/key': V is out of range [lo, hi]".
  template <class T>
  void field_in(const char* key, T& value, T lo, T hi) {
    if (const nlohmann::json* v = take(key)) {
      parse(*v, value, join_path(path_, key));
      check_range(key, value, lo, hi);
    }
  }
  //! required() with the range of field_in().
  template <class T>
  void required_in(const char* key, T& value, T lo, T hi, const std::string& what) {
    required(key, value, what);
    check_range(key, value, lo, hi);
  }
  //! Throws on the first key that no field of the table declared.
  void finish() const {
    for (const auto& item : object_.items()) {
      bool known = false;
      for (const std::string& k : known_) known = known || k == item.key();
      if (known) continue;
      std::string list;
      for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw key_error(join_path(path_, item.key()), "unknown key; known keys: " + list);
    }
  }

  template <class T>
  void field(const char* key, T& value, FieldOptions = {}) {
    if (const nlohmann::json* v = take(key)) parse(*v, value, join_path(path_, key));
  }
  void angle(const char* key, double& value_rad, FieldOptions = {}) {
    const std::string json_key = degree_key(key);
    if (const nlohmann::json* v = take(json_key)) {
      double degrees = 0.0;
      parse(*v, degrees, join_path(path_, json_key));
      value_rad = deg_to_rad(degrees);
    }
  }
  template <class E, std::size_t N>
  void choice(const char* key, E& value, const Choice<E> (&names)[N], FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    for (const Choice<E>& c : names)
      if (v->is_string() && v->get<std::string>() == c.name) {
        value = c.value;
        return;
      }
    throw key_error(join_path(path_, key), short_dump(*v) + " is not one of " + names_list(names));
  }
  template <class T>
  void object(const char* key, T& value, FieldOptions = {}) {
    if (const nlohmann::json* v = take(key)) read_json(*v, value, join_path(path_, key));
  }
  template <class T>
  void list(const char* key, std::vector<T>& values, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    const std::string path = join_path(path_, key);
    if (!v->is_array()) throw key_error(path, "expected an array, got " + short_dump(*v));
    values.assign(v->size(), T{});
    for (std::size_t i = 0; i < v->size(); ++i)
      read_json((*v)[i], values[i], join_path(path, std::to_string(i)));
  }
  template <class T, std::size_t N>
  void list(const char* key, std::array<T, N>& values, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    const std::string path = join_path(path_, key);
    if (!v->is_array() || v->size() != N)
      throw key_error(
          path, "expected an array of " + std::to_string(N) + " objects, got " + short_dump(*v));
    for (std::size_t i = 0; i < N; ++i)
      read_json((*v)[i], values[i], join_path(path, std::to_string(i)));
  }
  void optional(const char* key, std::optional<double>& value, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    if (v->is_null()) {
      value.reset();
      return;
    }
    double x = 0.0;
    parse(*v, x, join_path(path_, key), "a finite number or null");
    value = x;
  }
  void optional(const char* key, std::optional<std::string>& value, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    if (v->is_null()) {
      value.reset();
      return;
    }
    if (!v->is_string()) throw type_error(join_path(path_, key), "a string or null", *v);
    value = v->get<std::string>();
  }
  template <class Schedule>
  void schedule(const char* key, double& value, Schedule& schedule, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    const std::string path = join_path(path_, key);
    const char* expected = "a finite number or \"lin_<number>\"";
    if (v->is_number()) {
      parse(*v, value, path, expected);
      schedule = Schedule::Constant;
      return;
    }
    if (!v->is_string())
      throw key_error(path, std::string("expected ") + expected + ", got " + short_dump(*v));
    const std::string text = v->get<std::string>();
    std::size_t used = 0;
    double parsed = 0.0;
    bool ok = text.rfind("lin_", 0) == 0 && text.size() > 4;
    if (ok) {
      try {
        parsed = std::stod(text.substr(4), &used);
      } catch (const std::exception&) {
        ok = false;
      }
      ok = ok && used == text.size() - 4;
    }
    if (!ok) throw key_error(path, std::string("expected ") + expected + ", got " + short_dump(*v));
    if (!std::isfinite(parsed) || parsed < 0.0)
      throw key_error(path, "schedule value " + short_dump(*v) + " must be finite and >= 0");
    value = parsed;
    schedule = Schedule::Linear;
  }
  //! [min, max], two finite numbers; their order is the struct's validate()'s to check.
  template <class Range>
  void range(const char* key, Range& value, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    const bool ok = v->is_array() && v->size() == 2 && (*v)[0].is_number() && (*v)[1].is_number() &&
                    std::isfinite((*v)[0].get<double>()) && std::isfinite((*v)[1].get<double>());
    if (!ok) throw type_error(join_path(path_, key), "[min, max], two finite numbers", *v);
    value.min = (*v)[0].get<double>();
    value.max = (*v)[1].get<double>();
  }
  //! Each named entry is read into the map's entry of that name when there is one (so a file
  //! may override single fields of it), else into a new default one; other entries stay.
  template <class T>
  void map(const char* key, std::map<std::string, T>& values, FieldOptions = {}) {
    const nlohmann::json* v = take(key);
    if (!v) return;
    const std::string path = join_path(path_, key);
    if (!v->is_object())
      throw key_error(path, "expected an object of named entries, got " + short_dump(*v));
    for (const auto& [name, value] : v->items()) {
      T entry = values.count(name) ? values.at(name) : T{};
      read_json(value, entry, join_path(path, name));
      values[name] = std::move(entry);
    }
  }
  //! Written for the reader's benefit only: accepted as any string, not stored.
  void label(const char* key, const char*, FieldOptions = {}) {
    if (const nlohmann::json* v = take(key); v && !v->is_string())
      throw key_error(join_path(path_, key), "expected a string, got " + short_dump(*v));
  }

private:
  static Error error_at(const std::string& path, const std::string& message) {
    return path.empty() ? Error(message) : key_error(path, message);
  }
  static Error type_error(const std::string& path, const char* expected,
                          const nlohmann::json& got) {
    return key_error(path, std::string("expected ") + expected + ", got " + short_dump(got));
  }
  static void parse(const nlohmann::json& v, double& out, const std::string& path,
                    const char* expected = "a finite number") {
    if (!v.is_number() || !std::isfinite(v.get<double>())) throw type_error(path, expected, v);
    out = v.get<double>();
  }
  static void parse(const nlohmann::json& v, bool& out, const std::string& path) {
    if (!v.is_boolean()) throw type_error(path, "true or false", v);
    out = v.get<bool>();
  }
  static void parse(const nlohmann::json& v, std::string& out, const std::string& path) {
    if (!v.is_string()) throw type_error(path, "a string", v);
    out = v.get<std::string>();
  }
  template <class Int, std::enable_if_t<std::is_integral_v<Int>, int> = 0>
  static void parse(const nlohmann::json& v, Int& out, const std::string& path) {
    if constexpr (std::is_unsigned_v<Int>) {
      if (!v.is_number_unsigned()) throw type_error(path, "a non-negative integer", v);
      const auto wide = v.get<std::uint64_t>();
      if (wide > std::numeric_limits<Int>::max()) throw type_error(path, "a smaller integer", v);
      out = static_cast<Int>(wide);
    } else {
      if (!v.is_number_integer()) throw type_error(path, "an integer", v);
      const auto wide = v.get<std::int64_t>();
      if (wide < std::numeric_limits<Int>::min() || wide > std::numeric_limits<Int>::max())
        throw type_error(path, sizeof(Int) == 4 ? "a 32-bit integer" : "a smaller integer", v);
      out = static_cast<Int>(wide);
    }
  }
  template <class T>
  static void parse(const nlohmann::json& v, std::vector<T>& out, const std::string& path) {
    if (!v.is_array()) throw type_error(path, "an array", v);
    out.assign(v.size(), T{});
    for (std::size_t i = 0; i < v.size(); ++i)
      parse(v[i], out[i], join_path(path, std::to_string(i)));
  }

  const nlohmann::json& object_;
  std::string path_;
  std::vector<std::string> known_;
};

}  // namespace detail

//! The struct's fields as a JSON object (every field, unless its table says written_if(false)).
template <class T>
void write_json(nlohmann::json& j, const T& value) {
  static_assert(has_fields<T>, "write_json needs a field table: static fields(self, visitor)");
  detail::JsonWriter writer(j);
  T::fields(value, writer);
}

//! Reads the keys of `j` into `value` (missing keys keep their values), then validates it.
//! `path` is where `j` sits in the whole document, for error messages.
template <class T>
void read_json(const nlohmann::json& j, T& value, const std::string& path) {
  static_assert(has_fields<T>, "read_json needs a field table: static fields(self, visitor)");
  detail::JsonReader reader(j, path);
  if constexpr (has_preset<T>) {
    // A preset replaces the whole struct first; the other keys then override single fields.
    std::string preset;
    reader.field("preset", preset);
    if (!preset.empty()) {
      try {
        value = T::preset(preset);
      } catch (const Error& e) {
        throw key_error(join_path(path, "preset"), e.message());
      }
    }
  }
  T::fields(value, reader);
  reader.finish();
  if constexpr (has_validate<T>) {
    try {
      value.validate();
    } catch (const Error& e) {
      if (path.empty()) throw;
      throw key_error(path, e.message());
    }
  }
}

//! A struct whose JSON is more than its field table (it checks keys across sections, or starts
//! from other values than its default) opts out of the generic serializer with a specialisation
//! `template <> struct io::CustomJson<T> : std::true_type {};` and defines to_json / from_json
//! beside it, found by argument-dependent lookup as nlohmann's convention has it.
template <class T>
struct CustomJson : std::false_type {};

//! Reads `j` into `value` through whichever serializer T has (generic or custom); missing keys
//! keep `value`'s values.
template <class T>
void read_into(const nlohmann::json& j, T& value) {
  nlohmann::adl_serializer<T>::from_json(j, value);
}

}  // namespace parkbench::io

namespace nlohmann {
//! The generic serializer of every struct with a field table.
template <class T>
struct adl_serializer<
    T, std::enable_if_t<parkbench::io::has_fields<T> && !parkbench::io::CustomJson<T>::value>> {
  static void to_json(json& j, const T& value) { parkbench::io::write_json(j, value); }
  static void from_json(const json& j, T& value) { parkbench::io::read_json(j, value); }
};
}  // namespace nlohmann
