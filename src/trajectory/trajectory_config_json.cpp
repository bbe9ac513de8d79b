#include "parkbench/trajectory/trajectory_config_json.hpp"

#include "parkbench/io/field_json.hpp"

namespace parkbench::trajectory {

PARKBENCH_FIELD_TABLE_JSON(SmootherConfig)
PARKBENCH_FIELD_TABLE_JSON(MotionLimits)
PARKBENCH_FIELD_TABLE_JSON(TrajectoryConfig)
PARKBENCH_FIELD_TABLE_JSON(TrackerConfig)
PARKBENCH_FIELD_TABLE_JSON(TrackingOptions)

}  // namespace parkbench::trajectory
