// TPCAP case loader. The format and its traps are described in shared/tpcap/README.md; every
// rejection names the file and the value (index and meaning).
#include "parkbench/io/tpcap_io.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::io {
namespace {

//! Local coordinates beyond this (after subtracting the goal) are corrupt data, as in the
//! ParkBench loader [m].
constexpr double kAbsurdCoordinate_m = 1e7;
//! Values in the header: start, goal, obstacle count.
constexpr std::size_t kHeaderValues = 7;
const char* const kHeaderNames[kHeaderValues] = {
    "x0 (start x)", "y0 (start y)",          "theta0 (start heading)", "xf (goal x)",
    "yf (goal y)",  "thetaf (goal heading)", "m (obstacle count)"};

std::string trim(const std::string& s) {
  const char* space = " \t\r\n\f\v";
  const auto first = s.find_first_not_of(space);
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(space) - first + 1);
}

//! Splits on commas and line breaks. Trailing empty fields (the final CRLF) are dropped; an
//! empty field anywhere else is kept so that it is reported by index.
std::vector<std::string> split_values(const std::string& text) {
  std::vector<std::string> values;
  std::string current;
  for (const char c : text) {
    if (c == ',' || c == '\n') {
      values.push_back(trim(current));
      current.clear();
    } else {
      current += c;
    }
  }
  values.push_back(trim(current));
  while (!values.empty() && values.back().empty()) values.pop_back();
  return values;
}

class Row {
public:
  Row(std::vector<std::string> values, const std::string& source)
      : values_(std::move(values)), source_(source) {}

  std::size_t size() const { return values_.size(); }

  [[noreturn]] void fail(std::size_t index, const std::string& what,
                         const std::string& problem) const {
    throw Error(source_ + ": v[" + std::to_string(index) + "] (" + what + "): " + problem);
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw Error(source_ + ": " + problem);
  }

  double number(std::size_t index, const std::string& what) const {
    const std::string& text = values_.at(index);
    if (text.empty()) fail(index, what, "empty value (two separators in a row)");
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size())
      fail(index, what, "'" + shorten(text) + "' is not a number");
    // strtod reads "nan", "inf" and overflows to HUGE_VAL; none is a coordinate.
    if (!std::isfinite(x)) fail(index, what, "'" + shorten(text) + "' is not a finite number");
    return x;
  }

  //! A count: an integer in [min, max].
  std::size_t count(std::size_t index, const std::string& what, double min, double max,
                    const std::string& range) const {
    const double x = number(index, what);
    if (x != std::floor(x)) fail(index, what, shorten(values_[index]) + " is not an integer");
    if (x < min || x > max) fail(index, what, shorten(values_[index]) + " " + range);
    return static_cast<std::size_t>(x);
  }

private:
  static std::string shorten(const std::string& text) {
    return text.size() > 40 ? text.substr(0, 37) + "..." : text;
  }
  std::vector<std::string> values_;
  const std::string& source_;
};

}  // namespace

TpcapCase parse_tpcap_case(const std::string& text, const std::string& source) {
  const Row row(split_values(text), source);
  if (row.size() < kHeaderValues)
    row.fail("truncated row: " + std::to_string(row.size()) + " value(s), at least " +
             std::to_string(kHeaderValues) + " needed (start x0 y0 theta0, goal xf yf thetaf, " +
             "obstacle count m)");
  double header[kHeaderValues - 1];
  for (std::size_t i = 0; i + 1 < kHeaderValues; ++i) header[i] = row.number(i, kHeaderNames[i]);
  // Every obstacle needs at least its count and three vertices, which bounds m by the row.
  const std::size_t m = row.count(kHeaderValues - 1, kHeaderNames[kHeaderValues - 1], 1.0,
                                  static_cast<double>(row.size()),
                                  "is out of range (a case needs at least one obstacle)");
  if (row.size() < kHeaderValues + m)
    row.fail("truncated row: " + std::to_string(row.size()) +
             " values, but m = " + std::to_string(m) + " obstacles need " +
             std::to_string(kHeaderValues + m) + " for the header and the vertex counts alone");
  std::vector<std::size_t> counts(m);
  std::size_t expected = kHeaderValues + m;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t index = kHeaderValues + k;
    const std::string what = "vertex count of obstacle " + std::to_string(k);
    const double value = row.number(index, what);
    if (value == 0.0) row.fail(index, what, "empty polygon (0 vertices)");
    counts[k] = row.count(index, what, 3.0, static_cast<double>(row.size()),
                          "is out of range (a polygon needs at least 3 vertices)");
    expected += 2 * counts[k];
  }
  if (row.size() != expected)
    row.fail(std::string(row.size() < expected ? "truncated row" : "row too long") + ": " +
             std::to_string(row.size()) + " values, but the vertex counts v[" +
             std::to_string(kHeaderValues) + ".." + std::to_string(kHeaderValues + m - 1) +
             "] ask for " + std::to_string(expected));

  TpcapCase c;
  c.start = {header[0], header[1], header[2]};
  c.goal = {header[3], header[4], header[5]};
  c.polygons.resize(m);
  std::size_t index = kHeaderValues + m;
  for (std::size_t k = 0; k < m; ++k) {
    c.polygons[k].reserve(counts[k]);
    for (std::size_t j = 0; j < counts[k]; ++j, index += 2) {
      const std::string where = "obstacle " + std::to_string(k) + ", vertex " + std::to_string(j);
      const double x = row.number(index, where + ", x");
      const double y = row.number(index + 1, where + ", y");
      c.polygons[k].push_back({x, y});
    }
  }
  return c;
}

