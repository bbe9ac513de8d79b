#pragma once
// The field table of a config struct: one list of its fields, next to the struct, that drives
// JSON in and out (io/field_json.hpp), the checkpoint's metadata and the resume compatibility check
// (src/rl/checkpoint.cpp). A field is declared once, in the struct and in its table.
//
// A config struct S declares
//
//   template <class Self, class Visitor>
//   static void fields(Self& self, Visitor& v) {
//     v.field("wheelbase", self.wheelbase);                 // number, bool, string, integer
//     v.angle("max_steer_rad", self.max_steer_rad);         // radians; JSON "max_steer_deg"
//     v.choice("selection", self.selection, kSelectionNames);  // an enum, by name
//     v.object("vehicle", self.vehicle);                    // a nested struct with a table
//     v.list("stages", self.stages);                        // std::vector / std::array of those
//     v.optional("target_kl", self.target_kl);              // std::optional<double>, JSON null
//     v.schedule("learning_rate", self.learning_rate, self.learning_rate_schedule);
//     v.label("name", self.name);                           // written, never read or stored
//     v.range("slot_width_m", self.slot_width_m);           // a {min, max} struct; JSON [min, max]
//     v.map("levels", self.levels);                         // std::map<std::string, S2>, an object
//   }
//
// Self is S or const S, so one table serves reading and writing. Any call may end with
// FieldOptions: written_if(condition) keeps an unused section out of written JSON, and
// checkpoint_legacy("0") is the value a checkpoint written before the field existed implies.
// Reading also runs S::validate() when S has one, and applies "preset" first when S has a
// static preset(name).
#include <cstddef>
#include <string>
#include <type_traits>

#include "parkbench/core/error.hpp"

namespace parkbench::config {

//! One name of an enum's JSON form.
template <class E>
struct Choice {
  const char* name;
  E value;
};

struct FieldOptions {
  bool written{true};           //!< false: left out of written JSON (still read)
  const char* legacy{nullptr};  //!< checkpoint meta value when an old file lacks the field
};
inline FieldOptions written_if(bool condition) { return {condition, nullptr}; }
inline FieldOptions checkpoint_legacy(const char* value) { return {true, value}; }

//! The name of `value` in `names`, "?" for a value the table lacks.
template <class E, std::size_t N>
const char* name_of(E value, const Choice<E> (&names)[N]) {
  for (const Choice<E>& c : names)
    if (c.value == value) return c.name;
  return "?";
}

//! "a, b, c": the names of a table, for error messages.
template <class E, std::size_t N>
std::string names_list(const Choice<E> (&names)[N]) {
  std::string list;
  for (const Choice<E>& c : names) list += (list.empty() ? "" : ", ") + std::string(c.name);
  return list;
}

//! The value named `name` in `names`; throws parkbench::Error
//! "<what> = '<name>' is unknown (known: a, b, c)" for a name the table lacks.
template <class E, std::size_t N>
E value_of(const std::string& name, const Choice<E> (&names)[N], const std::string& what) {
  for (const Choice<E>& c : names)
    if (name == c.name) return c.value;
  throw Error(what + " = '" + name + "' is unknown (known: " + names_list(names) + ")");
}

//! Whether `names` has `value`: validate()'s check of an enum field (a cast may make any value).
template <class E, std::size_t N>
bool is_named(E value, const Choice<E> (&names)[N]) {
  for (const Choice<E>& c : names)
    if (c.value == value) return true;
  return false;
}

//! The JSON key of a radian field: "max_steer_rad" -> "max_steer_deg".
inline std::string degree_key(const char* radian_key) {
  std::string key = radian_key;
  if (key.size() > 4 && key.compare(key.size() - 4, 4, "_rad") == 0) key.resize(key.size() - 4);
  return key + "_deg";
}

namespace detail {
struct NoVisitor {
  template <class... A>
  void field(A&&...) {}
  template <class... A>
  void angle(A&&...) {}
  template <class... A>
  void choice(A&&...) {}
  template <class... A>
  void object(A&&...) {}
  template <class... A>
  void list(A&&...) {}
  template <class... A>
  void optional(A&&...) {}
  template <class... A>
  void schedule(A&&...) {}
  template <class... A>
  void label(A&&...) {}
  template <class... A>
  void range(A&&...) {}
  template <class... A>
  void map(A&&...) {}
};
template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T,
                 std::void_t<decltype(T::fields(std::declval<T&>(), std::declval<NoVisitor&>()))>>
    : std::true_type {};
template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().validate())>> : std::true_type {
};
template <class T, class = void>
struct HasPreset : std::false_type {};
template <class T>
struct HasPreset<T, std::void_t<decltype(T::preset(std::declval<const std::string&>()))>>
    : std::true_type {};
}  // namespace detail

//! T has a field table.
template <class T>
inline constexpr bool has_fields = detail::HasFields<std::remove_const_t<T>>::value;
//! T has a validate() const that reading runs after the fields.
template <class T>
inline constexpr bool has_validate = detail::HasValidate<T>::value;
//! T has a static preset(name) that reading applies before the other keys.
template <class T>
inline constexpr bool has_preset = detail::HasPreset<T>::value;

}  // namespace parkbench::config
