#pragma once
// PPO hyper-parameters: paper appendix C (Table "RL algorithm settings") where it names a value,
// Stable-Baselines3 PPO defaults (v2.2.1, the version the paper used) everywhere else.
#include <optional>

#include "parkbench/rl/ppo_loss.hpp"

namespace parkbench::rl {

//! How a hyper-parameter evolves over training, as SB3 schedules do: a function of
//! progress_remaining, which falls from 1 at the start of training to 0 at its end.
enum class Schedule {
  Constant,  //!< the value throughout
  Linear,    //!< value * progress_remaining (SB3 / RL Zoo "lin_<value>")
};

//! The scheduled value at `progress_remaining` in [0, 1].
inline double schedule_value(Schedule schedule, double value, double progress_remaining) {
  return schedule == Schedule::Linear ? value * progress_remaining : value;
}

struct PpoConfig {
  //! Rollout length per env [policy steps]. Appendix C's "batch size per GPU 1024" is read as
  //! 1024 transitions per rollout in total: n_steps * num_envs = 128 * 8 (see docs/training.md).
  int n_steps{128};
  int batch_size{256};                    //!< minibatch size [transitions] (appendix C: 256)
  int n_epochs{10};                       //!< passes over each rollout (appendix C: 10)
  double gamma{1.0};                      //!< discount (appendix C: 1.0)
  double gae_lambda{0.95};                //!< GAE lambda (SB3 default)
  double clip_range{0.2};                 //!< surrogate clipping epsilon (SB3 default)
  std::optional<double> clip_range_vf{};  //!< value clipping; none = off (SB3 default None)
  bool normalize_advantage{true};         //!< per-minibatch advantage normalisation (SB3 default)
  double ent_coef{0.001};                 //!< entropy bonus (appendix C: 0.001)
  double vf_coef{0.5};                    //!< value loss weight (SB3 default)
  double max_grad_norm{0.5};              //!< global gradient-norm clip (SB3 default)
  std::optional<double> target_kl{};      //!< early stop at approx_kl > 1.5 target; none = off
  double learning_rate{3e-4};             //!< Adam step size, initial value (appendix C: 3e-4)
  Schedule learning_rate_schedule{Schedule::Constant};  //!< (appendix C: constant)
  Schedule clip_range_schedule{Schedule::Constant};     //!< of clip_range (SB3 default constant)
  //! Not in the paper: weight of a behaviour-cloning term (cross-entropy on demonstration
  //! samples, Ppo::set_demonstrations) added to every minibatch's gradient, as DAPG
  //! (Rajeswaran et al. 2018) does. 0 = off.
  double bc_coef{0.0};
  int bc_batch_size{64};  //!< demonstration samples per minibatch for that term

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("n_steps", self.n_steps);
    v.field("batch_size", self.batch_size);
    v.field("n_epochs", self.n_epochs);
    v.field("gamma", self.gamma);
    v.field("gae_lambda", self.gae_lambda);
    v.schedule("clip_range", self.clip_range, self.clip_range_schedule);
    v.optional("clip_range_vf", self.clip_range_vf);
    v.field("normalize_advantage", self.normalize_advantage);
    v.field("ent_coef", self.ent_coef);
    v.field("bc_coef", self.bc_coef);
    v.field("bc_batch_size", self.bc_batch_size);
    v.field("vf_coef", self.vf_coef);
    v.field("max_grad_norm", self.max_grad_norm);
    v.optional("target_kl", self.target_kl);
    v.schedule("learning_rate", self.learning_rate, self.learning_rate_schedule);
  }

  //! The loss coefficients at `progress_remaining` (clip_range scheduled).
  PpoLossParams loss_params(double progress_remaining = 1.0) const {
    return {schedule_value(clip_range_schedule, clip_range, progress_remaining), clip_range_vf,
            ent_coef, vf_coef};
  }
  double learning_rate_at(double progress_remaining) const {
    return schedule_value(learning_rate_schedule, learning_rate, progress_remaining);
  }
  //! Throws parkbench::Error naming the field and value ("PpoConfig.batch_size = 0: ...").
  void validate() const;
};

}  // namespace parkbench::rl
