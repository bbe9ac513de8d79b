#pragma once
// The inline implementation of core/vehicle.hpp (which includes this file): turning radius,
// validation and the presets.
#include <cmath>
#include <string>
#include <vector>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"

namespace parkbench {

inline double VehicleParams::min_turning_radius() const {
  return wheelbase / std::tan(max_steer_rad);
}

inline void VehicleParams::validate() const {
  using detail::require;
  using detail::require_positive;
  const char* owner = "VehicleParams";
  require_positive(owner, "wheelbase", wheelbase);
  require_positive(owner, "width", width);
  require_positive(owner, "length", length);
  require_positive(owner, "rear_overhang", rear_overhang);
  require_positive(owner, "front_overhang", front_overhang);
  require(std::abs(rear_overhang + front_overhang - length) < 1e-6, owner, "length", length,
          "must equal rear_overhang + front_overhang");
  require(front_overhang > wheelbase, owner, "front_overhang", front_overhang,
          "must exceed the wheelbase (front axle inside the body)");
  require(std::isfinite(max_steer_rad) && max_steer_rad > 0.0 && max_steer_rad < deg_to_rad(80.0),
          owner, "max_steer_rad", max_steer_rad, "must be in (0, 80 deg)");
  require(std::isfinite(crop_l) && crop_l >= 0.0 && 2.0 * crop_l < length, owner, "crop_l", crop_l,
          "must be >= 0 and below length / 2");
  require(std::isfinite(crop_w) && crop_w >= 0.0 && 2.0 * crop_w < width, owner, "crop_w", crop_w,
          "must be >= 0 and below width / 2");
}

inline VehicleParams VehicleParams::tpcap() {
  VehicleParams v;
  v.wheelbase = 2.8;
  v.width = 1.942;
  v.rear_overhang = 0.929;
  v.front_overhang = 2.8 + 0.96;                  // measured from the rear axle, as in ParkBench
  v.length = v.rear_overhang + v.front_overhang;  // 4.689 m
  v.max_steer_rad = 0.75;
  v.crop_l = 0.0;
  v.crop_w = 0.0;
  return v;
}

inline std::vector<std::string> VehicleParams::preset_names() { return {"parkbench", "tpcap"}; }

inline VehicleParams VehicleParams::preset(const std::string& name) {
  if (name == "parkbench") return parkbench();
  if (name == "tpcap") return tpcap();
  std::string known;
  for (const std::string& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown vehicle preset '" + name + "' (known: " + known + ")");
}

}  // namespace parkbench
