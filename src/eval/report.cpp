#include "parkbench/eval/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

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
  const score::Summary& s = report.summary;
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
  const TimeDistribution d = time_distribution(report);
  j["median_time_s"] = d.median_s;
  j["p90_time_s"] = d.p90_s;
  j["max_time_s"] = d.max_s;
  return j.dump(2) + "\n";
}

TimeDistribution time_distribution(const EvalReport& report) {
  std::vector<double> times;
  for (const CaseResult& c : report.cases)
    if (c.metrics.success) times.push_back(c.metrics.time_s);
  TimeDistribution d;
  if (times.empty()) return d;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  d.median_s = n % 2 == 1 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
  // Nearest rank: the smallest time that at least 90 % of the successes do not exceed.
  const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n)));
  d.p90_s = times[std::max<std::size_t>(rank, 1) - 1];
  d.max_s = times.back();
  return d;
}

const char* parkbench_version() { return PARKBENCH_VERSION_TEXT; }
const char* parkbench_git_commit() { return PARKBENCH_GIT_COMMIT; }

namespace {

constexpr std::array<std::uint32_t, 64> kSha256Rounds{
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

//! One 64-byte block into the state (FIPS 180-4, section 6.2.2).
void sha256_block(std::array<std::uint32_t, 8>& h, const unsigned char* block) {
  std::array<std::uint32_t, 64> w{};
  for (int t = 0; t < 16; ++t)
    w[t] = std::uint32_t{block[4 * t]} << 24 | std::uint32_t{block[4 * t + 1]} << 16 |
           std::uint32_t{block[4 * t + 2]} << 8 | std::uint32_t{block[4 * t + 3]};
  for (int t = 16; t < 64; ++t) {
    const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  std::array<std::uint32_t, 8> v = h;
  for (int t = 0; t < 64; ++t) {
    const std::uint32_t e = v[4], a = v[0];
    const std::uint32_t t1 = v[7] + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) +
                             ((e & v[5]) ^ (~e & v[6])) + kSha256Rounds[t] + w[t];
    const std::uint32_t t2 =
        (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & v[1]) ^ (a & v[2]) ^ (v[1] & v[2]));
    v = {t1 + t2, a, v[1], v[2], v[3] + t1, e, v[5], v[6]};
  }
  for (int i = 0; i < 8; ++i) h[i] += v[i];
}

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  std::array<std::uint32_t, 8> h{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t full = bytes.size() / 64 * 64;
  for (std::size_t at = 0; at < full; at += 64) sha256_block(h, data + at);
  // The padding: a 1 bit, zeros, and the message length in bits, big-endian, in one or two
  // blocks.
  unsigned char tail[128] = {};
  const std::size_t rest = bytes.size() - full;
  std::copy(data + full, data + bytes.size(), tail);
  tail[rest] = 0x80;
  const std::size_t tail_size = rest < 56 ? 64 : 128;
  const std::uint64_t bits = static_cast<std::uint64_t>(bytes.size()) * 8;
  for (int i = 0; i < 8; ++i) tail[tail_size - 1 - i] = static_cast<unsigned char>(bits >> (8 * i));
  for (std::size_t at = 0; at < tail_size; at += 64) sha256_block(h, tail + at);
  char hex[65];
  for (int i = 0; i < 8; ++i) std::snprintf(hex + 8 * i, 9, "%08x", h[i]);
  return std::string(hex, 64);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) break;
      const auto first = line.find_first_not_of(" \t", colon + 1);
      return first == std::string::npos ? "unknown" : line.substr(first);
    }
  return "unknown";
}

unsigned cpu_cores() { return std::thread::hardware_concurrency(); }

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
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
    const score::CaseMetrics& m = c.metrics;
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

