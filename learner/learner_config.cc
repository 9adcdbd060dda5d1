#include "learner/learner_config.h"

#include "core/yaml_fields.h"

namespace clrvis {

Status LearnerConfig::Validate(const std::string& file) const {
  if (feedback_interval < 1) {
    return FieldError(file, "learner.feedback_interval", "env steps >= 1");
  }
  if (rounds < 1 || rounds > 100000) return FieldError(file, "learner.rounds", "1..100000");
  if (states_per_round < 2 || states_per_round > 1000000) {
    return FieldError(file, "learner.states_per_round", "2..1000000 states");
  }
  if (states_per_episode < 1) return FieldError(file, "learner.states_per_episode", ">= 1");
  if (frame_readers < 0 || frame_readers > 64) {
    return FieldError(file, "learner.frame_readers", "0..64 readers");
  }
  if (!(actor_timeout_s > 0)) return FieldError(file, "learner.actor_timeout_s", "seconds > 0");
  if (!(actors_wait_s > 0)) return FieldError(file, "learner.actors_wait_s", "seconds > 0");
  if (!(feedback_deadline_s > 0)) {
    return FieldError(file, "learner.feedback_deadline_s", "seconds > 0");
  }
  if (!(progress_deadline_s > 0)) {
    return FieldError(file, "learner.progress_deadline_s", "seconds > 0");
  }
  if (threads < 0 || threads > 1024) {
    return FieldError(file, "learner.threads", "0 (one per core) or a count up to 1024");
  }
  if (checkpoint_every_updates < 1) {
    return FieldError(file, "learner.checkpoint_every_updates", "updates >= 1");
  }
  if (eval_episodes < 1) return FieldError(file, "learner.eval_episodes", "episodes >= 1");
  if (first_round_states != "policy" && first_round_states != "random") {
    return FieldError(file, "learner.first_round_states",
                      "policy or random, got '" + first_round_states + "'");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, LearnerConfig* out) {
  f->Read("feedback_interval", &out->feedback_interval);
  f->Read("rounds", &out->rounds);
  f->Read("states_per_round", &out->states_per_round);
  f->Read("states_per_episode", &out->states_per_episode);
  f->Read("mixed_policy", &out->mixed_policy);
  f->Read("first_round_states", &out->first_round_states);
  f->Read("frame_readers", &out->frame_readers);
  f->Read("actor_timeout_s", &out->actor_timeout_s);
  f->Read("actors_wait_s", &out->actors_wait_s);
  f->Read("progress_deadline_s", &out->progress_deadline_s);
  f->Read("feedback_deadline_s", &out->feedback_deadline_s);
  f->Read("checkpoint_every_updates", &out->checkpoint_every_updates);
  f->Read("threads", &out->threads);
  f->Read("eval_episodes", &out->eval_episodes);
}

}  // namespace clrvis
