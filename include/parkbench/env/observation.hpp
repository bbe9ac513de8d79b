#pragma once
// One observation of an Environment, laid out as its ObservationSpace says (env/spaces.hpp).
#include <vector>

namespace parkbench {

struct Observation {
  std::vector<float> ego;     //!< ego_dim features
  std::vector<float> points;  //!< max_points * point_dim, nearest first, zero-padded
  std::vector<float> mask;    //!< max_points entries, 1 = real point, 0 = padding
};

}  // namespace parkbench
