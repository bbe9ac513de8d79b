// The OMPL planners (see ompl_planner.hpp). Compiled against OMPL only when CMake found it
// (PARKBENCH_HAVE_OMPL); otherwise make_ompl_planner() explains how to get it.
#include "parkbench/planners/ompl_planner.hpp"

#include "parkbench/core/error.hpp"
#include "parkbench/core/hash.hpp"

#ifdef PARKBENCH_HAVE_OMPL

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <utility>

#include "parkbench/core/rng.hpp"
#include "parkbench/planners/detail/deadline.hpp"

namespace parkbench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

Pose pose_of(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void set_pose(ob::State* state, const Pose& pose) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(pose.x, pose.y);
  s->setYaw(normalize_angle(pose.heading_rad));
}

//! Uniform samples in the bounds from an RNG with its own seed: OMPL's default sampler draws its
//! seed from a process-wide sequence, so results would depend on what ran before.
class SeededSampler final : public ob::StateSampler {
public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    set_pose(state, {rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
                     rng_.uniformReal(-kPi, kPi)});
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const Pose n = pose_of(near);
    set_pose(state, {n.x + rng_.uniformReal(-distance, distance),
                     n.y + rng_.uniformReal(-distance, distance),
                     n.heading_rad + rng_.uniformReal(-distance, distance)});
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    const Pose m = pose_of(mean);
    set_pose(state, {rng_.gaussian(m.x, std_dev), rng_.gaussian(m.y, std_dev),
                     rng_.gaussian(m.heading_rad, std_dev)});
    space_->enforceBounds(state);
  }
};

//! OMPL's Reeds-Shepp space with two fixes: motions are checked by arc length (OMPL 1.5 counts
//! segments by chord length and heading change, so a three-point turn between nearby poses gets
//! a check only every metre or more), and samplers are seeded from this plan's seed.
class ArcCheckedReedsShepp final : public ob::ReedsSheppStateSpace {
public:
  ArcCheckedReedsShepp(double turning_radius, double step_m, std::uint64_t seed)
      : ob::ReedsSheppStateSpace(turning_radius), step_m_(step_m), seeds_(seed) {}
  // The returned path is resampled with the validator's own interpolation (protected in 1.5).
  using ob::ReedsSheppStateSpace::interpolate;
  unsigned int validSegmentCount(const ob::State* a, const ob::State* b) const override {
    // distance() is the curve length (rho times the normalised length).
    return std::max(1u, static_cast<unsigned int>(std::ceil(distance(a, b) / step_m_)));
  }
  ob::StateSamplerPtr allocDefaultStateSampler() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::make_shared<SeededSampler>(
        this, static_cast<std::uint_fast32_t>(seeds_.next_u64() % 4294967291ULL + 1));
  }

private:
  double step_m_;
  mutable std::mutex mutex_;
  mutable Rng seeds_;
};

//! The project's goal test as an OMPL goal region: centre within position_tol_m and heading within
//! heading_tol_rad (score::reaches_target), which no OMPL distance threshold can express. Samples
//! are the exact target first, then poses well inside the tolerance.
class ParkingGoal final : public ob::GoalSampleableRegion {
public:
  ParkingGoal(const ob::SpaceInformationPtr& si, const Pose& target, const OmplPlannerConfig& c,
              std::uint64_t seed)
      : ob::GoalSampleableRegion(si),
        target_(target),
        config_(c),
        center_(geometric_center(target, c.vehicle)) {
    setThreshold(0.0);
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL + 1));
  }
  bool reaches(const Pose& p) const {
    const Point2 c = geometric_center(p, config_.vehicle);
    return std::hypot(c.x - center_.x, c.y - center_.y) <= config_.position_tol_m &&
           std::abs(angle_diff(p.heading_rad, target_.heading_rad)) <= config_.heading_tol_rad;
  }
  bool isSatisfied(const ob::State* st) const override { return reaches(pose_of(st)); }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    if (distance != nullptr) *distance = distanceGoal(st);
    return isSatisfied(st);
  }
  //! Rear-axle distance to the target: a lower bound of any path's length there, up to the
  //! tolerance (BIT* uses it as its cost-to-go heuristic).
  double distanceGoal(const ob::State* st) const override {
    const Pose p = pose_of(st);
    return std::hypot(p.x - target_.x, p.y - target_.y);
  }
  void sampleGoal(ob::State* st) const override {
    if (samples_++ == 0) {
      set_pose(st, target_);
      return;
    }
    // Centre uniform in a disc of 0.9 tolerance, heading within 0.9 tolerance: inside the test
    // by a margin, so rounding never decides.
    const double r = 0.9 * config_.position_tol_m * std::sqrt(rng_.uniform01());
    const double a = rng_.uniformReal(-kPi, kPi);
    const double h =
        target_.heading_rad + 0.9 * config_.heading_tol_rad * rng_.uniformReal(-1.0, 1.0);
    const double off = config_.vehicle.center_offset();
    set_pose(st, {center_.x + r * std::cos(a) - off * std::cos(h),
                  center_.y + r * std::sin(a) - off * std::sin(h), h});
  }
  //! Distinct goal states a planner may draw. BIT* adds every goal state it can get to its graph
  //! up front, so "unbounded" makes it grow without end; 100 is plenty for RRT-Connect's goal
  //! tree and RRT*'s goal bias.
  unsigned int maxSampleCount() const override { return 100; }

