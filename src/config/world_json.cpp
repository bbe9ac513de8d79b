// JSON form of the world-model and loader configs (conventions in config/config_json.hpp).
#include <cmath>

#include "parkbench/config/config_json.hpp"

namespace parkbench {

using nlohmann::json;

void to_json(json& j, const VehicleParams& v) {
  j = json {{"wheelbase", v.wheelbase},         {"width", v.width},
            {"length", v.length},               {"rear_overhang", v.rear_overhang},
            {"front_overhang", v.front_overhang}, {"max_steer_deg", rad_to_deg(v.max_steer_rad)},
            {"crop_l", v.crop_l},               {"crop_w", v.crop_w}};
}

//! Reading also accepts "preset": a name of VehicleParams::preset(), applied before the other
//! keys ({"preset": "tpcap", "max_steer_deg": 40} is the TPCAP car with a wider lock).
void from_json(const json& j, VehicleParams& v) {
  detail::ConfigReader r(j, "VehicleParams");
  std::string preset;
  r.read("preset", preset);
  if (!preset.empty()) {
    try {
      v = VehicleParams::preset(preset);
    } catch (const Error& e) {
      throw Error("config key 'preset' (VehicleParams): " + std::string(e.what()).substr(12));
    }
  }
  r.read("wheelbase", v.wheelbase);
  r.read("width", v.width);
  r.read("length", v.length);
  r.read("rear_overhang", v.rear_overhang);
  r.read("front_overhang", v.front_overhang);
  r.read_deg("max_steer_deg", v.max_steer_rad);
  r.read("crop_l", v.crop_l);
  r.read("crop_w", v.crop_w);
  r.finish();
  v.validate();
}

void to_json(json& j, const ActionSet& a) {
  json primitives = json::array();
  for (const Primitive& p : a.primitives)
    primitives.push_back({{"dsteer_deg", p.dsteer_deg}, {"speed_mps", p.speed_mps}, {"name", p.name}});
  j = json {{"dt_s", a.dt_s}, {"primitives", std::move(primitives)}};
}

//! Primitive names are fixed descriptions of the paper's table; a "name" key is accepted (as
//! written by to_json) but not stored.
void from_json(const json& j, ActionSet& a) {
  detail::ConfigReader r(j, "ActionSet");
  r.read("dt_s", a.dt_s);
  if (const json* list = r.take("primitives")) {
    if (!list->is_array() || list->size() != kNumPrimitives)
      throw Error("config key 'primitives' (ActionSet): expected an array of " +
                  std::to_string(kNumPrimitives) + " objects, got " + list->dump().substr(0, 40));
    for (std::size_t i = 0; i < kNumPrimitives; ++i) {
      const std::string key = "primitives[" + std::to_string(i) + "]";
      try {
        detail::ConfigReader pr((*list)[i], "Primitive");
        pr.read("dsteer_deg", a.primitives[i].dsteer_deg);
        pr.read("speed_mps", a.primitives[i].speed_mps);
        std::string ignored;
        pr.read("name", ignored);
        pr.finish();
      } catch (const Error& e) {
        const std::string msg = std::string(e.what()).substr(12);  // drop "[parkbench] "
        const std::string prefix = "config key '";
        throw Error(msg.rfind(prefix, 0) == 0 ? prefix + key + "/" + msg.substr(prefix.size())
                                              : prefix + key + "': " + msg);
      }
    }
  }
  r.finish();
  a.validate();
}

void to_json(json& j, const CollisionConfig& c) {
  j = json {{"cell_size_m", c.cell_size_m}, {"safety_margin_m", c.safety_margin_m}};
}

void from_json(const json& j, CollisionConfig& c) {
  detail::ConfigReader r(j, "CollisionConfig");
  r.read("cell_size_m", c.cell_size_m);
  r.read("safety_margin_m", c.safety_margin_m);
  r.finish();
  // CollisionConfig has no validate() of its own; these are the checks its users rely on.
  if (!(c.cell_size_m >= 0.05 && c.cell_size_m <= 100.0))
    throw Error(detail::field_message("CollisionConfig", "cell_size_m", c.cell_size_m,
                                      "must be in [0.05, 100]"));
  if (!(c.safety_margin_m >= 0.0 && c.safety_margin_m <= 5.0))
    throw Error(detail::field_message("CollisionConfig", "safety_margin_m", c.safety_margin_m,
                                      "must be in [0, 5]"));
}

void to_json(json& j, const LoaderConfig& c) {
  j = json {{"point_spacing_m", c.point_spacing_m},
            {"outlier_radius_m", c.outlier_radius_m},
            {"clear_target_footprint", c.clear_target_footprint},
            {"vehicle", c.vehicle}};
}

void from_json(const json& j, LoaderConfig& c) {
  detail::ConfigReader r(j, "LoaderConfig");
  r.read("point_spacing_m", c.point_spacing_m);
  r.read("outlier_radius_m", c.outlier_radius_m);
  r.read("clear_target_footprint", c.clear_target_footprint);
  r.read_object("vehicle", c.vehicle);
  r.finish();
  c.validate();
}

}  // namespace parkbench
