#pragma once
// Deterministic random numbers: the same seed gives the same stream on every platform
// (std:: distributions are implementation-defined, so we derive our own from the raw bits).
#include <cmath>
#include <cstdint>

namespace parkbench {

//! xoshiro256** seeded through splitmix64. Small, fast, serialisable (four words of state).
class Rng {
public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    for (auto& word : state_) word = splitmix64(seed);
  }
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  //! Uniform in [0, 1).
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  //! Uniform integer in [0, n), n > 0 (Lemire-free simple modulo; n is always small here).
  std::uint64_t below(std::uint64_t n) { return next_u64() % n; }
  //! Standard normal by Box-Muller (one value per call, deterministic).
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  //! Skips `n` raw draws (what n next_u64() calls would consume): a rank that samples only its
  //! own envs' actions stays in step with the one stream a single process uses for all envs.
  void discard(std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) next_u64();
  }
  //! Seed for an independent stream, e.g. one per environment of a vector env.
  std::uint64_t split() { return next_u64() ^ 0x9E3779B97F4A7C15ULL; }

  const std::uint64_t* state() const { return state_; }
  void set_state(const std::uint64_t (&s)[4]) {
    for (int i = 0; i < 4; ++i) state_[i] = s[i];
  }

private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_[4]{};
};

}  // namespace parkbench
