#pragma once
// The checks behind the validate() of the core's config structs: throw parkbench::Error with
// "Owner.field = value: reason" (core/error.hpp's field_message).
#include <cmath>

#include "parkbench/core/error.hpp"

namespace parkbench::detail {

inline void require(bool ok, const char* owner, const char* field, double value,
                    const char* reason) {
  if (!ok) throw Error(field_message(owner, field, value, reason));
}

inline void require_positive(const char* owner, const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, owner, field, value, "must be finite and > 0");
}

}  // namespace parkbench::detail
