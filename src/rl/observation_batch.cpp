#include "parkbench/rl/observation_batch.hpp"

#include <cassert>
#include <string>

#include "parkbench/core/error.hpp"

namespace parkbench::rl {

void check_observation(const NetworkConfig& config, const Observation& observation, int index) {
  auto check = [&](const char* field, std::size_t size, int expected) {
    if (size != static_cast<std::size_t>(expected))
      throw Error("observation " + std::to_string(index) + ": " + field + " has " +
                  std::to_string(size) + " values, the network expects " +
                  std::to_string(expected));
  };
  check("ego", observation.ego.size(), config.ego_dim);
  check("points", observation.points.size(), config.max_points * config.point_dim);
  check("mask", observation.mask.size(), config.max_points);
}

template <class S>
void BasicObservationBatch<S>::resize(const NetworkConfig& config, int batch) {
  ego.resize(config.ego_dim, batch);
  points.resize(config.point_dim, static_cast<Eigen::Index>(config.max_points) * batch);
  mask.resize(config.max_points, batch);
}

template <class S>
void BasicObservationBatch<S>::set(int index, const Observation& observation) {
  const Eigen::Index n = mask.rows();
  assert(observation.ego.size() == static_cast<std::size_t>(ego.rows()));
  assert(observation.points.size() == static_cast<std::size_t>(points.rows() * n));
  assert(observation.mask.size() == static_cast<std::size_t>(n));
  using FloatMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
  ego.col(index) =
      Eigen::Map<const Eigen::VectorXf>(observation.ego.data(), ego.rows()).template cast<S>();
  // Observation::points is interleaved (x0, y0, x1, y1, ...), i.e. column-major point_dim x N.
  points.middleCols(index * n, n) =
      Eigen::Map<const FloatMat>(observation.points.data(), points.rows(), n).template cast<S>();
  mask.col(index) =
      Eigen::Map<const Eigen::VectorXf>(observation.mask.data(), n).template cast<S>();
}

template <class S>
void BasicObservationBatch<S>::pack(const NetworkConfig& config,
                                    const std::vector<Observation>& observations) {
  for (std::size_t i = 0; i < observations.size(); ++i)
    check_observation(config, observations[i], static_cast<int>(i));
  resize(config, static_cast<int>(observations.size()));
  for (std::size_t i = 0; i < observations.size(); ++i) set(static_cast<int>(i), observations[i]);
}

template struct BasicObservationBatch<float>;
template struct BasicObservationBatch<double>;

}  // namespace parkbench::rl
