#include "parkbench/rl/gae.hpp"

namespace parkbench::rl {

void compute_gae(const GaeInput& in, double gamma, double gae_lambda, float* advantages,
                 float* returns) {
  const int n = in.n_envs;
  for (int e = 0; e < n; ++e) {
    double last_gae = 0.0;
    for (int t = in.n_steps - 1; t >= 0; --t) {
      const int i = t * n + e;
      // SB3 uses 1 - episode_starts[t + 1]; "the next observation starts an episode" is exactly
      // "step t ended one", so one done flag per step says the same.
      const double next_non_terminal = in.dones[i] ? 0.0 : 1.0;
      const double next_value =
          t == in.n_steps - 1 ? in.last_values[e] : in.values[(t + 1) * n + e];
      const double delta = in.rewards[i] + gamma * next_value * next_non_terminal -
                           static_cast<double>(in.values[i]);
      last_gae = delta + gamma * gae_lambda * next_non_terminal * last_gae;
      advantages[i] = static_cast<float>(last_gae);
      returns[i] = static_cast<float>(last_gae + in.values[i]);
    }
  }
}

}  // namespace parkbench::rl
