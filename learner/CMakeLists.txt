# learner: PPO, the reward model and its dataset, and the CLRVis loop (Algorithm 1) as
# libraries that need neither DDS nor a simulator; the learner node wires the loop to DDS.
clrvis_library(clrvis_learner
  SOURCES
    ppo_config.cc
    ppo_loss.cc
    rollout.cc
    ppo_update.cc
    ppo_trainer.cc
    ppo_learner.cc
    ppo_state.cc
    reward_model.cc
    comparison_dataset.cc
    pair_sampler.cc
    reward_learning.cc
    reward_ensemble.cc
    learner_config.cc
    run_logs.cc
    actor_roster.cc
    work_ledger.cc
    work_deal.cc
    round_states.cc
    feedback_round.cc
    learner_checkpoint.cc
    learner_session.cc
    clrvis_loop.cc
    clrvis_loop_inputs.cc
    clrvis_loop_report.cc
    checkpoint_policy.cc
  DEPS clrvis_core clrvis_nn)

clrvis_test(learner_test SOURCES ppo_test.cc run_logs_test.cc actor_roster_test.cc
  work_ledger_test.cc work_deal_test.cc
  round_states_test.cc learner_checkpoint_test.cc learner_session_test.cc clrvis_loop_test.cc
  clrvis_loop_recovery_test.cc
  clrvis_loop_human_log_test.cc
  clrvis_loop_repeat_test.cc checkpoint_policy_test.cc
  DEPS clrvis_learner)
clrvis_test(reward_test SOURCES reward_model_test.cc comparison_dataset_test.cc reward_ensemble_test.cc
  DEPS clrvis_learner)

# the learner node: the loop over DDS
clrvis_library(clrvis_learner_node
  SOURCES learner_node.cc
  DEPS clrvis_learner clrvis_dds)
