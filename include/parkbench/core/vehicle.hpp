#pragma once
// Vehicle geometry and steering limit, paper appendix B (Table "bicycle_params").
#include <string>
#include <vector>

#include "parkbench/core/pose.hpp"

namespace parkbench {

//! Physical parameters of the ego vehicle. Reference frame: rear-axle centre, +x forward.
struct VehicleParams {
  double wheelbase{3.0};                   //!< W_B [m]
  double width{2.0};                       //!< W [m]
  double length{4.95};                     //!< L [m], must equal rear_overhang + front_overhang
  double rear_overhang{1.025};             //!< L_B: rear axle to rear bumper [m]
  double front_overhang{3.925};            //!< L_F: rear axle to front bumper [m]
  double max_steer_rad{deg_to_rad(32.0)};  //!< delta_max [rad]
  double crop_l{0.3};                      //!< longitudinal corner crop of the footprint [m]
  double crop_w{0.2};                      //!< lateral corner crop of the footprint [m]

  //! Distance from the rear axle forward to the geometric centre: (L_F - L_B) / 2 [m].
  //! The field table (core/field_table.hpp): JSON, checkpoint metadata, compatibility.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("wheelbase", self.wheelbase);
    v.field("width", self.width);
    v.field("length", self.length);
    v.field("rear_overhang", self.rear_overhang);
    v.field("front_overhang", self.front_overhang);
    v.angle("max_steer_rad", self.max_steer_rad);
    v.field("crop_l", self.crop_l);
    v.field("crop_w", self.crop_w);
  }

  double center_offset() const { return 0.5 * (front_overhang - rear_overhang); }
  //! Minimum turning radius of the rear axle at full steering [m].
  double min_turning_radius() const;
  //! Throws parkbench::Error naming the first bad field.
  void validate() const;

  //! The ParkBench car of the paper (the defaults above); preset name "parkbench".
  static VehicleParams parkbench() { return {}; }
  //! The TPCAP 2022 car (shared/tpcap/README.md, from the competition's demos): wheelbase
  //! 2.8 m, overhangs 0.929 m behind the rear axle and 0.96 m ahead of the front axle, width
  //! 1.942 m, |steer| <= 0.75 rad; a plain rectangle, as the competition checks it (no corner
  //! crop). Preset name "tpcap".
  static VehicleParams tpcap();
  //! A preset by name; throws parkbench::Error naming the unknown name and the known ones.
  static VehicleParams preset(const std::string& name);
  //! The preset names, in a fixed order.
  static std::vector<std::string> preset_names();
};

//! Geometric centre of the footprint in the world frame for a rear-axle pose.
inline Point2 geometric_center(const Pose& rear_axle, const VehicleParams& vehicle) {
  return to_world(rear_axle, {vehicle.center_offset(), 0.0});
}

}  // namespace parkbench

#include "parkbench/core/detail/vehicle_impl.hpp"
