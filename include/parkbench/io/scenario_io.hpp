#pragma once
// Loading and writing ParkBench scenario files (see shared/parkbench/README.md for the format).
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench {

struct LoaderConfig {
  double point_spacing_m{0.1};  //!< interpolation step along obstacle polylines [m]
  //! Obstacle nodes farther than this from both start and target are dropped as outliers [m].
  double outlier_radius_m{60.0};
  //! Drop obstacle points inside the footprint at the target, and cut polylines there too.
  bool clear_target_footprint{true};
  VehicleParams vehicle{};  //!< footprint used to clear the target
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("point_spacing_m", self.point_spacing_m);
    v.field("outlier_radius_m", self.outlier_radius_m);
    v.field("clear_target_footprint", self.clear_target_footprint);
    v.object("vehicle", self.vehicle);
  }
  void validate() const;
};

//! Parses one ParkBench JSON document. `source` names the file in error messages.
Scenario parse_scenario(const std::string& json_text, const std::string& source,
                        const LoaderConfig& config = {});
//! Loads one file by its extension: *.csv as a TPCAP case (io/tpcap_io.hpp), anything else
//! as ParkBench JSON; throws parkbench::Error naming the file and the field on any bad input.
Scenario load_scenario(const std::filesystem::path& file, const LoaderConfig& config = {});
//! Loads every *.json (ParkBench) and *.csv (TPCAP) of a folder, sorted by file name. Throws
//! if the folder has none.
std::vector<Scenario> load_scenario_dir(const std::filesystem::path& dir,
                                        const LoaderConfig& config = {});
//! Writes a scenario back in ParkBench format (atomically: temp file + rename).
void save_scenario(const Scenario& scenario, const std::filesystem::path& file);
//! Serialises a scenario to ParkBench JSON text.
std::string scenario_to_json(const Scenario& scenario);

//! Where scenarios are read from by default: $PARKBENCH_DATA if set, else the first folder that
//! exists of data/parkbench/rear_in (where scripts/download_data.sh parkbench puts the scenes) and
//! ../shared/parkbench/rear_in (both relative to the working directory), else `fallback`.
std::filesystem::path default_scenario_dir(const std::filesystem::path& fallback = "scenarios");

namespace detail {
//! The last step of every loader: points interpolated along the polylines, then (when
//! config.clear_target_footprint) the target footprint cleared of points and polyline parts.
//! Returns how many polylines were cut.
std::size_t interpolate_and_clear(Scenario& scenario, const LoaderConfig& config);
}  // namespace detail

}  // namespace parkbench
