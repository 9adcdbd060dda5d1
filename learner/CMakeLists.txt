# learner: PPO (and, later, the reward model and comparison dataset) as libraries.
clrvis_library(clrvis_learner
  SOURCES
    running_stats.cc
    ppo_config.cc
    ppo_loss.cc
    rollout.cc
    ppo_update.cc
    ppo_trainer.cc
    ppo_learner.cc
    ppo_state.cc
    policy_snapshot.cc
    reward_model.cc
    comparison_dataset.cc
    pair_sampler.cc
    reward_learning.cc
  DEPS clrvis_core clrvis_nn clrvis_actors clrvis_idl)

clrvis_test(learner_test SOURCES ppo_test.cc ppo_trainer_test.cc policy_snapshot_test.cc
  ppo_learner_test.cc DEPS clrvis_learner)
clrvis_test(reward_test SOURCES reward_model_test.cc comparison_dataset_test.cc
  DEPS clrvis_learner clrvis_labeler)

# the learner node: Algorithm 1 over DDS
clrvis_library(clrvis_learner_node
  SOURCES learner_config.cc learner_node.cc
  DEPS clrvis_learner clrvis_dds nlohmann_json::nlohmann_json)
