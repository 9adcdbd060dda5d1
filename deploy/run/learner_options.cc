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
  l.human_log = config.labeler.human.log_file;
  l.person_labels = config.labeler.kind == LabelerKind::kHuman;
  l.actors = config.actors.count;
  l.envs = config.actors.envs;
  return l;
}

}  // namespace clrvis
