#include "parkbench/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::eval {

using nlohmann::json;

std::string report_to_json(const EvalReport& report) {
  json cases = json::array();
  for (const CaseResult& c : report.cases) {
    cases.push_back({{"scenario", c.scenario},
                     {"success", c.metrics.success},
                     {"status", to_string(c.metrics.status)},
                     {"time_s", c.metrics.time_s},
                     {"distance_m", c.metrics.distance_m},
                     {"pivots", c.metrics.pivots},
                     {"message", c.plan.message}});
  }
  const Summary& s = report.summary;
  json j{{"planner", report.planner},
         {"n", s.n},
         {"success_rate", s.success_rate},
         {"mean_time_s", s.mean_time_s},
         {"mean_distance_m", s.mean_distance_m},
         {"mean_pivots", s.mean_pivots},
         {"cases", std::move(cases)}};
  if (!report.label.empty()) j["label"] = report.label;
  if (!report.cl.empty()) j["cl"] = report.cl;
  if (!report.chunking.empty()) j["chunking"] = report.chunking;
  j["successes"] = s.successes;
  return j.dump(2) + "\n";
}

namespace {
//! CSV field: quoted when it holds a separator, quote or line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}
}  // namespace

std::string report_to_csv(const EvalReport& report) {
  std::ostringstream out;
  out.precision(9);
  out << "scenario,success,status,time_s,distance_m,pivots,final_position_error_m,"
         "final_heading_error_deg\n";
  for (const CaseResult& c : report.cases) {
    const CaseMetrics& m = c.metrics;
    out << csv_field(c.scenario) << ',' << (m.success ? 1 : 0) << ',' << to_string(m.status) << ','
        << m.time_s << ',' << m.distance_m << ',' << m.pivots << ',' << m.final_position_error_m
        << ',' << rad_to_deg(m.final_heading_error_rad) << '\n';
  }
  return out.str();
}

void save_report_json(const EvalReport& report, const std::filesystem::path& file) {
  io::write_file_atomically(file, report_to_json(report));
}

void save_report_csv(const EvalReport& report, const std::filesystem::path& file) {
  io::write_file_atomically(file, report_to_csv(report));
}

EvalReport load_report_summary(const std::filesystem::path& file) {
  const std::string where = file.string();
  const json j = io::parse_json(io::read_file(file, io::kMaxJsonBytes), where);
  auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
      throw Error(where + ": '" + key + "' is missing or not a finite number");
    return j[key].get<double>();
  };
  auto text = [&](const char* key) {
    if (!j.contains(key)) return std::string();
    if (!j[key].is_string()) throw Error(where + ": '" + key + "' is not a string");
    return j[key].get<std::string>();
  };
  if (!j.is_object()) throw Error(where + ": expected a JSON object");
  EvalReport r;
  r.planner = text("planner");
  r.label = text("label");
  r.cl = text("cl");
  r.chunking = text("chunking");
  const double n = number("n"), rate = number("success_rate");
  if (n < 0 || n != std::floor(n) || rate < 0.0 || rate > 1.0)
    throw Error(where + ": 'n' or 'success_rate' out of range");
  r.summary.n = static_cast<std::size_t>(n);
  r.summary.success_rate = rate;
  r.summary.successes = static_cast<std::size_t>(std::lround(rate * n));
  r.summary.mean_time_s = number("mean_time_s");
  r.summary.mean_distance_m = number("mean_distance_m");
  r.summary.mean_pivots = number("mean_pivots");
  return r;
}

std::string format_table(const std::vector<TableRow>& rows, const std::string& first_column) {
  bool columns = false, tracked = false;
  for (const TableRow& r : rows) columns = columns || !r.cl.empty() || !r.chunking.empty();
  for (const TableRow& r : rows) tracked = tracked || !r.tracked.empty();
  std::string out = "| " + first_column + (columns ? " | CL | Chunking" : "") +
                    " | Succ. (%) | Time (s) | Dist. (m) | Pivots" + (tracked ? " | Tracked" : "") +
                    " |\n" +
                    (columns ? "|---|:-:|:-:|---:|---:|---:|---:" : "|---|---:|---:|---:|---:") +
                    (tracked ? "|---:" : "") + "|\n";
  char numbers[160];  // the numbers only: the method text may be any length
  for (const TableRow& r : rows) {
    const Summary& s = r.summary;
    const std::string method = columns ? r.method + " | " + (r.cl.empty() ? "-" : r.cl) + " | " +
                                             (r.chunking.empty() ? "-" : r.chunking)
                                       : r.method;
    if (s.n > 0 && s.successes == 0)  // no successful case: the means do not exist
      std::snprintf(numbers, sizeof numbers, " | %.1f | - | - | -", 100.0 * s.success_rate);
    else
      std::snprintf(numbers, sizeof numbers, " | %.1f | %.*f | %.1f | %.1f", 100.0 * s.success_rate,
                    s.mean_time_s < 0.1 ? 4 : 2, s.mean_time_s, s.mean_distance_m, s.mean_pivots);
    out += "| " + method + numbers +
           (tracked ? " | " + (r.tracked.empty() ? "-" : r.tracked) : "") + " |\n";
  }
  return out;
}

}  // namespace parkbench::eval
