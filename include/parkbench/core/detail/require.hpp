#pragma once
// The checks behind every config struct's validate(): throw parkbench::Error with
// "Owner.field = value: reason" (core/error.hpp's field_message), the one format of bad-field
// errors across the library.
#include <cmath>
#include <string>

#include "parkbench/core/error.hpp"

namespace parkbench::detail {

//! `value` is printed as given: a number, or text the caller formatted (a range, a list).
template <class T>
void require(bool ok, const std::string& owner, const std::string& field, const T& value,
             const std::string& reason) {
  if (!ok) throw Error(field_message(owner, field, value, reason));
}

inline void require_positive(const char* owner, const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, owner, field, value, "must be finite and > 0");
}

}  // namespace parkbench::detail
