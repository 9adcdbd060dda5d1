# The run the committed captures (round.mcap, rollout.mcap) were recorded from: two short
# CLRVis rounds on Reacher (120 states each, two PPO updates of 512 steps after each).
# Regenerate them with tests/data/make_captures.sh; the capture tests
# (tests/capture_replay_test.cc) run the nodes with this same config, so the two must change
# together.
env:
  name: reacher
  seed: 0
ppo:
  n_envs: 1
  n_steps: 512
  batch_size: 32
  n_epochs: 5
  gamma: 0.9
  gae_lambda: 1.0
  learning_rate: 0.000104019
  clip_range: 0.3
  ent_coef: 7.52585e-08
  vf_coef: 0.950368
  max_grad_norm: 0.9
  normalize_obs: true       # rl-zoo "normalize: true" (VecNormalize: observations and rewards)
  normalize_reward: true
  hidden: [64, 64]
  activation: tanh
learner:
  feedback_interval: 1024
  rounds: 2
  states_per_round: 120
  frame_readers: 4        # learner, embedder, labeler and the round recorder
  actor_timeout_s: 600    # a replayed actor status stays "live" through a test
  progress_deadline_s: 600  # never deal work again: the chunks' versions are those of the live run
actors:
  count: 2
  envs: 1
reward_model:
  initial_steps: 200
  steps_per_round: 100
embedder:
  min_frames: 100
  encoder: {steps: 10}
labeler:
  kind: simulated
  simulated_human: {num_clusters: 8, min_cluster_size: 5}  # 120 states, not the paper's 2000
