#pragma once
// Step counts for log lines ("1.2M", "35.0k", "812"), shared by the curricula's event messages.
#include <cstdint>
#include <cstdio>
#include <string>

namespace parkbench::detail {

inline std::string format_steps(std::int64_t steps) {
  char buffer[32];
  const double s = static_cast<double>(steps);
  if (steps >= 1000000)
    std::snprintf(buffer, sizeof buffer, "%.1fM", s / 1e6);
  else if (steps >= 1000)
    std::snprintf(buffer, sizeof buffer, "%.1fk", s / 1e3);
  else
    std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(steps));
  return buffer;
}

}  // namespace parkbench::detail
