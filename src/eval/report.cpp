#include "parkbench/eval/report.hpp"

#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "parkbench/io/atomic_file.hpp"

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
  const json j {{"planner", report.planner},
                {"n", s.n},
                {"success_rate", s.success_rate},
                {"mean_time_s", s.mean_time_s},
                {"mean_distance_m", s.mean_distance_m},
                {"mean_pivots", s.mean_pivots},
                {"cases", std::move(cases)}};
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

std::string format_table(const std::vector<TableRow>& rows) {
  std::string out = "| Method | Succ. (%) | Time (s) | Dist. (m) | Pivots |\n"
                    "|---|---:|---:|---:|---:|\n";
  char line[256];
  for (const TableRow& r : rows) {
    const Summary& s = r.summary;
    std::snprintf(line, sizeof line, "| %s | %.1f | %.2f | %.1f | %.1f |\n", r.method.c_str(),
                  100.0 * s.success_rate, s.mean_time_s, s.mean_distance_m, s.mean_pivots);
    out += line;
  }
  return out;
}

}  // namespace parkbench::eval
