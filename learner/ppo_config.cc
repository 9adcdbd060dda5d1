#include "learner/ppo_config.h"

#include "core/yaml_fields.h"

namespace clrvis {
namespace {

Status Check(bool ok, const std::string& file, const char* field, const std::string& want) {
  return ok ? Status::Ok() : FieldError(file, std::string("ppo.") + field, "expected " + want);
}

}  // namespace

Status PpoConfig::Validate(const std::string& file) const {
  CLRVIS_RETURN_IF_ERROR(Check(n_envs >= 1 && n_envs <= 1024, file, "n_envs", "1..1024"));
  CLRVIS_RETURN_IF_ERROR(Check(n_steps >= 1, file, "n_steps", "a positive integer"));
  CLRVIS_RETURN_IF_ERROR(Check(batch_size >= 2 && batch_size <= batch_per_rollout(), file,
                               "batch_size",
                               "2..n_envs*n_steps (" + std::to_string(batch_per_rollout()) +
                                   "), got " + std::to_string(batch_size)));
  CLRVIS_RETURN_IF_ERROR(Check(n_epochs >= 1, file, "n_epochs", "a positive integer"));
  CLRVIS_RETURN_IF_ERROR(Check(gamma > 0 && gamma <= 1, file, "gamma", "a value in (0, 1]"));
  CLRVIS_RETURN_IF_ERROR(
      Check(gae_lambda >= 0 && gae_lambda <= 1, file, "gae_lambda", "a value in [0, 1]"));
  CLRVIS_RETURN_IF_ERROR(Check(clip_range > 0, file, "clip_range", "a positive number"));
  CLRVIS_RETURN_IF_ERROR(Check(ent_coef >= 0, file, "ent_coef", "a number >= 0"));
  CLRVIS_RETURN_IF_ERROR(Check(vf_coef >= 0, file, "vf_coef", "a number >= 0"));
  CLRVIS_RETURN_IF_ERROR(Check(max_grad_norm > 0, file, "max_grad_norm", "a positive number"));
  CLRVIS_RETURN_IF_ERROR(
      Check(learning_rate > 0 && learning_rate < 1, file, "learning_rate", "a value in (0, 1)"));
  CLRVIS_RETURN_IF_ERROR(Check(adam_eps > 0, file, "adam_eps", "a positive number"));
  CLRVIS_RETURN_IF_ERROR(Check(target_kl >= 0, file, "target_kl", "a number >= 0"));
  CLRVIS_RETURN_IF_ERROR(Check(clip_obs > 0, file, "clip_obs", "a positive number"));
  CLRVIS_RETURN_IF_ERROR(Check(clip_reward > 0, file, "clip_reward", "a positive number"));
  CLRVIS_RETURN_IF_ERROR(Check(!hidden.empty(), file, "hidden", "at least one hidden layer"));
  for (int h : hidden) {
    CLRVIS_RETURN_IF_ERROR(Check(h >= 1 && h <= 4096, file, "hidden", "widths in 1..4096"));
  }
  CLRVIS_RETURN_IF_ERROR(Check(activation == "tanh" || activation == "relu", file, "activation",
                               "tanh or relu, got '" + activation + "'"));
  return Status::Ok();
}

void ReadFields(YamlFields* f, PpoConfig* out) {
  f->Read("n_envs", &out->n_envs);
  f->Read("n_steps", &out->n_steps);
  f->Read("batch_size", &out->batch_size);
  f->Read("n_epochs", &out->n_epochs);
  f->Read("gamma", &out->gamma);
  f->Read("gae_lambda", &out->gae_lambda);
  f->Read("clip_range", &out->clip_range);
  f->Read("clip_vloss", &out->clip_vloss);
  f->Read("ent_coef", &out->ent_coef);
  f->Read("vf_coef", &out->vf_coef);
  f->Read("max_grad_norm", &out->max_grad_norm);
  f->Read("learning_rate", &out->learning_rate);
  f->Read("anneal_lr", &out->anneal_lr);
  f->Read("adam_eps", &out->adam_eps);
  f->Read("norm_adv", &out->norm_adv);
  f->Read("target_kl", &out->target_kl);
  f->Read("normalize_obs", &out->normalize_obs);
  f->Read("normalize_reward", &out->normalize_reward);
  f->Read("clip_obs", &out->clip_obs);
  f->Read("clip_reward", &out->clip_reward);
  f->Read("hidden", &out->hidden);
  f->Read("activation", &out->activation);
  f->Read("log_std_init", &out->log_std_init);
}

}  // namespace clrvis
