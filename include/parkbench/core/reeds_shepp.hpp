#pragma once
// Reeds-Shepp curves: shortest paths for a car that drives forward and backward with a bounded
// turning radius, free space, no obstacles (Reeds & Shepp 1990, "Optimal paths for a car that
// goes both forwards and backwards"). Used by Hybrid A* for its analytic expansion and as a
// non-holonomic heuristic.
//
// All 48 words of the five families CSC, CCC, CCCC, CCSC and CCSCC are generated from the paper's
// formulas 8.1-8.11 (LpSpLp, LpSpRp, LpRmL, LpRupLumRm, LpRumLumRp, LpRmSmLm, LpRmSmRm,
// LpRmSLmRp), each with its time-flip, reflection, both, and (for CCC and CCSC) the backwards
// variant. The maths works on a unit radius; every length here is already scaled to metres.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "parkbench/core/path_point.hpp"
#include "parkbench/core/pose.hpp"

namespace parkbench::rs {

//! Steering of one segment: full left, straight, full right (the char is the word's letter).
enum class SegmentType : char { Left = 'L', Straight = 'S', Right = 'R' };

//! One segment of a Reeds-Shepp path at constant steering.
struct Segment {
  SegmentType type{SegmentType::Straight};
  double length{0.0};  //!< signed arc length [m]: + forward, - reverse
};

//! A Reeds-Shepp path: up to five segments, in driving order from the start pose.
//! Segments are canonical: none has zero length, and no two neighbours share type and sign
//! (so a straight line is the one-segment word "S+").
struct Path {
  std::array<Segment, 5> segments{};
  int count{0};              //!< number of used entries of `segments`, 0..5
  double total_length{0.0};  //!< sum of |segment length| [m]

  //! The word with the direction of each segment, e.g. "L+S-R+"; "" for the empty path.
  std::string word() const;
};

//! Every valid candidate of every family, in a fixed order (deterministic), already checked to
//! end at `goal` within 1e-6 m / rad. Duplicates of the same word may appear (e.g. a time-flip that
//! degenerates to the same path). Never empty for finite poses.
//! Throws parkbench::Error if turning_radius is not finite and > 0 or a pose is not finite.
std::vector<Path> all_paths(const Pose& start, const Pose& goal, double turning_radius);

//! The shortest candidate (ties: the first in all_paths order). Does not allocate.
//! Returns std::nullopt only if no candidate was valid (not expected for finite poses).
//! Throws parkbench::Error if turning_radius is not finite and > 0 or a pose is not finite.
std::optional<Path> shortest_path(const Pose& start, const Pose& goal, double turning_radius);

//! Poses along `path` driven from `start`: the first point is `start`, the last the exact end
//! pose, every segment boundary (cusps included) is a point, and consecutive points are at most
//! `step` metres of arc apart (each segment is cut into equal pieces). Each point carries the
//! motion that reached it: direction = sign of its segment (the start point takes the first
//! segment's), steer_rad = +atan(wheelbase / radius) on Left, -atan(...) on Right, 0 on Straight;
//! steer_rad is 0 everywhere when wheelbase == 0. Headings are normalised to [-pi, pi].
//! The empty path gives the single point `start`.
//! Throws parkbench::Error if turning_radius or step is not finite and > 0, if wheelbase < 0,
//! or if the samples would exceed 1e7 points.
std::vector<PathPoint> interpolate(const Path& path, const Pose& start, double turning_radius,
                                   double step, double wheelbase = 0.0);

//! Pose after driving `path` from `start`, exact closed form per segment (no sampling).
//! Heading normalised to [-pi, pi]. Does not throw and does not allocate.
Pose end_pose(const Path& path, const Pose& start, double turning_radius);

//! Pose after driving one segment from `start` (closed form); the building block of end_pose.
Pose advance(const Pose& start, const Segment& segment, double turning_radius);

namespace detail {
//! all_paths without its end-pose check, so that tests can prove the formulas themselves exact
//! (all_paths would silently drop a wrong candidate).
std::vector<Path> unchecked_paths(const Pose& start, const Pose& goal, double turning_radius);
}  // namespace detail

}  // namespace parkbench::rs

#include "parkbench/core/detail/reeds_shepp_impl.hpp"
