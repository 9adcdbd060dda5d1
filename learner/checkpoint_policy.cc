#include "learner/checkpoint_policy.h"

#include <memory>

#include "core/task_spec.h"
#include "learner/comparison_dataset.h"
#include "learner/learner_checkpoint.h"

namespace clrvis {

StatusOr<PolicySnapshot> LoadCheckpointPolicy(const LoopOptions& o, const std::string& checkpoint) {
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(o.env));
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<PpoLearner> ppo, PpoLearner::Create(PpoOptionsOf(o)));
  CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<ComparisonDataset> dataset,
                          ComparisonDataset::Open("", task->obs_dim));  // memory only
  RewardEnsemble reward(task->obs_dim, o.reward_model, dataset.get(), 0);
  LoopPosition position;
  CLRVIS_RETURN_IF_ERROR(
      LoadLearnerCheckpoint(checkpoint, o.learner.rounds, {ppo.get(), &reward, &position}));
  return ppo->Policy(ppo->update());
}

}  // namespace clrvis