namespace {
//! A report object's summary, label and columns; `where` names it in errors.
EvalReport summary_from_json(const json& j, const std::string& where) {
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
}  // namespace

EvalReport load_report_summary(const std::filesystem::path& file) {
  const std::string where = file.string();
  return summary_from_json(io::parse_json(io::read_file(file, io::kMaxJsonBytes), where), where);
}

std::string tracked_cell(std::size_t tracked, std::size_t planned, double max_lateral_error_m) {
  char text[128];
  std::snprintf(text, sizeof text, "%zu/%zu (%.1f %%), %.3f m", tracked, planned,
                planned ? 100.0 * static_cast<double>(tracked) / static_cast<double>(planned) : 0.0,
                max_lateral_error_m);
  return text;
}

std::vector<TableRow> load_table_rows(const std::filesystem::path& file) {
  const std::string where = file.string();
  const json j = io::parse_json(io::read_file(file, io::kMaxJsonBytes), where);
  if (!j.is_object()) throw Error(where + ": expected a JSON object");
  // A given --label names the row; the default one (planner, planner (preset)) gets the policy,
  // "rl (retry) [policy policy.pbck 1a2b3c4d]", when the provenance names one.
  auto name = [](const json& provenance, const EvalReport& r) {
    const json* planner =
        provenance.is_object() && provenance.contains("planner") ? &provenance["planner"] : nullptr;
    std::string method = r.planner;
    if (planner && planner->value("preset", json()).is_string())
      method += " (" + (*planner)["preset"].get<std::string>() + ")";
    if (!r.label.empty() && r.label != method) return r.label;
    if (planner && planner->contains("policy") && (*planner)["policy"].is_object()) {
      const json& policy = (*planner)["policy"];
      method += " [policy " +
                std::filesystem::path(policy.value("file", std::string())).filename().string() +
                " " + policy.value("sha256", std::string()).substr(0, 8) + "]";
    }
    return method;
  };
  auto row = [&](const json& report, const std::string& what, const json& provenance,
                 const std::string& prefix) {
    const EvalReport r = summary_from_json(report, what);
    TableRow out{prefix + name(provenance, r), r.summary, r.cl, r.chunking};
    if (report.contains("track")) {  // --track: the Tracked column
      const json& t = report["track"];
      try {
        out.tracked =
            tracked_cell(t.at("tracked").get<std::size_t>(), t.at("planned").get<std::size_t>(),
                         t.at("max_lateral_error_m").get<double>());
      } catch (const json::exception& e) {
        throw Error(what + ": track: " + e.what());
      }
    }
    return out;
  };
  const json top = j.value("provenance", json());
  std::vector<TableRow> rows;
  if (j.contains("sets")) {  // a suite report
    if (!j["sets"].is_array()) throw Error(where + ": 'sets' is not an array");
    const std::string label =
        j.value("label", json()).is_string() ? j["label"].get<std::string>() : std::string();
    for (std::size_t i = 0; i < j["sets"].size(); ++i) {
      json set = j["sets"][i];
      const std::string what = where + ": sets/" + std::to_string(i);
      if (!set.is_object() || !set.value("name", json()).is_string())
        throw Error(what + ": expected a set with a \"name\"");
      set["planner"] = j.value("planner", json(""));
      if (!label.empty()) set["label"] = label;
      rows.push_back(row(set, what, top, ""));
      rows.back().method += ": " + set["name"].get<std::string>();
    }
    return rows;
  }
  for (const char* key : {"settings", "runs"})  // a sweep report
    if (j.contains(key)) {
      if (!j[key].is_array()) throw Error(where + ": '" + key + "' is not an array");
      for (std::size_t i = 0; i < j[key].size(); ++i) {
        const json& run = j[key][i];
        const std::string what = where + ": " + key + "/" + std::to_string(i);
        if (!run.is_object()) throw Error(what + ": expected a report object");
        const std::string perturbation = run.value("perturbation", json()).is_string()
                                             ? run["perturbation"].get<std::string>() + " / "
                                             : std::string();
        rows.push_back(row(run, what, run.value("provenance", top), perturbation));
      }
      return rows;
    }
  rows.push_back(row(j, where, top, ""));
  return rows;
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
    const score::Summary& s = r.summary;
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
