// PpoConfig: every PPO hyperparameter in one struct, each with its default and where it comes
// from. Defaults are stable-baselines3's PPO defaults (the paper's choice for Swimmer and
// HalfCheetah); deploy/configs/reacher.yaml sets rl-baselines3-zoo's Reacher-v2 values.
// The loss follows CleanRL's ppo_continuous_action.py (see learner/ppo.h).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

class YamlFields;

struct PpoConfig {
  int n_envs = 1;                // environments stepped per rollout (SB3 default 1)
  int n_steps = 2048;            // steps per environment per rollout (SB3)
  int batch_size = 64;           // minibatch size (SB3)
  int n_epochs = 10;             // passes over each rollout (SB3)
  double gamma = 0.99;           // discount (SB3)
  double gae_lambda = 0.95;      // GAE lambda (SB3)
  double clip_range = 0.2;       // PPO ratio clip (SB3)
  bool clip_vloss = false;       // clip the value loss too (CleanRL true; SB3 clip_range_vf None)
  double ent_coef = 0.0;         // entropy bonus (SB3)
  double vf_coef = 0.5;          // value-loss weight (SB3); our value loss is CleanRL's 0.5*MSE
  double max_grad_norm = 0.5;    // global gradient-norm clip (SB3)
  double learning_rate = 3e-4;   // Adam step size (SB3)
  bool anneal_lr = false;        // linear decay to 0 over total_steps (CleanRL true; SB3 false)
  double adam_eps = 1e-5;        // Adam epsilon (CleanRL and SB3's ActorCriticPolicy)
  bool norm_adv = true;          // normalise advantages per minibatch (CleanRL, SB3)
  double target_kl = 0.0;        // stop an update's epochs past this approx-KL; 0 = never (SB3)
  bool normalize_obs = true;     // running observation normalisation (CleanRL; rl-zoo normalize)
  bool normalize_reward = true;  // scale rewards by the std of the discounted return (same)
  double clip_obs = 10.0;        // clip of normalised observations (VecNormalize, CleanRL)
  double clip_reward = 10.0;     // clip of scaled rewards (VecNormalize, CleanRL)
  std::vector<int> hidden = {64, 64};  // actor and critic widths (SB3 MlpPolicy)
  std::string activation = "tanh";     // SB3 MlpPolicy / CleanRL
  double log_std_init = 0.0;           // initial log std of the Gaussian policy (SB3, CleanRL)

  int batch_per_rollout() const { return n_envs * n_steps; }
  Status Validate(const std::string& file) const;
};

void ReadFields(YamlFields* fields, PpoConfig* out);

}  // namespace clrvis