Scenario tpcap_to_scenario(const TpcapCase& c, const std::string& source,
                           const LoaderConfig& config) {
  config.validate();
  if (c.polygons.empty()) throw Error(source + ": no obstacles");
  // Subtracting in double before anything else: at 8.7e9 m a double still resolves ~1e-6 m,
  // and the difference of two nearby doubles is exact, so the local frame loses nothing.
  const Point2 origin = tpcap_origin(c);
  auto local = [&](const Point2& p, const std::string& what) {
    const Point2 q{p.x - origin.x, p.y - origin.y};
    if (std::abs(q.x) > kAbsurdCoordinate_m || std::abs(q.y) > kAbsurdCoordinate_m)
      throw Error(source + ": " + what + " lies " + std::to_string(std::hypot(q.x, q.y)) +
                  " m from the goal (more than 1e7 m: corrupt data)");
    return q;
  };

  Scenario scenario;
  scenario.name = std::filesystem::path(source).stem().string();
  scenario.source_path = source;
  const Point2 start = local({c.start.x, c.start.y}, "the start");
  scenario.start = {start.x, start.y, normalize_angle(c.start.heading_rad)};
  scenario.target = {0.0, 0.0, normalize_angle(c.goal.heading_rad)};
  for (std::size_t k = 0; k < c.polygons.size(); ++k) {
    const auto& polygon = c.polygons[k];
    if (polygon.size() < 3)
      throw Error(source + ": obstacle " + std::to_string(k) + ": a polygon needs at least 3 " +
                  "vertices, got " + std::to_string(polygon.size()));
    Polyline line;
    line.nodes.reserve(polygon.size() + 1);
    for (std::size_t j = 0; j < polygon.size(); ++j)
      line.nodes.push_back(
          local(polygon[j], "obstacle " + std::to_string(k) + ", vertex " + std::to_string(j)));
    // The closing edge is implicit in TPCAP; a file that repeats the first vertex has it already.
    if (line.nodes.back().x != line.nodes.front().x || line.nodes.back().y != line.nodes.front().y)
      line.nodes.push_back(line.nodes.front());
    scenario.obstacles.push_back(std::move(line));
  }
  const std::size_t cut = parkbench::detail::interpolate_and_clear(scenario, config);
  // TPCAP goals are free for the TPCAP car; a cut means a larger car (e.g. ParkBench's) was
  // asked to park there, and the scene it is judged in is no longer the competition's.
  if (cut > 0)
    spdlog::warn(
        "{}: the target footprint of the {:.3f} m x {:.3f} m car overlaps {} obstacle "
        "polygon(s); cut out of them, as the ParkBench loader does",
        source, config.vehicle.length, config.vehicle.width, cut);
  if (scenario.obstacle_points.empty() && scenario.obstacles.empty())
    throw Error(source + ": no obstacles left after clearing the target footprint");
  return scenario;
}

Scenario parse_tpcap(const std::string& text, const std::string& source,
                     const LoaderConfig& config) {
  return tpcap_to_scenario(parse_tpcap_case(text, source), source, config);
}

Scenario load_tpcap(const std::filesystem::path& file, const LoaderConfig& config) {
  if (!std::filesystem::is_regular_file(file)) throw Error(file.string() + ": no such TPCAP file");
  // The JSON text cap (32 MiB) for CSV too: released cases are < 1 kB, parsed values ~4x text.
  return parse_tpcap(read_file(file, kMaxJsonBytes), file.string(), config);
}

}  // namespace parkbench::io
