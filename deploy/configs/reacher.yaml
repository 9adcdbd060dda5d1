# CLRVis on Reacher. Every field and its default is documented where its struct is declared
# (core/config.h, learner/ppo_config.h).
env:
  name: reacher
  seed: 0
render:
  width: 100
  height: 100
dds:
  domain_id: 0
  profile: clrvis_participant
# rl-baselines3-zoo hyperparams/ppo.yml, Reacher-v2 (the paper's source for Reacher)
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
# the paper's Algorithm 1 (appendix: feedback every 250k steps for Reacher and Swimmer, 100k
# for HalfCheetah; 2000 states shown each time); learner/learner_config.h documents the rest
learner:
  feedback_interval: 250000
  rounds: 8
  states_per_round: 2000
actors:
  count: 2
  envs: 1
# the contrastive encoder: its 100 steps in round 0, 25 in each round after (it is fine-tuned
# across rounds; the paper fixes its learning rate, batch and embedding size, not its steps).
# Chosen by measurement (bench/RESULTS.md, "The encoder's budget"): on recorded rounds the maps
# are within the noise of 100 steps every round, and on 8 seeds end to end the final return is
# as good (median -1.73 against -1.90; better on 6 of 8) in a fifth less wall time (81 s
# against 105 s). Not so on HalfCheetah, whose config keeps 100 steps every round.
embedder:
  encoder: {later_steps: 25}
# the simulated human ranks 6 of the map's 30 Ward clusters (the paper does not say how many):
# M chosen on held-out seeds 100-102 by the rule docs/experiment.md fixed before the sweep ran
# (results/reacher-break-even-heldout/, results/half_cheetah-break-even-heldout/: M = 6 was
# ahead of DRLHP at its modelled cost in 85% and 100% of the bootstrap resamples, the most of
# M = 4, 6, 8, 12, 16). It is charged what the human-time model gives a 6-ranking on this env's
# maps (results/human_time/reacher/: 161.5 ± 1.3 s over rounds 0, 3 and 7; `deploy/human_time.sh`,
# docs/algorithms.md, "The human-time model").
# At equal human time DRLHP gets floor(161.5 / 3) = 53 comparisons a round.
labeler:
  simulated_human:
    ranked_clusters: 6
    seconds_per_ranking: 161.5
