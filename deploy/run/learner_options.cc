#include "deploy/run/learner_options.h"

namespace clrvis {

LoopOptions LoopOptionsOf(const RunConfig& config, uint64_t seed_offset,
                          const std::string& run_dir) {
  LoopOptions l;
  l.env = config.env.name;
  l.seed = config.env.seed + seed_offset;
  l.ppo = config.ppo;
  l.reward_model = config.reward_model;
  l.learner = config.learner;
  l.run_dir = run_dir;
  // a person's rankings the labeler logged are read back on resume; a person's comparisons the
  // restarted labeler publishes again from its own log
  if (config.labeler.human.task == HumanTask::kRank) l.human_log = config.labeler.human.LogFile();
  l.person_labels = config.labeler.kind == LabelerKind::kHuman;
  l.actors = config.actors.count;
  l.envs = config.actors.envs;
  return l;
}

}  // namespace clrvis
