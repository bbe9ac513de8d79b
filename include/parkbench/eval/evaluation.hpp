#pragma once
// Runs a planner on a set of scenarios (the paper's Table 1 protocol: the logged start pose of
// every scenario, one plan each) and scores each case with the metrics of eval/metrics.hpp.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/score/metrics.hpp"
#include "parkbench/score/perturbation.hpp"

namespace parkbench::eval {

//! Makes one planner instance; called once per worker thread, from the calling thread.
using PlannerFactory = std::function<std::unique_ptr<Planner>()>;

//! FNV-1a of a scenario name: the per-case key of a perturbation, independent of case order.
std::uint64_t case_key(const std::string& scenario_name);

struct EvalOptions {
  int threads{1};                     //!< worker threads, each with its own planner instance
  PlanOptions plan{};                 //!< passed to every plan() call (time budget)
  score::SuccessCriteria criteria{};  //!< how a path is judged
  //! Robustness runs: each case is planned on score::perturb(scenario, perturbation, hash of its
  //! name) and judged in that case's true scene. Inactive by default (the paper's protocol).
  score::Perturbation perturbation{};
  void validate() const;
};

//! One scenario's outcome.
struct CaseResult {
  std::string scenario;        //!< scenario name
  score::CaseMetrics metrics;  //!< metrics.time_s is steady_clock around this case's plan() call
  PlanResult plan;             //!< the planner's answer (path, status, message)
  Pose start{};                //!< the start planned from (shifted under a perturbation)
  bool start_kept{false};      //!< perturbation: no clear shifted start, the logged one was used
};

struct EvalReport {
  std::string planner;            //!< Planner::name()
  std::string label;              //!< method name for tables (empty: the planner's name)
  std::string cl, chunking;       //!< table columns "CL" and "Chunking" (empty: not shown)
  std::vector<CaseResult> cases;  //!< in the order of the scenarios given
  score::Summary summary;
};

//! Called after each finished case (from a worker thread, serialised by a mutex).
using CaseCallback = std::function<void(std::size_t done, std::size_t total, const CaseResult&)>;

//! Plans every scenario and scores it against ALL its obstacles. Cases are independent, so the
//! result does not depend on the thread count except for the measured times. A planner that
//! throws makes the whole evaluation throw (a misconfigured planner is a set-up error).
EvalReport evaluate(const std::vector<Scenario>& scenarios, const PlannerFactory& factory,
                    const EvalOptions& options, const CaseCallback& on_case = {});

}  // namespace parkbench::eval
