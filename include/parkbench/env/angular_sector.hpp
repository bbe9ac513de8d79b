#pragma once
// Angular sectors of the Sectors observation (env/world.hpp): which sector a direction falls in,
// with a fast atan2.

namespace parkbench {

//! atan2 to within 2e-5 rad and several times cheaper than std::atan2 (observation hot path).
double fast_atan2(double y, double x);
//! Sector in [0, sectors) of the direction (dx, dy): equal sectors counter-clockwise from +x.
int angular_sector(double dx, double dy, int sectors);

}  // namespace parkbench
