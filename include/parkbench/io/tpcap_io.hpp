#pragma once
// Loading the TPCAP 2022 benchmark cases (Trajectory Planning Competition of Automated Parking,
// shared/tpcap/README.md) as ordinary scenarios, the goal pose as the target.
//
// A case is one flat sequence of numbers: start x0, y0, theta0; goal xf, yf, thetaf (rear-axle
// midpoint, metres, radians); the obstacle count m; m vertex counts; then every polygon's
// vertices as interleaved x, y. The released files are one CRLF-terminated row; commas and line
// breaks are both accepted as separators, so the "one column" form of the official page reads
// the same. The traps the loader handles: polygons are closed implicitly (the loader appends
// the closing edge), headings are not normalised (the loader wraps them into (-pi, pi]), and
// cases 13-15 lie 4.5e9-8.7e9 m from the origin (the loader subtracts the goal position in
// double precision, so the scene's frame has the goal at (0, 0) and float or grid code
// downstream sees small numbers).
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/core/pose.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace parkbench::io {

//! A case exactly as stored: file frame, headings unwrapped, polygons without a closing vertex.
struct TpcapCase {
  Pose start{};                               //!< x0, y0, theta0 [m, m, rad]
  Pose goal{};                                //!< xf, yf, thetaf [m, m, rad]
  std::vector<std::vector<Point2>> polygons;  //!< obstacle polygons, implicitly closed [m]
};

//! Parses the number sequence. `source` names the file in errors, which also name the value
//! (its 0-based index v[i] and what it holds) for a non-numeric, empty, NaN or infinite value,
//! a vertex count that is not an integer >= 3, and a row shorter or longer than its counts say.
TpcapCase parse_tpcap_case(const std::string& text, const std::string& source);

//! The local origin of a case's scenario: the goal position, in the file frame [m].
inline Point2 tpcap_origin(const TpcapCase& c) { return {c.goal.x, c.goal.y}; }

//! The case as a scenario in the local frame (file frame minus tpcap_origin()): headings
//! wrapped, each polygon closed into a polyline, points interpolated and the target footprint
//! cleared as the ParkBench loader does (config.point_spacing_m, config.clear_target_footprint,
//! config.vehicle). Unlike ParkBench, no node is dropped as an outlier: TPCAP polygons are
//! exact, and dropping a node would open a wall. Throws parkbench::Error naming `source`.
Scenario tpcap_to_scenario(const TpcapCase& c, const std::string& source,
                           const LoaderConfig& config = {});

//! parse_tpcap_case() then tpcap_to_scenario(); the scenario is named after the file stem.
Scenario parse_tpcap(const std::string& text, const std::string& source,
                     const LoaderConfig& config = {});
//! Loads one TPCAP CSV; throws parkbench::Error naming the file on any bad input.
Scenario load_tpcap(const std::filesystem::path& file, const LoaderConfig& config = {});

}  // namespace parkbench::io
