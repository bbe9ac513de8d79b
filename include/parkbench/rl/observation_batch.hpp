#pragma once
// A batch of observations as the network consumes it: one sample per column.
#include <vector>

#include "parkbench/env/environment.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/parameters.hpp"

namespace parkbench::rl {

template <class S>
struct BasicObservationBatch {
  Mat<S> ego;     //!< ego_dim x B
  Mat<S> points;  //!< point_dim x (N*B); sample b's point n is column b*N + n
  Mat<S> mask;    //!< N x B, 1 valid / 0 padding

  int size() const { return static_cast<int>(ego.cols()); }
  //! Sizes for `batch` samples of `config` (contents unspecified; allocates only on growth).
  void resize(const NetworkConfig& config, int batch);
  //! Copies one observation into column `index` (no allocation). Sizes must match the config
  //! used in resize(); a mismatch is a programming error (asserted, not thrown).
  void set(int index, const Observation& observation);
  //! resize + set for every observation. Throws parkbench::Error if an observation's sizes do
  //! not match the config (naming the index and the field).
  void pack(const NetworkConfig& config, const std::vector<Observation>& observations);
};

using ObservationBatch = BasicObservationBatch<float>;

//! Throws parkbench::Error unless the observation's ego/points/mask sizes match `config`.
void check_observation(const NetworkConfig& config, const Observation& observation, int index);

extern template struct BasicObservationBatch<float>;
extern template struct BasicObservationBatch<double>;

}  // namespace parkbench::rl
