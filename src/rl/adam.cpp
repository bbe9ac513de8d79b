#include "parkbench/rl/adam.hpp"

#include <cassert>
#include <cmath>

#include "parkbench/core/byte_stream.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/rl/network_io.hpp"

namespace parkbench::rl {

namespace {
constexpr char kMagic[8] = {'P', 'B', 'A', 'D', 'A', 'M', '\0', '\0'};
constexpr std::uint32_t kVersion = 1;
}  // namespace

void AdamConfig::validate() const {
  auto fail = [](const char* field, double value, const char* reason) {
    throw Error(detail::field_message("AdamConfig", field, value, reason));
  };
  if (!(learning_rate >= 0.0) || !std::isfinite(learning_rate))
    fail("learning_rate", learning_rate, "must be finite and >= 0");
  if (!(beta1 >= 0.0 && beta1 < 1.0)) fail("beta1", beta1, "must be in [0, 1)");
  if (!(beta2 >= 0.0 && beta2 < 1.0)) fail("beta2", beta2, "must be in [0, 1)");
  if (!(eps > 0.0) || !std::isfinite(eps)) fail("eps", eps, "must be finite and > 0");
}

Adam::Adam(const AdamConfig& config, int num_parameters) : config_(config) {
  config_.validate();
  if (num_parameters < 0)
    throw Error(detail::field_message("Adam", "num_parameters", num_parameters, "must be >= 0"));
  m_.setZero(num_parameters);
  v_.setZero(num_parameters);
}

void Adam::reset() {
  m_.setZero();
  v_.setZero();
  step_ = 0;
}

void Adam::step(Eigen::Ref<Eigen::VectorXf> params,
                const Eigen::Ref<const Eigen::VectorXf>& grads) {
  assert(params.size() == m_.size() && grads.size() == m_.size());
  ++step_;
  const auto b1 = static_cast<float>(config_.beta1), b2 = static_cast<float>(config_.beta2);
  // Bias corrections in double as torch computes them as Python floats.
  const double t = static_cast<double>(step_);
  const double correction1 = 1.0 - std::pow(config_.beta1, t);
  const double correction2 = 1.0 - std::pow(config_.beta2, t);
  const auto step_size = static_cast<float>(config_.learning_rate / correction1);
  const auto inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(correction2));
  const auto eps = static_cast<float>(config_.eps);
  m_.array() = b1 * m_.array() + (1.0f - b1) * grads.array();
  v_.array() = b2 * v_.array() + (1.0f - b2) * grads.array().square();
  params.array() -= step_size * m_.array() / (v_.array().sqrt() * inv_sqrt_c2 + eps);
}

std::string Adam::serialize() const {
  ByteWriter w;
  w.put_bytes(kMagic, sizeof(kMagic));
  w.put(kVersion);
  w.put(static_cast<std::uint64_t>(m_.size()));
  w.put(static_cast<std::int64_t>(step_));
  w.put(config_.learning_rate);
  w.put(config_.beta1);
  w.put(config_.beta2);
  w.put(config_.eps);
  const std::size_t payload_bytes = static_cast<std::size_t>(m_.size()) * sizeof(float);
  std::string payload(2 * payload_bytes, '\0');
  if (payload_bytes) {
    std::memcpy(payload.data(), m_.data(), payload_bytes);
    std::memcpy(payload.data() + payload_bytes, v_.data(), payload_bytes);
  }
  w.put(fnv1a(payload.data(), payload.size()));
  w.put_bytes(payload.data(), payload.size());
  return w.take();
}

void Adam::deserialize(std::string_view bytes, const std::string& context) {
  ByteReader r(bytes, context);
  r.expect_magic(kMagic, "an Adam state");
  r.expect_version(kVersion, "Adam state");
  const auto size = r.get<std::uint64_t>("size");
  if (size != static_cast<std::uint64_t>(m_.size()))
    throw Error(context + ": Adam state has " + std::to_string(size) +
                " parameters, the optimiser has " + std::to_string(m_.size()));
  const auto steps = r.get<std::int64_t>("step count");
  AdamConfig config;
  config.learning_rate = r.get<double>("learning_rate");
  config.beta1 = r.get<double>("beta1");
  config.beta2 = r.get<double>("beta2");
  config.eps = r.get<double>("eps");
  const auto checksum = r.get<std::uint64_t>("checksum");
  const std::size_t payload_bytes = static_cast<std::size_t>(size) * sizeof(float);
  if (r.remaining() != 2 * payload_bytes)
    throw Error(context + ": Adam state payload is " + std::to_string(r.remaining()) +
                " bytes, expected " + std::to_string(2 * payload_bytes) +
                (r.remaining() < 2 * payload_bytes ? " (truncated)" : " (trailing bytes)"));
  if (fnv1a(r.current(), 2 * payload_bytes) != checksum)
    throw Error(context + ": Adam state checksum mismatch (corrupt data)");
  config.validate();
  if (steps < 0) throw Error(context + ": negative Adam step count " + std::to_string(steps));
  Eigen::VectorXf m(static_cast<Eigen::Index>(size)), v(static_cast<Eigen::Index>(size));
  r.get_bytes(m.data(), payload_bytes, "first moment");
  r.get_bytes(v.data(), payload_bytes, "second moment");
  config_ = config;
  m_ = std::move(m);
  v_ = std::move(v);
  step_ = steps;
}

float clip_grad_norm(Eigen::Ref<Eigen::VectorXf> grads, float max_norm) {
  const double norm = grads.cast<double>().norm();
  if (max_norm > 0.0f && std::isfinite(norm)) {
    const double coef = static_cast<double>(max_norm) / (norm + 1e-6);
    if (coef < 1.0) grads *= static_cast<float>(coef);
  }
  return static_cast<float>(norm);
}

}  // namespace parkbench::rl
