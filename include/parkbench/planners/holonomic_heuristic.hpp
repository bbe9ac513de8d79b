#pragma once
// The "holonomic with obstacles" heuristic of Hybrid A*: Dijkstra from the goal over an
// 8-connected 2D grid whose cells near an obstacle are blocked. Mirrors PythonRobotics'
// dynamic_programming_heuristic.calc_distance_heuristic (paper section 2.1, appendix E).
#include <chrono>
#include <limits>
#include <vector>

#include "parkbench/core/pose.hpp"

namespace parkbench {

//! An integer cell box [min_x, max_x] x [min_y, max_y] of a grid with square cells of edge
//! `resolution_m`; cell (ix, iy) is centred at (ix * resolution_m, iy * resolution_m), i.e. a
//! point maps to its cell by rounding (as PythonRobotics' round(x / resolution)).
struct GridBox {
  double resolution_m{0.5};  //!< cell edge [m]
  int min_x{0}, min_y{0};    //!< inclusive lower cell indices
  int max_x{0}, max_y{0};    //!< inclusive upper cell indices

  int width() const { return max_x - min_x + 1; }
  int height() const { return max_y - min_y + 1; }
  bool contains(int ix, int iy) const {
    return ix >= min_x && ix <= max_x && iy >= min_y && iy <= max_y;
  }
  //! The cell of a world coordinate (std::lround; Python's round() differs only exactly on a
  //! half, where it rounds to even). The coordinate must be finite.
  int cell(double coordinate_m) const;
  //! The box of cells covering `points`, grown to also cover each of `extra`.
  static GridBox around(const std::vector<Point2>& points, const std::vector<Point2>& extra,
                        double resolution_m);
};

//! Cost-to-goal of every grid cell, in cell units (a straight step costs 1, a diagonal one
//! sqrt(2)), exactly as PythonRobotics: its Hybrid A* multiplies this by H_COST without
//! converting to metres, and we keep that so the weights mean the same.
class HolonomicHeuristic {
public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  //! Blocks every cell whose centre lies within `robot_radius_m` of an obstacle point, then runs
  //! Dijkstra from the goal's cell (never blocked itself, as in the original) over the box.
  //! If the goal's cell lies outside `box`, every cell is unreachable.
  //! `value_blocked_border`: blocked cells next to a reached free cell get a cost too (one step
  //! more, never expanded from), so a pose whose cell is just inside the blocked margin, as a
  //! parked car's often is, still has an estimate (the original leaves them unreachable).
  //! `deadline`: Dijkstra stops there (a box of millions of cells takes seconds) and
  //! timed_out() says so; the costs are then incomplete and must not be used.
  HolonomicHeuristic(const GridBox& box, const std::vector<Point2>& obstacle_points,
                     const Point2& goal, double robot_radius_m, bool value_blocked_border = false,
                     std::chrono::steady_clock::time_point deadline =
                         std::chrono::steady_clock::time_point::max());

  //! Cost in cells from cell (ix, iy) to the goal; kUnreachable if blocked, outside or cut off.
  double cost(int ix, int iy) const;
  //! Cost of the cell containing a world point.
  double cost_at(const Point2& p) const { return cost(box_.cell(p.x), box_.cell(p.y)); }
  bool blocked(int ix, int iy) const;
  const GridBox& box() const { return box_; }
  //! Number of cells with a finite cost (the original's len(closed_set)).
  int reachable_cells() const { return reachable_; }
  //! True when the deadline stopped Dijkstra before it had reached every cell it could.
  bool timed_out() const { return timed_out_; }

private:
  int flat(int ix, int iy) const { return (iy - box_.min_y) * box_.width() + (ix - box_.min_x); }

  GridBox box_;
  int goal_x_{0}, goal_y_{0};
  std::vector<unsigned char> blocked_;
  std::vector<double> cost_;
  int reachable_{0};
  bool timed_out_{false};
};

}  // namespace parkbench
