#pragma once
// The observation and action spaces of an Environment (Gymnasium's Box and MultiDiscrete).

namespace parkbench {

//! Observation layout: ego features, then up to max_points obstacle points (point_dim each, ego
//! frame, normalised) with a validity mask. All float32, as the networks consume them.
struct ObservationSpace {
  int ego_dim{0};
  int max_points{0};
  int point_dim{2};
  float low{-1.0f};  //!< every feature lies in [low, high]
  float high{1.0f};
};

//! MultiDiscrete action space: `heads` independent choices, each in [0, choices).
//! A plain ParkingEnv has heads = 1, choices = 8; a sequence-chunking wrapper has heads = h.
struct ActionSpace {
  int heads{1};
  int choices{8};
};

}  // namespace parkbench
