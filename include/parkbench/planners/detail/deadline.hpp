#pragma once
// The clock time at which a plan's time budget runs out, in saturating arithmetic: a budget of
// seconds converted to the clock's nanosecond count overflows (and wraps to the past) above about
// 9.2e9 s, so a huge budget would mean no time at all. Every planner takes its deadline from here.
#include <chrono>

namespace parkbench::detail {

//! `start` + `budget_s` seconds, or the clock's last time point when that lies (nearly) beyond
//! it. `budget_s` must be finite and > 0 (the planners check it first).
template <class Clock = std::chrono::steady_clock>
typename Clock::time_point deadline_after(typename Clock::time_point start, double budget_s) {
  using Duration = typename Clock::duration;
  const auto end = Clock::time_point::max();
  // The room left up to the clock's end, in seconds. Half of it is the cut-off, so that the
  // conversion below never rounds past the end (the room is ~292 years on a nanosecond clock:
  // any budget beyond half of it means "no limit").
  // (In doubles: `end - start` itself would overflow for a start before the clock's epoch.)
  const auto seconds = [](auto t) {
    return std::chrono::duration<double>(t.time_since_epoch()).count();
  };
  const double room_s = seconds(end) - seconds(start);
  if (!(budget_s < 0.5 * room_s)) return end;
  return start + std::chrono::duration_cast<Duration>(std::chrono::duration<double>(budget_s));
}

}  // namespace parkbench::detail