private:
  Pose target_;
  OmplPlannerConfig config_;
  Point2 center_;
  mutable ompl::RNG rng_;
  mutable std::size_t samples_{0};
};

//! OMPL's process-wide seed sequence: reseeded, under this lock, right before each plan's OMPL
//! objects (planner, simplifier) draw their seeds from it.
std::mutex& seed_mutex() {
  static std::mutex mutex;
  return mutex;
}

class OmplPlanner final : public Planner {
public:
  explicit OmplPlanner(const OmplPlannerConfig& config) : config_(config) {
    config_.validate();
    static std::once_flag quiet;
    // OMPL logs to stdout from every planner call (and complains about the reseeding below).
    std::call_once(quiet, [] { ompl::msg::noOutputHandler(); });
  }
  std::string name() const override { return std::string("ompl_") + to_string(config_.algorithm); }
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

private:
  OmplPlannerConfig config_;
};

PlanResult OmplPlanner::plan(const Scenario& scenario, const PlanOptions& options) {
  const Clock::time_point t0 = Clock::now();
  const OmplPlannerConfig& c = config_;
  if (const std::string why = invalid_plan_input(scenario, options); !why.empty())
    return plan_failure(PlanStatus::InvalidInput, why, t0);
  const Pose start{scenario.start.x, scenario.start.y, normalize_angle(scenario.start.heading_rad)};
  const Pose target{scenario.target.x, scenario.target.y,
                    normalize_angle(scenario.target.heading_rad)};
  const CollisionChecker checker(scenario, c.vehicle, c.collision);
  if (checker.collides(start))
    return plan_failure(PlanStatus::StartInCollision, "the start pose collides with an obstacle",
                        t0);
  if (checker.collides(target))
    return plan_failure(PlanStatus::NoPath, "the target pose collides with an obstacle", t0);

  Rng seeds(options.seed ^ fnv1a(scenario.name));
  const double radius = c.vehicle.min_turning_radius();
  auto space = std::make_shared<ArcCheckedReedsShepp>(radius, c.motion_check_step_m, seeds.split());
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, std::min(start.x, target.x) - c.bounds_margin_m);
  bounds.setHigh(0, std::max(start.x, target.x) + c.bounds_margin_m);
  bounds.setLow(1, std::min(start.y, target.y) - c.bounds_margin_m);
  bounds.setHigh(1, std::max(start.y, target.y) + c.bounds_margin_m);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&checker](const ob::State* s) { return !checker.collides(pose_of(s)); });
  si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> from(space);
  set_pose(from.get(), start);
  pdef->addStartState(from);
  auto goal = std::make_shared<ParkingGoal>(si, target, c, seeds.split());
  pdef->setGoal(goal);

  std::vector<PathPoint> path;
  if (goal->reaches(start)) {
    path.push_back({start, 0.0, 1});
  } else {
    ob::PlannerPtr planner;
    std::unique_ptr<og::PathSimplifier> simplifier;
    {
      std::lock_guard<std::mutex> lock(seed_mutex());
      ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seeds.next_u64() % 4294967291ULL + 1));
      switch (c.algorithm) {
        case OmplAlgorithm::RrtConnect: {
          auto p = std::make_shared<og::RRTConnect>(si);
          if (c.range_m > 0.0) p->setRange(c.range_m);
          planner = p;
          break;
        }
        case OmplAlgorithm::RrtStar: {
          auto p = std::make_shared<og::RRTstar>(si);
          if (c.range_m > 0.0) p->setRange(c.range_m);
          planner = p;
          break;
        }
        case OmplAlgorithm::BitStar: {
          auto p = std::make_shared<og::BITstar>(si);
          p->setPruning(false);  // pruning crashes 1.5.2 on these scenes (fixed after 1.6)
          planner = p;
          break;
        }
      }
      planner->setProblemDefinition(pdef);
      planner->setup();
      if (c.algorithm == OmplAlgorithm::RrtConnect && c.simplify)
        simplifier = std::make_unique<og::PathSimplifier>(si, pdef->getGoal());
    }
    const auto deadline = detail::deadline_after<Clock>(t0, options.time_budget_s);
    const ob::PlannerTerminationCondition ptc([&] { return Clock::now() > deadline; });
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      const bool timeout = Clock::now() > deadline;
      return plan_failure(
          timeout ? PlanStatus::Timeout : PlanStatus::NoPath,
          std::string(timeout
                          ? "time budget " + std::to_string(options.time_budget_s) + " s spent: "
                          : "") +
              "OMPL " + planner->getName() + ": " + status.asString(),
          t0);
    }
    og::PathGeometric& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
    if (simplifier) simplifier->simplify(solution, ptc);

    // Every Reeds-Shepp piece resampled at exactly the poses the motion validator checked
    // (t = j / validSegmentCount), plus each cusp, so that a direction change is a point of the
    // path as in rs::interpolate; all are re-checked below.
    const double full_steer = std::atan(c.vehicle.wheelbase / radius);
    ob::State* tmp = si->allocState();
    path.push_back({pose_of(solution.getState(0)), 0.0, 1});
    std::vector<double> ts;
    for (std::size_t i = 0; i + 1 < solution.getStateCount(); ++i) {
      const ob::State* a = solution.getState(i);
      const ob::State* b = solution.getState(i + 1);
      const ob::ReedsSheppStateSpace::ReedsSheppPath rs = space->reedsShepp(a, b);
      const unsigned int n = space->validSegmentCount(a, b);
      ts.clear();
      for (unsigned int j = 1; j <= n; ++j) ts.push_back(static_cast<double>(j) / n);
      double seen = 0.0, last_sign = 0.0;
      for (int k = 0; k < 5; ++k) {
        const double len = rs.length_[k];
        if (rs.type_[k] == ob::ReedsSheppStateSpace::RS_NOP || len == 0.0) continue;
        if (last_sign != 0.0 && last_sign * len < 0.0 && rs.length() > 0.0)
          ts.push_back(seen / rs.length());
        last_sign = len;
        seen += std::abs(len);
      }
      std::sort(ts.begin(), ts.end());
      for (const double t : ts) {
        PathPoint point;
        const bool end = t >= 1.0;
        if (!end) space->interpolate(a, rs, t, tmp);
        point.pose = pose_of(end ? b : tmp);
        // The segment this sample lies on (a boundary belongs to the earlier one): its sign is
        // the direction, its type the steering.
        const double along = t * rs.length();  // both in units of the turning radius
        double done = 0.0;
        for (int k = 0; k < 5; ++k) {
          const double len = rs.length_[k];
          if (rs.type_[k] == ob::ReedsSheppStateSpace::RS_NOP || len == 0.0) continue;
          point.direction = len > 0.0 ? 1 : -1;
          point.steer_rad =
              rs.type_[k] == ob::ReedsSheppStateSpace::RS_LEFT
                  ? full_steer
                  : (rs.type_[k] == ob::ReedsSheppStateSpace::RS_RIGHT ? -full_steer : 0.0);
          done += std::abs(len);
          if (along <= done + 1e-12) break;
        }
        path.push_back(point);
      }
    }
    si->freeState(tmp);
    if (path.size() > 1) path[0].direction = path[1].direction;
  }

  // The evaluation's test, on the poses returned.
  for (const PathPoint& p : path)
    if (checker.collides(p.pose))
      return plan_failure(PlanStatus::NoPath, "internal: a returned pose collides", t0);
  if (!goal->reaches(path.back().pose))
    return plan_failure(PlanStatus::NoPath, "internal: the path's end misses the goal test", t0);
  PlanResult result;
  result.status = PlanStatus::Success;
  result.path = std::move(path);
  result.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  result.message = std::to_string(result.path.size()) + " poses";
  return result;
}

}  // namespace

bool ompl_available() { return true; }

std::unique_ptr<Planner> make_ompl_planner(const OmplPlannerConfig& config) {
  return std::make_unique<OmplPlanner>(config);
}

}  // namespace parkbench

#else  // no OMPL in this build

namespace parkbench {

bool ompl_available() { return false; }

std::unique_ptr<Planner> make_ompl_planner(const OmplPlannerConfig& config) {
  config.validate();
  throw Error(std::string("the OMPL planners are not in this build: install OMPL (Debian: "
                          "libompl-dev) and configure with -DPARKBENCH_WITH_OMPL=ON (planner "
                          "ompl_") +
              to_string(config.algorithm) + ")");
}

}  // namespace parkbench

#endif
