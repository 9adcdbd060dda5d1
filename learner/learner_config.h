// LearnerConfig: the `learner` section of a run config: the round loop of the paper's
// Algorithm 1 (feedback rounds, PPO steps between them, states per round) and the learner
// node's timeouts and checkpoints.
#pragma once

#include <cstdint>
#include <string>

#include "core/status.h"

namespace clrvis {

class YamlFields;

struct LearnerConfig {
  // env steps of PPO after each round of feedback (paper: 250k Reacher and Swimmer, 100k
  // HalfCheetah); the run has `rounds` rounds, so rounds * feedback_interval steps in all
  int64_t feedback_interval = 250000;
  int rounds = 8;               // feedback rounds 0 .. rounds-1 (the paper's figures show 8)
  int states_per_round = 2000;  // paper: "We show 2000 states to the user each time"
  int states_per_episode = 10;  // states picked from each mixed-policy episode (our choice)
  bool mixed_policy = true;     // paper, section 4: current policy, then random from step T
  // the states of round 0: "policy" (the run's policy, mixed as above; CLRVis) or "random"
  // (uniform random actions throughout: the paper's appendix trains DRLHP's initial reward
  // model "on states sampled from a random policy")
  std::string first_round_states = "policy";
  bool random_first_round() const { return first_round_states == "random"; }
  // LabelFrame readers an actor waits for before it samples (learner, embedder, labeler):
  // frames are volatile, a reader that is not matched yet would miss them. 4: a recorder of the
  // run too (`clrvis record --run-id`, whose participant the actor then knows as the run's)
  int frame_readers = 3;
  // an actor whose status was not heard for this long is left out of rollouts and rounds
  double actor_timeout_s = 3.0;
  // a session's first round waits this long for all the run's actors (actors.count), then
  // stops the learner with an error naming how many are missing
  double actors_wait_s = 120.0;
  // liveness by progress (learner/work_ledger.h): an actor that holds rollout or sample slots
  // and delivers nothing of them for this long (or for 4x its measured time between two
  // deliveries, if longer; twice that for its first delivery of a deal) is suspect, and its
  // slots are dealt to another live actor
  double progress_deadline_s = 5.0;
  // a round whose states are all in and whose feedback has not come for this long is asked
  // again whole (the actors sample its slots again), for a node that missed its frames (they
  // are volatile: an embedder that joined late, or made a new participant); never while a
  // person labels (only the person can end that wait; it is shown)
  double feedback_deadline_s = 300.0;
  int checkpoint_every_updates = 50;  // and at every round
  int eval_episodes = 20;  // the logged oracle return: mean of the last this many episodes
  // threads of the reward model's fit (0: one per core, 1: the learner's thread alone); the
  // fitted model is the same bits with any number (learner/reward_model.h)
  int threads = 0;
  int64_t total_steps() const { return feedback_interval * rounds; }
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, LearnerConfig* out);

}  // namespace clrvis
