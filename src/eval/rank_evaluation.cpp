#include "parkbench/eval/rank_evaluation.hpp"

#include <exception>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/work_share.hpp"

namespace parkbench::eval {

std::string pack_cases(const std::vector<CaseResult>& cases) {
  ByteWriter w;
  w.put<std::uint64_t>(cases.size());
  for (const CaseResult& c : cases) {
    w.put_string(c.scenario);
    w.put(c.metrics);  // plain numbers and an enum
    w.put(c.plan.status);
    w.put<std::uint64_t>(c.plan.path.size());
    for (const PathPoint& p : c.plan.path) w.put(p);
    w.put(c.plan.time_s);
    w.put_string(c.plan.message);
    w.put(c.start);
    w.put(c.start_kept);
  }
  return w.take();
}

std::vector<CaseResult> unpack_cases(const std::string& bytes) {
  ByteReader r(bytes, "unpack_cases");
  std::vector<CaseResult> cases(static_cast<std::size_t>(r.get<std::uint64_t>()));
  for (CaseResult& c : cases) {
    c.scenario = r.get_string();
    c.metrics = r.get<score::CaseMetrics>();
    c.plan.status = r.get<PlanStatus>();
    c.plan.path.resize(static_cast<std::size_t>(r.get<std::uint64_t>()));
    for (PathPoint& p : c.plan.path) p = r.get<PathPoint>();
    c.plan.time_s = r.get<double>();
    c.plan.message = r.get_string();
    c.start = r.get<Pose>();
    c.start_kept = r.get<bool>();
  }
  if (!r.done()) throw Error("unpack_cases: bytes left after the last case");
  return cases;
}

EvalReport evaluate_on_ranks(const mpi::Communicator& comm, const std::vector<Scenario>& scenarios,
                             const PlannerFactory& factory, const EvalOptions& options,
                             const CaseCallback& on_case) {
  if (comm.size() == 1) return evaluate(scenarios, factory, options, on_case);
  const mpi::Block mine = mpi::my_block(static_cast<int>(scenarios.size()), comm);
  const std::vector<Scenario> part(scenarios.begin() + mine.begin, scenarios.begin() + mine.end());
  EvalReport report;
  std::string error;
  try {
    if (!part.empty())
      report = evaluate(part, factory, options, on_case);
    else if (factory)
      report.planner = factory()->name();
  } catch (const std::exception& e) {
    error = e.what();
  }
  // Every rank learns of a failure on any rank, so none waits for cases that never come.
  const std::vector<std::string> pieces =
      mpi::allgather_strings(comm, error.empty() ? "+" + pack_cases(report.cases) : "-" + error);
  std::vector<CaseResult> all;
  for (std::size_t r = 0; r < pieces.size(); ++r) {
    const std::string& piece = pieces[r];
    if (piece.empty() || piece[0] == '-')
      throw mpi::CollectiveError("evaluation failed on rank " + std::to_string(r) + ": " +
                                 piece.substr(piece.empty() ? 0 : 1));
    for (CaseResult& c : unpack_cases(piece.substr(1))) all.push_back(std::move(c));
  }
  report.cases = std::move(all);
  std::vector<score::CaseMetrics> metrics;
  for (const CaseResult& c : report.cases) metrics.push_back(c.metrics);
  report.summary = score::summarize(metrics);
  return report;
}

}  // namespace parkbench::eval
